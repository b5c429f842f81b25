#pragma once
// Output tables shared by every subcommand: one Document (tables + notes + a JSON
// value) rendered as aligned text, CSV, Markdown or LaTeX, or its JSON printed.
// Numbers keep full precision for CSV/JSON; the display form is for text/md/tex.
#include <nlohmann/json.hpp>

#include <filesystem>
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
  // CSV: all tables as one (long_table): a leading `table` column names each row's table.
  bool csv_long = false;
};
void render(const Document& doc, Format format, std::ostream& out, const RenderOptions& options = {});
void render_table(const TextTable& table, Format format, std::ostream& out);

// The file-friendly name of each of the document's tables, in order: its `id`, else its
// title, else "table", lowercased with every run of characters other than ASCII letters
// and digits made one '_' (trimmed); a name already taken gets "_2", "_3", ... Names
// depend only on the tables' ids/titles and order, so they are the same from run to run.
std::vector<std::string> table_names(const Document& doc);

// The document's tables as one, for CSV readers that want a single table: a leading
// `table` column holding each row's table name (table_names), then the shared header.
// InputError when the tables' headers differ (naming two that differ and their
// columns). A document whose only table already begins with a `table` column (anova's
// and tukey's tidy CSV) is returned as it is.
TextTable long_table(const Document& doc);

// One CSV file per table in `dir`: `dir/<name>.csv` for each name of table_names, all
// written or none (write_files: temporaries first, then renamed into place). `dir` is
// created when missing (IoError naming it when it cannot be).
// Returns the paths written, in table order.
std::vector<std::filesystem::path> write_csv_tables(const std::filesystem::path& dir, const Document& doc,
                                                    const RenderOptions& options = {});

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
