// Studentized range distribution and thin wrappers over Boost.Math distributions.
//
// References
//   Tukey, J. W. (1953). The problem of multiple comparisons.
//   Lund, R. E. & Lund, J. R. (1983). Algorithm AS 190: probabilities and upper
//     quantiles for the studentized range. Applied Statistics 32, 204-210.
//   Copenhaver, M. D. & Holland, B. (1988). Computation of the distribution of
//     the maximum studentized range statistic with application to multiple
//     significance testing of simple effects. J. Statist. Comput. Simul. 30, 1-15.
//   Trefethen, L. N. & Weideman, J. A. C. (2014). The exponentially convergent
//     trapezoidal rule. SIAM Review 56, 385-458.
// The integrals are those of AS 190 and Copenhaver & Holland; the variables,
// the tabulation of the logit and the quadrature layout below are our own.
//
// Derivation notes
// * Range of k standard normals, conditioning on the largest value z:
//     W(x) = P(R <= x) = k int phi(z) D(z)^(k-1) dz,  D(z) = Phi(z) - Phi(z-x),
//   and since k int phi Phi^(k-1) = 1,
//     U(x) = 1 - W(x) = k int phi(z) Phi(z)^(k-1) [1 - (1 - r)^(k-1)] dz,
//   r = Phi(z-x)/Phi(z); 1 - (1-r)^(k-1) = -expm1((k-1) log1p(-r)) keeps the
//   relative accuracy of tiny tails. D is symmetric about x/2 and log-concave,
//   so the W integrand is unimodal with its mode in [0, x/2].
// * W(x)/x^(k-1) = k int phi(z) [int_0^1 phi(z - x t) dt]^(k-1) dz is entire in
//   x and positive, so G(x) = log(W/U) - (k-1) log x is analytic on [0, inf):
//   it is what we interpolate. W = 1/(1+e^-L), U = 1/(1+e^L), L = G + (k-1) log x,
//   both with relative accuracy.
// * For x >= 24 (U < 1e-60), U(x) = k(k-1) Phi(-x/sqrt 2) to double precision:
//   the union bound over ordered pairs is exact up to events with three extreme
//   values (relative size ~ k exp(-x^2/12) < 1e-18) and the other k-2 values
//   falling outside (relative ~ k Phi(-x/2) < 1e-30).
// * Studentizing: s = sqrt(chi2_nu / nu) has density
//   f(s) = 2 (nu/2)^(nu/2) / Gamma(nu/2) s^(nu-1) exp(-nu s^2/2); in u = log s,
//   log h(u) = c_nu - nu (e^(2u) - 1 - 2u)/2 with c_nu = log 2 + a log a - lgamma(a) - a,
//   a = nu/2 (mode u = 0, curvature -2 nu). h is log-concave, and so is
//   U(q e^u) in u (the range density is log-concave, hence its survival
//   function is, and a concave decreasing function of the convex e^u is
//   concave): the upper-tail integrand is log-concave, which makes the
//   mode search and the march-out reliable.
#include "mix/stats/distributions.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>

#include "mix/error.hpp"
#include "stats/studentized_range.hpp"
#include "detail/parallel.hpp"

