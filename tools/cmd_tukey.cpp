// mixtool tukey: all-pairs comparisons (Tukey–Kramer or Games–Howell), or Dunnett
// against a control, Fisher's LSD, Bonferroni, Holm or Scheffé (mix/stats/
// multiple_comparisons.hpp), and the compact letter display, per response and stratum.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "mix/error.hpp"
#include "mix/stats/cld.hpp"
#include "mix/stats/multiple_comparisons.hpp"
#include "mix/stats/tukey.hpp"
#include "cmd_factorial.hpp"
#include "stats_common.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;

struct CompareOptions {
  std::string control, alternative = "two-sided";
};

// The other methods, in PairwiseResult's shape (se and q are the t test's).
mix::stats::PairwiseResult compare(const Analysis& a, const StatsOptions& o, const std::string& method,
                                   const CompareOptions& c, double& critical) {
  const auto& t = run_anova(a);
  mix::stats::ComparisonOptions co;
  co.method = mix::stats::parse_comparison_method(method);
  co.alpha = o.alpha;
  if (c.alternative == "greater") co.alternative = mix::stats::Alternative::greater;
  else if (c.alternative == "less") co.alternative = mix::stats::Alternative::less;
  if (co.method == mix::stats::ComparisonMethod::dunnett) {
    auto it = std::find_if(t.groups.begin(), t.groups.end(), [&](const auto& g) { return g.name == c.control; });
    if (it == t.groups.end()) {
      std::vector<std::string> names;
      for (const auto& g : t.groups) names.push_back(g.name);
      throw mix::InputError(fmt::format("--control: no group '{}' in {} (groups: {})", c.control, a.response,
                                        fmt::join(names, ", ")));
    }
    co.control = std::size_t(it - t.groups.begin());
  }
  const auto r = mix::stats::multiple_comparisons(t.groups, t.ms_within, t.df_within, co);
  critical = r.critical;
  mix::stats::PairwiseResult out;
  out.alpha = r.alpha;
  out.groups = r.groups;
  out.mse = r.mse;
  out.df_error = r.df_error;
  for (const auto& x : r.comparisons) {
    mix::stats::PairComparison p;
    p.a = x.a;
    p.b = x.b;
    p.diff = x.diff;
    p.se = x.se;
    p.q = x.t;
    p.df = r.df_error;
    p.lwr = x.lwr;
    p.upr = x.upr;
    p.p_adj = x.p_adj;
    p.significant = x.significant;
    out.pairs.push_back(p);
  }
  return out;
}

std::string method_title(const std::string& m) {
  if (m == "tukey") return "Tukey HSD (Tukey-Kramer";
  if (m == "games-howell") return "Games-Howell (Welch df";
  if (m == "dunnett") return "Dunnett vs control (multivariate t";
  if (m == "lsd") return "Fisher's LSD (unadjusted t";
  if (m == "bonferroni") return "Bonferroni-adjusted t tests (pooled SD";
  if (m == "holm") return "Holm-adjusted t tests (pooled SD";
  return "Scheffe (F on k-1 df";
}

