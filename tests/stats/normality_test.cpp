// Shapiro–Wilk (Royston 1995) against R's shapiro.test.
#include <catch2/catch.hpp>

#include <cmath>

#include "mix/error.hpp"
#include "mix/stats/normality.hpp"

using namespace mix::stats;

// R 4.2:
//   options(digits=15)
//   for (x in list(c(2.1,3.4,1.9,5.6,4.4), c(1,2,4), c(2.3,2.9,3.1,3.3,3.8,4.0,4.1,5.5,6.9,9.7),
//                  c(0.5,1.2,1.9,2.2,2.8,3.1,3.3,3.9,4.4,4.8,5.1,5.9,6.6,7.2,8.8,9.9,12.5,15.1,20.3,31.0))) {
//     t <- shapiro.test(x); cat(format(c(t$statistic, t$p.value), digits=15), "\n") }
// 0.932084939601524 0.610655905055095
// 0.964285714285714 0.636886845028963
// 0.840617357146126 0.044882098295254
// 0.783511238754425854 0.000495511657929643
TEST_CASE("Shapiro-Wilk W and p as R's shapiro.test", "[normality][R]") {
  struct Case {
    std::vector<double> x;
    double w, p;
  };
  const std::vector<Case> cases = {
      {{2.1, 3.4, 1.9, 5.6, 4.4}, 0.932084939601524, 0.610655905055095},
      {{1, 2, 4}, 0.964285714285714, 0.636886845028963},
      {{2.3, 2.9, 3.1, 3.3, 3.8, 4.0, 4.1, 5.5, 6.9, 9.7}, 0.840617357146126, 0.044882098295254},
      {{0.5, 1.2, 1.9, 2.2, 2.8, 3.1, 3.3, 3.9, 4.4, 4.8, 5.1, 5.9, 6.6, 7.2, 8.8, 9.9, 12.5, 15.1, 20.3, 31.0},
       0.783511238754425854, 0.000495511657929643},
  };
  for (const auto& c : cases) {
    const auto r = shapiro_wilk(c.x);
    CHECK(r.n == c.x.size());
    CHECK(r.w == Approx(c.w).epsilon(1e-13));
    CHECK(r.p == Approx(c.p).epsilon(1e-11));
    // Shift and scale invariant (the ANOVA passes centred residuals).
    std::vector<double> y;
    for (double v : c.x) y.push_back(100 - 0.5 * v);
    CHECK(shapiro_wilk(y).w == Approx(c.w).epsilon(1e-12));
  }
}

TEST_CASE("Shapiro-Wilk refuses what it cannot test", "[normality][errors]") {
  CHECK_THROWS_AS(shapiro_wilk({1, 2}), mix::InputError);
  CHECK_THROWS_WITH(shapiro_wilk({3, 3, 3, 3}), Catch::Contains("identical"));
  CHECK(shapiro_wilk({1, 2, NAN, 4}).n == 3);
}
