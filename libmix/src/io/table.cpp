#include "mix/io/table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

#include "mix/error.hpp"
#include "mix/io/output.hpp"

namespace mix::io {

Format parse_format(std::string_view name) {
  if (name == "text" || name == "txt") return Format::text;
  if (name == "csv") return Format::csv;
  if (name == "json") return Format::json;
  if (name == "md" || name == "markdown") return Format::md;
  if (name == "tex" || name == "latex") return Format::tex;
  throw InputError(fmt::format("unknown format '{}' (choose text, csv, json, md or tex)", name));
}

std::string_view format_name(Format f) {
  switch (f) {
    case Format::text: return "text";
    case Format::csv: return "csv";
    case Format::json: return "json";
    case Format::md: return "md";
    case Format::tex: return "tex";
  }
  return "text";
}

namespace {
std::string nonfinite(double v) {
  if (std::isnan(v)) return "—";  // a value that does not exist: the missing token
  return v > 0 ? "Inf" : "-Inf";
}
}  // namespace

Cell Cell::fixed(double v, int decimals) {
  Cell c;
  c.number = v;
  c.text = std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : nonfinite(v);
  c.is_missing = std::isnan(v);
  if (c.text.size() > 1 && c.text[0] == '-' && c.text.find_first_not_of("-0.") == std::string::npos)
    c.text.erase(0, 1);  // no "-0.00"
  return c;
}

Cell Cell::sig(double v, int significant) {
  Cell c;
  c.number = v;
  c.text = std::isfinite(v) ? fmt::format("{:.{}g}", v, significant) : nonfinite(v);
  c.is_missing = std::isnan(v);
  return c;
}

Cell Cell::sci(double v, int decimals) {
  Cell c;
  c.number = v;
  c.text = std::isfinite(v) ? fmt::format("{:.{}E}", v, decimals) : nonfinite(v);
  c.is_missing = std::isnan(v);
  return c;
}

Cell Cell::integer(long long v) {
  Cell c;
  c.number = static_cast<double>(v);
  c.text = fmt::format("{}", v);
  return c;
}

Cell Cell::missing() {
  Cell c("—");
  c.is_missing = true;
  return c;
}

std::string csv_escape(std::string_view s, char delimiter) {
  if (s.find_first_of(std::string{delimiter, '"', '\n', '\r'}) == std::string_view::npos &&
      (s.empty() || (s.front() != ' ' && s.back() != ' ' && !(s.front() == '#' && (s.size() < 2 || s[1] < '0' || s[1] > '9')))))
    return std::string(s);
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"') out += '"';
    out += ch;
  }
  out += '"';
  return out;
}

namespace {
// Characters outside ASCII that the tables and notes carry, as LaTeX that the
// default pdflatex (texlive-latex-base, no extra packages) sets.
struct TexGlyph {
  std::string_view utf8, tex;
};
constexpr TexGlyph kTexGlyphs[] = {
    {"°C", "$^{\\circ}$C"}, {"°", "$^{\\circ}$"}, {"≤", "$\\le$"}, {"≥", "$\\ge$"}, {"±", "$\\pm$"},
    {"²", "$^{2}$"}, {"³", "$^{3}$"}, {"¹", "$^{1}$"}, {"⁴", "$^{4}$"}, {"⁻", "$^{-}$"}, {"ᵀ", "$^{T}$"},
    {"½", "$\\frac{1}{2}$"}, {"×", "$\\times$"}, {"·", "$\\cdot$"}, {"−", "$-$"}, {"—", "---"}, {"–", "--"},
    {"…", "\\ldots{}"}, {"→", "$\\to$"}, {"≈", "$\\approx$"}, {"≠", "$\\neq$"}, {"≡", "$\\equiv$"},
    {"≫", "$\\gg$"}, {"≪", "$\\ll$"}, {"∞", "$\\infty$"}, {"√", "$\\surd$"}, {"∝", "$\\propto$"},
    {"∫", "$\\int$"}, {"‖", "$\\|$"}, {"∥", "$\\parallel$"}, {"⊥", "$\\perp$"}, {"Σ", "$\\Sigma$"},
    {"Δ", "$\\Delta$"}, {"Ω", "$\\Omega$"}, {"α", "$\\alpha$"}, {"β", "$\\beta$"}, {"γ", "$\\gamma$"},
    {"δ", "$\\delta$"}, {"ε", "$\\varepsilon$"}, {"η", "$\\eta$"}, {"θ", "$\\theta$"}, {"κ", "$\\kappa$"},
    {"λ", "$\\lambda$"}, {"μ", "$\\mu$"}, {"µ", "$\\mu$"}, {"ν", "$\\nu$"}, {"ξ", "$\\xi$"}, {"π", "$\\pi$"},
    {"ρ", "$\\rho$"}, {"σ", "$\\sigma$"}, {"τ", "$\\tau$"}, {"φ", "$\\varphi$"}, {"χ", "$\\chi$"},
    {"ψ", "$\\psi$"}, {"ω", "$\\omega$"}, {"’", "'"}, {"‘", "`"}, {"“", "``"}, {"”", "''"}, {"é", "\\'e"},
    {"\xC2\xA0", "~"},
};
}  // namespace

