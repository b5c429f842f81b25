#pragma once
// Correlation matrices over several variables with pairwise-complete observations
// (NaN marks a missing value): Pearson's r, Spearman's rho (Pearson on mid-ranks) or
// Kendall's tau-b, each with its n and a two-sided p-value as R's cor.test gives it:
// Pearson: t = r sqrt((n-2)/(1-r^2)) on n-2 df, with a Fisher-z confidence interval;
// Spearman: without ties and n < 1290 the exact null distribution of S = sum d^2
// (enumerated for n <= 9, Edgeworth series of AS 89 above), otherwise the t test;
// Kendall: without ties and n < 50 the exact distribution of the concordant pairs,
// otherwise the normal approximation with the tie-corrected variance.
// r is computed on centred, rescaled deviations, so that data of any magnitude
// (1e-300 or 1e200) give the r of the same data at O(1). A variable with zero
// variance has no correlation: that is a NumericalError naming it, never a NaN.
#include <Eigen/Dense>

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "mix/stats/p_adjust.hpp"

namespace mix::stats {

enum class CorrelationMethod { pearson, spearman, kendall };

std::string correlation_method_name(CorrelationMethod m);  // "pearson", "spearman", "kendall"

struct CorrelationMatrix {
  std::vector<std::string> columns;
  CorrelationMethod method = CorrelationMethod::pearson;
  Eigen::MatrixXd r, p;   // every entry finite (p = 0 on the diagonal)
  Eigen::MatrixXi n;
  Eigen::MatrixXi exact;  // 1 where p is from the exact (or AS 89) null distribution
  double conf_level = 0.95;
  Eigen::MatrixXd lower, upper;  // Fisher-z interval of r: Pearson with n > 3, NaN otherwise
};

// One pair, as R's cor.test(x, y, method, conf.level) two-sided.
struct CorrelationTest {
  CorrelationMethod method = CorrelationMethod::pearson;
  std::size_t n = 0;
  double estimate = 0;   // r, rho or tau-b
  double statistic = 0;  // t (Pearson), S (Spearman), T (Kendall exact) or z (Kendall approximate)
  double p = 1;          // two-sided
  bool exact = false;
  bool ties = false;
  double lower = std::numeric_limits<double>::quiet_NaN(), upper = std::numeric_limits<double>::quiet_NaN();
};
// Finite x, y of equal length n >= 3, neither constant (NumericalError); 0 < conf_level < 1.
CorrelationTest correlation_test(const std::vector<double>& x, const std::vector<double>& y,
                                 CorrelationMethod method, double conf_level = 0.95);

// Kendall's tau-b (ties in either variable corrected for, as R's cor(method = "kendall")).
double kendall_tau(const std::vector<double>& x, const std::vector<double>& y);
// Fisher-z interval tanh(atanh r -+ z_{(1+c)/2} / sqrt(n-3)); NaN for n <= 3.
std::pair<double, double> fisher_z_interval(double r, std::size_t n, double conf_level);
// P(S >= s) for Spearman's S = sum d^2 of n untied pairs (R's prho, AS 89: exact for
// n <= 9, Edgeworth series above), and P(S < s) when lower_tail.
double spearman_s_tail(double s, std::size_t n, bool lower_tail);
// P(T <= q) for Kendall's T (concordant pairs) of n untied pairs (R's pkendall).
double kendall_t_cdf(double q, std::size_t n);

// InputError for fewer than 2 pairs or non-finite values, NumericalError when x or y
// is constant.
double pearson_r(const std::vector<double>& x, const std::vector<double>& y);
// Mid-ranks (ties get the average rank), 1-based.
std::vector<double> ranks(const std::vector<double>& x);
// Two-sided p-value of a correlation coefficient r from n pairs.
double correlation_p_value(double r, std::size_t n);

// Pairwise-complete over NaN-marked missing values. InputError when a pair shares
// fewer than 3 complete rows or a value is infinite; NumericalError naming the column
// that has zero variance (over all its rows, or over the rows it shares with another).
CorrelationMatrix correlation_matrix(const std::vector<std::vector<double>>& variables,
                                     const std::vector<std::string>& names,
                                     CorrelationMethod method = CorrelationMethod::pearson,
                                     double conf_level = 0.95);

// The matrix's p-values adjusted across its k(k-1)/2 distinct pairs (R's p.adjust on
// the lower triangle), symmetric, 0 on the diagonal.
Eigen::MatrixXd adjust_p(const CorrelationMatrix& m, PAdjust method);

}  // namespace mix::stats
