#pragma once
// Output tables shared by every subcommand: one Document (tables + notes + a JSON
// value) rendered as aligned text, CSV, Markdown or LaTeX, or its JSON printed.
// Numbers keep full precision for CSV/JSON; the display form is for text/md/tex.
#include <nlohmann/json.hpp>

#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace mix::io {

enum class Format { text, csv, json, md, tex };
Format parse_format(std::string_view name);  // throws InputError listing the choices
std::string_view format_name(Format f);

struct Cell {
  std::string text;               // display form
  std::optional<double> number;   // exact value for csv (shortest round-trip)

  Cell() = default;
  Cell(std::string s) : text(std::move(s)) {}
  Cell(const char* s) : text(s) {}
  static Cell fixed(double v, int decimals);      // 12.35
  static Cell sig(double v, int significant);     // %.{n}g
  static Cell sci(double v, int decimals);        // 1.41E-03, as spreadsheets print p-values
  static Cell integer(long long v);
  static Cell blank() { return Cell(); }
  // A value that does not exist (an index the curve never reaches, no locking point):
  // an em dash in text and Markdown, "---" in LaTeX, an empty cell in CSV (JSON: null).
  // It does not make a numeric column left-aligned. A NaN number and a bare "-" text
  // cell are rendered the same way: one missing token per format.
  static Cell missing();
  bool is_missing = false;
};

struct TextTable {
  std::string title;
  std::vector<std::string> header;
  std::vector<std::vector<Cell>> rows;
  std::vector<std::string> notes;   // printed under the table
  std::string id;                   // file-friendly name (report CSVs), optional
};

struct Document {
  std::vector<std::string> preamble;   // lines printed before the tables (text/md)
  std::vector<TextTable> tables;
  std::vector<std::string> notes;      // printed after the tables
  nlohmann::json json;                 // the --format json payload
};

struct RenderOptions {
  // CSV: a "# title" line above each table (spreadsheets import it as data, so only
  // on request: --csv-comments). Without it, tables are separated by a blank line.
  bool csv_comments = false;
};
void render(const Document& doc, Format format, std::ostream& out, const RenderOptions& options = {});
void render_table(const TextTable& table, Format format, std::ostream& out);

std::string csv_escape(std::string_view s, char delimiter = ',');
std::string tex_escape(std::string_view s);
std::string md_escape(std::string_view s);

// JSON number or null for NaN/inf (JSON has no NaN).
nlohmann::json json_number(double v);
// JSON text as --format json prints it: every number in its shortest form that
// reads back to the same double (fmt's "{}"), so a whole number is an integer
// ("df": 2, not 2.0); NaN and infinities are null; indented by `indent`.
std::string json_text(const nlohmann::json& j, int indent = 2);

}  // namespace mix::io
