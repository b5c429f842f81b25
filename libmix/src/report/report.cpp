#include "mix/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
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
  auto files = io::write_figure(fig, c_.out / "figures" / id, formats);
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
  return io::read_csv_file(p.string());
}

}  // namespace detail

namespace {

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    unsigned v = (unsigned char)in[i] << 16 | (unsigned char)in[i + 1] << 8 | (unsigned char)in[i + 2];
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += t[(v >> 6) & 63];
    out += t[v & 63];
  }
  if (i < in.size()) {
    unsigned v = (unsigned char)in[i] << 16 | (i + 1 < in.size() ? (unsigned char)in[i + 1] << 8 : 0);
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += i + 1 < in.size() ? t[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

namespace {

// "Laboratory: X. Author: Y. Date: Z." from the project file's [report] table.
std::string meta_line(const Report& r) {
  std::vector<std::string> parts;
  if (!r.laboratory.empty()) parts.push_back("Laboratory: " + r.laboratory);
  if (!r.author.empty()) parts.push_back("Author: " + r.author);
  if (!r.date.empty()) parts.push_back("Date: " + r.date);
  return parts.empty() ? std::string() : fmt::format("{}.", fmt::join(parts, ". "));
}

std::string intro(const Report& r) {
  if (!r.description.empty()) return r.description;
  if (!r.project_file.empty())
    return fmt::format("Generated by mixtool report from the project file {}. Every number is computed by libmix "
                       "at run time. Tables are also in tables/*.csv; figures in figures/ as SVG, PNG, gnuplot "
                       "script and data.",
                       r.project_file);
  return "Generated by mixtool report from the CSV files in datasets/ (transcriptions of the University of "
         "Minnesota report Experimental and Computational Investigations of High-Density Asphalt Mixtures). Every "
         "number is computed by libmix at run time. Tables are also in tables/*.csv; figures in figures/ as SVG, "
         "PNG, gnuplot script and data.";
}

// Each study's findings (a failed study: its error), in report order.
std::vector<std::pair<std::string, std::vector<std::string>>> findings(const Report& r) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const auto& s : r.sections) {
    if (s.failed) out.push_back({s.title, {"FAILED: " + s.error}});
    else if (!s.findings.empty()) out.push_back({s.title, s.findings});
  }
  return out;
}

}  // namespace

std::string render_markdown(const Report& report) {
  std::ostringstream md;
  md << "# " << report.title << "\n\n";
  if (const auto m = meta_line(report); !m.empty()) md << m << "\n\n";
  md << intro(report) << "\n\n";
  if (const auto f = findings(report); !f.empty()) {
    md << "## Summary of findings\n\n";
    for (const auto& [title, lines] : f) {
      md << "- **" << title << "**\n";
      for (const auto& l : lines) md << "  - " << l << "\n";
    }
    md << "\n";
  }
  for (const auto& s : report.sections) md << "- [" << s.title << "](#" << s.id << ")" << (s.failed ? " (FAILED)" : "") << "\n";
  md << "\n";
  for (const auto& s : report.sections) {
    md << "<a id=\"" << s.id << "\"></a>\n\n## " << s.title << "\n\n";
    if (s.failed) md << "**This section failed:** " << s.error << "\n\n";
    if (!s.notes.empty()) md << s.notes << "\n\n";
    for (const auto& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::heading: md << "### " << b.text << "\n\n"; break;
        case Block::Kind::paragraph: md << b.text << "\n\n"; break;
        case Block::Kind::table: {
          io::TextTable t = b.table;
          io::render_table(t, io::Format::md, md);
          md << "\n(CSV: `tables/" << b.id << ".csv`)\n\n";
          break;
        }
        case Block::Kind::figure:
          md << "![" << b.text << "](figures/" << b.id << ".svg)\n\n*" << b.text << "* (`figures/" << b.id
             << ".gp`, `.dat`, `.png`)\n\n";
          break;
      }
    }
  }
  return md.str();
}

