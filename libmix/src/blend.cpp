#include "mix/blend.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mix/error.hpp"

namespace mix::blend {
namespace {

std::optional<std::size_t> find_sieve(const gradation::Gradation& g, double d) {
  for (std::size_t i = 0; i < g.size_mm.size(); ++i)
    if (gradation::same_sieve(g.size_mm[i], d)) return i;
  return std::nullopt;
}

}  // namespace

QpSolution solve_box_sum_qp(const BoxSumQp& qp) {
  using Eigen::Index;
  const Index n = qp.lower.size();
  if (qp.hessian.rows() != n || qp.hessian.cols() != n || qp.linear.size() != n || qp.upper.size() != n ||
      static_cast<Index>(qp.in_sum.size()) != n)
    throw NumericalError("box-sum QP: inconsistent dimensions");
  double lo_sum = 0.0, hi_sum = 0.0, span = 0.0;
  for (Index j = 0; j < n; ++j) {
    if (!(qp.lower(j) <= qp.upper(j)))
      throw InputError(fmt::format("bounds of variable {} are empty ({} > {})", j + 1, qp.lower(j), qp.upper(j)));
    if (qp.in_sum[j]) {
      lo_sum += qp.lower(j);
      hi_sum += qp.upper(j);
      span += qp.upper(j) - qp.lower(j);
    }
  }
  const double sum_tol = 1e-9 * std::max(1.0, std::abs(qp.total));
  if (lo_sum > qp.total + sum_tol || hi_sum < qp.total - sum_tol)
    throw InputError(fmt::format("the bounds allow sums from {} to {}, so the proportions cannot sum to {}", lo_sum,
                                 hi_sum, qp.total));

  // Feasible start: every summed variable the same fraction of the way up its range,
  // the others at mid-range; all free (the working set starts empty).
  Eigen::VectorXd x(n);
  const double frac = span > 0.0 ? (qp.total - lo_sum) / span : 0.0;
  for (Index j = 0; j < n; ++j)
    x(j) = qp.in_sum[j] ? qp.lower(j) + frac * (qp.upper(j) - qp.lower(j)) : 0.5 * (qp.lower(j) + qp.upper(j));
  // state: 0 free, -1 at lower bound, +1 at upper bound, 2 fixed (lower == upper).
  std::vector<int> state(static_cast<std::size_t>(n), 0);
  for (Index j = 0; j < n; ++j)
    if (qp.lower(j) == qp.upper(j)) state[static_cast<std::size_t>(j)] = 2;

  Eigen::MatrixXd h = qp.hessian;
  const double ridge = 1e-12 * std::max(1.0, h.diagonal().cwiseAbs().maxCoeff());
  h.diagonal().array() += ridge;

  QpSolution sol;
  // After a full step the point minimises the QP on the working set; on an ill-conditioned
  // Hessian the next step is rounding noise that need not fall below the tolerance (the
  // M 323 12.5 mm band jittered at 1e-9 for 600 steps), so it is taken as stationary.
  bool full_step = false;
  const int max_iter = 200 + 50 * static_cast<int>(n);
  for (int iter = 1; iter <= max_iter; ++iter) {
    sol.iterations = iter;
    const Eigen::VectorXd g = h * x + qp.linear;
    std::vector<Index> free;
    bool sum_row = false;
    for (Index j = 0; j < n; ++j)
      if (state[static_cast<std::size_t>(j)] == 0) {
        free.push_back(j);
        sum_row = sum_row || qp.in_sum[j];
      }
    const Index nf = static_cast<Index>(free.size());
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    double nu = 0.0;
    if (nf > 0) {
      // Equality-constrained step: H_FF d_F + e_F nu = -g_F, e_F' d_F = 0.
      const Index nk = nf + (sum_row ? 1 : 0);
      Eigen::MatrixXd k = Eigen::MatrixXd::Zero(nk, nk);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nk);
      for (Index a = 0; a < nf; ++a) {
        for (Index b = 0; b < nf; ++b) k(a, b) = h(free[a], free[b]);
        rhs(a) = -g(free[a]);
        if (sum_row && qp.in_sum[free[a]]) k(a, nf) = k(nf, a) = 1.0;
      }
      const Eigen::VectorXd s = k.fullPivLu().solve(rhs);
      if (!s.allFinite()) throw NumericalError("box-sum QP: the step equations are singular");
      for (Index a = 0; a < nf; ++a) d(free[a]) = s(a);
      if (sum_row) nu = s(nf);
    }
    const double xscale = 1.0 + x.cwiseAbs().maxCoeff();
    if (full_step || d.cwiseAbs().maxCoeff() <= 1e-11 * xscale) {
      full_step = false;
      // Stationary on the working set: check the signs of the bound multipliers.
      const double gscale = 1.0 + g.cwiseAbs().maxCoeff();
      Index worst = -1;
      double worst_violation = 1e-9 * gscale;
      for (Index j = 0; j < n; ++j) {
        const int st = state[static_cast<std::size_t>(j)];
        if (st != -1 && st != 1) continue;
        const double lambda = g(j) + (qp.in_sum[j] ? nu : 0.0);
        const double violation = st == -1 ? -lambda : lambda;
        if (violation > worst_violation) {
          worst_violation = violation;
          worst = j;
        }
      }
      if (worst < 0) {
        sol.x = x;
        sol.sum_multiplier = nu;
        return sol;
      }
      state[static_cast<std::size_t>(worst)] = 0;
      continue;
    }
    // Longest feasible step along d, up to 1.
    double alpha = 1.0;
    Index block = -1;
    int block_state = 0;
    for (Index j : free) {
      if (d(j) < -1e-14 * xscale) {
        const double a = (qp.lower(j) - x(j)) / d(j);
        if (a < alpha) alpha = std::max(0.0, a), block = j, block_state = -1;
      } else if (d(j) > 1e-14 * xscale) {
        const double a = (qp.upper(j) - x(j)) / d(j);
        if (a < alpha) alpha = std::max(0.0, a), block = j, block_state = 1;
      }
    }
    x += alpha * d;
    full_step = block < 0;
    if (block >= 0) {
      x(block) = block_state < 0 ? qp.lower(block) : qp.upper(block);
      state[static_cast<std::size_t>(block)] = block_state;
    }
  }
  throw NumericalError(fmt::format("box-sum QP: the active-set iteration did not finish in {} steps", max_iter));
}

