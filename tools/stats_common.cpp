#include "stats_common.hpp"

#include <fmt/format.h>

#include <cmath>
#include <iostream>

#include "mix/error.hpp"
#include "mix/io/output.hpp"

namespace mixtool {

void add_stats_options(CLI::App* cmd, StatsOptions& o) {
  cmd->add_option("--group", o.group, "Grouping column (default: the first text column)");
  cmd->add_option("--value", o.value,
                  "Response column(s), comma-separated (default: every numeric response; summary input: mean columns)");
  cmd->add_option("--by", o.by, "Strata column(s): one analysis per combination (default: inferred; 'none': no strata)");
  cmd->add_option("--alpha", o.alpha, "Significance level")->capture_default_str();
  cmd->add_flag("--summary", o.summary,
                "Input holds one row per group: mean, SD or CV, and n (recognised by column names without this flag)");
  cmd->add_flag("--raw", o.raw, "Input holds raw observations, even when its column names look like a summary");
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

Plan plan_analyses(const StatsOptions& o) {
  mix::io::OneWayRequest req;
  if (!o.group.empty()) req.group = o.group;
  req.responses = split_list(o.value);
  if (o.by == "none") req.by = std::vector<std::string>{};
  else if (!o.by.empty()) req.by = split_list(o.by);
  req.alpha = o.alpha;
  req.drop_missing = o.in.drop_missing;
  if (o.sd_type != "sample" && o.sd_type != "population")
    throw mix::InputError(fmt::format("--sd-type must be 'sample' or 'population', not '{}'", o.sd_type));
  req.sd_type = o.sd_type == "population" ? mix::stats::SdType::population : mix::stats::SdType::sample;
  const bool named = !o.mean.empty() || !o.n.empty() || !o.sd.empty() || !o.cv.empty();
  if (o.raw && (o.summary || named)) throw mix::InputError("--raw cannot be combined with --summary, --mean, --sd, --cv or --n");
  if (named) {
    if (o.mean.empty() || o.n.empty() || (o.sd.empty() == o.cv.empty()))
      throw mix::InputError(fmt::format("{} needs --mean COL, --n COL and exactly one of --sd COL or --cv COL{}",
                                        o.summary ? "--summary" : "summary input",
                                        o.summary ? " (or none of them: columns paired by name)" : ""));
    if (!req.responses.empty()) throw mix::InputError("--value is not used with --mean (the response is the mean column)");
    req.summary.push_back({o.mean, o.sd.empty() ? o.cv : o.sd, o.n, o.sd.empty()});
  }
  req.shape = o.raw                   ? mix::io::InputShape::raw
              : o.summary || named    ? mix::io::InputShape::summary
                                      : mix::io::InputShape::automatic;
  Plan plan;
  plan.table = load_table(o.in);
  plan.one_way = mix::io::plan_one_way(plan.table, req);
  for (const auto& n : plan.one_way.notes) std::cerr << "mixtool: " << n << '\n';
  return plan;
}

mix::io::Document plan_document(const std::string& command, const Plan& plan) {
  mix::io::Document doc;
  doc.preamble.push_back(fmt::format("mixtool {}: {}", command, plan.table.source));
  for (const auto& d : plan.one_way.description) doc.preamble.push_back(with_flags(d));
  doc.json["source"] = plan.table.source;
  if (plan.one_way.summary) {
    nlohmann::json s;
    s["recognised_by_name"] = plan.one_way.detected;
    s["sd_type"] = plan.one_way.sd_type == mix::stats::SdType::sample ? "sample" : "population";
    s["columns"] = nlohmann::json::array();
    for (const auto& p : plan.one_way.pairs)
      s["columns"].push_back({{"mean", p.mean}, {p.spread_is_cv ? "cv_pct" : "sd", p.spread}, {"n", p.n}});
    doc.json["summary_input"] = s;
  }
  doc.json["analyses"] = nlohmann::json::array();
  return doc;
}

namespace {
std::string where(const Analysis& a) {
  return fmt::format("{}: {}", a.response, a.strata.empty() ? "" : strata_label(a) + ": ");
}
}  // namespace

const mix::stats::AnovaTable& run_anova(const Analysis& a) {
  if (!a.anova) throw mix::Error(where(a) + a.problem, a.problem_code);
  return *a.anova;
}

bool skip_failed(const Analysis& a, mix::io::Document& doc) {
  if (a.anova) return false;
  const std::string message = with_flags(where(a) + a.problem);
  std::cerr << "mixtool: error: " << mix::io::printable(message) << '\n';
  doc.notes.push_back("Not analysed: " + message);
  doc.json["analyses"].push_back({{"response", a.response}, {"strata", strata_json(a)}, {"error", a.problem}});
  fail_after_output(a.problem_code);
  return true;
}

namespace {
nlohmann::json anova_json(const Analysis& a, const mix::stats::AnovaTable& t) {
  using mix::io::json_number;
  nlohmann::json j;
  j["response"] = a.response;
  j["strata"] = strata_json(a);
  j["groups"] = nlohmann::json::array();
  for (const auto& g : t.groups)
    j["groups"].push_back({{"name", g.name}, {"n", g.n}, {"mean", json_number(g.mean)}, {"sd", json_number(g.sd)}});
  j["between"] = {{"ss", json_number(t.ss_between)}, {"df", t.df_between}, {"ms", json_number(t.ms_between)},
                  {"f", json_number(t.f)},           {"p", json_number(t.p)},   {"f_crit", json_number(t.f_crit)}};
  j["within"] = {{"ss", json_number(t.ss_within)}, {"df", t.df_within}, {"ms", json_number(t.ms_within)}};
  j["total"] = {{"ss", json_number(t.ss_total)}, {"df", t.df_total}};
  j["alpha"] = t.alpha;
  return j;
}
}  // namespace

AnovaOutput anova_output(const Analysis& a, bool welch) {
  using mix::io::Cell;
  const auto& t = run_anova(a);
  const std::string label = a.response + (a.strata.empty() ? "" : ", " + strata_label(a));
  mix::io::TextTable groups;
  groups.title = "ANOVA: " + label;
  groups.header = {"Groups", "Count", "Mean", "SD"};
  for (const auto& g : t.groups)
    groups.rows.push_back({g.name, Cell::integer(static_cast<long long>(g.n)), Cell::sig(g.mean, 6), Cell::sig(g.sd, 4)});
  mix::io::TextTable table;
  table.header = {"Source of Variation", "SS", "df", "MS", "F", "P-value", "F crit"};
  table.rows.push_back({"Between Groups", Cell::sig(t.ss_between, 8), Cell::integer((long long)t.df_between),
                        Cell::sig(t.ms_between, 8), Cell::fixed(t.f, 3), Cell::sci(t.p, 2), Cell::fixed(t.f_crit, 3)});
  table.rows.push_back({"Within Groups", Cell::sig(t.ss_within, 8), Cell::integer((long long)t.df_within),
                        Cell::sig(t.ms_within, 8), "", "", ""});
  table.rows.push_back({"Total", Cell::sig(t.ss_total, 8), Cell::integer((long long)t.df_total), "", "", "", ""});
  table.notes.push_back(t.p < t.alpha
                            ? fmt::format("Means differ significantly (p = {:.3g} < alpha = {}).", t.p, t.alpha)
                            : fmt::format("No significant difference between means (p = {:.3g} >= alpha = {}).", t.p, t.alpha));
  nlohmann::json j = anova_json(a, t);
  if (a.raw) {
    const auto bf = mix::stats::brown_forsythe(a.values, a.codes, a.groups.size());
    j["brown_forsythe"] = {{"f", mix::io::json_number(bf.f)}, {"df1", bf.df1}, {"df2", bf.df2},
                           {"p", mix::io::json_number(bf.p)}};
    if (std::isfinite(bf.p)) {
      const bool differ = bf.p < t.alpha;
      j["variances_differ"] = differ;
      table.notes.push_back(fmt::format("Brown-Forsythe test of equal variances: F({:g}, {:g}) = {:.3f}, p = {:.3g}{}",
                                        bf.df1, bf.df2, bf.f, bf.p,
                                        differ ? " -- variances differ significantly: prefer --welch and "
                                                 "'mixtool tukey --method games-howell'"
                                               : ""));
    }
  }
  if (welch) {
    const auto w = mix::stats::welch_anova(t.groups);
    j["welch"] = {{"f", mix::io::json_number(w.f)}, {"df1", w.df1}, {"df2", w.df2}, {"p", mix::io::json_number(w.p)}};
    table.notes.push_back(fmt::format("Welch's ANOVA: F({:g}, {:.2f}) = {:.3f}, p = {:.3g}", w.df1, w.df2, w.f, w.p));
  }
  return {std::move(groups), std::move(table), std::move(j)};
}

}  // namespace mixtool
