// Pearson / Spearman correlation: scale invariance over the whole double range (the
// fuzzing pass found 1e200 data giving r = 0 and 1e-300 data giving NA) and constant
// or too-sparse columns as errors naming the column instead of NaN.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "mix/error.hpp"
#include "mix/stats/correlation.hpp"

using namespace mix::stats;

namespace {

std::vector<double> scaled(const std::vector<double>& v, double a, double b = 0.0) {
  std::vector<double> out;
  for (double x : v) out.push_back(a * x + b);
  return out;
}

}  // namespace

TEST_CASE("Pearson r is invariant under scaling from 1e-300 to 1e200", "[correlation]") {
  const std::vector<double> x = {1, 2, 3, 4, 5.5, 7}, y = {1.2, 2.1, 3.9, 3.2, 6.0, 6.1};
  const double r0 = pearson_r(x, y);
  REQUIRE(std::isfinite(r0));
  CHECK(pearson_r({1, 2, 3, 4}, {1, 2, 4, 3}) == Approx(0.8).epsilon(1e-14));  // fuzz repro pearson_big/tiny
  for (double a : {1e200, 1e-300, 1e-320, 3e150, -1e250, 1e-200}) {
    INFO("x scaled by " << a);
    CHECK(std::fabs(pearson_r(scaled(x, a), y) - (a > 0 ? r0 : -r0)) <= 1e-12);
    CHECK(std::fabs(pearson_r(scaled(x, a), scaled(y, a)) - r0) <= (a == 1e-320 ? 1e-3 : 1e-12));  // subnormal: 3 digits
  }
  // Large offsets (many constant leading digits) and both variables at extreme scales.
  CHECK(std::fabs(pearson_r(scaled(x, 1, 1e6), scaled(y, 1e-300)) - r0) <= 1e-9);
  CHECK(std::fabs(pearson_r(scaled(x, 1e300), scaled(y, 1e-300)) - r0) <= 1e-12);
  // The matrix: r, and the p-value from it, the same for the scaled data.
  const auto m0 = correlation_matrix({x, y}, {"x", "y"});
  const auto m1 = correlation_matrix({scaled(x, 1e200), scaled(y, 1e-300)}, {"x", "y"});
  CHECK(std::fabs(m1.r(1, 0) - m0.r(1, 0)) <= 1e-12);
  CHECK(m1.p(1, 0) == Approx(m0.p(1, 0)).epsilon(1e-10));
  CHECK(m1.r(0, 0) == 1.0);
  CHECK(m1.r(1, 1) == 1.0);
  const auto s = correlation_matrix({scaled(x, 1e200), scaled(y, 1e-300)}, {"x", "y"}, CorrelationMethod::spearman);
  CHECK(s.r(1, 0) == Approx(correlation_matrix({x, y}, {"x", "y"}, CorrelationMethod::spearman).r(1, 0)));
}

TEST_CASE("a constant column is an error naming it, never NaN", "[correlation][errors]") {
  const std::vector<double> c = {1, 1, 1, 1}, y = {2, 3, 5, 4};
  CHECK_THROWS_AS(pearson_r(c, y), mix::NumericalError);
  CHECK_THROWS_AS(pearson_r(y, c), mix::NumericalError);
  CHECK_THROWS_AS(pearson_r(c, c), mix::NumericalError);  // even x with x
  for (auto method : {CorrelationMethod::pearson, CorrelationMethod::spearman}) {
    try {
      correlation_matrix({c, y}, {"binder", "voids"}, method);
      FAIL("expected a NumericalError");
    } catch (const mix::NumericalError& e) {
      CHECK_THAT(e.what(), Catch::Contains("column 'binder' has zero variance (all 4 values are equal)"));
    }
    try {
      correlation_matrix({y, {7, 8, 9, 7}, c}, {"a", "b", "last"}, method);
      FAIL("expected a NumericalError");
    } catch (const mix::NumericalError& e) {
      CHECK_THAT(e.what(), Catch::Contains("column 'last' has zero variance"));
    }
  }
  // Constant only over the rows it shares with the other column (pairwise-complete).
  try {
    correlation_matrix({{1, 2, 2, 2}, {NAN, 3, 5, 4}}, {"x", "y"});
    FAIL("expected a NumericalError");
  } catch (const mix::NumericalError& e) {
    CHECK_THAT(e.what(), Catch::Contains("column 'x' has zero variance over the 3 rows where 'y' is also present"));
  }
  // Fewer than 3 complete pairs, infinite values: bad input.
  CHECK_THROWS_AS(correlation_matrix({{1, 3, 4}, {1, 2, NAN}}, {"x", "y"}), mix::InputError);
  CHECK_THROWS_WITH(correlation_matrix({{1, 3, 4}, {1, 2, NAN}}, {"x", "y"}),
                    Catch::Contains("columns 'x' and 'y' have 2 complete row(s) in common"));
  CHECK_THROWS_WITH(correlation_matrix({{1, 3}, {1, 2}}, {"x", "y"}), Catch::Contains("column 'x' has 2 complete row(s)"));
  CHECK_THROWS_AS(correlation_matrix({{1, 2, INFINITY, 4}, {1, 3, 4, 2}}, {"x", "y"}), mix::InputError);
}

