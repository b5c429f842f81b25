#include <catch2/catch.hpp>

#include <boost/math/distributions/students_t.hpp>

#include <cmath>

#include "mix/error.hpp"
#include "mix/stats/anova.hpp"
#include "mix/stats/tukey.hpp"

using namespace mix::stats;

TEST_CASE("Tukey with two groups equals the pooled two-sample t test", "[tukey]") {
  std::vector<double> y = {4.1, 5.3, 6.0, 5.5, 7.2, 8.9, 8.1, 7.7, 9.0};
  std::vector<std::uint32_t> g = {0, 0, 0, 0, 1, 1, 1, 1, 1};
  auto a = one_way_anova(y, g, {"A", "B"});
  auto r = tukey_hsd(a);
  REQUIRE(r.pairs.size() == 1);
  const auto& p = r.pairs[0];
  const double se_t = std::sqrt(a.ms_within * (1.0 / 4 + 1.0 / 5));
  const double t = (a.groups[0].mean - a.groups[1].mean) / se_t;
  boost::math::students_t_distribution<double> td(a.df_within);
  CHECK(p.diff == Approx(a.groups[0].mean - a.groups[1].mean).epsilon(1e-14));
  CHECK(p.p_adj == Approx(2 * boost::math::cdf(boost::math::complement(td, std::fabs(t)))).epsilon(1e-9));
  // The simultaneous interval is the t interval: q_crit / sqrt(2) = t quantile.
  const double tq = boost::math::quantile(boost::math::complement(td, 0.025));
  CHECK(p.upr - p.diff == Approx(tq * se_t).epsilon(1e-8));
  CHECK(p.significant == (p.p_adj < 0.05));
}

TEST_CASE("Games-Howell with two groups equals Welch's t test", "[tukey][games-howell]") {
  std::vector<GroupSummary> g = {{"A", 5, 10.0, 1.0}, {"B", 8, 12.0, 3.0}};
  auto r = games_howell(g);
  const double va = 1.0 / 5, vb = 9.0 / 8;
  const double t = 2.0 / std::sqrt(va + vb);
  const double df = (va + vb) * (va + vb) / (va * va / 4 + vb * vb / 7);
  boost::math::students_t_distribution<double> td(df);
  CHECK(r.pairs[0].df == Approx(df).epsilon(1e-12));
  CHECK(r.pairs[0].p_adj == Approx(2 * boost::math::cdf(boost::math::complement(td, t))).epsilon(1e-9));
  CHECK(r.pairs[0].diff == -2.0);
}

TEST_CASE("Tukey-Kramer intervals and p-values agree at the boundary", "[tukey]") {
  // A pair whose |diff| equals q_crit * se has p_adj = alpha exactly.
  std::vector<GroupSummary> g = {{"A", 6, 0.0, 1.0}, {"B", 4, 0.0, 1.0}, {"C", 5, 0.0, 1.0}};
  const double mse = 1.0, df = 12;
  auto probe = tukey_hsd(g, mse, df, 0.05);
  const double se = std::sqrt(0.5 * mse * (1.0 / 6 + 1.0 / 4));
  g[0].mean = probe.q_crit * se;
  auto r = tukey_hsd(g, mse, df, 0.05);
  CHECK(r.pairs[0].p_adj == Approx(0.05).epsilon(1e-7));
  CHECK(r.pairs[0].lwr == Approx(0.0).margin(1e-12));
  // Published critical value q(0.95; 3, 12) = 3.773 (studentized range tables).
  CHECK(probe.q_crit == Approx(3.773).margin(5e-4));
  CHECK(r.pairs.size() == 3);
  CHECK(r.pairs[2].a == 1);
  CHECK(r.pairs[2].b == 2);
}

TEST_CASE("pairwise comparisons reject unusable input", "[tukey][errors]") {
  std::vector<GroupSummary> g = {{"A", 3, 1.0, 0.0}, {"B", 3, 2.0, 1.0}};
  CHECK_THROWS_AS(games_howell(g), mix::InputError);
  CHECK_THROWS_AS(tukey_hsd(g, 0.0, 4), mix::InputError);
  CHECK_THROWS_AS(tukey_hsd({{"A", 3, 1.0, 1.0}}, 1.0, 4), mix::InputError);
  CHECK_THROWS_AS(tukey_hsd(g, 1.0, 4, 0.0), mix::InputError);
}

TEST_CASE("Games-Howell does not overflow for SDs far from 1", "[tukey][games-howell]") {
  // va^2 in the Welch-Satterthwaite df overflowed for SD > 1e77 (and underflowed below 1e-77).
  const std::vector<GroupSummary> g = {{"A", 5, 10.0, 1.0}, {"B", 8, 12.0, 3.0}, {"C", 6, 11.0, 2.0}};
  const auto r0 = games_howell(g);
  for (double a : {1e150, 1e-150}) {
    std::vector<GroupSummary> s = g;
    for (auto& x : s) x.mean *= a, x.sd *= a;
    const auto r = games_howell(s);
    for (std::size_t i = 0; i < r.pairs.size(); ++i) {
      INFO("scale " << a << ", pair " << i);
      CHECK(r.pairs[i].df == Approx(r0.pairs[i].df).epsilon(1e-12));
      CHECK(r.pairs[i].p_adj == Approx(r0.pairs[i].p_adj).epsilon(1e-9));
      CHECK(r.pairs[i].se == Approx(r0.pairs[i].se * a).epsilon(1e-12));
    }
  }
  // A difference of means beyond double range is refused, not printed as inf.
  CHECK_THROWS_AS(games_howell({{"A", 5, 1.7e308, 1.0}, {"B", 5, -1.7e308, 1.0}}), mix::NumericalError);
}
