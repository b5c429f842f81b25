// Blend optimisation: the box-sum QP on analytic cases, exact recovery of a known
// blend, optimality (KKT) conditions, and the report's Rep. SP5 design problem:
// the four Table 5.7 stockpiles targeting Indiana's SP5 gradation (Table 5.3 / 5.9).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "mix/blend.hpp"
#include "mix/error.hpp"
#include "mix/io/csv.hpp"

#include "gradation/long_tables.hpp"

namespace b = mix::blend;
namespace g = mix::gradation;

namespace {

// Index of a sieve in a gradation, sizes compared to 1e-9 mm (the CSV values carry
// their decimal digits exactly, but 2.36 read from a file need not equal the literal).
std::size_t sieve_index(const g::Gradation& c, double size_mm) {
  for (std::size_t i = 0; i < c.size_mm.size(); ++i)
    if (std::abs(c.size_mm[i] - size_mm) < 1e-9) return i;
  return c.size_mm.size();
}

std::vector<g::Gradation> table_5_7() {
  auto m = gradations(dataset("stockpile_gradations.csv"), "stockpile");
  return {m.at("half_inch_ca"), m.at("half_inch_taconite"), m.at("rock_fines"), m.at("natural_sand")};
}

// Independent check of the KKT conditions of min sum w (A p - t)^2, sum p = 100,
// lo <= p <= hi: with gradient q, there is one nu with q_j = nu for the proportions
// strictly inside their bounds, q_j >= nu at a lower bound and q_j <= nu at an upper one.
void check_kkt(const std::vector<g::Gradation>& piles, const g::Gradation& target, const std::vector<double>& p,
               const std::vector<b::Bounds>& bounds) {
  const std::size_t n = piles.size();
  std::vector<double> q(n, 0.0);
  for (std::size_t i = 0; i < target.size_mm.size(); ++i) {
    double c = 0.0;
    std::vector<double> a(n);
    bool listed = true;
    for (std::size_t j = 0; j < n && listed; ++j) {
      const std::size_t k = sieve_index(piles[j], target.size_mm[i]);
      listed = k < piles[j].size_mm.size();
      if (!listed) break;
      a[j] = piles[j].percent_passing[k] / 100.0;
      c += a[j] * p[j];
    }
    if (!listed) continue;
    for (std::size_t j = 0; j < n; ++j) q[j] += 2.0 * a[j] * (c - target.percent_passing[i]);
  }
  double nu = NAN;
  for (std::size_t j = 0; j < n; ++j) {
    const double lo = bounds.empty() ? 0.0 : bounds[j].lower_pct, hi = bounds.empty() ? 100.0 : bounds[j].upper_pct;
    if (p[j] > lo + 1e-7 && p[j] < hi - 1e-7) {
      if (std::isnan(nu)) nu = q[j];
      CHECK(q[j] == Approx(nu).margin(1e-6));
    }
  }
  REQUIRE_FALSE(std::isnan(nu));
  for (std::size_t j = 0; j < n; ++j) {
    const double lo = bounds.empty() ? 0.0 : bounds[j].lower_pct, hi = bounds.empty() ? 100.0 : bounds[j].upper_pct;
    if (p[j] <= lo + 1e-7) CHECK(q[j] >= nu - 1e-6);
    if (p[j] >= hi - 1e-7) CHECK(q[j] <= nu + 1e-6);
  }
}

}  // namespace

