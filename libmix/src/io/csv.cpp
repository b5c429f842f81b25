#include "mix/io/csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>
#include <unordered_map>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mix/error.hpp"

namespace mix::io {
namespace {

__extension__ typedef __int128 int128;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A decimal number exactly as written: mantissa * 10^exponent.
bool is_comment_start(std::string_view s) {
  return !s.empty() && s[0] == '#' && !(s.size() > 1 && s[1] >= '0' && s[1] <= '9');
}

struct Decimal {
  std::int64_t mantissa = 0;
  int exponent = 0;
};

enum class Parsed { number, missing, text };

bool is_missing_token(std::string_view s) {
  return s.empty() || s == "NA" || s == "na" || s == "N/A" || s == "n/a" || s == "NaN" ||
         s == "nan" || s == "NAN" || s == "#N/A";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Parses [sign] digits [decimal digits] [e|E [sign] digits]. Returns false for
// anything else. More than 18 significant digits sets *overflow (the caller then
// falls back to a correctly rounded double parse).
bool parse_decimal(std::string_view s, char decimal, Decimal& out, bool& overflow) {
  overflow = false;
  std::size_t i = 0, n = s.size();
  bool negative = false;
  if (i < n && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  std::int64_t mant = 0;
  int digits = 0, exp = 0;
  bool any = false;
  while (i < n && s[i] >= '0' && s[i] <= '9') {
    any = true;
    if (mant != 0 || s[i] != '0') {
      if (digits < 18) {
        mant = mant * 10 + (s[i] - '0');
        ++digits;
      } else {
        overflow = true;
        ++exp;
      }
    }
    ++i;
  }
  if (i < n && s[i] == decimal) {
    ++i;
    while (i < n && s[i] >= '0' && s[i] <= '9') {
      any = true;
      if (mant != 0 || s[i] != '0') {
        if (digits < 18) {
          mant = mant * 10 + (s[i] - '0');
          ++digits;
          --exp;
        } else {
          overflow = true;
        }
      } else {
        --exp;  // leading zeros after the point
      }
      ++i;
    }
  }
  if (!any) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool eneg = false;
    if (i < n && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
    if (i >= n) return false;
    int e = 0;
    while (i < n && s[i] >= '0' && s[i] <= '9') {
      if (e < 100000) e = e * 10 + (s[i] - '0');
      ++i;
    }
    exp += eneg ? -e : e;
  }
  if (i != n) return false;
  out.mantissa = negative ? -mant : mant;
  out.exponent = mant == 0 ? 0 : exp;
  return true;
}

double to_double(std::string_view s, char decimal) {
  std::string tmp(s);
  if (decimal != '.') std::replace(tmp.begin(), tmp.end(), decimal, '.');
  if (!tmp.empty() && tmp[0] == '+') tmp.erase(0, 1);
  double v = kNaN;
  std::from_chars(tmp.data(), tmp.data() + tmp.size(), v);
  return v;
}

const std::array<double, 23> kPow10 = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                       1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                       1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

int128 pow10_int(int k) {
  int128 r = 1;
  for (int i = 0; i < k; ++i) r *= 10;
  return r;
}

// Exact a - b for decimals whose exponents differ by at most 18; nullopt otherwise.
std::optional<double> exact_difference(const Decimal& a, const Decimal& b) {
  int lo = std::min(a.exponent, b.exponent);
  int da = a.exponent - lo, db = b.exponent - lo;
  if (da > 18 || db > 18) return std::nullopt;
  int128 diff = int128(a.mantissa) * pow10_int(da) - int128(b.mantissa) * pow10_int(db);
  double d = static_cast<double>(diff);
  if (lo == 0) return d;
  if (lo > 0) return lo <= 22 ? d * kPow10[lo] : d * std::pow(10.0, lo);
  return -lo <= 22 ? d / kPow10[-lo] : d / std::pow(10.0, -lo);
}

// Splits the input into records of fields. Quoted fields may hold delimiters,
// doubled quotes and line breaks; their unescaped text goes to `scratch`.
class Scanner {
 public:
  Scanner(std::string_view text, const std::string& source, char delimiter)
      : text_(text), source_(source), delim_(delimiter) {}

  // Next non-blank, non-comment record; false at end of input.
  bool next(std::vector<std::string_view>& fields, std::uint32_t& line_no) {
    for (;;) {
      if (pos_ >= text_.size()) return false;
      // Blank lines and '#' comment lines. "#4", "#200" (sieve names) start data
      // lines, so '#' followed by a digit is not a comment.
      std::size_t p = pos_;
      while (p < text_.size() && (text_[p] == ' ' || text_[p] == '\t')) ++p;
      if (p >= text_.size()) { pos_ = p; return false; }
      if (text_[p] == '\n' || text_[p] == '\r' || is_comment_start(text_.substr(p))) {
        std::size_t eol = text_.find('\n', p);
        pos_ = eol == std::string_view::npos ? text_.size() : eol + 1;
        ++line_;
        continue;
      }
      break;
    }
    line_no = line_;
    fields.clear();
    scratch_used_ = 0;
    for (;;) {
      std::size_t p = pos_;
      // Skip spaces before a quote.
      std::size_t q = p;
      while (q < text_.size() && text_[q] == ' ') ++q;
      if (q < text_.size() && text_[q] == '"') {
        std::string& buf = scratch(fields.size());
        buf.clear();
        std::size_t i = q + 1;
        for (;;) {
          if (i >= text_.size())
            throw InputError(fmt::format("{}:{}: unterminated quoted field (field {})", source_,
                                         line_no, fields.size() + 1));
          char c = text_[i];
          if (c == '"') {
            if (i + 1 < text_.size() && text_[i + 1] == '"') {
              buf.push_back('"');
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (c == '\n') ++line_;
          buf.push_back(c);
          ++i;
        }
        while (i < text_.size() && (text_[i] == ' ' || text_[i] == '\t') && text_[i] != delim_) ++i;
        fields.push_back(buf);
        pos_ = i;
        if (i < text_.size() && text_[i] == delim_) {
          pos_ = i + 1;
          continue;
        }
        if (i < text_.size() && text_[i] == '\r') ++i;
        if (i < text_.size() && text_[i] != '\n')
          throw InputError(fmt::format("{}:{}: text after the closing quote of field {}", source_,
                                       line_no, fields.size()));
        pos_ = i < text_.size() ? i + 1 : i;
        ++line_;
        return true;
      }
      std::size_t i = p;
      while (i < text_.size() && text_[i] != delim_ && text_[i] != '\n') ++i;
      std::size_t end = i;
      if (end > p && text_[end - 1] == '\r') --end;
      fields.push_back(text_.substr(p, end - p));
      if (i < text_.size() && text_[i] == delim_) {
        pos_ = i + 1;
        continue;
      }
      pos_ = i < text_.size() ? i + 1 : i;
      ++line_;
      return true;
    }
  }

 private:
  std::string& scratch(std::size_t) {
    if (scratch_used_ >= scratch_.size()) scratch_.emplace_back();
    return scratch_[scratch_used_++];
  }
  std::string_view text_;
  const std::string& source_;
  char delim_;
  std::size_t pos_ = 0;
  std::uint32_t line_ = 1;
  std::deque<std::string> scratch_;  // a deque: growing it never moves the strings fields point into
  std::size_t scratch_used_ = 0;
};

char detect_delimiter(std::string_view text, char decimal) {
  // Count candidates outside quotes on the first non-comment line.
  std::size_t p = 0;
  while (p < text.size()) {
    std::size_t eol = text.find('\n', p);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = trim(text.substr(p, eol - p));
    if (!line.empty() && line != "\r" && !is_comment_start(line)) {
      std::size_t comma = 0, semi = 0, tab = 0;
      bool quoted = false;
      for (char c : line) {
        if (c == '"') quoted = !quoted;
        if (quoted) continue;
        comma += c == ',';
        semi += c == ';';
        tab += c == '\t';
      }
      // Tabs at the ends were trimmed; recount on the raw line.
      tab = std::count(text.begin() + p, text.begin() + eol, '\t');
      if (decimal == ',') comma = 0;
      if (tab >= comma && tab >= semi && tab > 0) return '\t';
      if (semi > comma) return ';';
      if (comma > 0) return ',';
      return decimal == ',' ? ';' : ',';
    }
    p = eol + 1;
  }
  return decimal == ',' ? ';' : ',';
}

struct Hash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
};

}  // namespace

bool Column::is_missing(std::size_t row) const {
  return is_numeric() ? std::isnan(deviation[row]) : code[row] == missing_code;
}

double Column::value(std::size_t row) const {
  const double x = offset + deviation[row];
  if (decimals < 0 || decimals > 22 || !std::isfinite(x)) return x;
  // The cell is an integer m over 10^decimals: recover m exactly and divide once
  // (correctly rounded) while m fits a double's 53-bit significand.
  const double scaled = x * kPow10[decimals];
  if (!(std::fabs(scaled) < 4503599627370496.0)) return x;
  return std::nearbyint(scaled) / kPow10[decimals];
}

std::vector<double> Column::values() const {
  std::vector<double> v(deviation.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = value(i);
  return v;
}

std::string Column::text(std::size_t row) const {
  if (is_numeric()) return is_missing(row) ? std::string() : fmt::format("{}", value(row));
  return code[row] == missing_code ? std::string() : levels[code[row]];
}

std::optional<std::size_t> Table::find(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return i;
  return std::nullopt;
}

std::vector<std::string> Table::names() const {
  std::vector<std::string> out;
  for (const auto& c : columns) out.push_back(c.name);
  return out;
}

std::size_t Table::column_index(std::string_view name) const {
  if (auto i = find(name)) return *i;
  throw InputError(fmt::format("{}: no column '{}' (columns: {})", source, name,
                               fmt::join(names(), ", ")));
}

const Column& Table::column(std::string_view name) const { return columns[column_index(name)]; }

std::string Table::where(std::size_t row, std::size_t col) const {
  return fmt::format("{}:{}:{} (column '{}')", source, line[row], columns[col].index + 1,
                     columns[col].name);
}

std::string read_file(const std::string& path) {
  if (path == "-") {
    std::string s((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
    return s;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw IoError(fmt::format("{}: cannot open file", path));
  std::string s;
  if (std::fseek(f, 0, SEEK_END) == 0) {
    const long size = std::ftell(f);
    if (size > 0) s.reserve(static_cast<std::size_t>(size));
    std::rewind(f);
  }
  char buf[1 << 16];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, got);
  bool bad = std::ferror(f);
  std::fclose(f);
  if (bad) throw IoError(fmt::format("{}: read error", path));
  return s;
}

Table read_csv_file(const std::string& path, const CsvOptions& options) {
  if (path != "-") {
    // Map regular files: no copy of a large file into memory.
    int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw IoError(fmt::format("{}: cannot open file", path));
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
      const std::size_t size = static_cast<std::size_t>(st.st_size);
      void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      ::close(fd);
      if (p != MAP_FAILED) {
        struct Unmap {
          void* p;
          std::size_t n;
          ~Unmap() { ::munmap(p, n); }
        } guard{p, size};
        ::madvise(p, size, MADV_SEQUENTIAL);
        return read_csv(std::string_view(static_cast<const char*>(p), size), path, options);
      }
    } else {
      ::close(fd);
    }
  }
  std::string text = read_file(path);
  return read_csv(text, path == "-" ? std::string("<stdin>") : path, options);
}

Table read_csv(std::string_view text, const std::string& source, const CsvOptions& options) {
  if (options.decimal != '.' && options.decimal != ',')
    throw InputError(fmt::format("decimal separator must be '.' or ',', not '{}'", options.decimal));
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);
  Table t;
  t.source = source;
  t.delimiter = options.delimiter ? options.delimiter : detect_delimiter(text, options.decimal);
  if (t.delimiter == options.decimal)
    throw InputError(fmt::format("{}: delimiter and decimal separator are both '{}'", source,
                                 options.decimal));

  std::vector<std::string_view> fields;
  std::uint32_t line_no = 0;
  {
    Scanner header_scan(text, source, t.delimiter);
    if (!header_scan.next(fields, line_no)) throw InputError(fmt::format("{}: no header row (the file is empty)", source));
  }
  Scanner scan(text, source, t.delimiter);
  scan.next(fields, line_no);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    std::string name(trim(fields[i]));
    if (name.empty())
      throw InputError(fmt::format("{}:{}: header field {} is empty", source, line_no, i + 1));
    for (const auto& c : t.columns)
      if (c.name == name)
        throw InputError(fmt::format("{}:{}: duplicate column '{}' (fields {} and {})", source,
                                     line_no, name, c.index + 1, i + 1));
    Column c;
    c.name = std::move(name);
    c.index = i;
    t.columns.push_back(std::move(c));
  }
  const std::size_t ncol = t.columns.size();

  // Pass 1: decide each column's kind from the first rows.
  {
    Scanner probe = scan;
    std::vector<std::size_t> numeric(ncol, 0), present(ncol, 0);
    Decimal d;
    bool overflow;
    for (int r = 0; r < 2000 && probe.next(fields, line_no); ++r) {
      for (std::size_t c = 0; c < std::min(ncol, fields.size()); ++c) {
        std::string_view s = trim(fields[c]);
        if (is_missing_token(s)) continue;
        ++present[c];
        numeric[c] += parse_decimal(s, options.decimal, d, overflow);
      }
    }
    for (std::size_t c = 0; c < ncol; ++c)
      t.columns[c].kind = (present[c] == 0 || 2 * numeric[c] > present[c]) ? ColumnKind::numeric
                                                                            : ColumnKind::text;
  }

  // Pass 2: parse everything.
  std::vector<std::optional<Decimal>> reference(ncol);
  std::vector<std::unordered_map<std::string, std::uint32_t, Hash, std::equal_to<>>> dict(ncol);
  std::vector<std::uint32_t> last_code(ncol, missing_code);
  std::size_t reserve = std::max<std::size_t>(16, text.size() / std::max<std::size_t>(1, 6 * ncol));
  for (auto& c : t.columns) (c.is_numeric() ? c.deviation.reserve(reserve) : c.code.reserve(reserve));
  t.line.reserve(reserve);
  Decimal d;
  bool overflow;
  while (scan.next(fields, line_no)) {
    if (fields.size() != ncol) {
      // A lone trailing delimiter (Excel) is tolerated when the extra field is empty.
      if (!(fields.size() == ncol + 1 && trim(fields.back()).empty()))
        throw InputError(fmt::format("{}:{}: {} fields, but the header has {} columns", source,
                                     line_no, fields.size(), ncol));
    }
    const std::size_t row = t.line.size();
    t.line.push_back(line_no);
    for (std::size_t ci = 0; ci < ncol; ++ci) {
      Column& c = t.columns[ci];
      std::string_view s = trim(fields[ci]);
      if (is_missing_token(s)) {
        ++c.missing;
        if (c.is_numeric()) c.deviation.push_back(kNaN);
        else c.code.push_back(missing_code);
        continue;
      }
      if (c.is_numeric()) {
        if (!parse_decimal(s, options.decimal, d, overflow)) {
          if (!c.bad_row) {
            c.bad_row = row;
            c.bad_text = std::string(s);
          }
          ++c.bad_count;
          c.deviation.push_back(kNaN);
          continue;
        }
        if (overflow) c.decimals = -1;
        else if (c.decimals >= 0 && -d.exponent > c.decimals) c.decimals = -d.exponent;
        auto& ref = reference[ci];
        if (!ref) {
          ref = d;
          c.offset = to_double(s, options.decimal);
          c.deviation.push_back(0.0);
          continue;
        }
        std::optional<double> dev;
        if (!overflow) dev = exact_difference(d, *ref);
        c.deviation.push_back(dev ? *dev : to_double(s, options.decimal) - c.offset);
      } else {
        if (last_code[ci] != missing_code && c.levels[last_code[ci]] == s) {
          c.code.push_back(last_code[ci]);
          continue;
        }
        auto& m = dict[ci];
        auto it = m.find(s);
        std::uint32_t code;
        if (it == m.end()) {
          code = static_cast<std::uint32_t>(c.levels.size());
          c.levels.emplace_back(s);
          m.emplace(std::string(s), code);
        } else {
          code = it->second;
        }
        last_code[ci] = code;
        c.code.push_back(code);
      }
    }
  }
  if (t.rows() == 0) throw InputError(fmt::format("{}: header but no data rows", source));
  return t;
}

const Column& numeric_column(const Table& t, std::string_view name) {
  const std::size_t ci = t.column_index(name);
  const Column& c = t.columns[ci];
  if (!c.is_numeric())
    throw InputError(fmt::format("{}: column '{}' is text (first value '{}' at line {}), not numeric",
                                 t.source, name, c.levels.empty() ? "" : c.levels[0], t.line[0]));
  if (c.bad_row)
    throw InputError(fmt::format("{}: '{}' is not a number", t.where(*c.bad_row, ci), c.bad_text));
  return c;
}

std::vector<std::size_t> complete_rows(const Table& t, const std::vector<std::size_t>& columns,
                                       bool drop_missing, std::size_t* dropped) {
  std::vector<std::size_t> rows;
  rows.reserve(t.rows());
  std::size_t skipped = 0;
  for (std::size_t ci : columns) {
    const Column& c = t.columns[ci];
    if (c.is_numeric() && c.bad_row)
      throw InputError(fmt::format("{}: '{}' is not a number", t.where(*c.bad_row, ci), c.bad_text));
  }
  for (std::size_t r = 0; r < t.rows(); ++r) {
    bool ok = true;
    for (std::size_t ci : columns) {
      if (t.columns[ci].is_missing(r)) {
        if (!drop_missing)
          throw InputError(fmt::format("{}: missing value (empty or NA); use --drop-missing to skip such rows",
                                       t.where(r, ci)));
        ok = false;
        break;
      }
    }
    if (ok) rows.push_back(r);
    else ++skipped;
  }
  if (dropped) *dropped = skipped;
  return rows;
}

Grouping group_codes(const Table& t, std::size_t column, const std::vector<std::size_t>& rows) {
  const Column& c = t.columns[column];
  Grouping g;
  g.code.reserve(rows.size());
  if (!c.is_numeric() && c.missing == 0 && rows.size() == t.rows() &&
      (rows.empty() || (rows.front() == 0 && rows.back() == t.rows() - 1))) {
    // All rows in order: the reader's codes already number levels by first appearance.
    g.levels = c.levels;
    g.code = c.code;
    return g;
  }
  if (!c.is_numeric()) {
    // Renumber in order of first appearance among the selected rows.
    std::vector<std::uint32_t> remap(c.levels.size(), missing_code);
    for (std::size_t r : rows) {
      std::uint32_t k = c.code[r];
      if (k == missing_code) throw InputError(fmt::format("{}: missing group label", t.where(r, column)));
      if (remap[k] == missing_code) {
        remap[k] = static_cast<std::uint32_t>(g.levels.size());
        g.levels.push_back(c.levels[k]);
      }
      g.code.push_back(remap[k]);
    }
    return g;
  }
  std::unordered_map<double, std::uint32_t> seen;
  for (std::size_t r : rows) {
    if (c.is_missing(r)) throw InputError(fmt::format("{}: missing group label", t.where(r, column)));
    double v = c.value(r);
    auto [it, fresh] = seen.emplace(v, static_cast<std::uint32_t>(g.levels.size()));
    if (fresh) g.levels.push_back(fmt::format("{}", v));
    g.code.push_back(it->second);
  }
  return g;
}

}  // namespace mix::io
