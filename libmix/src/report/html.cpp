// The report as HTML (index.html) and Markdown (report.md): numbered tables and
// figures, a table of contents, the provenance, a print stylesheet (A4 or Letter),
// and the display rules of docs/report.md — field names as labels, one precision per
// numeric column, one p-value style, degrees as °C, a missing value as an em dash
// with a footnote. The CSV files keep the full-precision numbers and the field names.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "mix/report/report.hpp"
#include "section.hpp"

namespace mix::report {

namespace fs = std::filesystem;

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

bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool is_alnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

// Degrees Celsius as °C: "-12 C", "Temperature, C", "1/C" and "1/C2" (a unit after a
// number, a comma or a slash); "Correction factor C" and "Type C" stay.
std::string degrees(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == 'C' && i >= 1) {
      const bool after_slash = s[i - 1] == '/' && i >= 2 && is_digit(s[i - 2]);
      const bool after_space = s[i - 1] == ' ' && i >= 2 && (is_digit(s[i - 2]) || s[i - 2] == ',');
      const bool ends = i + 1 == s.size() || !is_alnum(s[i + 1]) || (after_slash && is_digit(s[i + 1]));
      if ((after_slash || after_space) && ends) {
        out += "°C";
        if (after_slash && i + 1 < s.size() && s[i + 1] == '2' && (i + 2 == s.size() || !is_alnum(s[i + 2]))) {
          out += "²";  // 1/C2 -> 1/°C²
          ++i;
        }
        continue;
      }
    }
    out += s[i];
  }
  return out;
}

}  // namespace

namespace detail {
std::string field_label(const std::string& name) {
  static const std::map<std::string, std::string> known = {
      {"bbr_stiffness_60s", "BBR S(60 s), GPa"},
      {"bbr_m_value_60s", "BBR m-value (60 s)"},
      {"idt_stiffness_60s", "IDT S(60 s), GPa"},
      {"idt_stiffness_500s", "IDT S(500 s), GPa"},
      {"bbr_failure_strength", "BBR failure strength, MPa"},
      {"bbr_failure_strain", "BBR failure strain, %"},
      {"idt_estar_25Hz", "IDT |E*| at 25 Hz, GPa"},
      {"idt_estar_0_01Hz", "IDT |E*| at 0.01 Hz, GPa"},
      {"scb_fracture_energy", "SCB fracture energy Gf, kJ/m²"},
      {"scb_fracture_toughness", "SCB fracture toughness KIc, MPa·√m"},
      {"binder_content_pct", "Binder content, %"},
      {"design_binder_content_pct", "Design binder content, %"},
      {"gmm", "Gmm"},
      {"gmb", "Gmb"},
      {"gsb", "Gsb"},
      {"air_voids_pct", "Air voids, %"},
      {"vma_pct", "VMA, %"},
      {"vfa_pct", "VFA, %"},
      {"nmas_mm", "NMAS, mm"},
      {"ndesign", "Ndesign"},
      {"percent_gmm", "%Gmm"},
      {"phi_0", "φ0"},
      {"tau_0", "τ0"},
  };
  if (auto it = known.find(name); it != known.end()) return it->second;
  // Generic: lower-case words joined by '_', a unit word last.
  if (name.find('_') == std::string::npos ||
      !std::all_of(name.begin(), name.end(), [](char c) { return (c >= 'a' && c <= 'z') || is_digit(c) || c == '_'; }))
    return name;
  static const std::map<std::string, std::string> units = {{"pct", "%"},  {"mm", "mm"},   {"gpa", "GPa"},
                                                           {"mpa", "MPa"}, {"kpa", "kPa"}, {"c", "°C"},
                                                           {"hz", "Hz"},   {"s", "s"},     {"kn", "kN"}};
  static const std::map<std::string, std::string> acronyms = {
      {"vma", "VMA"}, {"vfa", "VFA"}, {"gmm", "Gmm"}, {"gmb", "Gmb"}, {"gsb", "Gsb"}, {"nmas", "NMAS"},
      {"bbr", "BBR"}, {"idt", "IDT"}, {"scb", "SCB"}, {"cdi", "CDI"}, {"cei", "CEI"}, {"tdi", "TDI"},
      {"dem", "DEM"}, {"sd", "SD"},   {"cv", "CV"},   {"rmse", "RMSE"}, {"aic", "AIC"}};
  std::vector<std::string> words;
  std::stringstream ss(name);
  for (std::string w; std::getline(ss, w, '_');)
    if (!w.empty()) words.push_back(w);
  if (words.empty()) return name;
  std::string unit;
  if (words.size() > 1)
    if (auto it = units.find(words.back()); it != units.end()) {
      unit = it->second;
      words.pop_back();
    }
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::string w = words[i];
    if (auto it = acronyms.find(w); it != acronyms.end()) w = it->second;
    else if (i == 0) w[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(w[0])));
    out += (i ? " " : "") + w;
  }
  return unit.empty() ? out : out + ", " + unit;
}

