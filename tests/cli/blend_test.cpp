// mixtool blend end to end: Tables 5.7 x 5.8 against Table 5.9, the optimiser against
// the published Rep. SP5 blend, bounds, the control-point band, and bad inputs.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "cli/cli_run.hpp"
#include "mix/io/csv.hpp"

using nlohmann::json;

TEST_CASE("blend: Tables 5.7 x 5.8 reproduce Table 5.9 within 0.1 %", "[cli][blend]") {
  auto r = run_mixtool(
      {"blend", "datasets/stockpile_gradations.csv", "--proportions", "11,12,39,38", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  REQUIRE(j["blends"].size() == 1);
  const auto& b = j["blends"][0];
  CHECK(b["name"] == "given");
  const auto t = mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/sp5_gradations.csv");
  std::vector<double> published;
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (t.column("blend").text(i) == "rep_sp5") published.push_back(t.column("percent_passing").value(i));
  REQUIRE(b["combined_pct"].size() == published.size());
  for (std::size_t i = 0; i < published.size(); ++i)
    CHECK(std::abs(b["combined_pct"][i].get<double>() - published[i]) <= 0.1);
}

TEST_CASE("blend: optimised towards Indiana's SP5 is at least as close as the published 11/12/39/38",
          "[cli][blend]") {
  auto r = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--target", "datasets/indiana_sp5_mix_design.csv",
                        "--proportions", "11,12,39,38", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto j = json::parse(r.out);
  REQUIRE(j["blends"].size() == 2);
  const auto& opt = j["blends"][0];
  const auto& given = j["blends"][1];
  CHECK(opt["name"] == "optimised");
  CHECK(given["name"] == "given");
  CHECK(given["weighted_sse"].get<double>() == Approx(106.2145).margin(1e-3));
  CHECK(opt["weighted_sse"].get<double>() <= given["weighted_sse"].get<double>());
  CHECK(opt["weighted_sse"].get<double>() <= 37.658);  // best 1 %-grid blend (tests/gradation/blend_test.cpp)
  double sum = 0;
  for (const auto& p : opt["proportions_pct"]) {
    CHECK(p.get<double>() >= 0.0);
    sum += p.get<double>();
  }
  CHECK(sum == Approx(100.0));
  // Deviations are combined minus target, sieve by sieve: 12.5 mm,
  // 0.11 x 96.54 + 0.12 x 99.92 + 0.39 x 99.23 + 0.38 x 98.85 - 100.
  CHECK(given["deviation_pct"][0].get<double>() == Approx(98.8725 - 100.0).margin(1e-9));

  // The text output shows both blends side by side.
  auto t = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--target", "datasets/indiana_sp5_mix_design.csv",
                        "--proportions", "11,12,39,38"});
  REQUIRE(t.code == 0);
  CHECK(t.out.find("optimised, %  given, %") != std::string::npos);
  CHECK(t.out.find("natural_sand") != std::string::npos);
  CHECK(t.out.find("106.214") != std::string::npos);
  CHECK(t.out.find("left out: 6.3 mm") != std::string::npos);

  // The same target picked from the two-gradation file of Table 5.9.
  auto s = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--target", "datasets/sp5_gradations.csv",
                        "--target-group", "indiana_sp5", "--format", "json"});
  REQUIRE(s.code == 0);
  CHECK(json::parse(s.out)["blends"][0]["weighted_sse"].get<double>() ==
        Approx(opt["weighted_sse"].get<double>()).epsilon(1e-9));
}

