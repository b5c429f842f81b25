#pragma once
// Correlation matrices over several variables with pairwise-complete observations
// (NaN marks a missing value): Pearson's r or Spearman's rho (Pearson on mid-ranks),
// each with its n and the two-sided p-value of t = r sqrt((n-2)/(1-r^2)) on n-2 df.
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace mix::stats {

enum class CorrelationMethod { pearson, spearman };

struct CorrelationMatrix {
  std::vector<std::string> columns;
  CorrelationMethod method = CorrelationMethod::pearson;
  Eigen::MatrixXd r, p;   // NaN where fewer than 3 pairs or a constant variable
  Eigen::MatrixXi n;
};

double pearson_r(const std::vector<double>& x, const std::vector<double>& y);
// Mid-ranks (ties get the average rank), 1-based.
std::vector<double> ranks(const std::vector<double>& x);
// Two-sided p-value of a correlation coefficient r from n pairs.
double correlation_p_value(double r, std::size_t n);

CorrelationMatrix correlation_matrix(const std::vector<std::vector<double>>& variables,
                                     const std::vector<std::string>& names,
                                     CorrelationMethod method = CorrelationMethod::pearson);

}  // namespace mix::stats
