// The command line of issue 21's statistics: anova --factors, tukey --method
// dunnett|lsd|bonferroni|holm|scheffe, pearson --method/--conf-level/--adjust, and a
// singleton group beside replicated ones. Reference values are R's (the R code is in
// tests/stats/factorial_test.cpp, multiple_comparisons_test.cpp, correlation_test.cpp and
// group_sizes_test.cpp).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>

#include "cli/cli_run.hpp"
#include "mix/io/figure.hpp"

namespace {
const std::string raw = "tests/data/bbr_m_value_raw.csv";

const nlohmann::json& term(const nlohmann::json& a, const std::string& name) {
  for (const auto& t : a["terms"])
    if (t["term"] == name) return t;
  FAIL("no term " << name);
  return a;
}
}  // namespace

TEST_CASE("anova --factors: Type I/II/III as R, every format", "[cli][anova][factorial]") {
  for (const char* type : {"1", "2", "3"}) {
    auto r = run_mixtool({"anova", raw, "--factors", "mix,temperature_C", "--ss-type", type, "--format", "json"});
    REQUIRE(r.code == 0);
    const auto j = nlohmann::json::parse(r.out);
    const auto& a = j["analyses"][0];
    CHECK(a["response"] == "m_value_60s");
    CHECK(a["balanced"] == true);
    CHECK(a["residual"]["df"] == 24);
    CHECK(a["residual"]["ss"].get<double>() == Approx(0.00992466666666667).epsilon(1e-12));
    CHECK(term(a, "mix")["ss"].get<double>() == Approx(0.02406541666666664).epsilon(1e-12));
    CHECK(term(a, "mix:temperature_C")["p"].get<double>() == Approx(8.93058135258313e-02).epsilon(1e-9));
    CHECK(term(a, "temperature_C")["df"] == 2);
    CHECK(a["shapiro_wilk"]["w"].get<double>() == Approx(0.976746243137955).epsilon(1e-12));
    if (std::string(type) == "3") CHECK(a["terms"][0]["term"] == "(Intercept)");
  }
  auto text = run_mixtool({"anova", raw, "--factors", "mix,temperature_C"});
  REQUIRE(text.code == 0);
  CHECK_THAT(text.out, Catch::Contains("Type II"));
  CHECK_THAT(text.out, Catch::Contains("mix:temperature_C"));
  CHECK_THAT(text.out, Catch::Contains("Shapiro-Wilk test of the residuals: W = 0.9767, p = 0.635"));
  auto csv = run_mixtool({"anova", raw, "--factors", "mix,temperature_C", "--format", "csv"});
  REQUIRE(csv.code == 0);
  CHECK_THAT(csv.out, Catch::StartsWith("response,term,df,ss,ms,f,p_value\n"));
  CHECK_THAT(csv.out, Catch::Contains("m_value_60s,Residuals,24,"));
  for (const char* f : {"md", "tex"}) {
    auto o = run_mixtool({"anova", raw, "--factors", "mix,temperature_C", "--format", f});
    CHECK(o.code == 0);
    CHECK_THAT(o.out, Catch::Contains("temperature"));
  }
}

