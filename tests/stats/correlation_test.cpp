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