std::string tex_escape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    if (static_cast<unsigned char>(ch) >= 0x80) {
      bool done = false;
      for (const auto& g : kTexGlyphs)
        if (s.substr(i, g.utf8.size()) == g.utf8) {
          out += g.tex;
          i += g.utf8.size() - 1;
          done = true;
          break;
        }
      if (!done) out += ch;  // a letter pdflatex's utf8 input knows (ü, ñ) or the author's choice
      continue;
    }
    switch (ch) {
      case '&': case '%': case '$': case '#': case '_': case '{': case '}':
        out += '\\';
        out += ch;
        break;
      case '~': out += "\\textasciitilde{}"; break;
      case '^': out += "\\textasciicircum{}"; break;
      case '\\': out += "\\textbackslash{}"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string md_escape(std::string_view s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += '\\';
    out += ch;
  }
  return out;
}

nlohmann::json json_number(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

namespace {
void json_write(const nlohmann::json& j, std::string& out, int indent, int depth) {
  const std::string pad(static_cast<std::size_t>(indent * (depth + 1)), ' ');
  const std::string close(static_cast<std::size_t>(indent * depth), ' ');
  switch (j.type()) {
    case nlohmann::json::value_t::object: {
      if (j.empty()) {
        out += "{}";
        return;
      }
      out += "{\n";
      bool first = true;
      for (auto it = j.begin(); it != j.end(); ++it) {
        if (!first) out += ",\n";
        first = false;
        out += pad;
        out += nlohmann::json(it.key()).dump();
        out += ": ";
        json_write(it.value(), out, indent, depth + 1);
      }
      out += "\n" + close + "}";
      return;
    }
    case nlohmann::json::value_t::array: {
      if (j.empty()) {
        out += "[]";
        return;
      }
      out += "[\n";
      for (std::size_t k = 0; k < j.size(); ++k) {
        if (k) out += ",\n";
        out += pad;
        json_write(j[k], out, indent, depth + 1);
      }
      out += "\n" + close + "]";
      return;
    }
    case nlohmann::json::value_t::number_float: {
      const double v = j.get<double>();
      if (!std::isfinite(v)) out += "null";
      else if (v == std::trunc(v) && std::fabs(v) < 9007199254740992.0) out += fmt::format("{}", static_cast<long long>(v));
      else out += fmt::format("{}", v);
      return;
    }
    default: out += j.dump();
  }
}
}  // namespace

std::string json_text(const nlohmann::json& j, int indent) {
  std::string out;
  json_write(j, out, indent, 0);
  return out;
}

namespace {

bool looks_numeric(const Cell& c) { return c.number.has_value(); }

// The missing token of every format: Cell::missing(), a NaN, or a bare "-" that a
// command wrote for "no value".
bool missing(const Cell& c) {
  return c.is_missing || (c.number && std::isnan(*c.number)) || (!c.number && c.text == "-");
}
const std::string kDash = "—";
const std::string& shown(const Cell& c) { return missing(c) ? kDash : c.text; }

// Display width in code points (the tables carry °, ², ± etc.).
std::size_t width(std::string_view s) {
  std::size_t n = 0;
  for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
  return n;
}

void render_text(const TextTable& t, std::ostream& out) {
  const std::size_t ncol = t.header.size();
  std::vector<std::size_t> w(ncol, 0);
  std::vector<bool> numeric(ncol, true);
  for (std::size_t c = 0; c < ncol; ++c) w[c] = width(t.header[c]);
  for (const auto& row : t.rows)
    for (std::size_t c = 0; c < std::min(ncol, row.size()); ++c) {
      w[c] = std::max(w[c], width(shown(row[c])));
      if (!row[c].text.empty() && !looks_numeric(row[c]) && !missing(row[c])) numeric[c] = false;
    }
  auto pad = [&](const std::string& s, std::size_t c, bool right) {
    std::string fill(w[c] - std::min(w[c], width(s)), ' ');
    return right ? fill + s : s + fill;
  };
  if (!t.title.empty()) out << t.title << '\n';
  std::string line;
  for (std::size_t c = 0; c < ncol; ++c) {
    line += (c ? "  " : "") + pad(t.header[c], c, numeric[c] && c > 0);
  }
  while (!line.empty() && line.back() == ' ') line.pop_back();
  out << line << '\n';
  std::size_t total = 0;
  for (std::size_t c = 0; c < ncol; ++c) total += w[c] + (c ? 2 : 0);
  out << std::string(total, '-') << '\n';
  for (const auto& row : t.rows) {
    line.clear();
    for (std::size_t c = 0; c < ncol; ++c) {
      const std::string s = c < row.size() ? shown(row[c]) : std::string();
      line += (c ? "  " : "") + pad(s, c, numeric[c] && c > 0);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
  }
  for (const auto& n : t.notes) out << n << '\n';
}

void render_csv(const TextTable& t, std::ostream& out) {
  for (std::size_t c = 0; c < t.header.size(); ++c) out << (c ? "," : "") << csv_escape(t.header[c]);
  out << '\n';
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (c) out << ',';
      const Cell& cell = row[c];
      if (missing(cell)) continue;  // an empty cell
      if (cell.number && std::isfinite(*cell.number)) out << fmt::format("{}", *cell.number);
      else if (cell.number) out << (*cell.number > 0 ? "inf" : "-inf");
      else out << csv_escape(cell.text);
    }
    out << '\n';
  }
}

void render_md(const TextTable& t, std::ostream& out) {
  if (!t.title.empty()) out << "**" << md_escape(t.title) << "**\n\n";
  out << '|';
  for (const auto& h : t.header) out << ' ' << md_escape(h) << " |";
  out << "\n|";
  for (std::size_t c = 0; c < t.header.size(); ++c) out << (c ? " ---: |" : " --- |");
  out << '\n';
  for (const auto& row : t.rows) {
    out << '|';
    for (std::size_t c = 0; c < t.header.size(); ++c)
      out << ' ' << md_escape(c < row.size() ? shown(row[c]) : "") << " |";
    out << '\n';
  }
  if (!t.notes.empty()) {
    out << '\n';
    for (const auto& n : t.notes) out << md_escape(n) << "  \n";
  }
}

void render_tex(const TextTable& t, std::ostream& out) {
  out << "\\begin{table}[htbp]\n\\centering\n";
  if (!t.title.empty()) out << "\\caption{" << tex_escape(t.title) << "}\n";
  out << "\\begin{tabular}{l" << std::string(t.header.empty() ? 0 : t.header.size() - 1, 'r') << "}\n\\hline\n";
  for (std::size_t c = 0; c < t.header.size(); ++c) out << (c ? " & " : "") << tex_escape(t.header[c]);
  out << " \\\\\n\\hline\n";
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < t.header.size(); ++c)
      out << (c ? " & " : "") << (c < row.size() && missing(row[c]) ? "---" : tex_escape(c < row.size() ? row[c].text : ""));
    out << " \\\\\n";
  }
  out << "\\hline\n\\end{tabular}\n";
  for (const auto& n : t.notes) out << "\\par\\footnotesize " << tex_escape(n) << '\n';
  out << "\\end{table}\n";
}

}  // namespace

