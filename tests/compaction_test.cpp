// Gyratory compaction: the report's tables reproduced, the criteria tables against the
// transcribed datasets, locking points on constructed sequences, indices, models.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "mix/compaction.hpp"
#include "mix/error.hpp"
#include "mix/io/csv.hpp"

using namespace mix::compaction;

namespace {

const std::string data_dir = MIX_SOURCE_DIR "/datasets/";

struct Printed {
  std::vector<double> N, h, pct;
};

// Specimens of a compaction table (long format), in file order.
std::map<std::string, Printed> read_compaction(const std::string& file) {
  auto t = mix::io::read_csv_file(data_dir + file);
  const auto& sp = t.column("specimen");
  const auto& n = mix::io::numeric_column(t, "gyration");
  const auto& h = mix::io::numeric_column(t, "height_mm");
  const auto& p = mix::io::numeric_column(t, "percent_gmm");
  std::map<std::string, Printed> out;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    auto& s = out[sp.text(r)];
    s.N.push_back(n.value(r));
    s.h.push_back(h.value(r));
    s.pct.push_back(p.value(r));
  }
  return out;
}

// Gmm and measured Gmb of the lab specimens (Tables 5.5, 5.6, 5.11). Table 5.11 prints
// "Rep SP5-1" where Table 5.10 prints "Rep. SP5-1".
std::map<std::string, std::pair<double, double>> read_volumetrics() {
  std::map<std::string, std::pair<double, double>> out;
  for (const char* f : {"volumetrics_sp5.csv", "volumetrics_rg3.csv", "volumetrics_rep_sp5.csv"}) {
    auto t = mix::io::read_csv_file(data_dir + f);
    const auto& src = t.column("source");
    const auto& id = t.column("specimen");
    const auto& gmm = t.column("gmm");
    const auto& gmb = t.column("gmb");
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (src.text(r) != "lab") continue;
      std::string s = id.text(r);
      if (s.rfind("Rep SP5", 0) == 0) s = "Rep. SP5" + s.substr(7);
      out[s] = {gmm.value(r), gmb.value(r)};
    }
  }
  return out;
}

// Points on Eq. 4.4, optionally with Gaussian noise (a Curve built directly: noise may
// make the synthetic record dip, which compute_curve would rightly reject).
Curve eq44_curve(double phi0, double B, double tau0, const std::vector<double>& N, double noise = 0.0,
                 unsigned seed = 1) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> e(0.0, noise);
  Curve c;
  c.id = "synthetic";
  c.N = N;
  for (double n : N)
    c.percent_gmm.push_back(100.0 * (1.0 - (1.0 - phi0) / (1.0 + B * std::log1p(n / tau0))) + (noise > 0 ? e(gen) : 0.0));
  return c;
}

std::vector<double> lab_gyrations(int nmax) {
  std::vector<double> N;
  for (int i = 1; i <= 10; ++i) N.push_back(i);
  for (int i = 20; i <= nmax; i += 10) N.push_back(i);
  return N;
}

Curve height_curve(const std::vector<double>& h, std::vector<double> N = {}) {
  Specimen s;
  s.id = "constructed";
  if (N.empty())
    for (std::size_t i = 0; i < h.size(); ++i) N.push_back(static_cast<double>(i + 1));
  s.gyrations = N;
  s.height_mm = h;
  s.gmm = 2.5;
  s.mass_g = 4500;
  return compute_curve(s);
}

}  // namespace

TEST_CASE("Tables 5.4 and 5.10: %Gmm recomputed from the heights", "[compaction][report]") {
  auto vol = read_volumetrics();
  auto tables = read_compaction("compaction_loose_mixes.csv");
  for (auto& [id, p] : read_compaction("compaction_rep_sp5.csv")) tables[id] = p;
  REQUIRE(tables.size() == 6);
  for (const auto& [id, p] : tables) {
    INFO("specimen " << id);
    REQUIRE(vol.count(id));
    const auto [gmm, gmb] = vol.at(id);
    // The printed %Gmm are the *estimated* Gmb(N) (Section 5.2: "Gmb = estimated bulk
    // specific gravity, using sample dimensions and weight") for the 4800 g sample the
    // section says was quartered, a 150 mm mould and the specimen's Gmm.
    Specimen s;
    s.id = id;
    s.gyrations = p.N;
    s.height_mm = p.h;
    s.gmm = gmm;
    s.mass_g = 4800.0;
    auto c = compute_curve(s);
    CHECK_FALSE(c.corrected);
    // Rep. SP5-2 sits 0.1 above throughout (implied mass 4794-4799 g): allow 0.12 there.
    const double tol = id == "Rep. SP5-2" ? 0.12 : 0.1;
    for (std::size_t i = 0; i < p.N.size(); ++i) {
      INFO("N = " << p.N[i]);
      CHECK(std::abs(c.percent_gmm[i] - p.pct[i]) <= tol);
    }
    // With the measured final Gmb (AASHTO T 312 correction) the final %Gmm is
    // 100 Gmb/Gmm by construction, and the correction factor is the ratio of measured to
    // estimated final Gmb. The report's printed %Gmm are not corrected: they are 1.1 to
    // 2.5 points lower (a finding, kept here so that it is not mistaken for a bug).
    s.gmb_final = gmb;
    auto k = compute_curve(s);
    CHECK(k.corrected);
    CHECK(k.percent_gmm.back() == Approx(100.0 * gmb / gmm).epsilon(1e-12));
    CHECK(k.correction_factor == Approx(gmb / c.gmb.back()).epsilon(1e-12));
    CHECK(k.percent_gmm.back() - p.pct.back() > 1.0);
    // The mass cancels in the corrected curve.
    s.mass_g.reset();
    auto m = compute_curve(s);
    for (std::size_t i = 0; i < p.N.size(); ++i) CHECK(m.percent_gmm[i] == Approx(k.percent_gmm[i]).epsilon(1e-12));
    CHECK(std::isnan(m.correction_factor));
  }
}

