#pragma once
// All-pairs comparisons after a one-way ANOVA: Tukey's HSD with the Tukey–Kramer
// standard error for unequal n (Tukey 1953; Kramer 1956), and Games–Howell (1976)
// for unequal variances. For each pair, in R's order and sign (TukeyHSD: "B-A" is
// mean(B) - mean(A) with B the later group): difference of means,
// simultaneous confidence interval, adjusted p-value from the studentized range.
#include <cstddef>
#include <string>
#include <vector>

#include "mix/stats/anova.hpp"
#include "mix/stats/cld.hpp"

namespace mix::stats {

enum class PairwiseMethod { tukey, games_howell };

struct PairComparison {
  std::size_t a = 0, b = 0;   // indices into the groups, a > b (as R); diff = mean[a] - mean[b]
  double diff = 0, se = 0;    // se of the studentized range statistic's denominator
  double lwr = 0, upr = 0;    // simultaneous (1 - alpha) interval for the difference
  double q = 0;               // |diff| / se
  double df = 0;              // error df (Tukey) or Welch df of the pair (Games–Howell)
  double p_adj = 1;
  bool significant = false;   // p_adj < alpha
};

struct PairwiseResult {
  PairwiseMethod method = PairwiseMethod::tukey;
  double alpha = 0.05;
  std::vector<GroupSummary> groups;
  std::vector<PairComparison> pairs;  // (1,0), (2,0), ..., (k-1,0), (2,1), ..., (k-1,k-2), as R
  double mse = 0, df_error = 0;       // Tukey only
  double q_crit = 0;                  // Tukey only: studentized range quantile
};

// Tukey–Kramer from group summaries and the ANOVA's within-groups MS and df.
PairwiseResult tukey_hsd(const std::vector<GroupSummary>& groups, double ms_within, double df_within,
                         double alpha = 0.05);
PairwiseResult tukey_hsd(const AnovaTable& anova);
// Games–Howell from group summaries (each needs n >= 2 and sd > 0).
PairwiseResult games_howell(const std::vector<GroupSummary>& groups, double alpha = 0.05);

std::string method_name(PairwiseMethod m);

// The compact letter display of the comparisons (cld.hpp): two groups share a letter
// exactly when their pair is not significant; 'a' marks the highest mean.
LetterDisplay compact_letter_display(const PairwiseResult& r);

}  // namespace mix::stats
