// Fuzz target: the CSV reader (mix::io::read_csv) with the delimiter and decimal
// options taken from the input's first byte. Every input is parsed in one pass and
// again split over 2-7 threads (parallel_min_bytes = 0, so even small inputs take the
// parallel path when they hold no quote): both must give the same table, cell for
// cell, or the same error. Any other exception than mix::Error is a finding.
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_input.hpp"
#include "mix/error.hpp"
#include "mix/io/csv.hpp"

namespace {

[[noreturn]] void mismatch(const char* what, std::size_t col = 0, std::size_t row = 0) {
  std::fprintf(stderr, "fuzz_csv: one-pass and parallel parse differ: %s (column %zu, row %zu)\n", what, col, row);
  std::abort();
}

bool same_double(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void compare(const mix::io::Table& a, const mix::io::Table& b) {
  if (a.columns.size() != b.columns.size()) mismatch("column count");
  if (a.line != b.line) mismatch("row line numbers");
  if (a.delimiter != b.delimiter) mismatch("delimiter");
  for (std::size_t c = 0; c < a.columns.size(); ++c) {
    const auto& x = a.columns[c];
    const auto& y = b.columns[c];
    if (x.name != y.name || x.kind != y.kind || x.index != y.index) mismatch("column name/kind/index", c);
    if (!same_double(x.offset, y.offset) || x.decimals != y.decimals) mismatch("offset/decimals", c);
    if (x.bad_row != y.bad_row || x.bad_text != y.bad_text || x.bad_count != y.bad_count) mismatch("bad cell", c);
    if (x.missing != y.missing) mismatch("missing count", c);
    if (x.levels != y.levels || x.code != y.code) mismatch("text codes/levels", c);
    if (x.deviation.size() != y.deviation.size()) mismatch("deviation count", c);
    for (std::size_t r = 0; r < x.deviation.size(); ++r)
      if (!same_double(x.deviation[r], y.deviation[r])) mismatch("deviation", c, r);
    // The accessors the commands use, on every cell.
    for (std::size_t r = 0; r < a.rows(); ++r) {
      if (x.is_missing(r) != y.is_missing(r)) mismatch("is_missing", c, r);
      if (x.is_numeric() && !same_double(x.value(r), y.value(r))) mismatch("value", c, r);
      if (x.text(r) != y.text(r)) mismatch("text", c, r);
    }
  }
}

std::optional<mix::io::Table> parse(const mixfuzz::CsvInput& in, unsigned threads, std::string& error) {
  mix::io::CsvOptions o = in.options;
  o.threads = threads;
  o.parallel_min_bytes = 0;
  try {
    return mix::io::read_csv(in.text, "fuzz.csv", o);
  } catch (const mix::Error& e) {
    error = e.what();
    return std::nullopt;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto in = mixfuzz::decode_csv_input(data, size);
  std::string e1, e2;
  const auto one = parse(in, 1, e1);
  const auto par = parse(in, in.threads, e2);
  if (one.has_value() != par.has_value()) mismatch(one ? "only the parallel parse failed" : "only the one-pass parse failed");
  if (!one) {
    if (e1 != e2) {
      std::fprintf(stderr, "one pass: %s\nparallel: %s\n", e1.c_str(), e2.c_str());
      mismatch("error message");
    }
    return 0;
  }
  compare(*one, *par);
  // The accessors the commands use: lookups by name, numeric columns, groups, rows.
  const auto& t = *one;
  std::vector<std::size_t> all_rows(t.rows()), every_column;
  for (std::size_t r = 0; r < t.rows(); ++r) all_rows[r] = r;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    if (!t.find(t.columns[c].name)) mismatch("find() misses a column by its own name", c);
    every_column.push_back(c);
    (void)t.where(0, c);
    try {
      (void)mix::io::numeric_column(t, t.columns[c].name);
    } catch (const mix::Error&) {
    }
    try {
      const auto g = mix::io::group_codes(t, c, all_rows);
      if (g.code.size() != t.rows()) mismatch("group_codes size", c);
      for (auto code : g.code)
        if (code >= g.levels.size()) mismatch("group code out of range", c);
    } catch (const mix::Error&) {
    }
  }
  try {
    std::size_t dropped = 0;
    const auto rows = mix::io::complete_rows(t, every_column, (in.extra & 1) != 0, &dropped);
    if (rows.size() + dropped != t.rows()) mismatch("complete_rows + dropped != rows");
  } catch (const mix::Error&) {
  }
  return 0;
}