void render_table(const TextTable& table, Format format, std::ostream& out) {
  switch (format) {
    case Format::text: render_text(table, out); break;
    case Format::csv: render_csv(table, out); break;
    case Format::md: render_md(table, out); break;
    case Format::tex: render_tex(table, out); break;
    case Format::json: out << "[]\n"; break;
  }
}

void render(const Document& doc, Format format, std::ostream& out, const RenderOptions& options) {
  if (format == Format::csv && options.csv_long) {
    Document one;
    one.tables.push_back(long_table(doc));
    RenderOptions plain = options;
    plain.csv_long = false;
    render(one, format, out, plain);
    return;
  }
  if (format == Format::json) {
    out << json_text(doc.json) << '\n';
    return;
  }
  if (format == Format::text || format == Format::md)
    for (const auto& p : doc.preamble) out << (format == Format::md ? md_escape(p) + "  " : p) << '\n';
  if (!doc.preamble.empty() && (format == Format::text || format == Format::md)) out << '\n';
  bool first = true;
  for (const auto& t : doc.tables) {
    if (!first) out << '\n';
    first = false;
    if (format == Format::csv && options.csv_comments && !t.title.empty()) out << "# " << t.title << '\n';
    render_table(t, format, out);
  }
  if (format == Format::text || format == Format::md) {
    if (!doc.notes.empty()) out << '\n';
    for (const auto& n : doc.notes) out << (format == Format::md ? md_escape(n) + "  " : n) << '\n';
  }
}

