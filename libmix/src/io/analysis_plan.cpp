#include "mix/io/analysis_plan.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <optional>
#include <iostream>
#include <set>

namespace mix::io {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Group sizes above this are not a laboratory's replicates but a typo or a unit error.
constexpr double max_group_size = 1e9;

bool group_size_name(const std::string& name) {
  static const std::set<std::string> names = {"n", "count", "n_specimens", "n_replicates", "replicates"};
  return names.count(lower(name)) > 0;
}

// A spread column's prefix and kind: "<prefix>_sd[_<unit>]", "<prefix>_cv_pct", "<prefix>_cv".
struct Spread {
  std::string prefix;
  bool cv = false;
};
std::optional<Spread> spread_name(const std::string& name) {
  const std::string l = lower(name);
  if (l == "sd") return Spread{"", false};  // the bare names of a single response: mean, sd, n
  if (l == "cv" || l == "cv_pct" || l == "cv_percent") return Spread{"", true};
  for (const char* s : {"_cv_pct", "_cv_percent", "_cv"})
    if (ends_with(l, s)) return Spread{l.substr(0, l.size() - std::string(s).size()), true};
  if (ends_with(l, "_sd")) return Spread{l.substr(0, l.size() - 3), false};
  const auto at = l.rfind("_sd_");  // SD with its unit after: stiffness_sd_GPa
  if (at != std::string::npos && at > 0 && l.find('_', at + 4) == std::string::npos) return Spread{l.substr(0, at), false};
  return std::nullopt;
}

std::string names_of(const Table& t, const std::vector<std::size_t>& cols) {
  std::vector<std::string> n;
  for (auto c : cols) n.push_back(t.columns[c].name);
  return n.empty() ? std::string("none") : fmt::format("{}", fmt::join(n, ", "));
}

// The raw ANOVA checks finiteness too, but by observation number only: here the
// cell is named by file, line and column.
void check_finite(const Table& t, std::size_t col, std::span<const double> values, const std::vector<std::size_t>* rows) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) {
      const std::size_t r = rows ? (*rows)[i] : i;
      throw InputError(fmt::format("{}: not a finite number ({})", t.where(r, col), t.columns[col].value(r)));
    }
}

void check_group_cells(const Table& t, std::size_t group_col, const std::vector<std::size_t>& rows) {
  if (t.columns[group_col].missing == 0) return;
  for (std::size_t r : rows)
    if (t.columns[group_col].is_missing(r)) throw InputError(fmt::format("{}: missing group label", t.where(r, group_col)));
}

// Runs the ANOVA; a statistical impossibility (zero variance, one group, ...) is
// recorded on the analysis, not thrown.
template <class F>
void compute(OneWayAnalysis& a, F&& anova) {
  try {
    a.anova = anova();
    a.groups = a.anova->groups;
  } catch (const Error& e) {
    a.problem = e.what();
    a.problem_code = e.code();
  }
}

// A numeric cell (its deviation from the column's offset, or its value) as whole units
// of 10^-decimals when it is exactly that decimal: the reader's values are the
// correctly rounded decimals of the cells, so the units come back exactly.
std::optional<std::int64_t> whole_units(double v, int decimals) {
  if (decimals < 0 || decimals > 18 || !std::isfinite(v)) return std::nullopt;
  double p = 1;
  for (int i = 0; i < decimals; ++i) p *= 10;
  const double u = std::nearbyint(v * p);
  if (!(std::fabs(u) < 9007199254740992.0) || u / p != v) return std::nullopt;
  return static_cast<std::int64_t>(u);
}

