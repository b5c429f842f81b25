#include "stats_common.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

#include "mix/error.hpp"

namespace mixtool {

void add_stats_options(CLI::App* cmd, StatsOptions& o) {
  cmd->add_option("--group", o.group, "Grouping column (default: the first text column)");
  cmd->add_option("--value", o.value, "Response column(s), comma-separated (default: every numeric response)");
  cmd->add_option("--by", o.by, "Strata column(s): one analysis per combination (default: inferred)");
  cmd->add_option("--alpha", o.alpha, "Significance level")->capture_default_str();
  cmd->add_flag("--summary", o.summary, "Input holds one row per group: mean, SD or CV, and n");
  cmd->add_option("--mean", o.mean, "Summary input: column of group means");
  cmd->add_option("--sd", o.sd, "Summary input: column of standard deviations");
  cmd->add_option("--cv", o.cv, "Summary input: column of coefficients of variation, %");
  cmd->add_option("--n", o.n, "Summary input: column of group sizes");
  cmd->add_option("--sd-type", o.sd_type, "Summary input: SD (or CV) computed as 'sample' (n-1) or 'population' (n)")
      ->capture_default_str();
}

std::string strata_label(const Analysis& a) {
  std::vector<std::string> parts;
  for (const auto& [k, v] : a.strata) parts.push_back(k + " = " + v);
  return fmt::format("{}", fmt::join(parts, ", "));
}

nlohmann::json strata_json(const Analysis& a) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, v] : a.strata) j[k] = v;
  return j;
}

namespace {

std::string names_of(const mix::io::Table& t, const std::vector<std::size_t>& cols) {
  std::vector<std::string> n;
  for (auto c : cols) n.push_back(t.columns[c].name);
  return n.empty() ? std::string("none") : fmt::format("{}", fmt::join(n, ", "));
}

// Group sizes above this are not a laboratory's replicates but a typo or a unit error.
constexpr double max_group_size = 1e9;

// The raw ANOVA checks finiteness too, but by observation number only: here the
// cell is named by file, line and column.
void check_finite(const mix::io::Table& t, std::size_t col, std::span<const double> values,
                  const std::vector<std::size_t>* rows) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) {
      const std::size_t r = rows ? (*rows)[i] : i;
      throw mix::InputError(fmt::format("{}: not a finite number ({})", t.where(r, col), t.columns[col].value(r)));
    }
}

void check_group_cells(const mix::io::Table& t, std::size_t group_col, const std::vector<std::size_t>& rows) {
  if (t.columns[group_col].missing == 0) return;
  for (std::size_t r : rows)
    if (t.columns[group_col].is_missing(r))
      throw mix::InputError(fmt::format("{}: missing group label", t.where(r, group_col)));
}

}  // namespace

