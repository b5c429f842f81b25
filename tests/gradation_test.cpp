// Gradations checked against the report's Tables 5.3, 5.7, 5.8 and 5.9 (datasets/),
// AASHTO M 323 and Bailey method definitions, and hand-computed values.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>

#include "mix/error.hpp"
#include "mix/gradation.hpp"
#include "mix/io/csv.hpp"

#include "gradation/long_tables.hpp"

namespace g = mix::gradation;

namespace {

const std::vector<std::string> kStockpiles = {"half_inch_ca", "half_inch_taconite", "rock_fines", "natural_sand"};

}  // namespace

TEST_CASE("sieve names", "[gradation]") {
  CHECK(g::parse_sieve("3/4\"") == 19.0);
  CHECK(g::parse_sieve("1/2\"") == 12.5);
  CHECK(g::parse_sieve("1/2in") == 12.5);
  CHECK(g::parse_sieve("3/8 in") == 9.5);
  CHECK(g::parse_sieve("1-1/2\"") == 37.5);
  CHECK(g::parse_sieve("#4") == 4.75);
  CHECK(g::parse_sieve("#8") == 2.36);
  CHECK(g::parse_sieve("#16") == 1.18);
  CHECK(g::parse_sieve("#30") == 0.6);
  CHECK(g::parse_sieve("#50") == 0.3);
  CHECK(g::parse_sieve("#100") == 0.15);
  CHECK(g::parse_sieve("No. 200") == 0.075);
  CHECK(g::parse_sieve("4.75") == 4.75);
  CHECK(g::parse_sieve("0.600 mm") == 0.6);
  CHECK(g::parse_sieve("75um") == Approx(0.075));
  CHECK(g::sieve_label(0.075) == "#200");
  CHECK(g::sieve_label(12.5) == "1/2\"");
  CHECK(g::sieve_label(5.0) == "5 mm");
  CHECK_THROWS_WITH(g::parse_sieve("#7"), "'#7': no standard sieve has mesh number 7");
  CHECK_THROWS_AS(g::parse_sieve("big"), mix::InputError);
  CHECK_THROWS_AS(g::parse_sieve("5/8\""), mix::InputError);
  CHECK_THROWS_AS(g::parse_sieve("-2"), mix::InputError);
}

TEST_CASE("gradation checks: 0-100 % and no increase on smaller sieves", "[gradation]") {
  auto message = [](std::vector<double> d, std::vector<double> p) {
    try {
      g::make_gradation("G1", d, p);
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message({12.5, 4.75, 0.075}, {100, 60, 5}) == "no error");
  CHECK(message({12.5, 4.75, 2.36}, {100, 40, 45}) ==
        "gradation 'G1': 45 % passing the 2.36 mm (#8) sieve exceeds 40 % passing the larger 4.75 mm (#4) sieve; % "
        "passing cannot increase as the sieve gets smaller");
  CHECK(message({12.5, 4.75}, {100.5, 40}) ==
        "gradation 'G1': 100.5 % passing the 12.5 mm (1/2\") sieve is outside 0-100 %");
  CHECK(message({12.5, 4.75}, {100, -1}) == "gradation 'G1': -1 % passing the 4.75 mm (#4) sieve is outside 0-100 %");
  CHECK(message({4.75, 4.75}, {50, 50}) == "gradation 'G1': the 4.75 mm (#4) sieve is listed twice");
  // Unsorted input is sorted, and the problem index refers to the input order.
  auto gr = g::make_gradation("x", {0.075, 12.5, 4.75}, {5, 100, 60});
  CHECK(gr.size_mm == std::vector<double>{12.5, 4.75, 0.075});
  auto problems = g::check_gradation({0.075, 12.5, 4.75}, {70, 100, 60});
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].index == 0);
  // Issue 20: 0 % passing on every sieve was a gradation; it is no material at all. The
  // problem is at the largest sieve. 0 % on the smaller sieves alone is a gradation.
  CHECK(message({12.5, 4.75, 0.075}, {0, 0, 0}) ==
        "gradation 'G1': 0 % passes every sieve: there is no material to grade (is this % retained, or an empty "
        "record?)");
  auto zero = g::check_gradation({4.75, 12.5, 0.075}, {0, 0, 0});
  REQUIRE(zero.size() == 1);
  CHECK(zero[0].index == 1);
  CHECK(message({12.5, 4.75, 0.075}, {100, 0, 0}) == "no error");
  CHECK(g::nothing_passes({0, 0}).has_value());
  CHECK_FALSE(g::nothing_passes({0, 0.1}).has_value());
}

