// mix::design: candidate generation invariants, the Pb interpolation against analytic
// curves, the criteria and the evaluation against hand-computed values (MS-2 / AASHTO
// R 35 / M 323 relations evaluated by hand in Python, numbers below), bad inputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "mix/design.hpp"
#include "mix/error.hpp"

namespace ds = mix::design;
namespace gr = mix::gradation;

namespace {
// Table 5.7 stockpiles (datasets/stockpile_gradations.csv) with a 19 mm sieve at 100 %
// and illustrative Gsb values (examples/design/stockpiles.csv).
ds::Request stockpile_request() {
  ds::Request r;
  const std::vector<double> s{19, 12.5, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
  r.stockpiles = {gr::make_gradation("half_inch_ca", s, {100, 96.54, 68.08, 7.54, 2.15, 1.73, 1.65, 1.57, 1.36, 1.14}),
                  gr::make_gradation("half_inch_taconite", s, {100, 99.92, 80.52, 6.77, 1.31, 1.08, 1.03, 1.00, 0.99, 0.96}),
                  gr::make_gradation("rock_fines", s, {100, 99.23, 94.60, 56.56, 37.56, 26.00, 19.06, 12.60, 7.65, 4.15}),
                  gr::make_gradation("natural_sand", s, {100, 98.85, 96.48, 88.34, 78.79, 67.44, 50.97, 19.45, 3.60, 1.30})};
  r.gsb = {2.68, 2.95, 2.70, 2.66};
  r.nmas_mm = 12.5;
  r.gb = 1.03;
  r.gse = 2.85;
  r.pb_levels_pct = {5, 6};
  r.candidates = 6;
  return r;
}
}  // namespace

TEST_CASE("every candidate meets the bounds and the M 323 control points; the set spans the MDL", "[design]") {
  auto r = stockpile_request();
  r.bounds = {{5, 40}, {0, 35}, {15, 60}, {10, 60}};
  const auto p = ds::make_plan(r);
  const auto c = ds::generate_candidates(r, p);
  REQUIRE(c.size() == 6);
  CHECK(c[0].origin == "optimised");
  double coarsest = 1e9, finest = -1e9;
  for (const auto& k : c) {
    INFO(k.name);
    REQUIRE(k.proportions_pct.size() == 4);
    CHECK(std::accumulate(k.proportions_pct.begin(), k.proportions_pct.end(), 0.0) == Approx(100.0).margin(1e-9));
    for (std::size_t i = 0; i < 4; ++i) {
      CHECK(k.proportions_pct[i] >= r.bounds[i].lower_pct - 1e-9);
      CHECK(k.proportions_pct[i] <= r.bounds[i].upper_pct + 1e-9);
    }
    // M 323 12.5 mm: 19 mm 100, 12.5 mm 90-100, 2.36 mm 28-58, 0.075 mm 2-10 (to 0.1 %)
    for (const auto& chk : gr::check_control_points(k.combined, 12.5)) CHECK(chk.pass);
    coarsest = std::min(coarsest, k.mdl_deviation_pct);
    finest = std::max(finest, k.mdl_deviation_pct);
    CHECK(k.bailey.has_value());
  }
  // the coarse- and fine-most candidates on opposite sides of the maximum density line
  CHECK(coarsest < 0);
  CHECK(finest > 0);
  // the extremes are the ones labelled so
  CHECK(c[1].origin == "coarsest");
  CHECK(c[1].mdl_deviation_pct == coarsest);
  CHECK(c[2].origin == "finest");
  CHECK(c[2].mdl_deviation_pct == finest);
  // reproducible
  const auto again = ds::generate_candidates(r, p);
  for (std::size_t i = 0; i < c.size(); ++i) CHECK(again[i].proportions_pct == c[i].proportions_pct);
}

TEST_CASE("mdl_deviation: a gradation on the 0.45-power line deviates by zero", "[design]") {
  // D = 19 mm (NMAS 12.5): P = 100 (d/19)^0.45 on every sieve below 19
  std::vector<double> s{19, 12.5, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075}, p;
  for (double d : s) p.push_back(d == 19 ? 100.0 : 100.0 * std::pow(d / 19.0, 0.45));
  p[1] = 95;  // 9.5 mm is the first to retain > 10 %: NMAS 12.5, so D = 19
  const auto g = gr::make_gradation("mdl", s, p);
  const double on_line = 100.0 * std::pow(12.5 / 19.0, 0.45);  // 82.815...
  CHECK(ds::mdl_deviation(g) == Approx((95 - on_line) / 9).epsilon(1e-12));
}

TEST_CASE("infeasible bounds: the error names the sieve the closest blend misses", "[design]") {
  auto r = stockpile_request();
  // at least 90 % of the two coarse stockpiles: far too little passes 2.36 mm (min 28 %)
  r.bounds = {{45, 100}, {45, 100}, {0, 10}, {0, 10}};
  const auto p = ds::make_plan(r);
  try {
    ds::generate_candidates(r, p);
    FAIL("no error");
  } catch (const mix::InputError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("2.36 mm sieve") != std::string::npos);
    CHECK(m.find("28-58 %") != std::string::npos);
  }
}

