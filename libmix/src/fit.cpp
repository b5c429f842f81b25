#include "mix/fit.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>


#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <mutex>
#include <numeric>
#include <limits>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"

namespace mix::fit {

namespace {

using Index = Eigen::Index;

void gsl_quiet() {
  static std::once_flag once;
  std::call_once(once, [] { gsl_set_error_handler_off(); });
}

enum class Bound { none, lower, upper, both };

// Everything the GSL callbacks need: the problem, the transformation of bounded
// parameters, the square roots of the weights and a slot for an exception thrown by
// the user's callables (it must not unwind through GSL's C frames).
struct Context {
  const Problem* problem = nullptr;
  const Options* options = nullptr;
  Index n = 0, k = 0;
  std::vector<Bound> bound;
  Vector lo, hi, sqrtw;
  std::exception_ptr error;
  int evaluations = 0;

  double to_p(Index j, double u) const {
    switch (bound[j]) {
      case Bound::none: return u;
      case Bound::lower: return lo[j] + std::exp(u);
      case Bound::upper: return hi[j] - std::exp(u);
      case Bound::both: return lo[j] + (hi[j] - lo[j]) / (1.0 + std::exp(-u));
    }
    return u;
  }
  double dp_du(Index j, double u) const {
    switch (bound[j]) {
      case Bound::none: return 1.0;
      case Bound::lower: return std::exp(u);
      case Bound::upper: return -std::exp(u);
      case Bound::both: {
        const double s = 1.0 / (1.0 + std::exp(-u));
        return (hi[j] - lo[j]) * s * (1.0 - s);
      }
    }
    return 1.0;
  }
  // Start strictly inside the bounds (a start on a bound is moved just inside it).
  double to_u(Index j, double p) const {
    auto inside = [](double b) { return 1e-6 * std::max(1.0, std::abs(b)); };
    switch (bound[j]) {
      case Bound::none: return p;
      case Bound::lower: return std::log(std::max(p - lo[j], inside(lo[j])));
      case Bound::upper: return std::log(std::max(hi[j] - p, inside(hi[j])));
      case Bound::both: {
        const double w = hi[j] - lo[j];
        const double e = std::min(inside(w), 1e-6 * w);
        const double q = std::clamp(p, lo[j] + e, hi[j] - e);
        return std::log((q - lo[j]) / (hi[j] - q));
      }
    }
    return p;
  }
  Vector p_of(const gsl_vector* u) const {
    Vector p(k);
    for (Index j = 0; j < k; ++j) p[j] = to_p(j, gsl_vector_get(u, static_cast<std::size_t>(j)));
    return p;
  }

  void residuals(const Vector& p, Vector& r) {
    r.setZero(n);
    problem->residuals(p, r);
    ++evaluations;
    if (r.size() != n)
      throw InputError(fmt::format("fit: the residual function returned {} values, expected {}", r.size(), n));
  }

