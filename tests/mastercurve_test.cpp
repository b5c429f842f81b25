#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include "mix/error.hpp"
#include "mix/fit.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/mastercurve_table.hpp"
#include "mix/mastercurve.hpp"

using namespace mix::mastercurve;

namespace {

mix::io::MastercurveTable report_table() {
  return mix::io::mastercurve_points_from_table(mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/estar_diametral.csv"));
}

Options opts(Model m, Shift s, double tref) {
  Options o;
  o.model = m;
  o.shift = s;
  o.tref_C = tref;
  return o;
}

const Parameter& parameter(const Fit& f, const std::string& name) {
  for (const auto& p : f.parameters)
    if (p.name == name) return p;
  throw std::runtime_error("no parameter " + name);
}

// Sigmoid + shift data generated from known parameters with Gaussian noise on log10.
std::vector<Point> synthetic(const Curve& truth, const std::vector<double>& temps, const std::vector<double>& xs,
                             double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<Point> pts;
  for (double T : temps)
    for (double x : xs) {
      const auto pr = predict(truth, T, x);
      pts.push_back({T, x, pr.modulus * std::pow(10.0, noise * n01(rng))});
    }
  return pts;
}

Curve make_curve(Model m, Shift s, double tref, std::vector<std::string> names, std::vector<double> p) {
  Curve c;
  c.model = m;
  c.shift = s;
  c.tref_C = tref;
  c.names = std::move(names);
  c.p = Eigen::Map<Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size()));
  c.covariance = Eigen::MatrixXd::Zero(c.p.size(), c.p.size());
  c.dof = 10;
  return c;
}

// Every parameter within 3 standard errors of the truth (and the truth within the
// engine's 95 % band in most cases; 3 se keeps the fixed-seed test meaningful).
void check_recovered(const Fit& f, const Curve& truth) {
  for (std::size_t j = 0; j < truth.names.size(); ++j) {
    const auto& p = f.parameters[j];
    INFO(p.name << " = " << p.value << " +- " << p.std_error << ", true " << truth.p[static_cast<Eigen::Index>(j)]);
    REQUIRE(std::isfinite(p.std_error));
    CHECK(p.std_error > 0.0);
    CHECK(std::abs(p.value - truth.p[static_cast<Eigen::Index>(j)]) < 3.0 * p.std_error);
  }
}

// No lower sum of squares from perturbed starts: refits with the shared engine from
// 20 starts scattered around the optimum (5 standard errors, at least 10 %).
void check_true_minimum(const Fit& f, const std::vector<Point>& pts, unsigned seed) {
  mix::fit::Problem pr;
  pr.n_residuals = pts.size();
  pr.names = f.curve.names;
  pr.residuals = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    auto v = residuals_log10(f.curve, pts, p);
    r = Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  };
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  mix::fit::Options o;
  o.throw_on_failure = false;
  int converged = 0;
  for (int s = 0; s < 20; ++s) {
    Eigen::VectorXd start = f.curve.p;
    for (Eigen::Index j = 0; j < start.size(); ++j) {
      const double spread = std::max(5.0 * f.parameters[static_cast<std::size_t>(j)].std_error, 0.1 * std::abs(start[j]));
      start[j] += spread * n01(rng);
    }
    if (f.curve.shift == Shift::wlf) start[start.size() - 1] = std::max(start[start.size() - 1], 60.0);
    auto r = mix::fit::least_squares(pr, start, o);
    if (!r.converged) continue;
    ++converged;
    CHECK(r.ssr >= f.ssr * (1.0 - 1e-9));
  }
  CHECK(converged >= 10);
  // The sum of squares at the reported optimum is the one recomputed from its parameters.
  CHECK(sum_of_squares(f.curve, pts, f.curve.p) == Approx(f.ssr).epsilon(1e-12));
}

}  // namespace