TEST_CASE("Tables 5.7 x 5.8 reproduce Table 5.9's Rep. SP5 combined gradation within 0.1 %", "[gradation]") {
  auto stock = gradations(dataset("stockpile_gradations.csv"), "stockpile");
  const auto props = dataset("rep_sp5_proportions.csv");
  std::vector<g::Gradation> piles;
  std::vector<double> p;
  for (std::size_t r = 0; r < props.rows(); ++r) {
    piles.push_back(stock.at(props.column("stockpile").text(r)));
    p.push_back(props.column("proportion_pct").value(r));
  }
  CHECK(p == std::vector<double>{11, 12, 39, 38});
  const auto combined = g::combine(piles, p, "rep_sp5");
  const auto published = gradations(dataset("sp5_gradations.csv"), "blend").at("rep_sp5");
  REQUIRE(combined.size_mm == published.size_mm);
  double worst = 0.0;
  for (std::size_t i = 0; i < combined.size_mm.size(); ++i) {
    INFO("sieve " << combined.size_mm[i] << " mm");
    CHECK(std::abs(combined.percent_passing[i] - published.percent_passing[i]) <= 0.1);
    worst = std::max(worst, std::abs(combined.percent_passing[i] - published.percent_passing[i]));
  }
  CHECK(worst > 0.0);  // the table is rounded to 0.1 %
  // Proportions must be non-negative and sum to 100.
  CHECK_THROWS_WITH(g::combine(piles, {11, 12, 39, 37}), "the proportions sum to 99 %, not 100 %");
  CHECK_THROWS_WITH(g::combine(piles, {-1, 24, 39, 38}), "proportion -1 % of stockpile 'half_inch_ca' is negative");
  CHECK_THROWS_WITH(g::combine(piles, {50, 50}), "2 proportions given for 4 stockpiles");
}

TEST_CASE("NMAS, maximum size and NMPS of the SP5 gradations", "[gradation]") {
  // All 10 sieves of Table 5.3 are read (lines starting "#4," are data, not comments).
  REQUIRE(dataset("indiana_sp5_mix_design.csv").rows() == 10);
  const auto indiana = gradations(dataset("indiana_sp5_mix_design.csv"), "").at("all");
  const auto both = gradations(dataset("sp5_gradations.csv"), "blend");
  // Table 4.1 calls the Cat 3 Indiana designs NMAS = 9.5 mm; Table 5.12 gives 9.5 mm for UMDSP5.
  CHECK(g::nominal_maximum_size(indiana) == 9.5);
  CHECK(g::nominal_maximum_size(both.at("indiana_sp5")) == 9.5);
  CHECK(g::nominal_maximum_size(both.at("rep_sp5")) == 9.5);
  CHECK(g::maximum_size(indiana) == 12.5);
  CHECK(g::nominal_maximum_particle_size(indiana) == 9.5);
  // A coarser gradation: first sieve to retain > 10 % is 12.5 mm -> NMAS 19 mm.
  auto coarse = g::make_gradation("c", {25, 19, 12.5, 9.5, 4.75}, {100, 95, 85, 70, 45});
  CHECK(g::nominal_maximum_size(coarse) == 19.0);
  CHECK(g::maximum_size(coarse) == 25.0);
  // Bailey (15 %): 12.5 mm retains 15 %, not more; 9.5 mm retains 30 % -> NMPS 12.5 mm.
  CHECK(g::nominal_maximum_particle_size(coarse) == 12.5);
  CHECK(g::next_larger_sieve(6.3) == 9.5);
  CHECK_THROWS_AS(g::nominal_maximum_size(g::make_gradation("f", {0.3, 0.075}, {100, 95})), mix::InputError);
}

