#include "mix/io/csv.hpp"
#include "mix/io/output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <barrier>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <deque>
#include <exception>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <unordered_map>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mix/error.hpp"
#include "detail/memory.hpp"  // libmix/src: implementation header, not installed

namespace mix::io {
namespace {

using detail::advise_huge_pages;
using detail::reserve_huge;

__extension__ typedef __int128 int128;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A decimal number exactly as written: mantissa * 10^exponent.
bool is_comment_start(std::string_view s) {
  return !s.empty() && s[0] == '#' && !(s.size() > 1 && s[1] >= '0' && s[1] <= '9');
}

struct Decimal {
  std::int64_t mantissa = 0;
  int exponent = 0;
  int written = 0;  // digits written after the decimal point; -1 with an exponent
};

enum class Parsed { number, missing, text };

bool is_missing_token(std::string_view s) {
  if (s.empty()) return true;
  if (s[0] != 'N' && s[0] != 'n' && s[0] != '#') return false;  // what every token below starts with
  return s == "NA" || s == "na" || s == "N/A" || s == "n/a" || s == "NaN" ||
         s == "nan" || s == "NAN" || s == "#N/A";
}

// "inf", "-Infinity", ...: a number, though not one the reader accepts. A column of them
// is a numeric column with bad cells (an error naming the first when the column is
// used), not a text column of labels.
bool is_infinity_token(std::string_view s) {
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  auto lower_is = [&](std::string_view word) {
    if (s.size() != word.size()) return false;
    for (std::size_t i = 0; i < s.size(); ++i)
      if (std::tolower(static_cast<unsigned char>(s[i])) != word[i]) return false;
    return true;
  };
  return lower_is("inf") || lower_is("infinity");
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
  std::size_t i = 0;
  const std::size_t n = s.size();
  bool negative = false;
  if (i < n && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
  auto digit = [&](std::size_t k) { return static_cast<unsigned>(s[k] - '0') < 10u; };
  std::int64_t mant = 0;
  int digits = 0, exp = 0;
  // Integer part: leading zeros are not significant digits.
  const std::size_t int_begin = i;
  while (i < n && s[i] == '0') ++i;
  for (; i < n && digit(i); ++i) {
    if (digits < 18) {
      mant = mant * 10 + (s[i] - '0');
      ++digits;
    } else {
      overflow = true;
      ++exp;
    }
  }
  bool any = i > int_begin;
  int written = 0;
  if (i < n && s[i] == decimal) {
    ++i;
    const std::size_t frac_begin = i;
    if (mant == 0)
      for (; i < n && s[i] == '0'; ++i) --exp;  // leading zeros after the point
    for (; i < n && digit(i); ++i) {
      if (digits < 18) {
        mant = mant * 10 + (s[i] - '0');
        ++digits;
        --exp;
      } else {
        overflow = true;
      }
    }
    any = any || i > frac_begin;
    written = static_cast<int>(i - frac_begin);
  }
  if (!any) return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    written = -1;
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
  out.written = written;
  return true;
}

// Correctly rounded parse of a cell parse_decimal accepted; NaN when the value is
// outside the range of a double (from_chars reports overflow and underflow).
double to_double(std::string_view s, char decimal) {
  std::string tmp(s);
  if (decimal != '.') std::replace(tmp.begin(), tmp.end(), decimal, '.');
  if (!tmp.empty() && tmp[0] == '+') tmp.erase(0, 1);
  double v = kNaN;
  const auto r = std::from_chars(tmp.data(), tmp.data() + tmp.size(), v);
  if (r.ec != std::errc{} || r.ptr != tmp.data() + tmp.size()) return kNaN;
  return v;
}

// A decimal whose exponent is near a double's limits (|x| > ~1e290 or < ~1e-290) must
// be checked against them; the mantissa has at most 18 digits.
bool near_double_limits(const Decimal& d) { return d.mantissa != 0 && (d.exponent > 290 || d.exponent < -290); }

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
  double d;
  std::int64_t small;
  if (da == 0 && db == 0 && !__builtin_sub_overflow(a.mantissa, b.mantissa, &small)) {
    d = static_cast<double>(small);  // the common case (same decimals), rounded as the 128-bit path would
  } else {
    const int128 diff = int128(a.mantissa) * pow10_int(da) - int128(b.mantissa) * pow10_int(db);
    d = static_cast<double>(diff);
  }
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
  // Scans text[pos, end) with line numbers counted from `line`.
  Scanner(std::string_view text, const std::string& source, char delimiter, std::size_t pos,
          std::uint32_t line)
      : text_(text), source_(source), delim_(delimiter), pos_(pos), line_(line) {}

  // The text holds no quote character: records are split on a faster path.
  void set_plain(bool plain) { plain_ = plain; }
  bool plain() const { return plain_; }
  std::string_view text() const { return text_; }
  // A record that ended at `next` (the start of the next line) was read by the caller.
  void skip_record(std::size_t next) {
    pos_ = next;
    ++line_;
  }
  std::size_t pos() const { return pos_; }
  char delimiter() const { return delim_; }
  std::uint32_t line() const { return line_; }  // line number of the next unread line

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
    if (plain_) {
      // No quote in the text: the record is the line, split at every delimiter, each
      // field without a '\r' before its end (as the general loop below does).
      const char* const base = text_.data();
      const char* const end = base + text_.size();
      const char* p = base + pos_;
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (!eol) eol = end;
      auto field = [&](const char* b, const char* e) {
        if (e > b && e[-1] == '\r') --e;
        fields.emplace_back(b, static_cast<std::size_t>(e - b));
      };
      for (const char* q = p; q < eol; ++q)
        if (*q == delim_) {
          field(p, q);
          p = q + 1;
        }
      field(p, eol);
      pos_ = eol < end ? static_cast<std::size_t>(eol - base) + 1 : text_.size();
      ++line_;
      return true;
    }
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
  bool plain_ = false;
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

using Dict = std::unordered_map<std::string, std::uint32_t, Hash, std::equal_to<>>;

// Codes of a text column's levels in front of its dictionary: labels of at most 8
// bytes (the usual mix names) in an open-addressing table keyed by those bytes, so that
// a lookup is one multiply and one or two compares, with no pointer to follow; longer
// labels by a hash of their text into a direct-mapped cache of codes.
struct LevelCache {
  static constexpr std::size_t slots = 4096;  // longer labels: 40 collide in 256 slots, a collision is a map lookup
  std::array<std::uint32_t, slots> code;
  static constexpr std::size_t short_slots = 256, short_max = 128;  // at most half full
  std::array<std::uint64_t, short_slots> short_key{};
  std::array<std::uint32_t, short_slots> short_code;
  std::array<std::uint8_t, short_slots> short_len{};
  std::size_t short_used = 0;
  LevelCache() {
    code.fill(missing_code);
    short_code.fill(missing_code);
  }
  static std::size_t slot(const char* b, std::size_t n) {
    std::uint32_t h = 2166136261u;  // FNV-1a (Fowler, Noll, Vo)
    for (std::size_t i = 0; i < n; ++i) h = (h ^ static_cast<unsigned char>(b[i])) * 16777619u;
    return (h ^ (h >> 16)) & (slots - 1);
  }
  // The first n <= 8 bytes at b as a number (zero above them); `readable` bytes may be read.
  static std::uint64_t short_key_of(const char* b, std::size_t n, std::size_t readable) {
    std::uint64_t k = 0;
    if (readable >= 8) {
      std::memcpy(&k, b, 8);
      if (n < 8) k &= (std::uint64_t(1) << (8 * n)) - 1;
    } else {
      std::memcpy(&k, b, n);
    }
    return k;
  }
  static std::size_t short_slot(std::uint64_t k, std::size_t n) {
    return static_cast<std::size_t>(((k + n) * 0x9E3779B97F4A7C15ull) >> 56) & (short_slots - 1);
  }
  // The code of a short label, or missing_code when it is not in the table.
  std::uint32_t find_short(std::uint64_t k, std::size_t n) const {
    for (std::size_t i = short_slot(k, n);; i = (i + 1) & (short_slots - 1)) {
      if (short_code[i] == missing_code) return missing_code;
      if (short_key[i] == k && short_len[i] == n) return short_code[i];
    }
  }
  void add_short(std::uint64_t k, std::size_t n, std::uint32_t c) {
    if (short_used >= short_max) return;  // full: the dictionary answers
    std::size_t i = short_slot(k, n);
    while (short_code[i] != missing_code) i = (i + 1) & (short_slots - 1);
    short_key[i] = k;
    short_len[i] = static_cast<std::uint8_t>(n);
    short_code[i] = c;
    ++short_used;
  }
};

// The records of one stretch of the data: column arrays (row numbers in bad_row
// and line numbers relative to the stretch when it is not the first), the text
// columns' dictionaries, and each numeric column's centring reference.
struct Chunk {
  std::vector<Column> columns;
  // Per column: a cell could not be stored exactly as a deviation from the reference
  // (values of very different magnitude); the column is then parsed again uncentred.
  std::vector<char> lossy;
  std::vector<std::uint32_t> line;
  std::vector<Dict> dict;
  std::vector<std::optional<Decimal>> reference;
  std::uint32_t end_line = 0;  // the scanner's line number after the stretch
  std::size_t rows = 0;
};

// Where a stretch of a parallel parse writes its cells: row r at index base + r of
// the table's own arrays (already sized), at most `capacity` rows.
struct Slots {
  std::vector<double*> deviation;      // per column, null for text columns
  std::vector<std::uint32_t*> code;    // per column, null for numeric columns
  std::uint32_t* line = nullptr;
  std::size_t base = 0, capacity = 0;
};

void reserve_rows(Chunk& c, std::size_t rows) {
  for (auto& col : c.columns) {
    if (col.is_numeric()) reserve_huge(col.deviation, rows);
    if (col.has_codes()) reserve_huge(col.code, rows);
  }
  reserve_huge(c.line, rows);
}

// '\n' bytes in [b, e), eight at a time (exact zero-byte count of x ^ 0x0a..0a).
std::size_t count_newlines(const char* b, const char* e) {
  std::size_t n = 0;
  constexpr std::uint64_t nl = 0x0a0a0a0a0a0a0a0aull, low7 = 0x7f7f7f7f7f7f7f7full;
  for (; e - b >= 8; b += 8) {
    std::uint64_t v;
    std::memcpy(&v, b, 8);
    v ^= nl;
    const std::uint64_t t = ~(((v & low7) + low7) | v | low7);  // 0x80 where a byte of v is 0
    n += static_cast<std::size_t>(((t >> 7) * 0x0101010101010101ull) >> 56);  // bytes set (at most 8): no popcnt call
  }
  for (; b < e; ++b) n += *b == '\n';
  return n;
}

// Marks [p, p + bytes) to be faulted in now (MADV_POPULATE_WRITE, Linux 5.14), so
// that each thread of a parallel parse takes the page faults of its own slice.
void populate(const void* p, std::size_t bytes) {
#ifdef MADV_POPULATE_WRITE
  if (bytes == 0) return;
  const std::uintptr_t page = 4096;
  const auto b = reinterpret_cast<std::uintptr_t>(p) & ~(page - 1);
  const auto e = (reinterpret_cast<std::uintptr_t>(p) + bytes + page - 1) & ~(page - 1);
  ::madvise(reinterpret_cast<void*>(b), e - b, MADV_POPULATE_WRITE);  // best effort
#else
  (void)p;
  (void)bytes;
#endif
}

// Parses every record `scan` yields into `out` (its arrays, or `slots` when given).
void parse_records(Scanner& scan, Chunk& out, const std::string& source, char decimal, std::size_t unnamed,
                   const Slots* slots = nullptr) {
  const std::size_t ncol = out.columns.size();
  std::vector<std::string_view> fields;
  std::uint32_t line_no = 0;
  // one cache (about 20 KB) per column that holds text, made at its first text cell:
  // a wide file of numbers allocates none
  std::vector<std::unique_ptr<LevelCache>> cache(ncol);
  auto cache_of = [&](std::size_t ci) __attribute__((always_inline)) -> LevelCache& {
    if (!cache[ci]) [[unlikely]] cache[ci] = std::make_unique<LevelCache>();
    return *cache[ci];
  };
  Decimal d;
  bool overflow;
  std::size_t row = 0;
  out.lossy.resize(ncol, 0);
  auto put_deviation = [&](Column& c, std::size_t ci, double v) {
    if (slots) slots->deviation[ci][slots->base + row] = v;
    else c.deviation.push_back(v);
  };
  auto put_code = [&](Column& c, std::size_t ci, std::uint32_t k) {
    if (slots) slots->code[ci][slots->base + row] = k;
    else c.code.push_back(k);
  };
  // The code of a cell's text among the column's levels (a new level when unseen): a
  // cache hit inline, on the text's bytes (not a string_view object, whose two halves
  // stored and reloaded as one stall the store-to-load forwarding), else the dictionary.
  auto intern_slow = [&](Column& c, std::size_t ci, std::string_view s) -> std::uint32_t {
    auto& m = out.dict[ci];
    auto it = m.find(s);
    std::uint32_t code;
    if (it == m.end()) {
      code = static_cast<std::uint32_t>(c.levels.size());
      c.levels.emplace_back(s);
      m.emplace(std::string(s), code);
    } else {
      code = it->second;
    }
    LevelCache& lc = cache_of(ci);
    if (s.size() <= 8) lc.add_short(LevelCache::short_key_of(s.data(), s.size(), s.size()), s.size(), code);
    else lc.code[LevelCache::slot(s.data(), s.size())] = code;
    return code;
  };
  // `readable`: bytes that may be read from b (>= n; the fast path passes the rest of the text).
  auto intern = [&](Column& c, std::size_t ci, const char* b, std::size_t n, std::size_t readable)
                    __attribute__((always_inline)) {
    if (n <= 8) {
      const std::uint32_t k = cache_of(ci).find_short(LevelCache::short_key_of(b, n, readable), n);
      if (k != missing_code) return k;
      return intern_slow(c, ci, std::string_view(b, n));
    }
    const std::uint32_t cached = cache_of(ci).code[LevelCache::slot(b, n)];
    if (cached != missing_code) {
      const std::string& level = c.levels[cached];
      if (level.size() == n && std::memcmp(level.data(), b, n) == 0) return cached;
    }
    return intern_slow(c, ci, std::string_view(b, n));
  };
  // A number parse_decimal (or the fast path) accepted: the column's facts and the
  // cell's exact deviation from the reference.
  auto store_number = [&](Column& c, std::size_t ci, const Decimal& d, bool overflow, std::string_view s) {
    if ((overflow || near_double_limits(d)) && std::isnan(to_double(s, decimal)))
      throw InputError(fmt::format("{}:{}:{} (column '{}'): '{}' is outside the range of a double "
                                   "(magnitudes 4.9e-324 to 1.8e308)",
                                   source, line_no, c.index + 1, c.name, s));
    if (overflow) c.decimals = -1;
    else if (c.decimals >= 0 && -d.exponent > c.decimals) c.decimals = -d.exponent;
    if (d.written != c.text_decimals) c.text_decimals = c.text_decimals == Column::no_text_decimals ? d.written : -1;
    auto& ref = out.reference[ci];
    if (!ref) {
      ref = d;
      c.offset = to_double(s, decimal);
      put_deviation(c, ci, 0.0);
      return;
    }
    std::optional<double> dev;
    if (!overflow) dev = exact_difference(d, *ref);
    const double v = dev ? *dev : to_double(s, decimal) - c.offset;
    // A value far smaller than the reference cancels in offset + deviation: check
    // it against its own correctly rounded parse and, if it is lost, flag the column.
    const double x = c.offset + v;
    if (!out.lossy[ci] && (!dev || std::fabs(x) < 0x1p-20 * std::fabs(c.offset))) {
      const double exact = to_double(s, decimal);
      if (!(std::fabs(x - exact) <= 0x1p-44 * std::fabs(exact))) out.lossy[ci] = 1;
    }
    put_deviation(c, ci, v);
  };
  // The fast path for the common record of a quote-free file: every field present,
  // numbers as [-]digits[.digits] (at most 18 digits), text without surrounding blanks
  // and not a missing token, '\n' (or "\r\n" after a number) at the end. It reads
  // the record once, byte by byte, and stores what the general path would; any other
  // record (a comment, a blank, a missing cell, an exponent, quotes, extra fields...)
  // is left to the general path, which also reports errors.
  struct FastCell {
    const char* b;
    const char* e;
    Decimal d;
  };
  std::vector<FastCell> fast(ncol);
  const bool fast_ok = scan.plain() && ncol > 0;
  const std::string_view all = scan.text();
  const char* const text_end = all.data() + all.size();
  // The record's line number: in a parallel stretch's slots, or appended.
  auto record_line = [&](std::uint32_t line) {
    if (slots) {
      if (row >= slots->capacity) throw std::logic_error("csv: more records than lines in a stretch");
      slots->line[slots->base + row] = line;
    } else {
      out.line.push_back(line);
    }
  };
  auto fast_record = [&](char dl) -> bool {
    const char* q = all.data() + scan.pos();
    if (q >= text_end || *q == '#') return false;
    for (std::size_t ci = 0; ci < ncol; ++ci) {
      const bool last = ci + 1 == ncol;
      const char* b = q;
      FastCell& fc = fast[ci];
      if (out.columns[ci].is_numeric()) {
        bool negative = false;
        if (q < text_end && *q == '-') {
          negative = true;
          ++q;
        }
        std::uint64_t mant = 0;
        int digits = 0, frac = 0;
        while (q < text_end && static_cast<unsigned>(*q - '0') < 10u) {
          mant = mant * 10 + static_cast<unsigned>(*q - '0');
          ++digits;
          ++q;
        }
        if (q < text_end && *q == decimal) {
          ++q;
          const char* f = q;
          while (q < text_end && static_cast<unsigned>(*q - '0') < 10u) {
            mant = mant * 10 + static_cast<unsigned>(*q - '0');
            ++q;
          }
          frac = static_cast<int>(q - f);
          digits += frac;
        }
        if (digits == 0 || digits > 18) return false;
        fc.e = q;
        if (!last) {
          if (q >= text_end || *q != dl) return false;
        } else if (q < text_end && *q == '\r') {
          if (q + 1 >= text_end || q[1] != '\n') return false;
          ++q;
        } else if (q < text_end && *q != '\n') {
          return false;
        }
        const std::int64_t m = static_cast<std::int64_t>(mant);
        fc.d.mantissa = negative ? -m : m;
        fc.d.exponent = mant == 0 ? 0 : -frac;
        fc.d.written = frac;
      } else {
        while (q < text_end && *q != dl && *q != '\n') ++q;
        fc.e = q;
        if (q == b || *b == ' ' || *b == '\t' || q[-1] == ' ' || q[-1] == '\t' || q[-1] == '\r') return false;
        if (last ? (q < text_end && *q != '\n') : (q >= text_end || *q != dl)) return false;
        if (is_missing_token(std::string_view(b, static_cast<std::size_t>(q - b)))) return false;
      }
      fc.b = b;
      ++q;  // past the delimiter or the line break
    }
    line_no = scan.line();
    record_line(line_no);
    for (std::size_t ci = 0; ci < ncol; ++ci) {
      Column& c = out.columns[ci];
      const FastCell& fc = fast[ci];
      if (c.has_codes())
        put_code(c, ci, intern(c, ci, fc.b, static_cast<std::size_t>(fc.e - fc.b), static_cast<std::size_t>(text_end - fc.b)));
      if (!c.is_numeric()) continue;
      // The common cell, inline: written with the reference's decimals, which the column
      // already has, and not close to cancelling against the offset. It stores what
      // store_number would (the same exact_difference), with nothing else to update.
      const auto& ref = out.reference[ci];
      const int w = fc.d.written;
      if (ref && fc.d.exponent == ref->exponent && fc.d.mantissa != 0 && w == c.text_decimals &&
          (c.decimals < 0 || w <= c.decimals) && !out.lossy[ci]) {
        const double diff = static_cast<double>(fc.d.mantissa - ref->mantissa);
        const double v = fc.d.exponent == 0 ? diff : diff / kPow10[-fc.d.exponent];
        if (!(std::fabs(c.offset + v) < 0x1p-20 * std::fabs(c.offset))) {
          put_deviation(c, ci, v);
          continue;
        }
      }
      store_number(c, ci, fc.d, false, std::string_view(fc.b, static_cast<std::size_t>(fc.e - fc.b)));
    }
    scan.skip_record(std::min(static_cast<std::size_t>(q - all.data()), all.size()));
    ++row;
    return true;
  };
  const char dl = scan.delimiter();
  for (;;) {
    if (fast_ok && fast_record(dl)) continue;
    if (!scan.next(fields, line_no)) break;
    if (fields.size() != ncol) {
      // Fields past the named columns (a lone trailing delimiter, or the columns of
      // empty trailing header fields) are tolerated when they are empty.
      if (fields.size() < ncol || fields.size() > ncol + std::max<std::size_t>(1, unnamed))
        throw InputError(fmt::format("{}:{}: {} fields, but the header has {} columns", source,
                                     line_no, fields.size(), ncol + unnamed));
      for (std::size_t k = ncol; k < fields.size(); ++k)
        if (!trim(fields[k]).empty()) {
          if (unnamed == 0)
            throw InputError(fmt::format("{}:{}: {} fields, but the header has {} columns", source, line_no,
                                         fields.size(), ncol));
          throw InputError(fmt::format("{}:{}:{}: '{}' under a header field that is empty (name the column)",
                                       source, line_no, k + 1, trim(fields[k])));
        }
    }
    record_line(line_no);
    for (std::size_t ci = 0; ci < ncol; ++ci) {
      Column& c = out.columns[ci];
      std::string_view s = trim(fields[ci]);
      if (is_missing_token(s)) {
        ++c.missing;
        if (c.is_numeric()) put_deviation(c, ci, kNaN);
        if (c.has_codes()) put_code(c, ci, missing_code);
        continue;
      }
      if (c.spelled) put_code(c, ci, intern(c, ci, s.data(), s.size(), s.size()));
      if (c.is_numeric()) {
        if (!parse_decimal(s, decimal, d, overflow)) {
          if (!c.bad_row) {
            c.bad_row = row;
            c.bad_text = std::string(s);
          }
          ++c.bad_count;
          put_deviation(c, ci, kNaN);
          continue;
        }
        store_number(c, ci, d, overflow, s);
      } else {
        put_code(c, ci, intern(c, ci, s.data(), s.size(), s.size()));
      }
    }
    ++row;
  }
  out.end_line = scan.line();
  out.rows = row;
}

// Folds the facts of a later stretch (whose cells are already in place, from row
// `base` of `into`'s arrays) into `into`: counts, the first bad cell, decimals, and
// its text codes renumbered into `into`'s levels (first appearance in the file).
void merge_stretch(Chunk& into, Chunk& part, std::size_t base) {
  for (std::size_t ci = 0; ci < into.columns.size(); ++ci) {
    Column& c = into.columns[ci];
    Column& p = part.columns[ci];
    c.missing += p.missing;
    if (ci < part.lossy.size() && part.lossy[ci]) into.lossy[ci] = 1;
    if (c.is_numeric()) {
      if (!c.bad_row && p.bad_row) {
        c.bad_row = base + *p.bad_row;
        c.bad_text = std::move(p.bad_text);
      }
      c.bad_count += p.bad_count;
      c.decimals = (c.decimals < 0 || p.decimals < 0) ? -1 : std::max(c.decimals, p.decimals);
      if (c.text_decimals == Column::no_text_decimals) c.text_decimals = p.text_decimals;
      else if (p.text_decimals != Column::no_text_decimals && p.text_decimals != c.text_decimals) c.text_decimals = -1;
      if (!c.spelled) continue;
    }
    std::vector<std::uint32_t> remap(p.levels.size());
    bool identity = true;
    for (std::size_t k = 0; k < p.levels.size(); ++k) {
      auto it = into.dict[ci].find(p.levels[k]);
      if (it != into.dict[ci].end()) {
        remap[k] = it->second;
      } else {
        remap[k] = static_cast<std::uint32_t>(c.levels.size());
        c.levels.push_back(p.levels[k]);
        into.dict[ci].emplace(p.levels[k], remap[k]);
      }
      identity = identity && remap[k] == k;
    }
    if (identity) continue;
    std::uint32_t* code = c.code.data() + base;
    for (std::size_t r = 0; r < part.rows; ++r)
      if (code[r] != missing_code) code[r] = remap[code[r]];
  }
}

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
  if (is_numeric() && !spelled) {
    if (is_missing(row)) return std::string();
    const double v = value(row);
    if (text_decimals >= 0 && text_decimals <= 17 && std::fabs(v) < 1e15) return fmt::format("{:.{}f}", v, text_decimals);
    return fmt::format("{}", v);
  }
  return code[row] == missing_code ? std::string() : levels[code[row]];
}

std::optional<std::size_t> Table::find(std::string_view name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i].name == name) return i;
  // Without regard to case, when exactly one column matches so.
  std::optional<std::size_t> found;
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (iequals(columns[i].name, name)) {
      if (found) return std::nullopt;
      found = i;
    }
  return found;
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
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw IoError(fmt::format("{}: is a directory, not a file", path));
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw IoError(fmt::format("{}: cannot open file ({})", path, std::strerror(errno)));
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
  if (bad) throw IoError(fmt::format("{}: read error ({})", path, std::strerror(errno)));
  return s;
}