TEST_CASE("criteria tables match datasets/ndesign_*.csv (report Tables 2.1-2.3)", "[compaction][criteria]") {
  auto num_or_nan = [](const mix::io::Column& c, std::size_t r) { return c.is_missing(r) ? NAN : c.value(r); };
  auto same = [](double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; };
  // The columns Tables 2.1 and 2.2 share: traffic class and Ninitial, Ndesign, Nmaximum.
  auto check_gyrations = [&](const TrafficLevel& row, const mix::io::Table& t, std::size_t r) {
    CHECK(row.traffic_text == t.column("traffic_esals_million_text").text(r));
    CHECK(same(row.esals_min, num_or_nan(t.column("esals_million_min"), r)));
    CHECK(same(row.esals_max, num_or_nan(t.column("esals_million_max"), r)));
    CHECK(row.ninitial == t.column("ninitial").value(r));
    CHECK(row.ndesign == t.column("ndesign").value(r));
    CHECK(row.nmax == t.column("nmax").value(r));
  };
  {
    auto t = mix::io::read_csv_file(data_dir + "ndesign_aashto.csv");
    const auto& rows = criteria_table(CriteriaTable::aashto);
    REQUIRE(rows.size() == t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) check_gyrations(rows[r], t, r);
  }
  {
    auto t = mix::io::read_csv_file(data_dir + "ndesign_nchrp_9_9.csv");
    const auto& rows = criteria_table(CriteriaTable::nchrp_9_9);
    REQUIRE(rows.size() == t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) {
      check_gyrations(rows[r], t, r);
      CHECK(rows[r].max_gmm_ninitial == t.column("gmm_at_ninitial_pct_max").value(r));
      CHECK(rows[r].max_gmm_nmax == 98.0);  // garbled in the text, see compaction.cpp
    }
  }
  {
    auto t = mix::io::read_csv_file(data_dir + "ndesign_prowell_brown.csv");
    const auto& rows = criteria_table(CriteriaTable::prowell_brown);
    REQUIRE(rows.size() == t.rows());
    for (std::size_t r = 0; r < t.rows(); ++r) {
      CHECK(rows[r].traffic_text == t.column("traffic_20yr_esals_million_text").text(r));
      CHECK(rows[r].traffic_2yr_text == t.column("traffic_2yr_esals_million_text").text(r));
      CHECK(same(rows[r].esals_min, num_or_nan(t.column("esals_million_min"), r)));
      CHECK(same(rows[r].esals_max, num_or_nan(t.column("esals_million_max"), r)));
      CHECK(same(rows[r].esals_2yr_min, num_or_nan(t.column("esals_2yr_million_min"), r)));
      CHECK(same(rows[r].esals_2yr_max, num_or_nan(t.column("esals_2yr_million_max"), r)));
      CHECK(rows[r].ndesign == t.column("ndesign_binder_below_pg76").value(r));
      const auto& deep = t.column("ndesign_binder_pg76_or_deeper_100mm");
      CHECK(rows[r].ndesign_pg76_or_deeper == (deep.is_missing(r) ? 0 : deep.value(r)));
      CHECK(rows[r].ninitial == 0);
      CHECK(rows[r].nmax == 0);
    }
  }
  // Class boundaries: lower bound inclusive, upper exclusive.
  CHECK(traffic_level(CriteriaTable::aashto, 0.0).ndesign == 50);
  CHECK(traffic_level(CriteriaTable::aashto, 0.29).ndesign == 50);
  CHECK(traffic_level(CriteriaTable::aashto, 0.3).ndesign == 75);
  CHECK(traffic_level(CriteriaTable::aashto, 3.0).ndesign == 100);
  CHECK(traffic_level(CriteriaTable::aashto, 30.0).ndesign == 125);
  CHECK(traffic_level(CriteriaTable::nchrp_9_9, 0.5).ndesign == 70);
  CHECK(traffic_level(CriteriaTable::prowell_brown, 5.0).ndesign == 80);
  CHECK(traffic_level(CriteriaTable::prowell_brown, 50.0).ndesign == 100);
  CHECK_THROWS_AS(traffic_level(CriteriaTable::aashto, -1.0), mix::InputError);
}

TEST_CASE("criteria checks on a measured curve", "[compaction][criteria]") {
  auto tables = read_compaction("compaction_loose_mixes.csv");
  const auto& p = tables.at("SP5-1");
  Specimen s;
  s.id = "SP5-1";
  s.gyrations = p.N;
  s.height_mm = p.h;
  s.gmm = 2.431;
  s.gmb_final = 2.358;  // corrected: 97.0 %Gmm at N = 50
  auto c = compute_curve(s);
  CriteriaOptions o;
  o.traffic_esals_million = 0.2;  // AASHTO < 0.3 M: Ni 6, Nd 50, Nm 75
  auto k = check_criteria(c, o);
  REQUIRE(k.ndesign == 50);
  REQUIRE(k.checks.size() == 4);
  CHECK(k.checks[0].name == "%Gmm at Ninitial");
  CHECK(k.checks[0].value == Approx(c.percent_gmm[5]));
  CHECK(*k.checks[0].pass == (c.percent_gmm[5] <= 91.5));
  CHECK(k.checks[1].value == Approx(97.0).margin(0.01));
  CHECK(*k.checks[1].pass);  // 96 +- 1
  CHECK_FALSE(k.checks[2].pass.has_value());  // Nmax = 75 not compacted
  CHECK(k.checks[3].name == "Superpave 5: %Gmm at Ndesign");
  CHECK_FALSE(*k.checks[3].pass);  // 97.0 vs 95 +- 1
  // Interpolation in log N between recorded gyrations.
  const double v = percent_gmm_at(c, 15);
  const double t = (std::log(15.0) - std::log(10.0)) / (std::log(20.0) - std::log(10.0));
  CHECK(v == Approx(c.percent_gmm[9] + t * (c.percent_gmm[10] - c.percent_gmm[9])));
  CHECK(std::isnan(percent_gmm_at(c, 60)));
}