TEST_CASE("Table 5.18 transcription: 9 mixtures x 3 temperatures x 8 frequencies", "[mastercurve][report]") {
  auto td = report_table();
  CHECK_FALSE(td.creep);
  CHECK(td.unit == "GPa");
  REQUIRE(td.sets.size() == 9);
  for (const auto& ds : td.sets) CHECK(ds.points.size() == 24);
  // Spot cells against the report text (Table 5.18).
  CHECK(td.sets[0].mix == "B34");
  CHECK(td.sets[0].points[0].modulus == Approx(20.878).epsilon(1e-12));  // B34 -12 °C 25 Hz
  CHECK(td.sets[7].mix == "MnSP5");
  CHECK(td.sets[7].points[23].modulus == Approx(0.091).epsilon(1e-12));  // MnSP5 24 °C 0.01 Hz
}

TEST_CASE("Table 5.18 fits for every mixture with every shift model at Tref = 6 °C", "[mastercurve][report]") {
  auto td = report_table();
  std::map<std::string, double> ssr_free;
  for (Shift s : {Shift::free, Shift::polynomial, Shift::wlf, Shift::arrhenius}) {
    for (const auto& ds : td.sets) {
      const auto f = fit_master_curve(ds.points, opts(Model::sigmoid, s, 6.0), ds.mix);
      fmt::print("Table 5.18 {:7s} sigmoid/{:10s} Se/Sy = {:.3f}  R2 = {:.4f}  log aT(-12) = {:6.3f}  log aT(24) = {:6.3f}{}\n",
                 ds.mix, shift_name(s), f.se_sy, f.r_squared, f.shift_factors[0].log10_aT, f.shift_factors[2].log10_aT,
                 f.notes.empty() ? "" : "  [" + f.notes.front().substr(0, 12) + "...]");
      INFO(ds.mix << " " << shift_name(s));
      CHECK(f.n == 24);
      // Pellinen & Witczak (2002): Se/Sy <= 0.35 is a good fit; these fits are all below 0.25.
      CHECK(f.se_sy < 0.25);
      CHECK(f.r_squared > 0.94);
      // Colder is stiffer: a_T > 1 below Tref, < 1 above, and exactly 1 at Tref.
      REQUIRE(f.shift_factors.size() == 3);
      CHECK(f.shift_factors[0].log10_aT > 0.5);
      CHECK(f.shift_factors[1].log10_aT == 0.0);
      CHECK(f.shift_factors[2].log10_aT < -0.5);
      CHECK(f.shift_factors[1].std_error == 0.0);
      // Residuals are measured minus fitted in log10.
      for (const auto& p : f.points)
        CHECK(p.residual_log10 == Approx(std::log10(p.measured) - std::log10(p.fitted)).margin(1e-12));
      if (s == Shift::free) ssr_free[ds.mix] = f.ssr;
      // With three temperatures and Tref among them, the 2-parameter polynomial
      // passes through any two free shift factors: identical optimum.
      if (s == Shift::polynomial) CHECK(f.ssr == Approx(ssr_free[ds.mix]).epsilon(1e-6));
      // A one-parameter shift model cannot fit better than free shifts.
      if (s == Shift::arrhenius || s == Shift::wlf) CHECK(f.ssr >= ssr_free[ds.mix] * (1.0 - 1e-9));
    }
  }
}

