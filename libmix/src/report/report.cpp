#include "mix/report/report.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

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

void SectionWriter::finding(const std::string& text) { s_.findings.push_back(text); }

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

struct Def {
  std::string kind, id, title;
  void (*build)(SectionWriter&);
  std::vector<std::string> prefixes;  // of the table and figure files the section owns
};

// The UMN reproduction's sections: their default ids, titles and file prefixes.
const std::vector<Def>& umn_defs() {
  static const std::vector<Def> defs = {
      {"umn-statistics", "statistics", "Statistics: ANOVA, Tukey groupings and correlations (report Sections 5.5-5.6)",
       detail::statistics_section, {"anova_", "correlation_"}},
      {"umn-mix-design", "mix-design", "Mix design: volumetrics and the Rep. SP5 blend (Tables 5.5-5.11)",
       detail::mix_design_section, {"volumetrics_", "blend_", "gradation_"}},
      {"umn-compaction", "compaction", "Gyratory compaction (Tables 4.2, 5.4, 5.10)", detail::compaction_section,
       {"compaction_"}},
      {"umn-mastercurves", "mastercurves", "Dynamic modulus master curves (Table 5.18)", detail::mastercurves_section,
       {"mastercurve_"}},
      {"umn-dem", "dem", "DEM prediction of the gyratory compaction curve (Chapters 3-4)", detail::dem_section,
       {"dem_"}},
  };
  return defs;
}

// The runner and file prefixes of a study.
Def definition(const Study& s) {
  for (const auto& d : umn_defs())
    if (d.kind == s.kind) return {d.kind, s.id, s.title == s.id ? d.title : s.title, d.build, d.prefixes};
  void (*build)(SectionWriter&) = nullptr;
  if (s.kind == "anova" || s.kind == "tukey") build = detail::anova_study;
  else if (s.kind == "pearson") build = detail::pearson_study;
  else if (s.kind == "volumetrics") build = detail::volumetrics_study;
  else if (s.kind == "compaction") build = detail::compaction_study;
  else if (s.kind == "mastercurve") build = detail::mastercurve_study;
  else if (s.kind == "gradation") build = detail::gradation_study;
  else if (s.kind == "dem") build = detail::dem_study;
  else if (s.kind == "design") build = detail::design_study;
  else throw std::logic_error("report: no runner for study kind " + s.kind);
  return {s.kind, s.id, s.title, build, {s.id + "_"}};
}

// The UMN reproduction as a project (what datasets/mixtool.toml declares).
Project umn_project(const fs::path& datasets) {
  Project p;
  p.file = datasets / "mixtool.toml";
  p.dir = datasets;
  for (const auto& d : umn_defs()) {
    Study s;
    s.id = d.id;
    s.kind = d.kind;
    s.title = d.title;
    p.studies.push_back(s);
  }
  return p;
}

// Removes the files under tables/ and figures/ owned by one of `run` (the studies
// built now: the longest of all the project's prefixes that a name starts with
// belongs to one of them) and not in `keep` (the files this run wrote).
void remove_stale(const fs::path& out, const std::vector<Def>& all, const std::vector<std::size_t>& run,
                  const std::vector<fs::path>& keep) {
  for (const char* sub : {"tables", "figures"}) {
    std::error_code ec;
    const fs::path dir = out / sub;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      if (!e.is_regular_file(ec) || std::find(keep.begin(), keep.end(), e.path()) != keep.end()) continue;
      std::size_t owner = all.size(), longest = 0;
      for (std::size_t i = 0; i < all.size(); ++i)
        for (const auto& p : all[i].prefixes)
          if (name.rfind(p, 0) == 0 && p.size() > longest) {
            longest = p.size();
            owner = i;
          }
      if (std::find(run.begin(), run.end(), owner) != run.end()) stale.push_back(e.path());
    }
    for (const auto& p : stale) fs::remove(p, ec);
  }
}

}  // namespace

Report build_report(const ReportOptions& options, const Progress& progress) {
  Report report;
  const Project project = options.project.empty() ? umn_project(options.datasets) : read_project(options.project);
  std::vector<Def> defs;
  for (const auto& s : project.studies) defs.push_back(definition(s));
  std::vector<std::string> ids;
  for (const auto& d : defs) ids.push_back(d.id);
  for (const auto& id : options.only) {
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) {
      std::string msg = fmt::format("unknown report section '{}' (studies: {})", id, fmt::join(ids, ", "));
      if (auto n = nearest(id, ids)) msg += fmt::format("; did you mean '{}'?", *n);
      throw InputError(msg);
    }
  }
  report.title = project.title;
  report.laboratory = project.laboratory;
  report.author = project.author;
  report.date = project.date;
  report.description = project.description;
  if (!options.project.empty()) report.project_file = project.file.string();
  std::error_code ec;
  fs::create_directories(options.out, ec);
  if (ec || !fs::is_directory(options.out))
    throw IoError(fmt::format("{}: cannot create the output directory", options.out.string()));
  std::vector<fs::path> inputs;
  std::vector<std::size_t> run;
  for (std::size_t i = 0; i < defs.size(); ++i) {
    const auto& d = defs[i];
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), d.id) == options.only.end())
      continue;
    run.push_back(i);
    const Study& study = project.studies[i];
    Section s;
    s.id = d.id;
    s.title = d.title;
    s.kind = d.kind;
    s.notes = study.notes;
    if (progress) progress(fmt::format("section {}", d.id));
    Context ctx{options.datasets, options.out, options.png, progress, &report.files, &report.figures_skipped,
                &inputs, &project, &study};
    const bool umn = d.kind.rfind("umn-", 0) == 0;
    const std::size_t first_file = report.files.size();
    try {
      if (umn && !options.project.empty())
        ctx.datasets = study.has("datasets") ? project.existing_path(study, "datasets") : project.dir;
      SectionWriter w(s, ctx, d.prefixes);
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
      s.findings.clear();
    }
    report.sections.push_back(std::move(s));
  }
  remove_stale(options.out, defs, run, report.files);
  {
    ReportOptions with_project = options;  // the project file read, hashed and shown in Appendix B
    if (!options.project.empty()) with_project.project_file = project.file;
    report.provenance = detail::provenance(with_project, inputs);
  }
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
