#pragma once
// Nonlinear least squares shared by the compaction models, the master curves and the
// DEM calibration. The solver is GSL's gsl_multifit_nlinear (trust region; Levenberg–
// Marquardt, optionally with geodesic acceleration), wrapped so that a model is a C++
// callable: parameters -> residual vector, with an optional analytic Jacobian (central
// or forward finite differences otherwise).
//
//   minimise  S(p) = sum_i w_i r_i(p)^2     subject to lower_j <= p_j <= upper_j
//
// Bounds are enforced by a change of variables (p = lo + e^u for one bound,
// p = lo + (hi - lo) / (1 + e^-u) for two); the statistics are always computed in the
// original parameters from the Jacobian at the solution.
//
// Failure policy (never a silently wrong number): least_squares()/curve_fit() throw
// mix::NumericalError when no start converges, when the residuals are not finite at
// the solution, or when the Jacobian at the solution is (numerically) rank deficient,
// i.e. the parameters are not identifiable from the data. With
// Options::throw_on_failure = false they return instead, and the caller MUST check
// Result::converged (false) and Result::message; the statistics of such a result are
// NaN where they cannot be trusted.
//
// Statistics (n residuals, k parameters, dof = n - k):
//   sigma^2 = S / dof;  Cov = sigma^2 (J^T W J)^-1;  se = sqrt(diag Cov);
//   CI = p +- t_{1-(1-c)/2, dof} se (Student t, Boost.Math);
//   R^2 = 1 - S / sum w (y - ybar_w)^2 (only with observations);  RMSE = sqrt(S / n);
//   log L = -n/2 (ln 2 pi + ln(S/n) + 1) + 1/2 sum ln w_i   (Gaussian errors, ML sigma);
//   AIC = -2 log L + 2 (k + 1);  BIC = -2 log L + (k + 1) ln n   (sigma counted).
#include <Eigen/Dense>

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace mix::fit {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;

// r must be resized by the callee or arrives with size n_residuals (it does).
using ResidualFn = std::function<void(const Vector& p, Vector& r)>;
// J(i, j) = d r_i / d p_j, arrives sized n_residuals x n_parameters.
using JacobianFn = std::function<void(const Vector& p, Matrix& J)>;

inline constexpr double inf = std::numeric_limits<double>::infinity();

struct Problem {
  std::size_t n_residuals = 0;
  std::vector<std::string> names;      // one per parameter: defines the parameter count
  ResidualFn residuals;                // required
  JacobianFn jacobian;                 // optional: finite differences when empty
  std::vector<double> lower, upper;    // optional (empty = unbounded); -inf/+inf allowed
  std::vector<double> weights;         // optional w_i >= 0 (empty = all 1)
  // Optional observed values y_i (unweighted) when r_i = y_i - f_i: enables R^2.
  std::vector<double> observations;
};

enum class Scale { more, levenberg, marquardt };   // gsl_multifit_nlinear_scale_*
enum class Solver { qr, cholesky, svd };            // gsl_multifit_nlinear_solver_*
enum class Differences { central, forward };

struct Options {
  bool geodesic = false;          // Levenberg–Marquardt with geodesic acceleration
  double avmax = 0.75;            // max |a|/|v| accepted with geodesic acceleration
  Scale scale = Scale::more;
  Solver solver = Solver::qr;
  int max_iterations = 2000;      // per GSL run
  double xtol = 1e-12, gtol = 1e-12, ftol = 0.0;   // GSL driver tolerances
  int restarts = 3;               // re-runs from the converged point while S decreases
  // When a start fails, retry it with other trust-region settings (geodesic acceleration
  // on/off, Levenberg or Moré scaling) before giving up on it.
  bool fallback = true;
  Differences differences = Differences::central;
  double fd_step = 0.0;           // relative FD step; 0 = eps^(1/3) central, eps^(1/2) forward
  double confidence = 0.95;       // level of Result::ci_low/ci_high
  // A point is accepted as the minimum when the Gauss–Newton step predicted there is
  // below accept_rel * |p_j| or accept_se * se_j for every parameter.
  double accept_rel = 1e-8, accept_se = 1e-4;
  // Rank test on the column-scaled weighted Jacobian: singular when
  // sigma_min / sigma_max < rank_tol.
  double rank_tol = 1e-12;
  bool throw_on_failure = true;
};

struct Result {
  std::vector<std::string> names;
  Vector p;                        // estimates
  Vector se;                       // standard errors (NaN when dof == 0)
  Matrix covariance, correlation;
  Vector ci_low, ci_high;          // Options::confidence intervals
  double t_critical = NAN;
  Vector residuals;                // r_i(p), unweighted
  Vector fitted;                   // y_i - r_i when observations were given, else empty
  std::vector<bool> at_bound;      // estimate within 1e-8 (relative) of a bound: se suspect
  double ssr = NAN;                // weighted sum of squared residuals S
  double sigma = NAN;              // sqrt(S / dof)
  double rmse = NAN;               // sqrt(S / n)
  double r2 = NAN, r2_adjusted = NAN;
  double log_likelihood = NAN, aic = NAN, bic = NAN;
  std::size_t n = 0, k = 0, dof = 0;
  int iterations = 0, evaluations = 0;
  std::size_t start_index = 0;     // which start gave the result
  std::vector<double> start_ssr;   // final S from every start (NaN = that start failed)
  bool converged = false;
  std::string message;             // why not converged / notes

  // Index of a parameter by name (throws InputError).
  std::size_t index(const std::string& name) const;
  double value(const std::string& name) const { return p[static_cast<Eigen::Index>(index(name))]; }
  double stderr_of(const std::string& name) const { return se[static_cast<Eigen::Index>(index(name))]; }
};

// Solves from every start and keeps the converged run with the smallest S.
Result least_squares(const Problem& problem, const std::vector<Vector>& starts, const Options& options = {});
Result least_squares(const Problem& problem, const Vector& start, const Options& options = {});

// ---- curve fitting: y = f(x, p) ------------------------------------------------------
using ModelFn = std::function<double(double x, const Vector& p)>;
// g(j) = d f(x, p) / d p_j, g arrives sized to the parameter count.
using GradientFn = std::function<void(double x, const Vector& p, Eigen::Ref<Vector> g)>;

struct Model {
  std::string name;
  std::vector<std::string> names;     // parameter names
  ModelFn f;                          // required
  GradientFn gradient;                // optional
  std::vector<double> lower, upper;   // optional bounds
};

// Residuals r_i = y_i - f(x_i, p); weights empty = 1.
Result curve_fit(const Model& model, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& weights, const std::vector<Vector>& starts,
                 const Options& options = {});

// Standard error of a scalar function of the parameters by the delta method,
// sqrt(g^T Cov g) with g the central-difference gradient of fn at result.p.
double delta_method_se(const std::function<double(const Vector&)>& fn, const Result& result);

// Standard error of the fitted mean f(x, p) at x (delta method).
double prediction_se(const Model& model, const Result& result, double x);

// ---- derivative-free minimisation: Nelder–Mead ---------------------------------------
// minimise f(x), x in R^d, from the simplex {x0, x0 + step e_1, ..., x0 + step e_d} with
// the standard coefficients (reflection 1, expansion 2, contraction 0.5, shrink 0.5;
// Nelder & Mead 1965), for expensive or noisy objectives (the DEM calibration): the
// evaluation budget is a hard limit, and reflection is taken against the best vertex
// when d = 1. Work in unconstrained coordinates (log, logit) for bounded parameters.
//
// Failure policy: bad options throw InputError naming the field; an objective value
// that is not finite is taken as +inf (a bad point, not an error); the search never
// throws for running out of budget — it returns the best point seen with
// converged = false, and the caller decides.
using ObjectiveFn = std::function<double(const std::vector<double>& x)>;
struct SimplexOptions {
  int max_evaluations = 200;  // including the d + 1 of the starting simplex
  double initial_step = 0.5;  // edge of the starting simplex, in x's units
  double ftol = 0.0;          // converged when max f − min f over the simplex ≤ ftol (0 = run the budget)
};
struct SimplexResult {
  std::vector<double> x;      // best point evaluated
  double f = NAN;             // f(x)
  int evaluations = 0;
  bool converged = false;     // the simplex spread in f fell to ftol (false: budget spent)
};
SimplexResult nelder_mead(const ObjectiveFn& f, const std::vector<double>& x0, const SimplexOptions& options = {});

}  // namespace mix::fit
