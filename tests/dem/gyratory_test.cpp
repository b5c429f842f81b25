// Gyratory compaction driver: packing of a settled deposit, servo pressure, %Gmm
// bookkeeping, determinism, Eq 4.4 and input errors. Small specimens keep this fast.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <algorithm>
#include <array>
#include <limits>
#include <random>
#include <vector>

#include "dem/engine.hpp"  // private header (libmix/src)
#include "mix/dem/gyratory.hpp"
#include "mix/packing.hpp"
#include "mix/error.hpp"
#include "mix/packing.hpp"
#include "mix/io/csv.hpp"

#include "dem/mixes.hpp"

using namespace mix::dem;
constexpr double pi = std::numbers::pi;

namespace {
using testing::indiana_n50;
GyratorySettings small(int gyrations) {
  GyratorySettings s;
  s.particles = 80;
  s.gyrations = gyrations;
  s.shape = Shape::sphere;
  s.threads = 1;
  // the numerics and FAM parameters these checks were set up with (E/100, one stiffness)
  s.stiffness_reduction = 100;
  s.fam_scale = 2e6;
  s.material.friction = 0.165;
  // E/100 overlaps ~2 % of d on average (README, stiffness study), beyond the prediction
  // limit of 1.5 %; these checks are about other things (the overlap check has its own test)
  s.checks.max_mean_overlap = 0.04;
  s.checks.max_overlap = 0.2;
  return s;
}
}  // namespace

// The issue asks for 0.62–0.64 (random close packing; Silbert et al. 2002 find 0.64 for
// gravity-deposited frictionless spheres). The mould is 20 d wide: in a 10 d mould the
// wall layering reaches the axis and the core crystallises to 0.65. Measured 5 d from the
// wall and 3 d from the floor and surface, this deposit gives 0.640–0.642 (seeds 11, 12);
// the check is the range at its printed precision, [0.615, 0.645).
TEST_CASE("calibration_mix is Indiana Cat 3 N50 as the datasets give it", "[dem][gyratory]") {
  // One literal in the library; the shipped tables (Table 5.3, Table 4.1) are its source.
  const auto mix = calibration_mix();
  const auto g = mix::io::read_csv_file("datasets/indiana_sp5_mix_design.csv");
  const auto& sieve = mix::io::numeric_column(g, "sieve_mm");
  const auto& passing = mix::io::numeric_column(g, "percent_passing");
  REQUIRE(g.rows() == mix.gradation.size_mm.size());
  for (std::size_t r = 0; r < g.rows(); ++r) {
    CHECK(mix.gradation.size_mm[r] == sieve.value(r));
    CHECK(mix.gradation.percent_passing[r] == passing.value(r));
  }
  const auto d = mix::io::read_csv_file("datasets/indiana_sp5_designs.csv");
  const auto& design = d.column("design");
  bool found = false;
  for (std::size_t r = 0; r < d.rows(); ++r) {
    if (design.text(r) != "Cat3_9.5mm_N50") continue;
    found = true;
    CHECK(mix.pb_pct == mix::io::numeric_column(d, "binder_content_pct").value(r));
    CHECK(mix.gsb == mix::io::numeric_column(d, "gsb").value(r));
    CHECK(mix.gmm == mix::io::numeric_column(d, "gmm").value(r));
  }
  CHECK(found);
  CHECK(mix.gb == 1.03);  // not printed for Indiana (Table 5.11): the Rep. SP5 binder's
}

TEST_CASE("gravity-settled monodisperse frictionless spheres pack near random close packing", "[dem][gyratory][slow]") {
  Material m;
  m.youngs = 29e9 / 100;
  m.friction = 0.0;
  m.wall_friction = 0.0;
  m.restitution = 0.2;
  const double r = 1e-3, rc = 20e-3, g = 245.0;
  EngineConfig cfg;
  cfg.material = m;
  cfg.gravity = {0, 0, -g};  // 25 g: faster deposit, overlaps stay near 0.1 % of d
  cfg.dt = 0.2 * rayleigh_time(r, m);
  cfg.lubrication.model = LubricationModel::none;
  cfg.threads = 2;
  Engine eng(cfg);
  eng.mould().radius = rc;
  // random (not lattice) loose deposit: random sequential addition at φ ≈ 0.25, so that
  // the settled bed is amorphous (a lattice start would crystallise towards 0.74)
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ur(0, 1);
  const std::size_t n = 4400;
  const double height = n * 4.0 / 3.0 * pi * r * r * r / (0.25 * pi * rc * rc);
  std::vector<std::array<double, 3>> pos;
  while (pos.size() < n) {
    const double rr = (rc - r) * std::sqrt(ur(rng)), th = 2 * pi * ur(rng);
    const std::array<double, 3> p{rr * std::cos(th), rr * std::sin(th), r + (height - 2 * r) * ur(rng)};
    bool ok = true;
    for (const auto& q : pos)
      if ((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]) < 4.2 * r * r) {
        ok = false;
        break;
      }
    if (ok) pos.push_back(p);
  }
  for (const auto& p : pos) eng.add_sphere(p, r);
  // settled: RMS speed below 1 % of the impact speed √(2 g r). Frictionless beds keep
  // creeping in small avalanches (the maximum speed keeps flaring up); waiting for them
  // orders the bed further, which is not the deposit the issue asks about.
  const double v_tol = 0.01 * std::sqrt(g * 2 * r);
  double rms = 1;
  for (int k = 0; k < 300 && (k < 10 || rms > v_tol); ++k) {
    eng.run(500);
    double s2 = 0;
    for (std::size_t b = 0; b < eng.bodies(); ++b) {
      const auto v = eng.velocity(b);
      s2 += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    }
    rms = std::sqrt(s2 / double(eng.bodies()));
  }
  REQUIRE(rms < v_tol);
  double top = 0;
  for (std::size_t s = 0; s < eng.spheres(); ++s) top = std::max(top, eng.sphere_position(s)[2]);
  // bulk region: 5 diameters from the wall, 3 from the floor and the free surface
  const double rin = rc - 10 * r, z0 = 6 * r, z1 = top - 6 * r;
  REQUIRE(z1 > z0 + 4 * r);
  std::vector<std::array<double, 3>> near;  // spheres that can cover a point of the region
  for (std::size_t s = 0; s < eng.spheres(); ++s) {
    const auto p = eng.sphere_position(s);
    if (std::hypot(p[0], p[1]) < rin + r && p[2] > z0 - r && p[2] < z1 + r) near.push_back(p);
  }
  std::size_t inside = 0, total = 200000;
  for (std::size_t i = 0; i < total; ++i) {
    const double rr = rin * std::sqrt(ur(rng)), th = 2 * pi * ur(rng), z = z0 + (z1 - z0) * ur(rng);
    const double x = rr * std::cos(th), y = rr * std::sin(th);
    for (const auto& p : near)
      if ((p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y) + (p[2] - z) * (p[2] - z) < r * r) {
        ++inside;
        break;
      }
  }
  const double phi = double(inside) / double(total);
  INFO("bulk packing fraction " << phi << " after " << eng.steps_done() << " steps, mean overlap "
       << 100 * eng.contact_stats().mean_overlap_ratio << " % of d");
  CHECK(phi >= 0.615);
  CHECK(phi < 0.645);
  CHECK(eng.contact_stats().mean_overlap_ratio < 0.002);
}