namespace mix::stats {

namespace {

constexpr double kLogSqrt2Pi = 0.918938533204672741780329736406;
constexpr double kSqrtHalf = 0.707106781186547524400844362105;
constexpr double kInf = std::numeric_limits<double>::infinity();

double log_phi(double z) { return -0.5 * z * z - kLogSqrt2Pi; }

// log Phi(y), accurate in both tails.
double log_Phi(double y) {
  if (y > 0) return std::log1p(-0.5 * std::erfc(y * kSqrtHalf));
  if (y > -37) return std::log(0.5 * std::erfc(-y * kSqrtHalf));
  // Laplace's asymptotic series Phi(y) = phi(y)/|y| sum (-1)^j (2j-1)!! y^-2j; at
  // |y| >= 37 nine terms leave < 1e-19.
  const double t = 1.0 / (y * y);
  double term = 1.0, sum = 1.0;
  for (int j = 1; j <= 9; ++j) {
    term *= -(2.0 * j - 1.0) * t;
    sum += term;
  }
  return log_phi(y) - std::log(-y) + std::log(sum);
}

// log D(z) = log(Phi(z) - Phi(z - x)), x > 0.
double log_D(double z, double x) {
  const double zp = std::min(z, x - z);  // D(z) = D(x - z)
  if (zp <= 0) {
    const double a = log_Phi(zp);
    const double b = log_Phi(zp - x);
    return a + std::log(-std::expm1(b - a));
  }
  // zp in (0, x/2]: D = [Phi(zp) - 1/2] + [1/2 - Phi(zp - x)], two positive terms.
  return std::log(0.5 * (std::erf(zp * kSqrtHalf) + std::erf((x - zp) * kSqrtHalf)));
}

// log of the integral over z of exp(psi(z)) for a unimodal, bell-shaped psi whose
// mode lies in [lo, hi]. Trapezoidal rule with step sigma/5 around the mode, out to
// where psi has fallen by 40 (e^-40 = 4e-18 of the peak): for these entire integrands
// the error is below exp(-pi^2 * 0.78 * 5) ~ 2e-17 even for the Gumbel-like shape of
// the maximum of 200 normals.
template <class Psi>
double log_trapezoid(const Psi& psi, double lo, double hi) {
  const auto found = boost::math::tools::brent_find_minima(
      [&](double z) { return -psi(z); }, lo, hi, 24);
  const double zm = found.first;
  const double pm = -found.second;
  if (!std::isfinite(pm)) return -kInf;
  const double d = 1e-2;
  const double curv = (psi(zm + d) - 2 * pm + psi(zm - d)) / (d * d);
  double sigma = curv < 0 ? 1 / std::sqrt(-curv) : 1.0;
  sigma = std::min(sigma, 1.5);
  const double h = sigma / 5;
  double sum = 1.0;  // the node at the mode
  for (int dir = -1; dir <= 1; dir += 2) {
    for (int i = 1; i < 100000; ++i) {
      const double e = psi(zm + dir * i * h) - pm;
      if (e < -40) break;
      sum += std::exp(e);
    }
  }
  return pm + std::log(sum * h);
}

// log W_k(x) and log U_k(x) computed directly (used to build the tables).
double direct_log_W(double x, double k) {
  const double lk = std::log(k);
  auto psi = [&](double z) { return lk + log_phi(z) + (k - 1) * log_D(z, x); };
  return log_trapezoid(psi, -1.0, 0.5 * x + 1.0);
}

double direct_log_U(double x, double k) {
  const double lk = std::log(k);
  auto psi = [&](double z) {
    const double a = log_Phi(z);
    const double b = log_Phi(z - x);
    const double r = std::exp(b - a);
    const double l = r < 0.5 ? std::log1p(-r) : log_D(z, x) - a;  // log(D/Phi)
    return lk + log_phi(z) + (k - 1) * a + std::log(-std::expm1((k - 1) * l));
  };
  return log_trapezoid(psi, -2.0, x + 6.0);
}

// Stirling remainder lgamma(a) - [(a - 1/2) log a - a + log(2 pi)/2], a >= 20.
double stirling_remainder(double a) {
  const double r = 1 / a, r2 = r * r;
  return r * (1.0 / 12 - r2 * (1.0 / 360 - r2 * (1.0 / 1260 - r2 * (1.0 / 1680 - r2 / 1188))));
}

// e^y - 1 - y without cancellation.
double expm1_minus_x(double y) {
  if (std::fabs(y) > 0.05) return std::expm1(y) - y;
  // Taylor series to y^10: relative truncation error < 1e-16 for |y| <= 0.05.
  double term = y * y / 2, sum = term;
  for (int j = 3; j <= 10; ++j) {
    term *= y / j;
    sum += term;
  }
  return sum;
}

// N-point Gauss-Legendre nodes and weights on [-1, 1], from Boost's tables.
template <unsigned N>
struct gauss_legendre_rule {
  std::array<double, N> x{}, w{};
  gauss_legendre_rule() {
    using G = boost::math::quadrature::gauss<double, N>;
    const auto& a = G::abscissa();  // non-negative nodes, a[0] = 0 when N is odd
    const auto& ww = G::weights();
    const std::size_t h = N / 2;
    for (std::size_t i = 0; i < a.size(); ++i) {
      x[h + i] = a[i];
      w[h + i] = ww[i];
      x[N - 1 - h - i] = -a[i];
      w[N - 1 - h - i] = ww[i];
    }
    if (N % 2 == 0) {  // even N: a[0] is the smallest positive node
      for (std::size_t i = 0; i < a.size(); ++i) {
        x[h + i] = a[i];
        w[h + i] = ww[i];
        x[h - 1 - i] = -a[i];
        w[h - 1 - i] = ww[i];
      }
    }
  }
};
constexpr unsigned kOuterNodes = 20;
const gauss_legendre_rule<kOuterNodes>& outer_rule() {
  static const gauss_legendre_rule<kOuterNodes> rule;
  return rule;
}

}  // namespace

namespace detail {

// Piecewise Chebyshev interpolant of G(x) = log(W_k/U_k) - (k-1) log x on [0, x_max].
struct range_table {
  static constexpr double x_max = 24.0;
  static constexpr int pieces = 24;
  static constexpr int degree = 24;  // nodes per piece
  static constexpr double width = x_max / pieces;