void run(const StatsOptions& o, const std::string& method, const CompareOptions& copt, bool with_anova) {
  const bool classic = method == "tukey" || method == "games-howell";
  if (!classic && method != "dunnett" && method != "lsd" && method != "bonferroni" && method != "holm" &&
      method != "scheffe")
    throw mix::InputError(fmt::format(
        "--method must be 'tukey', 'games-howell', 'dunnett', 'lsd', 'bonferroni', 'holm' or 'scheffe', not '{}'",
        method));
  if (copt.alternative != "two-sided" && copt.alternative != "greater" && copt.alternative != "less")
    throw mix::InputError(
        fmt::format("--alternative must be 'two-sided', 'greater' or 'less', not '{}'", copt.alternative));
  if (method == "dunnett" && copt.control.empty()) throw mix::InputError("--method dunnett needs --control GROUP");
  if (method != "dunnett" && !copt.control.empty()) throw mix::InputError("--control is used with --method dunnett only");
  if (method != "dunnett" && copt.alternative != "two-sided")
    throw mix::InputError("--alternative is used with --method dunnett only");
  const auto format = mix::io::parse_format(o.out.format);
  if (with_anova && format == mix::io::Format::csv)
    throw mix::InputError("--anova is not available with --format csv (its columns are mixtool anova's: run "
                          "'mixtool anova --format csv' for that table)");
  Plan plan = plan_analyses(o);
  mix::io::Document doc = plan_document("tukey", plan);
  // CSV: one tidy table; `table` says whether a row is a pair or a group's letters, and
  // the strata are columns of their own.
  mix::io::TextTable csv;
  std::vector<std::string> strata_cols;
  for (auto c : plan.one_way.roles.strata) strata_cols.push_back(plan.table.columns[c].name);
  csv.id = "tukey";  // the file name with -o DIR/
  csv.header = {"table", "response"};
  for (const auto& s : strata_cols) csv.header.push_back(s);
  const std::size_t first = csv.header.size();
  for (const char* h : {"method", "a", "b", "diff", "lwr", "upr", "p_adj", "significant", "group", "n", "mean", "letters"})
    csv.header.push_back(h);
  auto csv_row = [&](const Analysis& a, const char* table) -> std::vector<Cell>& {
    std::vector<Cell> row(csv.header.size());
    row[0] = table;
    row[1] = a.response;
    for (std::size_t i = 0; i < a.strata.size() && i < strata_cols.size(); ++i) row[2 + i] = a.strata[i].second;
    csv.rows.push_back(std::move(row));
    return csv.rows.back();
  };
  auto exact = [](double v) { return std::isfinite(v) ? Cell::sig(v, 17) : Cell::missing(); };
  const bool want_json = format == mix::io::Format::json, want_csv = format == mix::io::Format::csv;
  for (const auto& a : plan.one_way.analyses) {
    if (skip_failed(a, doc)) continue;
    // --anova: mixtool anova's tables first, from the same read of the file.
    std::optional<AnovaOutput> anova;
    if (with_anova) {
      anova = anova_output(a, false);
      doc.tables.push_back(std::move(anova->groups));
      doc.tables.push_back(std::move(anova->table));
      anova->json.erase("response");
      anova->json.erase("strata");
    }
    mix::stats::PairwiseResult r;
    double critical = 0;
    if (method == "tukey") {
      r = mix::stats::tukey_hsd(run_anova(a));
    } else if (method == "games-howell") {
      r = mix::stats::games_howell(a.groups, o.alpha);  // the plan's groups carry sample SDs
    } else {
      r = compare(a, o, method, copt, critical);
    }
    const std::size_t k = r.groups.size();
    const std::vector<double> means = mix::stats::common_origin_means(r.groups);  // ranked on the centred means
    const auto cld = mix::stats::compact_letter_display(r);

    const std::string label = a.response + (a.strata.empty() ? "" : ", " + strata_label(a));
    const std::string strata = strata_label(a);
    mix::io::TextTable pairs;
    pairs.title = fmt::format("{}, alpha = {}): {}", method_title(method), o.alpha, label);
    pairs.header = {"Pair", "diff", "lwr", "upr", "p adj", "Significant"};  // R's TukeyHSD names
    nlohmann::json jpairs = nlohmann::json::array();
    for (const auto& p : r.pairs) {
      const auto& ga = r.groups[p.a];
      const auto& gb = r.groups[p.b];
      if (want_csv) {
        auto& row = csv_row(a, "pairs");
        const Cell cells[] = {method, ga.name, gb.name, exact(p.diff), exact(p.lwr), exact(p.upr), exact(p.p_adj),
                              p.significant ? "true" : "false"};
        for (std::size_t i = 0; i < std::size(cells); ++i) row[first + i] = cells[i];
        continue;
      }
      if (!want_json) {
        pairs.rows.push_back({ga.name + "-" + gb.name, Cell::sig(p.diff, 5), Cell::sig(p.lwr, 5),
                              Cell::sig(p.upr, 5), Cell::fixed(p.p_adj, 4), p.significant ? "yes" : "no"});
        continue;
      }
      jpairs.push_back({{"a", ga.name}, {"b", gb.name}, {"diff", mix::io::json_number(p.diff)},
                        {"lwr", mix::io::json_number(p.lwr)}, {"upr", mix::io::json_number(p.upr)},
                        {"p_adj", mix::io::json_number(p.p_adj)}, {"significant", p.significant},
                        {"se", mix::io::json_number(p.se)}, {"df", mix::io::json_number(p.df)}});
      if (!classic) jpairs.back()["t"] = mix::io::json_number(p.q);
    }
    if (method == "tukey")
      pairs.notes.push_back(fmt::format("MSE = {:.6g} on {:g} df; studentized range q(1-alpha; k = {}, df) = {:.4f}",
                                        r.mse, r.df_error, k, r.q_crit));
    if (!classic) {
      pairs.notes.push_back(
          std::isnan(critical)
              ? fmt::format("MSE = {:.6g} on {:g} df; Holm's step-down has no simultaneous intervals", r.mse, r.df_error)
              : fmt::format("MSE = {:.6g} on {:g} df; critical value {:.4f}{}", r.mse, r.df_error, critical,
                            method == "dunnett" && copt.alternative != "two-sided"
                                ? fmt::format(" (one-sided: {} than the control)", copt.alternative)
                                : ""));
      if (method == "dunnett")
        pairs.notes.push_back(fmt::format("Dunnett: each group minus the control {}; letters compare each group with "
                                          "the control only",
                                          copt.control));
    }
    mix::io::TextTable letters;
    letters.title = "Letter display (groups sharing a letter are not significantly different): " + label;
    letters.header = {"Group", "n", "Mean", "Letters"};
    std::vector<std::size_t> order(k);
    for (std::size_t i = 0; i < k; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](auto x, auto y) { return means[x] > means[y]; });
    nlohmann::json jletters = nlohmann::json::object();
    for (auto g : order) {
      if (want_csv) {
        auto& row = csv_row(a, "letters");
        row[first] = method;
        row[first + 8] = r.groups[g].name;
        row[first + 9] = Cell::integer((long long)r.groups[g].n);
        row[first + 10] = exact(r.groups[g].mean);
        row[first + 11] = cld.letters[g];
      }
      letters.rows.push_back({r.groups[g].name, Cell::integer((long long)r.groups[g].n), Cell::sig(r.groups[g].mean, 6),
                              cld.letters[g]});
    }
    for (std::size_t g = 0; g < k; ++g) jletters[r.groups[g].name] = cld.letters[g];
    doc.json["analyses"].push_back({{"response", a.response}, {"strata", strata_json(a)}, {"method", method},
                                    {"alpha", o.alpha}, {"pairs", jpairs}, {"letters", jletters}});
    if (anova) doc.json["analyses"].back()["anova"] = std::move(anova->json);
    if (!classic) {
      auto& ja = doc.json["analyses"].back();
      ja["critical"] = mix::io::json_number(critical);
      ja["mse"] = mix::io::json_number(r.mse);
      ja["df_error"] = r.df_error;
      if (method == "dunnett") {
        ja["control"] = copt.control;
        ja["alternative"] = copt.alternative;
      }
    }
    doc.tables.push_back(std::move(pairs));
    doc.tables.push_back(std::move(letters));
  }
  if (want_csv) doc.tables = {csv};
  emit(doc, o.out);
}

}  // namespace

void register_tukey(CLI::App& app) {
  auto o = std::make_shared<StatsOptions>();
  auto method = std::make_shared<std::string>("tukey");
  auto copt = std::make_shared<CompareOptions>();
  auto with_anova = std::make_shared<bool>(false);
  auto* cmd = add_table_command(app, "tukey",
                                "Multiple comparisons (Tukey HSD, Games-Howell, Dunnett, LSD, Bonferroni, Holm, "
                                "Scheffe) with compact letter display",
                                o->in, o->out, [o, method, copt, with_anova] { run(*o, *method, *copt, *with_anova); });
  add_stats_options(cmd, *o);
  cmd->add_option("--method", *method,
                  "tukey (Tukey-Kramer), games-howell, dunnett (vs --control), lsd, bonferroni, holm or scheffe")
      ->capture_default_str();
  cmd->add_option("--control", copt->control, "--method dunnett: the control group");
  cmd->add_flag("--anova", *with_anova,
                "Also print the one-way ANOVA (as mixtool anova) before the comparisons, from the same read of the file");
  cmd->add_option("--alternative", copt->alternative, "--method dunnett: two-sided, greater or less (group - control)")
      ->capture_default_str();
}

}  // namespace mixtool
