#pragma once
// Correlation matrices over several variables with pairwise-complete observations
// (NaN marks a missing value): Pearson's r or Spearman's rho (Pearson on mid-ranks),
// each with its n and the two-sided p-value of t = r sqrt((n-2)/(1-r^2)) on n-2 df.
// r is computed on centred, rescaled deviations, so that data of any magnitude
// (1e-300 or 1e200) give the r of the same data at O(1). A variable with zero
// variance has no correlation: that is a NumericalError naming it, never a NaN.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace mix::stats {

enum class CorrelationMethod { pearson, spearman };

struct CorrelationMatrix {
  std::vector<std::string> columns;
  CorrelationMethod method = CorrelationMethod::pearson;
  Eigen::MatrixXd r, p;   // every entry finite (p = 0 on the diagonal)
  Eigen::MatrixXi n;
};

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
                                     CorrelationMethod method = CorrelationMethod::pearson);

}  // namespace mix::stats
