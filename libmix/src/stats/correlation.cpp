#include "mix/stats/correlation.hpp"

#include <boost/math/distributions/normal.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"

namespace mix::stats {

namespace {

// Centres v and scales it twice, by max |v| before centring and by the largest
// deviation after, so that sums of squares neither overflow (1e200) nor underflow
// (1e-300): r is invariant under x -> a x + b. Returns false if v is constant.
bool standardise(const std::vector<double>& v, std::vector<double>& d) {
  const std::size_t n = v.size();
  double s = 0;
  for (double x : v) s = std::max(s, std::fabs(x));
  d.resize(n);
  if (s == 0) return false;
  double m = 0;
  for (std::size_t i = 0; i < n; ++i) m += (d[i] = v[i] / s);
  m /= double(n);
  double c = 0;  // second pass: refine the mean by the mean residual
  for (double x : d) c += x - m;
  m += c / double(n);
  double dmax = 0;
  for (double& x : d) dmax = std::max(dmax, std::fabs(x -= m));
  if (!(dmax > 0)) return false;
  for (double& x : d) x /= dmax;
  return true;
}

bool constant(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); });
}

}  // namespace

double pearson_r(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n != y.size()) throw InputError("correlation: variables differ in length");
  if (n < 2) throw InputError(fmt::format("correlation: needs at least 2 pairs, got {}", n));
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw InputError(fmt::format("correlation: pair {} is not a pair of finite numbers", i + 1));
  std::vector<double> dx, dy;
  const bool vx = !constant(x) && standardise(x, dx), vy = !constant(y) && standardise(y, dy);
  if (!vx || !vy)
    throw NumericalError(fmt::format("correlation: the {} variable has zero variance (all {} values are equal), so "
                                     "its correlation is undefined",
                                     vx ? "second" : "first", n));
  // Pearson (1896) product-moment r on the standardised deviations (|d| <= 1, max 1).
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += dx[i] * dx[i];
    syy += dy[i] * dy[i];
    sxy += dx[i] * dy[i];
  }
  const double r = sxy / std::sqrt(sxx * syy);
  if (!std::isfinite(r)) throw NumericalError("correlation: r is not a finite number");
  return std::clamp(r, -1.0, 1.0);
}

std::vector<double> ranks(const std::vector<double>& x) {
  std::vector<std::size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] < x[b]; });
  std::vector<double> r(x.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && x[idx[j + 1]] == x[idx[i]]) ++j;
    const double mid = 0.5 * double(i + j) + 1.0;
    for (std::size_t m = i; m <= j; ++m) r[idx[m]] = mid;
    i = j + 1;
  }
  return r;
}

double correlation_p_value(double r, std::size_t n) {
  if (!std::isfinite(r) || n < 3) return std::numeric_limits<double>::quiet_NaN();
  if (std::fabs(r) >= 1.0) return 0.0;
  const double df = double(n - 2);
  const double t = r * std::sqrt(df / (1 - r * r));
  return student_t_two_sided_p(t, df);
}

std::string correlation_method_name(CorrelationMethod m) {
  switch (m) {
    case CorrelationMethod::spearman: return "spearman";
    case CorrelationMethod::kendall: return "kendall";
    default: return "pearson";
  }
}

double kendall_tau(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw InputError("correlation: variables differ in length");
  // tau-b = (C - D) / sqrt((n0 - n1)(n0 - n2)), n1 / n2 the pairs tied in x / y.
  const std::size_t n = x.size();
  long long s = 0, tx = 0, ty = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const int a = (x[i] > x[j]) - (x[i] < x[j]), b = (y[i] > y[j]) - (y[i] < y[j]);
      s += a * b;
      tx += a == 0;
      ty += b == 0;
    }
  const double n0 = double(n) * double(n - 1) / 2;
  const double d = std::sqrt((n0 - double(tx)) * (n0 - double(ty)));
  if (!(d > 0)) throw NumericalError("correlation: a variable has zero variance, so Kendall's tau is undefined");
  return std::clamp(double(s) / d, -1.0, 1.0);
}

