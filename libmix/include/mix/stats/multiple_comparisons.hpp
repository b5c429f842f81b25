#pragma once
// Multiple comparisons after a one-way ANOVA on the pooled within-groups MS, beside
// Tukey's HSD (tukey.hpp): Dunnett (1955) many-to-one against a control with exact
// multivariate-t probabilities (two- or one-sided, as R's multcomp glht(mcp(g =
// "Dunnett"))), Fisher's LSD, Bonferroni- and Holm-adjusted pairwise t tests (R's
// pairwise.t.test with the pooled SD), and Scheffé's (1953) method.
//
// Dunnett: with T_i = (mean_i - mean_0) / (s sqrt(1/n_i + 1/n_0)) the correlations
// are rho_ij = lambda_i lambda_j, lambda_i = sqrt(n_i / (n_i + n_0)), so that
// Z_i = lambda_i Z_0 + sqrt(1 - lambda_i^2) E_i with independent standard normals, and
//   P(max |T_i| >= c) = E_s integral phi(z) [1 - prod_i P_i(z, c s)] dz,
// with s = sqrt(chi2_df / df): a two-dimensional integral, computed with adaptive
// Gauss–Kronrod quadrature (Boost) on the complement (relative accuracy for small p).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "mix/stats/anova.hpp"

namespace mix::stats {

enum class ComparisonMethod { dunnett, lsd, bonferroni, holm, scheffe };
enum class Alternative { two_sided, greater, less };  // greater: mean_a - mean_b > 0 (Dunnett only)

struct Comparison {
  std::size_t a = 0, b = 0;   // diff = mean[a] - mean[b]; all pairs: a > b ("B-A" as R); Dunnett: a = treatment, b = control
  double diff = 0, se = 0;    // se = sqrt(MSE (1/n_a + 1/n_b))
  double t = 0;               // diff / se
  double p = 1;               // unadjusted (t on df_error)
  double p_adj = 1;           // by the method (LSD: = p)
  double lwr = 0, upr = 0;    // (1 - alpha) interval: simultaneous except LSD; NaN for Holm; +-inf one-sided
  bool significant = false;   // p_adj < alpha
};

struct ComparisonOptions {
  ComparisonMethod method = ComparisonMethod::lsd;
  double alpha = 0.05;
  std::size_t control = 0;    // Dunnett: index of the control group
  Alternative alternative = Alternative::two_sided;  // Dunnett only
};

struct ComparisonResult {
  ComparisonMethod method = ComparisonMethod::lsd;
  Alternative alternative = Alternative::two_sided;
  double alpha = 0.05;
  std::vector<GroupSummary> groups;
  std::vector<Comparison> comparisons;  // all pairs (0,1), (0,2), ...; Dunnett: each treatment vs the control
  double mse = 0, df_error = 0;
  double critical = 0;                  // t (LSD), Bonferroni t, Dunnett |t|, Scheffé sqrt((k-1) F); NaN for Holm
  std::optional<std::size_t> control;
};

// InputError for fewer than 2 groups, an empty group, a control out of range,
// a one-sided alternative for a method other than Dunnett, MSE <= 0 or df < 1.
ComparisonResult multiple_comparisons(const std::vector<GroupSummary>& groups, double ms_within,
                                      double df_within, const ComparisonOptions& options);

// Dunnett's distribution for m = lambda.size() comparisons on df error df (df =
// infinity allowed): P(max_i |T_i| >= c) (two-sided) or P(max_i T_i >= c) (one-sided),
// and the critical value c with that probability alpha.
double dunnett_upper(double c, const std::vector<double>& lambda, double df, bool two_sided);
double dunnett_critical(double alpha, const std::vector<double>& lambda, double df, bool two_sided);

ComparisonMethod parse_comparison_method(const std::string& name);  // "dunnett", "lsd", ...
std::string comparison_method_name(ComparisonMethod m);

}  // namespace mix::stats
