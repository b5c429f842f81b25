// A group with one observation next to groups with replicates (issue 21, item 4):
// R's aov and TukeyHSD accept it; it adds nothing to the within-groups SS.
#include <catch2/catch.hpp>

#include "mix/error.hpp"
#include "mix/stats/anova.hpp"
#include "mix/stats/tukey.hpp"

using namespace mix::stats;

// R 4.2:
//   options(digits=15)
//   d <- data.frame(g=factor(c("A","A","A","B","C","C")), y=c(1,2,4,3,5,7))
//   a <- aov(y ~ g, d); summary(a); TukeyHSD(a)$g
// Sum Sq 16.66666666666665 6.66666666666666; Df 2 3; F 3.75; Pr(>F) 0.152720709664242
//                  diff               lwr               upr             p adj
// B-A 0.666666666666665 -6.52634637443667  7.85967970777000 0.922690905005068
// C-A 3.666666666666664 -2.01990944562856  9.35324277896189 0.143358032109878
// C-B 2.999999999999999 -4.62934244779116 10.62934244779116 0.356806120050860
// On 3 error df R's ptukey and qtukey are accurate to about 1e-5 only (qtukey iterates to
// eps = 1e-4). An independent quadrature in R,
//   W <- function(x, k) sapply(x, function(xx) k * integrate(function(z) dnorm(z) *
//          (pnorm(z) - pnorm(z - xx))^(k-1), -Inf, Inf, rel.tol=1e-13)$value)
//   pt2 <- function(q, k, df) integrate(function(s) 2 * (df/2)^(df/2) / gamma(df/2) *
//          s^(df-1) * exp(-df * s^2/2) * (1 - W(q * s, k)), 0, Inf, rel.tol=1e-12)$value
//   pt2(3.81051177665153, 3, 3)   # C-A: 0.143357454330101 (ptukey: 0.143358032109878)
// agrees with mixtool to 1e-10; the
// tolerances below are R's accuracy.
TEST_CASE("a singleton group is analysed as R's aov and TukeyHSD do", "[anova][tukey]") {
  const std::vector<double> y = {1, 2, 4, 3, 5, 7};
  const std::vector<std::uint32_t> g = {0, 0, 0, 1, 2, 2};
  const auto t = one_way_anova(y, g, {"A", "B", "C"});
  CHECK(t.df_between == 2);
  CHECK(t.df_within == 3);
  CHECK(t.ss_between == Approx(16.66666666666665).epsilon(1e-13));
  CHECK(t.ss_within == Approx(6.66666666666666).epsilon(1e-13));
  CHECK(t.f == Approx(3.75).epsilon(1e-13));
  CHECK(t.p == Approx(0.152720709664242).epsilon(1e-10));
  CHECK(t.groups[1].n == 1);
  CHECK(t.groups[1].sd == 0);
  const auto r = tukey_hsd(t);
  REQUIRE(r.pairs.size() == 3);
  // mixtool's diff is R's: B-A = mean(B) - mean(A).
  const double diff[] = {0.666666666666665, 3.666666666666664, 2.999999999999999};
  const double lwr[] = {-6.52634637443667, -2.01990944562856, -4.62934244779116};
  const double upr[] = {7.85967970777000, 9.35324277896189, 10.62934244779116};
  const double p[] = {0.922690905005068, 0.143358032109878, 0.356806120050860};
  for (int i = 0; i < 3; ++i) {
    CHECK(r.pairs[i].diff == Approx(diff[i]).epsilon(1e-12));
    CHECK(r.pairs[i].lwr == Approx(lwr[i]).epsilon(5e-5));
    CHECK(r.pairs[i].upr == Approx(upr[i]).epsilon(5e-5));
    CHECK(r.pairs[i].p_adj == Approx(p[i]).margin(1e-5));
  }
  CHECK(r.pairs[1].p_adj == Approx(0.143357454330101).epsilon(1e-10));
}

TEST_CASE("groups that are all singletons are refused", "[anova][errors]") {
  CHECK_THROWS_AS(one_way_anova({1, 2, 3}, {0, 1, 2}, {"A", "B", "C"}), mix::InputError);
  CHECK_THROWS_WITH(one_way_anova({1, 2, 3}, {0, 1, 2}, {"A", "B", "C"}),
                    Catch::Contains("at least one group needs 2"));
}