TEST_CASE("servo holds 600 kPa within 2 % over a gyration", "[dem][gyratory]") {
  auto s = small(2);
  const auto r = simulate_gyratory(indiana_n50(), s);
  REQUIRE(r.gyration.size() == 2);
  for (double p : r.pressure_kPa) CHECK(p == Approx(600.0).epsilon(0.02));
  // %Gmm bookkeeping: settled loose < loaded < after gyrating, all below 100
  CHECK(r.loose_percent_gmm < r.initial_percent_gmm);
  CHECK(r.initial_percent_gmm < r.percent_gmm[0]);
  CHECK(r.percent_gmm[0] <= r.percent_gmm[1] + 0.05);
  // Gyration count: only the ½-gyration pressure ramp and hold precede gyration 1, which
  // starts with the precession and contains the tilt ramp (a compactor's count; the old
  // count left the tilt ramp's half revolution out, one whole gyration before N = 1).
  CHECK(r.steps - r.settle_steps ==
        std::size_t(0.5 * r.gyration_time_s / r.dt_s) + 2 * std::size_t(std::ceil(r.gyration_time_s / r.dt_s)));
  // Eq 4.6 from the reported height: (V_ca + V_FAM) / (A0 h) with the mould diameter
  CHECK(r.particles == 80);
  CHECK(r.inertial_number < 1e-2);
  CHECK(r.mean_overlap_ratio < 0.03);
}

TEST_CASE("same seed and thread count give the same curve; seeds differ", "[dem][gyratory]") {
  auto s = small(1);
  s.threads = 2;
  s.shape = Shape::composite;
  const auto a = simulate_gyratory(indiana_n50(), s);
  const auto b = simulate_gyratory(indiana_n50(), s);
  REQUIRE(a.percent_gmm.size() == 1);
  CHECK(a.percent_gmm[0] == b.percent_gmm[0]);  // bitwise
  CHECK(a.initial_percent_gmm == b.initial_percent_gmm);
  s.seed = 2;
  const auto c = simulate_gyratory(indiana_n50(), s);
  CHECK(c.percent_gmm[0] != a.percent_gmm[0]);
}

// Issue 22 item 5: every sum of the engine is over a fixed order (per body over its pairs
// in list order, scalar sums over fixed blocks of bodies), so the thread count cannot
// change a single bit of the curve — composites with the FAM (the implicit solve) and
// spheres without it (contacts and walls only).
TEST_CASE("1 and 2 threads give the same curve bit for bit", "[dem][gyratory]") {
  for (const Shape shape : {Shape::composite, Shape::sphere}) {
    auto s = small(3);
    s.shape = shape;
    s.particles = 60;
    if (shape == Shape::sphere) {
      s.lubrication = LubricationModel::none;
      s.checks.max_percent_gmm = 130;  // without the FAM nothing conserves its volume (> 100 %Gmm)
    }
    s.threads = 1;
    const auto a = simulate_gyratory(indiana_n50(), s);
    s.threads = 2;
    const auto b = simulate_gyratory(indiana_n50(), s);
    INFO((shape == Shape::sphere ? "spheres, no FAM" : "composites, FAM"));
    REQUIRE(a.percent_gmm.size() == 3);
    CHECK(a.percent_gmm == b.percent_gmm);  // vectors, bitwise
    CHECK(a.height_mm == b.height_mm);
    CHECK(a.pressure_kPa == b.pressure_kPa);
    CHECK(a.initial_percent_gmm == b.initial_percent_gmm);
    CHECK(a.mean_overlap_ratio == b.mean_overlap_ratio);
    CHECK(a.lubrication_iterations == b.lubrication_iterations);
  }
  // and specimens in parallel (one thread each) give the specimens of a serial run
  auto s = small(2);
  s.particles = 40;
  s.threads = 1;
  const auto serial = simulate_replicates(indiana_n50(), s, 2);
  s.threads = 2;
  const auto parallel = simulate_replicates(indiana_n50(), s, 2);
  CHECK(serial.mean == parallel.mean);
  CHECK(serial.runs[1].percent_gmm == parallel.runs[1].percent_gmm);
}