Table read_csv_file(const std::string& path, const CsvOptions& options) {
  if (path != "-") {
    // A regular file of 4 MiB or more is mapped (its page-cache pages, read ahead and
    // mapped at once): fresh anonymous memory is the expensive part of a large read on
    // the virtual machines this was timed on (each new page is zeroed, and one the host
    // has reclaimed costs about 1 ms per MiB), where the mapping of 26 MB costs 3 ms.
    // Smaller files, and files that cannot be mapped, are read into a buffer.
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw IoError(fmt::format("{}: cannot open file ({})", path, std::strerror(errno)));
    struct Close {
      int fd;
      ~Close() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    const bool stated = ::fstat(fd, &st) == 0;
    if (stated && S_ISDIR(st.st_mode)) throw IoError(fmt::format("{}: is a directory, not a file", path));
    if (stated && S_ISREG(st.st_mode) && st.st_size > 0) {
      const std::size_t size = static_cast<std::size_t>(st.st_size);
      if (size >= (std::size_t(4) << 20)) {
        int flags = MAP_PRIVATE;
#ifdef MAP_POPULATE
        flags |= MAP_POPULATE;
#endif
        void* map = ::mmap(nullptr, size, PROT_READ, flags, fd, 0);
        if (map != MAP_FAILED) {
          struct Unmap {
            void* p;
            std::size_t n;
            ~Unmap() { ::munmap(p, n); }
          } unmap{map, size};
          return read_csv(std::string_view(static_cast<const char*>(map), size), path, options);
        }
      }
      constexpr std::size_t huge = std::size_t(1) << 21;
      const std::size_t capacity = (size + huge - 1) / huge * huge;
      struct Free {
        void operator()(char* p) const { std::free(p); }
      };
      std::unique_ptr<char, Free> buf(static_cast<char*>(
          size >= 2 * huge ? std::aligned_alloc(huge, capacity) : std::malloc(size)));
      if (!buf) throw IoError(fmt::format("{}: not enough memory to read the file", path));
      advise_huge_pages(buf.get(), size >= 2 * huge ? capacity : 0);
      std::size_t got = 0;
      while (got < size) {
        const ssize_t r = ::read(fd, buf.get() + got, size - got);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) throw IoError(fmt::format("{}: read error ({})", path, std::strerror(errno)));
        if (r == 0) break;
        got += static_cast<std::size_t>(r);
      }
      return read_csv(std::string_view(buf.get(), got), path, options);
    }
  }
  std::string text = read_file(path);
  return read_csv(text, path == "-" ? std::string("<stdin>") : path, options);
}