// ---- cor.test as R gives it (issue 21, item 3) ----
namespace {
// datasets/mixtures.csv, columns gmm, gmb, vma_pct, air_voids_pct (9 mixes).
const std::vector<double> gmm = {2.487, 2.477, 2.484, 2.493, 2.357, 2.380, 2.470, 2.431, 2.504};
const std::vector<double> gmb = {2.367, 2.335, 2.363, 2.294, 2.254, 2.268, 2.323, 2.268, 2.385};
const std::vector<double> vma = {15.6, 17.1, 15.7, 18.4, 21.2, 21.7, 17.4, 20.3, 17.3};
const std::vector<double> voids = {4.8, 5.7, 4.9, 8.0, 4.4, 4.7, 5.9, 6.7, 4.8};
}  // namespace

// R 4.2:
//   options(digits=15); d <- read.csv("datasets/mixtures.csv"); x <- d$gmm; y <- d$vma_pct
//   for (m in c("pearson","spearman","kendall")) { t <- cor.test(x, y, method=m)
//     cat(m, format(c(t$estimate, t$statistic, t$p.value), digits=15), "\n") }
//   format(cor.test(x, y)$conf.int, digits=15); format(cor.test(x, y, conf.level=0.9)$conf.int, digits=15)
// pearson  -0.87115122668535971 -4.69405294794472905 0.00222393308564982
//          conf.int -0.972584020880479 -0.491232020786375 (0.9: -0.964681797566866 -0.582558058998096)
// spearman -0.6666666666666666 200 0.0588899911816579   (exact; the t test gives 0.0499)
// kendall  -0.5555555555555557   8 0.0446152998236332   (exact)
TEST_CASE("cor.test on the shipped mixtures: Pearson with Fisher-z interval, exact Spearman and Kendall",
          "[correlation][R]") {
  const auto p = correlation_test(gmm, vma, CorrelationMethod::pearson);
  CHECK(p.estimate == Approx(-0.87115122668535971).epsilon(1e-13));
  CHECK(p.statistic == Approx(-4.69405294794472905).epsilon(1e-12));
  CHECK(p.p == Approx(0.00222393308564982).epsilon(1e-10));
  CHECK(p.lower == Approx(-0.972584020880479).epsilon(1e-12));
  CHECK(p.upper == Approx(-0.491232020786375).epsilon(1e-12));
  const auto p90 = correlation_test(gmm, vma, CorrelationMethod::pearson, 0.9);
  CHECK(p90.lower == Approx(-0.964681797566866).epsilon(1e-12));
  CHECK(p90.upper == Approx(-0.582558058998096).epsilon(1e-12));
  const auto s = correlation_test(gmm, vma, CorrelationMethod::spearman);
  CHECK(s.exact);
  CHECK(s.estimate == Approx(-2.0 / 3).epsilon(1e-14));
  CHECK(s.statistic == Approx(200).epsilon(1e-12));
  CHECK(s.p == Approx(0.0588899911816579).epsilon(1e-12));  // not the t test's 0.0499
  CHECK(correlation_p_value(s.estimate, 9) == Approx(0.04986723).epsilon(1e-6));
  const auto k = correlation_test(gmm, vma, CorrelationMethod::kendall);
  CHECK(k.exact);
  CHECK(k.estimate == Approx(-0.5555555555555557).epsilon(1e-14));
  CHECK(k.statistic == 8);
  CHECK(k.p == Approx(0.0446152998236332).epsilon(1e-12));
}

