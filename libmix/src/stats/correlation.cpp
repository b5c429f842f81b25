#include "mix/stats/correlation.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "mix/error.hpp"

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
  boost::math::students_t_distribution<double> dist(df);
  return 2 * boost::math::cdf(boost::math::complement(dist, std::fabs(t)));
}

CorrelationMatrix correlation_matrix(const std::vector<std::vector<double>>& variables,
                                     const std::vector<std::string>& names, CorrelationMethod method) {
  const std::size_t m = variables.size();
  if (m != names.size()) throw InputError("correlation: names and variables differ in number");
  if (m < 2) throw InputError(fmt::format("a correlation matrix needs at least 2 variables, got {}", m));
  CorrelationMatrix out;
  out.columns = names;
  out.method = method;
  out.r = Eigen::MatrixXd::Constant(m, m, std::numeric_limits<double>::quiet_NaN());
  out.p = out.r;
  out.n = Eigen::MatrixXi::Zero(m, m);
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
      double r;
      if (method == CorrelationMethod::spearman) r = pearson_r(ranks(x), ranks(y));
      else r = pearson_r(x, y);
      if (i == j) r = 1.0;
      out.r(i, j) = out.r(j, i) = r;
      out.n(i, j) = out.n(j, i) = static_cast<int>(x.size());
      out.p(i, j) = out.p(j, i) = i == j ? 0.0 : correlation_p_value(r, x.size());
    }
  }
  return out;
}

}  // namespace mix::stats
