// Volumetrics checked against the report's Tables 4.1, 5.5, 5.6 and 5.11 (as
// transcribed in datasets/), analytic cases, and the bad inputs.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/io/volumetrics_table.hpp"
#include "mix/volumetrics.hpp"

namespace v = mix::volumetrics;

namespace {

mix::io::Table dataset(const std::string& name) {
  return mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/" + name);
}

double cell(const mix::io::Table& t, const char* column, std::size_t row) { return t.column(column).value(row); }

// Printed value p with `decimals` decimals: the exact value lies within half a unit.
void check_rounds_to(double exact, double printed, int decimals) {
  INFO("computed " << exact << ", printed " << printed);
  CHECK(std::abs(exact - printed) <= 0.5 * std::pow(10.0, -decimals) + 1e-9);
}

// Everything a row gives through mix::io's column mapping: the measured Gmm,
// Gmb, Gb, Pb, Gsb and the printed Gse, Ps, Pba, Pbe, VTM, VMA, VFA.
v::SpecimenInput file_inputs(const mix::io::Table& t, std::size_t row) {
  v::SpecimenInput in = mix::io::specimen_input(t, mix::io::specimen_columns(t), row);
  in.name = t.column("specimen").text(row);
  return in;
}

// The measured inputs only: the printed values are what the results are checked against.
v::SpecimenInput lab_inputs(const mix::io::Table& t, std::size_t row) {
  v::SpecimenInput in = file_inputs(t, row);
  in.gse.reset();
  in.ps_pct = in.pba_pct = in.pbe_pct = in.va_pct = in.vma_pct = in.vfa_pct = std::nullopt;
  return in;
}

}  // namespace

TEST_CASE("Tables 5.5 and 5.6: Gse, Pba, Pbe, VTM, VMA, VFA from Gmm, Gmb, Gb, Pb, Gsb", "[volumetrics]") {
  for (const char* file : {"volumetrics_sp5.csv", "volumetrics_rg3.csv"}) {
    const auto t = dataset(file);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (t.column("source").text(r) != "lab") continue;
      INFO(file << " specimen " << t.column("specimen").text(r));
      const auto res = v::analyse(lab_inputs(t, r));
      CHECK(res.gse.origin == v::Origin::computed);
      check_rounds_to(res.ps_pct.value, cell(t, "ps_pct", r), 1);
      check_rounds_to(res.gse.value, cell(t, "gse", r), 3);
      check_rounds_to(res.pba_pct.value, cell(t, "pba_pct", r), 2);
      check_rounds_to(res.pbe_pct.value, cell(t, "pbe_pct", r), 2);
      check_rounds_to(res.va_pct.value, cell(t, "vtm_pct", r), 2);
      check_rounds_to(res.vma_pct.value, cell(t, "vma_pct", r), 2);
      check_rounds_to(res.vfa_pct.value, cell(t, "vfa_pct", r), 2);
      check_rounds_to(res.percent_gmm.value, 100.0 - cell(t, "vtm_pct", r), 2);
      // With the printed results stated as well, none disagrees beyond the tolerances.
      const auto stated = v::analyse(file_inputs(t, r));
      CHECK(stated.discrepancies.empty());
      CHECK(stated.vfa_pct.origin == v::Origin::computed);
    }
  }
}

TEST_CASE("Tables 5.5 and 5.6 reference columns: VTM from the contractor's and MnDOT's Gmm, Gmb", "[volumetrics]") {
  // Printed with one decimal: SP5 contractor 3.0; RG3 contractor 3.3, MnDOT 3.9.
  check_rounds_to(v::air_voids(2.431, 2.358), 3.0, 1);
  check_rounds_to(v::air_voids(2.470, 2.388), 3.3, 1);
  check_rounds_to(v::air_voids(2.480, 2.384), 3.9, 1);
}

TEST_CASE("ERRATA 4: Table 5.5 MnDOT Gmb 2.637 exceeds its Gmm 2.439", "[volumetrics][errata]") {
  const auto t = dataset("volumetrics_sp5.csv");
  std::size_t row = 0;
  while (t.column("source").text(row) != "mndot") ++row;
  v::SpecimenInput in;
  in.name = "mndot";
  in.gmm = cell(t, "gmm", row);
  in.gmb = cell(t, "gmb", row);
  CHECK(*in.gmm == 2.439);
  CHECK(*in.gmb == 2.637);
  const auto problems = v::check_inputs(in);
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].field == "gmb");
  CHECK_THROWS_AS(v::analyse(in), mix::InputError);
  // The printed VTM 3.0 implies Gmb = Gmm (1 - VTM/100), i.e. 2.3646-2.3670 for VTM
  // 2.95-3.05; the printed 2.637 looks like 2.367 with two digits swapped, and 2.367
  // reproduces the printed 3.0.
  CHECK(2.439 * (1 - 0.0305) == Approx(2.3646).margin(1e-4));
  CHECK(2.439 * (1 - 0.0295) == Approx(2.3670).margin(1e-4));
  check_rounds_to(v::air_voids(2.439, 2.367), cell(t, "vtm_pct", row), 1);
}

