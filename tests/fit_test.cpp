// The fitting engine: known-answer problems, bounds, weights, failure policy.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "mix/error.hpp"
#include "mix/fit.hpp"
#include "../bench/nist_problems.hpp"

using mix::fit::Vector;
using mix::fit::Matrix;

namespace {

mix::fit::Model exponential_model(bool analytic) {
  mix::fit::Model m;
  m.name = "exponential";
  m.names = {"a", "b", "c"};
  m.f = [](double x, const Vector& p) { return p[0] * std::exp(-p[1] * x) + p[2]; };
  if (analytic)
    m.gradient = [](double x, const Vector& p, Eigen::Ref<Vector> g) {
      const double e = std::exp(-p[1] * x);
      g[0] = e;
      g[1] = -p[0] * x * e;
      g[2] = 1.0;
    };
  return m;
}

}  // namespace

TEST_CASE("exponential decay without noise is recovered exactly", "[fit]") {
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(0.25 * i);
    y.push_back(5.0 * std::exp(-0.4 * x.back()) + 1.0);
  }
  for (bool analytic : {true, false}) {
    auto r = mix::fit::curve_fit(exponential_model(analytic), x, y, {}, {Vector::Constant(3, 1.0)});
    REQUIRE(r.converged);
    CHECK(r.value("a") == Approx(5.0).epsilon(1e-9));
    CHECK(r.value("b") == Approx(0.4).epsilon(1e-9));
    CHECK(r.value("c") == Approx(1.0).epsilon(1e-9));
    CHECK(r.r2 == Approx(1.0).epsilon(1e-12));
    CHECK(r.ssr < 1e-20);
  }
}

TEST_CASE("exponential decay with noise: estimates, standard errors and intervals", "[fit]") {
  std::mt19937 gen(42);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::vector<double> x, y;
  for (int i = 0; i < 60; ++i) {
    x.push_back(0.2 * i);
    y.push_back(5.0 * std::exp(-0.4 * x.back()) + 1.0 + noise(gen));
  }
  mix::fit::Options o;
  o.geodesic = true;
  auto r = mix::fit::curve_fit(exponential_model(true), x, y, {}, {Vector::Constant(3, 1.0), Vector::Constant(3, 10.0)}, o);
  REQUIRE(r.converged);
  CHECK(r.n == 60);
  CHECK(r.dof == 57);
  for (int j = 0; j < 3; ++j) {
    CHECK(r.se[j] > 0);
    CHECK(r.ci_low[j] < r.p[j]);
    CHECK(r.ci_high[j] > r.p[j]);
    CHECK(r.correlation(j, j) == Approx(1.0));
  }
  // Within 4 standard errors of the truth.
  CHECK(std::abs(r.value("a") - 5.0) < 4 * r.stderr_of("a"));
  CHECK(std::abs(r.value("b") - 0.4) < 4 * r.stderr_of("b"));
  CHECK(std::abs(r.value("c") - 1.0) < 4 * r.stderr_of("c"));
  CHECK(r.sigma == Approx(0.05).epsilon(0.3));
  CHECK(r.t_critical == Approx(2.0025).epsilon(1e-3));
  CHECK(r.r2 > 0.99);
  CHECK(r.aic < r.bic);
  // A constant model is much worse by AIC.
  mix::fit::Model flat;
  flat.names = {"c"};
  flat.f = [](double, const Vector& p) { return p[0]; };
  auto f = mix::fit::curve_fit(flat, x, y, {}, {Vector::Constant(1, 0.0)});
  CHECK(f.value("c") == Approx(std::accumulate(y.begin(), y.end(), 0.0) / y.size()).epsilon(1e-10));
  CHECK(f.aic > r.aic + 100);
  // Prediction standard error is positive and smaller than the noise.
  double se = mix::fit::prediction_se(exponential_model(true), r, 1.0);
  CHECK(se > 0);
  CHECK(se < 0.05);
}