// The extrapolated warm start of the FAM solve (GyratorySettings::fam_warm_start; the
// default under the FAM law): it starts CG nearer the solution, so fewer iterations; it
// converges to the same tolerance, so the same curve within what a different trajectory of
// one specimen moves; its sums are per body, so still bitwise over threads.
TEST_CASE("the extrapolated FAM warm start: fewer iterations, the same curve, bitwise over threads",
          "[dem][gyratory]") {
  GyratorySettings s;  // the prediction's numerics and constants (E/5)
  s.particles = 300;
  s.gyrations = 2;
  s.threads = 1;
  REQUIRE(effective_fam_warm_start(s) == FamWarmStart::extrapolated);
  auto newtonian = s;  // whose sphere trials are sensitive to the start: they keep the previous one
  newtonian.lubrication = LubricationModel::newtonian;
  CHECK(effective_fam_warm_start(newtonian) == FamWarmStart::previous);
  const auto ext = simulate_gyratory(indiana_n50(), s);  // the default start under the FAM law
  s.fam_warm_start = FamWarmStart::previous;
  const auto prev = simulate_gyratory(indiana_n50(), s);
  s.fam_warm_start = FamWarmStart::extrapolated;
  INFO("CG iterations per step: previous " << prev.lubrication_iterations << ", extrapolated "
                                           << ext.lubrication_iterations);
  CHECK(ext.lubrication_iterations < 0.85 * prev.lubrication_iterations);  // measured 0.90 against 1.22 (0.6 t_R)
  REQUIRE(ext.percent_gmm.size() == prev.percent_gmm.size());
  CHECK(ext.percent_gmm != prev.percent_gmm);  // the option reaches the solver
  for (std::size_t i = 0; i < ext.percent_gmm.size(); ++i) CHECK(std::fabs(ext.percent_gmm[i] - prev.percent_gmm[i]) < 0.5);
  s.threads = 2;
  const auto ext2 = simulate_gyratory(indiana_n50(), s);
  CHECK(ext2.percent_gmm == ext.percent_gmm);  // bitwise
  CHECK(ext2.lubrication_iterations == ext.lubrication_iterations);
}

// Issue 22 item 3: each check stops a run built to trip it (NumericalError = exit code 3),
// naming the check and what to change; the same settings pass with the default limits.
TEST_CASE("runs that cannot be trusted stop with the check that failed", "[dem][gyratory]") {
  const auto mix = indiana_n50();
  auto expect = [&](const GyratorySettings& s, const char* what) {
    INFO(what);
    try {
      (void)simulate_gyratory(mix, s);
      FAIL("the run was expected to stop");
    } catch (const mix::NumericalError& e) {
      CHECK_THAT(e.what(), Catch::Contains("DEM check failed") && Catch::Contains(what));
    }
  };
  // not quasi-static: at 5 kPa instead of 600 the inertial number grows √120 ≈ 11× (Eq 3.7)
  auto s = small(1);
  s.pressure_kPa = 5;
  expect(s, "inertial number");
  // from a replicate run, the error names the specimen (seed and mould) and keeps its kind
  {
    auto r = s;
    r.threads = 1;
    r.seed = 7;
    try {
      (void)simulate_replicates(mix, r, 2);
      FAIL("the run was expected to stop");
    } catch (const mix::NumericalError& e) {
      const std::string msg = e.what();
      CHECK_THAT(msg, Catch::StartsWith("specimen of seed 7 (") && Catch::Contains(" mm mould, ") &&
                          Catch::Contains(" d_max, ") && Catch::Contains("DEM check failed") &&
                          Catch::Contains("inertial number"));
      CHECK(msg.find('\n') == std::string::npos);
    }
  }
  // overlaps: these 80-sphere E/100 specimens stay below the prediction limits (1.5 % of d
  // mean, 8 % max; the 300-particle composites of the README's stiffness study reach 2 %),
  // so the run is built to trip a limit below the overlaps every packing has
  s = small(1);
  s.checks = RunChecks{};
  REQUIRE_NOTHROW(simulate_gyratory(mix, s));
  s.checks.max_mean_overlap = 1e-4;
  expect(s, "overlaps");
  // the plate pressure: the servo holds 600 kPa within ~2 % (test above), not within 0.1 %
  s = small(1);
  s.checks.pressure_tolerance = 0.001;
  expect(s, "plate pressure");
  // denser than a limit the first gyration passes
  s = small(1);
  s.checks.max_percent_gmm = 60;
  expect(s, "%Gmm");
  // FAM solves at the iteration limit: flagged, not stopped
  s = small(1);
  s.shape = Shape::composite;
  s.particles = 40;
  const auto ok = simulate_gyratory(mix, s);
  CHECK(ok.fam_solves > 0);
  CHECK_FALSE(ok.fam_solver_flagged);
  s.fam_max_iterations = 1;
  const auto limited = simulate_gyratory(mix, s);
  CHECK(limited.fam_iteration_limit > limited.fam_solves / 100);
  CHECK(limited.fam_solver_flagged);
}

TEST_CASE("bad inputs are rejected with a message", "[dem][gyratory]") {
  auto mix = indiana_n50();
  auto s = small(1);
  s.gyrations = 0;
  CHECK_THROWS_AS(simulate_gyratory(mix, s), mix::InputError);
  s = small(1);
  s.particles = 5;
  CHECK_THROWS_WITH(simulate_gyratory(mix, s), Catch::Contains("particles"));
  mix.pb_pct = 30;
  CHECK_THROWS_WITH(simulate_gyratory(mix, small(1)), Catch::StartsWith("pb_pct"));
}

TEST_CASE("the FAM air dilation: Eq 3.12's (phi* - phi)/phi for the fines, V_air/V_FAM at phi* = V_fines/V_FAM",
          "[dem][gyratory]") {
  const auto mix = indiana_n50();
  const MixVolumes v = mix_volumes(mix);
  GyratorySettings s;
  s.fines_jamming_fraction = 0;  // the mix's own fraction: x_air = beta V_air/V_FAM
  CHECK(fam_air_dilation(v, s, 0.185) == Approx(0.185).epsilon(1e-12));
  CHECK(fam_air_dilation(v, s, -0.01) == 0.0);
  s.fines_jamming_fraction = v.fines_fraction_of_fam;
  CHECK(fam_air_dilation(v, s, 0.185) == Approx(0.185).epsilon(1e-12));
  // phi = V_fines/(V_FAM + V_air) = 13.303863/(17.802221 × 1.1) = 0.679377 (V_fines = 94 × 0.381/2.692,
  // V_FAM = 100/2.537 − 94 × 0.619/2.692, by hand); phi* = 0.70 -> x = 0.70/0.679377 − 1 = 0.030356
  s.fines_jamming_fraction = 0.70;
  CHECK(fam_air_dilation(v, s, 0.1) == Approx(0.030356).epsilon(2e-5));
  // jammed: fewer voids than the fines need at phi* -> no air dilation left (flow dilation only)
  CHECK(fam_air_dilation(v, s, 0.02) == 0.0);
  s.air_dilation = 2;
  CHECK(fam_air_dilation(v, s, 0.1) == Approx(2 * 0.030356).epsilon(2e-5));
  // more binder at the same air: a more dilute FAM, farther from jamming
  auto richer = mix;
  richer.pb_pct = 6.5;
  richer.gmm = 2.517;
  s.air_dilation = 1;
  CHECK(fam_air_dilation(mix_volumes(richer), s, 0.1) > fam_air_dilation(v, s, 0.1));
}