TEST_CASE("ERRATA 5: Table 5.11 (Rep. SP5) disagrees with its own inputs", "[volumetrics][errata]") {
  const auto t = dataset("volumetrics_rep_sp5.csv");
  for (std::size_t r = 0; r < 2; ++r) {
    INFO("specimen " << t.column("specimen").text(r));
    const double gmm = cell(t, "gmm", r), gmb = cell(t, "gmb", r), gb = cell(t, "gb", r), pb = cell(t, "pb_pct", r),
                 gsb = cell(t, "gsb", r), gse_printed = cell(t, "gse", r);
    // Ps is printed 94; 100 - 5.7 = 94.3.
    CHECK(cell(t, "ps_pct", r) == 94.0);
    CHECK(v::aggregate_content(pb) == Approx(94.3));
    // Gse from Gmm, Pb, Gb is 2.741, not the printed 2.756.
    const double gse = v::effective_specific_gravity(gmm, pb, gb);
    CHECK(gse == Approx(2.7411).margin(5e-5));
    CHECK(gse_printed - gse > 0.014);
    // Pba follows from the printed Gse: 0.4946 -> printed 0.49.
    const double pba = v::absorbed_binder(gse_printed, gsb, gb);
    check_rounds_to(pba, cell(t, "pba_pct", r), 2);
    // Pbe = Pb - Pba Ps/100 gives 5.24 (with Ps 94 or 94.3), not the printed 5.54.
    CHECK(v::effective_binder(pb, pba, 94.0) == Approx(5.235).margin(0.005));
    CHECK(v::effective_binder(pb, pba, 94.3) == Approx(5.234).margin(0.005));
    CHECK(cell(t, "pbe_pct", r) - v::effective_binder(pb, pba, 94.0) == Approx(0.30).margin(0.01));
    // VTM: 4.513 and 4.952 from Gmm, Gmb, printed 4.52 and 4.94 (off by 0.01).
    const double va = v::air_voids(gmm, gmb);
    CHECK(std::abs(va - cell(t, "vtm_pct", r)) > 0.005);
    CHECK(std::abs(va - cell(t, "vtm_pct", r)) < 0.015);
    // VMA uses Ps = 94 (within 0.011), not 94.3 (0.27 lower).
    CHECK(std::abs(v::vma(gmb, gsb, 94.0) - cell(t, "vma_pct", r)) < 0.011);
    CHECK(cell(t, "vma_pct", r) - v::vma(gmb, gsb, 94.3) > 0.25);
    // VFA follows the printed VMA and VTM within 0.015 (73.99 for 73.98, 72.15 for 72.16).
    CHECK(std::abs(v::vfa(cell(t, "vma_pct", r), cell(t, "vtm_pct", r)) - cell(t, "vfa_pct", r)) < 0.015);
  }
  // analyse() keeps the relations and lists the disagreements instead of matching them.
  v::SpecimenInput in = lab_inputs(t, 0);
  in.gse = cell(t, "gse", 0);
  in.ps_pct = cell(t, "ps_pct", 0);
  in.pbe_pct = cell(t, "pbe_pct", 0);
  in.vma_pct = cell(t, "vma_pct", 0);
  const auto res = v::analyse(in);
  CHECK(res.gse.origin == v::Origin::input);
  CHECK(res.gse.value == 2.756);
  REQUIRE(res.gse_from_gmm);
  CHECK(*res.gse_from_gmm == Approx(2.7411).margin(5e-5));
  CHECK(res.ps_pct.value == Approx(94.3));
  CHECK(res.pbe_pct.value == Approx(5.234).margin(0.001));
  std::vector<std::string> fields;
  for (const auto& d : res.discrepancies) fields.push_back(d.field);
  CHECK(fields == std::vector<std::string>{"ps_pct", "gse", "pbe_pct", "vma_pct"});
}

