// mixtool volumetrics end to end: the report's Tables 4.1, 5.5, 5.6, 5.11 from the
// dataset files, and bad inputs (exit code 2, message naming file, line, field).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <tuple>

#include "cli/cli_run.hpp"

using nlohmann::json;

namespace {

const json* specimen(const json& j, const std::string& name) {
  for (const auto& s : j["specimens"])
    if (s["name"] == name) return &s;
  return nullptr;
}

void check_rounds_to(double exact, double printed, int decimals) {
  INFO("computed " << exact << ", printed " << printed);
  CHECK(std::abs(exact - printed) <= 0.5 * std::pow(10.0, -decimals) + 1e-9);
}

}  // namespace

TEST_CASE("volumetrics: Table 5.6 (RG3) from the dataset file", "[cli][volumetrics]") {
  auto r = run_mixtool({"volumetrics", "datasets/volumetrics_rg3.csv", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  CHECK(j["command"] == "volumetrics");
  REQUIRE(j["specimens"].size() == 5);
  const json* s = specimen(j, "RG3-1");
  REQUIRE(s);
  CHECK((*s)["line"] == 2);
  const auto& v = (*s)["values"];
  check_rounds_to(v["vtm_pct"], 4.45, 2);
  check_rounds_to(v["vma_pct"], 15.99, 2);
  check_rounds_to(v["vfa_pct"], 72.14, 2);
  check_rounds_to(v["pbe_pct"], 5.03, 2);
  CHECK((*s)["origins"]["gse"] == "input");
  CHECK((*s)["origins"]["vma_pct"] == "computed");
  CHECK((*s)["gse_from_gmm"].get<double>() == Approx(2.698).margin(5e-4));
  // Contractor and MnDOT columns: VTM from their Gmm/Gmb (printed 3.3 and 3.9), VMA as stated.
  check_rounds_to((*specimen(j, "contractor"))["values"]["vtm_pct"], 3.3, 1);
  check_rounds_to((*specimen(j, "mndot"))["values"]["vtm_pct"], 3.9, 1);
  CHECK((*specimen(j, "mndot"))["origins"]["vma_pct"] == "given");
  CHECK((*specimen(j, "mndot"))["values"]["vma_pct"] == 15.0);

  // The text layout of Table 5.5/5.6: one column per specimen.
  auto t = run_mixtool({"volumetrics", "datasets/volumetrics_rg3.csv"});
  REQUIRE(t.code == 0);
  CHECK(t.out.find("Specimen ID") != std::string::npos);
  CHECK(t.out.find("RG3-1") != std::string::npos);
  CHECK(t.out.find("VMA, %               15.99  15.45") != std::string::npos);
  CHECK(t.out.find("15.20*") != std::string::npos);  // contractor VMA as stated
}

TEST_CASE("volumetrics: ERRATA 4, the MnDOT column of Table 5.5 is impossible", "[cli][volumetrics][errata]") {
  auto r = run_mixtool({"volumetrics", "datasets/volumetrics_sp5.csv"});
  CHECK(r.code == 2);
  CHECK(r.err ==
        "mixtool: error: datasets/volumetrics_sp5.csv:6:4 (column 'gmb'): specimen 'mndot': Gmb 2.637 exceeds Gmm "
        "2.439: a compacted specimen cannot be denser than its voidless mixture\n");
  auto s = run_mixtool({"volumetrics", "datasets/volumetrics_sp5.csv", "--skip-invalid", "--format", "json"});
  REQUIRE(s.code == 0);
  const auto j = json::parse(s.out);
  CHECK(j["specimens"].size() == 4);
  REQUIRE(j["skipped"].size() == 1);
  CHECK(j["skipped"][0]["name"] == "mndot");
  CHECK(j["skipped"][0]["field"] == "gmb");
  CHECK(s.err.find("skipped: datasets/volumetrics_sp5.csv:6:4") != std::string::npos);
  // SP5-1, Table 5.5: VTM 3.00, VMA 17.16, VFA 82.50, Pbe 6.18.
  const auto& v = (*specimen(j, "SP5-1"))["values"];
  check_rounds_to(v["vtm_pct"], 3.00, 2);
  check_rounds_to(v["vma_pct"], 17.16, 2);
  check_rounds_to(v["vfa_pct"], 82.50, 2);
  check_rounds_to(v["pbe_pct"], 6.18, 2);
  // The printed Pba 0.77 follows from the unrounded Gse (2.7035); the rounded Gse
  // 2.704 of the table, used as given, gives 0.776.
  CHECK(v["pba_pct"].get<double>() == Approx(0.776).margin(1e-3));
  auto g = run_mixtool({"volumetrics", "datasets/volumetrics_sp5.csv", "--skip-invalid", "--gse-source", "gmm",
                        "--format", "json"});
  REQUIRE(g.code == 0);
  const auto jg = json::parse(g.out);
  check_rounds_to((*specimen(jg, "SP5-1"))["values"]["pba_pct"], 0.77, 2);
  CHECK((*specimen(jg, "SP5-1"))["origins"]["gse"] == "computed");
}

TEST_CASE("volumetrics: ERRATA 5, Table 5.11 disagrees with its inputs and the output says so",
          "[cli][volumetrics][errata]") {
  auto r = run_mixtool({"volumetrics", "datasets/volumetrics_rep_sp5.csv", "--format", "json", "--p200", "2.5",
                        "--nmas", "9.5", "--target-va", "5"});
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  const json* s = specimen(j, "Rep SP5-1");
  REQUIRE(s);
  std::map<std::string, std::pair<double, double>> d;
  for (const auto& x : (*s)["discrepancies"]) d[x["field"]] = {x["given"], x["computed"]};
  REQUIRE(d.count("pbe_pct"));
  CHECK(d["pbe_pct"].first == 5.54);
  CHECK(d["pbe_pct"].second == Approx(5.234).margin(1e-3));
  CHECK(d["gse"].second == Approx(2.7411).margin(1e-4));
  CHECK(d["ps_pct"].second == Approx(94.3));
  CHECK(d["vma_pct"].first == 17.38);
  // Dust proportion 2.5/5.234 = 0.48 fails 0.6-1.2.
  bool dp_checked = false;
  for (const auto& c : (*s)["criteria"])
    if (c["name"] == "dust_proportion") {
      CHECK(c["value"].get<double>() == Approx(0.4777).margin(1e-3));
      CHECK(c["pass"] == false);
      dp_checked = true;
    }
  CHECK(dp_checked);
  // MS-2 estimate at 5 % from the trial at 4.513 %: Pb = 5.7 + 0.4 (4.513 - 5).
  CHECK((*s)["estimate"]["pb_pct"].get<double>() == Approx(5.7 + 0.4 * (4.51278 - 5.0)).margin(1e-4));
  // Gmm at that binder content with Gse 2.756 held constant: 100 / (Ps/Gse + Pb/Gb).
  const double pb = (*s)["estimate"]["pb_pct"];
  CHECK((*s)["estimate"]["gmm"].get<double>() == Approx(100.0 / ((100 - pb) / 2.756 + pb / 1.03)).epsilon(1e-12));
  // Less binder than the trial's 5.7 %: a higher Gmm than at 5.7 % with the same Gse.
  CHECK((*s)["estimate"]["gmm"].get<double>() > 100.0 / (94.3 / 2.756 + 5.7 / 1.03));
  auto t = run_mixtool({"volumetrics", "datasets/volumetrics_rep_sp5.csv"});
  REQUIRE(t.code == 0);
  CHECK(t.out.find("Rep SP5-1: pbe_pct stated 5.54 but 5.234 from Pb - Pba Ps/100") != std::string::npos);
}

TEST_CASE("volumetrics: Table 4.1 VFA from the stated VMA and Va, with M 323 criteria", "[cli][volumetrics]") {
  auto r = run_mixtool({"volumetrics", "datasets/indiana_sp5_designs.csv", "--traffic", "5", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  REQUIRE(j["specimens"].size() == 11);
  const json* s = specimen(j, "Cat3_9.5mm_N50");
  REQUIRE(s);
  CHECK((*s)["origins"]["vfa_pct"] == "computed");
  CHECK((*s)["values"]["vfa_pct"].get<double>() == Approx(100 * (15.8 - 4.9) / 15.8));
  CHECK((*s)["discrepancies"].empty());
  // nmas_mm comes from the file: VMA 15.8 >= 15 passes, VFA 69.0 outside 73-76 fails.
  REQUIRE((*s)["criteria"].size() == 2);
  CHECK((*s)["criteria"][0]["pass"] == true);
  CHECK((*s)["criteria"][1]["min"] == 73.0);
  CHECK((*s)["criteria"][1]["pass"] == false);
  const json* c19 = specimen(j, "Cat4_19mm_N100");
  REQUIRE(c19);
  CHECK((*c19)["criteria"][0]["min"] == 13.0);  // 19 mm NMAS
}

TEST_CASE("volumetrics: bad inputs give exit code 2 naming file, line and field", "[cli][volumetrics]") {
  auto err = [](const std::string& csv, const std::vector<std::string>& extra = {}) {
    return cli_input_error("volumetrics", csv, extra);
  };
  const std::string head = "specimen,gmm,gmb,gb,pb_pct,gsb\n";
  CHECK(err(head + "A,2.5,2.4,1.03,101,2.65\n") ==
        ":2:5 (column 'pb_pct'): specimen 'A': pb_pct 101 is outside 0-100 % (binder content of the mix)\n");
  CHECK(err(head + "A,2.5,2.4,1.03,5,4.5\n") ==
        ":2:6 (column 'gsb'): specimen 'A': gsb 4.5 is outside 1-4; it cannot be a specific gravity of an aggregate\n");
  CHECK(err(head + "A,2.5,2.6,1.03,5,2.65\n") ==
        ":2:3 (column 'gmb'): specimen 'A': Gmb 2.6 exceeds Gmm 2.5: a compacted specimen cannot be denser than "
        "its voidless mixture\n");
  CHECK(err(head + "A,2.5,2.4,1.03,5,2.75\n").find(":2:2 (column 'gmm'): specimen 'A': Gse 2.7030 (from Gmm, Pb, "
                                                  "Gb) is below Gsb 2.75") == 0);
  CHECK(err("specimen,gmm,gmb,gse,gsb\nA,2.5,2.4,2.6,2.65\n").find(":2:4 (column 'gse'): specimen 'A': Gse 2.6000 is "
                                                                   "below Gsb 2.65") == 0);
  CHECK(err(head + "A,2.5,2.4,1.03,5,2.65\nB,2.5,x,1.03,5,2.65\nC,2.5,2.4,1.03,5,2.65\n") ==
        ":3:3 (column 'gmb'): 'x' is not a number\n");
  CHECK(err("specimen,gb\nA,1.03\n").find(": no volumetric column") == 0);
  CHECK(err("specimen,gmm\nA,2.5\n") ==
        ":2: specimen 'A': nothing can be computed from the values given (e.g. give Gmm and Gmb for the air voids, "
        "or Gmb, Gsb and Pb for VMA)\n");
  // Option defaults that cannot be physical name the option, whether or not a row uses them.
  for (auto [option, value, message] :
       {std::tuple{"--gb", "2.0", "--gb 2 is outside 0.95-1.15; it cannot be a specific gravity of an asphalt binder"},
        {"--gsb", "-1", "--gsb -1 is outside 1-4; it cannot be a specific gravity of an aggregate"},
        {"--traffic", "-1", "--traffic -1: design traffic must be a number of million ESALs >= 0"},
        {"--p200", "nan", "--p200 nan is outside 0-100 % (aggregate passing 0.075 mm)"}}) {
    const auto r = run_mixtool({"volumetrics", "datasets/volumetrics_rep_sp5.csv", option, value});
    CHECK(r.code == 2);
    CHECK(r.err == std::string("mixtool: error: ") + message + "\n");
  }
  // A stated VMA must hold the air voids (VMA = Va + Vbe); 1e-308 gave VFA = -inf with exit 0.
  CHECK(err(head.substr(0, head.size() - 1) + ",vma_pct\nA,2.5,2.4,1.03,5,2.65,1e-308\n") ==
        ":2:7 (column 'vma_pct'): specimen 'A': vma_pct 1e-308 is not above the air voids 4.00 %: the voids in the "
        "mineral aggregate hold the air voids and the effective binder\n");
  auto bad_layout = run_mixtool({"volumetrics", "datasets/volumetrics_rg3.csv", "--layout", "diagonal"});
  CHECK(bad_layout.code == 2);
  CHECK(bad_layout.err == "mixtool: error: --layout must be 'columns' or 'rows', not 'diagonal'\n");
}