namespace {

// Strips a UTF-8 byte-order mark and checks the separators.
std::string_view prepare_text(std::string_view text, const CsvOptions& options) {
  if (options.decimal != '.' && options.decimal != ',')
    throw InputError(fmt::format("decimal separator must be '.' or ',', not '{}'", options.decimal));
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);
  return text;
}

// The header row: one column per named field. Empty fields at the end of the header
// (a spreadsheet's "mix,rut_mm,,") are dropped, their number returned: their cells
// must be empty too (parse_records checks).
std::size_t read_header(Scanner& scan, Table& t, const std::string& source) {
  std::vector<std::string_view> fields;
  std::uint32_t line_no = 0;
  if (!scan.next(fields, line_no)) throw InputError(fmt::format("{}: no header row (the file is empty)", source));
  std::size_t named = fields.size();
  while (named > 1 && trim(fields[named - 1]).empty()) --named;
  // Field of each name seen so far: a hash lookup per field, so that a header of a
  // million columns is checked in linear time (a scan of the previous names was quadratic).
  std::unordered_map<std::string_view, std::size_t> field_of;
  field_of.reserve(named);
  for (std::size_t i = 0; i < named; ++i) {
    const std::string_view name_view = trim(fields[i]);
    if (name_view.empty())
      throw InputError(fmt::format("{}:{}: header field {} is empty", source, line_no, i + 1));
    if (auto [it, fresh] = field_of.emplace(name_view, i); !fresh)
      throw InputError(fmt::format("{}:{}: duplicate column '{}' (fields {} and {})", source, line_no, name_view,
                                   it->second + 1, i + 1));
    Column c;
    c.name = std::string(name_view);
    c.index = i;
    t.columns.push_back(std::move(c));
  }
  return fields.size() - named;
}

