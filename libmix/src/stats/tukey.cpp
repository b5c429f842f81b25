#include "mix/stats/tukey.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"
#include "detail/parallel.hpp"  // libmix/src: implementation header, not installed

namespace mix::stats {
namespace {

double range_upper_tail(double q, double k, double df) {
  studentized_range_distribution dist(k, df);
  return cdf(boost::math::complement(dist, q));
}

// The critical value q(1 - alpha; k, df). For a tiny alpha with few degrees of freedom it
// lies beyond double precision (the upper tail falls as 1/q at df = 1): an error, never a
// NaN interval.
double range_quantile_upper(double alpha, double k, double df) {
  studentized_range_distribution dist(k, df);
  const double q = quantile(boost::math::complement(dist, alpha));
  if (!std::isfinite(q) || !(q > 0))
    throw NumericalError(fmt::format("the critical value of the studentized range for alpha = {} with {} groups and "
                                     "{} degrees of freedom is beyond double precision; use a larger alpha",
                                     alpha, k, df));
  return q;
}

void check(const std::vector<GroupSummary>& groups, double alpha) {
  if (!(alpha > 0 && alpha < 1))
    throw InputError(fmt::format("significance level alpha must be between 0 and 1, not {}", alpha));
  if (groups.size() < 2)
    throw InputError(fmt::format("pairwise comparisons need at least 2 groups, found {}", groups.size()));
  if (groups.size() > 200)
    throw InputError(fmt::format("pairwise comparisons support at most 200 groups, found {}", groups.size()));
  for (const auto& g : groups)
    if (g.n == 0) throw InputError(fmt::format("group '{}' has no observations", g.name));
}

}  // namespace

std::string method_name(PairwiseMethod m) { return m == PairwiseMethod::tukey ? "tukey" : "games-howell"; }

LetterDisplay compact_letter_display(const PairwiseResult& r) {
  const std::size_t k = r.groups.size();
  std::vector<std::vector<bool>> different(k, std::vector<bool>(k, false));
  for (const auto& p : r.pairs) different[p.a][p.b] = different[p.b][p.a] = p.significant;
  return compact_letter_display(different, common_origin_means(r.groups));  // ranked on the centred means
}

PairwiseResult tukey_hsd(const std::vector<GroupSummary>& groups, double ms_within, double df_within,
                         double alpha) {
  check(groups, alpha);
  if (!(ms_within > 0) || !std::isfinite(ms_within))
    throw InputError("Tukey HSD needs a positive within-groups mean square (zero variance within groups)");
  if (!(df_within >= 1)) throw InputError("Tukey HSD needs at least 1 error degree of freedom");
  PairwiseResult r;
  r.method = PairwiseMethod::tukey;
  r.alpha = alpha;
  r.groups = groups;
  r.mse = ms_within;
  r.df_error = df_within;
  const double k = double(groups.size());
  const std::vector<double> mean = common_origin_means(groups);  // centred: differences keep their digits
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      PairComparison c;
      c.a = b;  // R's TukeyHSD: "B-A" = mean(B) - mean(A), B the later level
      c.b = a;
      c.diff = difference_of_means(groups, mean, b, a);
      // Tukey–Kramer: se = sqrt(MSE/2 (1/n_a + 1/n_b)).
      c.se = std::sqrt(0.5 * ms_within * (1.0 / double(groups[a].n) + 1.0 / double(groups[b].n)));
      c.q = std::fabs(c.diff) / c.se;
      c.df = df_within;
      r.pairs.push_back(c);
    }
  // The p-values (about 3.5 us each): with many pairs, in tasks of 32 on two threads;
  // each is computed alone, so the results do not depend on that.
  const studentized_range_distribution dist(k, df_within);  // its table built once, then shared read-only
  constexpr std::size_t per_task = 32;
  auto p_values = [&](std::size_t task) {
    for (std::size_t i = task * per_task; i < std::min(r.pairs.size(), (task + 1) * per_task); ++i)
      r.pairs[i].p_adj = cdf(boost::math::complement(dist, r.pairs[i].q));
  };
  const std::size_t tasks = (r.pairs.size() + per_task - 1) / per_task;
  if (tasks > 1) mix::detail::parallel_tasks(tasks, p_values);
  else if (tasks == 1) p_values(0);
  r.q_crit = range_quantile_upper(alpha, k, df_within);
  for (auto& c : r.pairs) {
    c.lwr = c.diff - r.q_crit * c.se;
    c.upr = c.diff + r.q_crit * c.se;
    c.significant = c.p_adj < alpha;
  }
  return r;
}

PairwiseResult tukey_hsd(const AnovaTable& anova) {
  return tukey_hsd(anova.groups, anova.ms_within, anova.df_within, anova.alpha);
}

PairwiseResult games_howell(const std::vector<GroupSummary>& groups, double alpha) {
  check(groups, alpha);
  for (const auto& g : groups) {
    if (g.n < 2)
      throw InputError(fmt::format("Games-Howell: group '{}' has {} observation; it needs at least 2", g.name, g.n));
    if (!(g.sd > 0)) throw InputError(fmt::format("Games-Howell: group '{}' has zero variance", g.name));
  }
  PairwiseResult r;
  r.method = PairwiseMethod::games_howell;
  r.alpha = alpha;
  r.groups = groups;
  const double k = double(groups.size());
  const std::vector<double> mean = common_origin_means(groups);  // centred: differences keep their digits
  for (std::size_t a = 0; a < groups.size(); ++a)
    for (std::size_t b = a + 1; b < groups.size(); ++b) {
      // Standard errors of the means, and their squares relative to the larger one, so
      // that neither se nor df overflows or underflows for SDs far from 1.
      const double ea = groups[a].sd / std::sqrt(double(groups[a].n));
      const double eb = groups[b].sd / std::sqrt(double(groups[b].n));
      const double big = std::max(ea, eb);
      const double va = (ea / big) * (ea / big), vb = (eb / big) * (eb / big);
      PairComparison c;
      c.a = b;  // R's TukeyHSD: "B-A" = mean(B) - mean(A), B the later level
      c.b = a;
      c.diff = difference_of_means(groups, mean, b, a);
      c.se = std::sqrt(0.5) * std::hypot(ea, eb);
      // Welch–Satterthwaite df of the pair (scale-free: va, vb relative).
      c.df = (va + vb) * (va + vb) / (va * va / double(groups[a].n - 1) + vb * vb / double(groups[b].n - 1));
      if (!std::isfinite(c.diff) || !(c.se > 0) || !std::isfinite(c.se) || !std::isfinite(c.df))
        throw NumericalError(fmt::format("Games-Howell: pair '{}' - '{}': the difference or its standard error is "
                                         "beyond double precision; rescale the data, e.g. to other units",
                                         groups[a].name, groups[b].name));
      c.q = std::fabs(c.diff) / c.se;
      c.p_adj = range_upper_tail(c.q, k, c.df);
      const double qc = range_quantile_upper(alpha, k, c.df);
      c.lwr = c.diff - qc * c.se;
      c.upr = c.diff + qc * c.se;
      c.significant = c.p_adj < alpha;
      r.pairs.push_back(c);
    }
  return r;
}

}  // namespace mix::stats