TEST_CASE("Eq. 4.4 with Table 4.2 reaches about 95 % at N = 30, 50, 70, 100", "[compaction][report]") {
  auto t = mix::io::read_csv_file(data_dir + "compaction_model_params.csv");
  REQUIRE(t.rows() == 4);
  const double nominal[] = {30, 50, 70, 100};
  const double expected[] = {94.34, 94.73, 94.46, 95.47};  // recomputed from the printed parameters
  auto m = make_model(ModelKind::eq44);
  for (std::size_t r = 0; r < 4; ++r) {
    mix::fit::Vector p(3);
    p << t.column("phi_0").value(r), t.column("b").value(r), t.column("tau_0").value(r);
    const double g = m.f(nominal[r], p);
    INFO(t.column("curve").text(r) << ": " << g << " %Gmm at N = " << nominal[r]);
    CHECK(g == Approx(expected[r]).margin(0.005));
    // The issue asks for 95 within 0.5; the printed parameters give 94.3-95.5, so N30
    // (0.66 low) and N70 (0.54 low) miss by that margin. All are within 0.7.
    CHECK(std::abs(g - 95.0) <= 0.7);
    // Inverse: the gyrations to 95 %.
    const double n95 = inverse(ModelKind::eq44, p, 95.0);
    CHECK(m.f(n95, p) == Approx(95.0).epsilon(1e-12));
  }
}

TEST_CASE("fitting Eq. 4.4 to curves generated from Table 4.2 recovers the parameters", "[compaction][fit]") {
  auto t = mix::io::read_csv_file(data_dir + "compaction_model_params.csv");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const double phi0 = t.column("phi_0").value(r), B = t.column("b").value(r), tau0 = t.column("tau_0").value(r);
    const auto N = lab_gyrations(100);
    INFO(t.column("curve").text(r));
    // Without noise: exact.
    auto exact = fit_model(eq44_curve(phi0, B, tau0, N), ModelKind::eq44);
    REQUIRE(exact.ok);
    CHECK(exact.result.p[0] == Approx(phi0).epsilon(1e-7));
    CHECK(exact.result.p[1] == Approx(B).epsilon(1e-6));
    CHECK(exact.result.p[2] == Approx(tau0).epsilon(1e-6));
    // With noise (sd 0.1 %Gmm): within three standard errors for a fixed seed (12
    // checks, each failing with probability 0.3 %), and over 200 replicates the +-1 se
    // and 95 % interval coverages are near 68 % and 95 %: the standard errors are right.
    auto noisy = fit_model(eq44_curve(phi0, B, tau0, N, 0.1, 7 + static_cast<unsigned>(r)), ModelKind::eq44);
    REQUIRE(noisy.ok);
    const double truth[] = {phi0, B, tau0};
    for (int j = 0; j < 3; ++j) CHECK(std::abs(noisy.result.p[j] - truth[j]) <= 3.0 * noisy.result.se[j]);
    if (r == 1) {
      int within1 = 0, within2 = 0, total = 0;
      for (unsigned rep = 0; rep < 200; ++rep) {
        auto f = fit_model(eq44_curve(phi0, B, tau0, N, 0.1, 1000 + rep), ModelKind::eq44);
        if (!f.ok) continue;
        for (int j = 0; j < 3; ++j) {
          const double z = std::abs(f.result.p[j] - truth[j]) / f.result.se[j];
          within1 += z <= 1.0;
          within2 += z <= f.result.t_critical;
          ++total;
        }
      }
      REQUIRE(total >= 570);
      INFO("coverage: " << within1 / double(total) << " within 1 se, " << within2 / double(total) << " within t se");
      CHECK(within1 / double(total) == Approx(0.68).margin(0.08));
      CHECK(within2 / double(total) == Approx(0.95).margin(0.04));
    }
  }
}

TEST_CASE("model comparison and prediction of the gyrations to a target", "[compaction][fit]") {
  const auto N = lab_gyrations(100);
  auto c = eq44_curve(0.7585, 4.571, 42.06, N, 0.05, 3);
  auto fits = fit_models(c, all_models());
  REQUIRE(fits.size() == 4);
  const auto& eq = fits[0];
  REQUIRE(eq.ok);
  REQUIRE(fits[1].ok);
  CHECK(eq.result.aic < fits[1].result.aic);  // the generating model beats log-linear
  double wsum = 0;
  for (const auto& f : fits)
    if (f.ok) wsum += f.akaike_weight;
  CHECK(wsum == Approx(1.0));
  mix::fit::Vector truth(3);
  truth << 0.7585, 4.571, 42.06;
  const double n95 = inverse(ModelKind::eq44, truth, 95.0);
  auto pr = gyrations_for(eq, 95.0);
  CHECK(pr.n > 0);
  CHECK(pr.ci_low < n95);
  CHECK(pr.ci_high > n95);
  CHECK(pr.se > 0);
  // Log-linear: closed form.
  auto ll = fits[1];
  CHECK(inverse(ModelKind::loglinear, ll.result.p, 95.0) ==
        Approx(std::pow(10.0, (95.0 - ll.result.p[0]) / ll.result.p[1])));
  // A target the model never reaches.
  auto never = gyrations_for(eq, 100.0);
  CHECK(std::isnan(never.n));
  CHECK_FALSE(never.note.empty());
  // The slope index equals the log-linear k.
  auto idx = densification_indices(c);
  CHECK(idx.slope == Approx(ll.result.p[1]).epsilon(1e-8));
  CHECK(idx.slope_se == Approx(ll.result.se[1]).epsilon(1e-6));
}

