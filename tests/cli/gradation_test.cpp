// mixtool gradation end to end: Tables 5.3 / 5.9, the 0.45-power chart files, and
// bad inputs (exit code 2 naming file, line and field).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "cli/cli_run.hpp"

using nlohmann::json;

TEST_CASE("gradation: --figure-format is checked even without --figure", "[cli][gradation]") {
  const auto r = run_mixtool({"gradation", "datasets/sp5_gradations.csv", "--figure-format", "bogus"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: --figure-format: 'bogus' is not svg, png or pdf\n");
  CHECK(r.out.empty());
}

TEST_CASE("gradation: Table 5.9, NMAS, control points and Bailey ratios", "[cli][gradation]") {
  auto r = run_mixtool({"gradation", "datasets/sp5_gradations.csv", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  REQUIRE(j["gradations"].size() == 2);
  const auto& rep = j["gradations"][0];
  const auto& ind = j["gradations"][1];
  CHECK(rep["name"] == "rep_sp5");
  CHECK(ind["name"] == "indiana_sp5");
  CHECK(rep["nmas_mm"] == 9.5);
  CHECK(ind["nmas_mm"] == 9.5);
  CHECK(ind["maximum_size_mm"] == 12.5);
  // Rep. SP5 passes 98.9 % on 12.5 mm, short of the 100 % control point of a 9.5 mm mix.
  CHECK(rep["control_points_pass"] == false);
  CHECK(rep["control_points"][0]["passing_pct"] == 98.9);
  CHECK(ind["control_points_pass"] == true);
  CHECK(ind["bailey"]["ca_ratio"].get<double>() == Approx(22.0 / 39.9));
  CHECK(ind["bailey"]["fac_ratio"].get<double>() == Approx(16.1 / 38.1));
  CHECK(ind["bailey"]["pcs_mm"] == 2.36);
  CHECK(ind["fineness_modulus"].get<double>() == Approx(4.507));
  // 0.45-power line with D = 12.5 mm: 100 (4.75/12.5)^0.45 = 64.70 on #4.
  CHECK(j["max_density_size_mm"] == 12.5);
  CHECK(ind["max_density_line_pct"][2].get<double>() == Approx(64.6998).margin(1e-4));
  // Rep. SP5's top sieve passes 98.9 %, so 75 mm (needed by the FM) is unknown.
  CHECK(rep["fineness_modulus"].is_null());
  CHECK_FALSE(rep["notes"].empty());

  auto t = run_mixtool({"gradation", "datasets/indiana_sp5_mix_design.csv", "--pbe", "5.2", "--pb", "6.0", "--gb",
                        "1.03"});
  REQUIRE(t.code == 0);
  // All 10 sieves of Table 5.3, including 6.3 mm (1/4"): 71.7 % passing, MDL 73.5 %.
  const auto quarter = t.out.find("1/4\"");
  REQUIRE(quarter != std::string::npos);
  const auto line = t.out.substr(quarter, t.out.find('\n', quarter) - quarter);
  CHECK(line.find(" 6.3 ") != std::string::npos);
  CHECK(line.find(" 71.7 ") != std::string::npos);
  CHECK(line.find(" 73.5") != std::string::npos);
  CHECK(t.out.find("#200      0.075") != std::string::npos);
  CHECK(t.out.find("NMAS (Superpave), mm          9.5") != std::string::npos);
  // Film thickness 1000 (5.2/1.03) / (4.37856 x 94) = 12.27 um.
  CHECK(t.out.find("Film thickness, um            12.3") != std::string::npos);
}

TEST_CASE("gradation: --nmps chooses the Bailey control sieves", "[cli][gradation]") {
  // NMPS 12.5 mm: half sieve 6.3 mm, PCS 2.36 mm; Table 5.3: CA = (71.7 - 38.1) / (100 - 71.7).
  auto r = run_mixtool({"gradation", "datasets/indiana_sp5_mix_design.csv", "--nmps", "12.5", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto b = json::parse(r.out)["gradations"][0]["bailey"];
  CHECK(b["half_sieve_mm"] == 6.3);
  CHECK(b["pcs_mm"] == 2.36);
  CHECK(b["ca_ratio"].get<double>() == Approx(33.6 / 28.3));
}

TEST_CASE("gradation: the 0.45-power chart with its gnuplot script and data", "[cli][gradation]") {
  const std::string dir = "/tmp/mixtool_gradation_fig_" + std::to_string(getpid());
  auto r = run_mixtool({"gradation", "datasets/sp5_gradations.csv", "--figure", dir + "/sp5.svg"});
  REQUIRE(r.code == 0);
  CHECK(std::filesystem::exists(dir + "/sp5.gp"));
  CHECK(std::filesystem::exists(dir + "/sp5.dat"));
  REQUIRE(std::filesystem::exists(dir + "/sp5.svg"));
  CHECK(cli_slurp(dir + "/sp5.svg").find("<svg") != std::string::npos);
  const auto gp = cli_slurp(dir + "/sp5.gp");
  // The x axis is size^0.45 with the sieve sizes as tic labels: 4.75^0.45 = 2.0161.
  CHECK(gp.find("'4.75' 2.0161") != std::string::npos);
  CHECK(gp.find("Maximum density line (D = 12.5 mm)") != std::string::npos);
  CHECK(gp.find("M 323 control points (9.5 mm NMAS)") != std::string::npos);
  CHECK(gp.find("title 'rep\\_sp5'") != std::string::npos);  // shown as written
  const auto dat = cli_slurp(dir + "/sp5.dat");
  CHECK(dat.find("3.11608650737534") != std::string::npos);  // 12.5^0.45
  std::filesystem::remove_all(dir);
}

TEST_CASE("gradation: bad inputs give exit code 2 naming file, line and field", "[cli][gradation]") {
  auto err = [](const std::string& csv, const std::vector<std::string>& extra = {}) {
    return cli_input_error("gradation", csv, extra);
  };
  CHECK(err("blend,sieve_mm,percent_passing\nA,12.5,100\nA,4.75,40\nA,2.36,45\n") ==
        ":4:3 (column 'percent_passing'): gradation 'A': 45 % passing the 2.36 mm (#8) sieve exceeds 40 % passing "
        "the larger 4.75 mm (#4) sieve; % passing cannot increase as the sieve gets smaller\n");
  CHECK(err("blend,sieve_mm,percent_passing\nA,12.5,100.5\nA,4.75,40\n") ==
        ":2:3 (column 'percent_passing'): gradation 'A': 100.5 % passing the 12.5 mm (1/2\") sieve is outside 0-100 %\n");
  CHECK(err("blend,sieve,percent_passing\nA,1/2in,100\nA,big,40\n") ==
        ":3:2 (column 'sieve'): 'big' is not a sieve (give the opening in mm, e.g. 4.75, or a US designation such as "
        "3/4\", 1/2in, #4, No. 200)\n");
  CHECK(err("a,b\n1,2\n").find(": no sieve column") == 0);
  // Issue 20: 0 % passing on every sieve was accepted; named at the largest sieve.
  CHECK(err("blend,sieve_mm,percent_passing\nA,4.75,0\nA,12.5,0\nA,0.075,0\n") ==
        ":3:3 (column 'percent_passing'): gradation 'A': 0 % passes every sieve: there is no material to grade (is "
        "this % retained, or an empty record?)\n");
  auto r = run_mixtool({"gradation", "datasets/sp5_gradations.csv", "--nmas", "10"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: NMAS 10 mm has no control points (AASHTO M 323: 37.5, 25, 19, 12.5, 9.5, 4.75 mm)\n");
  // Sieve names first on the line, quoted or not, are data.
  const auto ok = cli_temp_file("sieve,percent_passing\n1/2in,100\n#4,60\n\"#8\",40\n#200,5\n");
  auto okr = run_mixtool({"gradation", ok, "--format", "json"});
  REQUIRE(okr.code == 0);
  CHECK(json::parse(okr.out)["gradations"][0]["sieves_mm"].size() == 4);
}

TEST_CASE("gradation: --nmps must be a plausible sieve size (exit 2)", "[cli][gradation]") {
  for (const char* bad : {"-1", "0", "nan", "inf", "1e308", "200", "1"}) {
    auto r = run_mixtool({"gradation", "datasets/sp5_gradations.csv", std::string("--nmps=") + bad});
    INFO(bad << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::StartsWith("mixtool: error: --nmps: the Bailey NMPS"));
  }
  CHECK(run_mixtool({"gradation", "datasets/sp5_gradations.csv", "--nmps", "9.5"}).code == 0);
}

TEST_CASE("gradation: --group must not be the sieve or % passing column (exit 2)", "[cli][gradation]") {
  // Grouping by percent_passing printed twenty one-sieve "gradations" with exit 0.
  for (const char* col : {"percent_passing", "sieve_mm", "sieve"}) {
    auto r = run_mixtool({"gradation", "datasets/sp5_gradations.csv", "--group", col});
    INFO(col << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK_THAT(r.err, Catch::StartsWith("mixtool: error: datasets/sp5_gradations.csv: --group '" + std::string(col) +
                                        "' is the "));
  }
  // A numeric column that does name the gradations is fine.
  const auto numbered = cli_temp_file("mix_no,sieve_mm,percent_passing\n1,12.5,100\n1,4.75,60\n1,2.36,40\n"
                                      "2,12.5,100\n2,4.75,50\n2,2.36,30\n");
  auto r = run_mixtool({"gradation", numbered, "--group", "mix_no", "--format", "json"});
  REQUIRE(r.code == 0);
  CHECK(json::parse(r.out)["gradations"].size() == 2);
}