TEST_CASE("a stockpile without Gsb is named", "[design]") {
  auto r = stockpile_request();
  r.gsb[2] = std::nullopt;
  CHECK_THROWS_WITH(ds::make_plan(r), Catch::Contains("stockpile 'rock_fines': no gsb"));
}

TEST_CASE("Gse from one measured Gmm (AASHTO R 35)", "[design]") {
  auto r = stockpile_request();
  r.gse.reset();
  r.measured_gmm = 2.504;
  r.measured_pb_pct = 5.7;
  // Gse = (100 - 5.7)/(100/2.504 - 5.7/1.03) = 94.3/(39.936102 - 5.533981) = 2.741110
  CHECK(ds::make_plan(r).gse == Approx(2.7411100091065648).epsilon(1e-12));
  r.measured_gmm.reset();
  CHECK_THROWS_WITH(ds::make_plan(r), Catch::Contains("gse"));
}

TEST_CASE("interpolate_crossing against analytic curves", "[design]") {
  // linear Va(Pb) = 10 - 1.5 (Pb - 4): exact, Pb = 4 + (10 - 4)/1.5 = 8
  std::vector<double> pb{4, 5, 6, 7, 8, 9};
  std::vector<double> va;
  for (double x : pb) va.push_back(10 - 1.5 * (x - 4));
  auto c = ds::interpolate_crossing(pb, va, 4.0);
  REQUIRE(c);
  CHECK(c->x == Approx(8.0).epsilon(1e-14));
  // exponential Va = 12 exp(-0.2 (Pb - 4)); 4 % at Pb = 4 + 5 ln 3 = 9.4930614; the
  // chord between the levels 9 and 10 gives 9 + (12e^-1 - 4)/(12e^-1 - 12e^-1.2) = 9.4525...
  pb = {8, 9, 10, 11};
  va.clear();
  for (double x : pb) va.push_back(12 * std::exp(-0.2 * (x - 4)));
  c = ds::interpolate_crossing(pb, va, 4.0);
  REQUIRE(c);
  const double a = 12 * std::exp(-1.0), b = 12 * std::exp(-1.2);
  CHECK(c->x == Approx(9 + (a - 4) / (a - b)).epsilon(1e-14));
  CHECK(c->x == Approx(9.4930614).margin(0.05));  // the chord is within 0.05 % Pb of the curve
  CHECK(c->lower == 1);
  // never reached: nothing, no extrapolation
  CHECK_FALSE(ds::interpolate_crossing({4, 5}, {8, 7}, 4.0));
  CHECK_FALSE(ds::interpolate_crossing({4, 5}, {3, 2}, 4.0));
  // a level exactly at the target
  c = ds::interpolate_crossing({4, 5, 6}, {6, 4, 2}, 4.0);
  REQUIRE(c);
  CHECK(c->x == 5.0);
}

TEST_CASE("criteria against hand-computed M 323 limits", "[design]") {
  ds::Optimum o;
  o.vma_pct = 13.9;
  o.vfa_pct = 70;
  o.dust_proportion = 1.3;
  o.gmm_ninitial = 88.9;
  o.gmm_nmax = 98.2;
  mix::compaction::CriteriaOptions lo;  // AASHTO, 3 to < 30 M ESALs: 8 / 100 / 160; 89.0 / 98.0
  const auto levels = mix::compaction::criteria_levels(lo);
  const auto checks = ds::check_optimum(o, 12.5, levels, 10.0);
  REQUIRE(checks.size() == 5);
  // 12.5 mm: VMA >= 14.0; VFA 65-75 (>= 3 M ESALs); DP 0.6-1.2
  CHECK(checks[0].name == "VMA %");
  CHECK(*checks[0].min == 14.0);
  CHECK_FALSE(checks[0].pass);
  CHECK(checks[1].name == "VFA %");
  CHECK(*checks[1].min == 65.0);
  CHECK(*checks[1].max == 75.0);
  CHECK(checks[1].pass);
  CHECK(checks[2].name == "Dust proportion");
  CHECK(*checks[2].max == 1.2);
  CHECK_FALSE(checks[2].pass);
  CHECK(checks[3].name == "%Gmm at Ninitial");
  CHECK(*checks[3].max == 89.0);
  CHECK(checks[3].pass);
  CHECK(checks[4].name == "%Gmm at Nmax");
  CHECK(*checks[4].max == 98.0);
  CHECK_FALSE(checks[4].pass);
  // 9.5 mm at 0.3 to < 3 M: VMA 15, VFA 65-78
  const auto c95 = ds::check_optimum(o, 9.5, levels, 1.0);
  CHECK(*c95[0].min == 15.0);
  CHECK(*c95[1].max == 78.0);
}

