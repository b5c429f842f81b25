// Composite particles (Section 4.3.1, Eq 4.1) and gradation sampling.
#include <catch2/catch.hpp>

#include <limits>

#include <cmath>
#include <numbers>
#include <random>

#include "mix/dem/gyratory.hpp"
#include "dem/particles.hpp"  // private header (libmix/src)

using namespace mix::dem;
constexpr double pi = std::numbers::pi;

TEST_CASE("non-sphericity of Eq 4.1: R2/R1 = 0.5 gives S = 0.117 (Section 4.3.1)", "[dem][particles]") {
  CHECK(nonsphericity(0.5) == Approx(0.117).margin(0.0005));
  CHECK(nonsphericity(0.0) == Approx(0.0).margin(1e-12));  // L = 2R1, R = R1
  // by hand for 1.0: L = 2 + 1/√2, R = 1.5
  CHECK(nonsphericity(1.0) == Approx(1.0 - (2.0 + 1.0 / std::sqrt(2.0)) / 3.0).epsilon(1e-12));
}

TEST_CASE("composite volume equals the two spheres minus their lens", "[dem][particles]") {
  const double r1 = 1.0, r2 = 0.5, d = r1;
  const double lens = pi * std::pow(r1 + r2 - d, 2) *
                      (d * d + 2 * d * r2 - 3 * r2 * r2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1 * r1) / (12 * d);
  const auto g = composite_geometry(r1, r2);
  CHECK(g.volume == Approx(4.0 / 3.0 * pi * (r1 * r1 * r1 + r2 * r2 * r2) - lens).epsilon(1e-12));
  // a lone sphere: I = 2/5 V R²
  const auto s = composite_geometry(1.0, 0.0);
  CHECK(s.volume == Approx(4.0 / 3.0 * pi).epsilon(1e-12));
  CHECK(s.inertia_axial == Approx(0.4 * s.volume).epsilon(1e-12));
  CHECK(s.inertia_transverse == Approx(0.4 * s.volume).epsilon(1e-12));
}

TEST_CASE("composite volume, centroid and inertia agree with Monte Carlo (Section 4.3.1)", "[dem][particles]") {
  for (double ratio : {0.5, 0.8}) {
    const auto g = composite_geometry(1.0, ratio);
    const auto mc = monte_carlo_composite(1.0, ratio, 4000000, 1);
    INFO("ratio " << ratio);
    CHECK(std::fabs(mc.volume - g.volume) < 4.0 * mc.volume_std_error);
    CHECK(mc.volume == Approx(g.volume).epsilon(0.003));
    CHECK(mc.centroid_z == Approx(-g.z_main).epsilon(0.01));  // main centre at z=0 in the MC frame
    CHECK(mc.inertia_axial == Approx(g.inertia_axial).epsilon(0.005));
    CHECK(mc.inertia_transverse == Approx(g.inertia_transverse).epsilon(0.005));
  }
}

TEST_CASE("composite scaled to a sieve size keeps the sphere-equivalent volume", "[dem][particles]") {
  const auto g = composite_for_diameter(4e-3, 0.5);
  CHECK(g.volume == Approx(pi / 6.0 * 64e-9).epsilon(1e-10));
  CHECK(g.r2 == Approx(0.5 * g.r1).epsilon(1e-12));
}

namespace {
mix::gradation::Gradation indiana() { return calibration_mix().gradation; }  // Table 5.3
}  // namespace

TEST_CASE("coarse size classes follow the gradation by mass", "[dem][particles]") {
  const auto c = coarse_size_classes(indiana(), 2.36);
  REQUIRE(c.size() == 4);
  CHECK(c[0].lower_mm == 2.36);
  CHECK(c[0].mass_fraction == Approx((60.1 - 38.1) / 61.9).epsilon(1e-12));
  CHECK(c[1].mass_fraction == Approx((71.7 - 60.1) / 61.9).epsilon(1e-12));
  CHECK(c[3].mass_fraction == Approx((100.0 - 95.6) / 61.9).epsilon(1e-12));
  std::mt19937_64 rng(3);
  const auto d = sample_diameters(c, 4000, rng);
  REQUIRE(d.size() == 4000);
  double m[4] = {0, 0, 0, 0}, total = 0;
  for (double x : d) {
    REQUIRE(x >= 2.36e-3);
    REQUIRE(x <= 12.5e-3);
    const int k = x < 4.75e-3 ? 0 : x < 6.3e-3 ? 1 : x < 9.5e-3 ? 2 : 3;
    m[k] += x * x * x;
    total += x * x * x;
  }
  CHECK(m[0] / total == Approx(c[0].mass_fraction).margin(0.03));
  CHECK(m[2] / total == Approx(c[2].mass_fraction).margin(0.05));
}