TEST_CASE("Section 5.4.3 ranking: B34 highest master curve, MnSP5 lowest", "[mastercurve][report]") {
  auto td = report_table();
  // Mean fitted log10 |E*| at Tref = 6 °C over the tested band 0.01-25 Hz and over the
  // band reduced to 6 °C from all three temperatures (1e-4..1e4 Hz).
  std::map<std::string, double> band, wide;
  for (const auto& ds : td.sets) {
    const auto f = fit_master_curve(ds.points, opts(Model::sigmoid, Shift::polynomial, 6.0), ds.mix);
    double a = 0.0, b = 0.0;
    int na = 0, nb = 0;
    for (double lf = -2.0; lf <= std::log10(25.0) + 1e-9; lf += 0.1, ++na) a += log10_master(f.curve, lf);
    for (double lf = -4.0; lf <= 4.0 + 1e-9; lf += 0.1, ++nb) b += log10_master(f.curve, lf);
    band[ds.mix] = a / na;
    wide[ds.mix] = b / nb;
    fmt::print("ranking {:7s} mean fitted |E*| at 6 °C: 0.01-25 Hz {:.3f} GPa, 1e-4-1e4 Hz {:.3f} GPa\n", ds.mix,
               std::pow(10.0, a / na), std::pow(10.0, b / nb));
  }
  auto top = [](const std::map<std::string, double>& m) {
    return std::max_element(m.begin(), m.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
  };
  auto bottom = [](const std::map<std::string, double>& m) {
    return std::min_element(m.begin(), m.end(), [](auto& x, auto& y) { return x.second < y.second; })->first;
  };
  // Over the master curve (Figure 5.11 spans the reduced frequencies of all three
  // temperatures): the report's ranking.
  CHECK(top(wide) == "B34");
  CHECK(bottom(wide) == "MnSP5");
  // Within the 6 °C test band alone B34 is still highest, but RG3 is lowest: its 6 °C
  // row is unusually low (ERRATA 7; measured 4.470 GPa at 25 Hz against MnSP5's 7.743).
  CHECK(top(band) == "B34");
  CHECK(bottom(band) == "RG3");
}

TEST_CASE("Kaelble: not identifiable with temperatures symmetric about Tref; equals WLF when all T >= Tref",
          "[mastercurve][report]") {
  auto td = report_table();
  const auto& b34 = td.sets[0].points;
  try {
    fit_master_curve(b34, opts(Model::sigmoid, Shift::kaelble, 6.0), "B34");
    FAIL("expected an InputError");
  } catch (const mix::InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("cannot separate C1 and C2"));
  }
  // With Tref = -12 °C every T - Tref >= 0, so |T - Tr| = T - Tr: Kaelble is WLF.
  for (const auto& ds : td.sets) {
    const auto k = fit_master_curve(ds.points, opts(Model::sigmoid, Shift::kaelble, -12.0), ds.mix);
    const auto w = fit_master_curve(ds.points, opts(Model::sigmoid, Shift::wlf, -12.0), ds.mix);
    INFO(ds.mix);
    CHECK(k.ssr == Approx(w.ssr).epsilon(1e-6));
    CHECK(k.shift_factors[0].log10_aT == 0.0);
  }
}

TEST_CASE("Changing Tref only re-labels the free shift factors", "[mastercurve]") {
  auto td = report_table();
  const auto& pts = td.sets[4].points;  // D44
  const auto a = fit_master_curve(pts, opts(Model::sigmoid, Shift::free, 6.0), "D44");
  const auto b = fit_master_curve(pts, opts(Model::sigmoid, Shift::free, 24.0), "D44");
  CHECK(a.ssr == Approx(b.ssr).epsilon(1e-6));
  // log aT relative to 24 °C = log aT relative to 6 °C minus its value at 24 °C.
  for (std::size_t j = 0; j < 3; ++j)
    CHECK(b.shift_factors[j].log10_aT ==
          Approx(a.shift_factors[j].log10_aT - a.shift_factors[2].log10_aT).margin(1e-4));
}

TEST_CASE("Synthetic sigmoid + WLF data: parameters recovered within standard errors, true minimum",
          "[mastercurve][synthetic]") {
  // Typical asphalt mixture (|E*| in MPa), Tref = 21 °C.
  const Curve truth = make_curve(Model::sigmoid, Shift::wlf, 21.0, {"delta", "alpha", "beta", "gamma", "C1", "C2"},
                                 {1.6, 2.9, -0.9, -0.55, 19.0, 140.0});
  const auto pts = synthetic(truth, {-10, 4.4, 21.1, 37.8, 54.4}, {25, 10, 5, 1, 0.5, 0.1}, 0.02, 42);
  const auto f = fit_master_curve(pts, opts(Model::sigmoid, Shift::wlf, 21.0), "synthetic");
  CHECK(f.notes.empty());
  check_recovered(f, truth);
  check_true_minimum(f, pts, 7);
  // Residual SD near the noise level (0.02 log10).
  CHECK(f.se == Approx(0.02).epsilon(0.35));
  // Prediction: at a measured point equals the fitted value; interval contains it.
  const auto pr = predict(f.curve, 37.8, 5.0);
  CHECK(pr.modulus == Approx(f.points[3 * 6 + 2].fitted).epsilon(1e-12));
  CHECK(pr.lower < pr.modulus);
  CHECK(pr.upper > pr.modulus);
  CHECK(pr.se_log10 > 0.0);
  CHECK(pr.se_log10 < 0.02);
  // The truth lies in the 95 % band of the mean curve at Tref.
  const auto at_ref = predict(f.curve, 21.0, 10.0);
  const double true_ref = predict(truth, 21.0, 10.0).modulus;
  CHECK(at_ref.log10_aT == 0.0);
  CHECK(std::abs(std::log10(at_ref.modulus / true_ref)) < 3.0 * at_ref.se_log10);
}

