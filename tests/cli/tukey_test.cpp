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
  // B-A of exact decimals is the decimal 0.05, printed so (not 0.049999999999999996).
  CHECK_THAT(r.out, Catch::Contains("\npairs,S_GPa,tukey,B,A,0.05,"));
  CHECK_THAT(r.out, Catch::Contains("\npairs,S_GPa,tukey,C,A,2,"));
  CHECK_THAT(r.out, Catch::Contains("\npairs,S_GPa,tukey,C,B,1.95,"));
  CHECK_THAT(r.out, Catch::Contains("\nletters,S_GPa,tukey,,,,,,,,C,4,3.0125,a\n"));
  CHECK_THAT(r.out, Catch::Contains("\nletters,S_GPa,tukey,,,,,,,,B,4,1.0625,b\n"));
  CHECK_THAT(r.out, Catch::Contains("\nletters,S_GPa,tukey,,,,,,,,A,4,1.0125,b\n"));
  auto s = run_mixtool({"tukey", std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv", "--value",
                        "m_value_60s_mean", "--format", "csv"});
  REQUIRE(s.code == 0);
  CHECK_THAT(s.out, Catch::StartsWith("table,response,temperature_C,method,"));
  CHECK_THAT(s.out, Catch::Contains("\npairs,m_value_60s_mean,-24,tukey,"));
}

TEST_CASE("tukey and anova print exact-decimal means and differences in their shortest form (issue 21)",
          "[cli][tukey][anova]") {
  // R 4.2: d <- data.frame(g = factor(rep(c("A", "B", "C"), each = 5), levels = c("A", "B", "C")),
  //   y = c(4.1, 4.2, 4.0, 4.3, 4.2, 5.4, 5.5, 5.3, 5.6, 5.4, 4.2, 4.1, 4.3, 4.15, 4.15))
  //   sprintf("%.17g", tapply(d$y, d$g, mean))  # "4.1600000000000001" "5.4400000000000004" "4.1799999999999997"
  //   TukeyHSD(aov(y ~ g, d))$g[, "diff"]       # B-A 1.28, C-A 0.02, C-B -1.26
  // (the doubles nearest 4.16, 5.44 and 4.18; R's diffs are 1.2800000000000011 and
  // 0.02000000000000135 from lm's coefficients, mixtool's the decimals themselves).
  auto path = cli_temp_file(
      "g,y\nA,4.1\nA,4.2\nA,4.0\nA,4.3\nA,4.2\nB,5.4\nB,5.5\nB,5.3\nB,5.6\nB,5.4\n"
      "C,4.2\nC,4.1\nC,4.3\nC,4.15\nC,4.15\n");
  auto j = run_mixtool({"tukey", path, "--format", "json"});
  REQUIRE(j.code == 0);
  const auto doc = nlohmann::json::parse(j.out);
  const auto& pairs = doc["analyses"][0]["pairs"];
  REQUIRE(pairs.size() == 3);
  CHECK(pairs[0]["diff"].get<double>() == 1.28);
  CHECK(pairs[1]["diff"].get<double>() == 0.02);
  CHECK(pairs[2]["diff"].get<double>() == -1.26);
  CHECK_THAT(j.out, Catch::Contains("\"diff\": 1.28,"));
  CHECK_THAT(j.out, Catch::Contains("\"diff\": 0.02,"));
  CHECK_THAT(j.out, Catch::Contains("\"diff\": -1.26,"));
  auto c = run_mixtool({"tukey", path, "--format", "csv"});
  REQUIRE(c.code == 0);
  CHECK_THAT(c.out, Catch::Contains("\npairs,y,tukey,B,A,1.28,"));
  CHECK_THAT(c.out, Catch::Contains("\npairs,y,tukey,C,A,0.02,"));
  CHECK_THAT(c.out, Catch::Contains("\nletters,y,tukey,,,,,,,,B,5,5.44,a\n"));
  CHECK_THAT(c.out, Catch::Contains("\nletters,y,tukey,,,,,,,,A,5,4.16,b\n"));
  auto a = run_mixtool({"anova", path, "--format", "csv"});
  REQUIRE(a.code == 0);
  CHECK_THAT(a.out, Catch::Contains("\ngroups,y,A,5,4.16,"));
  CHECK_THAT(a.out, Catch::Contains("\ngroups,y,B,5,5.44,"));
  CHECK_THAT(a.out, Catch::Contains("\ngroups,y,C,5,4.18,"));
  auto aj = run_mixtool({"anova", path, "--format", "json"});
  REQUIRE(aj.code == 0);
  CHECK_THAT(aj.out, Catch::Contains("\"mean\": 5.44,"));
  // Other methods take the same differences.
  for (const char* m : {"games-howell", "lsd", "scheffe"}) {
    auto o = run_mixtool({"tukey", path, "--method", m, "--format", "csv"});
    REQUIRE(o.code == 0);
    CHECK_THAT(o.out, Catch::Contains(std::string("\npairs,y,") + m + ",C,A,0.02,"));
  }
}

