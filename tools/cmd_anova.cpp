// mixtool anova: one-way ANOVA per response and stratum, in the report's layout.
#include <fmt/format.h>

#include <cmath>

#include "mix/error.hpp"
#include "cmd_factorial.hpp"
#include "stats_common.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;

// CSV is one tidy table: a `table` column says which of the document's tables a row
// belongs to (groups, anova, brown_forsythe, welch); the strata are columns of their own.
struct CsvRows {
  mix::io::TextTable t;
  std::vector<std::string> strata;  // column names
  CsvRows(const Plan& plan) {
    for (auto c : plan.one_way.roles.strata) strata.push_back(plan.table.columns[c].name);
    t.id = "anova";  // the file name with -o DIR/
    t.header = {"table", "response"};
    for (const auto& s : strata) t.header.push_back(s);
    for (const char* h : {"group", "n", "mean", "sd", "source", "ss", "df", "df2", "ms", "f", "p_value", "f_crit"})
      t.header.push_back(h);
  }
  // One row: the named cells filled, the others empty.
  void add(const Analysis& a, const std::string& table, const std::vector<std::pair<std::string, Cell>>& cells) {
    std::vector<Cell> row(t.header.size());
    row[0] = table;
    row[1] = a.response;
    for (std::size_t i = 0; i < a.strata.size() && i < strata.size(); ++i) row[2 + i] = a.strata[i].second;
    for (const auto& [name, cell] : cells)
      for (std::size_t c = 0; c < t.header.size(); ++c)
        if (t.header[c] == name) row[c] = cell;
    t.rows.push_back(std::move(row));
  }
};

Cell exact(double v) { return std::isfinite(v) ? Cell::sig(v, 17) : Cell::missing(); }

void run(const StatsOptions& o, bool welch) {
  Plan plan = plan_analyses(o);
  mix::io::Document doc = plan_document("anova", plan);
  CsvRows csv(plan);
  const auto format = mix::io::parse_format(o.out.format);
  for (const auto& a : plan.one_way.analyses) {
    if (skip_failed(a, doc)) continue;
    const auto& t = run_anova(a);
    AnovaOutput out = anova_output(a, welch);
    auto& groups = out.groups;
    auto& table = out.table;
    nlohmann::json& j = out.json;
    doc.json["analyses"].push_back(j);
    if (format == mix::io::Format::csv) {
      using mix::io::Cell;
      for (const auto& g : t.groups)
        csv.add(a, "groups", {{"group", g.name}, {"n", Cell::integer((long long)g.n)}, {"mean", exact(g.mean)},
                              {"sd", exact(g.sd)}});
      csv.add(a, "anova", {{"source", "Between Groups"}, {"ss", exact(t.ss_between)},
                           {"df", Cell::integer((long long)t.df_between)}, {"ms", exact(t.ms_between)},
                           {"f", exact(t.f)}, {"p_value", exact(t.p)}, {"f_crit", exact(t.f_crit)}});
      csv.add(a, "anova", {{"source", "Within Groups"}, {"ss", exact(t.ss_within)},
                           {"df", Cell::integer((long long)t.df_within)}, {"ms", exact(t.ms_within)}});
      csv.add(a, "anova", {{"source", "Total"}, {"ss", exact(t.ss_total)}, {"df", Cell::integer((long long)t.df_total)}});
      if (a.raw) {
        const auto bf = mix::stats::brown_forsythe(a.values, a.codes, a.groups.size());
        csv.add(a, "brown_forsythe", {{"source", "Brown-Forsythe"}, {"df", exact(bf.df1)}, {"df2", exact(bf.df2)},
                                      {"f", exact(bf.f)}, {"p_value", exact(bf.p)}});
      }
      // Welch's ANOVA needs n >= 2 and SD > 0 in every group: otherwise its cells are empty.
      bool welch_defined = true;
      for (const auto& g : t.groups) welch_defined = welch_defined && g.n >= 2 && g.sd > 0;
      if (welch_defined) {
        const auto w = mix::stats::welch_anova(t.groups);
        csv.add(a, "welch", {{"source", "Welch"}, {"df", exact(w.df1)}, {"df2", exact(w.df2)}, {"f", exact(w.f)},
                             {"p_value", exact(w.p)}});
      } else {
        csv.add(a, "welch", {{"source", "Welch"}});
      }
    }
    doc.tables.push_back(std::move(groups));
    doc.tables.push_back(std::move(table));
  }
  if (format == mix::io::Format::csv) doc.tables = {csv.t};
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