TEST_CASE("blend: bounds, weights, the control-point band and combined Gsb", "[cli][blend]") {
  auto r = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--target", "datasets/indiana_sp5_mix_design.csv",
                        "--bounds", "natural_sand:20:50,rock_fines::60", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto p = json::parse(r.out)["blends"][0]["proportions_pct"];
  CHECK(p[3].get<double>() >= 20.0 - 1e-9);
  CHECK(p[2].get<double>() <= 60.0 + 1e-9);

  auto band = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--band", "--nmas", "9.5", "--format", "json"});
  REQUIRE(band.code == 0);
  const auto jb = json::parse(band.out);
  CHECK(jb["target"]["kind"] == "band");
  // No stockpile passes 100 % on 12.5 mm, so that control point cannot be met.
  CHECK(jb["blends"][0]["control_points"][0]["pass"] == false);
  CHECK(jb["blends"][0]["weighted_sse"].get<double>() < 1.0);
  // The 12.5 mm band has many blends inside it (a singular Hessian): the active-set QP
  // jittered at rounding level for 600 steps and failed; it must end inside the band.
  auto b125 = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--band", "--nmas", "12.5", "--format", "json"});
  INFO(b125.err);
  REQUIRE(b125.code == 0);
  const auto j125 = json::parse(b125.out)["blends"][0];
  CHECK(j125["weighted_sse"].get<double>() < 1e-9);
  double total = 0;
  for (const auto& p : j125["proportions_pct"]) total += p.get<double>();
  CHECK(total == Approx(100.0).margin(1e-9));
  for (const auto& c : j125["control_points"]) {
    if (c["passing_pct"].is_null()) continue;  // 19 mm: not listed by every stockpile
    INFO(c["size_mm"].get<double>());
    CHECK(c["pass"] == true);
  }

  // Gsb per stockpile: combined Gsb = 100 / sum(P_i / G_i) = 100/(50/2.6 + 50/2.8).
  const auto piles = cli_temp_file(
      "stockpile,sieve_mm,percent_passing,gsb\nA,12.5,100,2.6\nA,4.75,30,2.6\nA,0.075,2,2.6\n"
      "B,12.5,100,2.8\nB,4.75,90,2.8\nB,0.075,10,2.8\n");
  auto g = run_mixtool({"blend", piles, "--proportions", "50,50", "--format", "json"});
  REQUIRE(g.code == 0);
  const auto jg = json::parse(g.out)["blends"][0];
  CHECK(jg["combined_gsb"].get<double>() == Approx(2.6962963).margin(1e-7));
  CHECK(jg["combined_pct"][1].get<double>() == Approx(60.0));
  // Control sieves the stockpiles do not list are named, not failed (NMAS 9.5: 9.5, 2.36 mm).
  auto gt = run_mixtool({"blend", piles, "--proportions", "50,50"});
  REQUIRE(gt.code == 0);
  CHECK(gt.out.find("pass; not listed: 9.5 2.36 mm") != std::string::npos);
  // Weights from the target file: with a share b of B, minimise
  // (30 + 60 b - 40)^2 + 1000 (2 + 8 b - 8)^2  ->  b = 97200 / 135200.
  const auto target = cli_temp_file("sieve_mm,percent_passing,weight\n12.5,100,1\n4.75,40,1\n0.075,8,1000\n");
  auto w = run_mixtool({"blend", piles, "--target", target, "--format", "json"});
  REQUIRE(w.code == 0);
  const double share = 97200.0 / 135200.0;
  const auto jw = json::parse(w.out)["blends"][0];
  CHECK(jw["proportions_pct"][1].get<double>() == Approx(100 * share).margin(1e-7));
  CHECK(jw["combined_pct"][2].get<double>() == Approx(2 + 8 * share).margin(1e-9));
  // The same weight given with --weights overrides the file's.
  auto w2 = run_mixtool({"blend", piles, "--target", target, "--weights", "#200:1", "--format", "json"});
  REQUIRE(w2.code == 0);
  // Equal weights: (60 b - 10) 60 + (8 b - 6) 8 = 0  ->  b = 648 / 3664.
  CHECK(json::parse(w2.out)["blends"][0]["proportions_pct"][1].get<double>() ==
        Approx(100 * 648.0 / 3664.0).margin(1e-7));
}

TEST_CASE("blend: bad inputs give exit code 2 and say what is wrong", "[cli][blend]") {
  auto err = [](std::vector<std::string> args) {
    args.insert(args.begin(), "blend");
    auto r = run_mixtool(args);
    CHECK(r.code == 2);
    return r.err;
  };
  const std::string piles = "datasets/stockpile_gradations.csv";
  CHECK(err({piles, "--proportions", "11,12,39,37"}) ==
        "mixtool: error: --proportions: the proportions sum to 99 %, not 100 %\n");
  CHECK(err({piles, "--proportions", "50,50"}) ==
        "mixtool: error: --proportions: 2 values for 4 stockpiles (half_inch_ca, half_inch_taconite, rock_fines, "
        "natural_sand)\n");
  CHECK(err({piles, "--proportions", "11,12,x,38"}) == "mixtool: error: --proportions: 'x' is not a number\n");
  CHECK(err({piles}) ==
        "mixtool: error: blend: give --proportions to check a blend, or --target FILE / --band to optimise one\n");
  CHECK(err({piles, "--band"}) ==
        "mixtool: error: blend: --band needs --nmas (the control points depend on the NMAS)\n");
  CHECK(err({piles, "--target", "datasets/sp5_gradations.csv"}) ==
        "mixtool: error: datasets/sp5_gradations.csv: 2 gradations (rep_sp5, indiana_sp5); choose one with "
        "--target-group\n");
  CHECK(err({piles, "--target", "datasets/indiana_sp5_mix_design.csv", "--bounds", "sand:0:10"}) ==
        "mixtool: error: --bounds: no stockpile 'sand' (stockpiles: half_inch_ca, half_inch_taconite, rock_fines, "
        "natural_sand)\n");
  CHECK(err({piles, "--target", "datasets/indiana_sp5_mix_design.csv", "--bounds",
             "half_inch_ca:0:10,half_inch_taconite:0:10,rock_fines:0:10,natural_sand:0:10"}) ==
        "mixtool: error: the bounds allow sums from 0 to 40, so the proportions cannot sum to 100\n");
  const auto bad = cli_temp_file("stockpile,sieve_mm,percent_passing\nA,12.5,100\nA,4.75,101\n");
  CHECK(err({bad, "--proportions", "100"}) ==
        "mixtool: error: " + bad +
            ":3:3 (column 'percent_passing'): gradation 'A': 101 % passing the 4.75 mm (#4) sieve is outside 0-100 %\n");
}

