// Report section: diametral |E*| master curves of Table 5.18 (report Section 5.4.3,
// Figure 5.11), Tref = 6 C, sigmoid model (AASHTO R 84) with every shift model.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mix/error.hpp"
#include "mix/io/mastercurve_table.hpp"
#include "mix/mastercurve.hpp"
#include "section.hpp"

namespace mix::report::detail {
namespace {

using io::Cell;
namespace mc = mix::mastercurve;

const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                         "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

// Mean log10 |E*| of a curve over a reduced-frequency window: the ranking measure.
double mean_log_modulus(const mc::Curve& c, double lo, double hi) {
  double s = 0;
  const int n = 61;
  for (int i = 0; i < n; ++i) s += mc::log10_master(c, lo + (hi - lo) * i / (n - 1));
  return s / n;
}

}  // namespace

void mastercurves_section(SectionWriter& w) {
  const io::Table t = w.dataset("estar_diametral.csv");
  const auto data = io::mastercurve_points_from_table(t);
  const double tref = 6.0;
  w.paragraph(fmt::format(
      "Sigmoidal master curves log|E*| = delta + alpha / (1 + exp(beta + gamma log fr)) (NCHRP 1-37A, AASHTO R 84) "
      "fitted to the average diametral |E*| of Table 5.18 ({} mixtures x 3 temperatures x 8 frequencies) at the "
      "report's reference temperature Tref = {:g} C, all parameters and shift factors at once in log space. The "
      "table compares the shift-factor models by Se/Sy; the figures use the second-order polynomial shift. ERRATA 7: "
      "the data are not monotone everywhere, and the fits take them as they are.",
      data.sets.size(), tref));

  io::TextTable models;
  models.title = "Se/Sy of the sigmoid fit for each shift-factor model (Tref = 6 C)";
  models.header = {"Mixture", "polynomial", "free", "wlf", "arrhenius", "kaelble"};
  io::TextTable params;
  params.title = "Sigmoid parameters with polynomial shift (log10 GPa; standard errors in brackets)";
  params.header = {"Mixture", "delta", "alpha", "beta", "gamma", "a1, 1/C", "a2, 1/C2", "Se/Sy", "R2", "n"};
  io::Figure overlay;
  overlay.title = "Diametral |E*| master curves at Tref = 6 C (cf. report Figure 5.11)";
  overlay.xlabel = "Reduced frequency, Hz";
  overlay.ylabel = "|E*|, GPa";
  overlay.logx = overlay.logy = true;
  overlay.key = "bottom right";
  struct Rank {
    std::string mix;
    double level;
  };
  std::vector<Rank> ranking;
  std::vector<mc::Fit> fits;
  double lo = 1e9, hi = -1e9;
  for (std::size_t s = 0; s < data.sets.size(); ++s) {
    const auto& set = data.sets[s];
    w.progress(fmt::format("master curve {}", set.mix));
    std::vector<Cell> row{set.mix};
    mc::Fit chosen;
    for (auto shift : {mc::Shift::polynomial, mc::Shift::free, mc::Shift::wlf, mc::Shift::arrhenius, mc::Shift::kaelble}) {
      mc::Options o;
      o.model = mc::Model::sigmoid;
      o.shift = shift;
      o.tref_C = tref;
      try {
        auto fit = mc::fit_master_curve(set.points, o, set.mix);
        row.push_back(Cell::fixed(fit.se_sy, 3));
        if (shift == mc::Shift::polynomial) chosen = fit;
      } catch (const Error& e) {
        row.push_back(Cell("not identifiable"));
        models.notes.push_back(fmt::format("{}, {} shift: {}", set.mix, mc::shift_name(shift), e.what()));
        if (shift == mc::Shift::polynomial) throw;
      }
    }
    models.rows.push_back(row);
    std::vector<Cell> pr{set.mix};
    for (std::size_t i = 0; i < std::min<std::size_t>(6, chosen.parameters.size()); ++i) {
      const auto& p = chosen.parameters[i];
      // No standard error (a parameter held at a limit): the missing-value dash.
      pr.push_back(Cell(std::isfinite(p.std_error) ? fmt::format("{:.4g} ({:.2g})", p.value, p.std_error)
                                                   : fmt::format("{:.4g} (—)", p.value)));
    }
    while (pr.size() < 7) pr.push_back("");
    pr.push_back(Cell::fixed(chosen.se_sy, 3));
    pr.push_back(Cell::fixed(chosen.r_squared, 4));
    w.finding(fmt::format("{}: master curve Se/Sy = {:.3f}, R squared = {:.4f} over {} points", set.mix, chosen.se_sy,
                          chosen.r_squared, chosen.n));
    pr.push_back(Cell::integer(static_cast<long long>(chosen.n)));
    params.rows.push_back(pr);
    for (const auto& p : chosen.points) {
      lo = std::min(lo, std::log10(p.reduced_x));
      hi = std::max(hi, std::log10(p.reduced_x));
    }
    fits.push_back(chosen);

    // Per-mix figure: shifted points and the fitted curve.
    io::Figure f;
    f.title = fmt::format("{}: |E*| master curve at Tref = 6 C (Se/Sy = {:.3f})", set.mix, chosen.se_sy);
    f.xlabel = "Reduced frequency, Hz";
    f.ylabel = "|E*|, GPa";
    f.logx = f.logy = true;
    f.key = "bottom right";
    std::vector<double> temps;
    for (const auto& sf : chosen.shift_factors) temps.push_back(sf.temperature_C);
    for (std::size_t ti = 0; ti < temps.size(); ++ti) {
      io::Series pts;
      pts.title = fmt::format("{:g} C (shifted)", temps[ti]);
      pts.style = "points";
      pts.color = kColors[ti % 10];
      pts.point_type = 5 + 2 * int(ti);
      for (const auto& p : chosen.points)
        if (p.temperature_C == temps[ti]) {
          pts.x.push_back(p.reduced_x);
          pts.y.push_back(p.measured);
        }
      f.series.push_back(pts);
    }
    io::Series curve;
    curve.title = "sigmoid fit";
    curve.style = "lines";
    curve.color = "#222222";
    double cmin = 1e9, cmax = -1e9;
    for (const auto& p : chosen.points) {
      cmin = std::min(cmin, std::log10(p.reduced_x));
      cmax = std::max(cmax, std::log10(p.reduced_x));
    }
    for (int i = 0; i <= 100; ++i) {
      const double lx = cmin - 0.5 + (cmax - cmin + 1.0) * i / 100.0;
      curve.x.push_back(std::pow(10.0, lx));
      curve.y.push_back(std::pow(10.0, mc::log10_master(chosen.curve, lx)));
    }
    f.series.push_back(curve);
    io::Series ov = curve;
    ov.title = set.mix;
    ov.color = kColors[s % 10];
    ov.dash = s >= 5 ? "2" : "";
    overlay.series.push_back(ov);
    w.figure(f, "mastercurve_" + set.mix, fmt::format("{}: measured |E*| shifted to 6 C with the fitted sigmoid", set.mix));
  }
  w.table(models, "mastercurve_shift_models");
  params.notes.push_back("— in brackets: no standard error, the parameter is held at a limit the data cannot resolve.");
  w.table(params, "mastercurve_parameters");

  // Shift factors of every mixture and their figure.
  io::TextTable shifts;
  shifts.title = "Shift factors log10 a_T (polynomial model)";
  shifts.header = {"Mixture", "-12 C", "6 C", "24 C"};
  io::Figure sf;
  sf.title = "Shift factors (second-order polynomial, Tref = 6 C)";
  sf.xlabel = "Temperature, C";
  sf.ylabel = "log10 a_T";
  sf.key = "top right";
  for (std::size_t s = 0; s < fits.size(); ++s) {
    std::vector<Cell> row{data.sets[s].mix};
    io::Series ser, curve;  // the fitted factors as markers, the polynomial a_T(T) as a smooth line
    ser.title = data.sets[s].mix;
    ser.style = "points";
    ser.color = curve.color = kColors[s % 10];
    curve.style = "lines";
    for (const auto& f : fits[s].shift_factors) {
      row.push_back(Cell::fixed(f.log10_aT, 3));
      ser.x.push_back(f.temperature_C);
      ser.y.push_back(f.log10_aT);
    }
    if (!ser.x.empty())
      for (int i = 0; i <= 60; ++i) {
        const double T = ser.x.front() + (ser.x.back() - ser.x.front()) * i / 60.0;
        curve.x.push_back(T);
        curve.y.push_back(mc::log10_shift(fits[s].curve, T));
      }
    shifts.rows.push_back(row);
    sf.series.push_back(ser);
    sf.series.push_back(curve);
  }
  w.table(shifts, "mastercurve_shift_factors");
  w.figure(sf, "mastercurve_shift_factors", "Shift factors against temperature for every mixture");

  for (std::size_t s = 0; s < fits.size(); ++s)
    ranking.push_back({data.sets[s].mix, mean_log_modulus(fits[s].curve, lo, hi)});
  std::sort(ranking.begin(), ranking.end(), [](const Rank& a, const Rank& b) { return a.level > b.level; });
  io::TextTable rank;
  rank.title = fmt::format("Ranking by the mean of log10 |E*| over the common reduced-frequency range 10^{:.1f}-10^{:.1f} Hz",
                           lo, hi);
  rank.header = {"Rank", "Mixture", "Geometric-mean |E*|, GPa"};
  for (std::size_t i = 0; i < ranking.size(); ++i)
    rank.rows.push_back({Cell::integer((long long)i + 1), ranking[i].mix, Cell::fixed(std::pow(10.0, ranking[i].level), 3)});
  rank.notes.push_back(fmt::format("Highest: {}; lowest: {} (the report, Section 5.4.3: B34 highest, MnSP5 lowest).",
                                   ranking.front().mix, ranking.back().mix));
  w.table(rank, "mastercurve_ranking");
  w.figure(overlay, "mastercurve_overlay", "All mixtures' master curves at Tref = 6 C (cf. report Figure 5.11)");
}

}  // namespace mix::report::detail