TEST_CASE("box-sum QP: projections onto the simplex", "[blend]") {
  // min (x1 - 30)^2 + (x2 - 90)^2, x1 + x2 = 100: x = (20, 80).
  b::BoxSumQp qp;
  qp.hessian = Eigen::Matrix2d::Identity();
  qp.linear = Eigen::Vector2d(-30, -90);
  qp.lower = Eigen::Vector2d(0, 0);
  qp.upper = Eigen::Vector2d(100, 100);
  qp.in_sum = {true, true};
  auto s = b::solve_box_sum_qp(qp);
  CHECK(s.x(0) == Approx(20).margin(1e-8));
  CHECK(s.x(1) == Approx(80).margin(1e-8));
  // With x2 <= 70 the upper bound is active: (30, 70).
  qp.upper(1) = 70;
  s = b::solve_box_sum_qp(qp);
  CHECK(s.x(0) == Approx(30).margin(1e-8));
  CHECK(s.x(1) == Approx(70).margin(1e-8));
  // Three variables, one driven to its lower bound: target (60, 50, -20) -> (55, 45, 0).
  b::BoxSumQp q3;
  q3.hessian = Eigen::Matrix3d::Identity();
  q3.linear = Eigen::Vector3d(-60, -50, 20);
  q3.lower = Eigen::Vector3d::Zero();
  q3.upper = Eigen::Vector3d::Constant(100);
  q3.in_sum = {true, true, true};
  s = b::solve_box_sum_qp(q3);
  CHECK(s.x(0) == Approx(55).margin(1e-8));
  CHECK(s.x(1) == Approx(45).margin(1e-8));
  CHECK(s.x(2) == Approx(0).margin(1e-10));
  // Bounds that cannot sum to 100.
  q3.upper = Eigen::Vector3d::Constant(30);
  CHECK_THROWS_AS(b::solve_box_sum_qp(q3), mix::InputError);
}

TEST_CASE("a target that is itself a blend is recovered exactly", "[blend]") {
  const auto piles = table_5_7();
  const auto target = g::combine(piles, {11, 12, 39, 38}, "target");
  const auto r = b::optimise(piles, b::point_targets(target));
  REQUIRE(r.proportions_pct.size() == 4);
  CHECK(r.proportions_pct[0] == Approx(11).margin(1e-6));
  CHECK(r.proportions_pct[1] == Approx(12).margin(1e-6));
  CHECK(r.proportions_pct[2] == Approx(39).margin(1e-6));
  CHECK(r.proportions_pct[3] == Approx(38).margin(1e-6));
  CHECK(r.weighted_sse < 1e-10);
}

TEST_CASE("Rep. SP5: optimised blend at least as close to Indiana's SP5 as the published 11/12/39/38",
          "[blend]") {
  const auto piles = table_5_7();
  const auto indiana = gradations(dataset("indiana_sp5_mix_design.csv"), "").at("all");
  const auto targets = b::point_targets(indiana);
  const auto published = b::evaluate(piles, targets, {11, 12, 39, 38});
  // The 6.3 mm sieve of Table 5.3 is not in Table 5.7: 9 sieves compared.
  REQUIRE(published.unused_sieves_mm == std::vector<double>{6.3});
  // Hand check of the published blend on the 9 sieves: sum of squares 106.21 %^2.
  CHECK(published.weighted_sse == Approx(106.2145).margin(1e-3));

  const auto r = b::optimise(piles, targets);
  CHECK(r.unused_sieves_mm == std::vector<double>{6.3});
  CHECK(r.weighted_sse <= published.weighted_sse);
  double sum = 0.0;
  for (double p : r.proportions_pct) {
    CHECK(p >= 0.0);
    sum += p;
  }
  CHECK(sum == Approx(100.0).margin(1e-9));
  check_kkt(piles, indiana, r.proportions_pct, {});
  // No 1 %-step blend beats the optimum (the best on that grid is 0/2/93/5 with 37.658).
  double grid_best = 1e300;
  for (int p0 = 0; p0 <= 100; ++p0)
    for (int p1 = 0; p1 <= 100 - p0; ++p1)
      for (int p2 = 0; p2 <= 100 - p0 - p1; ++p2) {
        const double sse = b::weighted_sse(g::combine(piles, {double(p0), double(p1), double(p2),
                                                              double(100 - p0 - p1 - p2)}),
                                           targets);
        grid_best = std::min(grid_best, sse);
      }
  CHECK(grid_best == Approx(37.658).margin(1e-3));
  CHECK(r.weighted_sse <= grid_best + 1e-9);
}