  double k = 2;
  double log_kk1 = 0;            // log(k (k - 1))
  double x_median = 1;           // W(x_median) = 1/2
  std::vector<double> c0, c1, c2;  // G, dG/dx, d2G/dx2 coefficients, piece-major

  explicit range_table(double kk) : k(kk), log_kk1(std::log(kk * (kk - 1))) {
    const int n = degree;
    c0.assign(pieces * n, 0.0);
    c1.assign(pieces * n, 0.0);
    c2.assign(pieces * n, 0.0);
    // Each piece on its own (about 6 ms of CPU for all at k = 40), on two threads; the
    // coefficients do not depend on that.
    auto piece = [&](int p) {
      std::vector<double> g(n);
      const double a = p * width;
      for (int j = 0; j < n; ++j) {
        const double t = std::cos(M_PI * (j + 0.5) / n);
        const double x = a + 0.5 * width * (t + 1);
        double lw = direct_log_W(x, k), lu;
        if (lw < -0.6931471805599453) {
          lu = std::log1p(-std::exp(lw));
        } else {
          lu = direct_log_U(x, k);
          lw = std::log1p(-std::exp(lu));
        }
        g[j] = lw - lu - (k - 1) * std::log(x);
      }
      double* c = &c0[p * n];
      for (int m = 0; m < n; ++m) {
        double s = 0;
        for (int j = 0; j < n; ++j) s += g[j] * std::cos(M_PI * m * (j + 0.5) / n);
        c[m] = 2.0 * s / n;
      }
      derivative(c, &c1[p * n], n);
      derivative(&c1[p * n], &c2[p * n], n);
      c[0] *= 0.5;  // store c0 halved so that evaluation is a plain sum
    };
    mix::detail::parallel_tasks(pieces, [&](std::size_t p) { piece(static_cast<int>(p)); });
    // Median of the range (L = 0), by bisection: a starting point for the mode search.
    double lo = 0, hi = x_max;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      double L, A, B;
      eval(mid, L, A, B, false);
      (L < 0 ? lo : hi) = mid;
    }
    x_median = 0.5 * (lo + hi);
  }

  // d/dx of sum' c_m T_m(t), t = 2(x-a)/width - 1, in the same (sum') convention
  // but with its c_0 left unhalved for the next differentiation; halved at eval.
  static void derivative(const double* c, double* d, int n) {
    std::vector<double> b(n + 2, 0.0);
    for (int m = n - 1; m >= 1; --m) b[m - 1] = b[m + 1] + 2.0 * m * c[m];
    const double scale = 2.0 / width;
    for (int m = 0; m < n; ++m) d[m] = b[m] * scale;
  }

  static double clenshaw(const double* c, int n, double t, bool halve0) {
    double b1 = 0, b2 = 0;
    for (int m = n - 1; m >= 1; --m) {
      const double b0 = c[m] + 2 * t * b1 - b2;
      b2 = b1;
      b1 = b0;
    }
    return (halve0 ? 0.5 * c[0] : c[0]) + t * b1 - b2;
  }

