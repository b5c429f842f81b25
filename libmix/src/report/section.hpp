#pragma once
// What every report section shares: where the datasets are, where outputs go, and
// a writer that saves each table as CSV and each figure through gnuplot as it is
// added to the section.
#include <filesystem>
#include <string>
#include <vector>

#include "mix/io/csv.hpp"
#include "mix/report/project.hpp"
#include "mix/stats/tukey.hpp"
#include "mix/report/report.hpp"

namespace mix::report::detail {

struct Context {
  std::filesystem::path datasets, out;
  bool png = true;
  Progress progress;
  std::vector<std::filesystem::path>* files = nullptr;
  std::size_t* figures_skipped = nullptr;
  std::vector<std::filesystem::path>* inputs = nullptr;  // every dataset read, for the provenance
  const Project* project = nullptr;     // the project file and the study being built
  const Study* study = nullptr;
};

// The report's provenance (provenance.cpp): options.generator, the date, and each
// input (the datasets read, then options.project_file) with its size and SHA-256.
Provenance provenance(const ReportOptions& options, const std::vector<std::filesystem::path>& inputs);

class SectionWriter {
 public:
  // `file_prefixes`: the table and figure ids the section may write start with one of these.
  SectionWriter(Section& section, const Context& context, std::vector<std::string> file_prefixes = {})
      : s_(section), c_(context), prefixes_(std::move(file_prefixes)) {}
  void heading(const std::string& text);
  void paragraph(const std::string& text);
  // One line for the summary of findings at the top of the report.
  void finding(const std::string& text);
  // Saves tables/<id>.csv (full precision) and adds the table to the section.
  void table(io::TextTable table, const std::string& id);
  // Renders figures/<id>.svg (+ .png, .gp, .dat) and adds it to the section.
  void figure(const io::Figure& fig, const std::string& id, const std::string& caption);
  void progress(const std::string& what) const {
    if (c_.progress) c_.progress(what);
  }
  // Reads datasets/<name>; errors name the file.
  io::Table dataset(const std::string& name) const;
  const Context& context() const { return c_; }

 private:
  std::string owned_id(const std::string& label) const;
  Section& s_;
  const Context& c_;
  std::vector<std::string> prefixes_;
};

// A column or variable name as written in a data file (`vma_pct`) as a label for
// tables and figures ("VMA, %"); other text is returned unchanged (html.cpp).
std::string field_label(const std::string& name);

// The figure with its texts as the tables show them (degrees as °C), html.cpp.
io::Figure display_figure(io::Figure fig);

// A sieve size in mm as written on a sieve (9.5, 0.075: no trailing zeros), sorting as a
// number; and the 0.45-power chart's sieve tick marks (mix_design.cpp).
io::Cell sieve_size_cell(double size_mm);
void sieve_xtics_045(io::Figure& fig, const std::vector<double>& sizes_mm);

// The sections, one source file each.
void statistics_section(SectionWriter& w);
void mix_design_section(SectionWriter& w);
void compaction_section(SectionWriter& w);
void mastercurves_section(SectionWriter& w);
void dem_section(SectionWriter& w);

// The figures of a Tukey comparison (statistics.cpp): means +/- SD with the letters,
// and the simultaneous intervals of every pair. `unit` "-" = dimensionless.
io::Figure letters_figure(const stats::PairwiseResult& r, const stats::LetterDisplay& cld, const std::string& label,
                          const std::string& unit);
io::Figure intervals_figure(const stats::PairwiseResult& r, const std::string& label, const std::string& unit);

// The studies of a project file (studies.cpp): anova, tukey, pearson, volumetrics,
// compaction, mastercurve; context().study says which.
void anova_study(SectionWriter& w);
void pearson_study(SectionWriter& w);
void volumetrics_study(SectionWriter& w);
void gradation_study(SectionWriter& w);
void compaction_study(SectionWriter& w);
void mastercurve_study(SectionWriter& w);
void dem_study(SectionWriter& w);
void design_study(SectionWriter& w);

}  // namespace mix::report::detail
