#include "mix/stats/anova.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <span>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"
#include "detail/memory.hpp"  // libmix/src: implementation headers, not installed
#include "detail/parallel.hpp"

namespace mix::stats {
namespace {

__extension__ typedef __int128 int128;

int128 gcd128(int128 a, int128 b) {
  if (a < 0) a = -a;
  if (b < 0) b = -b;
  while (b != 0) {
    const int128 t = a % b;
    a = b;
    b = t;
  }
  return a;
}

// num / den with one rounding, when the reduced fraction's terms are exact doubles.
std::optional<double> exact_ratio(int128 num, int128 den) {
  if (den <= 0) return std::nullopt;
  const int128 limit = int128(1) << 53;
  if ((num < 0 ? -num : num) >= limit || den >= limit) {
    const int128 g = gcd128(num, den);
    if (g > 1) {
      num /= g;
      den /= g;
    }
    if ((num < 0 ? -num : num) >= limit || den >= limit) return std::nullopt;
  }
  return static_cast<double>(num) / static_cast<double>(den);
}

// Neumaier's compensated sum: the sums of squares of ill-conditioned data (NIST
// SmLs07–09) need more than a plain double accumulation gives.
struct Sum {
  double s = 0, c = 0;
  void add(double x) {
    double t = s + x;
    if (std::fabs(s) >= std::fabs(x)) c += (s - t) + x;
    else c += (x - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

void check_alpha(double alpha) {
  if (!(alpha > 0 && alpha < 1))
    throw InputError(fmt::format("significance level alpha must be between 0 and 1, not {}", alpha));
}

// `spread_within` / `spread_between`: whether any observation differs from its group
// mean / any group mean from another, so that sums of squares of exactly zero can be
// told from ones that underflowed.
void finish(AnovaTable& t, bool spread_within, bool spread_between) {
  const double k = static_cast<double>(t.groups.size());
  double n = 0;
  for (const auto& g : t.groups) n += static_cast<double>(g.n);
  t.df_between = k - 1;
  t.df_within = n - k;
  t.df_total = n - 1;
  if (!std::isfinite(t.ss_between) || !std::isfinite(t.ss_within))
    throw NumericalError("the sums of squares overflow double precision (values or differences beyond about "
                         "1e150): rescale the data, e.g. to other units");
  if ((spread_within && !(t.ss_within > 0)) || (spread_between && !(t.ss_between > 0)))
    throw NumericalError("the sums of squares underflow double precision (differences below about 1e-150): "
                         "rescale the data, e.g. to other units");
  t.ss_total = t.ss_between + t.ss_within;
  t.ms_between = t.ss_between / t.df_between;
  t.ms_within = t.ss_within / t.df_within;
  if (!(t.ms_within > 0)) {
    bool all_equal = t.ss_between == 0;
    throw InputError(all_equal
                         ? std::string("every observation is identical: zero variance, no F test possible")
                         : std::string("zero variance within every group: the F ratio is infinite; "
                                       "check for duplicated or constant data"));
  }
  t.f = t.ms_between / t.ms_within;
  t.p = fisher_f_upper(t.f, t.df_between, t.df_within);
  t.f_crit = fisher_f_critical(t.alpha, t.df_between, t.df_within);
}

void check_groups(const std::vector<GroupSummary>& groups) {
  if (groups.size() < 2)
    throw InputError(fmt::format("ANOVA needs at least 2 groups, found {}", groups.size()));
  std::size_t n = 0;
  for (const auto& g : groups) {
    if (g.n == 0) throw InputError(fmt::format("group '{}' has no observations", g.name));
    n += g.n;
  }
  // A group of one adds nothing to the within-groups SS but still has a mean (as R's
  // aov): refused only when no group has two observations.
  if (n <= groups.size())
    throw InputError(fmt::format(
        "ANOVA needs more observations ({}) than groups ({}): every group has a single "
        "observation, so there is no within-group variance (at least one group needs 2)",
        n, groups.size()));
}

}  // namespace

namespace {

// Per-group count, mean and sum of squared deviations of (centred) values: two
// passes, the second refining the mean by the mean residual.
struct GroupMoments {
  std::vector<std::size_t> n;
  std::vector<double> mean, ss;
  std::vector<double> sum;  // n * mean: the group's sum of (centred) values, refined
  bool spread = false;  // some observation differs from its group mean
  // Exact decimals: every value is units / 10^decimals with whole units (|units| < 2^53);
  // units[g] is the group's exact sum of them.
  bool exact = false;
  int decimals = 0;
  std::vector<int128> units;
};

constexpr double kExactLimit = 9007199254740992.0;  // 2^53: integers a double holds exactly

double pow10(int d) {
  double p = 1;
  for (int i = 0; i < d; ++i) p *= 10;  // exact up to 10^22
  return p;
}

// Two passes over the rows; a large input (2^20 rows or more) in two fixed halves on two
// threads, each with its own sums, added in order (the same on one thread).
GroupMoments group_moments(std::span<const double> values, std::span<const std::uint32_t> group,
                           std::size_t k, int decimals = -1) {
  if (values.size() != group.size()) throw InputError("values and group labels differ in length");
  GroupMoments m;
  m.n.assign(k, 0);
  m.mean.assign(k, 0.0);
  m.ss.assign(k, 0.0);
  m.exact = decimals >= 0 && decimals <= 22;
  m.decimals = m.exact ? decimals : 0;
  m.units.assign(k, 0);
  const double p = pow10(m.decimals);
  const std::size_t parts = values.size() >= (std::size_t(1) << 20) ? 2 : 1;
  const std::size_t part_rows = (values.size() + parts - 1) / std::max<std::size_t>(parts, 1);
  struct Part {
    std::vector<Sum> sum, dev, sq;
    std::vector<std::size_t> n;
    std::vector<int128> units;
    bool exact = true, spread = false;
    std::size_t bad = SIZE_MAX;  // the first row out of range or not finite
  };
  std::vector<Part> part(parts);
  auto pass1 = [&](std::size_t h) {
    Part& q = part[h];
    q.sum.assign(k, {});
    q.n.assign(k, 0);
    q.units.assign(k, 0);
    q.exact = m.exact;
    for (std::size_t i = h * part_rows; i < std::min(values.size(), (h + 1) * part_rows); ++i) {
      if (group[i] >= k || !std::isfinite(values[i])) {
        q.bad = i;
        return;
      }
      q.sum[group[i]].add(values[i]);
      ++q.n[group[i]];
      if (q.exact) {
        // The value is the rounded units / 10^d exactly when that one rounding gives it back.
        // Round to the nearest whole number by adding and removing 1.5 * 2^52 (exact for
        // |x| < 2^51, where nearbyint is a library call without SSE4.1).
        const double x = values[i] * p;
        const double u = (x + 0x1.8p52) - 0x1.8p52;
        if (std::fabs(x) < 0x1p51 && u / p == values[i]) q.units[group[i]] += static_cast<std::int64_t>(u);
        else q.exact = false;
      }
    }
  };
  if (parts > 1) mix::detail::parallel_tasks(parts, pass1);
  else if (parts == 1) pass1(0);
  for (const auto& q : part)
    if (q.bad != SIZE_MAX) {
      if (group[q.bad] >= k) throw InputError("group label out of range");
      throw InputError(fmt::format("observation {} is not a finite number", q.bad + 1));
    }
  std::vector<Sum> sum = parts == 1 ? std::move(part[0].sum) : std::vector<Sum>(k);
  if (parts > 1)
    for (std::size_t g = 0; g < k; ++g)
      for (const auto& q : part) {
        sum[g].add(q.sum[g].s);
        sum[g].add(q.sum[g].c);
      }
  for (const auto& q : part) {
    m.exact = m.exact && q.exact;
    for (std::size_t g = 0; g < k; ++g) {
      m.n[g] += q.n[g];
      m.units[g] += q.units[g];
    }
  }
  for (std::size_t g = 0; g < k; ++g) m.mean[g] = m.n[g] ? sum[g].value() / double(m.n[g]) : 0.0;
  auto pass2 = [&](std::size_t h) {
    Part& q = part[h];
    q.dev.assign(k, {});
    q.sq.assign(k, {});
    for (std::size_t i = h * part_rows; i < std::min(values.size(), (h + 1) * part_rows); ++i) {
      const double d = values[i] - m.mean[group[i]];
      if (d != 0) q.spread = true;
      q.dev[group[i]].add(d);
      q.sq[group[i]].add(d * d);
    }
  };
  if (parts > 1) mix::detail::parallel_tasks(parts, pass2);
  else if (parts == 1) pass2(0);
  std::vector<Sum> dev = parts == 1 ? std::move(part[0].dev) : std::vector<Sum>(k);
  std::vector<Sum> sq = parts == 1 ? std::move(part[0].sq) : std::vector<Sum>(k);
  if (parts > 1)
    for (std::size_t g = 0; g < k; ++g)
      for (const auto& q : part) {
        dev[g].add(q.dev[g].s);
        dev[g].add(q.dev[g].c);
        sq[g].add(q.sq[g].s);
        sq[g].add(q.sq[g].c);
      }
  for (const auto& q : part) m.spread = m.spread || q.spread;
  m.sum.assign(k, 0.0);
  for (std::size_t g = 0; g < k; ++g) {
    if (!m.n[g]) continue;
    const double corr = dev[g].value() / double(m.n[g]);
    m.sum[g] = sum[g].value() + dev[g].value();
    m.mean[g] += corr;
    m.ss[g] = std::max(0.0, sq[g].value() - dev[g].value() * corr);
  }
  return m;
}

std::vector<GroupSummary> summaries(const GroupMoments& m, const std::vector<std::string>& names,
                                    double offset) {
  std::vector<GroupSummary> out(names.size());
  // Exact decimals: the offset is whole units too (the reader's first cell).
  const double p = pow10(m.decimals);
  const double offset_units = std::nearbyint(offset * p);
  const bool exact = m.exact && std::fabs(offset_units) < kExactLimit && offset_units / p == offset;
  for (std::size_t g = 0; g < names.size(); ++g) {
    out[g].name = names[g];
    out[g].n = m.n[g];
    // (offset n + sum) / n, one rounding: exact decimals give the decimal mean (20.8 / 5 is
    // 4.16, where 4.1 + 0.3 / 5 is 4.159999999999999).
    const double n = double(m.n[g]);
    const double approx = (offset * n + m.sum[g]) / n;
    out[g].mean = offset == 0 || !std::isfinite(approx) || m.n[g] == 0 ? offset + m.mean[g] : approx;
    out[g].offset = offset;
    out[g].centred = m.mean[g];
    out[g].sd = m.n[g] > 1 ? std::sqrt(m.ss[g] / double(m.n[g] - 1)) : 0.0;
    if (exact && m.n[g] > 0) {
      // The exact sum as a fraction: (offset_units n + units) / (n 10^d), rounded once.
      const int128 den = int128(m.n[g]) * static_cast<int128>(p);
      if (const auto mean = exact_ratio(static_cast<int128>(offset_units) * int128(m.n[g]) + m.units[g], den))
        out[g].mean = *mean;
      const int128 lim = int128(std::numeric_limits<std::int64_t>::max());
      if (m.units[g] <= lim && m.units[g] >= -lim) {
        out[g].exact_units = static_cast<std::int64_t>(m.units[g]);
        out[g].exact_count = m.n[g];
        out[g].exact_decimals = m.decimals;
      }
    }
  }
  return out;
}

}  // namespace

double difference_of_means(const std::vector<GroupSummary>& groups, const std::vector<double>& origin_means,
                           std::size_t b, std::size_t a) {
  const GroupSummary& gb = groups[b];
  const GroupSummary& ga = groups[a];
  if (gb.exact_count && ga.exact_count && gb.exact_decimals == ga.exact_decimals && gb.offset == ga.offset &&
      gb.exact_decimals >= 0 && gb.exact_decimals <= 18) {
    // u_b / c_b - u_a / c_a = (u_b c_a - u_a c_b) / (c_a c_b 10^d), rounded once.
    int128 x, y, num, den;
    if (!__builtin_mul_overflow(int128(gb.exact_units), int128(ga.exact_count), &x) &&
        !__builtin_mul_overflow(int128(ga.exact_units), int128(gb.exact_count), &y) &&
        !__builtin_sub_overflow(x, y, &num) &&
        !__builtin_mul_overflow(int128(ga.exact_count) * int128(gb.exact_count),
                                static_cast<int128>(pow10(gb.exact_decimals)), &den))
      if (const auto d = exact_ratio(num, den)) return *d;
  }
  return origin_means[b] - origin_means[a];
}

std::vector<double> common_origin_means(const std::vector<GroupSummary>& groups) {
  bool centred = !groups.empty();
  for (const auto& g : groups)
    centred = centred && std::isfinite(g.centred) && g.offset == groups.front().offset;
  std::vector<double> m;
  m.reserve(groups.size());
  for (const auto& g : groups) m.push_back(centred ? g.centred : g.mean);
  return m;
}

std::vector<GroupSummary> summarize_groups(std::span<const double> values,
                                           std::span<const std::uint32_t> group,
                                           const std::vector<std::string>& names, double offset, int decimals) {
  return summaries(group_moments(values, group, names.size(), decimals), names, offset);
}

AnovaTable one_way_anova(std::span<const double> values, std::span<const std::uint32_t> group,
                         const std::vector<std::string>& names, double alpha, double offset, int decimals) {
  check_alpha(alpha);
  const std::size_t k = names.size();
  const GroupMoments m = group_moments(values, group, k, decimals);
  AnovaTable t;
  t.alpha = alpha;
  t.groups = summaries(m, names, offset);
  check_groups(t.groups);
  // Grand mean from the refined group means (centred), refined once more.
  Sum total_sum, within;
  double n_total = 0;
  for (std::size_t g = 0; g < k; ++g) {
    total_sum.add(double(m.n[g]) * m.mean[g]);
    n_total += double(m.n[g]);
    within.add(m.ss[g]);
  }
  double grand = total_sum.value() / n_total;
  Sum grand_corr;
  for (std::size_t g = 0; g < k; ++g) grand_corr.add(double(m.n[g]) * (m.mean[g] - grand));
  grand += grand_corr.value() / n_total;
  Sum between;
  for (std::size_t g = 0; g < k; ++g) {
    const double d = m.mean[g] - grand;
    between.add(double(m.n[g]) * d * d);
  }
  t.ss_between = between.value();
  t.ss_within = within.value();
  bool means_differ = false;
  for (std::size_t g = 1; g < k; ++g) means_differ = means_differ || m.mean[g] != m.mean[0];
  finish(t, m.spread, means_differ);
  return t;
}

namespace {

// A fraction of 128-bit integers (den > 0).
struct Fraction128 {
  int128 num = 0, den = 1;
};

bool mul128(int128 a, int128 b, int128& out) { return !__builtin_mul_overflow(a, b, &out); }
bool add128(int128 a, int128 b, int128& out) { return !__builtin_add_overflow(a, b, &out); }

int128 pow10_128(int d) {
  int128 p = 1;
  for (int i = 0; i < d; ++i) p *= 10;
  return p;
}

// The between- and within-groups sums of squares of summary groups as exact fractions,
// when every mean is an exact decimal on one offset (exact_count 1) and every SD an exact
// decimal (sd_decimals >= 0); nullopt otherwise, or when a term passes 128 bits.
// With means M_g / 10^d (centred units) and SDs S_g / 10^e_g:
//   SS_between = (N sum n M^2 - (sum n M)^2) / (N 10^2d),
//   SS_within  = sum w S^2 / 10^(2 e_g), w = n - 1 (sample SD) or n (population SD).
std::optional<std::pair<Fraction128, Fraction128>> exact_summary_sums(const std::vector<GroupSummary>& groups) {
  if (groups.empty()) return std::nullopt;
  const int d = groups.front().exact_decimals;
  int e = 0;
  for (const auto& g : groups) {
    if (g.exact_count != 1 || g.exact_decimals != d || g.offset != groups.front().offset || g.sd_decimals < 0 ||
        g.sd_decimals > 18 || g.sd_units < 0)
      return std::nullopt;
    e = std::max(e, g.sd_decimals);
  }
  if (d < 0 || d > 18) return std::nullopt;
  int128 n_total = 0, s1 = 0, s2 = 0, within = 0;
  for (const auto& g : groups) {
    const int128 n = static_cast<int128>(g.n), m = g.exact_units;
    int128 nm, nmm, s, ws;
    if (!mul128(n, m, nm) || !mul128(nm, m, nmm) || !add128(s1, nm, s1) || !add128(s2, nmm, s2) ||
        !add128(n_total, n, n_total))
      return std::nullopt;
    const int128 w = g.sd_population ? n : n - 1;
    if (!mul128(static_cast<int128>(g.sd_units), pow10_128(e - g.sd_decimals), s) || !mul128(s, s, ws) ||
        !mul128(ws, w, ws) || !add128(within, ws, within))
      return std::nullopt;
  }
  int128 a, b, num, den;
  if (!mul128(n_total, s2, a) || !mul128(s1, s1, b) || __builtin_sub_overflow(a, b, &num) ||
      !mul128(n_total, pow10_128(2 * d), den) || num < 0)
    return std::nullopt;
  if (2 * e > 36) return std::nullopt;
  return std::pair{Fraction128{num, den}, Fraction128{within, pow10_128(2 * e)}};
}

// The table's sums of squares, mean squares and F from the exact fractions, each
// rounded once where its reduced terms fit (else the value computed in doubles stays).
void exact_summary_table(AnovaTable& t, const Fraction128& between, const Fraction128& within) {
  const int128 k1 = static_cast<int128>(t.df_between), nk = static_cast<int128>(t.df_within);
  int128 n1, d1, n2, d2;
  if (mul128(between.den, k1, d1))
    if (const auto v = exact_ratio(between.num, d1)) t.ms_between = *v;
  if (mul128(within.den, nk, d2))
    if (const auto v = exact_ratio(within.num, d2)) t.ms_within = *v;
  // SS total = b/B + w/W = (b W + w B) / (B W).
  if (mul128(between.num, within.den, n1) && mul128(within.num, between.den, n2) && add128(n1, n2, n1) &&
      mul128(between.den, within.den, d1))
    if (const auto v = exact_ratio(n1, d1)) t.ss_total = *v;
  // F = (b / (B (k - 1))) / (w / (W (N - k))) = b W (N - k) / (B (k - 1) w).
  if (within.num > 0 && mul128(between.num, within.den, n1) && mul128(n1, nk, n1) &&
      mul128(between.den, k1, d1) && mul128(d1, within.num, d1))
    if (const auto v = exact_ratio(n1, d1)) {
      t.f = *v;
      t.p = fisher_f_upper(t.f, t.df_between, t.df_within);
    }
}

}  // namespace

double sample_sd_from_population(double sd_population, std::size_t n) {
  if (n < 2) return 0.0;
  return sd_population * std::sqrt(double(n) / double(n - 1));
}

AnovaTable one_way_anova_summary(std::vector<GroupSummary> groups, SdType sd_type, double alpha) {
  check_alpha(alpha);
  check_groups(groups);
  for (auto& g : groups) {
    if (!std::isfinite(g.mean)) throw InputError(fmt::format("group '{}': mean is not a finite number", g.name));
    if (!std::isfinite(g.sd) || g.sd < 0)
      throw InputError(fmt::format("group '{}': standard deviation must be finite and >= 0, not {}", g.name, g.sd));
    // checked before the population SD is converted, which maps n = 1 to 0
    if (g.n == 1 && g.sd != 0)
      throw InputError(fmt::format("group '{}': a single observation cannot have a standard deviation", g.name));
    if (sd_type == SdType::population) {
      g.sd = sample_sd_from_population(g.sd, g.n);
      g.sd_population = true;
    }
  }
  AnovaTable t;
  t.alpha = alpha;
  t.groups = groups;
  // Means on one origin (centred when they were read centred): the between-groups SS
  // is shift invariant, and differences of centred means keep their digits.
  const std::vector<double> mean = common_origin_means(groups);
  double n_total = 0;
  Sum weighted;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    n_total += double(groups[i].n);
    weighted.add(double(groups[i].n) * mean[i]);
  }
  const double grand = weighted.value() / n_total;
  Sum between, within;
  bool spread = false, means_differ = false;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const auto& g = groups[i];
    const double d = mean[i] - grand;
    between.add(double(g.n) * d * d);
    within.add(double(g.n - 1) * g.sd * g.sd);
    spread = spread || (g.n > 1 && g.sd > 0);
    means_differ = means_differ || mean[i] != mean.front();
  }
  t.ss_between = between.value();
  t.ss_within = within.value();
  const auto exact = exact_summary_sums(t.groups);
  if (exact) {
    if (const auto v = exact_ratio(exact->first.num, exact->first.den)) t.ss_between = *v;
    if (const auto v = exact_ratio(exact->second.num, exact->second.den)) t.ss_within = *v;
  }
  finish(t, spread, means_differ);
  if (exact) exact_summary_table(t, exact->first, exact->second);
  return t;
}

WelchAnova welch_anova(const std::vector<GroupSummary>& groups) {
  check_groups(groups);
  // Welch (1951): weights w_i = n_i / s_i^2.
  const double k = double(groups.size());
  const std::vector<double> mean = common_origin_means(groups);  // shift invariant: centred when known
  Sum sw, swm;
  std::vector<double> w;
  for (const auto& g : groups) {
    if (g.n < 2) throw InputError(fmt::format("Welch's ANOVA: group '{}' has {} observation(s); it needs at least 2", g.name, g.n));
    if (!(g.sd > 0)) throw InputError(fmt::format("Welch's ANOVA: group '{}' has zero variance", g.name));
    w.push_back(double(g.n) / (g.sd * g.sd));
    sw.add(w.back());
    swm.add(w.back() * mean[w.size() - 1]);
  }
  const double W = sw.value();
  const double mw = swm.value() / W;
  Sum a, lam;
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const double d = mean[i] - mw;
    a.add(w[i] * d * d);
    const double h = 1 - w[i] / W;
    lam.add(h * h / double(groups[i].n - 1));
  }
  const double lambda = lam.value();
  WelchAnova r;
  r.df1 = k - 1;
  r.df2 = (k * k - 1) / (3 * lambda);
  r.f = (a.value() / (k - 1)) / (1 + 2 * (k - 2) * lambda / (k * k - 1));
  if (!std::isfinite(r.f) || !std::isfinite(r.df2))
    throw NumericalError("Welch's ANOVA: the weights n / s^2 or the F ratio are beyond double precision; rescale "
                         "the data, e.g. to other units");
  r.p = fisher_f_upper(r.f, r.df1, r.df2);
  return r;
}

namespace {

// The median of v (the mean of the two middle values for an even count); v is reordered.
// A large group is first narrowed to the values between two order statistics of a
// fixed sample of it (every s-th value) that bracket the median: one pass that counts
// the values below, then nth_element on the few in between. The result is the same
// order statistic as nth_element on all of v; when the bracket misses, that is done.
constexpr std::size_t kMedianSample = 4096;  // values sampled from a group of 16384 or more

double median_of(std::span<double> v) {
  const std::size_t n = v.size(), m = n / 2;
  if (n >= 16384) {
    // The sample median's rank spread is about sqrt(S)/2 = 32: the bracket is 5 of those
    // each side (it misses about once in 10^6 groups) and holds about 8 % of the values.
    constexpr std::size_t S = kMedianSample, margin = 160;
    std::vector<double> sample(S);
    const std::size_t stride = n / S;
    for (std::size_t i = 0; i < S; ++i) sample[i] = v[i * stride];
    const auto lo_at = sample.begin() + static_cast<std::ptrdiff_t>(S / 2 - margin);
    const auto hi_at = sample.begin() + static_cast<std::ptrdiff_t>(S / 2 + margin);
    std::nth_element(sample.begin(), lo_at, sample.end());
    std::nth_element(lo_at + 1, hi_at, sample.end());
    const double lo = *lo_at, hi = *hi_at;
    std::size_t below = 0, kept = 0;
    double max_below = -std::numeric_limits<double>::infinity();
    std::unique_ptr<double[]> buf(new double[n]);  // not zero-filled: only [0, kept) is read
    for (double x : v) {  // branch-free: every value is stored, the count moves on when kept
      const bool under = x < lo;
      below += under;
      max_below = under ? std::max(max_below, x) : max_below;
      buf[kept] = x;
      kept += !under && x <= hi;
    }
    const std::span<double> mid(buf.get(), kept);
    // The wanted order statistics m (and m - 1) lie in mid when below <= m - 1 (or m) < below + |mid|.
    const bool even = n % 2 == 0;
    if (below <= m && m < below + mid.size() && !(even && m == below && !(below > 0))) {
      const std::size_t k = m - below;
      std::nth_element(mid.begin(), mid.begin() + static_cast<std::ptrdiff_t>(k), mid.end());
      double med = mid[k];
      if (even) {
        const double prev = k > 0 ? *std::max_element(mid.begin(), mid.begin() + static_cast<std::ptrdiff_t>(k))
                                  : max_below;
        med = 0.5 * (med + prev);
      }
      return med;
    }
  }
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  double med = v[m];
  if (n % 2 == 0) med = 0.5 * (med + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
  return med;
}

}  // namespace

VarianceTest brown_forsythe(std::span<const double> values, std::span<const std::uint32_t> group,
                            std::size_t k) {
  if (values.size() != group.size()) throw InputError("values and group labels differ in length");
  // The values sorted by group into one array (a counting sort that keeps the input
  // order within each group), so that each group's median is an nth_element of its
  // slice; one allocation instead of one vector per group.
  // Large inputs: the rows in 16 stretches, counted per group, each then written from
  // where the earlier stretches' values of each group end, on two threads (the same
  // array either way).
  const std::size_t parts = values.size() >= (std::size_t(1) << 20) ? 16 : 1;
  const std::size_t part_rows = (values.size() + parts - 1) / parts;
  std::vector<std::size_t> at(parts * k, 0);  // at[p * k + g]: the count, then where stretch p writes group g
  for (std::size_t p = 0; p < parts; ++p) {
    std::size_t* c = &at[p * k];
    for (std::size_t i = p * part_rows; i < std::min(values.size(), (p + 1) * part_rows); ++i) {
      if (group[i] >= k) throw InputError("group label out of range");
      ++c[group[i]];
    }
  }
  std::vector<std::size_t> start(k + 1, 0);
  for (std::size_t g = 0; g < k; ++g) {
    start[g + 1] = start[g];
    for (std::size_t p = 0; p < parts; ++p) start[g + 1] += at[p * k + g];
  }
  std::unique_ptr<double[]> sorted(new double[values.size()]);  // not zero-filled: every slot is written
  mix::detail::advise_huge_pages(sorted.get(), values.size() * sizeof(double));
  {
    for (std::size_t g = 0; g < k; ++g) {
      std::size_t pos = start[g];
      for (std::size_t p = 0; p < parts; ++p) {
        const std::size_t n = at[p * k + g];
        at[p * k + g] = pos;
        pos += n;
      }
    }
    auto scatter = [&](std::size_t p) {
      std::size_t* c = &at[p * k];
      for (std::size_t i = p * part_rows; i < std::min(values.size(), (p + 1) * part_rows); ++i)
        sorted[c[group[i]]++] = values[i];
    };
    if (parts > 1) mix::detail::parallel_tasks(parts, scatter);
    else scatter(0);
  }
  std::vector<std::span<double>> by(k);
  for (std::size_t g = 0; g < k; ++g) by[g] = std::span<double>(sorted.get() + start[g], start[g + 1] - start[g]);
  // Per group: median, then n, mean and SS of |x - median|; the ANOVA of those
  // absolute deviations is the test.
  AnovaTable t;
  t.alpha = 0.05;
  t.groups.resize(k);
  Sum weighted;
  double n_total = 0;
  std::vector<double> mean(k, 0.0);
  Sum within;
  std::vector<double> ss_of(k, 0.0);
  // Each group on its own (its median, mean and SS of |x - median|): with many
  // observations the groups are shared between two threads; the sums below run in
  // group order, so the result does not depend on that.
  auto one_group = [&](std::size_t g) {
    auto& v = by[g];
    if (v.empty()) return;
    const double med = median_of(v);
    if (v.size() >= 16384) {
      // One pass: a = |x - median| summed as a - c and (a - c)^2, with c the mean a of
      // the values median_of sampled (v is still in input order): c is near the mean of a,
      // so the shifted sum of squares does not cancel; mean = c + S1/n, SS = S2 - S1^2/n.
      // Four compensated sums of each side by side (every fourth value each), so that
      // their dependency chains overlap; a large group only, so that small data keep
      // their bits.
      const std::size_t stride = v.size() / kMedianSample;
      double c = 0;
      for (std::size_t i = 0; i < kMedianSample; ++i) c += std::fabs(v[i * stride] - med);
      c /= double(kMedianSample);
      Sum s4[4], q4[4];
      const std::size_t n4 = v.size() / 4 * 4;
      for (std::size_t i = 0; i < n4; i += 4)
        for (std::size_t l = 0; l < 4; ++l) {
          const double d = std::fabs(v[i + l] - med) - c;
          s4[l].add(d);
          q4[l].add(d * d);
        }
      for (std::size_t i = n4; i < v.size(); ++i) {
        const double d = std::fabs(v[i] - med) - c;
        s4[i - n4].add(d);
        q4[i - n4].add(d * d);
      }
      Sum s, ss;
      for (std::size_t l = 0; l < 4; ++l) {
        s.add(s4[l].s);
        s.add(s4[l].c);
        ss.add(q4[l].s);
        ss.add(q4[l].c);
      }
      const double nn = double(v.size()), s1 = s.value();
      mean[g] = c + s1 / nn;
      ss_of[g] = std::max(0.0, ss.value() - s1 * (s1 / nn));
      return;
    }
    Sum s;
    for (double& x : v) {
      x = std::fabs(x - med);
      s.add(x);
    }
    mean[g] = s.value() / double(v.size());
    Sum ss;
    for (double x : v) ss.add((x - mean[g]) * (x - mean[g]));
    ss_of[g] = ss.value();
  };
  // Large inputs: the groups on two threads, each taking the next group.
  if (values.size() >= (std::size_t(1) << 20)) mix::detail::parallel_tasks(k, one_group);
  else
    for (std::size_t g = 0; g < k; ++g) one_group(g);
  for (std::size_t g = 0; g < k; ++g) {
    t.groups[g].n = by[g].size();
    if (by[g].empty()) continue;
    within.add(ss_of[g]);
    weighted.add(double(by[g].size()) * mean[g]);
    n_total += double(by[g].size());
  }
  VarianceTest r;
  const double grand = weighted.value() / n_total;
  Sum between;
  for (std::size_t g = 0; g < k; ++g) between.add(double(by[g].size()) * (mean[g] - grand) * (mean[g] - grand));
  t.ss_between = between.value();
  t.ss_within = within.value();
  try {
    check_groups(t.groups);
    finish(t, false, false);
    r.f = t.f;
    r.df1 = t.df_between;
    r.df2 = t.df_within;
    r.p = t.p;
  } catch (const Error&) {
    // Absolute deviations all zero (or beyond double range) (e.g. two observations per group symmetric
    // about the median): the test is undefined; report no evidence.
    r.f = std::numeric_limits<double>::quiet_NaN();
    r.p = std::numeric_limits<double>::quiet_NaN();
  }
  return r;
}

}  // namespace mix::stats