  // L(x_i) for a batch of n <= 32 points: the Clenshaw recurrences of the points
  // run interleaved (independent chains instead of one latency-bound chain).
  void eval_batch(const double* x, const double* lx, double* L, int n) const {
    int piece[32];
    double t[32], b1[32], b2[32];
    int m_fast = 0;
    for (int i = 0; i < n; ++i) {
      if (x[i] > 0 && x[i] < x_max) {
        int p = static_cast<int>(x[i] / width);
        if (p >= pieces) p = pieces - 1;
        piece[i] = p * degree;
        t[i] = 2 * (x[i] - p * width) / width - 1;
        ++m_fast;
      } else {
        piece[i] = -1;
        t[i] = 0;
      }
      b1[i] = b2[i] = 0;
    }
    if (m_fast > 0) {
      for (int m = degree - 1; m >= 1; --m) {
        for (int i = 0; i < n; ++i) {
          const double c = piece[i] >= 0 ? c0[piece[i] + m] : 0.0;
          const double b0 = c + 2 * t[i] * b1[i] - b2[i];
          b2[i] = b1[i];
          b1[i] = b0;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      if (piece[i] >= 0) {
        L[i] = c0[piece[i]] + t[i] * b1[i] - b2[i] + (k - 1) * lx[i];
      } else {
        double A, B;
        eval(x[i], lx[i], L[i], A, B, false);
      }
    }
  }

  // L = log(W/U), A = x dL/dx, B = x^2 d2L/dx2.
  void eval(double x, double& L, double& A, double& B, bool derivs) const {
    eval(x, std::log(x), L, A, B, derivs);
  }
  // Same with lx = log x supplied by the caller.
  void eval(double x, double lx, double& L, double& A, double& B, bool derivs) const {
    if (!(x > 0)) {
      L = -kInf;
      A = k - 1;
      B = -(k - 1);
      return;
    }
    if (x >= x_max) {
      // U = k(k-1) Phi(-y), y = x/sqrt 2 >= 16.9, with Phi(-y) = phi(y)/y * S,
      // S = sum_j (-1)^j (2j-1)!! y^-2j (12 terms: < 1e-18 at y = 16.9). The
      // hazard lambda = phi(y)/Phi(-y) = y/S, and lambda - y = y (1-S)/S is
      // formed from the series without cancellation.
      const double y = x * kSqrtHalf;
      const double t2 = 1 / (y * y);
      double term = 1, one_minus_s = 0;
      for (int j = 1; j <= 12; ++j) {
        term *= -(2.0 * j - 1) * t2;
        one_minus_s -= term;
      }
      const double S = 1 - one_minus_s;
      const double lu = log_kk1 + log_phi(y) - std::log(y) + std::log(S);
      L = std::log1p(-std::exp(lu)) - lu;
      if (derivs) {
        const double lam = y / S;
        A = y * lam;
        B = y * y * lam * (y * one_minus_s / S);
      }
      return;
    }
    int p = static_cast<int>(x / width);
    if (p >= pieces) p = pieces - 1;
    const double t = 2 * (x - p * width) / width - 1;
    const int n = degree;
    if (!derivs) {
      L = clenshaw(&c0[p * n], n, t, false) + (k - 1) * lx;
      return;
    }
    // The three recurrences interleaved (independent dependency chains).
    const double *g0 = &c0[p * n], *g1 = &c1[p * n], *g2 = &c2[p * n];
    double a1 = 0, a2 = 0, d1 = 0, d2 = 0, e1 = 0, e2 = 0;
    for (int m = n - 1; m >= 1; --m) {
      const double a0 = g0[m] + 2 * t * a1 - a2;
      const double d0 = g1[m] + 2 * t * d1 - d2;
      const double e0 = g2[m] + 2 * t * e1 - e2;
      a2 = a1, a1 = a0, d2 = d1, d1 = d0, e2 = e1, e1 = e0;
    }
    L = g0[0] + t * a1 - a2 + (k - 1) * lx;
    A = x * (0.5 * g1[0] + t * d1 - d2) + (k - 1);
    B = x * x * (0.5 * g2[0] + t * e1 - e2) - (k - 1);
  }
};

}  // namespace detail

namespace {

std::shared_ptr<const detail::range_table> table_for(double k) {
  // Memoisation of a pure function of k: the cache is not observable state.
  static std::mutex mutex;
  static std::map<double, std::shared_ptr<const detail::range_table>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(k);
  if (it != cache.end()) return it->second;
  auto table = std::make_shared<const detail::range_table>(k);
  if (cache.size() < 1024) cache.emplace(k, table);
  return table;
}

// softplus(L) = log(1 + e^L)
double softplus(double L) {
  if (L > 0) return L + std::log1p(std::exp(-L));
  return std::log1p(std::exp(L));
}

enum class Part { upper, lower, density };

// psi(u) = log h(u) + log F(q e^u) for F = U, W, or x W'(x) (density).
struct outer_integrand {
  const detail::range_table& table;
  double nu, log_h0, log_q;
  Part part;