std::string render_html(const Report& report) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<title>" << html_escape(report.title) << "</title>\n<style>\n"
       "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,Helvetica,Arial,sans-serif;margin:0;color:#222;background:#fafafa}\n"
       "main{max-width:1100px;margin:0 auto;padding:1.5em 2em;background:#fff}\n"
       "h1{border-bottom:3px solid #1f4e79;padding-bottom:.3em;color:#1f4e79}h2{color:#1f4e79;border-bottom:1px solid #ccc;margin-top:2em}\n"
       "table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.88em}th,td{border:1px solid #ccc;padding:.25em .6em}\n"
       "th{background:#eef3f8}td.num{text-align:right;font-variant-numeric:tabular-nums}caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}\n"
       "figure{margin:1em 0 1.6em}figure img{max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}\n"
       ".failed{background:#fde8e8;border:1px solid #e99;padding:.6em}.note{font-size:.85em;color:#555}nav li{margin:.15em 0}\n"
       "</style></head><body><main>\n";
  h << "<h1>" << html_escape(report.title) << "</h1>\n";
  if (const auto m = meta_line(report); !m.empty()) h << "<p class=\"note\">" << html_escape(m) << "</p>\n";
  h << "<p>" << html_escape(intro(report)) << "</p>\n";
  if (const auto f = findings(report); !f.empty()) {
    h << "<section id=\"findings\"><h2>Summary of findings</h2>\n<ul>\n";
    for (const auto& [title, lines] : f) {
      h << "<li><strong>" << html_escape(title) << "</strong><ul>";
      for (const auto& l : lines) h << "<li>" << html_escape(l) << "</li>";
      h << "</ul></li>\n";
    }
    h << "</ul></section>\n";
  }
  h << "<nav><ul>\n";
  for (const auto& s : report.sections)
    h << "<li><a href=\"#" << s.id << "\">" << html_escape(s.title) << "</a>" << (s.failed ? " (failed)" : "") << "</li>\n";
  h << "</ul></nav>\n";
  for (const auto& s : report.sections) {
    h << "<section id=\"" << s.id << "\"><h2>" << html_escape(s.title) << "</h2>\n";
    if (s.failed) h << "<p class=\"failed\"><strong>This section failed:</strong> " << html_escape(s.error) << "</p>\n";
    if (!s.notes.empty()) h << "<p>" << html_escape(s.notes) << "</p>\n";
    for (const auto& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::heading: h << "<h3>" << html_escape(b.text) << "</h3>\n"; break;
        case Block::Kind::paragraph: h << "<p>" << html_escape(b.text) << "</p>\n"; break;
        case Block::Kind::table: {
          const auto& t = b.table;
          h << "<table>";
          if (!t.title.empty()) h << "<caption>" << html_escape(t.title) << "</caption>";
          h << "<thead><tr>";
          for (const auto& c : t.header) h << "<th>" << html_escape(c) << "</th>";
          h << "</tr></thead><tbody>\n";
          for (const auto& row : t.rows) {
            h << "<tr>";
            for (const auto& c : row)
              h << (c.number || c.is_missing ? "<td class=\"num\">" : "<td>") << html_escape(c.text) << "</td>";
            h << "</tr>\n";
          }
          h << "</tbody></table>\n";
          for (const auto& n : t.notes) h << "<p class=\"note\">" << html_escape(n) << "</p>\n";
          h << "<p class=\"note\">CSV: <code>tables/" << html_escape(b.id) << ".csv</code></p>\n";
          break;
        }
        case Block::Kind::figure:
          h << "<figure><img alt=\"" << html_escape(b.text) << "\" src=\"data:image/svg+xml;base64,"
            << base64(slurp(b.svg)) << "\"><figcaption>" << html_escape(b.text) << " (<code>figures/"
            << html_escape(b.id) << ".svg/.png/.gp/.dat</code>)</figcaption></figure>\n";
          break;
      }
    }
    h << "</section>\n";
  }
  h << "</main></body></html>\n";
  return h.str();
}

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
                &project, &study};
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
