// The report's Chapter 3 trial simulations (Section 3.2) as tests of the gyratory driver:
// uniform spheres r = 1.0 ± 0.2 mm in a simple viscous fluid (Eqs 3.3–3.4). Fig 3.4,
// chamber size; Fig 3.5, inter-particle friction. (Fig 3.6, viscosity, is in
// gyratory_test.cpp.) Each specimen is one seed; the checks are sized to the seed-to-seed
// scatter measured for these specimens (about 0.1–0.2 %Gmm at μ ≤ 0.2).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mix/dem/gyratory.hpp"

using namespace mix::dem;

namespace {
// d = 1.6–2.4 mm, all of it explicit (cut at 1.6 mm); the fluid is the binder of a 5 %
// mix (Gmm from Gse = Gsb = 2.65), V_ca/V_FAM = 7.4
MixDesign chapter3_mix() {
  MixDesign mix;
  mix.gradation.size_mm = {2.4, 1.6};
  mix.gradation.percent_passing = {100.0, 0.0};
  mix.coarse_cut_mm = 1.6;
  mix.pb_pct = 5.0;
  mix.gsb = 2.65;
  mix.gb = 1.03;
  mix.gmm = 100.0 / (95.0 / 2.65 + 5.0 / 1.03);
  return mix;
}
GyratorySettings chapter3_settings(double diameter_mm, double friction) {
  GyratorySettings s;
  s.diameter_mm = diameter_mm;
  s.gyrations = 6;  // "steady state in about 5 gyrations" (Section 3.2)
  s.shape = Shape::sphere;
  s.lubrication = LubricationModel::newtonian;
  s.material.friction = friction;
  s.threads = 1;  // one thread: reproducible on any machine, and no spinning on a busy one
  s.stiffness_reduction = 100;  // the Section 3.2 trial numerics these checks were set up with
  // which overlap ~2 % of d on average, beyond the prediction limit of 1.5 % (RunChecks)
  s.checks.max_mean_overlap = 0.04;
  s.checks.max_overlap = 0.2;
  return s;
}
}  // namespace

TEST_CASE("chamber size: the wall effect shrinks like 1/D as the mould grows (report Fig 3.4)",
          "[dem][gyratory][slow]") {
  // D = 7.07, 10 and 14.1 d_max (d_max = 2.4 mm): 625, 1760 and 4930 spheres
  const double d_max = 2.4;
  std::vector<double> sizes{7.07 * d_max, 10.0 * d_max, 14.1 * d_max}, phi;
  for (double d : sizes) {
    const auto r = simulate_gyratory(chapter3_mix(), chapter3_settings(d, 0.165));
    REQUIRE(r.percent_gmm.size() == 6);
    phi.push_back(r.percent_gmm.back());
  }
  INFO("%Gmm at N = 6: " << phi[0] << ", " << phi[1] << ", " << phi[2]);
  // larger moulds pack denser (the wall layer is looser), by less at each step
  CHECK(phi[1] > phi[0] + 0.5);
  CHECK(phi[2] > phi[1] + 0.3);
  const double step1 = phi[1] - phi[0], step2 = phi[2] - phi[1];
  CHECK(step2 < step1);
  // and by what a wall layer of fixed thickness predicts, φ(D) = φ∞ − c/D: the two
  // slopes against 1/D agree within 35 %
  const double slope1 = step1 / (1 / sizes[0] - 1 / sizes[1]), slope2 = step2 / (1 / sizes[1] - 1 / sizes[2]);
  INFO("slopes against 1/D: " << slope1 << ", " << slope2 << " %Gmm mm");
  CHECK(slope2 == Approx(slope1).epsilon(0.35));
}

TEST_CASE("friction: gyration compacts best near mu = 0.2, high friction compacts less and fluctuates (report Fig 3.5)",
          "[dem][gyratory][slow]") {
  struct Run {
    double gain = 0, final = 0, max_drop = 0;
  };
  auto run = [](double mu) {
    const auto r = simulate_gyratory(chapter3_mix(), chapter3_settings(7.07 * 2.4, mu));
    REQUIRE(r.percent_gmm.size() == 6);
    Run o;
    o.gain = r.percent_gmm.back() - r.percent_gmm.front();  // densification by gyrating, N = 1 → 6
    o.final = r.percent_gmm.back();
    for (std::size_t i = 1; i < r.percent_gmm.size(); ++i)
      o.max_drop = std::max(o.max_drop, r.percent_gmm[i - 1] - r.percent_gmm[i]);
    return o;
  };
  const Run lo = run(0.01), mid = run(0.2), hi = run(0.8);
  INFO("mu 0.01 / 0.2 / 0.8: gain N=1..6 " << lo.gain << " / " << mid.gain << " / " << hi.gain << ", %Gmm(6) "
       << lo.final << " / " << mid.final << " / " << hi.final << ", largest drop " << lo.max_drop << " / "
       << mid.max_drop << " / " << hi.max_drop);
  // from 0.01 to 0.2 gyrating does more (nearly frictionless spheres are already dense
  // under the static load); at 0.8 the specimen stays far looser ...
  CHECK(mid.gain > lo.gain + 0.1);
  CHECK(hi.final < mid.final - 2.0);
  // ... and, as the report notes, high friction brings large unphysical fluctuations:
  // the curve goes down as well as up
  CHECK(lo.max_drop < 0.1);
  CHECK(mid.max_drop < 0.1);
  CHECK(hi.max_drop > 0.2);
}