// R 4.2:
//   x <- c(3.1,4.7,2.2,5.9,6.3,1.8,7.4,8.8,4.1,9.5,10.2,0.7)
//   y <- c(2.0,3.9,3.1,4.4,7.5,1.1,5.2,9.9,2.8,6.1,8.3,4.0)
//   cor.test(x, y, method="spearman")  # rho 0.82517482517482521 S 50 p 0.00171859567294698 (AS 89 Edgeworth)
//   cor.test(x, y, method="kendall")   # tau 0.66666666666666663 T 55 p 0.00180327581369255 (exact)
//   xt <- c(1,2,2,3,4,4,4,5,6,7); yt <- c(2,1,3,3,5,4,6,6,8,7)   # ties: approximate p
//   cor.test(xt, yt, method="spearman") # rho 0.938120959995470 S 10.2100416007475 p 5.95022070769685e-05
//   cor.test(xt, yt, method="kendall")  # tau 0.83356963940169648 z 3.21505575946530442 p 0.00130419186293635
TEST_CASE("Spearman by the Edgeworth series for n > 9; Spearman and Kendall with ties", "[correlation][R]") {
  const std::vector<double> x = {3.1, 4.7, 2.2, 5.9, 6.3, 1.8, 7.4, 8.8, 4.1, 9.5, 10.2, 0.7};
  const std::vector<double> y = {2.0, 3.9, 3.1, 4.4, 7.5, 1.1, 5.2, 9.9, 2.8, 6.1, 8.3, 4.0};
  const auto s = correlation_test(x, y, CorrelationMethod::spearman);
  CHECK(s.exact);
  CHECK(s.estimate == Approx(0.82517482517482521).epsilon(1e-14));
  CHECK(s.statistic == Approx(50).epsilon(1e-12));
  CHECK(s.p == Approx(0.00171859567294698).epsilon(1e-12));
  const auto k = correlation_test(x, y, CorrelationMethod::kendall);
  CHECK(k.estimate == Approx(0.66666666666666663).epsilon(1e-14));
  CHECK(k.statistic == 55);
  CHECK(k.p == Approx(0.00180327581369255).epsilon(1e-12));
  const std::vector<double> xt = {1, 2, 2, 3, 4, 4, 4, 5, 6, 7}, yt = {2, 1, 3, 3, 5, 4, 6, 6, 8, 7};
  const auto st = correlation_test(xt, yt, CorrelationMethod::spearman);
  CHECK_FALSE(st.exact);
  CHECK(st.ties);
  CHECK(st.estimate == Approx(9.38120959995470e-01).epsilon(1e-13));
  CHECK(st.statistic == Approx(1.02100416007475e+01).epsilon(1e-11));
  CHECK(st.p == Approx(5.95022070769685e-05).epsilon(1e-11));
  const auto kt = correlation_test(xt, yt, CorrelationMethod::kendall);
  CHECK_FALSE(kt.exact);
  CHECK(kt.estimate == Approx(0.83356963940169648).epsilon(1e-14));
  CHECK(kt.statistic == Approx(3.21505575946530442).epsilon(1e-13));
  CHECK(kt.p == Approx(0.00130419186293635).epsilon(1e-11));
}

