#include <catch2/catch.hpp>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/stats/anova.hpp"
#include "stats/nist_anova.hpp"

using namespace mix::stats;

namespace {

AnovaTable anova_of(const mix::io::Table& t) {
  std::vector<std::size_t> rows(t.rows());
  for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = i;
  auto g = mix::io::group_codes(t, 0, rows);
  const auto& y = t.columns[1];
  return one_way_anova(y.deviation, g.code, g.levels, 0.05, y.offset);
}

}  // namespace

TEST_CASE("NIST StRD ANOVA: all 11 datasets at LRE >= 12 for F and both sums of squares", "[anova][nist]") {
  const std::string dir = std::string(MIX_NIST_DIR) + "/anova/";
  for (const char* name : {"SiRstv", "SmLs01", "SmLs02", "SmLs03", "AtmWtAg", "SmLs04", "SmLs05", "SmLs06",
                           "SmLs07", "SmLs08", "SmLs09"}) {
    auto ref = read_nist_anova(dir + name + ".dat", name);
    REQUIRE(ref.data.rows() > 0);
    auto t = anova_of(ref.data);
    INFO(name << ": SSb " << t.ss_between << " vs " << ref.ss_between << ", SSw " << t.ss_within << " vs "
              << ref.ss_within << ", F " << t.f << " vs " << ref.f);
    CHECK(t.df_between == ref.df_between);
    CHECK(t.df_within == ref.df_within);
    CHECK(lre(t.ss_between, ref.ss_between) >= 12);
    CHECK(lre(t.ss_within, ref.ss_within) >= 12);
    CHECK(lre(t.f, ref.f) >= 12);
    CHECK(lre(t.ms_between, ref.ms_between) >= 12);
    CHECK(lre(t.ms_within, ref.ms_within) >= 12);
    CHECK(lre(t.ss_between / t.ss_total, ref.r_squared) >= 12);
    CHECK(lre(std::sqrt(t.ms_within), ref.resid_sd) >= 12);
  }
}

TEST_CASE("ANOVA from summaries equals ANOVA from the raw data", "[anova]") {
  // Three groups with hand-checked moments.
  std::vector<double> y = {4, 5, 6, 7, 8, 9, 1, 2, 3, 4};
  std::vector<std::uint32_t> g = {0, 0, 0, 1, 1, 1, 2, 2, 2, 2};
  auto raw = one_way_anova(y, g, {"A", "B", "C"});
  // Means 5, 8, 2.5; grand 4.9; SSb = 3*0.01 + 3*9.61 + 4*5.76 = 51.9; SSw = 2 + 2 + 5 = 9.
  CHECK(raw.ss_between == Approx(51.9).epsilon(1e-14));
  CHECK(raw.ss_within == Approx(9.0).epsilon(1e-14));
  CHECK(raw.df_between == 2);
  CHECK(raw.df_within == 7);
  CHECK(raw.f == Approx((51.9 / 2) / (9.0 / 7)).epsilon(1e-14));
  boost::math::fisher_f_distribution<double> fd(2, 7);
  CHECK(raw.p == Approx(boost::math::cdf(boost::math::complement(fd, raw.f))).epsilon(1e-12));
  CHECK(raw.f_crit == Approx(4.737414).epsilon(1e-6));  // F(0.95; 2, 7), printed tables: 4.74

  auto sum = one_way_anova_summary(raw.groups, SdType::sample);
  CHECK(sum.ss_between == Approx(raw.ss_between).epsilon(1e-13));
  CHECK(sum.ss_within == Approx(raw.ss_within).epsilon(1e-13));
  // Population SDs give the same table once converted.
  auto pop = raw.groups;
  for (auto& gs : pop) gs.sd = gs.sd * std::sqrt(double(gs.n - 1) / double(gs.n));
  auto sum2 = one_way_anova_summary(pop, SdType::population);
  CHECK(sum2.ss_within == Approx(raw.ss_within).epsilon(1e-13));
  CHECK(sum2.f == Approx(raw.f).epsilon(1e-13));
}

TEST_CASE("Welch's ANOVA with two groups is Welch's t test squared", "[anova][welch]") {
  std::vector<GroupSummary> g = {{"A", 6, 10.0, 1.5}, {"B", 9, 12.5, 3.0}};
  auto w = welch_anova(g);
  const double va = 1.5 * 1.5 / 6, vb = 3.0 * 3.0 / 9;
  const double t = (12.5 - 10.0) / std::sqrt(va + vb);
  const double df = (va + vb) * (va + vb) / (va * va / 5 + vb * vb / 8);
  CHECK(w.f == Approx(t * t).epsilon(1e-12));
  CHECK(w.df1 == 1);
  CHECK(w.df2 == Approx(df).epsilon(1e-12));
  boost::math::students_t_distribution<double> td(df);
  CHECK(w.p == Approx(2 * boost::math::cdf(boost::math::complement(td, t))).epsilon(1e-9));
}