TEST_CASE("evaluate: Pb, VMA, VFA, Pbe, DP and the spread at the target against hand values", "[design]") {
  ds::Request r;
  r.gb = 1.03;
  r.gse = 2.75;
  r.target_va_pct = 8.0;
  r.specimens = 2;
  r.levels.ninitial = 2;
  r.levels.ndesign = 4;
  r.levels.nmax = 5;
  ds::Plan p;
  p.gse = 2.75;
  p.levels = mix::compaction::criteria_levels(r.levels);
  p.nmas_mm = 12.5;
  p.pb_levels_pct = {4, 5, 6};
  ds::Candidate c;
  c.name = "C1";
  c.gsb = 2.70;
  c.p0075_pct = 5.0;
  c.combined = gr::make_gradation("blend", {19, 12.5, 2.36, 0.075}, {100, 95, 40, 5});
  std::vector<ds::Task> t;
  std::vector<mix::tasks::Output> out;
  // Va(Pb) = 10 - 1.5 (Pb - 4) at Ndesign = 4, specimens at Va -+ 0.3;
  // %Gmm(N) = 100 - Va + 0.5 (N - 4)
  for (std::size_t l = 0; l < 3; ++l)
    for (int s = 0; s < 2; ++s) {
      t.push_back({0, l, s, "k"});
      const double va = 10 - 1.5 * (p.pb_levels_pct[l] - 4) + (s == 0 ? -0.3 : 0.3);
      mix::tasks::Output o;
      for (int n = 1; n <= 5; ++n) o.values.push_back(100 - va + 0.5 * (n - 4));
      out.push_back(o);
    }
  const auto res = ds::evaluate(r, p, {c}, t, out);
  REQUIRE(res.candidates.size() == 1);
  const auto& k = res.candidates[0];
  REQUIRE(k.optimum);
  const auto& o = *k.optimum;
  // by hand (Python): Pb = 5 + 0.5/1.5; Gmm = 100/(Ps/2.75 + Pb/1.03); VMA at Ndesign per
  // level 100 - Gmb Ps/2.70 with Gmb = (100 - Va)/100 Gmm(Pb), 18.287846 at 5 and
  // 19.069842 at 6, interpolated at w = 1/3; VFA = 100 (VMA - 8)/VMA;
  // Pba = 100·1.03·0.05/(2.70·2.75) = 0.693603; Pbe = Pb - Pba Ps/100; DP = 5.0/Pbe
  CHECK(o.pb_pct == Approx(5.333333333333333).epsilon(1e-12));
  CHECK(o.gmm == Approx(2.525109948888624).epsilon(1e-12));
  CHECK(k.levels[1].vma_pct == Approx(18.28784597769814).epsilon(1e-12));
  CHECK(o.vma_pct == Approx(18.54851116846085).epsilon(1e-12));
  CHECK(o.vfa_pct == Approx(56.869853718486674).epsilon(1e-12));
  CHECK(o.pbe_pct == Approx(4.676722783389452).epsilon(1e-12));
  CHECK(*o.dust_proportion == Approx(1.0691247336187528).epsilon(1e-12));
  // %Gmm at Ninitial = 100 - 8 - 1 = 91.0 (fails <= 89), at Nmax 92.5
  CHECK(o.gmm_ninitial == Approx(91.0).epsilon(1e-12));
  CHECK(o.gmm_nmax == Approx(92.5).epsilon(1e-12));
  // SD over the two specimens 0.3 sqrt 2; SE of the mean 0.3; over |dVa/dPb| = 1.5: 0.2
  CHECK(*k.levels[0].va_sd == Approx(0.3 * std::sqrt(2.0)).epsilon(1e-12));
  CHECK(*o.pb_se == Approx(0.2).epsilon(1e-12));
  CHECK_FALSE(o.passes);
  int failed = 0;
  for (const auto& x : o.checks) failed += !x.pass;
  CHECK(failed == 2);  // VFA 56.9 < 65 and %Gmm at Ninitial 91.0 > 89.0

  // a target the Pb range never reaches: said, no extrapolated Pb
  r.target_va_pct = 3.0;
  CHECK_THROWS_WITH(ds::evaluate(r, p, {c}, t, out), Catch::Contains("no candidate reaches 3 % air voids"));
}