io::Figure display_figure(io::Figure fig) {
  fig.title = degrees(fig.title);
  fig.xlabel = degrees(fig.xlabel);
  fig.ylabel = degrees(fig.ylabel);
  for (auto& s : fig.series) s.title = degrees(s.title);
  for (auto& t : fig.xtics) t.second = degrees(t.second);
  for (auto& t : fig.ytics) t.second = degrees(t.second);
  return fig;
}
}  // namespace detail

namespace {
using detail::field_label;

// Sieve sizes read as written on the sieve (9.5, 0.075), not padded to one precision.
bool is_sieve_size_column(const std::string& header) { return header == "Size, mm" || header == "Sieve, mm"; }

bool is_p_column(const std::string& header) {
  std::string h;
  for (char c : header) h += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return h == "p" || h.rfind("p (", 0) == 0 || h.rfind("p-value", 0) == 0 || h.rfind("p value", 0) == 0 ||
         h.rfind("p adj", 0) == 0;
}

// Decimals a display text shows: "12.35" 2, "1.2346e+05" 0, "1.41E-03" 5.
int shown_decimals(const std::string& t) {
  const auto e = t.find_first_of("eE");
  const std::string mant = t.substr(0, e);
  const auto dot = mant.find('.');
  int d = dot == std::string::npos ? 0 : int(mant.size() - dot - 1);
  if (e != std::string::npos) d -= std::atoi(t.c_str() + e + 1);
  return std::max(d, 0);
}

// A very small or large number as "1.2 × 10⁻⁴" (mantissa decimals as shown).
std::string power_of_ten(double v, int mantissa_decimals) {
  if (v == 0) return fmt::format("{:.{}f}", 0.0, mantissa_decimals);
  int e = static_cast<int>(std::floor(std::log10(std::fabs(v))));
  double m = v / std::pow(10.0, e);
  if (std::fabs(std::stod(fmt::format("{:.{}f}", m, mantissa_decimals))) >= 10) m /= 10, ++e;  // 9.96 -> 1.0 x 10^(e+1)
  static const char* sup[] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};
  std::string exp = e < 0 ? "⁻" : "";
  for (char c : std::to_string(std::abs(e))) exp += sup[c - '0'];
  return fmt::format("{:.{}f} × 10{}", m, mantissa_decimals, exp);
}

struct DisplayCell {
  std::string text;
  bool numeric = false, missing = false;
};

struct DisplayTable {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<DisplayCell>> rows;
  std::vector<std::string> notes;
  bool matrix = false;
};

constexpr const char* kMissingNote =
    "— no value: the quantity does not exist for this row (not reached, not defined, or not in the data).";

