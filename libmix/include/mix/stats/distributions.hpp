#pragma once
// Probability distributions for the ANOVA and multiple-comparison code.
//
// studentized_range_distribution: the distribution of Q = R / s, where R is the
// range of k independent standard normal variables and s^2 is an independent
// chi-square variable with df degrees of freedom divided by df (Tukey 1953,
// Lund & Lund 1983 AS 190, Copenhaver & Holland 1988). It follows the Boost.Math
// conventions:
//
//   mix::stats::studentized_range_distribution dist(k, df);
//   double p_lower = cdf(dist, q);
//   double p_adj   = cdf(complement(dist, q));      // upper tail, Tukey's adjusted p
//   double q_crit  = quantile(complement(dist, 0.05));
//
// k (number of means) is an integer in [2, 200]; df any real >= 1 (fractional df
// as in Games-Howell), or std::numeric_limits<double>::infinity().
//
// Algorithm (derivation in distributions.cpp):
//  1. For infinite df the range distribution W_k(x) = P(R <= x) is
//       W_k(x) = k * integral phi(z) [Phi(z) - Phi(z - x)]^(k-1) dz,
//     and its upper tail U_k(x) = 1 - W_k(x) is integrated directly as
//       U_k(x) = k * integral phi(z) Phi(z)^(k-1) [1 - (1 - Phi(z-x)/Phi(z))^(k-1)] dz
//     so that tiny tails keep their relative accuracy. Both are computed by
//     the trapezoidal rule in z (exponentially convergent for these entire,
//     bell-shaped integrands) around the integrand's mode, in log space.
//  2. For each k, the logit of W_k, G(x) = log(W/U) - (k-1) log x (smooth and
//     analytic at x = 0), is tabulated once as piecewise Chebyshev series on
//     [0, 24]; beyond 24 the exact-to-double asymptote
//     U_k(x) = k(k-1) Phi(-x/sqrt 2) is used. The tables are memoised per k
//     (thread-safe), so a Tukey analysis builds one table.
//  3. For finite df, with s = sqrt(chi2_df/df) = e^u,
//       P(Q > q) = integral h_df(u) U_k(q e^u) du,  P(Q <= q) = integral h_df(u) W_k(q e^u) du,
//     where h_df(u) = 2 (df/2)^(df/2)/Gamma(df/2) exp(df u - df e^(2u)/2) is the
//     log-concave density of log s. The integrand's mode is found by safeguarded
//     Newton (derivatives come from the Chebyshev series); on each side of it
//     two panels end where the log-integrand has dropped by 10 and by 40, and
//     each panel is integrated by 20-point Gauss-Legendre, cut into parts no
//     wider than 5 local Laplace scales, and no wider than 1.2 in u where q e^u
//     is large (there exp(-x^2/4)-like factors are analytic only in a strip
//     |Im u| < pi/4). About 100 integrand evaluations per call; df = 1 (long
//     exponential left tail) and df = 1e6 (a peak of width 7e-4) alike.
//     Above df = 1e14 the infinite-df formula is used.
//  4. Quantiles: bracketing plus TOMS 748 (Boost) on log P or log(1 - P).
// Verified against an independent extended-precision 2-D quadrature and the
// closed forms for k = 2 (tests/stats/distributions_test.cpp).
#include <limits>
#include <memory>

#include <boost/math/distributions/complement.hpp>

namespace mix::stats {

using boost::math::complement;

namespace detail {
struct range_table;                // W_k(x) for infinite df, see distributions.cpp
struct studentized_range_access;   // the tails and density (libmix/src/stats/studentized_range.hpp)
}

class studentized_range_distribution {
 public:
  // Throws mix::InputError for k not an integer in [2, 200], or df < 1 (or NaN).
  studentized_range_distribution(double k, double df);

  double number_of_means() const { return k_; }
  double degrees_of_freedom() const { return df_; }

 private:
  friend struct detail::studentized_range_access;
  double k_;
  double df_;
  double log_h0_;  // log-normalising constant of h_df at its mode
  std::shared_ptr<const detail::range_table> table_;
};

using studentized_range_complement =
    boost::math::complemented2_type<studentized_range_distribution, double>;

double cdf(const studentized_range_distribution& dist, double q);
double cdf(const studentized_range_complement& c);
double pdf(const studentized_range_distribution& dist, double q);
double quantile(const studentized_range_distribution& dist, double p);
double quantile(const studentized_range_complement& c);

// R-like conveniences: ptukey(q) = P(Q <= q), ptukey_upper(q) = P(Q > q),
// qtukey(p) solves P(Q <= p), qtukey_upper(alpha) solves P(Q > q) = alpha.
double ptukey(double q, double k, double df);
double ptukey_upper(double q, double k, double df);
double qtukey(double p, double k, double df);
double qtukey_upper(double alpha, double k, double df);

// The F and Student t tails: the one implementation every module uses (ANOVA, Welch,
// Brown-Forsythe, factorial ANOVA, multiple comparisons, correlation, fit intervals,
// the report). Boost.Math underneath. Policy, the same for every function:
//   - a degrees of freedom that is not > 0 (or NaN), or a probability outside (0, 1),
//     is a mix::InputError naming the argument (never Boost's std::domain_error);
//   - df = +infinity is the limit (t: the standard normal; F: chi-square(df1)/df1);
//   - a NaN statistic gives NaN; an infinite one the limiting tail (0 or 1).
double fisher_f_upper(double f, double df1, double df2);         // P(F > f); 1 for f <= 0
double fisher_f_critical(double alpha, double df1, double df2);  // f with P(F > f) = alpha
double student_t_lower(double t, double df);                     // P(T <= t)
double student_t_upper(double t, double df);                     // P(T > t)
double student_t_two_sided_p(double t, double df);               // P(|T| > |t|)
double student_t_quantile(double p, double df);                  // t with P(T <= t) = p
double student_t_upper_quantile(double alpha, double df);        // t with P(T > t) = alpha (no 1 - alpha rounding)

}  // namespace mix::stats