TEST_CASE("0.45-power maximum density line", "[gradation]") {
  // 100 (d / 12.5)^0.45
  CHECK(g::max_density_passing(12.5, 12.5) == 100.0);
  CHECK(g::max_density_passing(19.0, 12.5) == 100.0);
  CHECK(g::max_density_passing(9.5, 12.5) == Approx(88.3825).margin(1e-4));
  CHECK(g::max_density_passing(4.75, 12.5) == Approx(64.6998).margin(1e-4));
  CHECK(g::max_density_passing(2.36, 12.5) == Approx(47.2281).margin(1e-4));
  CHECK(g::max_density_passing(0.075, 12.5) == Approx(10.0039).margin(1e-4));
  // The line is straight on the 0.45-power axis: P is proportional to d^0.45.
  const double a = g::max_density_passing(0.3, 12.5) / std::pow(0.3, 0.45);
  const double b = g::max_density_passing(1.18, 12.5) / std::pow(1.18, 0.45);
  CHECK(a == Approx(b));
}

TEST_CASE("M 323 control points", "[gradation]") {
  const auto cp = g::control_points(9.5);
  REQUIRE(cp.size() == 5);
  CHECK(cp[0].size_mm == 12.5);
  CHECK(*cp[0].min_pct == 100.0);
  CHECK(cp[2].size_mm == 4.75);
  CHECK_FALSE(cp[2].min_pct);
  CHECK(*cp[2].max_pct == 90.0);
  CHECK(*cp[3].min_pct == 32.0);
  CHECK(*cp[3].max_pct == 67.0);
  CHECK(*cp[4].min_pct == 2.0);
  CHECK(*cp[4].max_pct == 10.0);
  for (double nmas : {37.5, 25.0, 19.0, 12.5, 4.75}) CHECK(g::control_points(nmas).size() == 5);
  CHECK_THROWS_AS(g::control_points(10.0), mix::InputError);

  const auto both = gradations(dataset("sp5_gradations.csv"), "blend");
  // Indiana's SP5 passes every 9.5 mm control point.
  CHECK(g::all_pass(g::check_control_points(both.at("indiana_sp5"), 9.5)));
  // Rep. SP5 passes 98.9 % on 12.5 mm (Table 5.9), short of the 100 % control point:
  // the report's "matched well" holds for the other sieves only.
  const auto rep = g::check_control_points(both.at("rep_sp5"), 9.5);
  CHECK_FALSE(rep[0].pass);
  CHECK(*rep[0].passing == 98.9);
  for (std::size_t i = 1; i < rep.size(); ++i) CHECK(rep[i].pass);
  // Limits are judged on % passing to 0.1 %: 89.96 on 9.5 mm rounds to 90.0 and passes,
  // 89.94 rounds to 89.9 and fails.
  CHECK(g::check_control_points(g::make_gradation("a", {12.5, 9.5, 2.36, 0.075}, {100, 89.96, 40, 5}), 9.5)[1].pass);
  CHECK_FALSE(
      g::check_control_points(g::make_gradation("b", {12.5, 9.5, 2.36, 0.075}, {100, 89.94, 40, 5}), 9.5)[1].pass);
}

TEST_CASE("Bailey method sieves and ratios", "[gradation]") {
  // Control sieves of Vavrik et al. (2002) for each NMPS: HS, PCS, SCS, TCS.
  struct Row {
    double nmps, hs, pcs, scs, tcs;
  };
  const Row rows[] = {{37.5, 19, 9.5, 2.36, 0.6},  {25, 12.5, 4.75, 1.18, 0.3}, {19, 9.5, 4.75, 1.18, 0.3},
                      {12.5, 6.3, 2.36, 0.6, 0.15}, {9.5, 4.75, 2.36, 0.6, 0.15}, {4.75, 2.36, 1.18, 0.3, 0.075}};
  const auto indiana = gradations(dataset("indiana_sp5_mix_design.csv"), "").at("all");
  for (const auto& r : rows) {
    INFO("NMPS " << r.nmps);
    auto b = g::bailey_ratios(g::make_gradation("fine", {50, 0.075}, {100, 1}), r.nmps);
    CHECK(b.half_sieve_mm == r.hs);
    CHECK(b.pcs_mm == r.pcs);
    CHECK(b.scs_mm == r.scs);
    CHECK(b.tcs_mm == r.tcs);
  }
  // Indiana SP5 (Table 5.3), NMPS 9.5: CA = (60.1 - 38.1)/(100 - 60.1), FAc = 16.1/38.1, FAf = 5.3/16.1.
  const auto b = g::bailey_ratios(indiana);
  CHECK(b.nmps_mm == 9.5);
  CHECK(b.ca_ratio == Approx(22.0 / 39.9));
  CHECK(b.fac_ratio == Approx(16.1 / 38.1));
  CHECK(b.faf_ratio == Approx(5.3 / 16.1));
}