std::vector<Target> point_targets(const gradation::Gradation& g, const std::vector<double>& weights) {
  if (!weights.empty() && weights.size() != g.size_mm.size())
    throw InputError(fmt::format("{} weights for the {} sieves of target '{}'", weights.size(), g.size_mm.size(),
                                 g.name));
  std::vector<Target> out;
  for (std::size_t i = 0; i < g.size_mm.size(); ++i) {
    Target t;
    t.size_mm = g.size_mm[i];
    t.low_pct = t.high_pct = g.percent_passing[i];
    t.weight = weights.empty() ? 1.0 : weights[i];
    if (!(t.weight >= 0.0) || !std::isfinite(t.weight))
      throw InputError(fmt::format("weight {} of the {} mm sieve is not a non-negative number", t.weight, t.size_mm));
    out.push_back(t);
  }
  return out;
}

std::vector<Target> band_targets(double nmas_mm) {
  std::vector<Target> out;
  for (const auto& p : gradation::control_points(nmas_mm)) {
    Target t;
    t.size_mm = p.size_mm;
    t.low_pct = p.min_pct.value_or(0.0);
    t.high_pct = p.max_pct.value_or(100.0);
    t.two_sided = p.min_pct && p.max_pct && *p.min_pct < *p.max_pct;
    out.push_back(t);
  }
  return out;
}

double weighted_sse(const gradation::Gradation& combined, const std::vector<Target>& targets,
                    std::vector<double>* unused) {
  double sse = 0.0;
  for (const auto& t : targets) {
    auto i = find_sieve(combined, t.size_mm);
    if (!i) {
      if (unused) unused->push_back(t.size_mm);
      continue;
    }
    const double c = combined.percent_passing[*i];
    const double dev = c - std::clamp(c, t.low_pct, t.high_pct);
    sse += t.weight * dev * dev;
  }
  return sse;
}

namespace {

void check_stockpiles(const std::vector<gradation::Gradation>& stockpiles) {
  if (stockpiles.empty()) throw InputError("a blend needs at least one stockpile");
}

}  // namespace

Result evaluate(const std::vector<gradation::Gradation>& stockpiles, const std::vector<Target>& targets,
                const std::vector<double>& proportions_pct) {
  check_stockpiles(stockpiles);
  Result r;
  r.proportions_pct = proportions_pct;
  r.combined = gradation::combine(stockpiles, proportions_pct, "blend");
  r.weighted_sse = weighted_sse(r.combined, targets, &r.unused_sieves_mm);
  return r;
}

