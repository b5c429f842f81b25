#include "mix/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "mix/error.hpp"
#include "mix/io/output.hpp"
#include "section.hpp"

namespace mix::report {

namespace fs = std::filesystem;
using detail::Context;
using detail::SectionWriter;

bool Report::ok() const {
  return std::none_of(sections.begin(), sections.end(), [](const Section& s) { return s.failed; });
}

std::vector<std::string> section_ids() { return {"statistics", "mix-design", "compaction", "mastercurves", "dem"}; }

namespace detail {

namespace {
// A table or figure id made from a label (a mix, a specimen) as a file name: letters,
// digits, '-' and '_' kept, anything else (a '/', a '.', a quote) replaced by '_'.
std::string file_id(const std::string& id) {
  std::string out;
  for (char c : id)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out.empty() ? "_" : out;
}
}  // namespace

void SectionWriter::heading(const std::string& text) {
  Block b;
  b.kind = Block::Kind::heading;
  b.text = text;
  s_.blocks.push_back(std::move(b));
}

void SectionWriter::paragraph(const std::string& text) {
  Block b;
  b.kind = Block::Kind::paragraph;
  b.text = text;
  s_.blocks.push_back(std::move(b));
}

std::string SectionWriter::owned_id(const std::string& label) const {
  const std::string id = file_id(label);
  if (!prefixes_.empty() && std::none_of(prefixes_.begin(), prefixes_.end(),
                                         [&](const std::string& p) { return id.rfind(p, 0) == 0; }))
    throw std::logic_error(fmt::format("report section {}: file id '{}' outside its prefixes", s_.id, id));
  return id;
}

void SectionWriter::table(io::TextTable table, const std::string& label) {
  const std::string id = owned_id(label);
  const fs::path path = c_.out / "tables" / (id + ".csv");
  fs::create_directories(path.parent_path());
  io::write_file(path, [&](std::ostream& f) { io::render_table(table, io::Format::csv, f); });
  if (c_.files) c_.files->push_back(path);
  Block b;
  b.kind = Block::Kind::table;
  b.id = id;
  b.text = table.title;
  b.table = std::move(table);
  s_.blocks.push_back(std::move(b));
}

void SectionWriter::figure(const io::Figure& fig, const std::string& label, const std::string& caption) {
  const std::string id = owned_id(label);
  if (!io::gnuplot_available()) {  // figures are optional: the tables stand without them
    if (c_.figures_skipped) ++*c_.figures_skipped;
    paragraph(fmt::format("(Figure not drawn, gnuplot is not installed: {}.)", caption));
    return;
  }
  std::vector<std::string> formats = {"svg"};
  if (c_.png) formats.push_back("png");
  auto files = io::write_figure(display_figure(fig), c_.out / "figures" / id, formats);
  if (c_.files) {
    c_.files->push_back(files.script);
    c_.files->push_back(files.data);
    for (const auto& f : files.images) c_.files->push_back(f);
  }
  Block b;
  b.kind = Block::Kind::figure;
  b.id = id;
  b.text = caption;
  b.svg = files.images.at(0);
  if (files.images.size() > 1) b.png = files.images[1];
  b.series = fig.series.size();
  s_.blocks.push_back(std::move(b));
}

io::Table SectionWriter::dataset(const std::string& name) const {
  const fs::path p = c_.datasets / name;
  if (!fs::exists(p)) throw InputError(fmt::format("{}: dataset file not found", p.string()));
  if (c_.inputs && std::find(c_.inputs->begin(), c_.inputs->end(), p) == c_.inputs->end()) c_.inputs->push_back(p);
  return io::read_csv_file(p.string());
}

}  // namespace detail

namespace {

// Removes the files under tables/ and figures/ whose names start with one of
// `prefixes` and that are not in `keep` (the files this run wrote for the section).
void remove_stale(const fs::path& out, const std::vector<std::string>& prefixes, const std::vector<fs::path>& keep) {
  for (const char* sub : {"tables", "figures"}) {
    std::error_code ec;
    const fs::path dir = out / sub;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file(ec) || std::find(keep.begin(), keep.end(), e.path()) != keep.end()) continue;
      if (std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) { return name.rfind(p, 0) == 0; }))
        stale.push_back(e.path());
    }
    for (const auto& p : stale) fs::remove(p, ec);
  }
}

}  // namespace

Report build_report(const ReportOptions& options, const Progress& progress) {
  Report report;
  for (const auto& id : options.only) {
    const auto ids = section_ids();
    if (std::find(ids.begin(), ids.end(), id) == ids.end())
      throw InputError(fmt::format("unknown report section '{}' (sections: {})", id, fmt::join(ids, ", ")));
  }
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec || !fs::is_directory(options.out))
    throw IoError(fmt::format("{}: cannot create the output directory", options.out.string()));
  std::vector<fs::path> inputs;
  Context ctx{options.datasets, options.out, options.png, progress, &report.files, &report.figures_skipped, &inputs};
  struct Def {
    std::string id, title;
    void (*build)(SectionWriter&);
    std::vector<std::string> prefixes;  // of the table and figure files the section owns
  };
  const std::vector<Def> defs = {
      {"statistics", "Statistics: ANOVA, Tukey groupings and correlations (report Sections 5.5-5.6)",
       detail::statistics_section, {"anova_", "correlation_"}},
      {"mix-design", "Mix design: volumetrics and the Rep. SP5 blend (Tables 5.5-5.11)", detail::mix_design_section,
       {"volumetrics_", "blend_", "gradation_"}},
      {"compaction", "Gyratory compaction (Tables 4.2, 5.4, 5.10)", detail::compaction_section, {"compaction_"}},
      {"mastercurves", "Dynamic modulus master curves (Table 5.18)", detail::mastercurves_section, {"mastercurve_"}},
      {"dem", "DEM prediction of the gyratory compaction curve (Chapters 3-4)", detail::dem_section, {"dem_"}},
  };
  for (const auto& d : defs) {
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), d.id) == options.only.end())
      continue;
    Section s;
    s.id = d.id;
    s.title = d.title;
    if (progress) progress(fmt::format("section {}", d.id));
    SectionWriter w(s, ctx, d.prefixes);
    const std::size_t first_file = report.files.size();
    try {
      d.build(w);
    } catch (const Error& e) {
      s.failed = true;
      s.error = e.what();
      s.write_failed = e.code() == ExitCode::io;
    } catch (const std::exception& e) {
      s.failed = true;
      s.error = e.what();
    }
    // A failed section keeps none of its files; one that succeeded, only this run's.
    if (s.failed) {
      report.files.resize(first_file);
      s.blocks.clear();
    }
    remove_stale(options.out, d.prefixes,
                 std::vector<fs::path>(report.files.begin() + static_cast<std::ptrdiff_t>(first_file), report.files.end()));
    report.sections.push_back(std::move(s));
  }
  report.provenance = detail::provenance(options, inputs);
  if (options.markdown) {
    const fs::path p = options.out / "report.md";
    io::write_file(p, render_markdown(report));
    report.files.push_back(p);
  }
  if (options.html) {
    const fs::path p = options.out / "index.html";
    io::write_file(p, render_html(report));
    report.files.push_back(p);
  }
  return report;
}

}  // namespace mix::report