TEST_CASE("locking point: the report's 2-2-3 rule on constructed sequences", "[compaction][locking]") {
  // Gyrations 1..12: pairs at 5-6 and 7-8, a triple from 9.
  auto c = height_curve({130.0, 129.5, 129.1, 128.8, 128.6, 128.6, 128.5, 128.5, 128.4, 128.4, 128.4, 128.3});
  auto lp = locking_point(c);
  REQUIRE(lp.found);
  CHECK(lp.n == 9);
  CHECK(lp.resolution_mm == 0.1);
  CHECK(lp.percent_gmm == Approx(c.percent_gmm[8]));
  // The alternatives.
  CHECK(locking_point(c, {LockingRule::three_equal}).n == 9);
  CHECK(locking_point(c, {LockingRule::two_equal}).n == 5);
  LockingOptions rate;
  rate.rule = LockingRule::rate;
  rate.rate_mm = 0.25;
  CHECK(locking_point(c, rate).n == 4);  // 128.8 -> 128.6 is the first drop below 0.25 mm

  // A triple that is not preceded by two pairs does not count; the first one that is does.
  auto d = height_curve({130.0, 129.0, 128.9, 128.9, 128.9, 128.8, 128.7, 128.7, 128.6, 128.6, 128.5, 128.5, 128.5});
  CHECK(locking_point(d).n == 11);
  CHECK(locking_point(d, {LockingRule::three_equal}).n == 3);

  // A run of three before the pairs (1 pair + triple) is not the pattern.
  auto e = height_curve({130.0, 129.0, 128.9, 128.9, 128.8, 128.8, 128.8});
  CHECK_FALSE(locking_point(e).found);

  // None found: strictly decreasing heights.
  auto none = height_curve({130.0, 129.0, 128.2, 127.5, 126.9, 126.4, 126.0, 125.7});
  auto ln = locking_point(none);
  CHECK_FALSE(ln.found);
  CHECK(std::isnan(ln.n));
  CHECK_FALSE(ln.note.empty());

  // The pattern must be on consecutive gyrations: a gap breaks it.
  auto gap = height_curve({128.6, 128.6, 128.5, 128.5, 128.4, 128.4, 128.4}, {5, 6, 7, 8, 10, 11, 12});
  CHECK_FALSE(locking_point(gap).found);
  auto sparse = height_curve({130.0, 128.0, 127.0}, {10, 20, 30});
  auto ls = locking_point(sparse);
  CHECK_FALSE(ls.found);
  CHECK(ls.note.find("consecutive") != std::string::npos);
}

TEST_CASE("locking point on heights rounded to 0.1 mm", "[compaction][locking]") {
  // A sensor at 0.01 mm: no equal heights at that resolution, the 2-2-3 pattern at 0.1.
  const std::vector<double> raw = {130.02, 129.51, 129.08, 128.83, 128.63, 128.57, 128.52, 128.46,
                                   128.44, 128.41, 128.36, 128.28};
  auto c = height_curve(raw);
  auto fine = locking_point(c);
  CHECK(fine.resolution_mm == 0.01);
  CHECK_FALSE(fine.found);
  LockingOptions o;
  o.resolution_mm = 0.1;
  auto coarse = locking_point(c, o);
  REQUIRE(coarse.found);
  CHECK(coarse.n == 9);  // 128.6 128.6 | 128.5 128.5 | 128.4 128.4 128.4
  // The same heights printed at 0.1 mm give the same answer with detection.
  std::vector<double> rounded;
  for (double h : raw) rounded.push_back(std::round(h * 10) / 10);
  CHECK(locking_point(height_curve(rounded)).n == 9);
  CHECK(detect_resolution({129, 128, 127.5}) == 0.1);
  CHECK(detect_resolution({129, 128}) == 1.0);
}

