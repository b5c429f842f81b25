#include "mix/io/roles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

#include "mix/error.hpp"

namespace mix::io {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool identifier_name(const std::string& name) {
  static const std::set<std::string> names = {"id", "replicate", "rep", "specimen", "sample", "run",
                                              "n", "obs", "observation", "no", "number", "index",
                                              "row", "specimen_id", "sample_id", "replicate_no"};
  const std::string l = lower(name);
  if (names.count(l)) return true;
  auto ends = [&](const char* suffix) {
    const std::string s(suffix);
    return l.size() > s.size() && l.compare(l.size() - s.size(), s.size(), s) == 0;
  };
  return ends("_id") || ends("_no") || ends("_number") || l.rfind("replicate", 0) == 0;
}

// Every group's present cells hold one value, and some group has two or more cells.
bool constant_within_groups(const Column& col, const std::vector<std::uint32_t>& gcode) {
  std::vector<double> first;
  std::vector<std::uint32_t> count;
  bool repeated = false;
  for (std::size_t r = 0; r < gcode.size(); ++r) {
    if (col.is_missing(r) || gcode[r] == missing_code) continue;
    const auto g = gcode[r];
    if (g >= count.size()) {
      count.resize(g + 1, 0);
      first.resize(g + 1, 0.0);
    }
    if (count[g] == 0) first[g] = col.deviation[r];
    else if (col.deviation[r] != first[g]) return false;
    repeated = repeated || count[g] == 1;
    ++count[g];
  }
  return repeated;
}

}  // namespace

ColumnRoles infer_roles(const Table& t, const RoleRequest& request) {
  ColumnRoles roles;
  std::set<std::size_t> used;
  for (const auto& r : request.reserved) used.insert(t.column_index(r));
  if (request.group) {
    roles.group = t.column_index(*request.group);
  } else {
    bool found = false;
    for (std::size_t c = 0; c < t.columns.size() && !found; ++c)
      if (!t.columns[c].is_numeric() && !used.count(c)) {
        roles.group = c;
        found = true;
      }
    if (!found)
      throw InputError(fmt::format("{}: no text column to take as the group; name one in RoleRequest::group", t.source));
  }
  used.insert(roles.group);

  // Group code per row.
  // A text group column's own codes serve as they are (missing cells share one code).
  std::vector<std::uint32_t> computed;
  const Column& gcol = t.columns[roles.group];
  if (gcol.is_numeric()) {
    std::vector<std::size_t> all(t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) all[r] = r;
    computed = group_codes(t, roles.group, all).code;
  }
  const std::vector<std::uint32_t>& gcode = gcol.is_numeric() ? computed : gcol.code;
  std::size_t groups_seen = 0;
  {
    std::vector<char> seen;
    for (auto g : gcode) {
      if (g == missing_code) continue;
      if (g >= seen.size()) seen.resize(g + 1, 0);
      groups_seen += !seen[g];
      seen[g] = 1;
    }
  }

  if (request.by) {
    for (const auto& b : *request.by) {
      std::size_t c = t.column_index(b);
      if (c == roles.group) throw InputError(fmt::format("RoleRequest::by column '{}' is also the group", b));
      if (t.columns[c].is_numeric() && t.columns[c].bad_row) numeric_column(t, b);  // names the bad cell
      roles.strata.push_back(c);
      used.insert(c);
    }
  }
  for (const auto& v : request.responses) {
    std::size_t c = t.column_index(v);
    if (c == roles.group) throw InputError(fmt::format("RoleRequest::responses column '{}' is also the group", v));
    numeric_column(t, v);
    roles.responses.push_back(c);
    used.insert(c);
  }

  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    if (used.count(c)) continue;
    const Column& col = t.columns[c];
    if (!col.is_numeric()) {
      if (!request.by) roles.strata.push_back(c);
      else roles.ignored.emplace_back(c, "text column not in RoleRequest::by");
      continue;
    }
    if (identifier_name(col.name)) {
      roles.ignored.emplace_back(c, "identifier");
      continue;
    }
    // A numeric column with a cell that is not a finite number ("inf", a typo) would
    // become a stratum, a response or "constant": the first such cell is an error.
    if (col.bad_row) numeric_column(t, col.name);
    // Distinct values (at most 13 are tracked: more means "not a factor") and
    // the (group, value) cells they fall in.
    // The cells present are the rows less the missing ones (a numeric column's NaN cells
    // are its missing cells: a bad cell was an error above), so the scan stops at the
    // 13th distinct value.
    std::vector<double> distinct_values;
    const std::size_t present = t.rows() - col.missing;
    bool many = false;
    for (std::size_t r = 0; r < t.rows() && !many; ++r) {
      const double v = col.deviation[r];
      if (std::isnan(v)) continue;
      if (std::find(distinct_values.begin(), distinct_values.end(), v) == distinct_values.end()) {
        distinct_values.push_back(v);
        many = distinct_values.size() > 12;
      }
    }
    std::sort(distinct_values.begin(), distinct_values.end());
    std::map<double, std::size_t> distinct;
    std::set<std::pair<std::uint32_t, double>> cell;
    if (!many) {
      for (double v : distinct_values) distinct[v] = 0;
      for (std::size_t r = 0; r < t.rows(); ++r)
        if (!col.is_missing(r)) cell.insert({gcode[r], col.deviation[r]});
    }
    if (!many && distinct_values.size() <= 1) {
      roles.ignored.emplace_back(c, "constant");
      continue;
    }
    // One value per group, some group with several rows (a PG grade, an NMAS): a
    // descriptor of the group, not a response (its within-group variance is zero).
    if (request.responses.empty() && constant_within_groups(col, gcode)) {
      roles.ignored.emplace_back(c, "descriptor: constant within each group");
      continue;
    }
    const bool few = !many && distinct.size() * 2 <= present;
    const bool in_every_group = cell.size() == distinct.size() * groups_seen;
    if (few && in_every_group && groups_seen >= 2) {
      // Consecutive integers 1..m in every group are replicate/specimen numbers.
      bool seq = true;
      double expect = 1;
      for (const auto& kv : distinct) {
        if (col.offset + kv.first != expect) seq = false;
        expect += 1;
      }
      if (seq) roles.ignored.emplace_back(c, "identifier (1..m in every group)");
      else if (!request.by) roles.strata.push_back(c);
      else roles.ignored.emplace_back(c, "factor-like column not in RoleRequest::by");
      continue;
    }
    if (request.responses.empty()) roles.responses.push_back(c);
    else roles.ignored.emplace_back(c, "not selected");
  }
  return roles;
}

std::vector<Stratum> split_strata(const Table& t, const std::vector<std::size_t>& strata_columns) {
  std::vector<Stratum> out;
  if (strata_columns.empty()) {
    out.emplace_back();
    out.back().rows.reserve(t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) out.back().rows.push_back(r);
    return out;
  }
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::string key;
    for (std::size_t c : strata_columns) {
      key += t.columns[c].text(r);
      key += '\x1f';
    }
    auto [it, fresh] = index.emplace(key, out.size());
    if (fresh) {
      Stratum s;
      for (std::size_t c : strata_columns) {
        if (t.columns[c].is_missing(r))
          throw InputError(fmt::format("{}: missing value in a stratum column", t.where(r, c)));
        s.values.emplace_back(t.columns[c].name, t.columns[c].text(r));
      }
      out.push_back(std::move(s));
    }
    out[it->second].rows.push_back(r);
  }
  return out;
}

}  // namespace mix::io
