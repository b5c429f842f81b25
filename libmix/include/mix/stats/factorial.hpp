#pragma once
// Factorial (two-way and n-way) analysis of variance with all interactions, for
// balanced and unbalanced data: Type I (sequential, as R's aov), Type II and Type III
// sums of squares (as car::Anova(type = 2 | 3) with sum-to-zero contrasts,
// options(contrasts = c("contr.sum", "contr.poly"))). The linear model is the
// dummy-coded design with contr.sum columns, fitted by column-pivoted Householder QR
// (Eigen) with one step of iterative refinement; every sum of squares is a difference
// of residual sums of squares of nested models (Searle 1987, ch. 4).
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mix/stats/tukey.hpp"

namespace mix::stats {

enum class SsType { type1 = 1, type2 = 2, type3 = 3 };

struct Factor {
  std::string name;
  std::vector<std::string> levels;
  std::vector<std::uint32_t> code;  // per observation, 0 .. levels.size() - 1
};

struct FactorialTerm {
  std::string name;                  // "mix", "mix:temperature_C"; Type III also "(Intercept)"
  std::vector<std::size_t> factors;  // indices into the factors (empty for the intercept)
  double df = 0, ss = 0, ms = 0, f = 0, p = 1;
};

struct FactorialAnova {
  SsType type = SsType::type1;
  std::vector<std::string> factors;
  std::vector<FactorialTerm> terms;  // R's order: main effects, then 2-way, ... interactions
  double df_residual = 0, ss_residual = 0, ms_residual = 0;
  std::size_t n = 0;
  bool balanced = false;             // every cell (combination of levels) has the same count
  std::size_t empty_cells = 0;
  double alpha = 0.05;
  // Per observation: fitted value (offset added back) and residual.
  std::vector<double> fitted, residuals;
};

struct FactorialOptions {
  SsType type = SsType::type1;
  bool interactions = true;  // false: main effects only (additive model)
  double alpha = 0.05;
};

// `values` may be deviations from `offset` (as the CSV reader centres them): sums of
// squares are computed from them; the intercept (Type III) and the fitted values
// add the offset back. InputError for fewer than 2 factors, a factor with fewer than
// 2 levels, codes out of range or lengths that differ, non-finite values, no
// residual degrees of freedom (no replicates), zero residual variance, and Type III
// with empty cells (aliased coefficients, as car refuses).
FactorialAnova factorial_anova(std::span<const double> values, const std::vector<Factor>& factors,
                               const FactorialOptions& options = {}, double offset = 0.0);

// Simple effects for two factors: for each level of factor `at`, Tukey–Kramer
// comparisons of the levels of factor `of` (their cell means) using the full model's
// residual MS and df (as emmeans' pairs(emmeans(fit, ~ of | at)), adjust = "tukey").
// `offset` and `decimals` as for one_way_anova: values that are exact decimals (the CSV
// reader's centred cells, at most `decimals` digits after the point) give exact-decimal
// cell means and differences (0.02, not 0.019999999999999997); -1: unknown.
struct SimpleEffect {
  std::string at_factor, at_level, of_factor;
  PairwiseResult tukey;
};
std::vector<SimpleEffect> simple_effects_tukey(std::span<const double> values, const std::vector<Factor>& factors,
                                               std::size_t of, std::size_t at, const FactorialAnova& model,
                                               double offset = 0.0, int decimals = -1);

std::string ss_type_name(SsType t);  // "I", "II", "III"

}  // namespace mix::stats