  // Unweighted Jacobian in the original parameters (analytic or finite differences).
  void jacobian(const Vector& p, Matrix& J) {
    J.setZero(n, k);
    if (problem->jacobian) {
      problem->jacobian(p, J);
      if (J.rows() != n || J.cols() != k)
        throw InputError(fmt::format("fit: the Jacobian function returned {}x{}, expected {}x{}", J.rows(),
                                     J.cols(), n, k));
      return;
    }
    const bool central = options->differences == Differences::central;
    const double eps = std::numeric_limits<double>::epsilon();
    const double rel = options->fd_step > 0 ? options->fd_step : (central ? std::cbrt(eps) : std::sqrt(eps));
    Vector r0, rp, rm;
    if (!central) residuals(p, r0);
    for (Index j = 0; j < k; ++j) {
      const double h = rel * (p[j] != 0.0 ? std::abs(p[j]) : 1.0);
      Vector q = p;
      const bool up_ok = !(p[j] + h > hi[j]), down_ok = !(p[j] - h < lo[j]);
      if (central && up_ok && down_ok) {
        q[j] = p[j] + h;
        residuals(q, rp);
        q[j] = p[j] - h;
        residuals(q, rm);
        J.col(j) = (rp - rm) / (2.0 * h);
      } else {
        if (r0.size() == 0) residuals(p, r0);
        const double s = up_ok ? h : -h;
        q[j] = p[j] + s;
        residuals(q, rp);
        J.col(j) = (rp - r0) / s;
      }
    }
  }
};

int f_callback(const gsl_vector* u, void* data, gsl_vector* f) {
  auto& c = *static_cast<Context*>(data);
  try {
    Vector r;
    c.residuals(c.p_of(u), r);
    for (Index i = 0; i < c.n; ++i) gsl_vector_set(f, static_cast<std::size_t>(i), c.sqrtw[i] * r[i]);
  } catch (...) {
    c.error = std::current_exception();
    return GSL_EBADFUNC;
  }
  return GSL_SUCCESS;
}

int df_callback(const gsl_vector* u, void* data, gsl_matrix* J) {
  auto& c = *static_cast<Context*>(data);
  try {
    Matrix Jp;
    c.jacobian(c.p_of(u), Jp);
    for (Index j = 0; j < c.k; ++j) {
      const double d = c.dp_du(j, gsl_vector_get(u, static_cast<std::size_t>(j)));
      for (Index i = 0; i < c.n; ++i) {
        const double v = c.sqrtw[i] * Jp(i, j) * d;
        if (!std::isfinite(v)) return GSL_EBADFUNC;
        gsl_matrix_set(J, static_cast<std::size_t>(i), static_cast<std::size_t>(j), v);
      }
    }
  } catch (...) {
    c.error = std::current_exception();
    return GSL_EBADFUNC;
  }
  return GSL_SUCCESS;
}

// Column-scaled SVD of the weighted Jacobian: Jw = (U S V^T) D, D = column norms.
struct Linearisation {
  Vector d;            // column norms
  Eigen::JacobiSVD<Matrix> svd;
  double condition = NAN;
  bool singular = false;
  Index worst = -1;    // parameter with the largest share of the null direction
};

Linearisation linearise(const Matrix& Jw, double rank_tol) {
  Linearisation L;
  const Index k = Jw.cols();
  L.d.resize(k);
  Matrix Js = Jw;
  for (Index j = 0; j < k; ++j) {
    L.d[j] = Jw.col(j).norm();
    if (L.d[j] > 0 && std::isfinite(L.d[j])) Js.col(j) /= L.d[j];
  }
  L.svd.compute(Js, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Vector& s = L.svd.singularValues();
  const double smax = s.size() ? s[0] : 0.0, smin = s.size() ? s[s.size() - 1] : 0.0;
  L.condition = smin > 0 ? smax / smin : inf;
  bool zero_column = false;
  for (Index j = 0; j < k; ++j)
    if (!(L.d[j] > 0) || !std::isfinite(L.d[j])) zero_column = true;
  L.singular = zero_column || !(smin > rank_tol * smax);
  if (L.singular && k > 0) {
    Vector v = L.svd.matrixV().col(k - 1).cwiseAbs();
    for (Index j = 0; j < k; ++j)
      if (!(L.d[j] > 0) || !std::isfinite(L.d[j])) v[j] = inf;
    v.maxCoeff(&L.worst);
  }
  return L;
}

// (Jw^T Jw)^-1 from the scaled SVD.
Matrix inverse_normal(const Linearisation& L) {
  const Matrix& V = L.svd.matrixV();
  Vector s2inv = L.svd.singularValues().array().square().inverse();
  Matrix C = V * s2inv.asDiagonal() * V.transpose();
  Vector dinv = L.d.array().inverse();
  return dinv.asDiagonal() * C * dinv.asDiagonal();
}

// Gauss–Newton step -pinv(Jw) rw.
Vector gauss_newton_step(const Linearisation& L, const Vector& rw) {
  Vector z = L.svd.solve(rw);
  return -(z.array() / L.d.array()).matrix();
}

struct Run {
  Vector p;
  double ssr = NAN;
  bool accepted = false;
  int iterations = 0;
  std::string message;
};

const char* status_text(int status) {
  switch (status) {
    case GSL_SUCCESS: return "GSL reported convergence";
    case GSL_EMAXITER: return "iteration limit reached";
    case GSL_ENOPROG: return "no further progress possible";
    case GSL_EBADFUNC: return "the model returned a non-finite value";
    default: return gsl_strerror(status);
  }
}

bool near_bound(double p, double lo, double hi) {
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-6 * std::max(1.0, std::abs(b)); };
  return (std::isfinite(lo) && close(p, lo)) || (std::isfinite(hi) && close(p, hi));
}

// Is p a (local) minimum? The Gauss–Newton step predicted at p must be negligible.
bool accept_point(Context& c, const Vector& p, double* ssr, std::string* why) {
  Vector r;
  c.residuals(p, r);
  Vector rw = c.sqrtw.cwiseProduct(r);
  if (!rw.allFinite()) {
    *why = "the residuals are not finite at the solution";
    return false;
  }
  *ssr = rw.squaredNorm();
  Matrix J;
  c.jacobian(p, J);
  Matrix Jw = c.sqrtw.asDiagonal() * J;
  if (!Jw.allFinite()) {
    *why = "the Jacobian is not finite at the solution";
    return false;
  }
  auto L = linearise(Jw, c.options->rank_tol);
  if (L.singular) {
    *why = "the Jacobian is singular at the solution";
    return false;
  }
  const Index dof = c.n - c.k;
  Vector se = Vector::Zero(c.k);
  if (dof > 0) se = (inverse_normal(L).diagonal() * (*ssr / static_cast<double>(dof))).cwiseSqrt();
  // Gauss–Newton step over the free parameters; a parameter on a bound whose step points
  // out of the feasible region is held there (its bound is active) and the step of the
  // others recomputed without it (the Karush–Kuhn–Tucker check of a bounded minimum).
  std::vector<bool> active(static_cast<std::size_t>(c.k), false);
  Vector delta = gauss_newton_step(L, rw);
  for (Index round = 0; round < c.k; ++round) {
    bool changed = false;
    for (Index j = 0; j < c.k; ++j) {
      if (active[static_cast<std::size_t>(j)] || !near_bound(p[j], c.lo[j], c.hi[j])) continue;
      const bool at_lower = std::isfinite(c.lo[j]) && std::abs(p[j] - c.lo[j]) < std::abs(p[j] - c.hi[j]);
      if (at_lower ? delta[j] < 0 : delta[j] > 0) active[static_cast<std::size_t>(j)] = changed = true;
    }
    if (!changed) break;
    std::vector<Index> free;
    for (Index j = 0; j < c.k; ++j)
      if (!active[static_cast<std::size_t>(j)]) free.push_back(j);
    delta.setZero();
    if (free.empty()) break;
    Matrix Jf(c.n, static_cast<Index>(free.size()));
    for (std::size_t q = 0; q < free.size(); ++q) Jf.col(static_cast<Index>(q)) = Jw.col(free[q]);
    auto Lf = linearise(Jf, c.options->rank_tol);
    if (Lf.singular) break;
    Vector df = gauss_newton_step(Lf, rw);
    for (std::size_t q = 0; q < free.size(); ++q) delta[free[q]] = df[static_cast<Index>(q)];
  }
  for (Index j = 0; j < c.k; ++j) {
    if (active[static_cast<std::size_t>(j)]) continue;
    const double a = std::abs(delta[j]);
    if (!(a <= c.options->accept_rel * std::abs(p[j]) || a <= c.options->accept_se * se[j] || a == 0.0)) {
      *why = fmt::format("the solution is not a minimum (the Gauss-Newton step for '{}' is {:.3g})",
                         c.problem->names[static_cast<std::size_t>(j)], delta[j]);
      return false;
    }
  }
  return true;
}

// A few Gauss–Newton steps from an accepted minimum: near the solution they use the
// gradient, which resolves the parameters better than comparisons of S (S is flat there
// to rounding). A step is kept only when it stays inside the bounds and S does not grow
// beyond rounding.
void polish(Context& c, Vector& p, double& ssr) {
  const double eps = std::numeric_limits<double>::epsilon();
  for (int it = 0; it < 4; ++it) {
    Vector r;
    c.residuals(p, r);
    Vector rw = c.sqrtw.cwiseProduct(r);
    Matrix J;
    c.jacobian(p, J);
    Matrix Jw = c.sqrtw.asDiagonal() * J;
    if (!rw.allFinite() || !Jw.allFinite()) return;
    auto L = linearise(Jw, c.options->rank_tol);
    if (L.singular) return;
    Vector q = p + gauss_newton_step(L, rw);
    for (Index j = 0; j < c.k; ++j)
      if (!(q[j] > c.lo[j] && q[j] < c.hi[j])) return;
    Vector rq;
    c.residuals(q, rq);
    const double sq = c.sqrtw.cwiseProduct(rq).squaredNorm();
    if (!std::isfinite(sq) || sq > ssr * (1.0 + 8.0 * eps)) return;
    const bool tiny = ((q - p).array().abs() <= 4.0 * eps * p.array().abs()).all();
    p = q;
    ssr = std::min(ssr, sq);
    if (tiny) return;
  }
}

Run solve_from(Context& c, const Options& o, const Vector& start) {
  const auto n = static_cast<std::size_t>(c.n), k = static_cast<std::size_t>(c.k);
  gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
  prm.trs = o.geodesic ? gsl_multifit_nlinear_trs_lmaccel : gsl_multifit_nlinear_trs_lm;
  prm.scale = o.scale == Scale::more        ? gsl_multifit_nlinear_scale_more
              : o.scale == Scale::levenberg ? gsl_multifit_nlinear_scale_levenberg
                                            : gsl_multifit_nlinear_scale_marquardt;
  prm.solver = o.solver == Solver::qr         ? gsl_multifit_nlinear_solver_qr
               : o.solver == Solver::cholesky ? gsl_multifit_nlinear_solver_cholesky
                                              : gsl_multifit_nlinear_solver_svd;
  prm.avmax = o.avmax;

  gsl_multifit_nlinear_fdf fdf;
  fdf.f = f_callback;
  fdf.df = df_callback;
  fdf.fvv = nullptr;  // geodesic acceleration: second directional derivative by differences
  fdf.n = n;
  fdf.p = k;
  fdf.params = &c;

  std::unique_ptr<gsl_multifit_nlinear_workspace, void (*)(gsl_multifit_nlinear_workspace*)> w(
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, n, k), gsl_multifit_nlinear_free);
  if (!w) throw NumericalError("fit: cannot allocate the GSL workspace");
  std::unique_ptr<gsl_vector, void (*)(gsl_vector*)> u(gsl_vector_alloc(k), gsl_vector_free);