TEST_CASE("locking point: two gyrations at the same height means at least two (issue 20)", "[compaction][locking]") {
  // Eq. 4.4 (phi0 0.832, B 3.7, tau0 35) for a 5000 g specimen, Gmm 2.5, 150 mm mould, with
  // heights h = mass / (pi d^2/4 Gmm %Gmm) rounded to 0.1 mm as a compactor prints them.
  // Every rounded height is at least 0.0006 mm from a rounding boundary.
  Specimen s;
  s.id = "eq44";
  s.gmm = 2.5;
  s.mass_g = 5000;
  const double area_cm2 = 3.14159265358979323846 * 7.5 * 7.5;
  for (int n = 1; n <= 58; ++n) {
    const double p = 1.0 - (1.0 - 0.832) / (1.0 + 3.7 * std::log1p(n / 35.0));
    s.gyrations.push_back(n);
    s.height_mm.push_back(std::round(5000.0 / (area_cm2 * 2.5 * p)  * 100.0) / 10.0);
  }
  const auto c = compute_curve(s);
  // Runs of equal heights from N = 38: 2 @ 38, 1, 1, 2 @ 42, 2 @ 44, 2 @ 46, 1 @ 48, then
  // 2 @ 49, 3 @ 51, 2 @ 54, 3 @ 56 (to the last gyration, 58).
  std::vector<std::pair<int, int>> runs;
  for (std::size_t i = 0; i < c.height_mm.size(); ++i) {
    if (i > 0 && c.height_mm[i] == c.height_mm[i - 1]) ++runs.back().second;
    else runs.push_back({static_cast<int>(c.N[i]), 1});
  }
  const std::vector<std::pair<int, int>> tail(runs.end() - 5, runs.end());
  CHECK(tail == std::vector<std::pair<int, int>>{{48, 1}, {49, 2}, {51, 3}, {54, 2}, {56, 3}});
  for (const auto& r : runs)
    if (r.first < 38) CHECK(r.second == 1);
  // The default reads "two gyrations at the same height" as at least two: the run of
  // three at N = 51 contains a set of two, so the triple at 56 follows two sets.
  const auto lp = locking_point(c);
  REQUIRE(lp.found);
  CHECK(lp.n == 56);
  CHECK(lp.rule == "pine");
  CHECK(lp.percent_gmm == c.percent_gmm[55]);
  // Each set exactly two: none on this curve, with the reason.
  const auto strict = locking_point(c, {LockingRule::pine_strict});
  CHECK_FALSE(strict.found);
  CHECK(std::isnan(strict.n));
  CHECK(strict.rule == "pine-strict");
  CHECK(strict.note == "no run of three equal heights preceded by two runs of exactly two (at 0.1 mm)");
  CHECK(parse_locking_rule("pine-strict") == LockingRule::pine_strict);
  CHECK(parse_locking_rule("2-2-3") == LockingRule::pine);
  CHECK_THROWS_WITH(parse_locking_rule("322"), Catch::Contains("choose pine, pine-strict, three, two or rate"));
}

TEST_CASE("a nearly flat curve: the models reach 92/98 %Gmm beyond 10,000 gyrations or never (issue 20)",
          "[compaction][indices]") {
  // 12 gyrations from 130.0 to 129.3 mm (82.4 to 82.8 %Gmm): model_area summed once per
  // gyration up to the fitted model's N at 92 %, astronomically large, and never returned.
  Specimen s;
  s.id = "flat";
  s.gmm = 2.537;
  s.mass_g = 4800;
  for (int n = 1; n <= 12; ++n) s.gyrations.push_back(n);
  s.height_mm = {130.0, 129.9, 129.8, 129.8, 129.7, 129.6, 129.6, 129.5, 129.5, 129.4, 129.4, 129.3};
  const auto c = compute_curve(s);
  int fitted = 0;
  for (auto kind : {ModelKind::loglinear, ModelKind::eq44, ModelKind::invlog}) {
    INFO(model_name(kind));
    const auto m = fit_model(c, kind);
    if (!m.ok) continue;
    ++fitted;
    const auto idx = densification_indices(c, 8, &m);
    CHECK(std::isnan(idx.cdi));
    CHECK(std::isnan(idx.cei));
    CHECK(std::isnan(idx.tdi));
    CHECK(std::isnan(idx.n92));
    CHECK(std::isnan(idx.n98));
    CHECK_FALSE(idx.extrapolated);
    const double n92 = inverse(kind, m.result.p, 92.0);
    const std::string why = std::isfinite(n92) ? "does not reach 92 %Gmm within 10000 gyrations" : "does not reach";
    REQUIRE(idx.notes.size() == 3);
    CHECK_THAT(idx.notes[0], Catch::StartsWith("CDI not available") && Catch::Contains(why));
    CHECK_THAT(idx.notes[1], Catch::StartsWith("CEI not available") && Catch::Contains(why));
    CHECK_THAT(idx.notes[2], Catch::StartsWith("TDI not available") && Catch::Contains("does not reach"));
    const auto pr = gyrations_for(m, 95.0);
    CHECK(std::isnan(pr.n));
    CHECK_THAT(pr.note, Catch::Contains("95 %Gmm"));
  }
  CHECK(fitted >= 1);
  // The limit, max_gyrations: a log-linear model 76 + 4 log10 N reaches 92 % at N = 10^4
  // and its CEI is the trapezoids at every gyration from 8 to 10^4, close to the integral
  // 4 int_8^1e4 log10(N / 8) dN; with k = 3.99 it reaches 92 % beyond 10^4: no index.
  Specimen l;
  for (int n = 1; n <= 12; ++n) l.gyrations.push_back(n), l.percent_gmm.push_back(76.0 + 4.0 * std::log10(n));
  const auto cl = compute_curve(l);
  ModelFit m;
  m.kind = ModelKind::loglinear;
  m.model = make_model(m.kind);
  m.ok = true;
  m.result.p = mix::fit::Vector(2);
  m.result.p << 76.0, 4.0;
  const double n92 = inverse(m.kind, m.result.p, 92.0);
  REQUIRE(n92 <= max_gyrations);
  auto F = [](double x) { return (x * std::log(x) - x) / std::log(10.0); };  // int log10 N dN
  const double integral = 4.0 * (F(n92) - F(8.0) - std::log10(8.0) * (n92 - 8.0));
  const auto at_limit = densification_indices(cl, 8, &m);
  CHECK(at_limit.cei == Approx(integral).epsilon(1e-6));
  CHECK(at_limit.n92 == Approx(1e4));
  m.result.p << 76.0, 3.99;
  const auto past = densification_indices(cl, 8, &m);
  CHECK(std::isnan(past.cei));
  CHECK(std::isnan(past.n92));
  CHECK_THAT(past.notes[1], Catch::Contains("does not reach 92 %Gmm within 10000 gyrations"));
}