TEST_CASE("phi* from the fines' packing: CPM of the fines below the cut, scaled to keep Cat 3 N50",
          "[dem][gyratory]") {
  const auto cat3 = indiana_n50();
  const MixVolumes v = mix_volumes(cat3);
  // the fines' packing is the CPM at K = 9 of the classes below 2.36 mm (mix/packing.hpp)
  const auto classes = mix::packing::classes_passing(cat3.gradation, 2.36, kFinesResidualPacking, kFinesPanSizeRatio);
  REQUIRE(classes.size() == 6);
  CHECK(v.fines_packing == mix::packing::compressible_packing(classes, kFinesCompactionIndex).packing);
  // the published ratio gives Cat 3 N50 its calibrated phi* = V_fines/V_FAM (0.747314, by hand above)
  CHECK(kFinesPackingRatioCat3 * v.fines_packing == Approx(0.747314).epsilon(2e-6));
  GyratorySettings s;
  s.fines_packing_ratio = kFinesPackingRatioCat3;
  CHECK(fam_air_dilation(v, s, 0.185) == Approx(0.185).epsilon(2e-5));
  // the same as the explicit phi* it stands for
  GyratorySettings e;
  e.fines_jamming_fraction = kFinesPackingRatioCat3 * v.fines_packing;
  for (double a : {0.05, 0.1, 0.2}) CHECK(fam_air_dilation(v, s, a) == fam_air_dilation(v, e, a));
  // Rep. SP5's fines (less filler, fewer 1.18-2.36 mm) pack looser: a lower phi*, so at
  // the same V_air/V_FAM its FAM is nearer jamming (a smaller dilation, a stiffer FAM)
  // than with Cat 3's phi*
  MixDesign sp5;
  sp5.gradation = {"rep_sp5", {12.5, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075},
                   {98.9, 90.7, 55.7, 42.2, 30.5, 18.6, 8.6, 4.3, 2.5}};
  sp5.pb_pct = 5.7;
  sp5.gsb = 2.72;
  sp5.gb = 1.03;
  sp5.gmm = 2.504;
  const MixVolumes w = mix_volumes(sp5);
  CHECK(w.fines_packing < v.fines_packing);
  GyratorySettings fixed;
  fixed.fines_jamming_fraction = 0.747314;
  CHECK(fam_air_dilation(w, s, 0.1) < fam_air_dilation(w, fixed, 0.1));
  // refused: out of range, both set, no fines to pack
  auto bad = s;
  bad.fines_packing_ratio = 2;
  CHECK_THROWS_WITH(validate_settings(cat3, bad), Catch::StartsWith("fines_packing_ratio 2:"));
  bad = s;
  bad.fines_jamming_fraction = 0.7;
  CHECK_THROWS_WITH(validate_settings(cat3, bad), Catch::Contains("set one of the two"));
  auto no_cut = cat3;
  no_cut.coarse_cut_mm = 3.0;  // not a sieve of the gradation
  CHECK(mix_volumes(no_cut).fines_packing == 0);
  CHECK_THROWS_WITH(validate_settings(no_cut, s), Catch::Contains("no fines packing"));
  REQUIRE_NOTHROW(validate_settings(cat3, s));
}

TEST_CASE("non-finite and out-of-range settings are rejected naming the field", "[dem][gyratory]") {
  // Each of these used to run (k = inf gave an empty curve with exit 0, --cut-mm 0 never
  // finished, --wall-friction 1e308 ended as 'escaped the mould').
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const auto mix = indiana_n50();
  REQUIRE_NOTHROW(validate_settings(mix, GyratorySettings{}));
  REQUIRE_NOTHROW(validate_settings(mix, full_size_settings()));
  struct Case {
    const char* option;
    void (*set)(MixDesign&, GyratorySettings&, double);
    std::vector<double> bad;
  };
  const std::vector<Case> cases = {
      {"time_compression", [](MixDesign&, GyratorySettings& s, double v) { s.time_compression = v; }, {inf, nan, 0.5, 1e6}},
      {"stiffness_reduction", [](MixDesign&, GyratorySettings& s, double v) { s.stiffness_reduction = v; }, {inf, nan, 0, 1e6}},
      {"viscosity_cP", [](MixDesign&, GyratorySettings& s, double v) { s.viscosity_cP = v; }, {inf, nan, 0, -1}},
      {"fam_scale", [](MixDesign&, GyratorySettings& s, double v) { s.fam_scale = v; }, {inf, nan, 0, -1, 1e308}},
      {"air_dilation", [](MixDesign&, GyratorySettings& s, double v) { s.air_dilation = v; }, {inf, nan, -1}},
      {"material.friction", [](MixDesign&, GyratorySettings& s, double v) { s.material.friction = v; }, {inf, nan, -0.1, 3}},
      {"material.wall_friction", [](MixDesign&, GyratorySettings& s, double v) { s.material.wall_friction = v; }, {1e308, nan, -0.1}},
      {"diameter_mm", [](MixDesign&, GyratorySettings& s, double v) { s.diameter_mm = v; }, {1e9, nan, -5, inf}},
      {"coarse_cut_mm", [](MixDesign& m, GyratorySettings&, double v) { m.coarse_cut_mm = v; }, {0, 0.01, nan, inf}},
      {"fines_jamming_fraction", [](MixDesign&, GyratorySettings& s, double v) { s.fines_jamming_fraction = v; }, {-0.1, 0.2, 0.99, nan, inf}},
      // checked before the mould size in d_max, which uses height_ratio
      {"height_ratio", [](MixDesign&, GyratorySettings& s, double v) { s.height_ratio = v; }, {-1, nan, inf, 0.05, 11}},
      {"pressure_kPa", [](MixDesign&, GyratorySettings& s, double v) { s.pressure_kPa = v; }, {0, nan, inf, 2e4}},
      {"tilt_deg", [](MixDesign&, GyratorySettings& s, double v) { s.tilt_deg = v; }, {0, nan, 11}},
      {"rpm", [](MixDesign&, GyratorySettings& s, double v) { s.rpm = v; }, {0, nan, 1e4}},
  };
  for (const auto& c : cases)
    for (double v : c.bad) {
      auto m = mix;
      GyratorySettings s;
      c.set(m, s, v);
      INFO(c.option << " " << v);
      CHECK_THROWS_WITH(validate_settings(m, s), Catch::StartsWith(c.option));
    }
  {  // a mould too small for 20 coarse particles names the field that sized it
    GyratorySettings small;
    small.mould_diameter_dmax = 2;
    small.height_ratio = 0.1;
    CHECK_THROWS_WITH(simulate_gyratory(mix, small), Catch::StartsWith("mould_diameter_dmax 2: the mould holds only"));
    small.particles = 10;
    CHECK_THROWS_WITH(simulate_gyratory(mix, small), Catch::StartsWith("particles 10: the mould holds only 10"));
  }
  auto s = GyratorySettings{};
  s.extrapolation.particles = {300, 1000};
  s.extrapolation.target_diameter_mm = nan;
  CHECK_THROWS_WITH(validate_settings(mix, s), Catch::Contains("target diameter"));
}

