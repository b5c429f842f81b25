// mixtool tukey end to end.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

#include "cli/cli_run.hpp"

namespace {
std::string three_groups() {
  std::string csv = "mix,S_GPa\n";
  for (double v : {1.0, 1.1, 0.9, 1.05}) csv += "A," + std::to_string(v) + "\n";
  for (double v : {1.05, 1.15, 0.95, 1.1}) csv += "B," + std::to_string(v) + "\n";
  for (double v : {3.0, 3.1, 2.9, 3.05}) csv += "C," + std::to_string(v) + "\n";
  return csv;
}
}  // namespace

TEST_CASE("tukey prints pairs and letters; JSON schema", "[cli][tukey]") {
  auto path = cli_temp_file(three_groups());
  auto r = run_mixtool({"tukey", path, "--format", "json"});
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  const auto& a = j["analyses"][0];
  CHECK(a["response"] == "S_GPa");
  CHECK(a["method"] == "tukey");
  CHECK(a["alpha"] == 0.05);
  REQUIRE(a["pairs"].size() == 3);
  // R 4.2: d <- data.frame(mix = rep(c("A","B","C"), each = 4),
  //          S = c(1, 1.1, 0.9, 1.05, 1.05, 1.15, 0.95, 1.1, 3, 3.1, 2.9, 3.05))
  //        TukeyHSD(aov(S ~ mix, d))$mix
  //   B-A 0.05 -0.11858335498509745 0.21858335498509576 6.9597120967738513e-01
  //   C-A 2.00  1.83141664501490209 2.16858335498509547 9.9727703872787288e-10
  //   C-B 1.95  1.78141664501490293 2.11858335498509609 1.0738262501419626e-09
  const char* pair[3][2] = {{"B", "A"}, {"C", "A"}, {"C", "B"}};
  const double diff[] = {0.05, 2.0, 1.95}, lwr[] = {-0.11858335498509745, 1.83141664501490209, 1.78141664501490293},
               upr[] = {0.21858335498509576, 2.16858335498509547, 2.11858335498509609},
               padj[] = {6.9597120967738513e-01, 9.9727703872787288e-10, 1.0738262501419626e-09};
  for (int i = 0; i < 3; ++i) {
    CHECK(a["pairs"][i]["a"] == pair[i][0]);
    CHECK(a["pairs"][i]["b"] == pair[i][1]);
    CHECK(a["pairs"][i]["diff"].get<double>() == Approx(diff[i]).epsilon(1e-12));
    CHECK(a["pairs"][i]["lwr"].get<double>() == Approx(lwr[i]).epsilon(1e-9));
    CHECK(a["pairs"][i]["upr"].get<double>() == Approx(upr[i]).epsilon(1e-9));
    // R's ptukey is accurate to about 1e-9 absolute in the far tail (mixtool's is relative).
    CHECK(a["pairs"][i]["p_adj"].get<double>() == Approx(padj[i]).epsilon(1e-6).margin(1e-9));
  }
  CHECK(a["pairs"][1]["significant"] == true);  // C vs A
  CHECK(a["letters"]["C"] == "a");
  CHECK(a["letters"]["A"] == a["letters"]["B"]);
  CHECK(a["letters"]["A"] != "a");
  auto gh = run_mixtool({"tukey", path, "--method", "games-howell", "--format", "json"});
  REQUIRE(gh.code == 0);
  CHECK(nlohmann::json::parse(gh.out)["analyses"][0]["method"] == "games-howell");
  auto text = run_mixtool({"tukey", path});
  CHECK_THAT(text.out, Catch::Contains("C-A"));
  CHECK_THAT(text.out, Catch::Contains("Pair  diff       lwr      upr   p adj  Significant"));
  CHECK_THAT(text.out, Catch::Contains("Letter display"));
  for (const char* f : {"csv", "md", "tex"}) {
    auto o = run_mixtool({"tukey", path, "--format", f});
    CHECK(o.code == 0);
    CHECK_FALSE(o.out.empty());
  }
}

TEST_CASE("tukey keeps the digits of values that share their leading digits (issue 20)", "[cli][tukey]") {
  // {1e9+1e-5, 1e9+3e-5} vs {1e9+2e-5, 1e9+4e-5}: the difference printed -1.0014e-05 from
  // uncentred means; the reader's exact centring gives B-A = 1e-05 (R's sign).
  const auto path =
      cli_temp_file("g,y\nA,1000000000.00001\nA,1000000000.00003\nB,1000000000.00002\nB,1000000000.00004\n");
  for (const std::string method : {"tukey", "games-howell"}) {
    INFO(method);
    auto r = run_mixtool({"tukey", path, "--method", method});
    INFO(r.err);
    REQUIRE(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("B-A   1e-05"));
    auto j = run_mixtool({"tukey", path, "--method", method, "--format", "json"});
    REQUIRE(j.code == 0);
    const double diff = nlohmann::json::parse(j.out)["analyses"][0]["pairs"][0]["diff"].get<double>();
    CHECK(std::fabs(diff - 1e-5) <= 1e-17);
  }
}

