// Report section: the statistical analysis of the report's Sections 5.5-5.6 —
// ANOVA from the printed summaries next to the published tables, Tukey pairs,
// letter displays with their figures, and the correlation matrices.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"
#include "mix/stats/anova.hpp"
#include "mix/stats/cld.hpp"
#include "mix/stats/correlation.hpp"
#include "mix/stats/tukey.hpp"
#include "mix/io/analysis_plan.hpp"
#include "section.hpp"

namespace mix::report::detail {
namespace {

using io::Cell;

struct Property {
  std::string file, test, property, mean_col, cv_col, label, unit;
  double ss_scale;  // the report's SS unit over ours (BBR stiffness: MPa^2 vs GPa^2)
};

const std::vector<Property>& properties() {
  static const std::vector<Property> p = {
      {"bbr_creep.csv", "bbr_creep", "stiffness_60s", "stiffness_60s_GPa_mean", "stiffness_60s_cv_pct",
       "BBR creep stiffness S(60 s)", "GPa", 1e6},
      {"bbr_creep.csv", "bbr_creep", "m_value_60s", "m_value_60s_mean", "m_value_60s_cv_pct", "BBR m-value at 60 s",
       "-", 1},
      {"bbr_strength.csv", "bbr_strength", "failure_strength", "failure_strength_MPa_mean", "failure_strength_cv_pct",
       "BBR failure strength", "MPa", 1},
      {"bbr_strength.csv", "bbr_strength", "failure_strain", "failure_strain_mean", "failure_strain_cv_pct",
       "BBR failure strain", "%", 1},
      {"idt_creep.csv", "idt_creep", "stiffness_60s", "stiffness_60s_GPa_mean", "stiffness_60s_cv_pct",
       "IDT creep stiffness S(60 s)", "GPa", 1},
      {"idt_creep.csv", "idt_creep", "stiffness_500s", "stiffness_500s_GPa_mean", "stiffness_500s_cv_pct",
       "IDT creep stiffness S(500 s)", "GPa", 1},
      {"scb.csv", "scb", "fracture_energy", "fracture_energy_kJ_m2_mean", "fracture_energy_cv_pct",
       "SCB fracture energy Gf", "kJ/m2", 1},
      {"scb.csv", "scb", "fracture_toughness", "fracture_toughness_MPa_m05_mean", "fracture_toughness_cv_pct",
       "SCB fracture toughness KIc", "MPa m^0.5", 1},
  };
  return p;
}

struct PublishedRow {
  std::string table;
  double ss = NAN, df = NAN, ms = NAN, f = NAN, p = NAN;
};
struct Published {
  std::string table;
  PublishedRow between, within, total;
};

// Published ANOVA tables keyed by test/property/temperature (first table only
// when a key repeats, e.g. Table 5.43's two comparisons are shown separately).
std::map<std::string, Published> read_published(const io::Table& t) {
  std::map<std::string, Published> out;
  auto num = [&](const char* col, std::size_t r) {
    const auto& c = t.column(col);
    return c.is_numeric() && !c.is_missing(r) ? c.value(r) : NAN;
  };
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::string key = t.column("test").text(r) + "/" + t.column("property").text(r) + "/" +
                      t.column("temperature_C").text(r);
    if (auto c = t.find("comparison"); c && !t.columns[*c].is_missing(r)) key += "/" + t.columns[*c].text(r);
    auto& p = out[key];
    p.table = t.column("table").text(r);
    PublishedRow row{p.table, num("ss", r), num("df", r), num("ms", r), num("f", r), num("p_value", r)};
    const std::string src = t.column("source").text(r);
    if (src == "Between Groups") p.between = row;
    else if (src == "Within Groups") p.within = row;
    else p.total = row;
  }
  return out;
}

std::string slug(std::string s) {
  for (auto& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

Cell maybe(double v, int sig) { return std::isfinite(v) ? Cell::sig(v, sig) : Cell(""); }

}  // namespace

// Means with SD error bars and the letters above, as in the report's Figures 5.20-5.35 (b).
io::Figure letters_figure(const stats::PairwiseResult& r, const stats::LetterDisplay& cld, const std::string& label,
                          const std::string& unit) {
  io::Figure f;
  f.title = label;
  f.xlabel = "Mixture";
  f.ylabel = unit == "-" ? label : label + ", " + unit;
  io::Series bars, letters;
  bars.title = "mean +/- SD";
  bars.style = "yerrorbars";
  bars.color = "#1f4e79";
  letters.style = "labels";
  double top = 0;
  for (std::size_t i = 0; i < r.groups.size(); ++i) {
    const auto& g = r.groups[i];
    bars.x.push_back(double(i + 1));
    bars.y.push_back(g.mean);
    bars.y_low.push_back(g.mean - g.sd);
    bars.y_high.push_back(g.mean + g.sd);
    letters.x.push_back(double(i + 1));
    letters.y.push_back(g.mean + g.sd);
    letters.labels.push_back(cld.letters[i]);
    top = std::max(top, g.mean + g.sd);
    f.xtics.emplace_back(double(i + 1), g.name);
  }
  f.series = {bars, letters};
  f.xrange = std::make_pair(0.3, double(r.groups.size()) + 0.7);
  f.yrange = std::make_pair(0.0, top * 1.15);
  f.key = "top right";
  return f;
}

// Simultaneous intervals of every pair, as in the report's Figures 5.20-5.35 (a).
io::Figure intervals_figure(const stats::PairwiseResult& r, const std::string& label, const std::string& unit) {
  io::Figure f;
  f.title = fmt::format("Tukey {:.0f}% simultaneous intervals: {}", 100 * (1 - r.alpha), label);
  f.xlabel = unit == "-" ? "Difference of means" : "Difference of means, " + unit;
  f.ylabel = "";
  io::Series sig, ns;
  sig.title = "significant";
  sig.style = ns.style = "xerrorbars";
  sig.color = "#c0392b";
  ns.title = "not significant";
  ns.color = "#7f8c8d";
  const std::size_t m = r.pairs.size();
  for (std::size_t i = 0; i < m; ++i) {
    const auto& p = r.pairs[i];
    auto& s = p.significant ? sig : ns;
    const double y = double(m - i);
    s.x.push_back(p.diff);
    s.y.push_back(y);
    s.y_low.push_back(p.lwr);
    s.y_high.push_back(p.upr);
    f.ytics.emplace_back(y, r.groups[p.a].name + "-" + r.groups[p.b].name);
  }
  f.series = {sig, ns};
  f.yrange = std::make_pair(0.3, double(m) + 0.7);
  f.extra.push_back("set arrow from 0, graph 0 to 0, graph 1 nohead dt 2 lc rgb '#333333'");
  f.extra.push_back("set ytics font ',8'");
  f.height = std::max(560, int(18 * m + 120));
  f.key = "outside top center horizontal";  // below the axis title it overlapped it
  return f;
}

namespace {

void anova_section(SectionWriter& w) {
  const auto published = read_published(w.dataset("anova_published.csv"));
  std::set<std::string> used;
  std::vector<std::string> differ, same;  // ANOVA labels, for the findings
  io::TextTable summary;
  summary.title = "Summary: recomputed ANOVA against the published tables";
  summary.header = {"Report table", "Property", "Temperature, C", "F", "F (report)", "p", "p (report)",
                    "Significant at 0.05", "Letter groups"};
  for (const auto& prop : properties()) {
    const io::Table t = w.dataset(prop.file);
    const auto& mix = t.column("mix");
    const auto& temp = t.column("temperature_C");
    const auto& n = io::numeric_column(t, "n");
    const auto& mean = io::numeric_column(t, prop.mean_col);
    const auto& cv = io::numeric_column(t, prop.cv_col);
    std::vector<double> temps;
    for (std::size_t r = 0; r < t.rows(); ++r)
      if (std::find(temps.begin(), temps.end(), temp.value(r)) == temps.end()) temps.push_back(temp.value(r));
    std::sort(temps.rbegin(), temps.rend());
    for (double T : temps) {
      std::vector<stats::GroupSummary> groups;
      for (std::size_t r = 0; r < t.rows(); ++r) {
        if (temp.value(r) != T) continue;
        if (n.is_missing(r) || mean.is_missing(r) || cv.is_missing(r))
          throw InputError(fmt::format("{}: missing summary value", t.where(r, t.column_index(prop.mean_col))));
        stats::GroupSummary g;
        g.name = mix.text(r);
        g.n = static_cast<std::size_t>(n.value(r));
        io::set_summary_mean(g, mean, r);
        io::set_summary_sd(g, cv, true, mean, r);  // CV % of the mean (population SD, ERRATA 11)
        groups.push_back(g);
      }
      const std::string tlabel = fmt::format("{:g}", T);
      const std::string key = prop.test + "/" + prop.property + "/" + tlabel;
      w.progress(fmt::format("statistics: {} {} at {} C", prop.test, prop.property, tlabel));
      const auto a = stats::one_way_anova_summary(groups, stats::SdType::population);
      const auto pub_it = published.find(key);
      const Published* pub = pub_it == published.end() ? nullptr : &pub_it->second;
      if (pub) used.insert(key);
      const std::string label = fmt::format("{} at {} C", prop.label, tlabel);
      w.heading(fmt::format("{}{}", label, pub ? " (report Table " + pub->table + ")" : ""));
      io::TextTable tab;
      tab.title = fmt::format("One-way ANOVA of {} (from {} means, CVs and n; population SD)", label, prop.file);
      tab.header = {"Source of Variation", "SS", "SS (report)", "df", "df (report)", "MS", "F", "F (report)",
                    "P-value", "P-value (report)", "F crit"};
      const double sc = prop.ss_scale;
      auto pr = [&](const PublishedRow* row, double PublishedRow::*m) { return row ? row->*m : NAN; };
      tab.rows.push_back({"Between Groups", Cell::sig(a.ss_between * sc, 5), maybe(pr(pub ? &pub->between : nullptr, &PublishedRow::ss), 5),
                          Cell::integer((long long)a.df_between), maybe(pr(pub ? &pub->between : nullptr, &PublishedRow::df), 3),
                          Cell::sig(a.ms_between * sc, 5), Cell::fixed(a.f, 3),
                          maybe(pr(pub ? &pub->between : nullptr, &PublishedRow::f), 4), Cell::sci(a.p, 2),
                          maybe(pr(pub ? &pub->between : nullptr, &PublishedRow::p), 3), Cell::fixed(a.f_crit, 3)});
      tab.rows.push_back({"Within Groups", Cell::sig(a.ss_within * sc, 5), maybe(pr(pub ? &pub->within : nullptr, &PublishedRow::ss), 5),
                          Cell::integer((long long)a.df_within), maybe(pr(pub ? &pub->within : nullptr, &PublishedRow::df), 3),
                          Cell::sig(a.ms_within * sc, 5), "", "", "", "", ""});
      tab.rows.push_back({"Total", Cell::sig(a.ss_total * sc, 5), maybe(pr(pub ? &pub->total : nullptr, &PublishedRow::ss), 5),
                          Cell::integer((long long)a.df_total), maybe(pr(pub ? &pub->total : nullptr, &PublishedRow::df), 3),
                          "", "", "", "", "", ""});
      if (sc != 1) tab.notes.push_back(fmt::format("SS and MS in the report's unit (MPa² = GPa² x {:.0f}).", sc));
      if (pub && std::isfinite(pub->between.f) && std::isfinite(pub->between.df) && std::isfinite(pub->within.df)) {
        const double p_of_f = stats::fisher_f_upper(pub->between.f, pub->between.df, pub->within.df);
        if (std::isfinite(pub->between.p) && std::fabs(p_of_f - pub->between.p) > 0.05 * pub->between.p + 1e-4)
          tab.notes.push_back(fmt::format(
              "The report's own F = {:g} with df ({:g}, {:g}) gives p = {:.4g}, not the printed {:.4g} (ERRATA).",
              pub->between.f, pub->between.df, pub->within.df, p_of_f, pub->between.p));
        if (std::fabs(pub->within.df - a.df_within) > 0.5)
          tab.notes.push_back(fmt::format("The report's within-groups df {:g} differs from ours ({:g}).",
                                          pub->within.df, a.df_within));
      }
      const std::string id = slug(fmt::format("anova_{}_{}_{}", prop.test, prop.property, tlabel));
      w.table(tab, id);

      // Tukey pairs and letters.
      const auto r = stats::tukey_hsd(a);
      const std::size_t k = r.groups.size();
      const std::vector<double> means = stats::common_origin_means(r.groups);  // ranked on the centred means
      const auto cld = stats::compact_letter_display(r);
      io::TextTable letters;
      letters.title = fmt::format("Tukey letter groups: {} (mixtures sharing a letter do not differ at alpha = 0.05)", label);
      letters.header = {"Mixture", "n", prop.unit == "-" ? "Mean" : "Mean, " + prop.unit,
                        prop.unit == "-" ? "SD" : "SD, " + prop.unit, "Letters"};
      std::vector<std::size_t> order(k);
      for (std::size_t i = 0; i < k; ++i) order[i] = i;
      std::stable_sort(order.begin(), order.end(), [&](auto x, auto y) { return means[x] > means[y]; });
      for (auto i : order)
        letters.rows.push_back({r.groups[i].name, Cell::integer((long long)r.groups[i].n), Cell::sig(r.groups[i].mean, 4),
                                Cell::sig(r.groups[i].sd, 3), cld.letters[i]});
      w.table(letters, id + "_letters");
      io::TextTable pairs;
      pairs.title = fmt::format("Tukey HSD pairs: {} (q crit = {:.3f}, MSE = {:.4g} on {:g} df)", label, r.q_crit, r.mse,
                                r.df_error);
      pairs.header = {"Pair", "Difference", "Lower", "Upper", "p adj", "Significant"};
      std::size_t nsig = 0;
      for (const auto& p : r.pairs) {
        pairs.rows.push_back({r.groups[p.a].name + " - " + r.groups[p.b].name, Cell::sig(p.diff, 4), Cell::sig(p.lwr, 4),
                              Cell::sig(p.upr, 4), Cell::fixed(p.p_adj, 4), p.significant ? "yes" : "no"});
        nsig += p.significant;
      }
      w.table(pairs, id + "_tukey");
      w.figure(letters_figure(r, cld, label, prop.unit), id + "_letters",
               fmt::format("{}: means +/- SD with Tukey letter groups", label));
      w.figure(intervals_figure(r, label, prop.unit), id + "_tukey",
               fmt::format("{}: Tukey simultaneous 95% intervals ({} of {} pairs significant)", label, nsig,
                           r.pairs.size()));
      std::set<std::string> distinct_letters;
      for (const auto& l : cld.letters)
        for (char c : l) distinct_letters.insert(std::string(1, c));
      (a.p < 0.05 ? differ : same).push_back(label);
      summary.rows.push_back({pub ? pub->table : "-", prop.label, tlabel, Cell::fixed(a.f, 3),
                              pub ? maybe(pub->between.f, 4) : Cell(""), Cell::sci(a.p, 2),
                              pub ? maybe(pub->between.p, 3) : Cell(""), a.p < 0.05 ? "yes" : "no",
                              Cell::integer((long long)distinct_letters.size())});
    }
  }
  w.table(summary, "anova_summary");
  w.finding(fmt::format("The mixtures' means differ at alpha = 0.05 in {} of {} ANOVAs: {}", differ.size(),
                        differ.size() + same.size(), fmt::join(differ, "; ")));
  if (!same.empty()) w.finding(fmt::format("No significant difference: {}", fmt::join(same, "; ")));
  // Published tables that cannot be recomputed from the datasets.
  w.heading("Published ANOVA tables without recomputation");
  w.paragraph(
      "Tables 5.30-5.32 (IDT |E*| at 25 Hz) and 5.43 (flow number) cannot be recomputed: the report prints "
      "average |E*| without CVs (Table 5.18) and no flow-number values. Their published rows follow; "
      "ERRATA 3 notes that Tables 5.30-5.32 imply three UMDSP5 specimens where Table 5.14 lists two.");
  io::TextTable rest;
  rest.title = "Published ANOVA tables not recomputed";
  rest.header = {"Report table", "Test", "Property", "Temperature, C", "SS between", "SS within", "df", "F", "P-value"};
  for (const auto& [key, p] : published) {
    if (used.count(key)) continue;
    rest.rows.push_back({p.table, key.substr(0, key.find('/')), key.substr(key.find('/') + 1), "",
                         maybe(p.between.ss, 5), maybe(p.within.ss, 5),
                         fmt::format("{:g}, {:g}", p.between.df, p.within.df), maybe(p.between.f, 4),
                         maybe(p.between.p, 3)});
  }
  w.table(rest, "anova_published_not_recomputed");
}

// ---------------------------------------------------------------- correlations

struct Variable {
  std::string name;                    // correlation_published.csv name
  std::map<std::string, double> by_mix;
  bool mechanical = true;
};

std::map<std::string, double> column_by_mix(const io::Table& t, const std::string& col,
                                            const std::function<bool(std::size_t)>& keep) {
  std::map<std::string, double> out;
  const auto& mix = t.column("mix");
  const auto& c = io::numeric_column(t, col);
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (keep(r) && !c.is_missing(r)) out[mix.text(r)] = c.value(r);
  return out;
}

void correlation_block(SectionWriter& w, double temperature, const std::string& table_id) {
  auto at = [](const io::Table& t, double T) {
    const auto& c = t.column("temperature_C");
    return [&c, T](std::size_t r) { return c.value(r) == T; };
  };
  const auto mixtures = w.dataset("mixtures.csv");
  const auto bbr = w.dataset("bbr_creep.csv");
  const auto strength = w.dataset("bbr_strength.csv");
  std::vector<Variable> vars;
  vars.push_back({"bbr_stiffness_60s", column_by_mix(bbr, "stiffness_60s_GPa_mean", at(bbr, temperature)), true});
  vars.push_back({"bbr_m_value_60s", column_by_mix(bbr, "m_value_60s_mean", at(bbr, temperature)), true});
  if (temperature == -12) {
    const auto idt = w.dataset("idt_creep.csv");
    auto all = [](std::size_t) { return true; };
    vars.push_back({"idt_stiffness_60s", column_by_mix(idt, "stiffness_60s_GPa_mean", all), true});
    vars.push_back({"idt_stiffness_500s", column_by_mix(idt, "stiffness_500s_GPa_mean", all), true});
  }
  vars.push_back({"bbr_failure_strength", column_by_mix(strength, "failure_strength_MPa_mean", at(strength, temperature)), true});
  vars.push_back({"bbr_failure_strain", column_by_mix(strength, "failure_strain_mean", at(strength, temperature)), true});
  if (temperature == -12) {
    const auto e = w.dataset("estar_diametral.csv");
    const auto& tc = e.column("temperature_C");
    const auto& fc = e.column("frequency_Hz");
    vars.push_back({"idt_estar_25Hz", column_by_mix(e, "estar_GPa", [&](std::size_t r) { return tc.value(r) == -12 && fc.value(r) == 25; }), true});
    vars.push_back({"idt_estar_0_01Hz", column_by_mix(e, "estar_GPa", [&](std::size_t r) { return tc.value(r) == -12 && fc.value(r) == 0.01; }), true});
  } else {
    const auto scb = w.dataset("scb.csv");  // the report uses -21 C SCB results with -24 C (its footnote)
    vars.push_back({"scb_fracture_energy", column_by_mix(scb, "fracture_energy_kJ_m2_mean", at(scb, -21)), true});
    vars.push_back({"scb_fracture_toughness", column_by_mix(scb, "fracture_toughness_MPa_m05_mean", at(scb, -21)), true});
  }
  auto all = [](std::size_t) { return true; };
  vars.push_back({"binder_content_pct", column_by_mix(mixtures, "design_binder_content_pct", all), false});
  vars.push_back({"gmm", column_by_mix(mixtures, "gmm", all), false});
  vars.push_back({"gmb", column_by_mix(mixtures, "gmb", all), false});
  vars.push_back({"air_voids_pct", column_by_mix(mixtures, "air_voids_pct", all), false});
  vars.push_back({"vma_pct", column_by_mix(mixtures, "vma_pct", all), false});
  vars.push_back({"nmas_mm", column_by_mix(mixtures, "nmas_mm", all), false});
  vars.push_back({"ndesign", column_by_mix(mixtures, "ndesign", all), false});

  // Mechanical pairs over the eight mixtures with BBR results (ERRATA 8), the
  // volumetric block over all nine.
  std::vector<std::string> all_mixes, bbr_mixes;
  for (std::size_t r = 0; r < mixtures.rows(); ++r) all_mixes.push_back(mixtures.column("mix").text(r));
  for (const auto& m : all_mixes)
    if (vars[0].by_mix.count(m)) bbr_mixes.push_back(m);
  auto matrix = [&](const std::vector<std::string>& mixes) {
    std::vector<std::vector<double>> cols;
    std::vector<std::string> names;
    for (const auto& v : vars) {
      std::vector<double> c;
      for (const auto& m : mixes) c.push_back(v.by_mix.count(m) ? v.by_mix.at(m) : NAN);
      cols.push_back(c);
      names.push_back(v.name);
    }
    return stats::correlation_matrix(cols, names);
  };
  const auto m8 = matrix(bbr_mixes), m9 = matrix(all_mixes);
  const std::size_t k = vars.size();
  auto pick = [&](std::size_t i, std::size_t j) -> const stats::CorrelationMatrix& {
    return (!vars[i].mechanical && !vars[j].mechanical) ? m9 : m8;
  };
  // Published values.
  const auto pub = w.dataset("correlation_published.csv");
  std::map<std::pair<std::string, std::string>, double> printed;
  for (std::size_t r = 0; r < pub.rows(); ++r)
    if (pub.column("table").text(r) == table_id)
      printed[{pub.column("row").text(r), pub.column("column").text(r)}] = pub.column("r").value(r);

  const std::string T = fmt::format("{:g}", temperature);
  w.heading(fmt::format("Correlation matrix at {} C (report Table {})", T, table_id));
  io::TextTable mat;
  mat.title = fmt::format("Pearson r at {} C (lower triangle; mechanical pairs over the {} mixtures with BBR data, "
                          "volumetric pairs over all {})",
                          T, bbr_mixes.size(), all_mixes.size());
  mat.header = {"variable"};
  for (const auto& v : vars) mat.header.push_back(v.name);
  io::TextTable cmp;
  cmp.title = fmt::format("Recomputed against printed coefficients, Table {}", table_id);
  cmp.header = {"Row", "Column", "r", "r (report)", "Difference", "n"};
  std::size_t within = 0, compared = 0;
  io::Series heat, values;  // coloured cells, and r printed in each
  heat.style = "heatmap";
  values.style = "labels";
  values.color = "#111111";
  values.font = ",8";
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<Cell> row{vars[i].name};
    for (std::size_t j = 0; j < k; ++j) {
      const auto& M = pick(i, j);
      heat.x.push_back(double(j));
      heat.y.push_back(double(k - 1 - i));
      heat.z.push_back(j <= i ? M.r(i, j) : NAN);
      if (j <= i && std::isfinite(M.r(i, j))) {
        values.x.push_back(double(j));
        values.y.push_back(double(k - 1 - i));
        std::string r = fmt::format("{:.2f}", M.r(i, j));
        if (r == "-0.00") r = "0.00";
        values.labels.push_back(r);
      }
      if (j > i) {
        row.push_back("");
        continue;
      }
      row.push_back(Cell::fixed(M.r(i, j), 2));
      if (i == j) continue;
      auto it = printed.find({vars[i].name, vars[j].name});
      if (it == printed.end()) continue;
      const double d = M.r(i, j) - it->second;
      ++compared;
      within += std::fabs(d) <= 0.005 + 1e-9;
      cmp.rows.push_back({vars[i].name, vars[j].name, Cell::fixed(M.r(i, j), 3), Cell::fixed(it->second, 2),
                          Cell::fixed(d, 3), Cell::integer(M.n(i, j))});
    }
    mat.rows.push_back(row);
  }
  cmp.notes.push_back(fmt::format("{} of {} printed coefficients reproduced to two decimals.", within, compared));
  w.finding(fmt::format("Correlations at {:g} C: {} of {} printed coefficients (Table {}) reproduced to two decimals",
                        temperature, within, compared, table_id));
  cmp.notes.push_back("Pbe is printed in the report's matrices but not in Tables 5.12-5.13; it is not recomputed. "
                      "ERRATA 8: the pairs involving Gmb do not reproduce.");
  w.table(mat, fmt::format("correlation_{}C", T));
  w.table(cmp, fmt::format("correlation_{}C_vs_report", T));
  io::Figure f;
  f.title = fmt::format("Pearson correlation at {} C", T);
  f.xlabel = "";
  f.ylabel = "";
  f.palette = "defined (-1 '#4393c3', 0 '#f7f7f7', 1 '#d6604d')";  // light enough for black text
  f.cbrange = std::make_pair(-1.0, 1.0);
  for (std::size_t i = 0; i < k; ++i) {
    f.xtics.emplace_back(double(i), field_label(vars[i].name));
    f.ytics.emplace_back(double(k - 1 - i), field_label(vars[i].name));
  }
  f.extra = {"set xtics rotate by 45 right font ',9'", "set ytics font ',9'", "unset grid", "unset key",
             "set cblabel 'r'"};
  f.xrange = std::make_pair(-0.5, double(k) - 0.5);
  f.yrange = std::make_pair(-0.5, double(k) - 0.5);
  f.width = 860;
  f.height = 820;
  f.series = {heat, values};
  w.figure(f, fmt::format("correlation_{}C_heatmap", T),
           fmt::format("Pearson correlation matrix at {} C (lower triangle), r printed in each cell", T));
}

}  // namespace

void statistics_section(SectionWriter& w) {
  w.paragraph(
      "One-way ANOVA at alpha = 0.05 of every property and temperature of Tables 5.15-5.17 and 5.19-5.20, computed "
      "from the printed means, coefficients of variation and replicate counts (Table 5.14). The printed CVs are "
      "population-based (ERRATA 11), so the SDs are taken as population SDs; the two BBR strength columns of "
      "Table 5.16 are swapped back (ERRATA 1). Differences from the published tables come from the rounding of the "
      "printed means and CVs. Tukey HSD (Tukey-Kramer) and the compact letter display (Piepho 2004) follow each "
      "ANOVA.");
  anova_section(w);
  correlation_block(w, -12, "5.44");
  correlation_block(w, -24, "5.45");
}

}  // namespace mix::report::detail