TEST_CASE("Synthetic sigmoid + Arrhenius, polynomial and Kaelble shifts, Richards curve", "[mastercurve][synthetic]") {
  {
    const Curve truth = make_curve(Model::sigmoid, Shift::arrhenius, 20.0, {"delta", "alpha", "beta", "gamma", "Ea"},
                                   {1.2, 3.2, -1.1, -0.5, 190.0});
    const auto pts = synthetic(truth, {-10, 5, 20, 35, 50}, {25, 10, 5, 1, 0.5, 0.1, 0.05, 0.01}, 0.015, 3);
    const auto f = fit_master_curve(pts, opts(Model::sigmoid, Shift::arrhenius, 20.0), "arrhenius");
    check_recovered(f, truth);
    check_true_minimum(f, pts, 11);
    CHECK(parameter(f, "Ea").unit == "kJ/mol");
  }
  {
    const Curve truth = make_curve(Model::sigmoid, Shift::polynomial, 20.0, {"delta", "alpha", "beta", "gamma", "a1", "a2"},
                                   {1.0, 3.4, -0.8, -0.45, -0.16, 0.0008});
    const auto pts = synthetic(truth, {-10, 5, 20, 35, 50}, {25, 10, 5, 1, 0.5, 0.1}, 0.015, 5);
    const auto f = fit_master_curve(pts, opts(Model::sigmoid, Shift::polynomial, 20.0), "polynomial");
    check_recovered(f, truth);
    check_true_minimum(f, pts, 13);
  }
  {
    // Kaelble with temperatures at two distances from Tref (identifiable).
    const Curve truth = make_curve(Model::sigmoid, Shift::kaelble, 20.0, {"delta", "alpha", "beta", "gamma", "C1", "C2"},
                                   {1.2, 3.2, -1.0, -0.5, 14.0, 60.0});
    const auto pts = synthetic(truth, {-10, 5, 20, 35, 50}, {25, 10, 5, 1, 0.5, 0.1}, 0.01, 31);
    const auto f = fit_master_curve(pts, opts(Model::sigmoid, Shift::kaelble, 20.0), "kaelble");
    CHECK(f.notes.empty());
    check_recovered(f, truth);
    check_true_minimum(f, pts, 37);
  }
  {
    // Asymmetric sigmoid (lambda = 0.4), seven temperatures spanning the whole curve.
    const Curve truth = make_curve(Model::richards, Shift::polynomial, 20.0,
                                   {"delta", "alpha", "beta", "gamma", "lambda", "a1", "a2"},
                                   {0.8, 3.6, -0.6, -0.6, 0.4, -0.15, 0.0006});
    const auto pts = synthetic(truth, {-20, -5, 10, 20, 30, 45, 60}, {25, 10, 5, 1, 0.5, 0.1, 0.05, 0.01}, 0.005, 9);
    const auto f = fit_master_curve(pts, opts(Model::richards, Shift::polynomial, 20.0), "richards");
    CHECK(f.notes.empty());
    check_recovered(f, truth);
    check_true_minimum(f, pts, 17);
  }
}