// The display form of a table (docs/report.md, "Numbers").
DisplayTable display(const io::TextTable& t) {
  DisplayTable d;
  d.caption = degrees(t.title);
  for (const auto& h : t.header) d.header.push_back(degrees(field_label(h)));
  const std::size_t ncol = t.header.size();
  // A correlation-style matrix (row labels = column names): columns numbered, the
  // rows carrying the numbers as the key, so that a 15 x 15 matrix fits the page.
  d.matrix = ncol >= 4 && t.rows.size() + 1 == ncol;
  for (std::size_t i = 0; d.matrix && i < t.rows.size(); ++i)
    d.matrix = !t.rows[i].empty() && t.rows[i][0].text == t.header[i + 1];
  // One precision per numeric column; p-values as 0.0123 or < 0.0001.
  std::vector<int> decimals(ncol, 0);
  for (std::size_t c = 0; c < ncol; ++c)
    for (const auto& row : t.rows)
      if (c < row.size() && row[c].number && std::isfinite(*row[c].number) && !row[c].is_missing)
        decimals[c] = std::max(decimals[c], std::min(shown_decimals(row[c].text), 6));
  // Columns of tiny numbers shown in e-notation (an inertial number of 1.2E-04): as
  // powers of ten, not as 0.000120.
  std::vector<bool> powers(ncol, false);
  for (std::size_t c = 0; c < ncol; ++c)
    for (const auto& row : t.rows)
      if (c < row.size() && row[c].number && decimals[c] > 4 && !is_p_column(t.header[c]) &&
          row[c].text.find_first_of("eE") != std::string::npos && std::fabs(*row[c].number) < 1e-3)
        powers[c] = true;
  bool any_missing = false;
  for (const auto& row : t.rows) {
    std::vector<DisplayCell> out;
    for (std::size_t c = 0; c < row.size(); ++c) {
      const io::Cell& cell = row[c];
      DisplayCell dc;
      if (cell.is_missing || (cell.number && !std::isfinite(*cell.number)) || cell.text == "NaN" ||
          cell.text == "nan" || cell.text == "Inf" || cell.text == "-Inf") {
        dc.text = "—";
        dc.numeric = dc.missing = true;
        any_missing = true;
      } else if (cell.number) {
        const double v = *cell.number;
        const std::string h = c < ncol ? t.header[c] : "";
        dc.numeric = true;
        if (is_p_column(h)) {
          dc.text = v < 0.00005 ? "< 0.0001" : fmt::format("{:.4f}", v);
        } else if (is_sieve_size_column(h)) {
          dc.text = fmt::format("{:g}", v);
        } else if (c < ncol && powers[c]) {
          const auto e = cell.text.find_first_of("eE"), dot = cell.text.find('.');
          const int md = e != std::string::npos && dot != std::string::npos && dot < e ? int(e - dot - 1) : 1;
          dc.text = power_of_ten(v, md);
        } else {
          const int dd = c < ncol ? decimals[c] : shown_decimals(cell.text);
          dc.text = fmt::format("{:.{}f}", v, dd);
          if (v != 0 && std::fabs(v) < 0.5 * std::pow(10.0, -dd)) dc.text = fmt::format("< {:.{}f}", std::pow(10.0, -dd), dd);
          if (dc.text.size() > 1 && dc.text[0] == '-' && dc.text.find_first_not_of("-0.") == std::string::npos)
            dc.text.erase(0, 1);  // no "-0.00"
        }
        if (!dc.text.empty() && dc.text[0] == '-') dc.text = "−" + dc.text.substr(1);  // U+2212 minus
      } else {
        dc.text = degrees(cell.text);
        if (d.matrix && c == 0) dc.text = field_label(cell.text);
      }
      out.push_back(std::move(dc));
    }
    d.rows.push_back(std::move(out));
  }
  if (d.matrix) {
    for (std::size_t i = 0; i < d.rows.size(); ++i) {
      d.rows[i][0].text = fmt::format("{} {}", i + 1, d.rows[i][0].text);
      d.header[i + 1] = fmt::format("{}", i + 1);
    }
    if (!d.header[0].empty()) d.header[0][0] = static_cast<char>(std::toupper(static_cast<unsigned char>(d.header[0][0])));
    d.notes.push_back("Columns are numbered as the rows.");
  }
  for (const auto& n : t.notes) d.notes.push_back(degrees(n));
  // The section's own explanation of its missing values (a note starting with "—")
  // replaces the generic one.
  if (any_missing && std::none_of(t.notes.begin(), t.notes.end(), [](const std::string& n) { return n.rfind("—", 0) == 0; }))
    d.notes.push_back(kMissingNote);
  return d;
}

// Numbered tables and figures, in report order.
struct Numbering {
  std::map<const Block*, int> number;
  int tables = 0, figures = 0;
  explicit Numbering(const Report& r) {
    for (const auto& s : r.sections)
      for (const auto& b : s.blocks) {
        if (b.kind == Block::Kind::table) number[&b] = ++tables;
        if (b.kind == Block::Kind::figure) number[&b] = ++figures;
      }
  }
  int of(const Block& b) const { return number.at(&b); }
};

std::string anchor(const std::string& section, std::size_t k) { return fmt::format("{}-{}", section, k); }

const char* kIntro =
    "Every number below is computed by libmix at run time from the input files listed in Appendix A. Tables are "
    "also written as CSV (full precision) under tables/, figures as SVG, PNG, gnuplot script and data under "
    "figures/.";

