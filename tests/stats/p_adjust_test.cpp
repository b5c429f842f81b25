// Holm and Bonferroni adjustment against R's p.adjust.
#include <catch2/catch.hpp>

#include <cmath>

#include "mix/error.hpp"
#include "mix/stats/p_adjust.hpp"

using namespace mix::stats;

// R 4.2:
//   options(digits=15); p <- c(0.01,0.04,0.03,0.005,NA,0.2,0.5)
//   p.adjust(p, "holm")        # 0.05 0.12 0.12 0.03 NA 0.40 0.50
//   p.adjust(p, "bonferroni")  # 0.06 0.24 0.18 0.03 NA 1.00 1.00
TEST_CASE("p_adjust matches R's p.adjust", "[p_adjust]") {
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005, NAN, 0.2, 0.5};
  const std::vector<double> holm = {0.05, 0.12, 0.12, 0.03, NAN, 0.40, 0.50};
  const std::vector<double> bonf = {0.06, 0.24, 0.18, 0.03, NAN, 1.00, 1.00};
  const auto h = p_adjust(p, PAdjust::holm), b = p_adjust(p, PAdjust::bonferroni);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::isnan(p[i])) {
      CHECK(std::isnan(h[i]));
      CHECK(std::isnan(b[i]));
      continue;
    }
    CHECK(h[i] == Approx(holm[i]).epsilon(1e-14));
    CHECK(b[i] == Approx(bonf[i]).epsilon(1e-14));
  }
  CHECK(p_adjust(p, PAdjust::none)[0] == 0.01);
  CHECK(parse_p_adjust("holm") == PAdjust::holm);
  CHECK_THROWS_WITH(parse_p_adjust("fdr", "--adjust"), Catch::Contains("--adjust must be 'none', 'bonferroni' or 'holm'"));
}