TEST_CASE("Brown-Forsythe test is the ANOVA of absolute deviations from group medians", "[anova][levene]") {
  std::vector<double> y = {1, 2, 3, 10, 20, 30, 40, 5, 5, 6};
  std::vector<std::uint32_t> g = {0, 0, 0, 1, 1, 1, 1, 2, 2, 2};
  // Medians 2, 25, 5 -> |dev|: 1 0 1 | 15 5 5 15 | 0 0 1
  std::vector<double> z = {1, 0, 1, 15, 5, 5, 15, 0, 0, 1};
  auto ref = one_way_anova(z, g, {"a", "b", "c"});
  auto bf = brown_forsythe(y, g, 3);
  CHECK(bf.f == Approx(ref.f).epsilon(1e-13));
  CHECK(bf.p == Approx(ref.p).epsilon(1e-12));
  CHECK(bf.df1 == 2);
  CHECK(bf.df2 == 7);
}

TEST_CASE("bad ANOVA input gives clear errors", "[anova][errors]") {
  std::vector<double> y = {1, 2, 3};
  CHECK_THROWS_WITH(one_way_anova(y, {0, 0, 0}, {"A"}), "ANOVA needs at least 2 groups, found 1");
  CHECK_THROWS_WITH(one_way_anova({1, 3}, {0, 1}, {"A", "B"}),
                    Catch::Contains("every group has a single observation"));
  CHECK_THROWS_WITH(one_way_anova({1, 1, 2, 2}, {0, 0, 1, 1}, {"A", "B"}), Catch::Contains("zero variance"));
  CHECK_THROWS_WITH(one_way_anova({3, 3, 3, 3}, {0, 0, 1, 1}, {"A", "B"}), Catch::Contains("identical"));
  CHECK_THROWS_WITH(one_way_anova({1, NAN, 2, 3}, {0, 0, 1, 1}, {"A", "B"}), Catch::Contains("not a finite number"));
  CHECK_THROWS_WITH(one_way_anova({1, 2, 2, 3}, {0, 0, 1, 1}, {"A", "B"}, 1.5), Catch::Contains("alpha"));
  CHECK_THROWS_AS(welch_anova({{"A", 3, 1.0, 0.0}, {"B", 3, 2.0, 1.0}}), mix::InputError);
  // A group of one with an SD is refused whichever way the SD is given (a population SD
  // of one observation would otherwise become 0 and pass).
  const std::vector<GroupSummary> one = {{"A", 1, 1.0, 0.5}, {"B", 3, 2.0, 0.0}, {"C", 3, 3.0, 0.0}};
  CHECK_THROWS_WITH(one_way_anova_summary(one, SdType::sample), Catch::Contains("group 'A': a single observation"));
  CHECK_THROWS_WITH(one_way_anova_summary(one, SdType::population), Catch::Contains("group 'A': a single observation"));
}

TEST_CASE("sums of squares beyond double range are a NumericalError that says so", "[anova][errors]") {
  // Summary mean 1e308 (fuzz): n * mean overflows. It was reported as "zero variance
  // within every group".
  std::vector<GroupSummary> g = {{"A", 6, 1e308, 1e306}, {"B", 6, 1.5, 0.2}, {"C", 6, 2.0, 0.3}};
  CHECK_THROWS_AS(one_way_anova_summary(g, SdType::sample), mix::NumericalError);
  CHECK_THROWS_WITH(one_way_anova_summary(g, SdType::sample), Catch::Contains("sums of squares overflow"));
  // Raw data whose deviations square below the smallest double: not "zero variance".
  CHECK_THROWS_WITH(one_way_anova({1e-170, 3e-170, 2e-170, 5e-170}, {0, 0, 1, 1}, {"A", "B"}),
                    Catch::Contains("sums of squares underflow"));
  CHECK_THROWS_AS(one_way_anova({1e200, 3e200, 2e200, 5e200}, {0, 0, 1, 1}, {"A", "B"}), mix::NumericalError);
  // The true zero-variance cases keep their InputError.
  CHECK_THROWS_AS(one_way_anova({1, 1, 2, 2}, {0, 0, 1, 1}, {"A", "B"}), mix::InputError);
  CHECK_THROWS_AS(one_way_anova_summary({{"A", 3, 1.0, 0.0}, {"B", 3, 2.0, 0.0}}, SdType::sample), mix::InputError);
  // Moderate magnitudes are fine: F is scale invariant.
  const auto a = one_way_anova({1, 3, 2, 5}, {0, 0, 1, 1}, {"A", "B"});
  const auto b = one_way_anova({1e100, 3e100, 2e100, 5e100}, {0, 0, 1, 1}, {"A", "B"});
  CHECK(b.f == Approx(a.f).epsilon(1e-12));
}