std::pair<double, double> fisher_z_interval(double r, std::size_t n, double conf_level) {
  if (!(conf_level > 0 && conf_level < 1))
    throw InputError(fmt::format("confidence level must be between 0 and 1, not {}", conf_level));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n <= 3 || !std::isfinite(r)) return {nan, nan};
  // Fisher (1921): atanh r is about normal with variance 1 / (n - 3).
  const double z = std::atanh(r), sigma = 1 / std::sqrt(double(n - 3));
  const double c = boost::math::quantile(boost::math::normal_distribution<double>(), (1 + conf_level) / 2);
  return {std::tanh(z - c * sigma), std::tanh(z + c * sigma)};
}

double spearman_s_tail(double is, std::size_t n, bool lower_tail) {
  // Best (1975) AS 89, as R's prho: exact enumeration up to n = 9, Edgeworth above.
  double pv = lower_tail ? 0.0 : 1.0;
  if (n <= 1 || is <= 0) return pv;
  double n3 = double(n);
  n3 *= (n3 * n3 - 1) / 3;  // the largest S
  if (is > n3) return 1 - pv;
  if (n <= 9) {
    std::vector<int> l(n);
    std::iota(l.begin(), l.end(), 1);
    double nfac = 0, ifr = 0;
    do {
      double ise = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = double(int(i) + 1 - l[i]);
        ise += d * d;
      }
      if (is <= ise) ++ifr;
      ++nfac;
    } while (std::next_permutation(l.begin(), l.end()));
    return (lower_tail ? nfac - ifr : ifr) / nfac;
  }
  constexpr double c1 = 0.2274, c2 = 0.2531, c3 = 0.1745, c4 = 0.0758, c5 = 0.1033, c6 = 0.3932, c7 = 0.0879,
                   c8 = 0.0151, c9 = 0.0072, c10 = 0.0831, c11 = 0.0131, c12 = 4.6e-4;
  const double b = 1 / double(n);
  const double x = (6 * (is - 1) * b / (double(n) * double(n) - 1) - 1) * std::sqrt(1 / b - 1);
  double y = x * x;
  const double u =
      x * b *
      (c1 + b * (c2 + c3 * b) +
       y * (-c4 + b * (c5 + c6 * b) - y * b * (c7 + c8 * b - y * (c9 - c10 * b + y * b * (c11 - c12 * y)))));
  y = u / std::exp(y / 2);
  const boost::math::normal_distribution<double> nd;
  // P(S >= is) = Phi(-x) + y; the lower tail is its complement.
  pv = lower_tail ? boost::math::cdf(nd, x) - y : y + boost::math::cdf(boost::math::complement(nd, x));
  return std::clamp(pv, 0.0, 1.0);
}

double kendall_t_cdf(double q_in, std::size_t n) {
  // R's pkendall: counts of permutations by number of inversions (Mahonian numbers).
  const double q = std::floor(q_in + 1e-7);
  const double u = double(n) * double(n - 1) / 2;
  if (q < 0) return 0.0;
  if (q > u) return 1.0;
  std::vector<double> c = {1.0};
  double nfac = 1;
  for (std::size_t m = 2; m <= n; ++m) {
    std::vector<double> next(c.size() + m - 1, 0.0);
    for (std::size_t k = 0; k < next.size(); ++k)
      for (std::size_t i = 0; i < m && i <= k; ++i)
        if (k - i < c.size()) next[k] += c[k - i];
    c = std::move(next);
    nfac *= double(m);
  }
  double p = 0;
  for (std::size_t j = 0; j <= std::size_t(q); ++j) p += c[j];
  return p / nfac;
}

namespace {

bool has_ties(const std::vector<double>& v) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  return std::adjacent_find(s.begin(), s.end()) != s.end();
}

// Sizes of the tie groups (each >= 2).
std::vector<double> tie_sizes(const std::vector<double>& v) {
  std::map<double, double> count;
  for (double x : v) ++count[x];
  std::vector<double> t;
  for (const auto& [value, c] : count)
    if (c > 1) t.push_back(c);
  return t;
}

