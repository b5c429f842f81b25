#pragma once
// One-way analysis of variance from raw observations or from per-group summary
// statistics, Welch's heteroscedastic ANOVA, and the Brown–Forsythe (median-centred
// Levene) test for equal variances. The table follows the report's layout (Tables
// 5.22–5.43): Between Groups, Within Groups, Total with SS, df, MS, F, P-value, F crit.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace mix::stats {

struct GroupSummary {
  std::string name;
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1 denominator)
  // The mean as offset + centred when it comes from centred values (mix::io::Table's
  // numeric columns keep offset + exact deviation). Differences of means are taken
  // between the centred parts, which keep the digits that `mean`, a double near the
  // offset, rounds away (1e12 + 0.1 - 1e12 is 0.0999755859375 in doubles). NaN: not
  // centred; `mean` is used.
  double offset = 0.0;
  double centred = std::numeric_limits<double>::quiet_NaN();
  // The centred mean as an exact fraction when the values are exact decimals (what
  // the CSV reader's centring gives): centred = units / (count * 10^decimals).
  // count 0: not known. Means and differences of means are then computed from the
  // fraction with one rounding, so that decimal data give decimal results (a mean of
  // 20.8 / 5 is 4.16, a difference 5.44 - 4.16 is 1.28).
  std::int64_t exact_units = 0;
  std::uint64_t exact_count = 0;
  int exact_decimals = 0;
  // Summary input: the SD as given, when it is an exact decimal sd_units / 10^sd_decimals
  // (sd_decimals -1: not known), computed with n (sd_population) or n - 1 in the
  // denominator. With those and exact means (exact_count 1), one_way_anova_summary's
  // sums of squares, mean squares and F are exact fractions rounded once (an SS of
  // 0.111777, not 0.11177700000000002).
  std::int64_t sd_units = 0;
  int sd_decimals = -1;
  bool sd_population = false;
};

// mean(b) - mean(a): from the exact fractions when both groups have them on the same
// offset and decimals (one rounding of the exact difference), else from the centred
// means (common_origin_means).
double difference_of_means(const std::vector<GroupSummary>& groups, const std::vector<double>& origin_means,
                           std::size_t b, std::size_t a);

// The group means on one origin, for differences between them: the centred means
// when every group has one on the same offset, else the means themselves.
std::vector<double> common_origin_means(const std::vector<GroupSummary>& groups);

enum class SdType { sample, population };

struct AnovaTable {
  std::vector<GroupSummary> groups;
  double ss_between = 0, ss_within = 0, ss_total = 0;
  double df_between = 0, df_within = 0, df_total = 0;
  double ms_between = 0, ms_within = 0;
  double f = 0, p = 1, f_crit = 0;
  double alpha = 0.05;
};

// Raw observations. `group[i]` in 0..names.size()-1 labels values[i]. The values may
// be deviations from `offset` (as the CSV reader centres them): sums of squares are
// shift invariant and the group means are reported as offset + mean deviation.
// Needs at least 2 groups, every group with at least 1 observation, N > k, and a
// within-group variance that is not zero (InputError otherwise). `decimals` >= 0 says
// that offset and values are decimals with at most that many digits after the point
// (mix::io::Column::decimals): the group means are then exact (GroupSummary::exact_*)
// where the values allow it; -1: unknown.
AnovaTable one_way_anova(std::span<const double> values, std::span<const std::uint32_t> group,
                         const std::vector<std::string>& names, double alpha = 0.05,
                         double offset = 0.0, int decimals = -1);
inline AnovaTable one_way_anova(const std::vector<double>& values, const std::vector<std::uint32_t>& group,
                                const std::vector<std::string>& names, double alpha = 0.05,
                                double offset = 0.0) {
  return one_way_anova(std::span<const double>(values), std::span<const std::uint32_t>(group), names, alpha,
                       offset);
}

// From summary statistics (mean, SD, n per group); `sd_type` says whether the SDs
// were computed with n - 1 (sample) or n (population, spreadsheets' STDEV.P).
AnovaTable one_way_anova_summary(std::vector<GroupSummary> groups, SdType sd_type,
                                 double alpha = 0.05);

// Converts a population SD (n denominator) into the sample SD.
double sample_sd_from_population(double sd_population, std::size_t n);

struct WelchAnova {
  double f = 0, df1 = 0, df2 = 0, p = 1;
};
// Welch (1951) one-way ANOVA for unequal variances; needs n >= 2 and sd > 0 per group.
WelchAnova welch_anova(const std::vector<GroupSummary>& groups);

struct VarianceTest {
  double f = 0, df1 = 0, df2 = 0, p = 1;
};
// Brown & Forsythe (1974): ANOVA on |x - median of the group|.
VarianceTest brown_forsythe(std::span<const double> values, std::span<const std::uint32_t> group,
                            std::size_t k);
inline VarianceTest brown_forsythe(const std::vector<double>& values, const std::vector<std::uint32_t>& group,
                                   std::size_t k) {
  return brown_forsythe(std::span<const double>(values), std::span<const std::uint32_t>(group), k);
}

// Per-group n, mean and sample SD from raw data (two-pass, compensated sums).
std::vector<GroupSummary> summarize_groups(std::span<const double> values,
                                           std::span<const std::uint32_t> group,
                                           const std::vector<std::string>& names, double offset = 0.0,
                                           int decimals = -1);
inline std::vector<GroupSummary> summarize_groups(const std::vector<double>& values,
                                                  const std::vector<std::uint32_t>& group,
                                                  const std::vector<std::string>& names, double offset = 0.0) {
  return summarize_groups(std::span<const double>(values), std::span<const std::uint32_t>(group), names, offset);
}

}  // namespace mix::stats