TEST_CASE("group means of exact decimals are the decimal means, as R's (issue 21)", "[anova]") {
  // R 4.2: sprintf("%.17g", c(mean(c(4.1, 4.2, 4.0, 4.3, 4.2)), mean(c(5.1, 5.3, 5.2))))
  //   "4.1600000000000001" "5.2000000000000002"   (the doubles nearest 4.16 and 5.2)
  // 4.1 + mean of the centred values gives 4.159999999999999 and 5.199999999999999.
  const auto t = mix::io::read_csv("g,y\nA,4.1\nA,4.2\nA,4.0\nA,4.3\nA,4.2\nB,5.1\nB,5.3\nB,5.2\n", "x.csv");
  const auto& y = t.columns[1];
  const auto a = mix::stats::one_way_anova(y.deviation, t.columns[0].code, t.columns[0].levels, 0.05, y.offset);
  CHECK(a.groups[0].mean == 4.16);
  CHECK(a.groups[1].mean == 5.2);
  const auto s = mix::stats::summarize_groups(y.deviation, t.columns[0].code, t.columns[0].levels, y.offset);
  CHECK(s[0].mean == 4.16);
}

TEST_CASE("exact decimals: means and differences of means from the exact fractions (issue 21)", "[anova]") {
  // R 4.2: sprintf("%.17g", tapply(y, g, mean)) gives "5.4400000000000004" for B (the double
  // nearest 5.44); the offset 4.1 plus the mean centred value gives 5.4399999999999995.
  const auto t = mix::io::read_csv(
      "g,y\nA,4.1\nA,4.2\nA,4.0\nA,4.3\nA,4.2\nB,5.4\nB,5.5\nB,5.3\nB,5.6\nB,5.4\n"
      "C,4.2\nC,4.1\nC,4.3\nC,4.15\nC,4.15\n",
      "x.csv");
  const auto& y = t.columns[1];
  REQUIRE(y.decimals == 2);
  const auto a = one_way_anova(y.deviation, t.columns[0].code, t.columns[0].levels, 0.05, y.offset, y.decimals);
  CHECK(a.groups[0].mean == 4.16);
  CHECK(a.groups[1].mean == 5.44);
  CHECK(a.groups[2].mean == 4.18);
  CHECK(a.groups[1].exact_count == 5);
  const auto m = common_origin_means(a.groups);
  CHECK(difference_of_means(a.groups, m, 1, 0) == 1.28);
  CHECK(difference_of_means(a.groups, m, 2, 0) == 0.02);
  CHECK(difference_of_means(a.groups, m, 2, 1) == -1.26);
  // Without decimals the means are what they were (the centred path), and so are the
  // sums of squares either way: R's summary(aov(y ~ g)) SS 5.377333333 and 0.127.
  CHECK(a.ss_between == Approx(5.377333333).epsilon(1e-9));
  CHECK(a.ss_within == Approx(0.127).epsilon(1e-12));
  const auto b = one_way_anova(y.deviation, t.columns[0].code, t.columns[0].levels, 0.05, y.offset);
  CHECK(b.groups[0].exact_count == 0);
  CHECK(a.ss_between == b.ss_between);
  CHECK(a.ss_within == b.ss_within);
  // A value that is not its decimal (a computed deviation) turns exactness off.
  const std::vector<double> v = {0.1, 0.2, 1.0 / 3.0, 0.4};
  const std::vector<std::uint32_t> g = {0, 0, 1, 1};
  const auto c = summarize_groups(v, g, {"A", "B"}, 0.0, 1);
  CHECK(c[0].exact_count == 0);
}

TEST_CASE("Brown-Forsythe on a million observations (two threads) is the ANOVA of |x - group median|", "[anova]") {
  // Brown & Forsythe (1974): the one-way ANOVA of the absolute deviations from each
  // group's median, computed here serially with std::nth_element.
  const std::size_t n = (std::size_t(1) << 20) + 7, k = 5;
  std::vector<double> v(n);
  std::vector<std::uint32_t> g(n);
  std::uint32_t x = 12345;
  for (std::size_t i = 0; i < n; ++i) {
    x = x * 1664525u + 1013904223u;
    g[i] = static_cast<std::uint32_t>(i % k);
    v[i] = double(x >> 8) / double(1u << 24) * (1.0 + 0.1 * double(g[i]));
  }
  std::vector<std::vector<double>> by(k);
  for (std::size_t i = 0; i < n; ++i) by[g[i]].push_back(v[i]);
  std::vector<double> med(k);
  for (std::size_t j = 0; j < k; ++j) {
    auto w = by[j];
    const std::size_t m = w.size() / 2;
    std::nth_element(w.begin(), w.begin() + std::ptrdiff_t(m), w.end());
    med[j] = w[m];
    if (w.size() % 2 == 0) med[j] = 0.5 * (med[j] + *std::max_element(w.begin(), w.begin() + std::ptrdiff_t(m)));
  }
  std::vector<double> dev(n);
  for (std::size_t i = 0; i < n; ++i) dev[i] = std::fabs(v[i] - med[g[i]]);
  const auto ref = one_way_anova(dev, g, {"A", "B", "C", "D", "E"});
  const auto bf = brown_forsythe(v, g, k);
  CHECK(bf.df1 == 4);
  CHECK(bf.df2 == double(n - k));
  CHECK(bf.f == Approx(ref.f).epsilon(1e-10));
  CHECK(bf.f > 100);  // the spreads differ by construction
}