Result optimise(const std::vector<gradation::Gradation>& stockpiles, const std::vector<Target>& targets,
                const std::vector<Bounds>& bounds) {
  check_stockpiles(stockpiles);
  const std::size_t n = stockpiles.size();
  if (!bounds.empty() && bounds.size() != n)
    throw InputError(fmt::format("{} bounds given for {} stockpiles", bounds.size(), n));
  // Target sieves every stockpile lists.
  std::vector<Target> used;
  std::vector<std::vector<double>> rows;
  std::vector<double> unused;
  for (const auto& t : targets) {
    if (!(t.low_pct <= t.high_pct)) throw InputError(fmt::format("target band at {} mm is empty", t.size_mm));
    std::vector<double> row;
    for (const auto& s : stockpiles) {
      auto i = find_sieve(s, t.size_mm);
      if (!i) break;
      row.push_back(s.percent_passing[*i]);
    }
    if (row.size() != n) {
      unused.push_back(t.size_mm);
      continue;
    }
    used.push_back(t);
    rows.push_back(std::move(row));
  }
  if (used.empty()) throw InputError("no target sieve is listed by every stockpile");
  const Eigen::Index m = static_cast<Eigen::Index>(used.size()), np = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd a(m, np);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < np; ++j) a(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] / 100.0;

  // Variables x = [p; t]: p the proportions (%), t one free target value per band
  // sieve. Residual r_i = a_i p - target_i (point) or a_i p - t_i (band, low <= t_i <= high),
  // so minimising sum w r^2 over (p, t) gives the squared distance to the band.
  std::vector<Eigen::Index> band_var(static_cast<std::size_t>(m), -1);
  Eigen::Index nt = 0;
  for (Eigen::Index i = 0; i < m; ++i)
    if (used[static_cast<std::size_t>(i)].low_pct < used[static_cast<std::size_t>(i)].high_pct)
      band_var[static_cast<std::size_t>(i)] = np + nt++;
  const Eigen::Index nx = np + nt;
  BoxSumQp qp;
  qp.hessian = Eigen::MatrixXd::Zero(nx, nx);
  qp.linear = Eigen::VectorXd::Zero(nx);
  qp.lower = Eigen::VectorXd::Zero(nx);
  qp.upper = Eigen::VectorXd::Constant(nx, 100.0);
  qp.in_sum.assign(static_cast<std::size_t>(nx), false);
  for (Eigen::Index j = 0; j < np; ++j) {
    qp.in_sum[static_cast<std::size_t>(j)] = true;
    if (!bounds.empty()) {
      const auto& b = bounds[static_cast<std::size_t>(j)];
      if (!(b.lower_pct >= 0.0 && b.upper_pct <= 100.0 && b.lower_pct <= b.upper_pct))
        throw InputError(fmt::format("bounds {}-{} % of stockpile '{}' are not within 0-100 % in order", b.lower_pct,
                                     b.upper_pct, stockpiles[static_cast<std::size_t>(j)].name));
      qp.lower(j) = b.lower_pct;
      qp.upper(j) = b.upper_pct;
    }
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    const Target& t = used[static_cast<std::size_t>(i)];
    Eigen::VectorXd row = Eigen::VectorXd::Zero(nx);
    row.head(np) = a.row(i).transpose();
    double b = 0.0;
    const Eigen::Index tv = band_var[static_cast<std::size_t>(i)];
    if (tv >= 0) {
      row(tv) = -1.0;
      qp.lower(tv) = t.low_pct;
      qp.upper(tv) = t.high_pct;
    } else {
      b = t.low_pct;
    }
    qp.hessian += t.weight * row * row.transpose();
    qp.linear -= t.weight * b * row;
    if (tv >= 0 && t.two_sided) {
      // Weak pull of a two-sided band towards its midpoint makes the optimum unique
      // inside the band without changing which blends satisfy it.
      const double mid = 0.5 * (t.low_pct + t.high_pct), w = band_midpoint_weight * t.weight;
      const Eigen::VectorXd ap = a.row(i).transpose();
      qp.hessian.topLeftCorner(np, np) += w * ap * ap.transpose();
      qp.linear.head(np) -= w * mid * ap;
    }
  }
  const QpSolution s = solve_box_sum_qp(qp);
  Result r;
  r.iterations = s.iterations;
  r.proportions_pct.resize(n);
  double total = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    const auto jj = static_cast<Eigen::Index>(j);
    r.proportions_pct[j] = std::clamp(s.x(jj), qp.lower(jj), qp.upper(jj));
    total += r.proportions_pct[j];
  }
  // Remove the last rounding so the proportions sum to 100 exactly.
  for (auto& p : r.proportions_pct) p *= 100.0 / total;
  r.combined = gradation::combine(stockpiles, r.proportions_pct, "optimised");
  r.weighted_sse = weighted_sse(r.combined, targets);
  r.unused_sieves_mm = unused;
  return r;
}

}  // namespace mix::blend