std::vector<std::string> table_names(const Document& doc) {
  std::vector<std::string> names;
  for (const auto& t : doc.tables) {
    std::string name;
    for (char c : t.id.empty() ? t.title : t.id) {
      const auto u = static_cast<unsigned char>(c);
      if (std::isalnum(u) && u < 0x80) name += static_cast<char>(std::tolower(u));
      else if (!name.empty() && name.back() != '_') name += '_';
    }
    while (!name.empty() && name.back() == '_') name.pop_back();
    if (name.empty()) name = "table";
    std::string unique = name;
    for (int k = 2; std::find(names.begin(), names.end(), unique) != names.end(); ++k)
      unique = fmt::format("{}_{}", name, k);
    names.push_back(unique);
  }
  return names;
}

TextTable long_table(const Document& doc) {
  if (doc.tables.size() == 1 && !doc.tables[0].header.empty() && doc.tables[0].header[0] == "table")
    return doc.tables[0];
  const auto names = table_names(doc);
  TextTable out;
  out.header = {"table"};
  for (std::size_t i = 0; i < doc.tables.size(); ++i) {
    const auto& t = doc.tables[i];
    if (i == 0) {
      out.header.insert(out.header.end(), t.header.begin(), t.header.end());
    } else if (t.header != doc.tables[0].header) {
      auto columns = [](const TextTable& x) {
        std::string c;
        for (const auto& h : x.header) c += (c.empty() ? "'" : ", '") + h + "'";
        return c;
      };
      throw InputError(fmt::format("the tables do not share one header: '{}' has columns {}; '{}' has {}", names[0],
                                   columns(doc.tables[0]), names[i], columns(t)));
    }
    for (const auto& row : t.rows) {
      std::vector<Cell> r;
      r.reserve(row.size() + 1);
      r.emplace_back(names[i]);
      r.insert(r.end(), row.begin(), row.end());
      out.rows.push_back(std::move(r));
    }
  }
  return out;
}

std::vector<std::filesystem::path> write_csv_tables(const std::filesystem::path& dir, const Document& doc,
                                                    const RenderOptions& options) {
  namespace fs = std::filesystem;
  const auto names = table_names(doc);
  std::vector<std::string> texts;
  for (const auto& t : doc.tables) {
    std::ostringstream s;
    if (options.csv_comments && !t.title.empty()) s << "# " << t.title << '\n';
    render_table(t, Format::csv, s);
    texts.push_back(std::move(s).str());
  }
  std::error_code ec;
  const fs::path named = dir.has_filename() ? dir : dir.parent_path();  // "out/" -> "out"
  if (fs::exists(named, ec) && !fs::is_directory(named, ec))
    throw IoError(fmt::format("{}: cannot write the CSV tables there (a file of that name exists, not a directory)",
                              printable(dir.string())));
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw IoError(fmt::format("{}: cannot create the directory for the CSV tables ({})", printable(dir.string()),
                              ec ? ec.message() : std::string("not a directory")));
  std::vector<std::pair<fs::path, std::string>> files;
  std::vector<fs::path> written;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    written.push_back(dir / (names[i] + ".csv"));
    files.emplace_back(written.back(), std::move(texts[i]));
  }
  write_files(files);
  return written;
}

}  // namespace mix::io