// One response of summary input in one stratum.
void plan_summary(const Table& t, const OneWayRequest& req, const ColumnRoles& roles, const SummaryColumns& cols,
                  const std::vector<std::size_t>& candidates, bool stratified, OneWayAnalysis& a) {
  const std::size_t mc = t.column_index(cols.mean), nc = t.column_index(cols.n), sc = t.column_index(cols.spread);
  for (auto c : {mc, nc, sc}) numeric_column(t, t.columns[c].name);
  std::size_t dropped = 0;
  const auto all = complete_rows(t, {roles.group, mc, nc, sc}, req.drop_missing, &dropped);
  std::vector<char> keep(t.rows(), 0);
  for (auto r : all) keep[r] = 1;
  std::set<std::string> seen;
  for (std::size_t r : candidates) {
    if (!keep[r]) continue;
    stats::GroupSummary g;
    g.name = t.columns[roles.group].text(r);
    if (!seen.insert(g.name).second)
      throw InputError(fmt::format("{}: group '{}' appears twice{}", t.where(r, roles.group), g.name,
                                   stratified ? " in the same stratum" : ""));
    // Validated before the cast: a double beyond size_t's range is UB to convert.
    const double nv = t.columns[nc].value(r);
    if (!std::isfinite(nv) || nv < 1 || nv > max_group_size || nv != std::floor(nv))
      throw InputError(fmt::format("{}: group size must be a whole number from 1 to {:g}, not {}", t.where(r, nc),
                                   max_group_size, t.columns[nc].text(r)));
    g.n = static_cast<std::size_t>(nv);
    set_summary_mean(g, t.columns[mc], r);
    if (!std::isfinite(g.mean))
      throw InputError(fmt::format("{}: group mean must be a finite number, not {}", t.where(r, mc), t.columns[mc].text(r)));
    const double spread = t.columns[sc].value(r);
    if (!(spread >= 0) || !std::isfinite(spread))
      throw InputError(fmt::format("{}: {} must be a finite number >= 0, not {}", t.where(r, sc),
                                   cols.spread_is_cv ? "CV" : "SD", t.columns[sc].text(r)));
    set_summary_sd(g, t.columns[sc], cols.spread_is_cv, t.columns[mc], r);
    if (g.n == 1 && g.sd != 0)  // before the population conversion, which maps n = 1 to 0
      throw InputError(fmt::format("{}: a group of one observation cannot have {} of {}", t.where(r, sc),
                                   cols.spread_is_cv ? "a CV" : "an SD", t.columns[sc].text(r)));
    // Sample SDs from here on (the ANOVA, Games-Howell and the output all take them);
    // the exact SD stays as given, marked population.
    if (req.sd_type == stats::SdType::population) {
      g.sd = stats::sample_sd_from_population(g.sd, g.n);
      g.sd_population = true;
    }
    a.groups.push_back(g);
  }
  a.raw = false;
  compute(a, [&] { return stats::one_way_anova_summary(a.groups, stats::SdType::sample, req.alpha); });
}

}  // namespace

void set_summary_mean(stats::GroupSummary& g, const Column& mean, std::size_t r) {
  g.mean = mean.value(r);
  g.offset = mean.offset;  // the reader's exact centring, for differences of means
  g.centred = mean.deviation[r];
  if (const auto u = whole_units(g.centred, mean.decimals)) {
    g.exact_units = *u;  // the centred mean exactly: differences of means are then exact
    g.exact_count = 1;
    g.exact_decimals = mean.decimals;
  }
}

namespace {

// CV% x |mean| / 100 as units of 10^-decimals when both are exact decimals and the
// product fits a double's 53 bits.
std::optional<std::pair<std::int64_t, int>> cv_sd_units(const Column& cv, const Column& mean, std::size_t r) {
  const auto cu = whole_units(cv.value(r), cv.decimals), mu = whole_units(std::fabs(mean.value(r)), mean.decimals);
  if (!cu || !mu || cv.decimals + mean.decimals + 2 > 22) return std::nullopt;
  __extension__ const __int128 num = static_cast<__int128>(*cu) * *mu;
  if (num >= (__int128(1) << 53)) return std::nullopt;
  return std::pair{static_cast<std::int64_t>(num), cv.decimals + mean.decimals + 2};
}

double pow10_of(int d) {
  double den = 1;
  for (int i = 0; i < d; ++i) den *= 10;  // exact up to 10^22
  return den;
}

}  // namespace

// CV% x |mean| / 100 with one rounding when both are exact decimals (14 % of 1.55 is
// 0.217, not 0.21700000000000003); else in doubles.
double sd_from_cv(const Column& cv, const Column& mean, std::size_t r) {
  if (const auto u = cv_sd_units(cv, mean, r)) return static_cast<double>(u->first) / pow10_of(u->second);
  return cv.value(r) / 100.0 * std::fabs(mean.value(r));
}

void set_summary_sd(stats::GroupSummary& g, const Column& spread, bool is_cv, const Column& mean, std::size_t r) {
  g.sd = is_cv ? sd_from_cv(spread, mean, r) : spread.value(r);
  g.sd_decimals = -1;
  if (is_cv) {
    if (const auto u = cv_sd_units(spread, mean, r)) {
      g.sd_units = u->first;
      g.sd_decimals = u->second;
    }
  } else if (const auto u = whole_units(g.sd, spread.decimals)) {
    g.sd_units = *u;
    g.sd_decimals = spread.decimals;
  }
}