TEST_CASE("linear model: statistics match the closed form", "[fit]") {
  std::vector<double> x = {1, 2, 3, 4, 5, 6}, y = {2.1, 3.9, 6.2, 7.8, 10.1, 12.2};
  mix::fit::Model line;
  line.names = {"a", "b"};
  line.f = [](double t, const Vector& p) { return p[0] + p[1] * t; };
  line.gradient = [](double t, const Vector&, Eigen::Ref<Vector> g) { g << 1.0, t; };
  auto r = mix::fit::curve_fit(line, x, y, {}, {Vector::Zero(2)});
  line.gradient = nullptr;  // finite differences: accurate to ~1e-8 relative
  auto fd = mix::fit::curve_fit(line, x, y, {}, {Vector::Zero(2)});
  CHECK(fd.p[0] == Approx(r.p[0]).epsilon(1e-6));
  CHECK(fd.p[1] == Approx(r.p[1]).epsilon(1e-6));
  // OLS by hand.
  double n = 6, sx = 21, sy = 0, sxx = 91, sxy = 0;
  for (int i = 0; i < 6; ++i) sy += y[i], sxy += x[i] * y[i];
  double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n;
  CHECK(r.value("a") == Approx(a).epsilon(1e-10));
  CHECK(r.value("b") == Approx(b).epsilon(1e-10));
  double ssr = 0;
  for (int i = 0; i < 6; ++i) ssr += std::pow(y[i] - a - b * x[i], 2);
  double s2 = ssr / 4, sxxc = sxx - sx * sx / n;
  CHECK(r.stderr_of("b") == Approx(std::sqrt(s2 / sxxc)).epsilon(1e-8));
  CHECK(r.stderr_of("a") == Approx(std::sqrt(s2 * (1 / n + (sx / n) * (sx / n) / sxxc))).epsilon(1e-8));
  CHECK(r.correlation(0, 1) < 0);
}

TEST_CASE("weights: a zero weight removes a point", "[fit]") {
  std::vector<double> x = {0, 1, 2, 3, 4}, y = {1, 3, 5, 7, 100};
  mix::fit::Model line;
  line.names = {"a", "b"};
  line.f = [](double t, const Vector& p) { return p[0] + p[1] * t; };
  auto r = mix::fit::curve_fit(line, x, y, {1, 1, 1, 1, 0}, {Vector::Zero(2)});
  CHECK(r.value("a") == Approx(1.0).epsilon(1e-10));
  CHECK(r.value("b") == Approx(2.0).epsilon(1e-10));
  CHECK(r.n == 4);
}

TEST_CASE("bounds: the estimate stays inside and is flagged at the bound", "[fit]") {
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) {
    x.push_back(i);
    y.push_back(2.0 + 0.5 * i);
  }
  mix::fit::Model line;
  line.names = {"a", "b"};
  line.f = [](double t, const Vector& p) { return p[0] + p[1] * t; };
  line.lower = {-mix::fit::inf, 0.0};
  line.upper = {mix::fit::inf, 0.3};
  mix::fit::Options o;
  o.throw_on_failure = false;
  auto r = mix::fit::curve_fit(line, x, y, {}, {Vector::Constant(2, 0.1)}, o);
  CHECK(r.p[1] <= 0.3);
  CHECK(r.p[1] == Approx(0.3).epsilon(1e-6));
  CHECK(r.at_bound[1]);
  // Interior optimum with both bounds: same answer as unbounded.
  line.upper = {mix::fit::inf, 10.0};
  auto q = mix::fit::curve_fit(line, x, y, {}, {Vector::Constant(2, 0.1)});
  REQUIRE(q.converged);
  CHECK(q.p[1] == Approx(0.5).epsilon(1e-9));
  CHECK_FALSE(q.at_bound[1]);
}

TEST_CASE("failure policy: unidentifiable parameters throw NumericalError", "[fit]") {
  std::vector<double> x = {1, 2, 3, 4}, y = {2, 4, 6, 8};
  mix::fit::Model m;
  m.names = {"a", "b"};
  m.f = [](double t, const Vector& p) { return p[0] * p[1] * t; };  // only a*b is identifiable
  CHECK_THROWS_AS(mix::fit::curve_fit(m, x, y, {}, {Vector::Constant(2, 1.0)}), mix::NumericalError);
  mix::fit::Options o;
  o.throw_on_failure = false;
  auto r = mix::fit::curve_fit(m, x, y, {}, {Vector::Constant(2, 1.0)}, o);
  CHECK_FALSE(r.converged);
  CHECK_FALSE(r.message.empty());
}

