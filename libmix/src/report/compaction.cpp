// Report section: gyratory compaction — the measured curves of Tables 5.4 and 5.10
// with %Gmm recomputed from the heights, locking points, densification indices and
// the fitted models, and the Equation 4.4 curves of Table 4.2.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "mix/compaction.hpp"
#include "mix/error.hpp"
#include "section.hpp"

namespace mix::report::detail {
namespace {

using io::Cell;
namespace cp = mix::compaction;

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};

std::string key(std::string s) {  // "Rep. SP5-1" and "Rep SP5-1" name the same specimen
  s.erase(std::remove_if(s.begin(), s.end(), [](char c) { return c == '.' || c == ' '; }), s.end());
  return s;
}

struct Measured {
  std::string mix, specimen;
  std::vector<double> n, height, printed;
};

std::vector<Measured> read_curves(const io::Table& t) {
  std::vector<Measured> out;
  const auto& mix = t.column("mix");
  const auto& sp = t.column("specimen");
  const auto& n = io::numeric_column(t, "gyration");
  const auto& h = io::numeric_column(t, "height_mm");
  const auto& p = io::numeric_column(t, "percent_gmm");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (out.empty() || out.back().specimen != sp.text(r)) out.push_back({mix.text(r), sp.text(r), {}, {}, {}});
    out.back().n.push_back(n.value(r));
    out.back().height.push_back(h.value(r));
    out.back().printed.push_back(p.value(r));
  }
  return out;
}

// Gmm and measured Gmb of each lab specimen from the volumetrics tables.
std::map<std::string, std::pair<double, double>> specimen_gravities(SectionWriter& w) {
  std::map<std::string, std::pair<double, double>> out;
  for (const char* f : {"volumetrics_sp5.csv", "volumetrics_rg3.csv", "volumetrics_rep_sp5.csv"}) {
    const auto t = w.dataset(f);
    const auto& src = t.column("source");
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (src.text(r) != "lab") continue;
      out[key(t.column("specimen").text(r))] = {t.column("gmm").value(r), t.column("gmb").value(r)};
    }
  }
  return out;
}

}  // namespace