TEST_CASE("Synthetic creep S(t): power law m-value at 60 s, CAM with shifting", "[mastercurve][creep]") {
  const std::vector<double> times{8, 15, 30, 60, 120, 240, 500};
  {
    // One temperature, S(t) = S60 (t/60)^-m with m = 0.30, S60 = 1.5 GPa (BBR-like).
    const Curve truth = make_curve(Model::power, Shift::free, -12.0, {"log_S60", "m"}, {std::log10(1.5), 0.30});
    const auto pts = synthetic(truth, {-12}, times, 0.005, 21);
    Options o = opts(Model::power, Shift::free, -12.0);
    const auto f = fit_master_curve(pts, o, "bbr");
    check_recovered(f, truth);
    REQUIRE(f.shift_factors.size() == 1);
    CHECK(f.shift_factors[0].m_value == Approx(0.30).margin(3 * f.shift_factors[0].m_value_se));
    CHECK(f.shift_factors[0].stiffness == Approx(1.5).epsilon(0.02));
    // Without noise the fit is exact.
    const auto exact = synthetic(truth, {-12}, times, 0.0, 1);
    const auto g = fit_master_curve(exact, o, "exact");
    CHECK(g.shift_factors[0].m_value == Approx(0.30).epsilon(1e-9));
    CHECK(g.shift_factors[0].stiffness == Approx(1.5).epsilon(1e-9));
  }
  {
    // CAM curve, three temperatures shifted by Arrhenius (Ea = 250 kJ/mol), Tref = -12 °C.
    const Curve truth = make_curve(Model::cam, Shift::arrhenius, -12.0, {"log_Sg", "log_tau", "v", "w", "Ea"},
                                   {std::log10(30.0), 0.5, 0.35, 0.55, 250.0});
    const auto pts = synthetic(truth, {-24, -12, 0}, times, 0.004, 23);
    const auto f = fit_master_curve(pts, opts(Model::cam, Shift::arrhenius, -12.0), "cam");
    check_recovered(f, truth);
    check_true_minimum(f, pts, 29);
    // m-value at 60 s from the fitted curve against the analytic one at each temperature.
    for (const auto& sf : f.shift_factors) {
      const auto t = predict(truth, sf.temperature_C, 60.0);
      INFO(sf.temperature_C);
      CHECK(sf.m_value == Approx(t.m_value).margin(3 * sf.m_value_se + 1e-3));
      CHECK(sf.m_value_se > 0.0);
    }
    // Colder is stiffer, m smaller.
    CHECK(f.shift_factors[0].stiffness > f.shift_factors[2].stiffness);
    CHECK(f.shift_factors[0].m_value < f.shift_factors[2].m_value);
  }
  {
    // AASHTO T 313 form: log S = A + B L + C L^2, m(60 s) = -B exactly.
    const Curve truth = make_curve(Model::polynomial, Shift::free, -18.0, {"A", "B", "C"}, {std::log10(250.0), -0.32, -0.03});
    const auto pts = synthetic(truth, {-18}, times, 0.0, 1);
    const auto f = fit_master_curve(pts, opts(Model::polynomial, Shift::free, -18.0), "t313");
    CHECK(f.shift_factors[0].m_value == Approx(0.32).epsilon(1e-9));
    CHECK(f.shift_factors[0].stiffness == Approx(250.0).epsilon(1e-9));
  }
}

TEST_CASE("Bad input", "[mastercurve][errors]") {
  auto td = report_table();
  const auto& b34 = td.sets[0].points;
  auto expect = [](const std::vector<Point>& pts, const Options& o, const std::string& text) {
    try {
      fit_master_curve(pts, o, "B34");
      FAIL("expected an InputError containing: " << text);
    } catch (const mix::InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains(text));
    }
  };
  // Fewer points than parameters: 6 points, sigmoid + polynomial needs 7.
  std::vector<Point> few{b34[0], b34[1], b34[8], b34[9], b34[16], b34[17]};
  expect(few, opts(Model::sigmoid, Shift::polynomial, 6), "6 data points cannot determine the 6 parameters");
  // A single temperature with a shift model that needs several.
  std::vector<Point> one(b34.begin() + 8, b34.begin() + 16);
  expect(one, opts(Model::sigmoid, Shift::polynomial, 6), "needs at least 3 test temperatures, the data have 1 (6 °C)");
  expect(one, opts(Model::sigmoid, Shift::arrhenius, 6), "needs at least 2 test temperatures");
  // Free shifts need Tref among the tested temperatures.
  expect(b34, opts(Model::sigmoid, Shift::free, 20), "free shift factors need the reference temperature 20 °C");
  // Non-positive |E*| or frequency.
  auto bad = b34;
  bad[3].modulus = 0.0;
  expect(bad, opts(Model::sigmoid, Shift::polynomial, 6), "point 4 (-12 °C, 1 Hz): |E*| must be positive, not 0");
  bad = b34;
  bad[5].x = -0.1;
  expect(bad, opts(Model::sigmoid, Shift::polynomial, 6), "point 6 (-12 °C): frequency must be positive, not -0.1");
  // A saved free-shift curve cannot predict at an untested temperature.
  const auto f = fit_master_curve(b34, opts(Model::sigmoid, Shift::free, 6), "B34");
  CHECK_THROWS_AS(predict(f.curve, 10.0, 1.0), mix::InputError);
  CHECK_THROWS_AS(predict(f.curve, 6.0, 0.0), mix::InputError);
  CHECK_THROWS_AS(parse_shift("williams"), mix::InputError);
  CHECK_THROWS_AS(parse_model("logistic"), mix::InputError);
}

