// Dunnett, LSD, Bonferroni, Holm and Scheffé against R (issue 21, item 2), on the
// 0 C rows of tests/data/bbr_m_value_raw.csv (illustrative replicates, see
// factorial_test.cpp): B34, A44, C44, MnSP5, balanced (3 each) and unbalanced
// (u <- d[-c(2, 5, 6, 14, 22, 30, 31), ]: 2, 3, 3, 2).
#include <catch2/catch.hpp>

#include <cmath>

#include "mix/error.hpp"
#include "mix/stats/multiple_comparisons.hpp"

using namespace mix::stats;

namespace {
// Group summaries (n, mean, sample SD) of the 0 C rows.
GroupSummary summary(std::string name, std::vector<double> v) {
  double m = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  double ss = 0;
  for (double x : v) ss += (x - m) * (x - m);
  return GroupSummary{name, v.size(), m, std::sqrt(ss / double(v.size() - 1))};
}
std::vector<GroupSummary> balanced() {
  return {summary("B34", {0.351, 0.339, 0.396}), summary("A44", {0.355, 0.331, 0.363}),
          summary("C44", {0.377, 0.394, 0.431}), summary("MnSP5", {0.431, 0.438, 0.438})};
}
std::vector<GroupSummary> unbalanced() {
  return {summary("B34", {0.351, 0.396}), summary("A44", {0.355, 0.331, 0.363}), summary("C44", {0.377, 0.394, 0.431}),
          summary("MnSP5", {0.431, 0.438})};
}
double mse_of(const std::vector<GroupSummary>& gs, double& df) {
  double ss = 0, n = 0;
  for (const auto& g : gs) ss += double(g.n - 1) * g.sd * g.sd, n += double(g.n);
  df = n - double(gs.size());
  return ss / df;
}
}  // namespace

