#include "mix/stats/multiple_comparisons.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/tools/roots.hpp>
#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"
#include "mix/stats/p_adjust.hpp"

namespace mix::stats {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double norm_upper(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }  // P(Z > x)

// P(some Z_i >= c) (one-sided) or P(some |Z_i| >= c) for Z_i = lambda_i Z_0 + r_i E_i,
// integrated over Z_0.
double normal_upper(double c, const std::vector<double>& lambda, bool two_sided) {
  auto f = [&](double z) {
    double log_all_below = 0;  // log P(every Z_i inside | Z_0 = z)
    for (double l : lambda) {
      const double r = std::sqrt(1 - l * l);
      double q = norm_upper((c - l * z) / r);
      if (two_sided) q += norm_upper((c + l * z) / r);
      if (q >= 1) return std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
      log_all_below += std::log1p(-q);
    }
    return -std::expm1(log_all_below) * std::exp(-0.5 * z * z) / std::sqrt(2 * M_PI);
  };
  double error = 0;
  return boost::math::quadrature::gauss_kronrod<double, 31>::integrate(f, -inf, inf, 15, 1e-11, &error);
}

void check_lambda(const std::vector<double>& lambda, double df) {
  if (lambda.empty()) throw InputError("Dunnett: needs at least one comparison");
  for (double l : lambda)
    if (!(l > 0 && l < 1)) throw InputError("Dunnett: correlation factors lambda must lie in (0, 1)");
  if (!(df >= 1)) throw InputError("Dunnett: needs at least 1 error degree of freedom");
}

}  // namespace

double dunnett_upper(double c, const std::vector<double>& lambda, double df, bool two_sided) {
  check_lambda(lambda, df);
  if (two_sided && c <= 0) return 1.0;
  if (!std::isfinite(df) || df > 1e7) return std::min(1.0, normal_upper(c, lambda, two_sided));
  // s = sqrt(chi2_df / df): density 2 (df/2)^(df/2) / Gamma(df/2) s^(df-1) exp(-df s^2 / 2),
  // integrated between its 1e-17 and 1 - 1e-17 quantiles.
  const boost::math::chi_squared_distribution<double> chi(df);
  const double lo = std::sqrt(boost::math::quantile(chi, 1e-17) / df);
  const double hi = std::sqrt(boost::math::quantile(boost::math::complement(chi, 1e-17)) / df);
  const double log_norm = std::log(2.0) + 0.5 * df * std::log(0.5 * df) - boost::math::lgamma(0.5 * df);
  auto g = [&](double s) {
    if (!(s > 0)) return 0.0;
    const double w = std::exp(log_norm + (df - 1) * std::log(s) - 0.5 * df * s * s);
    return w * normal_upper(c * s, lambda, two_sided);
  };
  double error = 0;
  const double p = boost::math::quadrature::gauss_kronrod<double, 31>::integrate(g, lo, hi, 15, 1e-10, &error);
  return std::clamp(p, 0.0, 1.0);
}

double dunnett_critical(double alpha, const std::vector<double>& lambda, double df, bool two_sided) {
  if (!(alpha > 0 && alpha < 1))
    throw InputError(fmt::format("significance level alpha must be between 0 and 1, not {}", alpha));
  check_lambda(lambda, df);
  // Bracket between the unadjusted and the Bonferroni quantiles.
  const double m = double(lambda.size()), side = two_sided ? 2.0 : 1.0;
  auto t_upper_quantile = [&](double p) {
    return student_t_upper_quantile(p, df > 1e7 ? std::numeric_limits<double>::infinity() : df);
  };
  double a = t_upper_quantile(alpha / side) * (1 - 1e-9), b = t_upper_quantile(alpha / (side * m)) * (1 + 1e-9);
  if (m == 1) return t_upper_quantile(alpha / side);
  auto f = [&](double c) { return std::log(dunnett_upper(c, lambda, df, two_sided)) - std::log(alpha); };
  std::uintmax_t iter = 100;
  const auto r = boost::math::tools::toms748_solve(f, a, b, boost::math::tools::eps_tolerance<double>(40), iter);
  return 0.5 * (r.first + r.second);
}

ComparisonMethod parse_comparison_method(const std::string& name) {
  if (name == "dunnett") return ComparisonMethod::dunnett;
  if (name == "lsd") return ComparisonMethod::lsd;
  if (name == "bonferroni") return ComparisonMethod::bonferroni;
  if (name == "holm") return ComparisonMethod::holm;
  if (name == "scheffe") return ComparisonMethod::scheffe;
  throw InputError(fmt::format("comparison method must be dunnett, lsd, bonferroni, holm or scheffe, not '{}'", name));
}

std::string comparison_method_name(ComparisonMethod m) {
  switch (m) {
    case ComparisonMethod::dunnett: return "dunnett";
    case ComparisonMethod::bonferroni: return "bonferroni";
    case ComparisonMethod::holm: return "holm";
    case ComparisonMethod::scheffe: return "scheffe";
    default: return "lsd";
  }
}