  double value(double u) const {
    double L = 0, A = 1, B = 0;
    table.eval(std::exp(log_q + u), log_q + u, L, A, B, part == Part::density);
    const double lh = log_h0 - 0.5 * nu * expm1_minus_x(2 * u);
    switch (part) {
      case Part::upper: return lh - softplus(L);
      case Part::lower: return lh - softplus(-L);
      case Part::density: return lh - softplus(L) - softplus(-L) + std::log(A);
    }
    return -kInf;
  }

  // out[i] = exp(psi(u[i]) - ref) for n <= 32 points (the hot path).
  void scaled_batch(const double* u, double ref, double* out, int n) const {
    if (part == Part::density) {
      for (int i = 0; i < n; ++i) out[i] = std::exp(value(u[i]) - ref);
      return;
    }
    double lx[32], x[32], L[32];
    for (int i = 0; i < n; ++i) {
      lx[i] = log_q + u[i];
      x[i] = std::exp(lx[i]);
    }
    table.eval_batch(x, lx, L, n);
    for (int i = 0; i < n; ++i) {
      const double a = log_h0 - ref - 0.5 * nu * expm1_minus_x(2 * u[i]);
      const double l = part == Part::lower ? -L[i] : L[i];
      // U = 1/(1+e^L) = e^-L/(1+e^-L) (and W likewise with -L): the form with the
      // decaying exponential keeps exp(a + log F) from overflowing.
      out[i] = l > 0 ? std::exp(a - l) / (1 + std::exp(-l)) : std::exp(a) / (1 + std::exp(l));
    }
  }