TEST_CASE("bounds are respected and the solution is optimal within them", "[blend]") {
  const auto piles = table_5_7();
  const auto indiana = gradations(dataset("indiana_sp5_mix_design.csv"), "").at("all");
  std::vector<b::Bounds> bounds = {{5, 20}, {5, 20}, {0, 60}, {20, 50}};
  const auto r = b::optimise(piles, b::point_targets(indiana), bounds);
  for (std::size_t j = 0; j < 4; ++j) {
    CHECK(r.proportions_pct[j] >= bounds[j].lower_pct - 1e-9);
    CHECK(r.proportions_pct[j] <= bounds[j].upper_pct + 1e-9);
  }
  check_kkt(piles, indiana, r.proportions_pct, bounds);
  const auto unbounded = b::optimise(piles, b::point_targets(indiana));
  CHECK(r.weighted_sse >= unbounded.weighted_sse);
  // Weights change the answer: a heavy 0.075 mm sieve pulls P0.075 towards 4.0 %.
  std::vector<double> w(indiana.size_mm.size(), 1.0);
  w.back() = 100.0;
  const auto heavy = b::optimise(piles, b::point_targets(indiana, w));
  CHECK(std::abs(heavy.combined.percent_passing.back() - 4.0) <
        std::abs(unbounded.combined.percent_passing.back() - 4.0));
  CHECK_THROWS_AS(b::optimise(piles, b::point_targets(indiana), {{0, 10}, {0, 10}, {0, 10}, {0, 10}}),
                  mix::InputError);
}

TEST_CASE("control-point band: least violation, then closest to the band midpoints", "[blend]") {
  const auto piles = table_5_7();
  const auto band = b::band_targets(9.5);
  const auto r = b::optimise(piles, band);
  const auto published = b::evaluate(piles, band, {11, 12, 39, 38});
  CHECK(r.weighted_sse <= published.weighted_sse + 1e-9);
  // No stockpile passes 100 % on 12.5 mm (Table 5.7: 96.54-99.92), so no blend meets that
  // control point. The least-squares trade-off leaves the others met or missed by less
  // than 0.05 %, which passes at the 0.1 % reporting precision.
  const auto checks = g::check_control_points(r.combined, 9.5);
  CHECK_FALSE(checks[0].pass);
  CHECK(*checks[0].passing > 99.0);
  for (std::size_t i = 1; i < checks.size(); ++i) {
    const auto& c = checks[i];
    CHECK(*c.passing >= c.point.min_pct.value_or(0.0) - 0.05);
    CHECK(*c.passing <= c.point.max_pct.value_or(100.0) + 0.05);
    CHECK(c.pass);
  }
  CHECK(r.weighted_sse > 0.0);
  // The objective optimised is V + eps M (V the band violation, M the squared distances
  // to the two-sided band midpoints): no blend on a 1 % grid has a lower one.
  auto objective = [&](const g::Gradation& c) {
    double m = 0.0;
    for (const auto& t : band) {
      if (!t.two_sided) continue;
      const std::size_t k = sieve_index(c, t.size_mm);
      if (k >= c.size_mm.size()) return 1e300;
      const double dev = c.percent_passing[k] - 0.5 * (t.low_pct + t.high_pct);
      m += t.weight * dev * dev;
    }
    return b::weighted_sse(c, band) + b::band_midpoint_weight * m;
  };
  double grid_best = 1e300, grid_best_violation = 1e300;
  for (int p0 = 0; p0 <= 100; ++p0)
    for (int p1 = 0; p1 <= 100 - p0; ++p1)
      for (int p2 = 0; p2 <= 100 - p0 - p1; ++p2) {
        const auto c = g::combine(piles, {double(p0), double(p1), double(p2), double(100 - p0 - p1 - p2)});
        grid_best = std::min(grid_best, objective(c));
        grid_best_violation = std::min(grid_best_violation, b::weighted_sse(c, band));
      }
  CHECK(objective(r.combined) <= grid_best + 1e-9);
  CHECK(r.weighted_sse <= grid_best_violation + 1e-9);
}
