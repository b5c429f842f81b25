// The FAM composition law (GyratorySettings::fines_jamming_fraction, docs/dem/model.md
// Eq 3.12) against the default x_air = V_air/V_FAM, on the binder response of Indiana
// Cat 3 (Table 5.3 gradation, Gse 2.798 held: Gmm 2.557 at Pb 5.5, 2.517 at Pb 6.5).
// Reduced size (150 particles, 20 gyrations, one seed) for CI; label `long`. The full-size
// numbers (300 particles, 50 gyrations) are in docs/dem/validation.md.
#include <catch2/catch.hpp>

#include "mix/dem/gyratory.hpp"

using namespace mix::dem;

namespace {
MixDesign cat3(double pb, double gmm) {
  MixDesign mix;
  mix.gradation.size_mm = {12.5, 9.5, 6.3, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
  mix.gradation.percent_passing = {100.0, 95.6, 71.7, 60.1, 38.1, 24.6, 16.1, 9.5, 5.3, 4.0};
  mix.pb_pct = pb;
  mix.gsb = 2.692;
  mix.gb = 1.03;
  mix.gmm = gmm;
  return mix;
}

double final_percent_gmm(const MixDesign& mix, double fines_jamming) {
  GyratorySettings s;
  s.particles = 150;
  s.gyrations = 20;
  s.threads = 1;
  s.seed = 1;
  s.fines_jamming_fraction = fines_jamming;
  return simulate_gyratory(mix, s).percent_gmm.back();
}
}  // namespace

TEST_CASE("the FAM composition law strengthens the binder response (Cat 3, Pb 5.5 to 6.5)", "[dem][long]") {
  const auto lean = cat3(5.5, 2.557), rich = cat3(6.5, 2.517);
  // phi* = the Cat 3 N50 design's own V_fines/V_FAM: its calibration is unchanged
  const double phi_star = mix_volumes(cat3(6.0, 2.537)).fines_fraction_of_fam;
  REQUIRE(phi_star == Approx(0.7473).epsilon(1e-4));
  // the volumetric reason: at the same air voids the richer FAM is farther from jamming
  GyratorySettings s;
  s.fines_jamming_fraction = phi_star;
  CHECK(fam_air_dilation(mix_volumes(rich), s, 0.1) > fam_air_dilation(mix_volumes(lean), s, 0.1) + 0.03);
  const double d_lean = final_percent_gmm(lean, 0), d_rich = final_percent_gmm(rich, 0);
  const double c_lean = final_percent_gmm(lean, phi_star), c_rich = final_percent_gmm(rich, phi_star);
  INFO("default law " << d_lean << " -> " << d_rich << ", composition law " << c_lean << " -> " << c_rich);
  // measured (release build): default 91.13 -> 88.29, composition 90.59 -> 88.70 at N = 20;
  // the lean FAM (V_fines/V_FAM 0.770 > phi*) is stiffer, the rich one (0.726) softer
  CHECK(c_lean < d_lean);
  CHECK(c_rich > d_rich);
  CHECK((c_rich - c_lean) - (d_rich - d_lean) > 0.5);
}