TEST_CASE("fineness modulus, surface area and film thickness", "[gradation]") {
  const auto indiana = gradations(dataset("indiana_sp5_mix_design.csv"), "").at("all");
  // Retained on 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15 mm: 4.4 + 39.9 + 61.9 + 75.4 + 83.9 + 90.5 + 94.7.
  CHECK(g::fineness_modulus(indiana) == Approx(4.507));
  // (2 x 100 + 2 x 60.1 + 4 x 38.1 + 8 x 24.6 + 14 x 16.1 + 30 x 9.5 + 60 x 5.3 + 160 x 4.0)/100
  // = 21.378 ft^2/lb = 4.37856 m^2/kg.
  CHECK(g::surface_area(indiana) == Approx(4.37856).margin(1e-5));
  // T = 1000 (Pbe/Gb) / (SA Ps): 5 % binder of gravity 1 over 5 m^2/kg x 95 kg.
  CHECK(g::film_thickness_um(5.0, 1.0, 5.0, 95.0) == Approx(1000.0 / 95.0));
  CHECK_THROWS_AS(g::film_thickness_um(5.0, 1.0, 0.0, 95.0), mix::InputError);
  // Interpolation between sieves is log-linear; above a 100 % top sieve it is 100.
  CHECK(*g::passing_at(indiana, 25.0) == 100.0);
  const double mid = std::sqrt(4.75 * 2.36);
  CHECK(*g::passing_at(indiana, mid) == Approx(0.5 * (60.1 + 38.1)));
  CHECK_FALSE(g::passing_at(indiana, 0.05));
  auto rep = gradations(dataset("sp5_gradations.csv"), "blend").at("rep_sp5");
  CHECK_FALSE(g::passing_at(rep, 19.0));  // 98.9 % on the top sieve: 19 mm unknown
  CHECK_THROWS_AS(g::fineness_modulus(rep), mix::InputError);
}

TEST_CASE("Bailey NMPS validated: positive, finite, within the method's control sieves", "[gradation][errors]") {
  // Fuzz: --nmps -1, 0, nan, inf, 1e308 gave Bailey ratios on 0.075 mm or 50 mm sieves.
  const auto fine = g::make_gradation("fine", {50, 0.075}, {100, 1});
  const double nan = std::nan(""), inf = HUGE_VAL;
  for (double bad : {-1.0, 0.0, nan, inf, -inf, 1e308, 200.0, 2.36, 0.1}) {
    INFO("NMPS " << bad);
    CHECK_THROWS_AS(g::check_bailey_nmps(bad), mix::InputError);
    CHECK_THROWS_AS(g::bailey_ratios(fine, bad), mix::InputError);
  }
  CHECK_THROWS_WITH(g::bailey_ratios(fine, 200.0),
                    "gradation 'fine': the Bailey NMPS 200 mm is outside the sizes the method's control sieves cover "
                    "(4.75 to 100 mm)");
  for (double ok : {4.75, 9.5, 37.5, 75.0, 100.0}) CHECK_NOTHROW(g::check_bailey_nmps(ok));
  // A fine gradation whose own NMPS is below 4.75 mm: no ratios on collapsed sieves.
  const auto sand = g::make_gradation("sand", {4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075}, {100, 95, 70, 45, 25, 10, 4});
  CHECK_THROWS_AS(g::bailey_ratios(sand), mix::InputError);
}