TEST_CASE("failure policy: iteration limit without convergence", "[fit]") {
  std::vector<double> x, y;
  for (int i = 0; i < 30; ++i) {
    x.push_back(0.3 * i);
    y.push_back(3.0 * std::exp(-1.3 * x.back()));
  }
  mix::fit::Model m;
  m.names = {"a", "b"};
  m.f = [](double t, const Vector& p) { return p[0] * std::exp(-p[1] * t); };
  mix::fit::Options o;
  o.max_iterations = 1;
  o.restarts = 0;
  CHECK_THROWS_AS(mix::fit::curve_fit(m, x, y, {}, {Vector::Constant(2, 20.0)}, o), mix::NumericalError);
}

TEST_CASE("bad input is an InputError", "[fit]") {
  mix::fit::Model line;
  line.names = {"a", "b"};
  line.f = [](double t, const Vector& p) { return p[0] + p[1] * t; };
  CHECK_THROWS_AS(mix::fit::curve_fit(line, {1}, {2}, {}, {Vector::Zero(2)}), mix::InputError);
  CHECK_THROWS_AS(mix::fit::curve_fit(line, {1, 2}, {2}, {}, {Vector::Zero(2)}), mix::InputError);
  CHECK_THROWS_AS(mix::fit::curve_fit(line, {1, 2, 3}, {2, 3, 4}, {}, {Vector::Zero(3)}), mix::InputError);
  CHECK_THROWS_AS(mix::fit::curve_fit(line, {1, 2, 3}, {2, 3, 4}, {}, {}), mix::InputError);
}

TEST_CASE("general problem with a Jacobian: Rosenbrock", "[fit]") {
  mix::fit::Problem pr;
  pr.n_residuals = 2;
  pr.names = {"x", "y"};
  pr.residuals = [](const Vector& p, Vector& r) {
    r.resize(2);
    r << 10 * (p[1] - p[0] * p[0]), 1 - p[0];
  };
  pr.jacobian = [](const Vector& p, Matrix& J) {
    J.resize(2, 2);
    J << -20 * p[0], 10, -1, 0;
  };
  Vector s(2);
  s << -1.2, 1.0;
  auto r = mix::fit::least_squares(pr, s);
  REQUIRE(r.converged);
  CHECK(r.p[0] == Approx(1.0).epsilon(1e-10));
  CHECK(r.p[1] == Approx(1.0).epsilon(1e-10));
}

// NIST StRD nonlinear regression: all 27 problems from both NIST starts. The models are
// coded per problem in bench/nist_problems.hpp; data, starts and certified values are
// read from the .dat files.
TEST_CASE("NIST StRD NLS suite: LRE >= 4 on every problem and start", "[fit][nist]") {
  const std::string dir = MIX_NIST_DIR "/nls";
  int solved = 0;
  for (const auto& name : nist::problem_names()) {
    const auto d = nist::read_dataset(dir + "/" + name + ".dat", name);
    for (int s = 0; s < 2; ++s) {
      const auto out = nist::solve(d, s);
      INFO(name << " start " << s + 1 << ": " << out.message);
      CHECK(out.converged);
      CHECK(out.min_lre >= 4.0);
      ++solved;
      // Standard errors and residual sum of squares against the certified ones too,
      // except for Lanczos1, whose residuals are at rounding level (RSS 1.4e-25): there
      // both are rounding noise, as NIST notes.
      if (d.certified_rss < 1e-20) continue;
      for (std::size_t j = 0; j < d.certified_se.size(); ++j)
        CHECK(nist::lre(out.result.se[static_cast<Eigen::Index>(j)], d.certified_se[j]) >= 4.0);
      CHECK(nist::lre(out.result.ssr, d.certified_rss) >= 4.0);
    }
  }
  CHECK(solved == 54);
}