TEST_CASE("densification indices on a curve with a known area", "[compaction][indices]") {
  // %Gmm = 80 + N on N = 1..20: 92 % at N = 12 and 98 % at N = 18.
  Specimen s;
  for (int n = 1; n <= 20; ++n) s.gyrations.push_back(n), s.percent_gmm.push_back(80.0 + n);
  auto c = compute_curve(s);
  auto idx = densification_indices(c, 8);
  CHECK(idx.n92 == Approx(12.0));
  CHECK(idx.n98 == Approx(18.0));
  CHECK(idx.cei == Approx(8.0));   // int_8^12 (N + 80 - 88) dN
  CHECK(idx.cdi == Approx(8.0));   // Ninitial = 8
  CHECK(idx.tdi == Approx(18.0));  // int_12^18 (N + 80 - 92) dN
  auto idx7 = densification_indices(c, 7);
  CHECK(idx7.cdi == Approx(12.5));  // int_7^12 (N - 7) dN
  // A curve that stops below 98 %: TDI is not available without a model ...
  Specimen t;
  for (int n = 1; n <= 14; ++n) t.gyrations.push_back(n), t.percent_gmm.push_back(80.0 + n);
  auto short_idx = densification_indices(compute_curve(t));
  CHECK(std::isfinite(short_idx.cei));
  CHECK(std::isnan(short_idx.tdi));
  CHECK_FALSE(short_idx.notes.empty());
  // ... and comes from the fitted curve with one.
  auto c44 = eq44_curve(0.7585, 4.571, 42.06, lab_gyrations(50));
  auto m = fit_model(c44, ModelKind::eq44);
  REQUIRE(m.ok);
  auto ext = densification_indices(c44, 8, &m);
  CHECK(ext.extrapolated);
  CHECK(ext.tdi > 0);
  CHECK(ext.n98 > 50);
}

TEST_CASE("bad input is an InputError naming the specimen", "[compaction][input]") {
  Specimen s;
  s.id = "X";
  s.gyrations = {1, 2, 2, 3};
  s.height_mm = {130, 129, 128, 127};
  s.gmm = 2.5;
  s.mass_g = 4500;
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("increase strictly") && Catch::Contains("'X'"));
  s.gyrations = {1, 2, 3, 4};
  s.height_mm = {130, 129, 129.5, 127};
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("height grows"));
  s.height_mm = {130, 129, 128, 127};
  s.mass_g.reset();
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("mass"));
  s.mass_g = 4500;
  s.gmm.reset();
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("Gmm"));
  s.gmm = 2.5;
  s.diameter_mm = 0;
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("diameter"));
  s.diameter_mm = 150;
  s.gyrations = {1};
  s.height_mm = {130};
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("at least 2"));
  Specimen p;
  p.gyrations = {1, 2, 3};
  p.percent_gmm = {85, 101, 102};
  CHECK_THROWS_AS(compute_curve(p), mix::InputError);
  p.percent_gmm = {85, 84, 86};
  CHECK_THROWS_AS(compute_curve(p), mix::InputError);
  CHECK_THROWS_AS(parse_model("nope"), mix::InputError);
  CHECK_THROWS_AS(parse_locking_rule("nope"), mix::InputError);
  CHECK_THROWS_AS(parse_criteria("nope"), mix::InputError);
}

// ---- fuzzing findings: values out of range, degenerate curves, option levels ------------

namespace {

const double nan_ = std::nan(""), inf_ = HUGE_VAL;

Specimen lab_specimen() {
  Specimen s;
  s.id = "X";
  s.gyrations = {1, 2, 3, 5, 10, 20, 50};
  s.height_mm = {135.2, 132.2, 130.3, 127.7, 124.4, 121.3, 118.0};
  s.gmm = 2.431;
  s.mass_g = 4800;
  return s;
}

}  // namespace

TEST_CASE("single values: whole gyrations, positive lengths, gravities 1-4", "[compaction][input]") {
  CHECK_FALSE(value_problem(Field::gyration, 1));
  CHECK_FALSE(value_problem(Field::gyration, 160));
  for (double bad : {0.0, -5.0, 2.5, nan_, inf_})
    CHECK(value_problem(Field::gyration, bad).value_or("").find("whole number") != std::string::npos);
  CHECK_FALSE(value_problem(Field::height, 118));
  for (double bad : {0.0, -130.0, nan_, inf_}) CHECK(value_problem(Field::height, bad));
  CHECK_FALSE(value_problem(Field::percent_gmm, 100));
  for (double bad : {0.0, 100.5, nan_}) CHECK(value_problem(Field::percent_gmm, bad));
  for (double bad : {0.0, -3.0, nan_, inf_}) CHECK(value_problem(Field::mass, bad));
  for (double bad : {0.0, nan_, -150.0}) CHECK(value_problem(Field::diameter, bad));
  // The specific-gravity range is mix::volumetrics::gravity_problem's (the volumetrics check).
  CHECK_FALSE(value_problem(Field::gmm, 2.431));
  CHECK_FALSE(value_problem(Field::gmb_final, 1.0));
  CHECK_FALSE(value_problem(Field::gmb_final, 4.0));
  for (double bad : {10.0, 1e308, 1e-300, 0.99, nan_, -2.4}) {
    INFO(bad);
    CHECK(value_problem(Field::gmm, bad).value_or("").find("outside 1-4") != std::string::npos);
    CHECK(value_problem(Field::gmb_final, bad));
  }
}