TEST_CASE("anova --factors --simple-effects and residual figures", "[cli][anova][factorial]") {
  auto r = run_mixtool({"anova", raw, "--factors", "mix,temperature_C", "--simple-effects", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& se = j["analyses"][0]["simple_effects"];
  REQUIRE(se.size() == 3 + 4);  // mix within 3 temperatures, temperature within 4 mixes
  CHECK(se[0]["of"] == "mix");
  CHECK(se[0]["at"]["temperature_C"] == "0");
  // R: B34 - MnSP5 at 0 C, diff -0.073666666666666658, p 0.000937829659131695 (full-model MSE);
  // mixtool's pair is TukeyHSD's MnSP5-B34 (later minus earlier): +0.0736...
  bool found = false;
  for (const auto& p : se[0]["pairs"])
    if (p["a"] == "MnSP5" && p["b"] == "B34") {
      found = true;
      CHECK(p["diff"].get<double>() == Approx(0.073666666666666658).epsilon(1e-12));
      CHECK(p["p_adj"].get<double>() == Approx(0.000937829659131695).epsilon(1e-6));
    }
  CHECK(found);
  CHECK(se[0]["letters"]["MnSP5"] == "a");
  if (mix::io::gnuplot_available()) {
    const auto dir = std::filesystem::temp_directory_path() / "mixtool_statistics_fig";
    std::filesystem::create_directories(dir);
    const std::string stem = (dir / "bbr").string();
    auto f = run_mixtool({"anova", raw, "--factors", "mix,temperature_C", "--residual-figures", stem});
    REQUIRE(f.code == 0);
    CHECK(std::filesystem::exists(stem + "_m_value_60s_residuals_fitted.svg"));
    CHECK(std::filesystem::exists(stem + "_m_value_60s_residuals_qq.svg"));
    std::filesystem::remove_all(dir);
  }
}

TEST_CASE("anova --factors: bad input", "[cli][anova][factorial][errors]") {
  auto one = run_mixtool({"anova", raw, "--factors", "mix"});
  CHECK(one.code == 2);
  CHECK_THAT(one.err, Catch::Contains("--factors needs at least 2 columns"));
  auto bad = run_mixtool({"anova", raw, "--factors", "mix,temperature_C", "--ss-type", "4"});
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--ss-type must be 1, 2 or 3"));
  auto missing = run_mixtool({"anova", raw, "--factors", "mix,temp"});
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Catch::Contains("temp"));
  auto nores = run_mixtool({"anova", cli_temp_file("a,b,y\nx,p,1\nx,q,2\ny,p,3\ny,q,5\n"), "--factors", "a,b"});
  CHECK(nores.code == 2);
  CHECK_THAT(nores.err, Catch::Contains("no residual degrees of freedom"));
  auto add = run_mixtool({"anova", cli_temp_file("a,b,y\nx,p,1\nx,q,2\ny,p,3\ny,q,5\n"), "--factors", "a,b", "--additive"});
  CHECK(add.code == 0);
}

TEST_CASE("tukey --method dunnett, lsd, bonferroni, holm, scheffe", "[cli][tukey]") {
  // The 0 C rows of the raw file (R values in tests/stats/multiple_comparisons_test.cpp).
  auto d = run_mixtool({"tukey", raw, "--group", "mix", "--by", "temperature_C", "--method", "dunnett", "--control",
                        "B34", "--format", "json"});
  REQUIRE(d.code == 0);
  const auto j = nlohmann::json::parse(d.out);
  const auto& a = j["analyses"][0];
  CHECK(a["strata"]["temperature_C"] == "0");
  CHECK(a["control"] == "B34");
  REQUIRE(a["pairs"].size() == 3);
  CHECK(a["pairs"][2]["a"] == "MnSP5");
  CHECK(a["pairs"][2]["b"] == "B34");
  CHECK(a["pairs"][2]["p_adj"].get<double>() == Approx(0.00903078840847582).margin(1e-6));
  CHECK(a["pairs"][0]["t"].get<double>() == Approx(-0.682556923925401).epsilon(1e-12));
  auto g = run_mixtool({"tukey", raw, "--group", "mix", "--by", "temperature_C", "--method", "dunnett", "--control",
                        "B34", "--alternative", "greater", "--format", "json"});
  REQUIRE(g.code == 0);
  const auto jg = nlohmann::json::parse(g.out)["analyses"][0];
  CHECK(jg["pairs"][1]["p_adj"].get<double>() == Approx(0.07525516424541367).margin(1e-6));
  CHECK(jg["pairs"][1]["upr"].is_null());
  for (const char* m : {"lsd", "bonferroni", "holm", "scheffe"}) {
    auto r = run_mixtool({"tukey", raw, "--group", "mix", "--by", "temperature_C", "--method", m});
    CHECK(r.code == 0);
    CHECK_THAT(r.out, Catch::Contains("Letters"));
    auto c = run_mixtool({"tukey", raw, "--group", "mix", "--by", "temperature_C", "--method", m, "--format", "csv"});
    CHECK(c.code == 0);
    CHECK_THAT(c.out, Catch::Contains(std::string(",") + m + ","));
  }
  auto nc = run_mixtool({"tukey", raw, "--group", "mix", "--by", "temperature_C", "--method", "dunnett"});
  CHECK(nc.code == 2);
  CHECK_THAT(nc.err, Catch::Contains("--method dunnett needs --control"));
  auto wrong = run_mixtool({"tukey", raw, "--group", "mix", "--by", "temperature_C", "--method", "dunnett", "--control", "X"});
  CHECK(wrong.code == 2);
  CHECK_THAT(wrong.err, Catch::Contains("--control: no group 'X'"));
}

TEST_CASE("pearson --method spearman|kendall, --conf-level, --adjust holm", "[cli][pearson]") {
  auto s = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--method", "spearman",
                        "--format", "json"});
  REQUIRE(s.code == 0);
  auto j = nlohmann::json::parse(s.out);
  CHECK(j["method"] == "spearman");
  CHECK(j["p"][1][0].get<double>() == Approx(0.0588899911816579).epsilon(1e-12));  // R's exact p, not 0.0499
  CHECK(j["p_exact"][1][0] == true);
  auto k = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--method", "kendall",
                        "--format", "json"});
  REQUIRE(k.code == 0);
  j = nlohmann::json::parse(k.out);
  CHECK(j["r"][1][0].get<double>() == Approx(-0.5555555555555557).epsilon(1e-14));
  CHECK(j["p"][1][0].get<double>() == Approx(0.0446152998236332).epsilon(1e-12));
  auto p = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--conf-level", "0.9",
                        "--format", "json"});
  REQUIRE(p.code == 0);
  j = nlohmann::json::parse(p.out);
  CHECK(j["lower"][1][0].get<double>() == Approx(-0.964681797566866).epsilon(1e-12));
  CHECK(j["upper"][1][0].get<double>() == Approx(-0.582558058998096).epsilon(1e-12));
  CHECK(j["lower"][0][0].is_null());
  auto h = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,gmb,vma_pct,air_voids_pct", "--adjust",
                        "holm", "--format", "json"});
  REQUIRE(h.code == 0);
  j = nlohmann::json::parse(h.out);
  CHECK(j["p_adjusted"][1][0].get<double>() == Approx(0.02460854535160240).epsilon(1e-10));
  CHECK(j["p_adjusted"][3][2].get<double>() == Approx(1.0));
  auto txt = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "gmm,vma_pct", "--adjust", "holm"});
  CHECK_THAT(txt.out, Catch::Contains("Holm-adjusted p-values"));
  CHECK_THAT(txt.out, Catch::Contains("95% confidence intervals of r (Fisher z)"));
  auto bad = run_mixtool({"pearson", "datasets/mixtures.csv", "--method", "kendal"});
  CHECK(bad.code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--method must be 'pearson', 'spearman' or 'kendall'"));
  auto ba = run_mixtool({"pearson", "datasets/mixtures.csv", "--adjust", "fdr"});
  CHECK(ba.code == 2);
  CHECK_THAT(ba.err, Catch::Contains("--adjust must be"));
}