TEST_CASE("combine: a sieve every stockpile passes 100 % stays 100 % when the proportions sum to 100 within 0.05",
          "[gradation]") {
  g::Gradation a{"a", {12.5, 4.75}, {100, 40}}, b{"b", {12.5, 4.75}, {100, 80}};
  // 50.03 + 50.01 = 100.04 %: accepted, and the blend is taken over that total.
  const auto blend = g::combine({a, b}, {50.03, 50.01});
  CHECK(blend.percent_passing[0] == 100.0);
  CHECK(blend.percent_passing[1] == Approx((50.03 * 40 + 50.01 * 80) / 100.04).epsilon(1e-15));
  // 1/3 each: the sum is 100 up to rounding, the 100 % sieve exactly 100.
  const double third = 100.0 / 3.0;
  CHECK(g::combine({a, b, a}, {third, third, third}).percent_passing[0] == 100.0);
}

TEST_CASE("same_sieve: one sieve-equality test, relative 1e-6 (absolute 1e-6 mm below 1 mm)", "[gradation]") {
  using mix::gradation::same_sieve;
  CHECK(same_sieve(0.075, 0.075));
  CHECK(same_sieve(mix::gradation::parse_sieve("#200"), 0.075));
  CHECK(same_sieve(0.075, 0.075 + 0.9e-6));
  CHECK_FALSE(same_sieve(0.075, 0.075 + 1.1e-6));
  CHECK(same_sieve(12.5, 12.5 + 12.5e-6 * 0.99));
  CHECK_FALSE(same_sieve(12.5, 12.5 + 12.5e-6 * 1.01));
  CHECK_FALSE(same_sieve(4.75, 2.36));
  CHECK(same_sieve(9.5, 9.5 - 9.5e-6 * 0.5) == same_sieve(9.5 - 9.5e-6 * 0.5, 9.5));
}

TEST_CASE("summarize: the properties of mixtool gradation in one call, options checked by field", "[gradation]") {
  using namespace mix::gradation;
  // Rep. SP5, Table 5.9.
  Gradation g{"rep_sp5", {12.5, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075},
              {98.9, 90.7, 55.7, 42.2, 30.5, 18.6, 8.6, 4.3, 2.5}};
  SummaryOptions o;
  o.pbe_pct = 5.2;
  o.gb = 1.03;
  o.pb_pct = 5.7;
  const auto all = summarize({g}, o);
  REQUIRE(all.size() == 1);
  const auto& s = all[0];
  // 4.75 mm is the first sieve to retain more than 10 % (44.3 %): NMAS one sieve larger.
  REQUIRE(s.nmas_mm);
  CHECK(*s.nmas_mm == 9.5);
  CHECK(*s.maximum_size_mm == 12.5);
  CHECK(s.control_nmas_mm == 9.5);
  CHECK_FALSE(all_pass(s.control));  // 98.9 % on 12.5 mm, where M 323 asks 100
  REQUIRE(s.surface_area_m2_per_kg);
  REQUIRE(s.film_thickness_um);
  // Film thickness = 1000 (Pbe/Gb) / (SA Ps), MS-2.
  CHECK(*s.film_thickness_um == Approx(1000.0 * (5.2 / 1.03) / (*s.surface_area_m2_per_kg * (100.0 - 5.7))));
  // The fineness modulus needs the 75 mm sieve, unknown when the top sieve passes < 100 %.
  CHECK_FALSE(s.fineness_modulus);
  REQUIRE(s.notes.size() == 1);
  CHECK(s.notes[0].rfind("rep_sp5: fineness modulus not computed: ", 0) == 0);

  SummaryOptions bad;
  bad.pbe_pct = 5.0;
  CHECK_THROWS_WITH(summarize({g}, bad),
                    "SummaryOptions::pbe_pct needs SummaryOptions::gb (binder specific gravity) for the film thickness");
  SummaryOptions nmps;
  nmps.nmps_mm = 2.0;
  CHECK_THROWS_WITH(summarize({g}, nmps), Catch::StartsWith("SummaryOptions::nmps_mm: "));
  SummaryOptions nmas;
  nmas.nmas_mm = 7.0;
  CHECK_THROWS_AS(summarize({g}, nmas), mix::InputError);
}