std::string paper_css(const std::string& paper) { return paper == "letter" ? "letter" : "A4"; }

// "Laboratory: X. Author: Y. Date: Z." from the project file's [report] table.
std::string meta_line(const Report& r) {
  std::vector<std::string> parts;
  if (!r.laboratory.empty()) parts.push_back("Laboratory: " + r.laboratory);
  if (!r.author.empty()) parts.push_back("Author: " + r.author);
  if (!r.date.empty()) parts.push_back("Date: " + r.date);
  return parts.empty() ? std::string() : fmt::format("{}.", fmt::join(parts, ". "));
}

std::string intro(const Report& r) { return r.description.empty() ? std::string(kIntro) : r.description; }

std::string title(const Report& r) { return r.title.empty() ? std::string("mixtool report") : r.title; }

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
  const Numbering num(report);
  const auto& pv = report.provenance;
  std::ostringstream md;
  md << "# " << title(report) << "\n\n";
  if (const auto m = meta_line(report); !m.empty()) md << m << "\n\n";
  md << intro(report) << "\n\n";
  md << "Generated by " << (pv.generator.empty() ? "mixtool" : pv.generator) << " on " << pv.date << "; "
     << pv.inputs.size() << " input files (SHA-256 in Appendix A).\n\n";
  if (const auto f = findings(report); !f.empty()) {
    md << "## Summary of findings\n\n";
    for (const auto& [study, lines] : f) {
      md << "- **" << degrees(study) << "**\n";
      for (const auto& l : lines) md << "  - " << degrees(l) << "\n";
    }
    md << "\n";
  }
  md << "## Contents\n\n";
  for (const auto& s : report.sections) {
    md << "- [" << degrees(s.title) << "](#" << s.id << ")" << (s.failed ? " (FAILED)" : "") << "\n";
  }
  md << "- [Appendix A: inputs](#appendix-inputs)\n";
  if (!pv.project_text.empty()) md << "- [Appendix B: project file](#appendix-project)\n";
  md << "\n";
  for (const auto& s : report.sections) {
    md << "<a id=\"" << s.id << "\"></a>\n\n## " << degrees(s.title) << "\n\n";
    if (s.failed) md << "**This section failed:** " << s.error << "\n\n";
    if (!s.notes.empty()) md << s.notes << "\n\n";
    for (const auto& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::heading: md << "### " << degrees(b.text) << "\n\n"; break;
        case Block::Kind::paragraph: md << degrees(b.text) << "\n\n"; break;
        case Block::Kind::table: {
          const DisplayTable d = display(b.table);
          md << "**Table " << num.of(b) << ".** " << io::md_escape(d.caption) << "\n\n|";
          for (const auto& h : d.header) md << " " << io::md_escape(h) << " |";
          md << "\n|";
          for (std::size_t c = 0; c < d.header.size(); ++c) {
            const bool numeric = std::any_of(d.rows.begin(), d.rows.end(),
                                             [&](const auto& r) { return c < r.size() && r[c].numeric; });
            md << (numeric ? " ---: |" : " --- |");
          }
          md << "\n";
          for (const auto& row : d.rows) {
            md << "|";
            for (const auto& c : row) md << " " << io::md_escape(c.text) << " |";
            md << "\n";
          }
          md << "\n";
          for (const auto& n : d.notes) md << "*" << io::md_escape(n) << "*\n\n";
          md << "(CSV: `tables/" << b.id << ".csv`)\n\n";
          break;
        }
        case Block::Kind::figure:
          md << "![Figure " << num.of(b) << "](figures/" << b.id << ".svg)\n\n**Figure " << num.of(b) << ".** "
             << degrees(b.text) << " (`figures/" << b.id << ".gp`, `.dat`, `.png`)\n\n";
          break;
      }
    }
  }
  md << "<a id=\"appendix-inputs\"></a>\n\n## Appendix A: inputs\n\n| File | Bytes | SHA-256 |\n| --- | ---: | --- |\n";
  for (const auto& in : pv.inputs)
    md << "| " << io::md_escape(in.path.string()) << " | " << in.bytes << " | `" << in.sha256 << "` |\n";
  md << "\n";
  if (!pv.project_text.empty())
    md << "<a id=\"appendix-project\"></a>\n\n## Appendix B: project file " << io::md_escape(pv.project_name)
       << "\n\n```toml\n" << pv.project_text << (pv.project_text.back() == '\n' ? "" : "\n") << "```\n";
  return md.str();
}