  Run run;
  Vector current = start;
  for (std::size_t j = 0; j < k; ++j) gsl_vector_set(u.get(), j, c.to_u(static_cast<Index>(j), start[static_cast<Index>(j)]));
  for (int attempt = 0; attempt <= std::max(0, o.restarts); ++attempt) {
    c.error = nullptr;
    int status = gsl_multifit_nlinear_init(u.get(), &fdf, w.get());
    int info = 0;
    if (status == GSL_SUCCESS)
      status = gsl_multifit_nlinear_driver(static_cast<std::size_t>(o.max_iterations), o.xtol, o.gtol, o.ftol,
                                           nullptr, nullptr, &info, w.get());
    if (c.error) std::rethrow_exception(c.error);
    run.iterations += static_cast<int>(gsl_multifit_nlinear_niter(w.get()));
    const gsl_vector* x = gsl_multifit_nlinear_position(w.get());
    Vector p = c.p_of(x);
    if (!p.allFinite()) {
      run.message = "the parameters diverged";
      break;
    }
    if (attempt == 0 && status == GSL_EBADFUNC && run.iterations == 0) {
      run.message = "the model is not finite at the start";
      break;
    }
    double ssr = NAN;
    std::string why;
    const bool ok = accept_point(c, p, &ssr, &why);
    if (c.error) std::rethrow_exception(c.error);
    const bool improved = !std::isfinite(run.ssr) || ssr < run.ssr;
    if (improved) {
      run.p = p;
      run.ssr = ssr;
      run.accepted = ok;
      run.message = ok ? "converged" : fmt::format("{}; {}", status_text(status), why);
    }
    if (ok || !improved) break;
    gsl_vector_memcpy(u.get(), x);  // restart from the point reached
  }
  if (run.accepted) polish(c, run.p, run.ssr);
  return run;
}

void check_problem(const Problem& pr, const std::vector<Vector>& starts) {
  const std::size_t k = pr.names.size();
  if (k == 0) throw InputError("fit: the problem has no parameters");
  if (!pr.residuals) throw InputError("fit: the problem has no residual function");
  if (pr.n_residuals < k)
    throw InputError(fmt::format("fit: {} data point(s) cannot determine {} parameter(s)", pr.n_residuals, k));
  if (!pr.lower.empty() && pr.lower.size() != k) throw InputError("fit: 'lower' must have one bound per parameter");
  if (!pr.upper.empty() && pr.upper.size() != k) throw InputError("fit: 'upper' must have one bound per parameter");
  if (!pr.weights.empty() && pr.weights.size() != pr.n_residuals)
    throw InputError("fit: 'weights' must have one value per residual");
  if (!pr.observations.empty() && pr.observations.size() != pr.n_residuals)
    throw InputError("fit: 'observations' must have one value per residual");
  for (double w : pr.weights)
    if (!(w >= 0) || !std::isfinite(w)) throw InputError("fit: weights must be finite and >= 0");
  for (std::size_t j = 0; j < k; ++j) {
    const double lo = pr.lower.empty() ? -inf : pr.lower[j], hi = pr.upper.empty() ? inf : pr.upper[j];
    if (!(lo < hi)) throw InputError(fmt::format("fit: empty bounds for parameter '{}'", pr.names[j]));
  }
  if (starts.empty()) throw InputError("fit: no start vector");
  for (const auto& s : starts) {
    if (s.size() != static_cast<Index>(k))
      throw InputError(fmt::format("fit: a start vector has {} values, expected {}", s.size(), k));
    if (!s.allFinite()) throw InputError("fit: a start vector is not finite");
  }
}

}  // namespace

