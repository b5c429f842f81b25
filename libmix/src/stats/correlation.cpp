#include "mix/stats/correlation.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "mix/error.hpp"

namespace mix::stats {

double pearson_r(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  if (n != y.size()) throw InputError("correlation: variables differ in length");
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= double(n);
  my /= double(n);
  double sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    syy += dy * dy;
    sxy += dx * dy;
  }
  if (sxx == 0 || syy == 0) return std::numeric_limits<double>::quiet_NaN();
  return std::clamp(sxy / std::sqrt(sxx * syy), -1.0, 1.0);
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
    for (std::size_t j = 0; j <= i; ++j) {
      x.clear();
      y.clear();
      const auto& a = variables[i];
      const auto& b = variables[j];
      if (a.size() != b.size()) throw InputError("correlation: variables differ in length");
      for (std::size_t k = 0; k < a.size(); ++k)
        if (!std::isnan(a[k]) && !std::isnan(b[k])) {
          x.push_back(a[k]);
          y.push_back(b[k]);
        }
      double r;
      if (method == CorrelationMethod::spearman) r = pearson_r(ranks(x), ranks(y));
      else r = pearson_r(x, y);
      if (i == j && std::isfinite(r)) r = 1.0;
      out.r(i, j) = out.r(j, i) = r;
      out.n(i, j) = out.n(j, i) = static_cast<int>(x.size());
      out.p(i, j) = out.p(j, i) = i == j ? 0.0 : correlation_p_value(r, x.size());
    }
  }
  return out;
}

}  // namespace mix::stats
