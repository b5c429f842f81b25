#pragma once
// CSV as laboratories export it: header row; ',' ';' or tab delimiter (detected);
// decimal point or comma (detected with ';'); RFC 4180 quoting; UTF-8 with or
// without BOM, or Windows-1252 converted to UTF-8 (another encoding is refused); CRLF; blank lines and '#'
// comment lines skipped. Text stays text: a column is numeric when most of its first
// 2000 cells are numbers; its cells print as written when they all have the same
// decimals ("5.40"), and a column of numbers written as labels — with leading zeros
// ("007") or one number spelt two ways ("5.1" and "5.10") — keeps each cell's text
// (Column::spelled) for labels and groups. Numeric cells are centred exactly while parsing: each
// value is stored as offset + deviation, where the deviation from the column's
// first value is computed on the decimal digits in integer arithmetic, so that
// data with many constant leading digits (NIST SmLs07-09) keep exact deviations.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mix::io {

struct CsvOptions {
  char delimiter = 0;    // 0 = detect from the header among ',', ';', '\t'
  char decimal = '.';    // '.' or ','
  // With ';' between fields, choose the decimal separator from the numbers of the
  // first lines instead ("12,5" as spreadsheets in much of Europe write it); the
  // choice is stated in Table::notes.
  bool detect_decimal = false;
  bool encoding_checked = false;  // the text is known to be UTF-8 (set internally)
  // Parse threads: 0 = automatic (up to one per core, at most 8, about 1 MiB of data
  // each), 1 = one pass. The result is the same either way; a parallel parse is only
  // tried when the data after the header is at least parallel_min_bytes and holds
  // no quote character.
  unsigned threads = 0;
  std::size_t parallel_min_bytes = std::size_t(4) << 20;
};

enum class ColumnKind { numeric, text };

inline constexpr std::uint32_t missing_code = 0xffffffffu;

struct Column {
  std::string name;
  ColumnKind kind = ColumnKind::numeric;
  std::size_t index = 0;  // 0-based field position in the file

  // Numeric columns: value(i) = offset + deviation[i]; NaN deviation = missing cell.
  // value() rounds that sum back to the column's decimal places, so that "0.01"
  // reads back as the double nearest 0.01 (what from_chars would give).
  double offset = 0.0;
  int decimals = 0;          // most digits after the decimal point in any cell; -1 = unknown
  // Digits every cell was written with after the decimal point ("5.10", "5.40": 2), so
  // that text() gives the cells as written; -1 when they differ or use an exponent.
  static constexpr int no_text_decimals = -2;
  int text_decimals = no_text_decimals;
  std::vector<double> deviation;
  // First cell of a numeric column that is not a number (the column is unusable).
  std::optional<std::size_t> bad_row;
  std::string bad_text;
  std::size_t bad_count = 0;

  // Text (and spelled) columns: dictionary codes into levels (in order of first appearance).
  std::vector<std::uint32_t> code;
  std::vector<std::string> levels;

  std::size_t missing = 0;  // empty / NA / NaN cells

  // A numeric column of numbers written as labels ("007", or "5.1" beside "5.10"): it
  // also keeps each cell's text in code/levels, which text() and group_codes use.
  bool spelled = false;
  bool has_codes() const { return !is_numeric() || spelled; }

  bool is_numeric() const { return kind == ColumnKind::numeric; }
  bool is_missing(std::size_t row) const;
  double value(std::size_t row) const;
  std::vector<double> values() const;
  // Text of a cell: as written for text columns; for numeric columns the number with
  // the column's text_decimals ("5.40" stays "5.40"), or its shortest round-trip form
  // when the cells were written with different decimals.
  std::string text(std::size_t row) const;
};

struct Table {
  std::string source;                 // file name used in messages
  std::vector<Column> columns;
  std::vector<std::uint32_t> line;    // 1-based file line of every data row
  char delimiter = ',';
  std::size_t parse_chunks = 1;       // stretches the data was parsed in (1 = one pass)
  // What the reader decided for the user to know (a detected decimal comma, a file
  // converted from Windows-1252): one line each, naming the file.
  std::vector<std::string> notes;

  std::size_t rows() const { return line.size(); }
  // The column of that name: exactly, else without regard to ASCII case when only
  // one column matches so ("Gmb" finds "gmb").
  std::optional<std::size_t> find(std::string_view name) const;
  // Throws InputError naming the file and listing the columns present.
  const Column& column(std::string_view name) const;
  std::size_t column_index(std::string_view name) const;
  // "file:line:field (column 'name')" for messages.
  std::string where(std::size_t row, std::size_t col) const;
  std::vector<std::string> names() const;
};

Table read_csv(std::string_view text, const std::string& source, const CsvOptions& options = {});
// path "-" reads standard input.
Table read_csv_file(const std::string& path, const CsvOptions& options = {});
std::string read_file(const std::string& path);

// Column names as the commands match them: equal without regard to ASCII case.
bool iequals(std::string_view a, std::string_view b);

// Numeric column or InputError naming the first non-numeric cell.
const Column& numeric_column(const Table& t, std::string_view name);

// Rows in which none of the given columns is missing. With drop_missing false, the
// first missing cell is an InputError naming file:line:field; with true, incomplete
// rows are skipped and their number is returned in *dropped.
std::vector<std::size_t> complete_rows(const Table& t, const std::vector<std::size_t>& columns,
                                       bool drop_missing, std::size_t* dropped = nullptr);

// Group codes of a column (text or numeric) over the given rows.
struct Grouping {
  std::vector<std::string> levels;     // in order of first appearance
  std::vector<std::uint32_t> code;     // one per selected row
};
Grouping group_codes(const Table& t, std::size_t column, const std::vector<std::size_t>& rows);

}  // namespace mix::io