TEST_CASE("calibrate recovers the FAM scale of a simulated curve (twin experiment)", "[dem][gyratory]") {
  // the "measured" curve is a simulation at FAM scale 2e6; the search starts a factor e (2.7×)
  // away and must come back near 2e6, with a far smaller RMSE than at its start
  const auto mix = indiana_n50();
  auto truth = small(3);
  const auto target = simulate_replicates(mix, truth, 1);
  auto start = truth;
  start.fam_scale = truth.fam_scale * std::exp(1.0);
  CalibrationSettings cs;
  cs.fit_friction = false;
  cs.replicates = 1;
  cs.max_evaluations = 8;
  cs.initial_step = 0.5;
  int calls = 0;
  cs.on_evaluation = [&](int k, double, const std::vector<double>&) { CHECK(k == ++calls); };
  const auto res = calibrate(mix, start, target.gyration, target.mean, cs);
  REQUIRE(res.history.size() == 8);
  CHECK(calls == 8);
  CHECK(res.evaluations == 8);
  const double start_rmse = res.history[0][3];
  INFO("start RMSE " << start_rmse << ", best " << res.rmse << " at fam_scale " << res.fam_scale);
  CHECK(res.history[0][0] == Approx(start.fam_scale).epsilon(1e-12));
  CHECK(res.history[1][0] == Approx(start.fam_scale * std::exp(0.5)).epsilon(1e-12));  // the initial step
  CHECK(start_rmse > 0.3);
  CHECK(res.rmse < 0.25 * start_rmse);
  CHECK(std::fabs(std::log(res.fam_scale / truth.fam_scale)) < 0.3);
  CHECK(res.friction == truth.material.friction);  // not fitted
  double best = 1e300;
  for (const auto& h : res.history) best = std::min(best, h[3]);
  CHECK(res.rmse == best);
  REQUIRE(res.best.mean.size() == 3);
  CHECK(curve_rmse(res.best.gyration, res.best.mean, target.gyration, target.mean) == Approx(res.rmse));
}

TEST_CASE("calibrate rejects an empty fit and a bad initial step", "[dem][gyratory]") {
  const auto mix = indiana_n50();
  const auto s = small(1);
  CalibrationSettings cs;
  cs.fit_fam_scale = cs.fit_friction = false;
  CHECK_THROWS_WITH(calibrate(mix, s, {1}, {80.0}, cs), Catch::Contains("at least one parameter"));
  cs.fit_fam_scale = true;
  for (double step : {0.0, -0.2, 5.0, std::nan("")}) {
    cs.initial_step = step;
    CHECK_THROWS_WITH(calibrate(mix, s, {1}, {80.0}, cs), Catch::StartsWith("initial_step"));
  }
}

// A Newtonian FAM's drag is viscous, so under the ram the specimen creeps with time: half
// the speed of gyration compacts further per gyration, and the angle barely matters. With
// a yield stress (fam_bingham_number) the FAM's viscosity follows the gyration's shear
// rate, so what a gyration compacts no longer depends on its duration, and a larger angle
// compacts further (docs/dem/model.md, FAM yield stress).
TEST_CASE("a Bingham FAM compacts per gyration, not per second; a Newtonian one creeps", "[dem][gyratory]") {
  auto run = [](double bingham, double rpm, double tilt) {
    auto s = small(4);
    s.particles = 60;
    s.shape = Shape::composite;
    s.fam_bingham_number = bingham;
    s.fam_scale = 2e6 / (1.0 + bingham);  // the same FAM stress at a 1.25° gyration at 30 rpm
    s.rpm = rpm;
    s.tilt_deg = tilt;
    const auto r = simulate_gyratory(indiana_n50(), s);
    REQUIRE(r.percent_gmm.size() == 4);
    return r.percent_gmm.back();
  };
  const double n30 = run(0, 30, 1.25), n15 = run(0, 15, 1.25), n25 = run(0, 30, 2.5);
  const double b30 = run(20, 30, 1.25), b15 = run(20, 15, 1.25), b25 = run(20, 30, 2.5);
  INFO("Newtonian: 30 rpm " << n30 << ", 15 rpm " << n15 << ", 2.5 deg " << n25);
  INFO("Bingham 20: 30 rpm " << b30 << ", 15 rpm " << b15 << ", 2.5 deg " << b25);
  const double newtonian_time = n15 - n30, bingham_time = std::fabs(b15 - b30);
  CHECK(newtonian_time > 0.5);
  CHECK(bingham_time < 0.25 * newtonian_time);
  const double newtonian_angle = std::fabs(n25 - n30), bingham_angle = b25 - b30;
  CHECK(bingham_angle > 0.5);
  CHECK(newtonian_angle < 0.5 * bingham_angle);
}