  // Value and first two u-derivatives.
  void derivs(double u, double& p, double& d1, double& d2) const {
    double L = 0, A = 1, B = 0;
    table.eval(std::exp(log_q + u), log_q + u, L, A, B, true);
    const double e2u = std::exp(2 * u);
    const double lh = log_h0 - 0.5 * nu * expm1_minus_x(2 * u);
    const double W = 1 / (1 + std::exp(-L)), U = 1 / (1 + std::exp(L));
    d1 = -nu * std::expm1(2 * u);
    d2 = -2 * nu * e2u;
    switch (part) {
      case Part::upper:
        p = lh - softplus(L);
        d1 += -W * A;
        d2 += -W * U * A * A - W * (A + B);
        break;
      case Part::lower:
        p = lh - softplus(-L);
        d1 += U * A;
        d2 += -W * U * A * A + U * (A + B);
        break;
      case Part::density: {
        // log(W U A): derivative (U - W) A + (A + B)/A; second derivative by
        // a central difference of the first (pdf is not on a hot path).
        p = lh - softplus(L) - softplus(-L) + std::log(A);
        auto first = [&](double v) {
          double l, a, b;
          table.eval(std::exp(log_q + v), log_q + v, l, a, b, true);
          const double w = 1 / (1 + std::exp(-l)), uu = 1 / (1 + std::exp(l));
          return (uu - w) * a + (a + b) / a;
        };
        d1 += first(u);
        const double du = 1e-5;
        d2 += (first(u + du) - first(u - du)) / (2 * du);
        break;
      }
    }
  }
};

// log of the integral of exp(psi(u)) du over the real line (see header comment).
double log_outer_integral(const outer_integrand& f) {
  const double scale = 1 / std::sqrt(2 * f.nu);
  double p = 0, d1 = 0, d2 = 0;
  // 1. Mode: Newton on psi'(u) = 0 from the mode of h (u = 0), kept inside the
  //    bracket [lo, hi] known so far, with expanding steps while unbracketed.
  //    The mode is only the centre of the panel layout: 1% of a Laplace scale
  //    is precise enough.
  // Start at u = 0, except for the upper tail at large q, whose mode lies where
  // h's left tail meets the fall of U, near q e^u ~ max(median range, sqrt(2 df)).
  double u = 0;
  if (f.part == Part::upper) u = std::min(0.0, std::log(std::max(f.table.x_median, std::sqrt(2 * f.nu))) - f.log_q);
  double lo = -kInf, hi = kInf, step = scale, dx_old = kInf;
  double best_u = 0, best_p = -kInf, best_d2 = 0;
  for (int it = 0; it < 200; ++it) {
    f.derivs(u, p, d1, d2);
    if (!std::isfinite(p) && it == 0) return -kInf;
    if (p > best_p) best_u = u, best_p = p, best_d2 = d2;
    if (d1 > 0) lo = std::max(lo, u); else hi = std::min(hi, u);
    if (d2 < 0 && std::fabs(d1) / std::sqrt(-d2) < 1e-2) break;
    if (hi - lo < 1e-14 * (1 + std::fabs(u))) break;
    double next = d2 < 0 ? u - d1 / d2 : kInf;
    // Newton unless it leaves the bracket or does not at least halve the step
    // before last (rtsafe, Numerical Recipes 9.4); bisect or expand otherwise.
    if (!(next > lo && next < hi) || std::fabs(next - u) > 0.5 * dx_old) {
      if (std::isfinite(lo) && std::isfinite(hi)) {
        next = 0.5 * (lo + hi);
      } else {
        next = u + (d1 > 0 ? step : -step);
        step *= 2;
      }
    }
    dx_old = std::isfinite(lo) && std::isfinite(hi) ? std::fabs(next - u) : kInf;
    u = next;
  }
  if (!(p >= best_p)) u = best_u, p = best_p, d2 = best_d2;  // the highest point seen
  if (!std::isfinite(p)) return -kInf;
  const double u_mode = u, p_mode = p;
  const double sigma_mode = d2 < 0 ? 1 / std::sqrt(-d2) : scale;

  // 3. Panels on each side of the mode, ending where psi has dropped by 10 and
  //    by 40 below its peak (found by Newton on psi, which for a concave psi
  //    converges monotonically from beyond the target). A panel wider than
  //    5 local Laplace scales (sigma = 1/sqrt(-psi'')) at either end is cut into
  //    equal parts. 20-point Gauss-Legendre integrates a Gaussian over
  //    [0, 5 sigma] and an exponential over a drop of 40 to ~1e-16.
  const auto& rule = outer_rule();
  const double drops[2] = {10.0, 40.0};
  double sum = 0;
  for (int dir = -1; dir <= 1; dir += 2) {
    double t_prev = 0, sig_prev = sigma_mode, slope_prev = 0;
    for (int j = 0; j < 2; ++j) {
      const double target = p_mode - drops[j];
      // Initial guess: Laplace for the first panel, linear extrapolation for the
      // second (for concave psi both lie beyond the target or close to it).
      double t = j == 0 ? sigma_mode * std::sqrt(2 * drops[0])
                        : t_prev + (drops[1] - drops[0]) / std::max(slope_prev, 1e-300);
      double a = t_prev, b = kInf;  // bracket: g(a) > 0 >= g(b)
      double pt = 0, d1t = 0, d2t = 0;
      for (int it = 0; it < 60; ++it) {
        f.derivs(u_mode + dir * t, pt, d1t, d2t);
        const double g = pt - target;
        if (g > 0) a = t; else b = t;
        if (std::fabs(g) < 2) break;  // drop within 10 +- 2 and 40 +- 2 is all we need
        const double slope = -dir * d1t;  // d psi / dt, negative beyond the mode
        double next = slope < 0 ? t - g / slope : kInf;
        if (!(next > a && next < b)) next = std::isfinite(b) ? 0.5 * (a + b) : 2 * t - t_prev + sigma_mode;
        t = next;
      }
      const double sig_end = d2t < 0 ? 1 / std::sqrt(-d2t) : kInf;
      const double width = t - t_prev;
      const double sig_min = std::min(sig_prev, sig_end);
      int parts = 1;
      if (std::isfinite(sig_min)) parts = static_cast<int>(std::clamp(std::ceil(width / (5 * sig_min)), 1.0, 8.0));
      // Where q e^u is large, F contains exp(-x^2/4)-like factors that are
      // bounded only in the strip |Im u| < pi/4; a panel of width 1.2 keeps
      // that strip outside its Bernstein ellipse of parameter rho = 2.4
      // (error ~ rho^-40 < 1e-15).
      const double u_far = std::max(u_mode + dir * t_prev, u_mode + dir * t);
      if (f.log_q + u_far > std::log(2.0))
        parts = std::max(parts, static_cast<int>(std::min(64.0, std::ceil(width / 1.2))));
      const double w = width / parts;
      for (int m = 0; m < parts; ++m) {
        const double mid = u_mode + dir * (t_prev + (m + 0.5) * w);
        double uu[kOuterNodes], val[kOuterNodes];
        for (unsigned i = 0; i < kOuterNodes; ++i) uu[i] = mid + 0.5 * w * rule.x[i];
        f.scaled_batch(uu, p_mode, val, kOuterNodes);
        double s = 0;
        for (unsigned i = 0; i < kOuterNodes; ++i) s += rule.w[i] * val[i];
        sum += 0.5 * w * s;
      }
      t_prev = t;
      sig_prev = sig_end;
      slope_prev = -dir * d1t;
      if (!(slope_prev > 0)) slope_prev = 1 / sigma_mode;
    }
  }
  return p_mode + std::log(sum);
}

double log_h_constant(double nu) {
  const double a = 0.5 * nu;
  if (a >= 20) return std::log(2.0) + 0.5 * std::log(a) - kLogSqrt2Pi - stirling_remainder(a);
  return std::log(2.0) + a * std::log(a) - std::lgamma(a) - a;
}

// Above this df the studentized range equals its infinite-df limit to ~1e-13.
constexpr double kDfInfinite = 1e14;

void check_prob(double p, const char* what) {
  if (!(p >= 0 && p <= 1))
    throw InputError(std::string("studentized range ") + what + ": probability must be in [0, 1], got " +
                     std::to_string(p));
}

double solve_quantile(const studentized_range_distribution& dist, double p, bool upper) {
  if (p <= 0) return upper ? kInf : 0.0;
  if (p >= 1) return upper ? 0.0 : kInf;
  const double target = std::log(p);
  auto f = [&](double q) { return detail::studentized_range_access::log_tail(dist, q, upper) - target; };
  boost::math::tools::eps_tolerance<double> tol(48);
  std::uintmax_t iters = 200;
  const auto r = boost::math::tools::bracket_and_solve_root(f, 3.5, 2.0, !upper, tol, iters);
  return 0.5 * (r.first + r.second);
}

}  // namespace

studentized_range_distribution::studentized_range_distribution(double k, double df) : k_(k), df_(df) {
  // Integer k only: for fractional k, D(z)^(k-1) has branch points near the real
  // axis and the trapezoidal rule in z loses its exponential convergence.
  if (!(k >= 2 && k <= 200 && k == std::floor(k)))
    throw InputError("studentized range: number of means k must be an integer in [2, 200], got " +
                     std::to_string(k));
  if (!(df >= 1))
    throw InputError("studentized range: degrees of freedom must be >= 1, got " + std::to_string(df));
  log_h0_ = std::isfinite(df) ? log_h_constant(df) : 0.0;
  table_ = table_for(k);
}

double detail::studentized_range_access::log_tail(const studentized_range_distribution& d, double q,
                                                 bool upper) {
  if (std::isnan(q)) return q;
  if (q <= 0) return upper ? 0.0 : -kInf;
  if (q == kInf) return upper ? -kInf : 0.0;
  if (d.df_ >= kDfInfinite) {
    double L = 0, A = 1, B = 0;
    d.table_->eval(q, L, A, B, false);
    return upper ? -softplus(L) : -softplus(-L);
  }
  const outer_integrand f{*d.table_, d.df_, d.log_h0_, std::log(q), upper ? Part::upper : Part::lower};
  return std::min(0.0, log_outer_integral(f));
}

double detail::studentized_range_access::density(const studentized_range_distribution& d, double q) {
  if (!(q > 0) || q == kInf) return 0.0;
  if (d.df_ >= kDfInfinite) {
    double L = 0, A = 1, B = 0;
    d.table_->eval(q, L, A, B, true);
    return std::exp(-softplus(L) - softplus(-L)) * A / q;
  }
  const outer_integrand f{*d.table_, d.df_, d.log_h0_, std::log(q), Part::density};
  return std::exp(log_outer_integral(f)) / q;
}

double cdf(const studentized_range_distribution& dist, double q) {
  return std::exp(detail::studentized_range_access::log_tail(dist, q, false));
}

double cdf(const studentized_range_complement& c) {
  return std::exp(detail::studentized_range_access::log_tail(c.dist, c.param, true));
}

double pdf(const studentized_range_distribution& dist, double q) {
  return detail::studentized_range_access::density(dist, q);
}

double quantile(const studentized_range_distribution& dist, double p) {
  check_prob(p, "quantile");
  return p <= 0.5 ? solve_quantile(dist, p, false) : solve_quantile(dist, 1 - p, true);
}

double quantile(const studentized_range_complement& c) {
  check_prob(c.param, "quantile");
  return c.param <= 0.5 ? solve_quantile(c.dist, c.param, true) : solve_quantile(c.dist, 1 - c.param, false);
}

double ptukey(double q, double k, double df) { return cdf(studentized_range_distribution(k, df), q); }
double ptukey_upper(double q, double k, double df) {
  return cdf(complement(studentized_range_distribution(k, df), q));
}
double qtukey(double p, double k, double df) { return quantile(studentized_range_distribution(k, df), p); }
double qtukey_upper(double alpha, double k, double df) {
  return quantile(complement(studentized_range_distribution(k, df), alpha));
}

namespace {

void check_df(double df, const char* fn, const char* name) {
  if (!(df > 0))
    throw InputError(fmt::format("{}: degrees of freedom {} must be > 0, not {}", fn, name, df));
}
void check_probability(double p, const char* fn, const char* name) {
  if (!(p > 0 && p < 1)) throw InputError(fmt::format("{}: probability {} must be in (0, 1), not {}", fn, name, p));
}

}  // namespace

double fisher_f_upper(double f, double df1, double df2) {
  check_df(df1, "fisher_f_upper", "df1");
  check_df(df2, "fisher_f_upper", "df2");
  if (std::isnan(f)) return f;
  if (!(f > 0)) return 1.0;
  if (std::isinf(f)) return 0.0;
  // df2 -> infinity: df1 F is chi-square with df1 degrees of freedom.
  if (std::isinf(df2))
    return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df1), f * df1));
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f(df1, df2), f));
}
namespace {
// Boost's quantiles find roots; where its iteration gives up (extreme df or alpha) the
// caller gets a NumericalError naming the function and its arguments, not a Boost
// exception that nothing in libmix's error policy expects (found by fuzz_summary_stats).
template <class F>
double quantile_or_error(const char* function, double a, double b, double c, F&& f) {
  try {
    return f();
  } catch (const boost::math::evaluation_error& e) {
    throw NumericalError(fmt::format("{}({}, {}, {}): the quantile did not converge ({})", function, a, b, c, e.what()));
  } catch (const std::overflow_error&) {
    throw NumericalError(fmt::format("{}({}, {}, {}): the quantile overflows", function, a, b, c));
  }
}
}  // namespace