std::string render_html(const Report& report) {
  const Numbering num(report);
  const auto& pv = report.provenance;
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
       "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       "<title>" << html_escape(title(report)) << "</title>\n<style>\n"
       "body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,Helvetica,Arial,sans-serif;margin:0;color:#222;background:#fafafa}\n"
       "main{max-width:1100px;margin:0 auto;padding:1.5em 2em;background:#fff}\n"
       "h1{border-bottom:3px solid #1f4e79;padding-bottom:.3em;color:#1f4e79}h2{color:#1f4e79;border-bottom:1px solid #ccc;margin-top:2em}\n"
       "table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.88em;max-width:100%}\n"
       "th,td{border:1px solid #ccc;padding:.25em .5em;overflow-wrap:break-word;hyphens:auto}\n"
       "th{background:#eef3f8;font-weight:600;vertical-align:bottom}td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}\n"
       "caption{caption-side:top;text-align:left;font-weight:600;padding:.3em 0}caption b{color:#1f4e79}\n"
       "table.matrix{font-size:.78em}table.matrix td,table.matrix th{padding:.2em .3em}table.matrix td:first-child{min-width:9em}\n"
       "table.wide{font-size:.8em}\n"
       "table.rotated th{writing-mode:vertical-rl;transform:rotate(180deg);text-align:left;vertical-align:middle;"
       "max-height:11em;padding:.4em .2em}\n"
       "figure{margin:1em 0 1.6em}figure img{box-sizing:border-box;max-width:100%;height:auto;border:1px solid #ddd}figcaption{font-size:.9em;color:#444}\n"
       ".failed{background:#fde8e8;border:1px solid #e99;padding:.6em}.note{font-size:.85em;color:#555;margin:.2em 0}\n"
       "nav li{margin:.15em 0}nav ul ul{font-size:.92em}.provenance{font-size:.9em;color:#333}\n"
       "pre.project{background:#f5f5f5;border:1px solid #ddd;padding:.6em;font-size:.8em;white-space:pre-wrap;overflow-wrap:anywhere}\n"
       "code.hash{font-size:.85em;overflow-wrap:anywhere}\n"
       "@page{size:" << paper_css(pv.paper) << ";margin:15mm 14mm}\n"
       "@media print{body{background:#fff;font-size:10pt}main{max-width:none;padding:0}\n"
       " section,.appendix{break-before:page}h2,h3{break-after:avoid}\n"
       " thead{display:table-header-group}tr,figure,img{break-inside:avoid}caption{break-after:avoid}\n"
       " a{color:inherit;text-decoration:none}table{font-size:8.5pt}table.matrix,table.wide{font-size:7.5pt}}\n"
       "</style></head><body><main>\n<h1>" << html_escape(title(report)) << "</h1>\n";
  if (const auto m = meta_line(report); !m.empty()) h << "<p class=\"note\">" << html_escape(m) << "</p>\n";
  h << "<p>" << html_escape(intro(report)) << "</p>\n"
    << "<p class=\"provenance\">Generated by <strong>" << html_escape(pv.generator.empty() ? "mixtool" : pv.generator)
    << "</strong> on " << html_escape(pv.date) << " from " << pv.inputs.size()
    << " input files (SHA-256 in <a href=\"#appendix-inputs\">Appendix A</a>)"
    << (pv.project_name.empty() ? std::string() : "; project file " + html_escape(pv.project_name) + " in <a href=\"#appendix-project\">Appendix B</a>")
    << ". " << num.tables << " tables, " << num.figures << " figures.</p>\n"
    ;
  if (const auto f = findings(report); !f.empty()) {
    h << "<div id=\"findings\"><h2>Summary of findings</h2>\n<ul>\n";
    for (const auto& [study, lines] : f) {
      h << "<li><strong>" << html_escape(degrees(study)) << "</strong><ul>";
      for (const auto& l : lines) h << "<li>" << html_escape(degrees(l)) << "</li>";
      h << "</ul></li>\n";
    }
    h << "</ul></div>\n";
  }
  h << "<nav><h2>Contents</h2><ul>\n";
  for (const auto& s : report.sections) {
    h << "<li><a href=\"#" << s.id << "\">" << html_escape(degrees(s.title)) << "</a>" << (s.failed ? " (failed)" : "");
    std::size_t k = 0;
    bool open = false;
    for (const auto& b : s.blocks) {
      if (b.kind != Block::Kind::heading) continue;
      if (!open) h << "<ul>";
      open = true;
      h << "<li><a href=\"#" << anchor(s.id, k++) << "\">" << html_escape(degrees(b.text)) << "</a></li>";
    }
    if (open) h << "</ul>";
    h << "</li>\n";
  }
  h << "<li><a href=\"#appendix-inputs\">Appendix A: inputs and their SHA-256</a></li>\n";
  if (!pv.project_text.empty()) h << "<li><a href=\"#appendix-project\">Appendix B: project file</a></li>\n";
  h << "</ul></nav>\n";
  for (const auto& s : report.sections) {
    h << "<section id=\"" << s.id << "\"><h2>" << html_escape(degrees(s.title)) << "</h2>\n";
    if (s.failed) h << "<p class=\"failed\"><strong>This section failed:</strong> " << html_escape(s.error) << "</p>\n";
    if (!s.notes.empty()) h << "<p>" << html_escape(s.notes) << "</p>\n";
    std::size_t k = 0;
    for (const auto& b : s.blocks) {
      switch (b.kind) {
        case Block::Kind::heading:
          h << "<h3 id=\"" << anchor(s.id, k++) << "\">" << html_escape(degrees(b.text)) << "</h3>\n";
          break;
        case Block::Kind::paragraph: h << "<p>" << html_escape(degrees(b.text)) << "</p>\n"; break;
        case Block::Kind::table: {
          const DisplayTable d = display(b.table);
          // 12 columns and more (the DEM table's 13) fit A4 with their headers rotated.
          const char* cls = d.matrix                ? " class=\"matrix\""
                            : d.header.size() >= 12 ? " class=\"wide rotated\""
                            : d.header.size() > 7   ? " class=\"wide\""
                                                    : "";
          h << "<table id=\"table-" << num.of(b) << "\"" << cls << "><caption><b>Table " << num.of(b) << ".</b> "
            << html_escape(d.caption) << "</caption><thead><tr>";
          for (const auto& c : d.header) h << "<th>" << html_escape(c) << "</th>";
          h << "</tr></thead><tbody>\n";
          for (const auto& row : d.rows) {
            h << "<tr>";
            for (const auto& c : row)
              h << (c.missing ? "<td class=\"num missing\">" : c.numeric ? "<td class=\"num\">" : "<td>")
                << html_escape(c.text) << "</td>";
            h << "</tr>\n";
          }
          h << "</tbody></table>\n";
          for (const auto& n : d.notes) h << "<p class=\"note\">" << html_escape(n) << "</p>\n";
          h << "<p class=\"note\">CSV: <code>tables/" << html_escape(b.id) << ".csv</code></p>\n";
          break;
        }
        case Block::Kind::figure:
          h << "<figure id=\"figure-" << num.of(b) << "\"><img alt=\"Figure " << num.of(b) << ": "
            << html_escape(degrees(b.text)) << "\" src=\"data:image/svg+xml;base64," << base64(slurp(b.svg))
            << "\"><figcaption><b>Figure " << num.of(b) << ".</b> " << html_escape(degrees(b.text))
            << " (<code>figures/" << html_escape(b.id) << ".svg/.png/.gp/.dat</code>)</figcaption></figure>\n";
          break;
      }
    }
    h << "</section>\n";
  }
  h << "<div class=\"appendix\" id=\"appendix-inputs\"><h2>Appendix A: inputs and their SHA-256</h2>\n"
       "<p>Every file the report read, with its size and SHA-256 (as <code>sha256sum</code> prints it).</p>\n"
       "<table><thead><tr><th>File</th><th>Bytes</th><th>SHA-256</th></tr></thead><tbody>\n";
  for (const auto& in : pv.inputs)
    h << "<tr><td>" << html_escape(in.path.string()) << "</td><td class=\"num\">" << in.bytes
      << "</td><td><code class=\"hash\">" << in.sha256 << "</code></td></tr>\n";
  h << "</tbody></table></div>\n";
  if (!pv.project_text.empty())
    h << "<div class=\"appendix\" id=\"appendix-project\"><h2>Appendix B: project file " << html_escape(pv.project_name)
      << "</h2>\n<pre class=\"project\">" << html_escape(pv.project_text) << "</pre></div>\n";
  h << "</main></body></html>\n";
  return h.str();
}

}  // namespace mix::report