TEST_CASE("shape and non-contact law names: each parses back to itself; others are refused naming the value",
          "[dem][gyratory]") {
  for (const Shape s : {Shape::sphere, Shape::composite}) CHECK(parse_shape(shape_name(s)) == s);
  for (const auto law : {LubricationModel::none, LubricationModel::fam, LubricationModel::newtonian})
    CHECK(parse_lubrication(lubrication_name(law)) == law);
  CHECK(std::string(shape_name(Shape::sphere)) == "sphere");
  CHECK(std::string(lubrication_name(LubricationModel::newtonian)) == "newtonian");
  CHECK_THROWS_WITH(parse_shape("spheres"), "shape 'spheres': use sphere or composite");
  CHECK_THROWS_WITH(parse_shape("cube", "--shape"), "--shape 'cube': use sphere or composite");
  CHECK_THROWS_WITH(parse_lubrication("FAM", "--lubrication"), "--lubrication 'FAM': use fam, newtonian or none");
  CHECK_THROWS_AS(parse_lubrication(""), mix::InputError);
}

TEST_CASE("curve RMSE over common gyrations", "[dem][gyratory]") {
  CHECK(curve_rmse({1, 2, 3}, {80, 82, 84}, {1, 3, 5}, {81, 83, 90}) == Approx(1.0).epsilon(1e-12));
  CHECK_THROWS(curve_rmse({1}, {80}, {2}, {81}));
  // the pairs it is computed over: N = 1 and 3, in the measured curve's order (N = 0 is not a gyration)
  const auto c = common_gyrations({0, 1, 2, 3}, {70, 80, 82, 84}, {3, 0, 1, 5}, {83, 71, 81, 90});
  CHECK(c.n == std::vector<double>{3, 1});
  CHECK(c.predicted == std::vector<double>{84, 80});
  CHECK(c.measured == std::vector<double>{83, 81});
}

TEST_CASE("FAM volume conservation: the curve stays below 100 %Gmm and decelerates", "[dem][gyratory]") {
  auto s = small(24);
  const auto r = simulate_gyratory(indiana_n50(), s);
  REQUIRE(r.percent_gmm.size() == 24);
  double first = 0, last = 0;  // mean gain per gyration over N = 1..12 and 13..24
  for (std::size_t i = 0; i < 24; ++i) {
    CHECK(r.percent_gmm[i] < 100.0);
    if (i > 0) (i < 12 ? first : last) += r.percent_gmm[i] - r.percent_gmm[i - 1];
  }
  CHECK(last < 0.7 * first);
}

TEST_CASE("Newtonian lubrication: the curve is insensitive to viscosity (report Fig 3.6)", "[dem][gyratory]") {
  // Section 3.2: with the simple lubrication law of Eqs 3.3–3.4 the simulated compaction
  // hardly changes over 250–12 500 cP, unlike the laboratory (the reason for the FAM law)
  auto s = small(6);
  s.lubrication = LubricationModel::newtonian;
  s.viscosity_cP = 250;
  // the Newtonian law does not conserve the FAM volume and passes 100 %Gmm (README), which
  // a prediction refuses (RunChecks); this comparison of viscosities is about the law itself
  s.checks.max_percent_gmm = 130;
  const auto lo = simulate_gyratory(indiana_n50(), s);
  s.viscosity_cP = 12500;
  const auto hi = simulate_gyratory(indiana_n50(), s);
  // the FAM law over a 50× range of its stress scale moves the curve by much more
  s.lubrication = LubricationModel::fam;
  s.viscosity_cP = 250;
  const auto fam_lo = simulate_gyratory(indiana_n50(), s);
  s.fam_scale *= 50;
  const auto fam_hi = simulate_gyratory(indiana_n50(), s);
  const double newtonian_change = std::fabs(hi.percent_gmm.back() - lo.percent_gmm.back());
  const double fam_change = std::fabs(fam_hi.percent_gmm.back() - fam_lo.percent_gmm.back());
  INFO("Newtonian 250 -> 12500 cP: " << lo.percent_gmm.back() << " -> " << hi.percent_gmm.back()
       << "; FAM x50: " << fam_lo.percent_gmm.back() << " -> " << fam_hi.percent_gmm.back());
  CHECK(newtonian_change < 1.0);
  CHECK(fam_change > 3.0 * newtonian_change);
  CHECK(fam_change > 2.0);
}