TEST_CASE("compute_curve rejects implausible gravities, masses and fractional gyrations", "[compaction][input]") {
  CHECK_NOTHROW(compute_curve(lab_specimen()));
  auto s = lab_specimen();
  s.gmm = 10;  // would give %Gmm near 20
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("Gmm 10 is outside 1-4") && Catch::Contains("'X'"));
  s.gmm = 1e308;
  CHECK_THROWS_AS(compute_curve(s), mix::InputError);
  s = lab_specimen();
  s.gmb_final = 1e-300;
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("measured Gmb 1e-300 is outside 1-4"));
  s.gmb_final = 2.5;  // denser than its Gmm
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("exceeds Gmm"));
  // The mass must give a plausible estimated Gmb with the mould and the heights.
  s = lab_specimen();
  for (double mass : {48.0, 4.8, 1e308, 48000.0}) {
    INFO(mass);
    s.mass_g = mass;
    CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("estimated Gmb"));
  }
  s.mass_g = 5800;  // estimated Gmb 2.78 > Gmm 2.431: 114 %Gmm
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("cannot be denser"));
  s = lab_specimen();
  s.diameter_mm = 0.15;  // metres
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("estimated Gmb"));
  s = lab_specimen();
  s.gyrations[2] = 2.5;
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("gyration 2.5 is not a whole number"));
  // Issue 20: 1e300 gyrations spun forever; the range is 1 to max_gyrations (10,000).
  s = lab_specimen();
  s.gyrations.back() = 1e300;
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("gyration 1e+300 is not a whole number from 1 to 10000"));
  s.gyrations.back() = mix::compaction::max_gyrations + 1;
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("gyration 10001 is not a whole number from 1 to 10000"));
  CHECK(mix::compaction::value_problem(mix::compaction::Field::gyration, 10000) == std::nullopt);
}

TEST_CASE("compute_curve names the origin of a value when it is known", "[compaction][input]") {
  auto s = lab_specimen();
  s.origin.file = "runs.csv";
  for (std::size_t i = 0; i < s.gyrations.size(); ++i) {
    s.origin.gyrations.push_back("runs.csv:" + std::to_string(i + 2) + ":2 (column 'N')");
    s.origin.values.push_back("runs.csv:" + std::to_string(i + 2) + ":3 (column 'height_mm')");
  }
  s.origin.gmm = "--gmm";
  s.height_mm[2] = -130;
  CHECK_THROWS_WITH(compute_curve(s), "runs.csv:4:3 (column 'height_mm'): specimen 'X': height -130 mm is not a "
                                      "positive length (N = 3)");
  s = Specimen(s);
  s.height_mm = lab_specimen().height_mm;
  s.gyrations[3] = 2.5;
  CHECK_THROWS_WITH(compute_curve(s), Catch::StartsWith("runs.csv:5:2 (column 'N'): specimen 'X': gyration 2.5"));
  s.gyrations[3] = 3;
  CHECK_THROWS_WITH(compute_curve(s), Catch::StartsWith("runs.csv:5:2 (column 'N'): specimen 'X': gyrations must "
                                                        "increase strictly"));
  s.gyrations = lab_specimen().gyrations;
  s.gmm = 10;
  CHECK_THROWS_WITH(compute_curve(s), Catch::StartsWith("--gmm: specimen 'X': Gmm 10"));
  s.gmm.reset();
  CHECK_THROWS_WITH(compute_curve(s), Catch::StartsWith("runs.csv: specimen 'X': heights given but no Gmm"));
  // %Gmm input: the value's cell.
  Specimen p;
  p.id = "P";
  p.gyrations = {1, 2, 5};
  p.percent_gmm = {82, 84, 187};
  p.origin.values = {"p.csv:2:2 (column 'percent_gmm')", "p.csv:3:2 (column 'percent_gmm')",
                     "p.csv:4:2 (column 'percent_gmm')"};
  CHECK_THROWS_WITH(compute_curve(p), Catch::StartsWith("p.csv:4:2 (column 'percent_gmm'): specimen 'P': %Gmm 187"));
}

TEST_CASE("a specimen that does not densify has no curve (NumericalError)", "[compaction][input]") {
  auto s = lab_specimen();
  s.height_mm.assign(s.gyrations.size(), 120.0);
  s.gmm = 2.5;
  CHECK_THROWS_AS(compute_curve(s), mix::NumericalError);
  CHECK_THROWS_WITH(compute_curve(s), Catch::Contains("'X'") && Catch::Contains("does not densify"));
  Specimen p;
  p.id = "P";
  p.gyrations = {1, 2, 5};
  p.percent_gmm = {90, 90, 90};
  CHECK_THROWS_AS(compute_curve(p), mix::NumericalError);
  // Bad input is still reported as bad input first (exit 2, not 3).
  s.gmm = 10;
  CHECK_THROWS_AS(compute_curve(s), mix::InputError);
  // The fits never report a statistic that is not a number: on a flat curve (built
  // directly, past compute_curve) every model fails with a reason.
  Curve flat;
  flat.id = "flat";
  flat.N = {1, 2, 3, 5, 10, 20, 50};
  flat.percent_gmm.assign(flat.N.size(), 90.0);
  for (const auto& f : fit_models(flat, all_models())) {
    INFO(model_name(f.kind) << ": " << f.message);
    CHECK_FALSE(f.ok);
    CHECK_FALSE(f.message.empty());
  }
  // A well-posed fit still has finite statistics.
  auto good = fit_model(compute_curve(lab_specimen()), ModelKind::loglinear);
  REQUIRE(good.ok);
  CHECK(std::isfinite(good.result.aic));
  CHECK(std::isfinite(good.result.r2));
}