// A whole number written with leading zeros ("007", "-01"): a label, not a quantity.
bool leading_zeros(std::string_view s) {
  if (!s.empty() && (s.front() == '+' || s.front() == '-')) s.remove_prefix(1);
  return s.size() >= 2 && s[0] == '0' && s[1] >= '0' && s[1] <= '9';
}

// Pass 1: each column's kind from the first rows, and each numeric column's centring
// reference from its first number (every stretch of a parallel parse must centre on
// the same one). A numeric column of numbers written as labels also keeps each cell's
// text (Column::spelled): numbers with leading zeros ("007"), or two cells that read as
// the same number written differently ("5.1" and "5.10").
void decide_kinds(Scanner probe, Table& t, Chunk& main, char decimal) {
  const std::size_t ncol = t.columns.size();
  std::vector<std::string_view> fields;
  std::uint32_t line_no = 0;
  std::vector<std::size_t> numeric(ncol, 0), present(ncol, 0);
  std::vector<double> first(ncol, 0.0);
  std::vector<char> label(ncol, 0);
  std::vector<std::unordered_map<double, std::string_view>> spelling(ncol);  // a few distinct values per column
  Decimal d;
  bool overflow;
  for (int r = 0; r < 2000 && probe.next(fields, line_no); ++r) {
    for (std::size_t c = 0; c < std::min(ncol, fields.size()); ++c) {
      std::string_view s = trim(fields[c]);
      if (is_missing_token(s)) continue;
      ++present[c];
      const bool number = parse_decimal(s, decimal, d, overflow);
      numeric[c] += number || is_infinity_token(s);
      if (number && !main.reference[c]) {
        main.reference[c] = d;
        first[c] = to_double(s, decimal);
      }
      if (number && !label[c]) {
        if (leading_zeros(s)) {
          label[c] = 1;
        } else if (spelling[c].size() < 64) {
          const auto [it, fresh] = spelling[c].emplace(to_double(s, decimal), s);
          if (!fresh && it->second != s) label[c] = 1;
        }
      }
    }
  }
  for (std::size_t c = 0; c < ncol; ++c) {
    Column& col = t.columns[c];
    col.kind = (present[c] == 0 || 2 * numeric[c] > present[c]) ? ColumnKind::numeric : ColumnKind::text;
    col.spelled = col.is_numeric() && label[c];
    if (col.is_numeric()) col.offset = main.reference[c] ? first[c] : 0.0;
    else main.reference[c].reset();
  }
}

