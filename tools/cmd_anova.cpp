// mixtool anova: one-way ANOVA per response and stratum, in the report's layout.
#include <fmt/format.h>

#include "cmd_factorial.hpp"
#include "stats_common.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;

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

void run(const StatsOptions& o, bool welch) {
  Plan plan = plan_analyses(o);
  mix::io::Document doc = plan_document("anova", plan);
  // CSV is one long table: one row per analysis and source of variation.
  mix::io::TextTable csv;
  csv.header = {"response", "strata", "source", "ss", "df", "ms", "f", "p_value", "f_crit"};
  const auto format = mix::io::parse_format(o.out.format);
  for (const auto& a : plan.one_way.analyses) {
    if (skip_failed(a, doc)) continue;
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
    doc.json["analyses"].push_back(j);
    const std::string strata = strata_label(a);
    csv.rows.push_back({a.response, strata, "Between Groups", Cell::sig(t.ss_between, 17), Cell::integer((long long)t.df_between),
                        Cell::sig(t.ms_between, 17), Cell::sig(t.f, 17), Cell::sig(t.p, 17), Cell::sig(t.f_crit, 17)});
    csv.rows.push_back({a.response, strata, "Within Groups", Cell::sig(t.ss_within, 17), Cell::integer((long long)t.df_within),
                        Cell::sig(t.ms_within, 17), "", "", ""});
    csv.rows.push_back({a.response, strata, "Total", Cell::sig(t.ss_total, 17), Cell::integer((long long)t.df_total), "", "", "", ""});
    doc.tables.push_back(std::move(groups));
    doc.tables.push_back(std::move(table));
  }
  if (format == mix::io::Format::csv) doc.tables = {csv};
  emit(doc, o.out);
}

}  // namespace

void register_anova(CLI::App& app) {
  auto o = std::make_shared<StatsOptions>();
  auto welch = std::make_shared<bool>(false);
  auto fo = std::make_shared<FactorialCliOptions>();
  auto* cmd = add_table_command(app, "anova",
                                "One-way ANOVA per response (and stratum), as in the report's Tables 5.22-5.43; "
                                "factorial ANOVA with --factors",
                                o->in, o->out, [o, welch, fo] {
                                  if (!fo->factors.empty()) run_factorial(*o, *fo);
                                  else run(*o, *welch);
                                });
  add_stats_options(cmd, *o);
  add_factorial_options(cmd, *fo);
  cmd->add_flag("--welch", *welch, "Also print Welch's ANOVA for unequal variances");
}

}  // namespace mixtool
