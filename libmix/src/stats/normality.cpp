#include "mix/stats/normality.hpp"

#include <boost/math/distributions/normal.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mix/error.hpp"

namespace mix::stats {
namespace {

// c[0] + c[1] x + ... (AS 181.2).
double poly(std::initializer_list<double> c, double x) {
  double r = 0;
  for (auto it = std::rbegin(c); it != std::rend(c); ++it) r = r * x + *it;
  return r;
}

}  // namespace

ShapiroWilk shapiro_wilk(std::vector<double> x) {
  x.erase(std::remove_if(x.begin(), x.end(), [](double v) { return std::isnan(v); }), x.end());
  const std::size_t n = x.size();
  if (n < 3 || n > 5000)
    throw InputError(fmt::format("Shapiro-Wilk test: needs 3 to 5000 values, got {}", n));
  for (double v : x)
    if (!std::isfinite(v)) throw InputError("Shapiro-Wilk test: a value is not finite");
  std::sort(x.begin(), x.end());
  const double range = x[n - 1] - x[0];
  if (!(range > 0)) throw InputError("Shapiro-Wilk test: all values are identical");
  const boost::math::normal_distribution<double> nd;
  // Royston (1995) approximations to the coefficients a (a[1..n/2], antisymmetric).
  const std::size_t nn2 = n / 2;
  std::vector<double> a(nn2 + 1, 0.0);
  const double an = double(n);
  if (n == 3) {
    a[1] = std::sqrt(0.5);
  } else {
    const double an25 = an + 0.25;
    double summ2 = 0;
    for (std::size_t i = 1; i <= nn2; ++i) {
      a[i] = boost::math::quantile(nd, (double(i) - 0.375) / an25);
      summ2 += a[i] * a[i];
    }
    summ2 *= 2;
    const double ssumm2 = std::sqrt(summ2), rsn = 1 / std::sqrt(an);
    const double a1 = poly({0., .221157, -.147981, -2.07119, 4.434685, -2.706056}, rsn) - a[1] / ssumm2;
    std::size_t i1;
    double fac;
    if (n > 5) {
      i1 = 3;
      const double a2 = -a[2] / ssumm2 + poly({0., .042981, -.293762, -1.752461, 5.682633, -3.582633}, rsn);
      fac = std::sqrt((summ2 - 2 * a[1] * a[1] - 2 * a[2] * a[2]) / (1 - 2 * a1 * a1 - 2 * a2 * a2));
      a[2] = a2;
    } else {
      i1 = 2;
      fac = std::sqrt((summ2 - 2 * a[1] * a[1]) / (1 - 2 * a1 * a1));
    }
    a[1] = a1;
    for (std::size_t i = i1; i <= nn2; ++i) a[i] /= -fac;
  }
  // W as the squared correlation of the data with the coefficients; w1 = 1 - W
  // computed directly to keep its precision near W = 1.
  auto coef = [&](std::size_t i) {
    const std::size_t j = n - 1 - i;
    if (i == j) return 0.0;
    return i < j ? -a[1 + i] : a[1 + j];
  };
  double sa = 0, sx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sa += coef(i);
    sx += x[i] / range;
  }
  sa /= an;
  sx /= an;
  double ssa = 0, ssx = 0, sax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double asa = coef(i) - sa, xsx = x[i] / range - sx;
    ssa += asa * asa;
    ssx += xsx * xsx;
    sax += asa * xsx;
  }
  const double ssassx = std::sqrt(ssa * ssx);
  const double w1 = (ssassx - sax) * (ssassx + sax) / (ssa * ssx);
  ShapiroWilk r;
  r.n = n;
  r.w = 1 - w1;
  if (n == 3) {  // exact
    constexpr double pi6 = 1.90985931710274, stqr = 1.04719755119660;
    r.p = std::max(0.0, pi6 * (std::asin(std::sqrt(r.w)) - stqr));
    return r;
  }
  double y = std::log(w1);
  const double xx = std::log(an);
  double m, s;
  if (n <= 11) {
    const double gamma = poly({-2.273, .459}, an);
    if (y >= gamma) {
      r.p = 1e-99;
      return r;
    }
    y = -std::log(gamma - y);
    m = poly({.544, -.39978, .025054, -6.714e-4}, an);
    s = std::exp(poly({1.3822, -.77857, .062767, -.0020322}, an));
  } else {
    m = poly({-1.5861, -.31082, -.083751, .0038915}, xx);
    s = std::exp(poly({-.4803, -.082676, .0030302}, xx));
  }
  r.p = boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(m, s), y));
  return r;
}

}  // namespace mix::stats