TEST_CASE("rank: passing first, then lower Pb; ties within the noise", "[design]") {
  auto make = [](const char* name, double pb, std::optional<double> se, bool pass) {
    ds::CandidateResult c;
    c.candidate.name = name;
    ds::Optimum o;
    o.pb_pct = pb;
    o.pb_se = se;
    o.checks = {{"VMA %", 15, 14.0, std::nullopt, pass}};
    o.passes = pass;
    c.optimum = o;
    return c;
  };
  std::vector<ds::CandidateResult> v{make("A", 5.0, 0.1, true), make("B", 4.5, 0.1, false), make("C", 5.2, 0.1, true),
                                     make("D", 6.0, 0.1, true)};
  ds::CandidateResult none;  // no optimum
  none.candidate.name = std::string(1, 'E');
  v.push_back(none);
  ds::rank(v);
  CHECK(v[0].candidate.name == "A");
  CHECK(v[1].candidate.name == "C");
  CHECK(v[2].candidate.name == "D");
  CHECK(v[3].candidate.name == "B");
  CHECK(v[4].candidate.name == "E");
  // |5.0 - 5.2| = 0.2 < 2 sqrt(0.02) = 0.283: tied; 5.2 vs 6.0 not
  CHECK(v[0].tied_with == std::vector<std::string>{"C"});
  CHECK(v[1].tied_with == std::vector<std::string>{"A"});
  CHECK(v[2].tied_with.empty());
}

TEST_CASE("a tiny design end to end: serial and concurrent give identical results", "[design][dem]") {
  auto r = stockpile_request();
  r.candidates = 2;
  r.pb_levels_pct = {4, 8};
  r.target_va_pct = 20;
  r.levels.ninitial = 1;
  r.levels.ndesign = 2;
  r.levels.nmax = 2;
  r.dem.particles = 30;
  r.dem.shape = mix::dem::Shape::sphere;
  const auto p = ds::make_plan(r);
  const auto c = ds::generate_candidates(r, p);
  const auto t = ds::plan_tasks(r, p, c);
  REQUIRE(t.size() == 4);
  auto work = [&](std::size_t i) { return ds::run_task(r, p, c, t[i]); };
  const auto serial = mix::tasks::run_local(t.size(), work, {}, {});
  mix::tasks::Options two;
  two.concurrent = 2;
  const auto conc = mix::tasks::run_local(t.size(), work, {}, two);
  for (std::size_t i = 0; i < t.size(); ++i) CHECK(serial[i].values == conc[i].values);
  // the fingerprint text names every input that changes the outputs
  auto r2 = r;
  r2.dem.fam_scale *= 2;
  CHECK(ds::canonical_text(r, p, c) != ds::canonical_text(r2, p, c));
  // the mould in d_max enters only when it sizes the mould (here `particles` does)
  r2 = r;
  r2.dem.mould_diameter_dmax = 4;
  CHECK(ds::canonical_text(r, p, c) == ds::canonical_text(r2, p, c));
  r2.dem.particles = r.dem.particles = 0;
  CHECK(ds::canonical_text(r, p, c) != ds::canonical_text(r2, p, c));
  r2 = r;  // the FAM composition law changes the outputs
  r2.dem.fines_jamming_fraction = 0.7473;
  CHECK(ds::canonical_text(r, p, c) != ds::canonical_text(r2, p, c));
  r2 = r;  // and so does phi* from the fines' packing
  r2.dem.fines_packing_ratio = mix::dem::kFinesPackingRatioCat3;
  CHECK(ds::canonical_text(r, p, c) != ds::canonical_text(r2, p, c));
  r2 = r;  // and the FAM solve's warm start (its iterate within the tolerance)
  r2.dem.fam_warm_start = mix::dem::FamWarmStart::previous;
  CHECK(ds::canonical_text(r, p, c) != ds::canonical_text(r2, p, c));
}