std::size_t Result::index(const std::string& name) const {
  for (std::size_t j = 0; j < names.size(); ++j)
    if (names[j] == name) return j;
  throw InputError(fmt::format("fit: no parameter named '{}'", name));
}

Result least_squares(const Problem& pr, const Vector& start, const Options& options) {
  return least_squares(pr, std::vector<Vector>{start}, options);
}

Result least_squares(const Problem& pr, const std::vector<Vector>& starts, const Options& options) {
  gsl_quiet();
  check_problem(pr, starts);
  Context c;
  c.problem = &pr;
  c.options = &options;
  c.n = static_cast<Index>(pr.n_residuals);
  c.k = static_cast<Index>(pr.names.size());
  c.lo.setConstant(c.k, -inf);
  c.hi.setConstant(c.k, inf);
  c.bound.assign(static_cast<std::size_t>(c.k), Bound::none);
  for (Index j = 0; j < c.k; ++j) {
    if (!pr.lower.empty()) c.lo[j] = pr.lower[static_cast<std::size_t>(j)];
    if (!pr.upper.empty()) c.hi[j] = pr.upper[static_cast<std::size_t>(j)];
    const bool l = std::isfinite(c.lo[j]), h = std::isfinite(c.hi[j]);
    c.bound[static_cast<std::size_t>(j)] = l && h ? Bound::both : l ? Bound::lower : h ? Bound::upper : Bound::none;
  }
  c.sqrtw.setOnes(c.n);
  for (Index i = 0; i < c.n && !pr.weights.empty(); ++i) c.sqrtw[i] = std::sqrt(pr.weights[static_cast<std::size_t>(i)]);
  const Index n_eff = pr.weights.empty() ? c.n : (c.sqrtw.array() > 0).count();
  if (n_eff < c.k)
    throw InputError(fmt::format("fit: {} data point(s) with non-zero weight cannot determine {} parameter(s)", n_eff, c.k));

  if (!(options.confidence > 0 && options.confidence < 1))
    throw InputError(fmt::format("fit: Options::confidence must be in (0, 1), not {}", options.confidence));

  Result res;
  res.names = pr.names;
  res.n = static_cast<std::size_t>(n_eff);
  res.k = static_cast<std::size_t>(c.k);
  res.dof = res.n - res.k;

  int best = -1;
  std::vector<Run> runs;
  // Trust-region variants tried, in order, on a start whose run fails.
  std::vector<Options> variants{options};
  if (options.fallback) {
    for (auto [geo, scale] : {std::pair{true, Scale::levenberg}, std::pair{false, Scale::levenberg},
                              std::pair{!options.geodesic, options.scale}, std::pair{true, Scale::more}}) {
      Options v = options;
      v.geodesic = geo;
      v.scale = scale;
      bool seen = false;
      for (const auto& u : variants) seen = seen || (u.geodesic == v.geodesic && u.scale == v.scale);
      if (!seen) variants.push_back(v);
    }
  }
  for (const auto& s : starts) {
    Run first;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      Run r = solve_from(c, variants[v], s);
      if (v == 0) first = r;
      else r.iterations += first.iterations;
      if (r.accepted) {
        first = r;
        break;
      }
      if (v > 0) first.iterations = r.iterations;
    }
    runs.push_back(first);
    const Run& r = runs.back();
    res.start_ssr.push_back(r.accepted ? r.ssr : NAN);
    res.iterations += r.iterations;
    if (r.accepted && (best < 0 || r.ssr < runs[static_cast<std::size_t>(best)].ssr)) best = static_cast<int>(runs.size()) - 1;
  }
  res.evaluations = c.evaluations;
  if (best < 0) {
    std::string why;
    bool all_same = runs.size() > 1;
    for (const auto& r : runs) all_same = all_same && r.message == runs.front().message;
    if (all_same)
      why = fmt::format("all {} starts: {}", runs.size(), runs.front().message.empty() ? "failed" : runs.front().message);
    else
      for (std::size_t i = 0; i < runs.size(); ++i)
        why += fmt::format("{}start {}: {}", i ? "; " : "", i + 1, runs[i].message.empty() ? "failed" : runs[i].message);
    if (options.throw_on_failure) throw NumericalError("the fit did not converge (" + why + ")");
    // Best of the failed runs, flagged.
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (std::isfinite(runs[i].ssr) && (best < 0 || runs[i].ssr < runs[static_cast<std::size_t>(best)].ssr))
        best = static_cast<int>(i);
    res.converged = false;
    res.message = why;
    if (best < 0) {
      res.p = starts.front();
      return res;
    }
  } else {
    res.converged = true;
    res.message = "converged";
  }
  const Run& run = runs[static_cast<std::size_t>(best)];
  res.start_index = static_cast<std::size_t>(best);
  res.p = run.p;

  // Statistics at the solution, in the original parameters.
  Vector r;
  c.residuals(res.p, r);
  res.residuals = r;
  Vector rw = c.sqrtw.cwiseProduct(r);
  res.ssr = rw.squaredNorm();
  Matrix J;
  c.jacobian(res.p, J);
  Matrix Jw = c.sqrtw.asDiagonal() * J;
  const Index k = c.k;
  res.at_bound.resize(res.k);
  for (Index j = 0; j < k; ++j) res.at_bound[static_cast<std::size_t>(j)] = near_bound(res.p[j], c.lo[j], c.hi[j]);
  res.se.setConstant(k, NAN);
  res.ci_low.setConstant(k, NAN);
  res.ci_high.setConstant(k, NAN);
  res.covariance.setConstant(k, k, NAN);
  res.correlation.setConstant(k, k, NAN);
  auto L = linearise(Jw, options.rank_tol);
  if (L.singular) {
    const std::string why = fmt::format(
        "the Jacobian is singular at the solution (condition number {:.3g}): parameter '{}' is not identifiable "
        "from these data",
        L.condition, pr.names[static_cast<std::size_t>(std::max<Index>(L.worst, 0))]);
    if (options.throw_on_failure) throw NumericalError("the fit failed: " + why);
    res.converged = false;
    res.message = why;
  }
  const double dn = static_cast<double>(res.n);
  if (res.dof > 0 && !L.singular) {
    res.sigma = std::sqrt(res.ssr / static_cast<double>(res.dof));
    res.covariance = inverse_normal(L) * (res.sigma * res.sigma);
    res.se = res.covariance.diagonal().cwiseSqrt();
    for (Index i = 0; i < k; ++i)
      for (Index j = 0; j < k; ++j) res.correlation(i, j) = res.covariance(i, j) / (res.se[i] * res.se[j]);
    res.t_critical = stats::student_t_upper_quantile((1.0 - options.confidence) / 2.0, static_cast<double>(res.dof));
    res.ci_low = res.p - res.t_critical * res.se;
    res.ci_high = res.p + res.t_critical * res.se;
  }
  res.rmse = std::sqrt(res.ssr / dn);
  double sum_log_w = 0.0;
  for (Index i = 0; i < c.n; ++i)
    if (c.sqrtw[i] > 0) sum_log_w += 2.0 * std::log(c.sqrtw[i]);
  if (res.ssr > 0) {
    res.log_likelihood = -0.5 * dn * (std::log(2.0 * M_PI) + std::log(res.ssr / dn) + 1.0) + 0.5 * sum_log_w;
    res.aic = -2.0 * res.log_likelihood + 2.0 * static_cast<double>(res.k + 1);
    res.bic = -2.0 * res.log_likelihood + static_cast<double>(res.k + 1) * std::log(dn);
  }
  if (!pr.observations.empty()) {
    Vector y = Eigen::Map<const Vector>(pr.observations.data(), c.n);
    res.fitted = y - r;
    Vector w = c.sqrtw.array().square();
    const double ybar = w.dot(y) / w.sum();
    const double sst = (w.array() * (y.array() - ybar).square()).sum();
    if (sst > 0) {
      res.r2 = 1.0 - res.ssr / sst;
      if (res.dof > 0) res.r2_adjusted = 1.0 - (1.0 - res.r2) * (dn - 1.0) / static_cast<double>(res.dof);
    }
  }
  return res;
}