TEST_CASE("NIST BoxBOD start 1: plain LM without fallback fails loudly, not silently", "[fit][nist]") {
  const auto d = nist::read_dataset(MIX_NIST_DIR "/nls/BoxBOD.dat", "BoxBOD");
  auto o = nist::options();
  o.geodesic = false;
  o.fallback = false;
  o.throw_on_failure = true;
  CHECK_THROWS_AS(mix::fit::least_squares(nist::problem_of(d), d.start(0), o), mix::NumericalError);
  o.throw_on_failure = false;
  auto r = mix::fit::least_squares(nist::problem_of(d), d.start(0), o);
  CHECK_FALSE(r.converged);
  // With the default fallback the same start is solved.
  o.fallback = true;
  r = mix::fit::least_squares(nist::problem_of(d), d.start(0), o);
  CHECK(r.converged);
  CHECK(nist::lre(r.p[0], d.certified[0]) >= 6);
}

TEST_CASE("Nelder-Mead finds Rosenbrock's minimum (1, 1) from the classical start (-1.2, 1)", "[fit][nelder_mead]") {
  // f = 100 (y - x^2)^2 + (1 - x)^2, minimum 0 at (1, 1) (Rosenbrock 1960; Nelder & Mead 1965)
  int calls = 0;
  auto rosen = [&](const std::vector<double>& p) {
    ++calls;
    return 100 * (p[1] - p[0] * p[0]) * (p[1] - p[0] * p[0]) + (1 - p[0]) * (1 - p[0]);
  };
  mix::fit::SimplexOptions o;
  o.max_evaluations = 4000;
  o.initial_step = 0.5;
  o.ftol = 1e-20;
  const auto r = mix::fit::nelder_mead(rosen, {-1.2, 1.0}, o);
  CHECK(r.converged);
  CHECK(r.x[0] == Approx(1.0).margin(1e-4));
  CHECK(r.x[1] == Approx(1.0).margin(2e-4));
  CHECK(r.f < 1e-8);
  CHECK(r.evaluations == calls);
  CHECK(r.evaluations <= o.max_evaluations);
}

TEST_CASE("Nelder-Mead keeps its evaluation budget, takes non-finite values as bad points, names bad options",
          "[fit][nelder_mead]") {
  int calls = 0;
  // a parabola with its minimum at 3, undefined (NaN) below 0
  auto f = [&](const std::vector<double>& x) {
    ++calls;
    return x[0] < 0 ? std::nan("") : (x[0] - 3) * (x[0] - 3);
  };
  mix::fit::SimplexOptions o;
  o.max_evaluations = 7;
  const auto r = mix::fit::nelder_mead(f, {0.2}, o);
  CHECK(calls == 7);
  CHECK(r.evaluations == 7);
  CHECK_FALSE(r.converged);
  CHECK(r.f == Approx((r.x[0] - 3) * (r.x[0] - 3)));
  CHECK(r.f < (0.2 - 3) * (0.2 - 3));  // it moved downhill
  o.max_evaluations = 200;
  o.ftol = 1e-16;
  const auto r2 = mix::fit::nelder_mead(f, {0.2}, o);
  CHECK(r2.converged);
  CHECK(r2.x[0] == Approx(3.0).margin(1e-6));
  auto r3 = mix::fit::nelder_mead([](const std::vector<double>& x) { return x[0] < 1 ? INFINITY : x[0]; }, {2.0}, o);
  CHECK(r3.x[0] >= 1.0);
  mix::fit::SimplexOptions bad;
  bad.max_evaluations = 2;
  CHECK_THROWS_WITH(mix::fit::nelder_mead(f, {0.0, 0.0}, bad), Catch::StartsWith("SimplexOptions::max_evaluations"));
  bad = {};
  bad.initial_step = 0;
  CHECK_THROWS_WITH(mix::fit::nelder_mead(f, {0.0}, bad), Catch::StartsWith("SimplexOptions::initial_step"));
  CHECK_THROWS_AS(mix::fit::nelder_mead(f, {}, {}), mix::InputError);
}