// Pass 2 on `nchunk` threads, each parsing a stretch of the data split at line starts.
// False (and `main` reset for a serial parse) when any stretch failed.
bool parse_parallel(std::string_view text, const Table& t, const Scanner& scan, Chunk& main,
                    const std::vector<Column>& blank, std::size_t nchunk, std::size_t data_begin,
                    std::size_t unnamed, const std::string& source, const CsvOptions& options) {
  const std::size_t ncol = main.columns.size();
  const std::size_t data_bytes = text.size() - data_begin;
  // Stretches [bound[i], bound[i+1]) start at line starts. Each thread counts the
  // lines of its stretch (a bound on its records: no quotes); the table's arrays
  // are then sized once, each thread faults in and fills its own slice, and the
  // slices are closed up where comment or blank lines left gaps.
  std::vector<std::size_t> bound(nchunk + 1);
  bound[0] = data_begin;
  bound[nchunk] = text.size();
  for (std::size_t i = 1; i < nchunk; ++i) {
    const std::size_t nl = text.find('\n', std::max(bound[i - 1], data_begin + data_bytes * i / nchunk));
    bound[i] = nl == std::string_view::npos ? text.size() : nl + 1;
  }
  std::vector<std::size_t> newlines(nchunk), base(nchunk + 1, 0);
  std::vector<Chunk> part(nchunk);
  std::vector<Slots> slots(nchunk);
  std::vector<std::exception_ptr> error(nchunk);
  std::atomic<bool> failed{false};
  std::barrier sync(static_cast<std::ptrdiff_t>(nchunk));
  auto slice = [&](std::size_t i, const void* data, std::size_t size) {
    populate(static_cast<const char*>(data) + base[i] * size, (base[i + 1] - base[i]) * size);
  };
  auto work = [&](std::size_t i) {
    newlines[i] = count_newlines(text.data() + bound[i], text.data() + bound[i + 1]);
    sync.arrive_and_wait();  // every count known
    if (i == 0) {
      try {
        for (std::size_t k = 0; k < nchunk; ++k) {
          // A last record without a line break ends the text.
          const bool open_end = bound[k + 1] == text.size() && bound[k + 1] > bound[k] && text.back() != '\n';
          base[k + 1] = base[k] + newlines[k] + (open_end ? 1 : 0);
        }
        reserve_rows(main, base[nchunk]);
      } catch (...) {
        error[0] = std::current_exception();
        failed = true;
      }
    }
    sync.arrive_and_wait();  // storage reserved, not touched
    if (!failed) {
      for (const auto& c : main.columns) {
        if (c.is_numeric()) slice(i, c.deviation.data(), sizeof(double));
        if (c.has_codes()) slice(i, c.code.data(), sizeof(std::uint32_t));
      }
      slice(i, main.line.data(), sizeof(std::uint32_t));
    }
    sync.arrive_and_wait();  // pages faulted in, each slice by its thread
    if (!failed) {
      // The arrays sized (and so zero-filled) by the threads in turn: array j by thread
      // j % nchunk, the line numbers by the last.
      try {
        std::size_t j = 0;
        for (auto& c : main.columns) {
          if (c.is_numeric() && j++ % nchunk == i) c.deviation.resize(base[nchunk]);
          if (c.has_codes() && j++ % nchunk == i) c.code.resize(base[nchunk]);
        }
        if (i == nchunk - 1) main.line.resize(base[nchunk]);
      } catch (...) {
        error[i] = std::current_exception();
        failed = true;
      }
    }
    sync.arrive_and_wait();  // arrays sized
    if (failed) return;
    try {
      Chunk& out = part[i];
      out.columns = blank;
      out.reference = main.reference;
      out.dict.resize(ncol);
      Slots& sl = slots[i];
      sl.base = base[i];
      sl.capacity = base[i + 1] - base[i];
      sl.line = main.line.data();
      sl.deviation.assign(ncol, nullptr);
      sl.code.assign(ncol, nullptr);
      for (std::size_t c = 0; c < ncol; ++c) {
        if (main.columns[c].is_numeric()) sl.deviation[c] = main.columns[c].deviation.data();
        if (main.columns[c].has_codes()) sl.code[c] = main.columns[c].code.data();
      }
      // Line numbers: the stretch's first line is 1 + the newlines before it.
      std::size_t before = scan.line();
      for (std::size_t k = 0; k < i; ++k) before += newlines[k];
      Scanner sc(text.substr(0, bound[i + 1]), source, t.delimiter, bound[i], static_cast<std::uint32_t>(before));
      sc.set_plain(true);
      parse_records(sc, out, source, options.decimal, unnamed, &sl);
    } catch (...) {
      error[i] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t i = 1; i < nchunk; ++i) {
    try {
      pool.emplace_back(work, i);
    } catch (...) {
      failed = true;          // no thread: parse serially below
      sync.arrive_and_drop();  // stand in for the missing participant
    }
  }
  work(0);
  for (auto& th : pool) th.join();
  const bool ok = !failed && std::none_of(error.begin(), error.end(), [](const auto& e) { return bool(e); });
  if (ok) {
    // Stretch 0 is the table's start; later ones close up their gaps and fold in.
    std::size_t rows = 0;
    for (std::size_t i = 0; i < nchunk; ++i) {
      if (rows != base[i]) {  // move the stretch down onto the end of the previous one
        const std::size_t n = part[i].rows;
        for (auto& c : main.columns) {
          if (c.is_numeric()) std::copy_n(c.deviation.begin() + base[i], n, c.deviation.begin() + rows);
          if (c.has_codes()) std::copy_n(c.code.begin() + base[i], n, c.code.begin() + rows);
        }
        std::copy_n(main.line.begin() + base[i], n, main.line.begin() + rows);
      }
      if (i == 0) {
        // Its facts are the table's: move them in, keeping the arrays.
        for (std::size_t c = 0; c < ncol; ++c) {
          Column& dst = main.columns[c];
          Column& src = part[0].columns[c];
          dst.offset = src.offset;
          dst.decimals = src.decimals;
          dst.text_decimals = src.text_decimals;
          dst.bad_row = src.bad_row;
          dst.bad_text = std::move(src.bad_text);
          dst.bad_count = src.bad_count;
          dst.levels = std::move(src.levels);
          dst.missing = src.missing;
        }
        main.dict = std::move(part[0].dict);
        main.lossy = std::move(part[0].lossy);
      } else {
        merge_stretch(main, part[i], rows);
      }
      rows += part[i].rows;
      part[i] = Chunk();
    }
    for (auto& c : main.columns) {
      if (c.is_numeric()) c.deviation.resize(rows);
      if (c.has_codes()) c.code.resize(rows);
    }
    main.line.resize(rows);
  } else {
    // Any error: parse again in one pass, which reports the first error with its line.
    Chunk serial;
    serial.columns = blank;
    serial.reference = std::move(main.reference);
    serial.dict.resize(ncol);
    main = std::move(serial);
    return false;
  }
  return true;
}

// Values of very different magnitude in a column: parse once more with those
// columns uncentred (reference 0), where every cell is its own rounded value.
void reparse_uncentred(const Scanner& data_start, Chunk& main, const std::vector<Column>& blank, bool unquoted,
                       std::size_t estimate, std::size_t unnamed, const std::string& source, char decimal) {
  Chunk again;
  again.columns = blank;
  again.reference = main.reference;
  for (std::size_t c = 0; c < blank.size(); ++c) {
    if (!main.lossy[c]) continue;
    again.reference[c] = Decimal{};
    again.columns[c].offset = 0.0;
  }
  again.dict.resize(blank.size());
  reserve_rows(again, estimate);
  Scanner rescan = data_start;
  rescan.set_plain(unquoted);
  parse_records(rescan, again, source, decimal, unnamed);
  main = std::move(again);
}

std::uint32_t line_of(std::string_view text, std::size_t offset) {
  return static_cast<std::uint32_t>(1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

// Windows-1252 (what Excel saves as "CSV" on Western-European Windows) to UTF-8; an
// InputError at a byte that code page leaves undefined (0x81, 0x8D, 0x8F, 0x90, 0x9D).
std::string cp1252_to_utf8(std::string_view text, const std::string& source, std::size_t first_bad) {
  static constexpr std::uint16_t high[32] = {
      0x20AC, 0, 0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021, 0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0, 0x017D, 0,
      0, 0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014, 0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0, 0x017E, 0x0178};
  std::string out;
  out.reserve(text.size() + text.size() / 8);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += static_cast<char>(c);
      continue;
    }
    const std::uint32_t u = c < 0xA0 ? high[c - 0x80] : c;
    if (u == 0)
      throw InputError(fmt::format("{}:{}: not UTF-8 (byte 0x{:02X} at line {}) and not Windows-1252 either "
                                   "(byte 0x{:02X} at line {}); save the file as CSV UTF-8",
                                   source, line_of(text, first_bad), static_cast<unsigned char>(text[first_bad]),
                                   line_of(text, first_bad), c, line_of(text, i)));
    if (u < 0x800) {
      out += static_cast<char>(0xC0 | (u >> 6));
    } else {
      out += static_cast<char>(0xE0 | (u >> 12));
      out += static_cast<char>(0x80 | ((u >> 6) & 0x3F));
    }
    out += static_cast<char>(0x80 | (u & 0x3F));
  }
  return out;
}

// With ';' between fields, the numbers of the first lines say which decimal separator
// the file uses: ',' when more cells read as numbers with a comma than with a point.
char detect_decimal(std::string_view text, const std::string& source, char delimiter) {
  Scanner scan(text, source, delimiter);
  std::vector<std::string_view> fields;
  std::uint32_t line_no = 0;
  std::size_t comma = 0, point = 0;
  Decimal d;
  bool overflow;
  scan.next(fields, line_no);  // the header
  for (int r = 0; r < 200 && scan.next(fields, line_no); ++r)
    for (std::string_view f : fields) {
      f = trim(f);
      if (f.find(',') != std::string_view::npos && parse_decimal(f, ',', d, overflow)) ++comma;
      else if (f.find('.') != std::string_view::npos && parse_decimal(f, '.', d, overflow)) ++point;
    }
  return comma > point ? ',' : '.';
}

}  // namespace