double fisher_f_critical(double alpha, double df1, double df2) {
  check_probability(alpha, "fisher_f_critical", "alpha");
  check_df(df1, "fisher_f_critical", "df1");
  check_df(df2, "fisher_f_critical", "df2");
  return quantile_or_error("fisher_f_critical", alpha, df1, df2, [&] {
    if (std::isinf(df2))
      return boost::math::quantile(boost::math::complement(boost::math::chi_squared(df1), alpha)) / df1;
    return boost::math::quantile(boost::math::complement(boost::math::fisher_f(df1, df2), alpha));
  });
}
double student_t_upper(double t, double df) {
  check_df(df, "student_t_upper", "df");
  if (std::isnan(t)) return t;
  if (std::isinf(t)) return t > 0 ? 0.0 : 1.0;
  if (std::isinf(df)) return boost::math::cdf(boost::math::complement(boost::math::normal(), t));
  return boost::math::cdf(boost::math::complement(boost::math::students_t(df), t));
}
double student_t_lower(double t, double df) {
  check_df(df, "student_t_lower", "df");
  return std::isnan(t) ? t : student_t_upper(-t, df);  // symmetric
}
double student_t_two_sided_p(double t, double df) {
  check_df(df, "student_t_two_sided_p", "df");
  return std::isnan(t) ? t : 2 * student_t_upper(std::fabs(t), df);
}
double student_t_quantile(double p, double df) {
  check_probability(p, "student_t_quantile", "p");
  check_df(df, "student_t_quantile", "df");
  return quantile_or_error("student_t_quantile", p, df, NAN, [&] {
    if (std::isinf(df)) return boost::math::quantile(boost::math::normal(), p);
    return boost::math::quantile(boost::math::students_t(df), p);
  });
}
double student_t_upper_quantile(double alpha, double df) {
  check_probability(alpha, "student_t_upper_quantile", "alpha");
  check_df(df, "student_t_upper_quantile", "df");
  return quantile_or_error("student_t_upper_quantile", alpha, df, NAN, [&] {
    if (std::isinf(df)) return boost::math::quantile(boost::math::complement(boost::math::normal(), alpha));
    return boost::math::quantile(boost::math::complement(boost::math::students_t(df), alpha));
  });
}

}  // namespace mix::stats