TEST_CASE("Table 4.1: VFA consistent with VMA and Va for all 11 Indiana designs", "[volumetrics]") {
  const auto t = dataset("indiana_sp5_designs.csv");
  REQUIRE(t.rows() == 11);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    INFO(t.column("design").text(r));
    const double vma = cell(t, "vma_pct", r), va = cell(t, "air_voids_pct", r), vfa = cell(t, "vfa_pct", r);
    // All printed with one decimal: the exact VMA and Va lie within +-0.05, so VFA lies
    // between its values at the corners of that box, and the printed VFA within 0.05 of it.
    const double lo = v::vfa(vma - 0.05, va + 0.05), hi = v::vfa(vma + 0.05, va - 0.05);
    CHECK(vfa + 0.05 >= lo);
    CHECK(vfa - 0.05 <= hi);
    // And VMA follows from Gmm, Va, Pb and Gsb: Gmb = Gmm (1 - Va/100), VMA = 100 - Gmb Ps/Gsb,
    // within the propagated rounding (+-0.05 on Va and Pb, +-0.0005 on Gmm and Gsb: 0.17).
    const double gmb = cell(t, "gmm", r) * (1.0 - va / 100.0);
    const double vma_calc = v::vma(gmb, cell(t, "gsb", r), v::aggregate_content(cell(t, "binder_content_pct", r)));
    CHECK(std::abs(vma_calc - vma) < 0.17);
  }
}

TEST_CASE("relations on analytic cases", "[volumetrics]") {
  // Gmm at another binder content from a constant Gse, and back.
  CHECK(v::max_specific_gravity(2.700, 5.0, 1.03) == Approx(100.0 / (95.0 / 2.7 + 5.0 / 1.03)).epsilon(1e-14));
  CHECK(v::max_specific_gravity(2.700, 5.0, 1.03) == Approx(2.49753).margin(1e-5));
  const double gmm6 = v::max_specific_gravity(2.700, 6.0, 1.03);
  CHECK(v::effective_specific_gravity(gmm6, 6.0, 1.03) == Approx(2.700).epsilon(1e-13));
  CHECK(gmm6 < 2.49753);
  // Combined gravity is the mass-weighted harmonic mean: 50/50 of 2.6 and 2.8.
  CHECK(v::combined_specific_gravity({50, 50}, {2.6, 2.8}) == Approx(2.6962963).margin(1e-7));
  CHECK(v::combined_specific_gravity({11, 12, 39, 38}, {2.7, 2.7, 2.7, 2.7}) == Approx(2.7));
  // No absorption when Gse = Gsb; Pbe = Pb.
  CHECK(v::absorbed_binder(2.65, 2.65, 1.03) == 0.0);
  CHECK(v::vfa(16.0, 4.0) == Approx(75.0));
  CHECK(v::dust_proportion(4.0, 5.0) == Approx(0.8));
}

TEST_CASE("stated values fill gaps: the contractor's column of Table 5.5", "[volumetrics]") {
  v::SpecimenInput in;
  in.name = "contractor";
  in.gmm = 2.431;
  in.gmb = 2.358;
  in.pb_pct = 6.9;
  in.pbe_pct = 6.3;
  in.va_pct = 3.0;
  in.vma_pct = 17.4;
  const auto res = v::analyse(in);
  CHECK(res.va_pct.origin == v::Origin::computed);
  CHECK(res.va_pct.value == Approx(3.0029).margin(1e-4));
  CHECK(res.pbe_pct.origin == v::Origin::given);
  CHECK(res.vma_pct.origin == v::Origin::given);
  CHECK_FALSE(res.gse.known());
  // VFA from the stated VMA and the computed Va.
  CHECK(res.vfa_pct.value == Approx(100 * (17.4 - 3.0029) / 17.4).margin(1e-3));
  CHECK(res.discrepancies.empty());
}