Table read_csv(std::string_view text, const std::string& source, const CsvOptions& given) {
  if (text.size() >= 2 && ((static_cast<unsigned char>(text[0]) == 0xFF && static_cast<unsigned char>(text[1]) == 0xFE) ||
                           (static_cast<unsigned char>(text[0]) == 0xFE && static_cast<unsigned char>(text[1]) == 0xFF)))
    throw InputError(fmt::format("{}: the file is UTF-16 (Excel's \"Unicode Text\"), not CSV text; save it as CSV UTF-8",
                                 source));
  if (const auto bad = first_invalid_utf8(given.encoding_checked ? std::string_view() : text)) {
    const std::string converted = cp1252_to_utf8(text, source, *bad);
    CsvOptions again = given;
    again.encoding_checked = true;
    Table t = read_csv(converted, source, again);
    t.notes.insert(t.notes.begin(),
                   fmt::format("{}: not UTF-8 (byte 0x{:02X} at line {}): read as Windows-1252 and converted to UTF-8",
                               source, static_cast<unsigned char>(text[*bad]), line_of(text, *bad)));
    return t;
  }
  CsvOptions options = given;
  text = prepare_text(text, options);
  Table t;
  t.source = source;
  t.delimiter = options.delimiter ? options.delimiter : detect_delimiter(text, options.decimal);
  if (options.detect_decimal && t.delimiter == ';') {
    options.decimal = detect_decimal(text, source, t.delimiter);
    t.notes.push_back(fmt::format("{}: fields separated by ';', decimal separator '{}' (detected)", source,
                                  options.decimal));
  }
  if (t.delimiter == options.decimal)
    throw InputError(fmt::format("{}: delimiter and decimal separator are both '{}'", source,
                                 options.decimal));
  Scanner scan(text, source, t.delimiter);
  const std::size_t unnamed = read_header(scan, t, source);
  const std::size_t ncol = t.columns.size();
  const Scanner data_start = scan;

  Chunk main;
  main.reference.resize(ncol);
  main.dict.resize(ncol);
  decide_kinds(scan, t, main, options.decimal);
  main.columns = std::move(t.columns);
  const std::vector<Column> blank = main.columns;  // metadata only, no cells yet

  // Pass 2: parse everything, in `nchunk` stretches on as many threads when the data
  // is large, holds no quote (a quoted field may span lines) and every numeric
  // column's reference is known.
  const std::size_t data_begin = scan.pos(), data_bytes = text.size() - data_begin;
  const bool unquoted = std::memchr(text.data() + data_begin, '"', data_bytes) == nullptr;
  std::size_t nchunk = 1;
  if (options.threads != 1 && data_bytes >= options.parallel_min_bytes && data_bytes > 0) {
    const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
    nchunk = options.threads ? options.threads
                             : std::min<std::size_t>({hw, 8, std::max<std::size_t>(1, data_bytes >> 20)});
    bool references = true;
    for (std::size_t c = 0; c < ncol; ++c)
      if (main.columns[c].is_numeric() && !main.reference[c]) references = false;
    if (!references || !unquoted) nchunk = 1;
  }
  const std::size_t estimate = std::max<std::size_t>(16, text.size() / std::max<std::size_t>(1, 6 * ncol));
  if (nchunk > 1 && !parse_parallel(text, t, scan, main, blank, nchunk, data_begin, unnamed, source, options))
    nchunk = 1;
  if (nchunk == 1) {
    reserve_rows(main, estimate);
    scan.set_plain(unquoted);
    parse_records(scan, main, source, options.decimal, unnamed);
  }
  if (std::any_of(main.lossy.begin(), main.lossy.end(), [](char l) { return l != 0; })) {
    reparse_uncentred(data_start, main, blank, unquoted, estimate, unnamed, source, options.decimal);
    nchunk = 1;
  }
  t.columns = std::move(main.columns);
  t.line = std::move(main.line);
  t.parse_chunks = nchunk;
  if (t.rows() == 0) throw InputError(fmt::format("{}: header but no data rows", source));
  return t;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

namespace {
std::string not_a_number(std::string_view cell) {
  std::string_view v = cell;
  if (!v.empty() && (v.front() == '+' || v.front() == '-')) v.remove_prefix(1);
  if (iequals(v, "inf") || iequals(v, "infinity"))
    return fmt::format("'{}' is not a finite number (infinite values are not accepted)", cell);
  return fmt::format("'{}' is not a number", cell);
}
}  // namespace

const Column& numeric_column(const Table& t, std::string_view name) {
  const std::size_t ci = t.column_index(name);
  const Column& c = t.columns[ci];
  if (!c.is_numeric()) {
    // The column was typed as text because most of its first cells are not numbers:
    // name the first such cell, and say how many there are when some cells are numbers.
    std::size_t present = 0, text_cells = 0, first = 0, first_present = 0;
    Decimal d;
    bool overflow;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (c.code[r] == missing_code) continue;
      if (present++ == 0) first_present = r;
      const std::string& cell = c.levels[c.code[r]];
      if (parse_decimal(cell, '.', d, overflow) || parse_decimal(cell, ',', d, overflow)) continue;
      if (text_cells++ == 0) first = r;
    }
    if (present == 0) throw InputError(fmt::format("{}: column '{}' has no values", t.source, name));
    // Every cell reads as a number with one decimal mark or the other, but not with
    // the file's: name the first (found by fuzz_csv: `first` was a missing cell).
    if (text_cells == 0)
      throw InputError(fmt::format("{}: {} with this file's decimal mark (the column's numbers use the other one)",
                                   t.where(first_present, ci), not_a_number(c.levels[c.code[first_present]])));
    const std::string& cell = c.levels[c.code[first]];
    if (text_cells == present)
      throw InputError(fmt::format("{}: column '{}' is text ('{}'), not numeric", t.where(first, ci), name, cell));
    throw InputError(fmt::format("{}: {} (non-numeric cells in the column: {} of {})", t.where(first, ci),
                                 not_a_number(cell), text_cells, present));
  }
  if (c.bad_row) throw InputError(fmt::format("{}: {}", t.where(*c.bad_row, ci), not_a_number(c.bad_text)));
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
  const bool none_missing =
      std::all_of(columns.begin(), columns.end(), [&](std::size_t ci) { return t.columns[ci].missing == 0; });
  if (none_missing) {  // every row (the column counts of missing cells are exact)
    rows.resize(t.rows());
    for (std::size_t r = 0; r < rows.size(); ++r) rows[r] = r;
    if (dropped) *dropped = 0;
    return rows;
  }
  for (std::size_t r = 0; r < t.rows(); ++r) {
    bool ok = true;
    for (std::size_t ci : columns) {
      if (t.columns[ci].is_missing(r)) {
        if (!drop_missing)
          throw InputError(fmt::format("{}: missing value (empty or NA); set drop_missing to skip such rows",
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
  if (c.has_codes() && c.missing == 0 && rows.size() == t.rows() &&
      (rows.empty() || (rows.front() == 0 && rows.back() == t.rows() - 1))) {
    // All rows in order: the reader's codes already number levels by first appearance.
    g.levels = c.levels;
    g.code = c.code;
    return g;
  }
  if (c.has_codes()) {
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
    if (fresh) g.levels.push_back(c.text(r));
    g.code.push_back(it->second);
  }
  return g;
}

}  // namespace mix::io
