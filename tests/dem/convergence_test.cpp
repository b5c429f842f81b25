// Convergence of the compaction numerics at the prediction defaults (issue 6): compacting
// the same specimen with the time compression k, the stiffness reduction or dt/t_R halved
// moves the predicted (mean) %Gmm curve by less than 0.3 %Gmm. The full-size check (300
// particles, 50 gyrations, two specimens) is bench/dem_convergence.sh; this is its small
// version: two 150-particle specimens, 20 gyrations.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "mix/dem/gyratory.hpp"

using namespace mix::dem;

namespace {
MixDesign rep_sp5() {  // Table 5.9 Rep. SP5 gradation, Table 5.11 volumetrics
  MixDesign mix;
  mix.gradation.size_mm = {12.5, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
  mix.gradation.percent_passing = {98.9, 90.7, 55.7, 42.2, 30.5, 18.6, 8.6, 4.3, 2.5};
  mix.pb_pct = 5.7;
  mix.gsb = 2.72;
  mix.gb = 1.03;
  mix.gmm = 2.504;
  return mix;
}
GyratorySettings base_settings() {
  GyratorySettings s;  // the prediction defaults (E/5, k = 400, dt = 0.6 t_R), a small specimen
  s.particles = 150;
  s.gyrations = 20;
  s.seed = 1;
  s.threads = 1;
  return s;
}
constexpr int kSpecimens = 2;  // seeds 1-2, as the bench
double max_change(const ReplicateSummary& a, const ReplicateSummary& b) {
  REQUIRE(a.mean.size() == b.mean.size());
  double m = 0;
  for (std::size_t i = 0; i < a.mean.size(); ++i) m = std::max(m, std::abs(a.mean[i] - b.mean[i]));
  return m;
}
}  // namespace

TEST_CASE("halving k, the stiffness reduction or dt changes the curve by < 0.3 %Gmm", "[dem][convergence]") {
  const auto mix = rep_sp5();
  const auto base = base_settings();
  const auto ref = simulate_replicates(mix, base, kSpecimens);
  REQUIRE(ref.mean.size() == 20);
  REQUIRE(ref.runs.size() == std::size_t(kSpecimens));
  CHECK(ref.mean.back() > ref.mean.front() + 5);  // it compacts

  auto half_k = base;
  half_k.time_compression /= 2;
  auto half_stiffness = base;
  half_stiffness.stiffness_reduction /= 2;
  auto half_dt = base;
  half_dt.dt_fraction = effective_dt_fraction(base) / 2;  // 0.3 t_R: half the FAM law's default step
  for (const auto* s : {&half_k, &half_stiffness, &half_dt}) {
    const auto r = simulate_replicates(mix, *s, kSpecimens);
    // the loose specimens are prepared with fixed numerics, so only the compaction differs
    for (int i = 0; i < kSpecimens; ++i) CHECK(r.runs[std::size_t(i)].loose_percent_gmm == ref.runs[std::size_t(i)].loose_percent_gmm);
    const double change = max_change(r, ref);
    INFO("k " << s->time_compression << ", E/" << s->stiffness_reduction << ", dt " << effective_dt_fraction(*s)
              << " t_R: max change " << change << " %Gmm");
    CHECK(change < 0.3);
    // the step is far inside its convergence (0.6 -> 0.3 t_R moved 300-particle specimens by
    // at most 0.03 %Gmm, docs/dem/validation.md, Time step): a default past it would show here
    if (s == &half_dt) CHECK(change < 0.1);
  }
}

TEST_CASE("the same check resolves the non-converged E/100 numerics", "[dem][convergence]") {
  // README: at E/100 the stiffness halving moved the curve by 0.47 %Gmm (300 particles);
  // the small specimens must show it too, or the test above could not fail
  const auto mix = rep_sp5();
  auto soft = base_settings();
  soft.stiffness_reduction = 100;
  soft.checks.max_mean_overlap = 0.04;  // E/100 overlaps ~2 % of d: the unconverged numerics this case is about
  soft.checks.max_overlap = 0.2;
  auto half = soft;
  half.stiffness_reduction = 50;
  const double change = max_change(simulate_replicates(mix, half, kSpecimens), simulate_replicates(mix, soft, kSpecimens));
  INFO("E/100 -> E/50: max change " << change << " %Gmm");
  CHECK(change > 0.3);
}