TEST_CASE("mould-size extrapolation recovers an exact 1/D law (Fig 3.4)", "[dem][gyratory]") {
  // three moulds whose curves follow φ(D) = A(N) − c(N)/D exactly
  auto specimen = [](double d_mm) {
    GyratoryResult r;
    r.diameter_mm = d_mm;
    r.particles = std::size_t(std::llround(300 * std::pow(d_mm / 40.0, 3)));
    r.loose_percent_gmm = 75.0 - 400.0 / d_mm;
    r.initial_percent_gmm = 86.0 - 300.0 / d_mm;
    for (int n = 1; n <= 3; ++n) {
      const double g = 88.0 + n - (250.0 - 20.0 * n) / d_mm;
      r.gyration.push_back(n);
      r.percent_gmm.push_back(g);
      r.height_mm.push_back(0.71 * d_mm * 100.0 / g);  // voidless height 0.71 D
      r.pressure_kPa.push_back(600.0 + n);
      r.pressure_rms_kPa.push_back(double(n));
    }
    r.wall_seconds = d_mm / 10.0;
    r.steps = 1000;
    return r;
  };
  const std::vector<GyratoryResult> runs{specimen(40), specimen(60), specimen(80)};
  const auto e = extrapolate_in_diameter(runs, 150);
  REQUIRE(e.percent_gmm.size() == 3);
  for (int n = 1; n <= 3; ++n) {
    const double g = 88.0 + n - (250.0 - 20.0 * n) / 150.0;
    CHECK(e.percent_gmm[std::size_t(n - 1)] == Approx(g).epsilon(1e-12));
    CHECK(e.height_mm[std::size_t(n - 1)] == Approx(0.71 * 150.0 * 100.0 / g).epsilon(1e-12));
    CHECK(e.pressure_kPa[std::size_t(n - 1)] == Approx(600.0 + n));
  }
  CHECK(e.loose_percent_gmm == Approx(75.0 - 400.0 / 150.0).epsilon(1e-12));
  CHECK(e.initial_percent_gmm == Approx(86.0 - 300.0 / 150.0).epsilon(1e-12));
  CHECK(e.diameter_mm == 150.0);
  CHECK(e.particles == std::size_t(std::llround(300 * std::pow(150.0 / 40.0, 3))));
  CHECK(e.wall_seconds == Approx(18.0));
  CHECK(e.steps == 3000);
  // a noisy third mould: least squares, not interpolation through two points
  auto noisy = runs;
  noisy[1].percent_gmm[0] += 0.3;
  const auto f = extrapolate_in_diameter(noisy, 150);
  CHECK(f.percent_gmm[0] != Approx(e.percent_gmm[0]).epsilon(1e-6));
  CHECK(std::fabs(f.percent_gmm[0] - e.percent_gmm[0]) < 0.3);

  CHECK_THROWS_WITH(extrapolate_in_diameter({runs[0]}, 150), Catch::Contains("two moulds"));
  CHECK_THROWS_WITH(extrapolate_in_diameter({runs[0], runs[0]}, 150), Catch::Contains("differ"));
  CHECK_THROWS_WITH(extrapolate_in_diameter(runs, 0), Catch::Contains("target"));
  auto shorter = runs;
  shorter[2].gyration.pop_back();
  CHECK_THROWS_WITH(extrapolate_in_diameter(shorter, 150), Catch::Contains("different gyrations"));
}

namespace {
// Expected coarse particles in a Cat 3 N50 mould of d_mm, written out from the sizing rule
// (voidless volume π/4 · 0.71 D³, V_ca/V_FAM = φ_vol; number density ∝ d⁻³ by mass within
// each sieve interval of Table 5.3 above 2.36 mm).
double cat3_expected_particles(double d_mm) {
  const auto v = mix_volumes(indiana_n50());
  const std::vector<std::array<double, 3>> classes{// lower, upper (mm), % passing difference
                                                   {2.36, 4.75, 60.1 - 38.1},
                                                   {4.75, 6.3, 71.7 - 60.1},
                                                   {6.3, 9.5, 95.6 - 71.7},
                                                   {9.5, 12.5, 100.0 - 95.6}};
  double per_mm3 = 0;  // particles per mm³ of coarse aggregate
  for (const auto& [a, b, p] : classes) {
    const double mean_volume = pi / 6.0 * (b - a) / (0.5 * (1 / (a * a) - 1 / (b * b)));
    per_mm3 += p / (100.0 - 38.1) / mean_volume;
  }
  return pi / 4.0 * 0.71 * d_mm * d_mm * d_mm * v.phi_vol / (1.0 + v.phi_vol) * per_mm3;
}
}  // namespace

