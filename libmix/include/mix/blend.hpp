#pragma once
// Blend design: stockpile proportions (each >= 0, within optional bounds, summing
// to 100 %) whose combined gradation is closest, in weighted least squares, to a
// target gradation or to the AASHTO M 323 control-point band. Solved exactly as a
// small convex quadratic programme by a primal active-set method (Nocedal & Wright,
// Numerical Optimization, 2nd ed., Algorithm 16.3) on Eigen; no grid search.
// Part of the mix_gradation library.
#include <Eigen/Dense>

#include <optional>
#include <string>
#include <vector>

#include "mix/gradation.hpp"

namespace mix::blend {

// minimise 1/2 x'Hx + f'x  subject to  sum_{j in_sum} x_j = total,  lower <= x <= upper.
// H symmetric positive semidefinite (a tiny ridge makes it definite).
struct BoxSumQp {
  Eigen::MatrixXd hessian;
  Eigen::VectorXd linear, lower, upper;
  std::vector<bool> in_sum;
  double total = 100.0;
};
struct QpSolution {
  Eigen::VectorXd x;
  double sum_multiplier = 0.0;  // Lagrange multiplier of the sum constraint
  int iterations = 0;
};
// Throws InputError when the bounds cannot meet the sum, NumericalError when the
// active-set iteration does not terminate.
QpSolution solve_box_sum_qp(const BoxSumQp& qp);

// What the combined gradation should pass on one sieve: a point (low == high) or a
// band [low, high]; `two_sided` bands pull weakly towards their midpoint.
struct Target {
  double size_mm = 0.0;
  double low_pct = 0.0, high_pct = 100.0;
  double weight = 1.0;
  bool two_sided = false;
};
// A target gradation, weights 1 (or `weights` per sieve, same order as g).
std::vector<Target> point_targets(const gradation::Gradation& g, const std::vector<double>& weights = {});
// The M 323 control points of an NMAS as bands ("90 max" becomes [0, 90]).
std::vector<Target> band_targets(double nmas_mm);

struct Bounds {
  double lower_pct = 0.0, upper_pct = 100.0;
};

struct Result {
  std::vector<double> proportions_pct;
  gradation::Gradation combined;
  double weighted_sse = 0.0;   // sum w (c - nearest point of the target)^2, %^2
  int iterations = 0;
  std::vector<double> unused_sieves_mm;  // target sieves not listed by every stockpile
};

// Weight of the midpoint pull in band mode, relative to the band deviation: small
// enough to only break ties among blends that violate the band equally (within
// 1e-6 x sum of squared distances to the midpoints).
inline constexpr double band_midpoint_weight = 1e-6;

// Optimal proportions. `bounds` empty = 0-100 % for every stockpile.
Result optimise(const std::vector<gradation::Gradation>& stockpiles, const std::vector<Target>& targets,
                const std::vector<Bounds>& bounds = {});

// The objective of optimise for given proportions (checks them like combine()).
Result evaluate(const std::vector<gradation::Gradation>& stockpiles, const std::vector<Target>& targets,
                const std::vector<double>& proportions_pct);

// sum w (c - nearest point of [low, high])^2 over the targets whose sieve the
// combined gradation lists; the others are appended to *unused when given.
double weighted_sse(const gradation::Gradation& combined, const std::vector<Target>& targets,
                    std::vector<double>* unused = nullptr);

}  // namespace mix::blend