TEST_CASE("a small specimen's mass per class stays at the gradation (stratified sizes)", "[dem][particles]") {
  // 300 particles of Table 5.3: the 9.5-12.5 mm class has only a few particles, whose
  // mass would scatter widely with independent quantiles.
  const auto c = coarse_size_classes(indiana(), 2.36);
  const double edge[4] = {4.75e-3, 6.3e-3, 9.5e-3, 12.5e-3};
  auto cls = [&](double x) { return x < edge[0] ? 0 : x < edge[1] ? 1 : x < edge[2] ? 2 : 3; };
  double sq_strat[4] = {0, 0, 0, 0}, sq_iid[4] = {0, 0, 0, 0};
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::mt19937_64 rng(seed);
    const auto d = sample_diameters(c, 300, rng);
    double m[4] = {0, 0, 0, 0}, mi[4] = {0, 0, 0, 0}, total = 0, total_iid = 0;
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double x : d) {
      const int k = cls(x);
      m[k] += x * x * x;
      total += x * x * x;
      // the same class counts with independent quantiles, for comparison
      const double a = c[std::size_t(k)].lower_mm * 1e-3, b = c[std::size_t(k)].upper_mm * 1e-3;
      const double y = 1.0 / std::sqrt(1 / (a * a) - u(rng) * (1 / (a * a) - 1 / (b * b)));
      mi[k] += y * y * y;
      total_iid += y * y * y;
    }
    for (int k = 0; k < 4; ++k) {
      sq_strat[k] += std::pow(m[k] / total / c[std::size_t(k)].mass_fraction - 1, 2);
      sq_iid[k] += std::pow(mi[k] / total_iid / c[std::size_t(k)].mass_fraction - 1, 2);
    }
  }
  // The three lower classes hold about 250, 29 and 21 particles; the top class (7 % of
  // the mass) one, whose mass is set by the rounding of its expected count of 1.4.
  for (int k = 0; k < 3; ++k) {
    const double rms = std::sqrt(sq_strat[k] / seeds), rms_iid = std::sqrt(sq_iid[k] / seeds);
    INFO("class " << k << ": relative RMS deviation of its mass fraction " << rms << " (iid " << rms_iid << ")");
    CHECK(rms < 0.6 * rms_iid);
    CHECK(rms < 0.04);
  }
}

TEST_CASE("gradation errors name the sieve", "[dem][particles]") {
  mix::gradation::Gradation g = indiana();
  g.percent_passing[3] = 80;  // 4.75 mm above 6.3 mm
  CHECK_THROWS_WITH(coarse_size_classes(g, 2.36), Catch::Contains("decreases"));
  mix::gradation::Gradation fine;
  fine.size_mm = {2.36, 1.18};
  fine.percent_passing = {100, 60};
  CHECK_THROWS_WITH(coarse_size_classes(fine, 2.36), Catch::Contains("no aggregate is retained"));
  // A sieve listed twice made a zero-width size class whose sampling never ended.
  mix::gradation::Gradation twice = indiana();
  twice.size_mm[1] = twice.size_mm[0];
  twice.percent_passing[1] = 99;
  CHECK_THROWS_WITH(coarse_size_classes(twice, 2.36), "gradation: the 12.5 mm sieve is listed twice");
  mix::gradation::Gradation nan_passing = indiana();
  nan_passing.percent_passing[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(coarse_size_classes(nan_passing, 2.36), Catch::Contains("outside 0..100"));
  mix::gradation::Gradation inf_sieve = indiana();
  inf_sieve.size_mm[0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(coarse_size_classes(inf_sieve, 2.36), Catch::Contains("not a positive size"));
}

TEST_CASE("mix volumes per 100 g (Indiana Cat 3 N50, Table 4.1)", "[dem][particles]") {
  MixDesign mix;
  mix.gradation = indiana();
  mix.pb_pct = 6.0;
  mix.gsb = 2.692;
  mix.gb = 1.03;
  mix.gmm = 2.537;
  const auto v = mix_volumes(mix);
  // V_ca = 94 × 0.619 / 2.692, V_FAM = 100/2.537 − V_ca (by hand)
  CHECK(v.v_ca == Approx(94.0 * 0.619 / 2.692).epsilon(1e-9));
  CHECK(v.v_fam == Approx(100.0 / 2.537 - 94.0 * 0.619 / 2.692).epsilon(1e-9));
  CHECK(v.phi_vol == Approx(1.2142).epsilon(1e-3));
  // fines V_fines = 94 × 0.381 / 2.692 = 13.304 cm³ of the 17.80 cm³ of FAM (by hand)
  CHECK(v.v_fines == Approx(94.0 * 0.381 / 2.692).epsilon(1e-9));
  CHECK(v.fines_fraction_of_fam == Approx(13.3039 / 17.8025).epsilon(1e-4));
  mix.gmm = 5.0;
  CHECK_THROWS_WITH(mix_volumes(mix), Catch::StartsWith("gmm"));
}
