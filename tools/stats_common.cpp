#include "stats_common.hpp"

#include <fmt/format.h>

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

}  // namespace mixtool