TEST_CASE("summary input: differences of exact-decimal means and SDs from CVs are the decimals (issue 21)",
          "[cli][tukey][anova]") {
  // datasets/scb.csv at -21 C: fracture toughness means A44 0.71 (CV 2 %), D44 0.76 (CV 2 %),
  // B34 0.67 (CV 6 %): D44 - A44 = 0.05 (0.049999999999999996 before), and the SDs are
  // 2 % of 0.71 = 0.0142, 6 % of 0.67 = 0.0402.
  const std::string scb = std::string(MIX_SOURCE_DIR) + "/datasets/scb.csv";
  auto t = run_mixtool({"tukey", scb, "--by", "temperature_C", "--value", "fracture_toughness_MPa_m05_mean",
                        "--format", "csv"});
  REQUIRE(t.code == 0);
  CHECK_THAT(t.out, Catch::Contains("\npairs,fracture_toughness_MPa_m05_mean,-21,tukey,D44,A44,0.05,"));
  CHECK_THAT(t.out, Catch::Contains("\npairs,fracture_toughness_MPa_m05_mean,-21,tukey,A44,B34,0.04,"));
  auto a = run_mixtool({"anova", scb, "--by", "temperature_C", "--value", "fracture_toughness_MPa_m05_mean",
                        "--format", "csv"});
  REQUIRE(a.code == 0);
  CHECK_THAT(a.out, Catch::Contains("\ngroups,fracture_toughness_MPa_m05_mean,-21,A44,3,0.71,0.0142,"));
  CHECK_THAT(a.out, Catch::Contains("\ngroups,fracture_toughness_MPa_m05_mean,-21,B34,3,0.67,0.0402,"));
}

TEST_CASE("tukey --anova prints mixtool anova's tables first, from the same read", "[cli][tukey][anova]") {
  const std::string data = std::string(MIX_SOURCE_DIR) + "/tests/data/bbr_m_value_raw.csv";
  auto anova = run_mixtool({"anova", data});
  auto tukey = run_mixtool({"tukey", data});
  auto both = run_mixtool({"tukey", data, "--anova"});
  REQUIRE(anova.code == 0);
  REQUIRE(both.code == 0);
  // Every ANOVA table and every comparison table, as the two commands print them.
  auto body = [](const std::string& out) { return out.substr(out.find("\n\n")); };  // after the plan lines
  auto a = body(anova.out), t = body(tukey.out);
  for (std::size_t at = 0; at < a.size();) {
    const std::size_t end = std::min(a.find("\n\n", at + 2), a.size());
    const std::string block = a.substr(at, end - at);
    CHECK_THAT(both.out, Catch::Contains(block));
    at = end;
  }
  for (std::size_t at = 0; at < t.size();) {
    const std::size_t end = std::min(t.find("\n\n", at + 2), t.size());
    CHECK_THAT(both.out, Catch::Contains(t.substr(at, end - at)));
    at = end;
  }
  CHECK(both.out.find("ANOVA: ") < both.out.find("Tukey HSD"));
  // JSON: each analysis carries its ANOVA.
  auto aj = nlohmann::json::parse(run_mixtool({"anova", data, "--format", "json"}).out);
  auto bj = nlohmann::json::parse(run_mixtool({"tukey", data, "--anova", "--format", "json"}).out);
  REQUIRE(aj["analyses"].size() == bj["analyses"].size());
  for (std::size_t i = 0; i < aj["analyses"].size(); ++i) {
    CHECK(bj["analyses"][i]["anova"]["between"] == aj["analyses"][i]["between"]);
    CHECK(bj["analyses"][i]["anova"]["groups"] == aj["analyses"][i]["groups"]);
    CHECK(bj["analyses"][i]["anova"]["brown_forsythe"] == aj["analyses"][i]["brown_forsythe"]);
  }
  auto csv = run_mixtool({"tukey", data, "--anova", "--format", "csv"});
  CHECK(csv.code == 2);
  CHECK_THAT(csv.err, Catch::Contains("--anova is not available with --format csv"));
}