Result curve_fit(const Model& model, const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& weights, const std::vector<Vector>& starts, const Options& options) {
  if (!model.f) throw InputError("fit: the model has no function");
  if (x.size() != y.size())
    throw InputError(fmt::format("fit: {} x values but {} y values", x.size(), y.size()));
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw InputError(fmt::format("fit: data point {} is not finite", i + 1));
  Problem pr;
  pr.n_residuals = x.size();
  pr.names = model.names;
  pr.lower = model.lower;
  pr.upper = model.upper;
  pr.weights = weights;
  pr.observations = y;
  const std::size_t n = x.size();
  pr.residuals = [&model, &x, &y, n](const Vector& p, Vector& r) {
    r.resize(static_cast<Index>(n));
    for (std::size_t i = 0; i < n; ++i) r[static_cast<Index>(i)] = y[i] - model.f(x[i], p);
  };
  if (model.gradient) {
    pr.jacobian = [&model, &x, n](const Vector& p, Matrix& J) {
      J.resize(static_cast<Index>(n), p.size());
      Vector g(p.size());
      for (std::size_t i = 0; i < n; ++i) {
        g.setZero();
        model.gradient(x[i], p, g);
        J.row(static_cast<Index>(i)) = -g.transpose();
      }
    };
  }
  return least_squares(pr, starts, options);
}