TEST_CASE("MS-2 estimate at the target air voids from one trial", "[volumetrics]") {
  // Trial: Pb 5.0 %, Va 5.2 %, VMA 15.0 %; target 4 %: Pb 5.0 + 0.4 x 1.2 = 5.48,
  // C = 0.2 (Va above target): VMA 15.0 - 0.2 x 1.2 = 14.76, VFA = 100 x 10.76/14.76.
  v::Trial t{5.0, 5.2, 15.0, 1.03, 2.70, 2.65, 4.5, 89.0};
  auto e = v::estimate_at_air_voids(t, 4.0);
  CHECK(e.pb_pct == Approx(5.48));
  CHECK(e.vma_pct == Approx(14.76));
  CHECK(e.vfa_pct == Approx(72.8997).margin(1e-4));
  REQUIRE(e.pbe_pct);
  const double pba = 100 * 1.03 * (2.70 - 2.65) / (2.65 * 2.70);
  CHECK(*e.pbe_pct == Approx(5.48 - pba * (100 - 5.48) / 100));
  CHECK(*e.dust_proportion == Approx(4.5 / *e.pbe_pct));
  CHECK(*e.percent_gmm_nini == Approx(90.2));
  // Below the target C = 0.1 (Superpave 5 target 5 %, trial at 4.73 %).
  v::Trial t5;
  t5.pb_pct = 5.7;
  t5.va_pct = 4.73;
  t5.vma_pct = 17.56;
  auto e5 = v::estimate_at_air_voids(t5, 5.0);
  CHECK(e5.pb_pct == Approx(5.7 - 0.4 * 0.27));
  CHECK(e5.vma_pct == Approx(17.56 + 0.1 * 0.27));
}

TEST_CASE("regressed air voids: binder fills the voids at constant VMA", "[volumetrics]") {
  // RG3 (Table 5.6 Gmm 2.470) designed at 4 % air voids with 5.3 % binder, regressed to 3 %.
  const double gmm = 2.470, gmb = gmm * 0.96, gsb = 2.649;
  const auto r = v::regressed_air_voids(5.3, gmm, gmb, 1.03, 3.0, gsb);
  CHECK(r.va_pct == Approx(3.0).margin(1e-10));
  CHECK(r.vma_pct == Approx(v::vma(gmb, gsb, 94.7)).margin(1e-10));
  // Report Sections 2.5 / 5.2: "increases approximately by 0.4%" ("up to 0.4 percent").
  CHECK(r.added_binder_pct > 0.35);
  CHECK(r.added_binder_pct < 0.45);
  const auto r35 = v::regressed_air_voids(5.3, gmm, gmb, 1.03, 3.5, gsb);
  CHECK(r35.added_binder_pct == Approx(r.added_binder_pct / 2).margin(0.01));
  CHECK_THROWS_AS(v::regressed_air_voids(5.3, gmm, gmb, 1.03, 4.5), mix::InputError);
}

TEST_CASE("M 323 criteria", "[volumetrics]") {
  CHECK(v::vma_minimum(9.5) == 15.0);
  CHECK(v::vma_minimum(12.5) == 14.0);
  CHECK(v::vma_minimum(19) == 13.0);
  CHECK_THROWS_AS(v::vma_minimum(10.0), mix::InputError);
  CHECK(v::vfa_range(0.1, 12.5) == std::pair{70.0, 80.0});
  CHECK(v::vfa_range(1.0, 12.5) == std::pair{65.0, 78.0});
  CHECK(v::vfa_range(10.0, 12.5) == std::pair{65.0, 75.0});
  CHECK(v::vfa_range(10.0, 9.5) == std::pair{73.0, 76.0});
  CHECK(v::dust_proportion_range(9.5) == std::pair{0.6, 1.2});
  // Indiana Cat 3 N50 (Table 4.1 / 5.3): VMA 15.8 passes the 15.0 minimum; VFA 68.9 is
  // below the 73-76 % of a 9.5 mm design for 3-10 million ESALs (it is designed at 5 % air voids).
  v::SpecimenInput in;
  in.name = "Cat3_9.5mm_N50";
  in.vma_pct = 15.8;
  in.va_pct = 4.9;
  const auto res = v::analyse(in);
  const auto checks = v::check_criteria(res, 9.5, 5.0);
  REQUIRE(checks.size() == 2);
  CHECK(checks[0].name == "vma_pct");
  CHECK(checks[0].pass);
  CHECK(checks[1].name == "vfa_pct");
  CHECK(checks[1].value == Approx(100 * (15.8 - 4.9) / 15.8));
  CHECK_FALSE(checks[1].pass);
  // Rep. SP5 with the Table 5.9 P0.075 of 2.5 % and Pbe 5.23 %: DP 0.48, below 0.6.
  v::SpecimenInput rep;
  rep.name = "Rep SP5-1";
  rep.gmm = 2.504;
  rep.gmb = 2.391;
  rep.gb = 1.03;
  rep.pb_pct = 5.7;
  rep.gsb = 2.72;
  rep.gse = 2.756;
  rep.p0075_pct = 2.5;
  const auto rr = v::analyse(rep);
  REQUIRE(rr.dust_proportion.known());
  CHECK(rr.dust_proportion.value == Approx(2.5 / 5.234).margin(1e-3));
  const auto rc = v::check_criteria(rr, 9.5, std::nullopt);
  REQUIRE(rc.size() == 2);
  CHECK(rc[0].pass);  // VMA 17.11 >= 15
  CHECK_FALSE(rc[1].pass);
}