std::vector<SummaryColumns> summary_columns_by_name(const Table& t) {
  std::optional<std::size_t> n;
  for (std::size_t c = 0; c < t.columns.size() && !n; ++c)
    if (group_size_name(t.columns[c].name) && t.columns[c].is_numeric()) n = c;
  if (!n) return {};
  std::vector<SummaryColumns> out;
  std::set<std::size_t> used;
  for (std::size_t m = 0; m < t.columns.size(); ++m) {
    const std::string mean = lower(t.columns[m].name);
    const bool bare = mean == "mean";  // with `sd` or `cv(_pct)`
    if (!t.columns[m].is_numeric() || !(bare || ends_with(mean, "_mean"))) continue;
    const std::string stem = bare ? std::string() : mean.substr(0, mean.size() - 5);
    // The spread column whose prefix is the stem, or the longest prefix of the stem
    // ending at a word boundary (the stem less its unit words).
    std::optional<std::size_t> best;
    std::size_t best_len = 0;
    bool tie = false;
    for (std::size_t s = 0; s < t.columns.size(); ++s) {
      if (s == m || used.count(s) || !t.columns[s].is_numeric()) continue;
      const auto sp = spread_name(t.columns[s].name);
      if (!sp || sp->prefix.empty() != bare) continue;
      if (sp->prefix != stem && stem.rfind(sp->prefix + "_", 0) != 0) continue;
      if (!best || sp->prefix.size() > best_len) {
        best = s;
        best_len = sp->prefix.size();
        tie = false;
      } else if (sp->prefix.size() == best_len) {
        tie = true;
      }
    }
    if (!best || tie) continue;
    used.insert(*best);
    out.push_back({t.columns[m].name, t.columns[*best].name, t.columns[*n].name, spread_name(t.columns[*best].name)->cv});
  }
  return out;
}