TEST_CASE("A constant modulus and temperatures at or below absolute zero are refused", "[mastercurve][errors]") {
  // Fuzz repro mc_const_estar.csv: every |E*| 5 GPa gave Se/Sy and R2 = NaN with exit 0.
  std::vector<Point> flat;
  for (double T : {-12.0, 6.0, 24.0})
    for (double f : {25.0, 10.0, 5.0, 1.0, 0.5, 0.1, 0.05, 0.01}) flat.push_back({T, f, 5.0});
  try {
    fit_master_curve(flat, opts(Model::sigmoid, Shift::polynomial, 6), "B34");
    FAIL("expected a NumericalError");
  } catch (const mix::NumericalError& e) {
    CHECK_THAT(e.what(), Catch::Contains("B34: every |E*| is the same (5 GPa)"));
  }
  auto cold = report_table().sets[0].points;
  cold[0].temperature_C = -300;
  CHECK_THROWS_WITH(fit_master_curve(cold, opts(Model::sigmoid, Shift::polynomial, 6), "B34"),
                    Catch::Contains("point 1: temperature -300 °C is at or below absolute zero"));
  CHECK_THROWS_AS(fit_master_curve(report_table().sets[0].points, opts(Model::sigmoid, Shift::arrhenius, -273.15), "B34"),
                  mix::InputError);
}

TEST_CASE("predict: temperatures checked, results outside double range refused", "[mastercurve][errors]") {
  const auto f = fit_master_curve(report_table().sets[0].points, opts(Model::sigmoid, Shift::polynomial, 6), "B34");
  // Fuzz: --predict 1e308,10 printed log10 aT = -Inf, -300 °C was accepted.
  CHECK_THROWS_AS(predict(f.curve, -300.0, 10.0), mix::InputError);
  CHECK_THROWS_AS(predict(f.curve, -273.15, 10.0), mix::InputError);
  CHECK_THROWS_AS(predict(f.curve, NAN, 10.0), mix::InputError);
  CHECK_THROWS_AS(predict(f.curve, INFINITY, 10.0), mix::InputError);
  CHECK_THROWS_AS(predict(f.curve, 1e308, 10.0), mix::NumericalError);
  const auto ok = predict(f.curve, -40.0, 10.0);
  CHECK(std::isfinite(ok.modulus));
  // Absurd parameters (a hand-edited saved fit): a_T beyond double range.
  auto bad = f.curve;
  bad.p[4] = 1e300;
  CHECK_THROWS_AS(predict(bad, 20.0, 10.0), mix::NumericalError);
  // A parameter vector that does not fit the model is bad input (no out-of-bounds read).
  auto shortc = f.curve;
  shortc.p.conservativeResize(3);
  shortc.names.resize(3);
  CHECK_THROWS_AS(predict(shortc, 6.0, 10.0), mix::InputError);
  CHECK(parameter_count(Model::sigmoid, Shift::polynomial, 0) == 6);
  CHECK(parameter_count(Model::richards, Shift::free, 2) == 7);
  CHECK(parameter_count(Model::power, Shift::arrhenius, 0) == 3);
}