TEST_CASE("criteria levels: 1 <= Ninitial < Ndesign <= Nmaximum and a finite tolerance", "[compaction][criteria]") {
  CriteriaOptions o;
  auto k = criteria_levels(o);  // AASHTO 3 to <30 M: 8, 100, 160
  CHECK(k.ninitial == 8);
  CHECK(k.ndesign == 100);
  CHECK(k.nmax == 160);
  CHECK(k.checks.empty());
  o.ndesign = 50;  // the < 0.3 M row: 6, 50, 75
  CHECK(criteria_levels(o).nmax == 75);
  for (double tol : {nan_, -1.0, inf_}) {
    CriteriaOptions t;
    t.ndesign_tolerance = tol;
    CHECK_THROWS_WITH(criteria_levels(t), Catch::Contains("tolerance"));
  }
  CriteriaOptions zero;
  zero.ndesign_tolerance = 0.0;
  CHECK_NOTHROW(criteria_levels(zero));
  for (int bad : {0, -5}) {
    CriteriaOptions n;
    n.ninitial = bad;
    CHECK_THROWS_WITH(criteria_levels(n), Catch::Contains("Ninitial") && Catch::Contains(">= 1"));
    n.ninitial.reset();
    n.nmax = bad;
    CHECK_THROWS_AS(criteria_levels(n), mix::InputError);
  }
  CriteriaOptions order;
  order.ndesign = 50;
  order.ninitial = 100;
  order.nmax = 10;
  CHECK_THROWS_WITH(criteria_levels(order), Catch::Contains("Ninitial 100 (given), Ndesign 50 (given), Nmaximum 10 "
                                                            "(given) are out of order") &&
                                                Catch::Contains("AASHTO R 35"));
  CriteriaOptions equal;
  equal.ninitial = 50;
  equal.ndesign = 50;
  CHECK_THROWS_AS(criteria_levels(equal), mix::InputError);  // Ninitial must be below Ndesign
  CriteriaOptions beyond;
  beyond.ndesign = 200;  // above the table's Nmaximum 160
  CHECK_THROWS_WITH(criteria_levels(beyond), Catch::Contains("Nmaximum 160 (from the aashto table)"));
  beyond.nmax = 200;  // Ndesign = Nmaximum is allowed
  CHECK(criteria_levels(beyond).nmax == 200);
  // Prowell & Brown has no Ninitial or Nmaximum: only what is defined is compared.
  CriteriaOptions pb;
  pb.table = CriteriaTable::prowell_brown;
  pb.ndesign = 300;
  CHECK(criteria_levels(pb).ndesign == 300);
  // check_criteria applies the same checks.
  CHECK_THROWS_AS(check_criteria(compute_curve(lab_specimen()), order), mix::InputError);
}

TEST_CASE("locking-point settings must be finite", "[compaction][locking]") {
  auto c = height_curve({130.0, 129.5, 129.1, 128.8, 128.6, 128.6, 128.5, 128.5, 128.4, 128.4, 128.4, 128.3});
  for (double bad : {inf_, nan_, -0.1}) {
    LockingOptions o;
    o.resolution_mm = bad;
    CHECK_THROWS_AS(locking_point(c, o), mix::InputError);
    LockingOptions r;
    r.rule = LockingRule::rate;
    r.rate_mm = bad;
    CHECK_THROWS_AS(locking_point(c, r), mix::InputError);
  }
}

TEST_CASE("Eq 4.4 with Table 4.2 Cat3:N50 reaches about 95 % at N = 50 (Section 4.6.1, the DEM's calibration target)", "[compaction][eq44]") {
  const double phi50 = mix::compaction::eq44_percent_gmm(50, 0.7585, 4.571, 42.06) / 100;
  CHECK(phi50 == Approx(1 - 0.2415 / (1 + 4.571 * std::log(1 + 50 / 42.06))).epsilon(1e-12));
  CHECK(phi50 == Approx(0.95).margin(0.005));
  CHECK(mix::compaction::eq44_percent_gmm(0, 0.7585, 4.571, 42.06) == Approx(75.85).epsilon(1e-12));
}

TEST_CASE("the compaction slope: least squares of %Gmm on log10 N", "[compaction]") {
  using mix::compaction::compaction_slope;
  // N = 1, 10, 100 (x = 0, 1, 2) and 80, 89, 96: slope (96 − 80)/2 = 8, intercept 88.333 − 8,
  // residuals −1/3, 2/3, −1/3, so SE = sqrt((2/3)/(3 − 2)/2) = sqrt(1/3)
  const auto a = compaction_slope({1, 10, 100}, {80, 89, 96});
  CHECK(a.slope == Approx(8.0).epsilon(1e-12));
  CHECK(a.intercept == Approx(80.0 + 1.0 / 3.0).epsilon(1e-12));
  CHECK(a.slope_se == Approx(std::sqrt(1.0 / 3.0)).epsilon(1e-12));
  // two points: the line through them, no SE
  const auto b = compaction_slope({2, 20}, {85, 91});
  CHECK(b.slope == Approx(6.0).epsilon(1e-12));
  CHECK(std::isnan(b.slope_se));
  CHECK_THROWS_WITH(compaction_slope({1}, {80}), Catch::Contains("at least two gyrations"));
  CHECK_THROWS_WITH(compaction_slope({1, 2}, {80}), Catch::Contains("2 gyrations but 1 %Gmm values"));
  CHECK_THROWS_WITH(compaction_slope({0, 2}, {80, 81}), Catch::Contains("N must be positive"));
  CHECK_THROWS_WITH(compaction_slope({5, 5}, {80, 81}), Catch::Contains("all the same"));
}