OneWayPlan plan_one_way(const Table& t, const OneWayRequest& req) {
  if (!(req.alpha > 0 && req.alpha < 1))
    throw InputError(fmt::format("OneWayRequest::alpha must be between 0 and 1, not {}", req.alpha));
  OneWayPlan plan;
  plan.sd_type = req.sd_type;
  RoleRequest rr;
  rr.group = req.group;
  rr.by = req.by;

  if (req.shape == InputShape::summary || req.shape == InputShape::automatic) {
    plan.pairs = req.summary;
    if (plan.pairs.empty()) {
      plan.pairs = summary_columns_by_name(t);
      plan.detected = req.shape == InputShape::automatic && !plan.pairs.empty();
    }
    if (req.shape == InputShape::summary && plan.pairs.empty())
      throw InputError(fmt::format("{}: summary input, but no column of group sizes (n) with mean and SD/CV "
                                   "columns paired by name (<stem>_mean with <stem>_sd or <stem>_cv_pct); name them "
                                   "in OneWayRequest::summary",
                                   t.source));
    plan.summary = !plan.pairs.empty();
  }
  std::vector<SummaryColumns> unselected;  // pairs left out by the request's responses
  if (plan.summary && !req.responses.empty()) {
    // Responses named in summary input choose among the mean columns.
    std::vector<SummaryColumns> chosen;
    for (const auto& r : req.responses) {
      bool found = false;
      for (const auto& p : plan.pairs)
        if (iequals(p.mean, r)) {
          chosen.push_back(p);
          found = true;
        }
      if (!found) {
        std::vector<std::string> means;
        for (const auto& p : plan.pairs) means.push_back(p.mean);
        throw InputError(fmt::format("{}: summary input: '{}' is not a mean column (means: {})", t.source, r,
                                     fmt::join(means, ", ")));
      }
    }
    for (const auto& p : plan.pairs) {
      bool kept = false;
      for (const auto& c : chosen) kept = kept || c.mean == p.mean;
      if (!kept) unselected.push_back(p);
    }
    plan.pairs = chosen;
  }

  if (plan.summary) {
    std::set<std::string> reserved_set;
    for (const auto* list : {&plan.pairs, &unselected})
      for (const auto& p : *list)
        for (const auto& c : {p.mean, p.spread, p.n}) reserved_set.insert(t.columns[t.column_index(c)].name);
    rr.reserved.assign(reserved_set.begin(), reserved_set.end());
    plan.roles = infer_roles(t, rr);
    for (const auto& p : unselected)
      for (const auto& c : {p.mean, p.spread}) plan.roles.ignored.emplace_back(t.column_index(c), "not selected");
    // Other numeric columns of summary input are not responses: the unpaired ones are ignored.
    for (auto c : plan.roles.responses) plan.roles.ignored.emplace_back(c, "not a summary mean with its SD/CV");
    plan.roles.responses.clear();
    for (const auto& p : plan.pairs) plan.roles.responses.push_back(t.column_index(p.mean));
    // The other columns of the pairs are "used", not ignored.
  } else {
    rr.responses = req.responses;
    plan.roles = infer_roles(t, rr);
  }
  const auto& roles = plan.roles;
  if (roles.responses.empty()) {
    std::vector<std::string> ig;
    for (const auto& [c, why] : roles.ignored) ig.push_back(fmt::format("{} ({})", t.columns[c].name, why));
    throw InputError(fmt::format("{}: no numeric response column found (columns: {}{}{})", t.source,
                                 fmt::join(t.names(), ", "), ig.empty() ? "" : "; ignored: ", fmt::join(ig, ", ")));
  }
  plan.description.push_back(fmt::format("group: {}; strata: {}; responses: {}", t.columns[roles.group].name,
                                         names_of(t, roles.strata), names_of(t, roles.responses)));
  if (plan.summary) {
    std::vector<std::string> p;
    for (const auto& s : plan.pairs)
      p.push_back(fmt::format("{} with {} ({}) and {}", s.mean, s.spread, s.spread_is_cv ? "CV, %" : "SD", s.n));
    plan.description.push_back(fmt::format(
        "summary input{}: {}; SDs taken as {} (n - {}){}", plan.detected ? " (recognised by column names)" : "",
        fmt::join(p, "; "), req.sd_type == stats::SdType::sample ? "sample" : "population",
        req.sd_type == stats::SdType::sample ? 1 : 0,
        req.sd_type == stats::SdType::sample ? "; set OneWayRequest::sd_type to population if they were computed with n" : ""));
  }
  if (!roles.ignored.empty()) {
    std::vector<std::string> ig;
    for (const auto& [c, why] : roles.ignored) ig.push_back(fmt::format("{} ({})", t.columns[c].name, why));
    plan.description.push_back(fmt::format("ignored: {}", fmt::join(ig, ", ")));
  }

  // No strata: one analysis over all rows, without a list of row numbers.
  std::vector<Stratum> strata;
  if (roles.strata.empty()) strata.emplace_back();
  else strata = split_strata(t, roles.strata);
  const bool all_rows = roles.strata.empty();
  std::vector<std::size_t> every_row;  // made only when a subset of all rows needs it
  auto rows_of = [&](const Stratum& s) -> const std::vector<std::size_t>& {
    if (!all_rows) return s.rows;
    if (every_row.empty()) {
      every_row.resize(t.rows());
      for (std::size_t r = 0; r < t.rows(); ++r) every_row[r] = r;
    }
    return every_row;
  };
  for (const auto& s : strata) {
    for (std::size_t ri = 0; ri < roles.responses.size(); ++ri) {
      const std::size_t resp = roles.responses[ri];
      OneWayAnalysis a;
      a.response = t.columns[resp].name;
      a.strata = s.values;
      if (plan.summary) {
        plan_summary(t, req, roles, plan.pairs[ri], rows_of(s), !s.values.empty(), a);
        plan.analyses.push_back(std::move(a));
        continue;
      }
      const auto& col = t.columns[resp];
      const auto& gcol = t.columns[roles.group];
      const bool complete = col.missing == 0 && !col.bad_row;
      a.offset = col.offset;
      std::vector<std::string> levels;
      if (complete && all_rows && !gcol.is_numeric() && gcol.missing == 0) {
        // The common case: every row, in order; the reader's group codes number the
        // levels by first appearance already. No copies.
        a.values = col.deviation;
        a.codes = gcol.code;
        levels = gcol.levels;
        check_finite(t, resp, a.values, nullptr);
      } else {
        std::vector<std::size_t> rows;
        if (!complete) {
          std::size_t dropped = 0;
          auto ok_rows = complete_rows(t, {resp}, req.drop_missing, &dropped);
          std::vector<char> ok(t.rows(), 0);
          for (auto r : ok_rows) ok[r] = 1;
          const auto& candidates = rows_of(s);
          rows.reserve(candidates.size());
          for (auto r : candidates)
            if (ok[r]) rows.push_back(r);
          if (dropped && &s == &strata.front())
            plan.notes.push_back(
                fmt::format("{}: column '{}': dropped {} row(s) with missing values", t.source, a.response, dropped));
        }
        const std::vector<std::size_t>& used = complete ? rows_of(s) : rows;
        check_group_cells(t, roles.group, used);
        auto g = group_codes(t, roles.group, used);
        a.own_values.reserve(used.size());
        for (auto r : used) a.own_values.push_back(col.deviation[r]);
        a.own_codes = std::move(g.code);
        a.values = a.own_values;
        a.codes = a.own_codes;
        levels = std::move(g.levels);
        check_finite(t, resp, a.values, &used);
      }
      compute(a, [&] { return stats::one_way_anova(a.values, a.codes, levels, req.alpha, a.offset, col.decimals); });
      if (!a.anova) a.groups = stats::summarize_groups(a.values, a.codes, levels, a.offset, col.decimals);
      plan.analyses.push_back(std::move(a));
    }
  }
  return plan;
}

}  // namespace mix::io