// The test of a pair already checked (finite, n >= 3, neither constant).
CorrelationTest test_pair(const std::vector<double>& x, const std::vector<double>& y, CorrelationMethod method,
                          double conf_level) {
  CorrelationTest t;
  t.method = method;
  const std::size_t n = x.size();
  t.n = n;
  const double nd = double(n);
  t.ties = method != CorrelationMethod::pearson && (has_ties(x) || has_ties(y));
  switch (method) {
    case CorrelationMethod::pearson: {
      t.estimate = pearson_r(x, y);
      t.statistic = std::fabs(t.estimate) < 1 ? t.estimate * std::sqrt((nd - 2) / (1 - t.estimate * t.estimate))
                                              : std::copysign(std::numeric_limits<double>::infinity(), t.estimate);
      t.p = correlation_p_value(t.estimate, n);
      std::tie(t.lower, t.upper) = fisher_z_interval(t.estimate, n, conf_level);
      break;
    }
    case CorrelationMethod::spearman: {
      // R's cor.test(method = "spearman"): S = (n^3 - n)(1 - rho) / 6.
      t.estimate = pearson_r(ranks(x), ranks(y));
      const double q = (nd * nd * nd - nd) * (1 - t.estimate) / 6;
      t.statistic = q;
      if (!t.ties && n < 1290) {
        t.exact = true;
        const double p = q > (nd * nd * nd - nd) / 6 ? spearman_s_tail(std::round(q - 1), n, false)
                                                     : spearman_s_tail(std::round(q) + 2, n, true);
        t.p = std::min(2 * p, 1.0);
      } else {
        t.p = correlation_p_value(t.estimate, n);
      }
      break;
    }
    case CorrelationMethod::kendall: {
      t.estimate = kendall_tau(x, y);
      if (!t.ties && n < 50) {
        t.exact = true;
        const double q = std::round((t.estimate + 1) * nd * (nd - 1) / 4);
        t.statistic = q;
        const double p = q > nd * (nd - 1) / 4 ? 1 - kendall_t_cdf(q - 1, n) : kendall_t_cdf(q, n);
        t.p = std::min(2 * p, 1.0);
      } else {
        // Normal approximation of S = C - D with the tie-corrected variance (Kendall 1970).
        const auto xt = tie_sizes(x), yt = tie_sizes(y);
        const double t0 = nd * (nd - 1) / 2;
        double t1 = 0, t2 = 0, vt = 0, vu = 0, a1 = 0, b1 = 0, a2 = 0, b2 = 0;
        for (double v : xt) t1 += v * (v - 1) / 2, vt += v * (v - 1) * (2 * v + 5), a1 += v * (v - 1), a2 += v * (v - 1) * (v - 2);
        for (double v : yt) t2 += v * (v - 1) / 2, vu += v * (v - 1) * (2 * v + 5), b1 += v * (v - 1), b2 += v * (v - 1) * (v - 2);
        const double s = t.estimate * std::sqrt((t0 - t1) * (t0 - t2));
        const double var = (nd * (nd - 1) * (2 * nd + 5) - vt - vu) / 18 + a1 * b1 / (2 * nd * (nd - 1)) +
                           a2 * b2 / (9 * nd * (nd - 1) * (nd - 2));
        t.statistic = s / std::sqrt(var);
        const boost::math::normal_distribution<double> nrm;
        t.p = 2 * boost::math::cdf(boost::math::complement(nrm, std::fabs(t.statistic)));
      }
      break;
    }
  }
  return t;
}

}  // namespace

CorrelationTest correlation_test(const std::vector<double>& x, const std::vector<double>& y,
                                 CorrelationMethod method, double conf_level) {
  if (!(conf_level > 0 && conf_level < 1))
    throw InputError(fmt::format("confidence level must be between 0 and 1, not {}", conf_level));
  if (x.size() < 3) throw InputError(fmt::format("correlation test: needs at least 3 pairs, got {}", x.size()));
  pearson_r(x, y);  // validates: equal lengths, finite, neither constant
  return test_pair(x, y, method, conf_level);
}