ComparisonResult multiple_comparisons(const std::vector<GroupSummary>& groups, double ms_within,
                                      double df_within, const ComparisonOptions& o) {
  if (!(o.alpha > 0 && o.alpha < 1))
    throw InputError(fmt::format("significance level alpha must be between 0 and 1, not {}", o.alpha));
  if (groups.size() < 2)
    throw InputError(fmt::format("multiple comparisons need at least 2 groups, found {}", groups.size()));
  for (const auto& g : groups)
    if (g.n == 0) throw InputError(fmt::format("group '{}' has no observations", g.name));
  if (!(ms_within > 0) || !std::isfinite(ms_within))
    throw InputError("multiple comparisons need a positive within-groups mean square (zero variance within groups)");
  if (!(df_within >= 1)) throw InputError("multiple comparisons need at least 1 error degree of freedom");
  if (o.method != ComparisonMethod::dunnett && o.alternative != Alternative::two_sided)
    throw InputError("one-sided comparisons are available for Dunnett's method only");
  const bool dunnett = o.method == ComparisonMethod::dunnett;
  if (dunnett && o.control >= groups.size())
    throw InputError(fmt::format("Dunnett: control index {} out of range ({} groups)", o.control, groups.size()));

  ComparisonResult r;
  r.method = o.method;
  r.alternative = o.alternative;
  r.alpha = o.alpha;
  r.groups = groups;
  r.mse = ms_within;
  r.df_error = df_within;
  if (dunnett) r.control = o.control;
  const double k = double(groups.size());
  const std::vector<double> mean = common_origin_means(groups);  // centred: differences keep their digits
  auto add = [&](std::size_t a, std::size_t b) {
    Comparison c;
    c.a = a;
    c.b = b;
    c.diff = difference_of_means(groups, mean, a, b);
    c.se = std::sqrt(ms_within * (1.0 / double(groups[a].n) + 1.0 / double(groups[b].n)));
    c.t = c.diff / c.se;
    c.p = student_t_two_sided_p(c.t, df_within);
    r.comparisons.push_back(c);
  };
  if (dunnett) {
    for (std::size_t i = 0; i < groups.size(); ++i)
      if (i != o.control) add(i, o.control);
  } else {
    for (std::size_t a = 0; a < groups.size(); ++a)
      for (std::size_t b = a + 1; b < groups.size(); ++b) add(b, a);  // "B-A" as R's TukeyHSD
  }
  const double m = double(r.comparisons.size());
  switch (o.method) {
    case ComparisonMethod::lsd:
      r.critical = student_t_upper_quantile(o.alpha / 2, df_within);
      for (auto& c : r.comparisons) c.p_adj = c.p;
      break;
    case ComparisonMethod::bonferroni:
      r.critical = student_t_upper_quantile(o.alpha / (2 * m), df_within);
      for (auto& c : r.comparisons) c.p_adj = std::min(1.0, c.p * m);
      break;
    case ComparisonMethod::holm: {
      r.critical = nan;
      std::vector<double> p;
      for (const auto& c : r.comparisons) p.push_back(c.p);
      const auto adj = p_adjust(p, PAdjust::holm);
      for (std::size_t i = 0; i < adj.size(); ++i) r.comparisons[i].p_adj = adj[i];
      break;
    }
    case ComparisonMethod::scheffe:
      // Scheffé (1953): t^2 / (k - 1) against F(k - 1, df).
      r.critical = std::sqrt((k - 1) * fisher_f_critical(o.alpha, k - 1, df_within));
      for (auto& c : r.comparisons) c.p_adj = fisher_f_upper(c.t * c.t / (k - 1), k - 1, df_within);
      break;
    case ComparisonMethod::dunnett: {
      std::vector<double> lambda;
      const double n0 = double(groups[o.control].n);
      for (const auto& c : r.comparisons) lambda.push_back(std::sqrt(double(groups[c.a].n) / (double(groups[c.a].n) + n0)));
      const bool two = o.alternative == Alternative::two_sided;
      r.critical = dunnett_critical(o.alpha, lambda, df_within, two);
      for (auto& c : r.comparisons) {
        if (two) c.p_adj = dunnett_upper(std::fabs(c.t), lambda, df_within, true);
        else c.p_adj = dunnett_upper(o.alternative == Alternative::greater ? c.t : -c.t, lambda, df_within, false);
        if (o.alternative == Alternative::greater) c.p = student_t_upper(c.t, df_within);
        if (o.alternative == Alternative::less) c.p = student_t_lower(c.t, df_within);
      }
      break;
    }
  }
  for (auto& c : r.comparisons) {
    c.significant = c.p_adj < o.alpha;
    if (std::isnan(r.critical)) {
      c.lwr = c.upr = nan;
    } else {
      c.lwr = r.alternative == Alternative::less ? -inf : c.diff - r.critical * c.se;
      c.upr = r.alternative == Alternative::greater ? inf : c.diff + r.critical * c.se;
    }
  }
  return r;
}

}  // namespace mix::stats