double delta_method_se(const std::function<double(const Vector&)>& fn, const Result& result) {
  const Index k = result.p.size();
  if (result.covariance.rows() != k || !result.covariance.allFinite()) return NAN;
  Vector g(k);
  const double rel = std::cbrt(std::numeric_limits<double>::epsilon());
  for (Index j = 0; j < k; ++j) {
    double scale = std::max(std::abs(result.p[j]), std::isfinite(result.se[j]) ? result.se[j] : 0.0);
    if (!(scale > 0)) scale = 1.0;
    const double h = rel * scale;
    Vector a = result.p, b = result.p;
    a[j] += h;
    b[j] -= h;
    g[j] = (fn(a) - fn(b)) / (2.0 * h);
  }
  const double v = g.dot(result.covariance * g);
  return v >= 0 ? std::sqrt(v) : NAN;
}

double prediction_se(const Model& model, const Result& result, double x) {
  return delta_method_se([&](const Vector& p) { return model.f(x, p); }, result);
}

SimplexResult nelder_mead(const ObjectiveFn& objective, const std::vector<double>& x0, const SimplexOptions& o) {
  const std::size_t d = x0.size();
  if (d == 0) throw InputError("nelder_mead: x0 is empty (no parameter to fit)");
  if (!(o.initial_step > 0.0 && std::isfinite(o.initial_step)))
    throw InputError(fmt::format("SimplexOptions::initial_step {}: must be positive and finite", o.initial_step));
  if (o.max_evaluations < int(d) + 1)
    throw InputError(fmt::format("SimplexOptions::max_evaluations {}: the starting simplex of {} parameter(s) takes {}",
                                 o.max_evaluations, d, d + 1));
  if (!(o.ftol >= 0.0)) throw InputError(fmt::format("SimplexOptions::ftol {}: must be ≥ 0", o.ftol));
  SimplexResult out;
  out.f = std::numeric_limits<double>::infinity();
  auto f = [&](const std::vector<double>& x) {
    double v = objective(x);
    if (!std::isfinite(v)) v = std::numeric_limits<double>::infinity();
    ++out.evaluations;
    if (out.x.empty() || v < out.f) {
      out.f = v;
      out.x = x;
    }
    return v;
  };
  std::vector<std::vector<double>> simplex{x0};
  for (std::size_t i = 0; i < d; ++i) {
    auto x = x0;
    x[i] += o.initial_step;
    simplex.push_back(x);
  }
  std::vector<double> fv;
  for (const auto& x : simplex) fv.push_back(f(x));
  const int budget = o.max_evaluations;
  while (out.evaluations < budget) {
    std::vector<std::size_t> idx(d + 1);
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](auto a, auto b) { return fv[a] < fv[b]; });
    const std::size_t hi = idx[d], lo = idx[0], second = idx[d - 1];
    if (o.ftol > 0 && fv[hi] - fv[lo] <= o.ftol) {
      out.converged = true;
      break;
    }
    std::vector<double> c(d, 0.0);  // centroid of all but the worst
    for (std::size_t k = 0; k < d; ++k)
      if (idx[k] != hi)
        for (std::size_t j = 0; j < d; ++j) c[j] += simplex[idx[k]][j] / double(d);
    if (d == 1) c = simplex[lo];
    auto along = [&](double t) {
      std::vector<double> x(d);
      for (std::size_t j = 0; j < d; ++j) x[j] = c[j] + t * (simplex[hi][j] - c[j]);
      return x;
    };
    const auto xr = along(-1.0);
    const double fr = f(xr);
    if (fr < fv[lo]) {
      if (out.evaluations >= budget) break;
      const auto xe = along(-2.0);
      const double fe = f(xe);
      if (fe < fr) {
        simplex[hi] = xe;
        fv[hi] = fe;
      } else {
        simplex[hi] = xr;
        fv[hi] = fr;
      }
    } else if (fr < fv[second]) {
      simplex[hi] = xr;
      fv[hi] = fr;
    } else {
      if (out.evaluations >= budget) break;
      const auto xc = along(fr < fv[hi] ? -0.5 : 0.5);
      const double fc = f(xc);
      if (fc < std::min(fr, fv[hi])) {
        simplex[hi] = xc;
        fv[hi] = fc;
      } else {
        for (std::size_t k = 1; k <= d && out.evaluations < budget; ++k) {
          const std::size_t i = idx[k];
          for (std::size_t j = 0; j < d; ++j) simplex[i][j] = simplex[lo][j] + 0.5 * (simplex[i][j] - simplex[lo][j]);
          fv[i] = f(simplex[i]);
        }
      }
    }
  }
  return out;
}

}  // namespace mix::fit