void compaction_section(SectionWriter& w) {
  w.paragraph(
      "Gyratory compaction curves of the MnROAD loose mixtures (Table 5.4) and the reproduced Superpave 5 "
      "mixture (Table 5.10). %Gmm(N) is recomputed from the recorded heights: the printed values are the "
      "uncorrected estimates Gmb(N) = mass / (pi d^2/4 h(N)) for the 4800 g samples of Section 5.2 in a 150 mm "
      "mould over the specimens' Gmm (Tables 5.5, 5.6, 5.11); the AASHTO T 312 / R 35 correction with the "
      "measured final Gmb raises them by 1-2.5 %Gmm, shown beside them. The analysis below uses the printed "
      "(uncorrected) basis. Locking point by the report's definition (Section 2.3, Pine 1997: the "
      "first of three equal heights preceded by two sets of two or more) at the recorded 0.1 mm resolution; "
      "densification indices CDI, CEI and TDI; four curve models fitted and compared by AIC.");
  std::vector<Measured> curves = read_curves(w.dataset("compaction_loose_mixes.csv"));
  for (auto& c : read_curves(w.dataset("compaction_rep_sp5.csv"))) curves.push_back(c);
  const auto gravities = specimen_gravities(w);

  io::TextTable check;
  check.title = "%Gmm recomputed from heights against the printed %Gmm";
  check.header = {"Mixture", "Specimen", "Gmm", "Gmb (measured)", "Gyrations",
                  "Max |recomputed - printed|, %Gmm", "Final %Gmm (printed basis)", "Final %Gmm (corrected)",
                  "Correction factor C"};
  io::TextTable lock;
  lock.title = "Locking point and densification indices";
  lock.header = {"Specimen", "Locking point N", "%Gmm at locking point", "Slope, %Gmm per log10 N", "CDI", "CEI",
                 "TDI", "Notes"};
  io::TextTable models;
  models.title = "Curve models fitted to each specimen (RMSE in %Gmm; Akaike weight)";
  models.header = {"Specimen", "Model", "Parameters", "RMSE, %Gmm", "AIC", "Akaike weight", "N to 95 %Gmm (95% CI)"};
  std::vector<std::string> locked, unlocked;  // for the findings
  std::map<std::string, io::Figure> figs;
  std::map<std::string, int> per_mix;
  for (const auto& m : curves) {
    w.progress("compaction " + m.specimen);
    auto g = gravities.find(key(m.specimen));
    if (g == gravities.end())
      throw InputError(fmt::format("no Gmm/Gmb in the volumetrics datasets for specimen '{}'", m.specimen));
    cp::Specimen s;
    s.id = m.specimen;
    s.gyrations = m.n;
    s.height_mm = m.height;
    s.gmm = g->second.first;
    s.mass_g = 4800.0;  // Section 5.2: 4800 g samples
    const auto curve = cp::compute_curve(s);
    cp::Specimen sc = s;
    sc.gmb_final = g->second.second;
    const auto corrected = cp::compute_curve(sc);
    double worst = 0;
    for (std::size_t i = 0; i < curve.N.size(); ++i) worst = std::max(worst, std::fabs(curve.percent_gmm[i] - m.printed[i]));
    check.rows.push_back({m.mix, m.specimen, Cell::fixed(*s.gmm, 3), Cell::fixed(*sc.gmb_final, 3),
                          Cell::integer((long long)curve.N.size()), Cell::fixed(worst, 2),
                          Cell::fixed(curve.percent_gmm.back(), 2), Cell::fixed(corrected.percent_gmm.back(), 2),
                          Cell::fixed(corrected.correction_factor, 4)});
    const auto lp = cp::locking_point(curve);
    const auto fits = cp::fit_models(curve, cp::all_models());
    const cp::ModelFit* best = nullptr;
    for (const auto& f : fits)
      if (f.ok && (!best || f.result.aic < best->result.aic)) best = &f;
    const auto idx = cp::densification_indices(curve, 8, best);
    std::string notes;
    for (const auto& n : idx.notes) notes += (notes.empty() ? "" : "; ") + n;
    if (!lp.found) notes += (notes.empty() ? "" : "; ") + lp.note;
    // Not found / not reached: the missing-value token, the reason in the notes.
    auto opt = [](double v, int d) { return std::isfinite(v) ? Cell::fixed(v, d) : Cell::missing(); };
    (lp.found ? locked : unlocked)
        .push_back(lp.found ? fmt::format("{} N = {:g} ({:.2f} %Gmm)", m.specimen, lp.n, lp.percent_gmm) : m.specimen);
    lock.rows.push_back({m.specimen, lp.found ? Cell::fixed(lp.n, 0) : Cell::missing(), opt(lp.percent_gmm, 2),
                         Cell::fixed(idx.slope, 3), opt(idx.cdi, 1), opt(idx.cei, 1), opt(idx.tdi, 1), notes});
    for (const auto& f : fits) {
      if (!f.ok) {
        models.rows.push_back({m.specimen, cp::model_name(f.kind), "fit failed: " + f.message, "", "", "", ""});
        continue;
      }
      std::string params;
      for (std::size_t i = 0; i < f.result.names.size(); ++i)
        params += fmt::format("{}{} = {:.4g}", i ? ", " : "", f.result.names[i], f.result.p[Eigen::Index(i)]);
      const auto pred = cp::gyrations_for(f, 95.0);
      // An upper limit beyond cp::max_gyrations is not given (the missing-value dash).
      const std::string high = std::isfinite(pred.ci_high) ? fmt::format("{:.0f}", pred.ci_high) : "—";
      models.rows.push_back({m.specimen, cp::model_name(f.kind), params, Cell::fixed(f.result.rmse, 3),
                             Cell::fixed(f.result.aic, 1), Cell::fixed(f.akaike_weight, 3),
                             std::isfinite(pred.n) ? Cell(fmt::format("{:.0f} ({:.0f}-{})", pred.n, pred.ci_low, high))
                                                   : Cell("not reached")});
    }
    // Figure per mixture: measured points, best model, locking point.
    auto& f = figs[m.mix];
    if (f.series.empty()) {
      f.title = fmt::format("{}: gyratory compaction curves", m.mix);
      f.xlabel = "Gyrations, N";
      f.ylabel = "%Gmm";
      f.logx = true;
      f.key = "bottom right";
    }
    const int idx_mix = per_mix[m.mix]++;
    io::Series pts;
    pts.title = m.specimen + " (from heights)";
    pts.style = "points";
    pts.color = kColors[(2 * idx_mix) % 6];
    pts.point_type = 6 + idx_mix;
    pts.x = curve.N;
    pts.y = curve.percent_gmm;
    f.series.push_back(pts);
    if (best) {
      io::Series line;
      line.title = fmt::format("{} {} fit", m.specimen, cp::model_name(best->kind));
      line.style = "lines";
      line.color = pts.color;
      for (double n = 1; n <= curve.N.back() * 1.001; n *= 1.05) {
        line.x.push_back(n);
        line.y.push_back(best->predict(n));
      }
      f.series.push_back(line);
    }
    if (lp.found) {
      io::Series l;
      l.title = m.specimen + " locking point";
      l.style = "points";
      l.point_type = 9;
      l.color = "#000000";
      l.x = {lp.n};
      l.y = {lp.percent_gmm};
      f.series.push_back(l);
    }
  }
  w.table(check, "compaction_recomputed");
  w.table(lock, "compaction_locking_indices");
  if (!locked.empty()) w.finding(fmt::format("Locking points (report Section 2.3 rule): {}", fmt::join(locked, "; ")));
  if (!unlocked.empty())
    w.finding(fmt::format("No locking point by the report's 2-2-3 rule at the recorded 0.1 mm resolution: {}",
                          fmt::join(unlocked, ", ")));
  w.table(models, "compaction_models");
  for (auto& [mix, f] : figs) {
    f.extra.push_back("set arrow from 50, graph 0 to 50, graph 1 nohead dt 3 lc rgb '#555555'");
    // At the top, left of the line: the key (bottom right) hid it at the bottom.
    f.extra.push_back("set label 'Ndesign = 50' at 50, graph 0.96 right offset -0.6,0 front");
    w.figure(f, "compaction_" + mix, fmt::format("{}: %Gmm against gyrations with the best model and locking points", mix));
  }

  // Table 4.2: Equation 4.4 curves of the Indiana Cat 3 designs.
  w.heading("Equation 4.4 with the parameters of Table 4.2");
  const auto params = w.dataset("compaction_model_params.csv");
  io::TextTable eq;
  eq.title = "Equation 4.4 curves of Table 4.2: gyrations to reach 95 %Gmm";
  eq.header = {"Curve", "phi_0", "B", "tau_0", "%Gmm at N = 1", "%Gmm at the design N", "N to 95 %Gmm"};
  io::Figure f;
  f.title = "Equation 4.4 with Table 4.2's parameters (Indiana Superpave 5, Cat 3)";
  f.xlabel = "Gyrations, N";
  f.ylabel = "%Gmm";
  f.logx = true;
  f.key = "bottom right";
  f.extra.push_back("set arrow from graph 0, first 95 to graph 1, first 95 nohead dt 3 lc rgb '#555555'");
  for (std::size_t r = 0; r < params.rows(); ++r) {
    const std::string name = params.column("curve").text(r);
    fit::Vector p(3);
    p << params.column("phi_0").value(r), params.column("b").value(r), params.column("tau_0").value(r);
    const auto model = cp::make_model(cp::ModelKind::eq44);
    const double n95 = cp::inverse(cp::ModelKind::eq44, p, 95.0);
    double ndes = NAN;
    if (auto pos = name.find(":N"); pos != std::string::npos) ndes = std::stod(name.substr(pos + 2));
    eq.rows.push_back({name, Cell::fixed(p[0], 4), Cell::fixed(p[1], 3), Cell::fixed(p[2], 2),
                       Cell::fixed(model.f(1, p), 2), std::isfinite(ndes) ? Cell::fixed(model.f(ndes, p), 2) : Cell(""),
                       Cell::fixed(n95, 1)});
    io::Series s;
    s.title = name;
    s.style = "lines";
    s.color = kColors[r % 6];
    for (double n = 1; n <= 300; n *= 1.04) {
      s.x.push_back(n);
      s.y.push_back(model.f(n, p));
    }
    f.series.push_back(s);
  }
  eq.notes.push_back("The report (Section 4.6.1) designs these mixtures to reach 95 %Gmm at N = 30, 50, 70 and 100.");
  w.table(eq, "compaction_eq44_table42");
  w.figure(f, "compaction_eq44_table42", "Equation 4.4 curves of Table 4.2");
}

}  // namespace mix::report::detail