Plan plan_analyses(const StatsOptions& o) {
  Plan plan;
  plan.table = load_table(o.in);
  const auto& t = plan.table;
  mix::io::RoleRequest req;
  if (!o.group.empty()) req.group = o.group;
  req.responses = split_list(o.value);
  if (!o.by.empty()) req.by = split_list(o.by);

  if (o.summary) {
    if (o.mean.empty() || o.n.empty() || (o.sd.empty() == o.cv.empty()))
      throw mix::InputError("--summary needs --mean COL, --n COL and exactly one of --sd COL or --cv COL");
    if (o.sd_type != "sample" && o.sd_type != "population")
      throw mix::InputError(fmt::format("--sd-type must be 'sample' or 'population', not '{}'", o.sd_type));
    if (!req.responses.empty()) throw mix::InputError("--value is not used with --summary (use --mean)");
    req.reserved = {o.mean, o.n, o.sd.empty() ? o.cv : o.sd};
    // In summary input every other numeric column is a candidate stratum or ignored.
    plan.roles = mix::io::infer_roles(t, req);
    // Responses inferred in summary mode are not analysed: move them to ignored.
    for (auto c : plan.roles.responses) plan.roles.ignored.emplace_back(c, "not used with --summary");
    plan.roles.responses = {t.column_index(o.mean)};
  } else {
    plan.roles = mix::io::infer_roles(t, req);
  }
  const auto& roles = plan.roles;
  if (roles.responses.empty())
    throw mix::InputError(fmt::format("{}: no numeric response column found (columns: {})", t.source,
                                      fmt::join(t.names(), ", ")));
  plan.description.push_back(fmt::format("group: {}; strata: {}; responses: {}", t.columns[roles.group].name,
                                         names_of(t, roles.strata), names_of(t, roles.responses)));
  if (!roles.ignored.empty()) {
    std::vector<std::string> ig;
    for (const auto& [c, why] : roles.ignored) ig.push_back(fmt::format("{} ({})", t.columns[c].name, why));
    plan.description.push_back(fmt::format("ignored: {}", fmt::join(ig, ", ")));
  }

  // No strata: one analysis over all rows, without a list of row numbers.
  std::vector<mix::io::Stratum> strata;
  if (roles.strata.empty()) strata.emplace_back();
  else strata = mix::io::split_strata(t, roles.strata);
  const bool all_rows = roles.strata.empty();
  std::vector<std::size_t> every_row;  // made only when a subset of all rows needs it
  auto rows_of = [&](const mix::io::Stratum& s) -> const std::vector<std::size_t>& {
    if (!all_rows) return s.rows;
    if (every_row.empty()) {
      every_row.resize(t.rows());
      for (std::size_t r = 0; r < t.rows(); ++r) every_row[r] = r;
    }
    return every_row;
  };
  for (const auto& s : strata) {
    for (std::size_t resp : roles.responses) {
      Analysis a;
      a.response = t.columns[resp].name;
      a.strata = s.values;
      if (o.summary) {
        a.raw = false;
        const std::size_t mc = t.column_index(o.mean), nc = t.column_index(o.n);
        const std::size_t sc = t.column_index(o.sd.empty() ? o.cv : o.sd);
        for (auto c : {mc, nc, sc}) mix::io::numeric_column(t, t.columns[c].name);
        std::vector<std::size_t> cols = {roles.group, mc, nc, sc};
        std::size_t dropped = 0;
        auto all = mix::io::complete_rows(t, cols, o.in.drop_missing, &dropped);
        std::vector<char> keep(t.rows(), 0);
        for (auto r : all) keep[r] = 1;
        std::set<std::string> seen;
        for (std::size_t r : rows_of(s)) {
          if (!keep[r]) continue;
          mix::stats::GroupSummary g;
          g.name = t.columns[roles.group].text(r);
          if (!seen.insert(g.name).second)
            throw mix::InputError(fmt::format("{}: group '{}' appears twice{}", t.where(r, roles.group), g.name,
                                              s.values.empty() ? "" : " in the same stratum"));
          // Validated before the cast: a double beyond size_t's range is UB to convert.
          const double nv = t.columns[nc].value(r);
          if (!std::isfinite(nv) || nv < 1 || nv > max_group_size || nv != std::floor(nv))
            throw mix::InputError(fmt::format("{}: group size must be a whole number from 1 to {:g}, not {}",
                                              t.where(r, nc), max_group_size, t.columns[nc].text(r)));
          g.n = static_cast<std::size_t>(nv);
          g.mean = t.columns[mc].value(r);
          g.offset = t.columns[mc].offset;  // the reader's exact centring, for differences of means
          g.centred = t.columns[mc].deviation[r];
          if (!std::isfinite(g.mean))
            throw mix::InputError(fmt::format("{}: group mean must be a finite number, not {}", t.where(r, mc),
                                              t.columns[mc].text(r)));
          const double spread = t.columns[sc].value(r);
          if (!(spread >= 0) || !std::isfinite(spread))
            throw mix::InputError(fmt::format("{}: {} must be a finite number >= 0, not {}", t.where(r, sc),
                                              o.sd.empty() ? "CV" : "SD", t.columns[sc].text(r)));
          g.sd = o.sd.empty() ? spread / 100.0 * std::fabs(g.mean) : spread;
          a.groups.push_back(g);
        }
      } else {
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
            auto ok_rows = mix::io::complete_rows(t, {resp}, o.in.drop_missing, &dropped);
            std::vector<char> ok(t.rows(), 0);
            for (auto r : ok_rows) ok[r] = 1;
            const auto& candidates = rows_of(s);
            rows.reserve(candidates.size());
            for (auto r : candidates)
              if (ok[r]) rows.push_back(r);
            if (dropped && &s == &strata.front())
              std::cerr << fmt::format("mixtool: {}: column '{}': dropped {} row(s) with missing values\n", t.source,
                                       a.response, dropped);
          }
          const std::vector<std::size_t>& used = complete ? rows_of(s) : rows;
          check_group_cells(t, roles.group, used);
          auto g = mix::io::group_codes(t, roles.group, used);
          a.own_values.reserve(used.size());
          for (auto r : used) a.own_values.push_back(col.deviation[r]);
          a.own_codes = std::move(g.code);
          a.values = a.own_values;
          a.codes = a.own_codes;
          levels = std::move(g.levels);
          check_finite(t, resp, a.values, &used);
        }
        // The ANOVA now (its group summaries are the analysis's); when it cannot be
        // computed, run_anova repeats it and reports why.
        try {
          a.anova = mix::stats::one_way_anova(a.values, a.codes, levels, o.alpha, a.offset);
          a.groups = a.anova->groups;
        } catch (const mix::Error&) {
          a.groups = mix::stats::summarize_groups(a.values, a.codes, levels, a.offset);
        }
      }
      plan.analyses.push_back(std::move(a));
    }
  }
  return plan;
}

mix::io::Document plan_document(const std::string& command, const Plan& plan) {
  mix::io::Document doc;
  doc.preamble.push_back(fmt::format("mixtool {}: {}", command, plan.table.source));
  for (const auto& d : plan.description) doc.preamble.push_back(d);
  doc.json["source"] = plan.table.source;
  doc.json["analyses"] = nlohmann::json::array();
  return doc;
}

mix::stats::AnovaTable run_anova(const Analysis& a, const StatsOptions& o) {
  auto where = [&]() {
    return fmt::format("{}: {}{}", a.response, a.strata.empty() ? "" : strata_label(a) + ": ", "");
  };
  try {
    if (a.raw) {
      if (a.anova) return *a.anova;
      std::vector<std::string> names;
      for (const auto& g : a.groups) names.push_back(g.name);
      return mix::stats::one_way_anova(a.values, a.codes, names, o.alpha, a.offset);
    }
    return mix::stats::one_way_anova_summary(
        a.groups, o.sd_type == "population" ? mix::stats::SdType::population : mix::stats::SdType::sample, o.alpha);
  } catch (const mix::Error& e) {
    throw mix::Error(where() + e.what(), e.code());
  }
}

}  // namespace mixtool