TEST_CASE("a singleton group beside replicated groups, as R's aov and TukeyHSD", "[cli][anova][tukey]") {
  const auto path = cli_temp_file("g,y\nA,1\nA,2\nA,4\nB,3\nC,5\nC,7\n");
  auto a = run_mixtool({"anova", path, "--format", "json"});
  REQUIRE(a.code == 0);
  const auto j = nlohmann::json::parse(a.out)["analyses"][0];
  CHECK(j["between"]["f"].get<double>() == Approx(3.75).epsilon(1e-13));
  CHECK(j["between"]["p"].get<double>() == Approx(0.152720709664242).epsilon(1e-10));
  auto t = run_mixtool({"tukey", path, "--format", "json"});
  REQUIRE(t.code == 0);
  const auto jt = nlohmann::json::parse(t.out)["analyses"][0];
  CHECK(jt["pairs"][0]["p_adj"].get<double>() == Approx(0.922690905005068).margin(1e-5));
}

TEST_CASE("factorial --simple-effects: differences of cell means are the decimal differences, JSON and CSV (issue 21)",
          "[cli][anova][factorial][exact]") {
  // Cell means 4.16 (A, T1), 5.44 (B, T1), 4.18 (A, T2), 4.18 (B, T2): T2 - T1 within A is
  // 0.02 exactly (in doubles 0.019999999999999997; R's difference of the means,
  // 0.019999999999999574). R 4.2, for the p-value and the residual MS:
  //   d <- read.csv("se.csv"); fit <- aov(y ~ mix * temp, d)
  //   deviance(fit) / df.residual(fit)                       # 0.01 on 16 df
  //   m <- tapply(d$y, list(d$mix, d$temp), mean); se <- sqrt(0.01 * (1/5 + 1/5))
  //   2 * pt(-abs(m["A","T2"] - m["A","T1"]) / se, 16)     # 0.755917661471896 (Tukey, 2 means)
  const auto path = cli_temp_file(
      "mix,temp,y\nA,T1,4.1\nA,T1,4.2\nA,T1,4.0\nA,T1,4.3\nA,T1,4.2\nB,T1,5.4\nB,T1,5.5\nB,T1,5.3\nB,T1,5.6\n"
      "B,T1,5.4\nA,T2,4.2\nA,T2,4.1\nA,T2,4.3\nA,T2,4.1\nA,T2,4.2\nB,T2,4.2\nB,T2,4.1\nB,T2,4.2\nB,T2,4.3\nB,T2,4.1\n");
  auto r = run_mixtool({"anova", path, "--factors", "mix,temp", "--simple-effects", "--format", "json"});
  REQUIRE(r.code == 0);
  const auto se = nlohmann::json::parse(r.out)["analyses"][0]["simple_effects"];
  REQUIRE(se.size() == 4);
  CHECK(se[0]["of"] == "mix");
  CHECK(se[0]["pairs"][0]["diff"].dump() == "1.28");  // B - A at T1
  CHECK(se[2]["at"]["mix"] == "A");
  CHECK(se[2]["pairs"][0]["diff"].dump() == "0.02");  // T2 - T1 within A
  CHECK(se[2]["pairs"][0]["p_adj"].get<double>() == Approx(0.755917661471896).epsilon(1e-12));
  CHECK(se[3]["pairs"][0]["diff"].dump() == "-1.26");
  CHECK_THAT(r.out, Catch::Contains("\"diff\": 0.02,"));
  // CSV: the pairs as a second table, the level compared at in its factor's column.
  auto c = run_mixtool({"anova", path, "--factors", "mix,temp", "--simple-effects", "--format", "csv"});
  REQUIRE(c.code == 0);
  CHECK_THAT(c.out, Catch::Contains("\n\nresponse,of,mix,temp,a,b,diff,lwr,upr,p_adj,significant\n"));
  CHECK_THAT(c.out, Catch::Contains("\ny,mix,,T1,B,A,1.28,"));
  CHECK_THAT(c.out, Catch::Contains("\ny,temp,A,,T2,T1,0.02,"));
  CHECK_THAT(c.out, Catch::Contains("\ny,temp,B,,T2,T1,-1.26,"));
}