TEST_CASE("inputs that cannot be physical name the specimen and the field", "[volumetrics]") {
  auto message = [](v::SpecimenInput in) {
    in.name = "S-7";
    try {
      v::analyse(in);
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  v::SpecimenInput ok;
  ok.gmm = 2.5;
  ok.gmb = 2.4;
  ok.gb = 1.03;
  ok.pb_pct = 5.0;
  ok.gsb = 2.65;
  CHECK(message(ok) == "no error");
  auto bad = ok;
  bad.gmb = 2.6;
  CHECK(message(bad) ==
        "specimen 'S-7': field 'gmb': Gmb 2.6 exceeds Gmm 2.5: a compacted specimen cannot be denser than its "
        "voidless mixture");
  bad = ok;
  bad.pb_pct = 101;
  CHECK(message(bad) == "specimen 'S-7': field 'pb_pct': pb_pct 101 is outside 0-100 % (binder content of the mix)");
  bad = ok;
  bad.pb_pct = -1;
  CHECK(message(bad).find("field 'pb_pct'") != std::string::npos);
  bad = ok;
  bad.gsb = 4.5;
  CHECK(message(bad) ==
        "specimen 'S-7': field 'gsb': gsb 4.5 is outside 1-4; it cannot be a specific gravity of an aggregate");
  bad = ok;
  bad.gmm = 0.9;
  bad.gmb = 0.8;
  CHECK(message(bad).find("field 'gmm'") != std::string::npos);
  // Gse below Gsb: given, and computed from Gmm, Pb, Gb (Gse 2.7030 < 2.75).
  bad = ok;
  bad.gse = 2.60;
  CHECK(message(bad).find("field 'gse': Gse 2.6000 is below Gsb 2.65") != std::string::npos);
  bad = ok;
  bad.gsb = 2.75;
  CHECK(message(bad).find("field 'gmm': Gse 2.7030 (from Gmm, Pb, Gb) is below Gsb 2.75") != std::string::npos);
  // VMA = Va + Vbe: a stated VMA at or below the air voids (given, or from Gmm and Gmb) is impossible.
  bad = ok;
  bad.vma_pct = 3.0;  // Va = 4.00 % from Gmm 2.5 and Gmb 2.4
  CHECK(message(bad).find("field 'vma_pct': vma_pct 3 is not above the air voids 4.00 %") != std::string::npos);
  bad = ok;
  bad.gmb.reset();
  bad.va_pct = 5.0;
  bad.vma_pct = 5.0;
  CHECK(message(bad).find("field 'vma_pct': vma_pct 5 is not above the air voids 5.00 %") != std::string::npos);
  // Within the tolerance (0.005) is accepted: a small negative absorption.
  auto near = ok;
  near.gse = 2.647;
  CHECK(message(near) == "no error");
}

TEST_CASE("gravity_problem: the specific-gravity range check_inputs applies (shared with compaction)",
          "[volumetrics][input]") {
  CHECK_FALSE(v::gravity_problem(2.431, "gmm", "a mixture"));
  CHECK_FALSE(v::gravity_problem(v::gravity_min, "gmm", "a mixture"));
  CHECK_FALSE(v::gravity_problem(v::gravity_max, "gmm", "a mixture"));
  CHECK(v::gravity_problem(10, "gmm", "a mixture").value_or("") ==
        "gmm 10 is outside 1-4; it cannot be a specific gravity of a mixture");
  for (double bad : {0.0, 0.99, 4.01, 1e308, 1e-300, std::nan(""), HUGE_VAL}) CHECK(v::gravity_problem(bad, "g", "x"));
  CHECK_FALSE(v::gravity_problem(1.03, "gb", "an asphalt binder", v::binder_gravity_min, v::binder_gravity_max));
  CHECK(v::gravity_problem(2.0, "gb", "an asphalt binder", v::binder_gravity_min, v::binder_gravity_max));
  // check_inputs reports the same message with the field.
  v::SpecimenInput in;
  in.gmm = 10;
  const auto problems = v::check_inputs(in);
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].field == "gmm");
  CHECK(problems[0].message == *v::gravity_problem(10, "gmm", "a mixture"));
}