TEST_CASE("tukey bad input", "[cli][tukey][errors]") {
  auto path = cli_temp_file(three_groups());
  auto r = run_mixtool({"tukey", path, "--method", "duncan"});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("--method must be 'tukey', 'games-howell', 'dunnett'"));
  auto one = run_mixtool({"tukey", cli_temp_file("g,y\nA,1\nB,3\n")});
  CHECK(one.code == 2);
  CHECK_THAT(one.err, Catch::Contains("single observation"));
  auto fmt = run_mixtool({"tukey", path, "--format", "xml"});
  CHECK(fmt.code == 2);
  CHECK_THAT(fmt.err, Catch::Contains("unknown format 'xml'"));
  // Found by the long fuzz run of fuzz_summary_stats (fuzz/corpus/summary_stats/
  // found_range_quantile_tiny_alpha): at alpha = 1e-315 with 1 df the critical value
  // q(1 - alpha; 2, 1) is beyond double precision; it printed null intervals with exit 0.
  // (Games-Howell: the second SD far below the first makes the pair's Welch df about 1.)
  const auto tiny = cli_temp_file("mix,x_mean,x_sd,n\nc,7,1,2\nb,6,0,1\n");
  const auto tiny_gh = cli_temp_file("mix,x_mean,x_sd,n\nc,7,1,2\nb,6,0.001,2\n");
  for (const char* method : {"tukey", "games-howell"}) {
    auto t = run_mixtool({"tukey", std::string(method) == "tukey" ? tiny : tiny_gh, "--alpha", "1e-315", "--method",
                          method, "--format", "json"});
    INFO(method);
    CHECK(t.code != 0);
    CHECK(t.out.find("null") == std::string::npos);
    CHECK_THAT(t.err, Catch::Contains("beyond double precision; use a larger alpha"));
  }
  // A small but representable alpha still gives a finite interval: q(1 - 1e-12; 2, 1) is
  // about 9e11 (the df = 1 upper tail falls as 1/q).
  auto ok = run_mixtool({"tukey", tiny, "--alpha", "1e-12", "--format", "json"});
  REQUIRE(ok.code == 0);
  const auto pair = nlohmann::json::parse(ok.out)["analyses"][0]["pairs"][0];
  CHECK(pair["upr"].get<double>() > 1e11);
  CHECK(pair["lwr"].get<double>() < -1e11);
}

TEST_CASE("tukey --method games-howell --summary converts population SDs as the ANOVA does", "[cli][tukey]") {
  // Raw A = {1,2,3,4}, B = {2,4,6,8}, C = {3,3,4,4}; their population SDs (n denominator) are
  // sqrt(1.25), sqrt(5), 0.5. Summary rows with those and --sd-type population must give the
  // same Games-Howell pairs as the raw data (they were taken as sample SDs, a narrower result).
  const auto raw = cli_temp_file("g,y\nA,1\nA,2\nA,3\nA,4\nB,2\nB,4\nB,6\nB,8\nC,3\nC,3\nC,4\nC,4\n");
  const auto summary = cli_temp_file(
      "g,mean,sd,n\nA,2.5,1.118033988749895,4\nB,5,2.23606797749979,4\nC,3.5,0.5,4\n");
  auto r = run_mixtool({"tukey", raw, "--method", "games-howell", "--format", "json"});
  auto s = run_mixtool({"tukey", summary, "--method", "games-howell", "--summary", "--mean", "mean", "--sd", "sd",
                        "--n", "n", "--sd-type", "population", "--format", "json"});
  INFO(r.err << s.err);
  REQUIRE(r.code == 0);
  REQUIRE(s.code == 0);
  const auto pr = nlohmann::json::parse(r.out)["analyses"][0]["pairs"];
  const auto ps = nlohmann::json::parse(s.out)["analyses"][0]["pairs"];
  REQUIRE(pr.size() == 3);
  REQUIRE(ps.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(ps[i]["diff"].get<double>() == Approx(pr[i]["diff"].get<double>()).epsilon(1e-12));
    CHECK(ps[i]["p_adj"].get<double>() == Approx(pr[i]["p_adj"].get<double>()).epsilon(1e-9));
    CHECK(ps[i]["lwr"].get<double>() == Approx(pr[i]["lwr"].get<double>()).epsilon(1e-9));
  }
}

TEST_CASE("tukey --format csv holds the pairs and the letters, strata as columns", "[cli][tukey][csv]") {
  // R 4.2 (the same data as above): TukeyHSD B-A 0.05, C-A 2, C-B 1.95;
  //   multcompView::multcompLetters(c("B-A" = 0.696, "C-A" = 1e-9, "C-B" = 1e-9)) # A "a" B "a" C "b"
  //   (mixtool's 'a' marks the highest mean: C "a", A and B "b").
  auto path = cli_temp_file(three_groups());
  auto r = run_mixtool({"tukey", path, "--format", "csv"});
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("table,response,method,a,b,diff,lwr,upr,p_adj,significant,group,n,mean,letters\n"));
  CHECK_THAT(r.out, Catch::Contains("\npairs,S_GPa,tukey,B,A,0.04999999999999"));
  CHECK_THAT(r.out, Catch::Contains("\nletters,S_GPa,tukey,,,,,,,,C,4,3.0125,a\n"));
  CHECK_THAT(r.out, Catch::Contains("\nletters,S_GPa,tukey,,,,,,,,B,4,1.0625,b\n"));
  CHECK_THAT(r.out, Catch::Contains("\nletters,S_GPa,tukey,,,,,,,,A,4,1.0125,b\n"));
  auto s = run_mixtool({"tukey", std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv", "--value",
                        "m_value_60s_mean", "--format", "csv"});
  REQUIRE(s.code == 0);
  CHECK_THAT(s.out, Catch::StartsWith("table,response,temperature_C,method,"));
  CHECK_THAT(s.out, Catch::Contains("\npairs,m_value_60s_mean,-24,tukey,"));
}