TEST_CASE("blend: a control sieve missing from the data is undetermined, not a failure", "[cli][blend]") {
  // Two stockpiles without the 19 mm sieve, 50/50: 12.5 mm 98 %, 9.5 mm 80 %, 2.36 mm 35 %,
  // 0.075 mm 5 % all inside the 12.5 mm NMAS control points; 19 mm (100-100) is not listed.
  std::string csv = "stockpile,sieve_mm,percent_passing\n";
  for (const auto& [name, p] : std::vector<std::pair<std::string, std::vector<double>>>{
           {"coarse", {96, 60, 10, 2}}, {"fine", {100, 100, 60, 8}}}) {
    const double sieves[] = {12.5, 9.5, 2.36, 0.075};
    for (int k = 0; k < 4; ++k) csv += name + "," + std::to_string(sieves[k]) + "," + std::to_string(p[k]) + "\n";
  }
  const std::string f = cli_temp_file(csv);
  auto r = run_mixtool({"blend", f, "--proportions", "50,50", "--nmas", "12.5", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto b = json::parse(r.out)["blends"][0];
  REQUIRE(b["control_points"].size() == 5);
  CHECK(b["control_points"][0]["size_mm"] == 19);
  CHECK(b["control_points"][0]["pass"].is_null());
  CHECK(b["control_points"][1]["pass"] == true);
  CHECK(b["control_points_pass"].is_null());
  r = run_mixtool({"blend", f, "--proportions", "50,50", "--nmas", "12.5"});
  CHECK_THAT(r.out, Catch::Contains("pass; not listed: 19 mm"));
  // 90/10 puts 2.36 mm at 15 %, below 28: a listed sieve fails, so the verdict is false.
  r = run_mixtool({"blend", f, "--proportions", "90,10", "--nmas", "12.5", "--format", "json"});
  REQUIRE(r.code == 0);
  CHECK(json::parse(r.out)["blends"][0]["control_points_pass"] == false);
  std::filesystem::remove(f);
}

TEST_CASE("blend: combined % passing from the exact decimals, rounded once, JSON and CSV (issue 21)",
          "[cli][blend][exact]") {
  // 25/15/35/25 of datasets/stockpile_gradations.csv, by hand in decimals (Python 3,
  // fractions.Fraction over the file's cells): 3/8 in (9.5 mm)
  // (25 x 68.08 + 15 x 80.52 + 35 x 94.60 + 25 x 96.48) / 100 = 86.328, #200 2.309
  // (in doubles 86.32799999999999 and 2.3089999999999997).
  auto r = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--proportions", "25,15,35,25", "--format",
                        "json"});
  REQUIRE(r.code == 0);
  const auto pct = json::parse(r.out)["blends"][0]["combined_pct"];
  REQUIRE(pct.size() == 9);
  CHECK(pct[1].dump() == "86.328");
  CHECK(pct[8].dump() == "2.309");
  CHECK(pct[7].dump() == "3.8685");
  CHECK_THAT(r.out, Catch::Contains("\"passing_pct\": 86.328,"));
  auto c = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--proportions", "25,15,35,25", "--format",
                        "csv"});
  REQUIRE(c.code == 0);
  CHECK_THAT(c.out, Catch::Contains("\n\"3/8\"\"\",9.5,86.328\n"));
  CHECK_THAT(c.out, Catch::Contains("\n#200,0.075,2.309\n"));
}