// R 4.2 (multcomp 1.4), with pmvt / qmvt at high precision (the default GenzBretz
// abseps = 1e-3 is itself off by up to 1.5e-4: two-sided MnSP5 0.00888 instead of 0.00903):
//   library(multcomp); options(digits=15); d <- read.csv("tests/data/bbr_m_value_raw.csv")
//   s <- d[d$temperature_C == 0, ]; s$mix <- factor(s$mix, levels=c("B34","A44","C44","MnSP5"))
//   g <- glht(aov(m_value_60s ~ mix, s), linfct=mcp(mix="Dunnett"), alternative=alt)
//   summary(g, test=adjusted("single-step", algorithm=GenzBretz(maxpts=5e6, abseps=1e-9, releps=0)))
//   confint(g, calpha=adjusted_calpha(algorithm=GenzBretz(maxpts=5e6, abseps=1e-9, releps=0)))
// balanced, two.sided: t -0.682556923925401 2.139908193928276 4.076894059121975
//   p 0.83584724866763382 0.14935906433590240 0.00903078840847582; calpha 2.87980149821054
//   lwr -0.0643693622215924 -0.0133693622215924 0.0216306377784076
// greater: p 0.92073380142089656 0.07525516424541367 0.00452317651018364; calpha 2.41668052277214
//   lwr -0.05600108528596141 -0.00500108528596139 0.02999891471403860
// less: p 0.469185504124933 0.996149139769721 0.999887427586764; calpha 2.41668205712701
// unbalanced (2, 3, 3, 2), two.sided: t -1.14558965391203 1.30581198313050 2.67660020983367
//   p 0.548236988948201 0.460352876780248 0.082123550587233; calpha 3.07060613744772
//   lwr -0.08771552654209849 -0.03671552654209851 -0.00897943648668805
// unbalanced, greater: p 0.9598216520607126 0.2367785787454934 0.0413076822059218
// confint's critical values come from qmvt, whose root search stops at about 1e-4: with
//   R <- matrix(0.5, 3, 3); diag(R) <- 1
//   1 - pmvt(lower=rep(-c,3), upper=rep(c,3), df=8, corr=R, algorithm=GenzBretz(maxpts=2e6, abseps=1e-8, releps=0))
// c = 2.87980149821054 (qmvt's) gives 0.0499896888817847, not 0.05; c = 2.87966150512
// (mixtool's) gives 0.0499998157837455. So the p-values are asserted to 1e-6 and the
// critical values and interval ends to qmvt's accuracy only.
TEST_CASE("Dunnett against a control as multcomp's glht", "[multiple_comparisons][dunnett][R]") {
  double df = 0;
  const auto gs = balanced();
  const double mse = mse_of(gs, df);
  CHECK(df == 8);
  ComparisonOptions o;
  o.method = ComparisonMethod::dunnett;
  o.control = 0;
  const auto two = multiple_comparisons(gs, mse, df, o);
  REQUIRE(two.comparisons.size() == 3);
  const double t[] = {-0.682556923925401, 2.139908193928276, 4.076894059121975};
  const double p2[] = {0.83584724866763382, 0.14935906433590240, 0.00903078840847582};
  const double lwr[] = {-0.0643693622215924, -0.0133693622215924, 0.0216306377784076};
  for (int i = 0; i < 3; ++i) {
    CHECK(two.comparisons[i].a == std::size_t(i + 1));
    CHECK(two.comparisons[i].b == 0);
    CHECK(two.comparisons[i].t == Approx(t[i]).epsilon(1e-12));
    CHECK(two.comparisons[i].p_adj == Approx(p2[i]).margin(1e-6));
    CHECK(two.comparisons[i].lwr == Approx(lwr[i]).margin(5e-6));
  }
  CHECK(two.critical == Approx(2.87980149821054).epsilon(1e-4));
  const std::vector<double> lambda(3, std::sqrt(0.5));
  CHECK(dunnett_upper(2.87980149821054, lambda, 8, true) == Approx(0.0499896888817847).margin(1e-7));
  CHECK(dunnett_upper(two.critical, lambda, 8, true) == Approx(0.05).epsilon(1e-9));
  CHECK(two.comparisons[2].significant);
  o.alternative = Alternative::greater;
  const auto gt = multiple_comparisons(gs, mse, df, o);
  const double pg[] = {0.92073380142089656, 0.07525516424541367, 0.00452317651018364};
  const double lg[] = {-0.05600108528596141, -0.00500108528596139, 0.02999891471403860};
  for (int i = 0; i < 3; ++i) {
    CHECK(gt.comparisons[i].p_adj == Approx(pg[i]).margin(1e-6));
    CHECK(gt.comparisons[i].lwr == Approx(lg[i]).margin(5e-6));
    CHECK(std::isinf(gt.comparisons[i].upr));
  }
  CHECK(gt.critical == Approx(2.41668052277214).epsilon(1e-4));
  o.alternative = Alternative::less;
  const auto lt = multiple_comparisons(gs, mse, df, o);
  const double pl[] = {0.469185504124933, 0.996149139769721, 0.999887427586764};
  for (int i = 0; i < 3; ++i) CHECK(lt.comparisons[i].p_adj == Approx(pl[i]).margin(1e-6));
  CHECK(lt.critical == Approx(2.41668205712701).epsilon(1e-4));
  CHECK(lt.critical == gt.critical);

  const auto ug = unbalanced();
  const double umse = mse_of(ug, df);
  o.alternative = Alternative::two_sided;
  const auto u = multiple_comparisons(ug, umse, df, o);
  const double ut[] = {-1.14558965391203, 1.30581198313050, 2.67660020983367};
  const double up[] = {0.548236988948201, 0.460352876780248, 0.082123550587233};
  const double ul[] = {-0.08771552654209849, -0.03671552654209851, -0.00897943648668805};
  for (int i = 0; i < 3; ++i) {
    CHECK(u.comparisons[i].t == Approx(ut[i]).epsilon(1e-12));
    CHECK(u.comparisons[i].p_adj == Approx(up[i]).margin(1e-6));
    CHECK(u.comparisons[i].lwr == Approx(ul[i]).margin(5e-6));
  }
  CHECK(u.critical == Approx(3.07060613744772).epsilon(1e-4));
  o.alternative = Alternative::greater;
  const auto ugt = multiple_comparisons(ug, umse, df, o);
  const double ugp[] = {0.9598216520607126, 0.2367785787454934, 0.0413076822059218};
  for (int i = 0; i < 3; ++i) CHECK(ugt.comparisons[i].p_adj == Approx(ugp[i]).margin(1e-6));
}