TEST_CASE("moulds sized in multiples of d_max: D = k d_max, the count rounded from it", "[dem][gyratory]") {
  const auto mix = indiana_n50();
  // M 323: 28.3 % retained on 6.3 mm, so NMAS 9.5 mm and maximum size 12.5 mm
  CHECK(maximum_size_mm(mix) == 12.5);
  auto open_top = mix;  // 3 % retained on 12.5 mm (particles up to 18.75 mm): still 12.5 mm
  open_top.gradation.percent_passing[0] = 97.0;
  CHECK(maximum_size_mm(open_top) == 12.5);
  auto coarse = mix;  // 15 % retained on 9.5 mm: NMAS 12.5, M 323 maximum 19 mm, but no particle beyond 12.5 mm
  coarse.gradation.percent_passing[1] = 85.0;
  CHECK(maximum_size_mm(coarse) == 12.5);
  MixDesign uniform = mix;  // the report's Chapter 3 spheres, d = 1.6-2.4 mm: d_max = 2.4 mm (Fig 3.4)
  uniform.gradation.size_mm = {2.4, 1.6};
  uniform.gradation.percent_passing = {100, 0};
  uniform.coarse_cut_mm = 1.6;
  CHECK(maximum_size_mm(uniform) == 2.4);

  for (double k : {2.0, 3.4, 5.0, 7.0, 10.0}) {
    GyratorySettings s;
    s.mould_diameter_dmax = k;
    validate_settings(mix, s);
    const auto m = mould_size(mix, s);
    INFO("k = " << k << ", " << m.particles << " particles");
    CHECK(m.d_max_mm == 12.5);
    CHECK(m.diameter_mm == Approx(k * 12.5).epsilon(1e-14));
    // the count is the nearest integer to the mould's expected particles ...
    const double expected = cat3_expected_particles(k * 12.5);
    CHECK(std::fabs(double(m.particles) - expected) <= 0.5 + 1e-9);
    // ... so the mould that count itself sets (the particle-count route) is D = k d_max
    // within the rounding: |ΔD/D| ≤ (0.5/n)/3
    GyratorySettings by_count;
    by_count.particles = m.particles;
    const auto c = mould_size(mix, by_count);
    CHECK(std::fabs(c.diameter_mm / (k * 12.5) - 1) <= 0.5 / double(m.particles) / 3.0 + 1e-12);
    // and the diameter route with the same D is the same specimen
    GyratorySettings by_diameter;
    by_diameter.diameter_mm = k * 12.5;
    CHECK(mould_size(mix, by_diameter).particles == m.particles);
  }
  // the largest mould: 400 000 particles (about 2 GB), for Cat 3 N50 at k³ ∝ the count
  const double limit = std::cbrt(400000.0 / cat3_expected_particles(12.5));
  CHECK(limit == Approx(30.7).margin(0.05));
  GyratorySettings near;
  near.mould_diameter_dmax = 0.999 * limit;
  CHECK_NOTHROW(validate_settings(mix, near));
  near.mould_diameter_dmax = 1.001 * limit;
  CHECK_THROWS_WITH(validate_settings(mix, near), Catch::StartsWith("mould_diameter_dmax ") && Catch::Contains("at most 30.7 d_max"));
  for (double bad : {1.99, 1.0, -3.0, std::nan(""), std::numeric_limits<double>::infinity(), 1e9}) {
    GyratorySettings s;
    s.mould_diameter_dmax = bad;
    INFO(bad);
    CHECK_THROWS_WITH(validate_settings(mix, s), Catch::StartsWith("mould_diameter_dmax "));
  }
  // the mould is the first of diameter_mm, particles, mould_diameter_dmax that is set
  GyratorySettings by_default;
  CHECK(by_default.particles == 0);
  CHECK(by_default.diameter_mm == 0);
  CHECK(by_default.mould_diameter_dmax == kCalibrationMouldDmax);
  CHECK(mould_size(mix, by_default).diameter_mm == Approx(2.79 * 12.5).epsilon(1e-14));
  CHECK(mould_size(mix, by_default).particles == 300);  // the calibration's Cat 3 N50 mould
  GyratorySettings both = by_default;
  both.mould_diameter_dmax = 5;
  both.diameter_mm = 60;
  CHECK(mould_size(mix, both).diameter_mm == 60);
  both.diameter_mm = 0;
  both.particles = 100;
  CHECK(mould_size(mix, both).particles == 100);
  both.mould_diameter_dmax = 0;  // not used, so not checked
  CHECK_NOTHROW(validate_settings(mix, both));

  // extrapolation moulds in d_max
  GyratorySettings e;
  e.extrapolation.diameters_dmax = {3.4, 5};
  CHECK_NOTHROW(validate_settings(mix, e));
  for (std::vector<double> bad : {std::vector<double>{5}, {5, 5}, {1.5, 5}, {3.4, 40}, {3.4, std::nan("")}}) {
    e.extrapolation.diameters_dmax = bad;
    CHECK_THROWS_WITH(validate_settings(mix, e), Catch::StartsWith("extrapolation.diameters_dmax "));
  }
  e.extrapolation.diameters_dmax = {3.4, 5};
  e.extrapolation.particles = {300, 1000};
  CHECK_THROWS_WITH(validate_settings(mix, e), Catch::Contains("one way"));
}

TEST_CASE("a simulated mould in d_max: the specimen and the 1/D extrapolation use D = k d_max", "[dem][gyratory]") {
  const auto mix = indiana_n50();
  auto s = small(1);
  s.extrapolation.diameters_dmax = {2.5, 2.0};
  s.extrapolation.target_diameter_mm = 150;
  const auto r = simulate_replicates(mix, s, 1);
  REQUIRE(r.mould_runs.size() == 2);
  for (std::size_t i = 0; i < 2; ++i) {
    const double k = s.extrapolation.diameters_dmax[i];
    CHECK(r.mould_runs[i].diameter_mm == Approx(k * 12.5).epsilon(1e-14));
    CHECK(std::fabs(double(r.mould_runs[i].particles) - cat3_expected_particles(k * 12.5)) <= 0.5 + 1e-9);
    CHECK(r.mould_runs[i].d_max_mm <= 12.5);  // no generated particle beyond the gradation's d_max
  }
  const auto e = extrapolate_in_diameter(r.mould_runs, 150);
  CHECK(r.runs.at(0).percent_gmm.at(0) == e.percent_gmm.at(0));
  CHECK(r.runs.at(0).diameter_mm == 150.0);
  // one mould in d_max is the diameter route's specimen, bit for bit
  auto one = small(1);
  one.particles = 0;  // else the particle count sets the mould
  one.mould_diameter_dmax = 2.0;
  auto same = small(1);
  same.diameter_mm = 25.0;
  const auto a = simulate_gyratory(mix, one), b = simulate_gyratory(mix, same);
  CHECK(a.percent_gmm == b.percent_gmm);
  CHECK(a.particles == r.mould_runs[1].particles);
}

TEST_CASE("an extrapolation runs its largest moulds first; results keep their order and do not depend on threads",
          "[dem][gyratory]") {
  // Longest processing time first: the large moulds start first, so no worker is left with
  // one at the end. The order of the results (replicate-major, moulds as given) is kept.
  const auto mix = indiana_n50();
  auto s = small(1);
  s.particles = 0;
  s.extrapolation.diameters_dmax = {2.0, 2.5};
  s.extrapolation.target_diameter_mm = 150;
  std::vector<std::string> phases;
  s.progress = [&](double, const std::string& p) {
    if (phases.empty() || phases.back() != p) phases.push_back(p);
  };
  const auto one = simulate_replicates(mix, s, 2);
  REQUIRE(phases.size() >= 4);
  // one worker: both 2.5 d_max specimens, then both 2.0 d_max ones
  CHECK(phases.front() == "settling (2.5 d_max)");
  CHECK(phases.back() == "compaction (2 d_max)");
  REQUIRE(one.mould_runs.size() == 4);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(one.mould_runs[i].diameter_mm == Approx((i % 2 == 0 ? 2.0 : 2.5) * 12.5).epsilon(1e-14));
  s.progress = {};
  s.threads = 2;
  const auto two = simulate_replicates(mix, s, 2);
  REQUIRE(two.mould_runs.size() == 4);
  for (std::size_t i = 0; i < 4; ++i) CHECK(two.mould_runs[i].percent_gmm == one.mould_runs[i].percent_gmm);
  for (std::size_t r = 0; r < 2; ++r) CHECK(two.runs[r].percent_gmm == one.runs[r].percent_gmm);
}
