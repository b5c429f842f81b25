#include "mix/io/compaction_table.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <string_view>

#include "mix/error.hpp"
#include "mix/io/table.hpp"

namespace mix::io {
namespace {

bool ends_with(std::string_view s, std::string_view tail) {
  return s.size() > tail.size() && iequals(s.substr(s.size() - tail.size()), tail);
}
bool starts_with(std::string_view s, std::string_view head) {
  return s.size() > head.size() && iequals(s.substr(0, head.size()), head);
}

// The specimen a wide height column belongs to and whether it is in inches.
std::optional<std::pair<std::string, bool>> wide_height(std::string_view name) {
  for (const bool inches : {false, true}) {
    const std::string_view unit = inches ? "height_in" : "height_mm";
    if (ends_with(name, std::string("_") + std::string(unit)))
      return std::pair{std::string(name.substr(0, name.size() - unit.size() - 1)), inches};
    if (starts_with(name, std::string(unit) + "_")) return std::pair{std::string(name.substr(unit.size() + 1)), inches};
  }
  return std::nullopt;
}

std::optional<std::size_t> find_any(const Table& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (auto i = t.find(n)) return i;
  return std::nullopt;
}

}  // namespace

Table compaction_long_form(const Table& t, std::vector<std::string>& notes) {
  const bool long_heights = find_any(t, {"height_mm", "height", "h_mm"}).has_value();
  const auto inch_col = t.find("height_in");
  if (!long_heights && inch_col) {
    // Long form in inches: the same table with height_mm = 25.4 x height_in.
    Table out = t;
    numeric_column(t, "height_in");  // names the first cell that is not a number
    Column& c = out.columns[*inch_col];
    c.name = "height_mm";
    c.offset *= mm_per_inch;
    for (double& d : c.deviation) d *= mm_per_inch;
    c.decimals = -1;
    c.text_decimals = -1;
    notes.push_back(fmt::format("{}: heights in inches (column '{}') converted to mm (x 25.4)", t.source,
                                t.columns[*inch_col].name));
    return out;
  }
  if (long_heights) return t;
  std::vector<std::size_t> height_cols;
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (wide_height(t.columns[c].name)) height_cols.push_back(c);
  if (height_cols.empty()) return t;
  const auto n_col = find_any(t, {"N", "gyration", "gyrations", "gyration_number"});
  if (!n_col)
    throw InputError(fmt::format("{}: one height column per specimen ({}, ...) but no gyration column ('N' or "
                                 "'gyration')",
                                 t.source, t.columns[height_cols.front()].name));
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (c != *n_col && !wide_height(t.columns[c].name))
      throw InputError(fmt::format("{}: column '{}' in a table of one height column per specimen (only the gyration "
                                   "column and <specimen>_height_mm or <specimen>_height_in columns can be read)",
                                   t.source, t.columns[c].name));
  const Column& n = numeric_column(t, t.columns[*n_col].name);
  std::string text = "specimen,gyration,height_mm\n";
  std::vector<std::uint32_t> lines;
  bool any_inches = false;
  for (std::size_t hc : height_cols) {
    const auto [id, inches] = *wide_height(t.columns[hc].name);
    any_inches = any_inches || inches;
    const Column& h = numeric_column(t, t.columns[hc].name);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (h.is_missing(r)) continue;  // a specimen with fewer gyrations recorded
      if (n.is_missing(r)) throw InputError(fmt::format("{}: missing gyration number", t.where(r, *n_col)));
      const std::string height = inches ? fmt::format("{}", h.value(r) * mm_per_inch) : h.text(r);
      text += fmt::format("{},{},{}\n", csv_escape(id), n.text(r), height);
      lines.push_back(t.line[r]);
    }
  }
  Table out = read_csv(text, t.source);
  out.line = std::move(lines);
  out.columns[1].index = t.columns[*n_col].index;
  out.columns[2].index = t.columns[height_cols.front()].index;
  notes.push_back(fmt::format("{}: one height column per specimen ({} specimens) read as one row per specimen and "
                              "gyration{}",
                              t.source, height_cols.size(), any_inches ? "; heights in inches converted to mm (x 25.4)" : ""));
  return out;
}

MeasuredCurve measured_curve(const Table& t) {
  const auto& g = numeric_column(t, "gyration");
  const auto& p = numeric_column(t, "percent_gmm");
  std::map<int, std::pair<double, int>> acc;  // N -> (sum, count)
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (g.is_missing(r) || p.is_missing(r))
      throw InputError(fmt::format("{}: missing value", t.where(r, g.is_missing(r) ? g.index : p.index)));
    const double n = g.value(r), pct = p.value(r);
    if (!(n >= 1 && n <= 100000 && n == std::floor(n)))
      throw InputError(fmt::format("{}: gyration {:g} is not a whole number >= 1", t.where(r, g.index), n));
    if (!(pct > 0 && pct <= 100)) throw InputError(fmt::format("{}: {:g} %Gmm is outside (0, 100]", t.where(r, p.index), pct));
    auto& a = acc[static_cast<int>(n)];
    a.first += pct;
    a.second += 1;
  }
  MeasuredCurve c;
  for (const auto& [n, a] : acc) {
    c.gyration.push_back(n);
    c.percent_gmm.push_back(a.first / a.second);
  }
  return c;
}

}  // namespace mix::io