// R 4.2 on the unbalanced 0 C rows:
//   pairwise.t.test(s$m_value_60s, s$mix, p.adjust.method=m, pool.sd=TRUE)   # m = none, bonferroni, holm
//   none:       A44-B34 0.2955932388125936, C44-B34 0.2394450444749259, MnSP5-B34 0.0367021070168288,
//               C44-A44 0.0337021679338006, MnSP5-A44 0.0065192704843454, MnSP5-C44 0.1550198701377748
//   bonferroni: 1, 1, 0.2202126421009731, 0.2022130076028039, 0.0391156229060724, 0.9301192208266489
//   holm:       0.4788900889498519, 0.4788900889498519, 0.1685108396690032, 0.1685108396690032,
//               0.0391156229060724, 0.4650596104133244
// Scheffé (no base-R function; the textbook formulas): f <- aov(m_value_60s ~ mix, s)
//   mse <- deviance(f)/df.residual(f)  # 0.000519388888888888 on 6 df
//   crit <- sqrt((k-1)*qf(0.95, k-1, df))  # 3.7777225929478; qt(0.975, 6) 2.44691185114497;
//   qt(1-0.05/12, 6) 3.86299061483987; per pair t <- diff/sqrt(mse*(1/na+1/nb)),
//   p <- pf(t^2/(k-1), k-1, df, lower.tail=FALSE), diff -+ crit*se:
//   B34-A44   0.0238333333333333  p 0.7344061290834747 [-0.0547600107066811, 0.1024266773733477]
//   B34-C44  -0.0271666666666667  p 0.6559333676662984
//   B34-MnSP5 -0.061              p 0.1676682948791603
//   A44-C44  -0.051               p 0.1561181491853267
//   A44-MnSP5 -0.0848333333333333 p 0.0364868369834787 [-0.1634266773733477, -0.0062399892933189]
//   C44-MnSP5 -0.0338333333333333 p 0.5017706838488778
TEST_CASE("LSD, Bonferroni, Holm and Scheffe as R", "[multiple_comparisons][R]") {
  double df = 0;
  const auto gs = unbalanced();
  const double mse = mse_of(gs, df);
  CHECK(mse == Approx(0.000519388888888888).epsilon(1e-12));
  // Pairs in R's order and sign (TukeyHSD's "B-A"): (1,0), (2,0), (3,0), (2,1), (3,1), (3,2);
  // the intervals below are R's B34-A44 and A44-MnSP5 ones negated.
  const double none[] = {0.2955932388125936, 0.2394450444749259, 0.0367021070168288,
                         0.0337021679338006, 0.0065192704843454, 0.1550198701377748};
  const double bonf[] = {1, 1, 0.2202126421009731, 0.2022130076028039, 0.0391156229060724, 0.9301192208266489};
  const double holm[] = {0.4788900889498519, 0.4788900889498519, 0.1685108396690032,
                         0.1685108396690032, 0.0391156229060724, 0.4650596104133244};
  const double sch[] = {0.7344061290834747, 0.6559333676662984, 0.1676682948791603,
                        0.1561181491853267, 0.0364868369834787, 0.5017706838488778};
  for (auto [m, ref] : {std::pair{ComparisonMethod::lsd, none}, std::pair{ComparisonMethod::bonferroni, bonf},
                        std::pair{ComparisonMethod::holm, holm}, std::pair{ComparisonMethod::scheffe, sch}}) {
    ComparisonOptions o;
    o.method = m;
    const auto r = multiple_comparisons(gs, mse, df, o);
    REQUIRE(r.comparisons.size() == 6);
    for (int i = 0; i < 6; ++i) {
      INFO(comparison_method_name(m) << " pair " << i);
      CHECK(r.comparisons[i].p_adj == Approx(ref[i]).epsilon(1e-11));
      CHECK(r.comparisons[i].p == Approx(none[i]).epsilon(1e-11));
    }
    if (m == ComparisonMethod::lsd) CHECK(r.critical == Approx(2.44691185114497).epsilon(1e-12));
    if (m == ComparisonMethod::bonferroni) CHECK(r.critical == Approx(3.86299061483987).epsilon(1e-12));
    if (m == ComparisonMethod::holm) CHECK(std::isnan(r.comparisons[0].lwr));
    if (m == ComparisonMethod::scheffe) {
      CHECK(r.critical == Approx(3.7777225929478).epsilon(1e-12));
      CHECK(r.comparisons[0].a == 1);
      CHECK(r.comparisons[0].b == 0);
      CHECK(r.comparisons[0].diff == Approx(-0.0238333333333333).epsilon(1e-11));  // A44-B34
      CHECK(r.comparisons[0].upr == Approx(0.0547600107066811).epsilon(1e-11));
      CHECK(r.comparisons[4].lwr == Approx(0.0062399892933189).epsilon(1e-10));   // MnSP5-A44
    }
  }
}

TEST_CASE("multiple comparisons: bad input", "[multiple_comparisons][errors]") {
  double df = 0;
  const auto gs = balanced();
  const double mse = mse_of(gs, df);
  ComparisonOptions o;
  o.method = ComparisonMethod::dunnett;
  o.control = 7;
  CHECK_THROWS_WITH(multiple_comparisons(gs, mse, df, o), Catch::Contains("control index 7 out of range"));
  o.method = ComparisonMethod::lsd;
  o.control = 0;
  o.alternative = Alternative::greater;
  CHECK_THROWS_WITH(multiple_comparisons(gs, mse, df, o), Catch::Contains("Dunnett's method only"));
  CHECK_THROWS_WITH(parse_comparison_method("duncan"), Catch::Contains("not 'duncan'"));
  // One comparison: Dunnett's critical value is Student's t.
  CHECK(dunnett_critical(0.05, {std::sqrt(0.5)}, 8, true) == Approx(2.306004135).epsilon(1e-9));
  CHECK(dunnett_upper(2.306004135204, {std::sqrt(0.5)}, 8, true) == Approx(0.05).epsilon(1e-8));
}