Eigen::MatrixXd adjust_p(const CorrelationMatrix& m, PAdjust method) {
  const auto k = m.p.rows();
  std::vector<double> lower;
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < i; ++j) lower.push_back(m.p(i, j));
  const auto adj = p_adjust(lower, method);
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(k, k);
  std::size_t c = 0;
  for (Eigen::Index i = 0; i < k; ++i)
    for (Eigen::Index j = 0; j < i; ++j) out(i, j) = out(j, i) = adj[c++];
  return out;
}

CorrelationMatrix correlation_matrix(const std::vector<std::vector<double>>& variables,
                                     const std::vector<std::string>& names, CorrelationMethod method,
                                     double conf_level) {
  if (!(conf_level > 0 && conf_level < 1))
    throw InputError(fmt::format("confidence level must be between 0 and 1, not {}", conf_level));
  const std::size_t m = variables.size();
  if (m != names.size()) throw InputError("correlation: names and variables differ in number");
  if (m < 2) throw InputError(fmt::format("a correlation matrix needs at least 2 variables, got {}", m));
  CorrelationMatrix out;
  out.columns = names;
  out.method = method;
  out.r = Eigen::MatrixXd::Constant(m, m, std::numeric_limits<double>::quiet_NaN());
  out.p = out.r;
  out.n = Eigen::MatrixXi::Zero(m, m);
  out.exact = Eigen::MatrixXi::Zero(m, m);
  out.conf_level = conf_level;
  out.lower = out.r;
  out.upper = out.r;
  std::vector<double> x, y;
  for (std::size_t i = 0; i < m; ++i) {
    if (variables[i].size() != variables[0].size()) throw InputError("correlation: variables differ in length");
    for (double v : variables[i])
      if (std::isinf(v)) throw InputError(fmt::format("correlation: column '{}' holds an infinite value", names[i]));
  }
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j <= i; ++j) {
      x.clear();
      y.clear();
      const auto& a = variables[i];
      const auto& b = variables[j];
      for (std::size_t k = 0; k < a.size(); ++k)
        if (!std::isnan(a[k]) && !std::isnan(b[k])) {
          x.push_back(a[k]);
          y.push_back(b[k]);
        }
      const std::string pair = i == j ? fmt::format("column '{}'", names[i])
                                      : fmt::format("columns '{}' and '{}'", names[j], names[i]);
      if (x.size() < 3)
        throw InputError(fmt::format("correlation: {} {} {} complete row(s){}; a correlation and its p-value need "
                                     "at least 3",
                                     pair, i == j ? "has" : "have", x.size(), i == j ? "" : " in common"));
      // A column without variance has no correlation with anything: name it (the
      // first of the pair found constant over the rows the pair shares).
      for (const auto* v : {&x, &y}) {
        if (!constant(*v)) continue;
        const std::size_t c = v == &x ? i : j;
        const bool whole = x.size() == a.size() - std::size_t(std::count_if(variables[c].begin(), variables[c].end(),
                                                                             [](double t) { return std::isnan(t); }));
        throw NumericalError(
            whole ? fmt::format("correlation: column '{}' has zero variance (all {} values are equal): its "
                                "correlation with any column is undefined; leave it out",
                                names[c], x.size())
                  : fmt::format("correlation: column '{}' has zero variance over the {} rows where '{}' is also "
                                "present (all values equal): their correlation is undefined",
                                names[c], x.size(), names[c == i ? j : i]));
      }
      out.n(i, j) = out.n(j, i) = static_cast<int>(x.size());
      if (i == j) {
        out.r(i, i) = 1.0;
        out.p(i, i) = 0.0;
        continue;
      }
      const auto t = test_pair(x, y, method, conf_level);
      out.r(i, j) = out.r(j, i) = t.estimate;
      out.p(i, j) = out.p(j, i) = t.p;
      out.exact(i, j) = out.exact(j, i) = t.exact ? 1 : 0;
      out.lower(i, j) = out.lower(j, i) = t.lower;
      out.upper(i, j) = out.upper(j, i) = t.upper;
    }
  }
  return out;
}

}  // namespace mix::stats