// R 4.2: set.seed(1); u <- round(runif(60)*1000)/10; v <- round((u + runif(60)*80)*10)/10
//   (60 values of u without ties; v has one tie): the lists below are paste(u) and paste(v).
//   cor.test(u, v, method="spearman")  # rho 0.793203573340974 S 7442.60339545834 p 4.17643729684920e-14
//   cor.test(u, v, method="kendall")   # tau 0.592822854974768 z 6.69058259649293 p 2.22283853134854e-11
TEST_CASE("Kendall's normal approximation for n >= 50", "[correlation][R]") {
  const std::vector<double> u = {26.6, 37.2, 57.3, 90.8, 20.2, 89.8, 94.5, 66.1, 62.9, 6.2, 20.6, 17.7,
                                 68.7, 38.4, 77,   49.8, 71.8, 99.2, 38,   77.7, 93.5, 21.2, 65.2, 12.6,
                                 26.7, 38.6, 1.3,  38.2, 87,   34,   48.2, 60,   49.4, 18.6, 82.7, 66.8,
                                 79.4, 10.8, 72.4, 41.1, 82.1, 64.7, 78.3, 55.3, 53,   78.9, 2.3,  47.7,
                                 73.2, 69.3, 47.8, 86.1, 43.8, 24.5, 7.1,  9.9,  31.6, 51.9, 66.2, 40.7};
  const std::vector<double> v = {99.6,  60.7,  94,    117.4, 72.3,  110.4, 132.8, 127.4, 69.6,  76.2,
                                 47.7,  84.9,  96.4,  65.1,  115.1, 121.2, 140.9, 130.4, 100.2, 154.5,
                                 128.3, 78.2,  97.2,  38.6,  87.3,  54.8,  58.2,  47.9,  106.6, 45.5,
                                 67.4,  64.7,  100.8, 88.7,  145,   130.6, 115.8, 43.6,  137.3, 89.5,
                                 134.5, 93,    99.9,  134.7, 103.7, 96,    12.6,  85.9,  147.1, 117.2,
                                 125.9, 144.6, 72.3,  59,    19,    10.9,  88.8,  60.2,  101.9, 91.9};
  const auto s = correlation_test(u, v, CorrelationMethod::spearman);
  CHECK_FALSE(s.exact);
  CHECK(s.estimate == Approx(7.93203573340974e-01).epsilon(1e-13));
  CHECK(s.p == Approx(4.17643729684920e-14).epsilon(1e-9));
  const auto k = correlation_test(u, v, CorrelationMethod::kendall);
  CHECK_FALSE(k.exact);
  CHECK(k.estimate == Approx(5.92822854974768e-01).epsilon(1e-13));
  CHECK(k.statistic == Approx(6.69058259649293).epsilon(1e-12));
  CHECK(k.p == Approx(2.22283853134854e-11).epsilon(1e-9));
}

// R 4.2: v <- c("gmm","gmb","vma_pct","air_voids_pct"); p over the lower triangle
//   (i in 2:4, j in 1:(i-1)) of cor.test(d[[v[i]]], d[[v[j]]], method=m)$p.value; p.adjust(p, "holm")
// pearson  p 0.006152136337900599 0.002223933085649821 0.000796414977305929 0.363701112338671639
//            0.524586568675648346 0.972357939482145106
//          holm 0.02460854535160240 0.01111966542824911 0.00477848986383557 1 1 1
// spearman p 0.00579537319943972 0.05888999118165785 0.00227377839525798 0.37859496128192693
//            0.91452989094669235 0.71503224500590024
//          holm 0.0289768659971986 0.2355599647266314 0.0136426703715479 1 1 1
TEST_CASE("Holm-adjusted p across a correlation matrix", "[correlation][R]") {
  const std::vector<std::string> names = {"gmm", "gmb", "vma_pct", "air_voids_pct"};
  const std::vector<double> pp = {0.006152136337900599, 0.002223933085649821, 0.000796414977305929,
                                  0.363701112338671639, 0.524586568675648346, 0.972357939482145106};
  const std::vector<double> ph = {0.02460854535160240, 0.01111966542824911, 0.00477848986383557, 1, 1, 1};
  const std::vector<double> sp = {0.00579537319943972, 0.05888999118165785, 0.00227377839525798,
                                  0.37859496128192693, 0.91452989094669235, 0.71503224500590024};
  const std::vector<double> sh = {0.0289768659971986, 0.2355599647266314, 0.0136426703715479, 1, 1, 1};
  for (auto method : {CorrelationMethod::pearson, CorrelationMethod::spearman}) {
    const auto m = correlation_matrix({gmm, gmb, vma, voids}, names, method);
    const auto h = adjust_p(m, PAdjust::holm);
    const auto& p = method == CorrelationMethod::pearson ? pp : sp;
    const auto& hp = method == CorrelationMethod::pearson ? ph : sh;
    std::size_t c = 0;
    for (int i = 1; i < 4; ++i)
      for (int j = 0; j < i; ++j, ++c) {
        CHECK(m.p(i, j) == Approx(p[c]).epsilon(1e-10));
        CHECK(h(i, j) == Approx(hp[c]).epsilon(1e-10));
        CHECK(h(j, i) == h(i, j));
      }
    CHECK(h(0, 0) == 0);
  }
}
