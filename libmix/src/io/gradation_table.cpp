#include "mix/io/gradation_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mix/error.hpp"

namespace mix::io {

namespace {

std::optional<std::size_t> find_column(const Table& t, std::initializer_list<const char*> names) {
  for (const char* n : names)
    for (std::size_t c = 0; c < t.columns.size(); ++c)
      if (iequals(t.columns[c].name, n)) return c;
  return std::nullopt;
}

std::string columns_list(const Table& t) {
  std::string s;
  for (const auto& n : t.names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string file_stem(const std::string& source) {
  auto slash = source.find_last_of('/');
  std::string base = slash == std::string::npos ? source : source.substr(slash + 1);
  auto dot = base.rfind('.');
  return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

double numeric_cell(const Table& t, std::size_t col, std::size_t row, const char* what) {
  const auto& c = numeric_column(t, t.columns[col].name);
  if (c.is_missing(row)) throw InputError(fmt::format("{}: empty {}", t.where(row, col), what));
  return c.value(row);
}

}  // namespace

GradationSet gradations_from_table(const Table& t, const std::string& group_column) {
  const auto mm_col = find_column(t, {"sieve_mm", "size_mm", "opening_mm"});
  const auto name_col = find_column(t, {"sieve", "sieve_size", "size"});
  if (!mm_col && !name_col)
    throw InputError(fmt::format("{}: no sieve column (sieve_mm in mm, or sieve with names such as #4; columns: {})",
                                 t.source, columns_list(t)));
  std::vector<double> size(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (mm_col) {
      size[r] = numeric_cell(t, *mm_col, r, "sieve size");
    } else {
      const auto& c = t.columns[*name_col];
      if (c.is_missing(r)) throw InputError(fmt::format("{}: empty sieve name", t.where(r, *name_col)));
      try {
        size[r] = gradation::parse_sieve(c.text(r));
      } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}", t.where(r, *name_col), e.what()));
      }
    }
  }
  const auto weight_col = find_column(t, {"weight"});
  const auto gsb_col = find_column(t, {"gsb"});
  const auto gsa_col = find_column(t, {"gsa"});
  const auto passing_col = find_column(t, {"percent_passing", "passing_pct", "pct_passing", "passing"});

  struct Part {
    std::string name;
    std::vector<std::size_t> rows;
    std::size_t value_col = 0;
  };
  std::vector<Part> parts;
  if (passing_col) {
    std::optional<std::size_t> group;
    if (!group_column.empty()) group = t.column_index(group_column);
    else group = find_column(t, {"stockpile", "blend", "gradation", "mix", "name", "aggregate", "material"});
    // Grouping by the sieve or the % passing itself made one-sieve "gradations" named by
    // their values, printed with exit 0.
    if (group && (group == passing_col || group == mm_col || group == name_col))
      throw InputError(fmt::format("{}: group_column '{}' is the {} column; name the column that says which gradation "
                                   "each row belongs to (e.g. blend or stockpile)",
                                   t.source, t.columns[*group].name, group == passing_col ? "% passing" : "sieve"));
    for (std::size_t r = 0; r < t.rows(); ++r) {
      std::string key = group ? t.columns[*group].text(r) : file_stem(t.source);
      if (group && t.columns[*group].is_missing(r))
        throw InputError(fmt::format("{}: empty gradation name", t.where(r, *group)));
      auto it = std::find_if(parts.begin(), parts.end(), [&](const Part& p) { return p.name == key; });
      if (it == parts.end()) {
        parts.push_back({key, {}, *passing_col});
        it = parts.end() - 1;
      }
      it->rows.push_back(r);
    }
  } else {
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      if (c == mm_col || c == name_col || c == weight_col || c == gsb_col || c == gsa_col) continue;
      if (!t.columns[c].is_numeric()) continue;
      Part p{t.columns[c].name, {}, c};
      for (std::size_t r = 0; r < t.rows(); ++r) p.rows.push_back(r);
      parts.push_back(std::move(p));
    }
    if (parts.empty())
      throw InputError(fmt::format("{}: no percent_passing column and no numeric column of % passing (columns: {})",
                                   t.source, columns_list(t)));
  }

  GradationSet out;
  for (const auto& p : parts) {
    std::vector<double> d, pass, w;
    for (std::size_t r : p.rows) {
      d.push_back(size[r]);
      pass.push_back(numeric_cell(t, p.value_col, r, "% passing"));
      if (weight_col) w.push_back(numeric_cell(t, *weight_col, r, "weight"));
    }
    auto problems = gradation::check_gradation(d, pass);
    if (!problems.empty()) {
      const auto& pr = problems.front();
      throw InputError(fmt::format("{}: gradation '{}': {}", t.where(p.rows[pr.index], p.value_col), p.name,
                                   pr.message));
    }
    for (std::size_t k = 0; k < w.size(); ++k)
      if (!(w[k] >= 0.0) || !std::isfinite(w[k]))
        throw InputError(fmt::format("{}: weight {} is not a non-negative number", t.where(p.rows[k], *weight_col),
                                     w[k]));
    std::vector<std::size_t> order(d.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return d[a] > d[b]; });
    gradation::Gradation g;
    g.name = p.name;
    std::vector<double> ws;
    for (auto i : order) {
      g.size_mm.push_back(d[i]);
      g.percent_passing.push_back(pass[i]);
      if (!w.empty()) ws.push_back(w[i]);
    }
    auto per_gradation = [&](const std::optional<std::size_t>& col) -> std::optional<double> {
      if (!col || !passing_col) return std::nullopt;
      std::optional<double> v;
      for (std::size_t r : p.rows) {
        const auto& c = numeric_column(t, t.columns[*col].name);
        if (c.is_missing(r)) continue;
        if (v && std::abs(*v - c.value(r)) > 1e-12)
          throw InputError(fmt::format("{}: {} {} differs from {} on an earlier row of '{}'", t.where(r, *col),
                                       t.columns[*col].name, c.value(r), *v, p.name));
        v = c.value(r);
      }
      return v;
    };
    out.gsb.push_back(per_gradation(gsb_col));
    out.gsa.push_back(per_gradation(gsa_col));
    out.first_line.push_back(t.line[p.rows.front()]);
    out.weights.push_back(std::move(ws));
    out.gradations.push_back(std::move(g));
  }
  return out;
}

std::vector<gradation::ControlPoint> gradation_limits(const Table& t) {
  const auto& size = numeric_column(t, "sieve_mm");
  const auto& lo = numeric_column(t, "min_pct");
  const auto& hi = numeric_column(t, "max_pct");
  std::vector<gradation::ControlPoint> out;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    if (size.is_missing(i) || !(size.value(i) > 0))
      throw InputError(fmt::format("{}: sieve_mm must be a size > 0", t.where(i, size.index)));
    gradation::ControlPoint p{size.value(i), std::nullopt, std::nullopt};
    if (!lo.is_missing(i)) p.min_pct = lo.value(i);
    if (!hi.is_missing(i)) p.max_pct = hi.value(i);
    if (!p.min_pct && !p.max_pct) throw InputError(fmt::format("{}: neither min_pct nor max_pct given", t.where(i, lo.index)));
    if (p.min_pct && p.max_pct && *p.min_pct > *p.max_pct)
      throw InputError(fmt::format("{}: min_pct {} above max_pct {}", t.where(i, lo.index), *p.min_pct, *p.max_pct));
    out.push_back(p);
  }
  return out;
}

}  // namespace mix::io
