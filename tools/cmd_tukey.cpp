// mixtool tukey: all-pairs comparisons (Tukey–Kramer or Games–Howell) and the
// compact letter display, per response and stratum.
#include <fmt/format.h>

#include "mix/error.hpp"
#include "mix/stats/cld.hpp"
#include "mix/stats/tukey.hpp"
#include "stats_common.hpp"

namespace mixtool {
namespace {

using mix::io::Cell;

void run(const StatsOptions& o, const std::string& method) {
  if (method != "tukey" && method != "games-howell")
    throw mix::InputError(fmt::format("--method must be 'tukey' or 'games-howell', not '{}'", method));
  Plan plan = plan_analyses(o);
  mix::io::Document doc = plan_document("tukey", plan);
  mix::io::TextTable csv;
  csv.header = {"response", "strata", "method", "a", "b", "diff", "lwr", "upr", "p_adj", "significant"};
  const auto format = mix::io::parse_format(o.out.format);
  const bool want_json = format == mix::io::Format::json, want_csv = format == mix::io::Format::csv;
  for (const auto& a : plan.analyses) {
    mix::stats::PairwiseResult r;
    if (method == "tukey") {
      const auto t = run_anova(a, o);
      r = mix::stats::tukey_hsd(t);
    } else {
      r = mix::stats::games_howell(a.groups, o.alpha);
    }
    const std::size_t k = r.groups.size();
    const std::vector<double> means = mix::stats::common_origin_means(r.groups);  // ranked on the centred means
    const auto cld = mix::stats::compact_letter_display(r);

    const std::string label = a.response + (a.strata.empty() ? "" : ", " + strata_label(a));
    const std::string strata = strata_label(a);
    mix::io::TextTable pairs;
    pairs.title = fmt::format("{} ({}, alpha = {}): {}", method == "tukey" ? "Tukey HSD" : "Games-Howell",
                              method == "tukey" ? "Tukey-Kramer" : "Welch df", o.alpha, label);
    pairs.header = {"Pair", "Diff", "Lower", "Upper", "p adj", "Significant"};
    nlohmann::json jpairs = nlohmann::json::array();
    for (const auto& p : r.pairs) {
      const auto& ga = r.groups[p.a];
      const auto& gb = r.groups[p.b];
      if (want_csv) {
        csv.rows.push_back({a.response, strata, method, ga.name, gb.name, Cell::sig(p.diff, 17), Cell::sig(p.lwr, 17),
                            Cell::sig(p.upr, 17), Cell::sig(p.p_adj, 17), p.significant ? "true" : "false"});
        continue;
      }
      if (!want_json) {
        pairs.rows.push_back({ga.name + " - " + gb.name, Cell::sig(p.diff, 5), Cell::sig(p.lwr, 5),
                              Cell::sig(p.upr, 5), Cell::fixed(p.p_adj, 4), p.significant ? "yes" : "no"});
        continue;
      }
      jpairs.push_back({{"a", ga.name}, {"b", gb.name}, {"diff", mix::io::json_number(p.diff)},
                        {"lwr", mix::io::json_number(p.lwr)}, {"upr", mix::io::json_number(p.upr)},
                        {"p_adj", mix::io::json_number(p.p_adj)}, {"significant", p.significant},
                        {"se", mix::io::json_number(p.se)}, {"df", mix::io::json_number(p.df)}});
    }
    if (method == "tukey")
      pairs.notes.push_back(fmt::format("MSE = {:.6g} on {:g} df; studentized range q(1-alpha; k = {}, df) = {:.4f}",
                                        r.mse, r.df_error, k, r.q_crit));
    mix::io::TextTable letters;
    letters.title = "Letter display (groups sharing a letter are not significantly different): " + label;
    letters.header = {"Group", "n", "Mean", "Letters"};
    std::vector<std::size_t> order(k);
    for (std::size_t i = 0; i < k; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](auto x, auto y) { return means[x] > means[y]; });
    nlohmann::json jletters = nlohmann::json::object();
    for (auto g : order) {
      letters.rows.push_back({r.groups[g].name, Cell::integer((long long)r.groups[g].n), Cell::sig(r.groups[g].mean, 6),
                              cld.letters[g]});
    }
    for (std::size_t g = 0; g < k; ++g) jletters[r.groups[g].name] = cld.letters[g];
    doc.json["analyses"].push_back({{"response", a.response}, {"strata", strata_json(a)}, {"method", method},
                                    {"alpha", o.alpha}, {"pairs", jpairs}, {"letters", jletters}});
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
  auto* cmd = add_table_command(app, "tukey", "All-pairs comparisons (Tukey HSD / Games-Howell) with compact letter display",
                                o->in, o->out, [o, method] { run(*o, *method); });
  add_stats_options(cmd, *o);
  cmd->add_option("--method", *method, "tukey (Tukey-Kramer) or games-howell")->capture_default_str();
}

}  // namespace mixtool
