// mixtool anova end to end: the report's Tables 5.22-5.27 from Table 5.15's
// summaries, and every bad input named in the issue.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <boost/math/distributions/fisher_f.hpp>

#include <cmath>
#include <map>

#include "cli/cli_run.hpp"
#include "mix/io/csv.hpp"
#include "mix/stats/anova.hpp"

namespace {

struct Published {
  double ss_between, ss_within, df_between, df_within, f, p;
};

std::map<std::string, Published> published(const std::string& property) {
  auto t = mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/anova_published.csv");
  std::map<std::string, Published> out;
  const auto& prop = t.column("property");
  const auto& temp = t.column("temperature_C");
  const auto& src = t.column("source");
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (prop.text(r) != property || t.column("test").text(r) != "bbr_creep") continue;
    auto& p = out[temp.text(r)];
    if (src.text(r) == "Between Groups") {
      p.ss_between = t.column("ss").value(r);
      p.df_between = t.column("df").value(r);
      p.f = t.column("f").value(r);
      p.p = t.column("p_value").value(r);
    } else if (src.text(r) == "Within Groups") {
      p.ss_within = t.column("ss").value(r);
      p.df_within = t.column("df").value(r);
    }
  }
  return out;
}

// Table 5.15's groups at one temperature, as printed (mean, CV %, n).
std::vector<mix::stats::GroupSummary> printed_groups(const std::string& mean_col, const std::string& cv_col,
                                                     double temperature, std::vector<double>& cvs) {
  auto t = mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv");
  std::vector<mix::stats::GroupSummary> g;
  cvs.clear();
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (t.column("temperature_C").value(r) != temperature) continue;
    mix::stats::GroupSummary s;
    s.name = t.column("mix").text(r);
    s.n = static_cast<std::size_t>(t.column("n").value(r));
    s.mean = t.column(mean_col).value(r);
    cvs.push_back(t.column(cv_col).value(r));
    g.push_back(s);
  }
  return g;
}

double f_of(std::vector<mix::stats::GroupSummary> g, const std::vector<double>& cv) {
  for (std::size_t i = 0; i < g.size(); ++i) g[i].sd = cv[i] / 100 * g[i].mean;
  return mix::stats::one_way_anova_summary(g, mix::stats::SdType::population).f;
}

// Worst-case (first-order) change of F when every printed mean moves by half its
// last digit and every printed CV by 0.5 %: sum over inputs of |dF/dx| * h.
double f_rounding_bound(const std::vector<mix::stats::GroupSummary>& g, const std::vector<double>& cv,
                        double mean_half_unit) {
  double bound = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    auto up = g, down = g;
    up[i].mean += mean_half_unit;
    down[i].mean -= mean_half_unit;
    bound += std::fabs(f_of(up, cv) - f_of(down, cv)) / 2;
    auto cu = cv, cd = cv;
    cu[i] += 0.5;
    cd[i] -= 0.5;
    bound += std::fabs(f_of(g, cu) - f_of(g, cd)) / 2;
  }
  return bound;
}

void check_property(const std::string& mean_col, const std::string& cv_col, const std::string& property,
                    double ss_scale, double mean_half_unit) {
  auto res = run_mixtool({"anova", "datasets/bbr_creep.csv", "--summary", "--mean", mean_col, "--cv", cv_col, "--n",
                          "n", "--sd-type", "population", "--format", "json"});
  REQUIRE(res.code == 0);
  auto j = nlohmann::json::parse(res.out);
  auto pub = published(property);
  REQUIRE(j["analyses"].size() == 3);
  for (const auto& a : j["analyses"]) {
    const std::string temp = a["strata"]["temperature_C"];
    INFO(property << " at " << temp << " C");
    REQUIRE(pub.count(temp));
    const auto& p = pub[temp];
    // Degrees of freedom exactly.
    CHECK(a["between"]["df"].get<double>() == p.df_between);
    CHECK(a["within"]["df"].get<double>() == p.df_within);
    // F within the rounding of the printed means and CVs (bound derived above),
    // plus half a unit of F's own printed digits (3-4 significant).
    std::vector<double> cv;
    auto groups = printed_groups(mean_col, cv_col, std::stod(temp), cv);
    const double f = a["between"]["f"];
    const double bound = f_rounding_bound(groups, cv, mean_half_unit) + 0.005 * p.f;
    INFO("F = " << f << ", published " << p.f << ", tolerance " << bound);
    CHECK(std::fabs(f - p.f) <= bound);
    // p-value within the image of that F interval.
    boost::math::fisher_f_distribution<double> fd(p.df_between, p.df_within);
    const double p_hi = boost::math::cdf(boost::math::complement(fd, std::max(1e-9, p.f - bound)));
    const double p_lo = boost::math::cdf(boost::math::complement(fd, p.f + bound));
    const double pv = a["between"]["p"];
    INFO("p = " << pv << " in [" << p_lo << ", " << p_hi << "]");
    CHECK(pv >= p_lo);
    CHECK(pv <= p_hi);
    // Sums of squares: the report's unit is MPa for stiffness (GPa x 1000).
    const double ssb = a["between"]["ss"].get<double>() * ss_scale;
    CHECK(std::fabs(ssb - p.ss_between) / p.ss_between < 0.05);
  }
}

}  // namespace

TEST_CASE("anova --summary over Table 5.15 reproduces Tables 5.22-5.24 (BBR creep stiffness)", "[cli][anova][report]") {
  // Means printed to 0.01 GPa; the report's SS are in MPa^2.
  check_property("stiffness_60s_GPa_mean", "stiffness_60s_cv_pct", "stiffness_60s", 1e6, 0.005);
}

TEST_CASE("anova --summary over Table 5.15 reproduces Tables 5.25-5.27 (BBR m-value)", "[cli][anova][report]") {
  check_property("m_value_60s_mean", "m_value_60s_cv_pct", "m_value_60s", 1.0, 0.0005);
}

TEST_CASE("anova infers group, strata, responses and identifiers from a tidy file", "[cli][anova]") {
  std::string csv = "mix,temperature_C,replicate,S_GPa,m\n";
  const char* mixes[] = {"A", "B", "C"};
  double base[] = {1.0, 1.5, 2.5};
  for (int m = 0; m < 3; ++m)
    for (int t : {0, -12})
      for (int r = 1; r <= 3; ++r)
        csv += std::string(mixes[m]) + "," + std::to_string(t) + "," + std::to_string(r) + "," +
               std::to_string(base[m] - 0.1 * t + 0.05 * r) + "," + std::to_string(0.3 + 0.01 * r + 0.02 * m) + "\n";
  auto path = cli_temp_file(csv);
  auto res = run_mixtool({"anova", path});
  REQUIRE(res.code == 0);
  CHECK_THAT(res.out, Catch::Contains("group: mix; strata: temperature_C; responses: S_GPa, m"));
  CHECK_THAT(res.out, Catch::Contains("ignored: replicate (identifier)"));
  CHECK_THAT(res.out, Catch::Contains("ANOVA: S_GPa, temperature_C = -12"));
  auto json = run_mixtool({"anova", path, "--format", "json"});
  auto j = nlohmann::json::parse(json.out);
  REQUIRE(j["analyses"].size() == 4);
  // Each stratum: 3 groups x 3 replicates; identical within-group spread 0.05 steps.
  CHECK(j["analyses"][0]["between"]["df"] == 2);
  CHECK(j["analyses"][0]["within"]["df"] == 6);
  CHECK(j["analyses"][0]["within"]["ss"].get<double>() == Approx(3 * 2 * 0.05 * 0.05).epsilon(1e-6));
  // stdin and csv output
  auto piped = run_mixtool({"anova", "-", "--value", "S_GPa", "--by", "temperature_C", "--format", "csv"}, csv);
  REQUIRE(piped.code == 0);
  CHECK_THAT(piped.out, Catch::StartsWith("table,response,temperature_C,group,n,mean,sd,source,ss,df,df2,ms,f,"
                                          "p_value,f_crit\n"));
}

TEST_CASE("anova reports bad input with file, line and field, exit code 2", "[cli][anova][errors]") {
  auto err = [](const std::string& csv, std::vector<std::string> extra = {}) {
    auto path = cli_temp_file(csv);
    std::vector<std::string> args = {"anova", path};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run_mixtool(args);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    return r.err;
  };
  CHECK_THAT(err("g,y\nA,1\nA,2\nB,x\nB,4\nB,5\n"), Catch::Contains(":4:2 (column 'y'): 'x' is not a number"));
  CHECK_THAT(err("g,y\nA,1\nA,2,3\nB,4\n"), Catch::Contains(":3: 3 fields, but the header has 2 columns"));
  CHECK_THAT(err("g,y\nA,1\nA,NA\nB,3\nB,4\n"), Catch::Contains(":3:2 (column 'y'): missing value"));
  CHECK_THAT(err("g,y\nA,1\nA,NaN\nB,3\nB,4\n"), Catch::Contains(":3:2 (column 'y'): missing value"));
  // A response that cannot be analysed: the plan is printed with the reason, the error
  // goes to stderr and the exit code says it failed.
  auto not_analysed = [](const std::string& csv, std::vector<std::string> extra = {}) {
    auto path = cli_temp_file(csv);
    std::vector<std::string> args = {"anova", path};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run_mixtool(args);
    CHECK(r.code == 2);
    CHECK_THAT(r.out, Catch::Contains("Not analysed: y: "));
    return r.err;
  };
  CHECK_THAT(not_analysed("g,y\nA,1\nB,3\n"), Catch::Contains("every group has a single observation"));
  CHECK_THAT(not_analysed("g,y\nA,1\nA,1\nB,3\nB,3\n", {"--value", "y"}), Catch::Contains("zero variance"));
  CHECK_THAT(not_analysed("g,y\nA,1\nA,2\n"), Catch::Contains("at least 2 groups"));
  // Not named: a column constant within each group is a descriptor, not a response.
  CHECK_THAT(err("g,y\nA,1\nA,1\nB,3\nB,3\n"),
             Catch::Contains("no numeric response column found (columns: g, y; ignored: y (descriptor: constant "
                             "within each group))"));
  CHECK_THAT(err("g,y\nA,1\nA,2\n,3\nB,4\nB,5\n"), Catch::Contains(":4:1 (column 'g'): missing group label"));
  CHECK_THAT(err("g,y\nA,1\nA,2\nB,3\nB,4\n", {"--value", "z"}), Catch::Contains("no column 'z' (columns: g, y)"));
  CHECK_THAT(err("g,g\nA,1\n"), Catch::Contains(":1: duplicate column 'g'"));
  CHECK_THAT(err("g,y\nA,1\nA,2\nB,3\nB,4\n", {"--alpha", "2"}), Catch::Contains("alpha"));
  // Dropping missing rows instead, with a count on stderr.
  auto path = cli_temp_file("g,y\nA,1\nA,2\nA,\nB,3\nB,5\n");
  auto ok = run_mixtool({"anova", path, "--drop-missing"});
  CHECK(ok.code == 0);
  CHECK_THAT(ok.err, Catch::Contains("dropped 1 row(s) with missing values"));
  // Summary input errors.
  auto s = cli_temp_file("mix,mean,sd,n\nA,1,0.1,6\nB,2,0.1,0\n");
  auto r = run_mixtool({"anova", s, "--summary", "--mean", "mean", "--sd", "sd", "--n", "n"});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains(":3:4 (column 'n'): group size must be a whole number from 1 to 1e+09, not 0"));
  auto missing_opt = run_mixtool({"anova", s, "--summary", "--mean", "mean"});
  CHECK(missing_opt.code == 2);
  CHECK_THAT(missing_opt.err, Catch::Contains("--summary needs"));
  auto nofile = run_mixtool({"anova", "/nonexistent.csv"});
  CHECK(nofile.code == 4);
  CHECK_THAT(nofile.err, Catch::Contains("/nonexistent.csv: cannot open file"));
}

TEST_CASE("anova: a column of 'inf' is an error naming the cell, not a stratum (issue 20)", "[cli][anova][errors]") {
  for (const std::string cmd : {"anova", "tukey"}) {
    const auto path = cli_temp_file("mix,temperature_C,y\nA,inf,1\nA,inf,2\nB,inf,3\nB,inf,5\n");
    auto r = run_mixtool({cmd, path});
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err == "mixtool: error: " + path +
                       ":2:2 (column 'temperature_C'): 'inf' is not a finite number (infinite values are not accepted)\n");
  }
}

TEST_CASE("anova on a CSV of 200,000 columns answers (linear duplicate-header check)", "[cli][anova][errors]") {
  // Issue 20: the quadratic duplicate-name check hung every subcommand on wide files.
  std::string header = "g,y", a = "A,1", b = "A,2", c = "B,3", d = "B,5";
  for (int i = 0; i < 200000; ++i) {
    header += ",x" + std::to_string(i);
    for (auto* row : {&a, &b, &c, &d}) *row += ",";
  }
  const std::string rows = "\n" + a + "\n" + b + "\n" + c + "\n" + d + "\n";
  // The reader rejects the header before the rows (whose field count is one short).
  auto dup = cli_temp_file(header + ",x123456" + rows);
  auto r = run_mixtool({"anova", dup, "--value", "y"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: " + dup + ":1: duplicate column 'x123456' (fields 123459 and 200003)\n");
  auto ok = cli_temp_file(header + rows);
  auto r2 = run_mixtool({"anova", ok, "--value", "y", "--group", "g", "--format", "csv"});
  CHECK(r2.code == 0);
  CHECK_THAT(r2.out, Catch::Contains("Between Groups"));
}

TEST_CASE("anova warns when variances differ and prints Welch on request", "[cli][anova]") {
  std::string csv = "g,y\n";
  for (double v : {10.0, 10.1, 9.9, 10.05, 9.95, 10.02}) csv += "A," + std::to_string(v) + "\n";
  for (double v : {5.0, 15.0, 2.0, 18.0, 9.0, 12.0}) csv += "B," + std::to_string(v) + "\n";
  for (double v : {11.0, 11.2, 10.8, 11.1, 10.9, 11.0}) csv += "C," + std::to_string(v) + "\n";
  auto r = run_mixtool({"anova", cli_temp_file(csv), "--welch", "--format", "json"});
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["analyses"][0]["variances_differ"] == true);
  CHECK(j["analyses"][0]["welch"]["df1"] == 2);
  auto text = run_mixtool({"anova", cli_temp_file(csv), "--welch"});
  CHECK_THAT(text.out, Catch::Contains("variances differ significantly"));
  CHECK_THAT(text.out, Catch::Contains("Welch's ANOVA: F(2,"));
}

TEST_CASE("anova/tukey --summary: group sizes, means and spreads validated with file:line:field", "[cli][anova][errors]") {
  // Fuzz: n = 1e308 or 1e20 was cast to size_t (undefined behaviour) and reported as
  // "group 'A44' has no observations" without a line.
  for (const std::string n : {"1e308", "1e20", "2.5", "-3", "1000000001"}) {
    const auto path = cli_temp_file("mix,mean,sd,n\nA,1,0.1,6\nB,2,0.1," + n + "\nC,2.5,0.2,6\n");
    for (const char* cmd : {"anova", "tukey"}) {
      auto r = run_mixtool({cmd, path, "--summary", "--mean", "mean", "--sd", "sd", "--n", "n"});
      INFO(cmd << " n = " << n << ": " << r.err);
      CHECK(r.code == 2);
      CHECK(r.out.empty());
      CHECK_THAT(r.err, Catch::Contains(path + ":3:4 (column 'n'): group size must be a whole number from 1 to 1e+09"));
    }
  }
  auto sd = run_mixtool({"anova", cli_temp_file("mix,mean,sd,n\nA,1,0.1,6\nB,2,-0.1,6\n"), "--summary", "--mean",
                         "mean", "--sd", "sd", "--n", "n"});
  CHECK(sd.code == 2);
  CHECK_THAT(sd.err, Catch::Contains(":3:3 (column 'sd'): SD must be a finite number >= 0, not -0.1"));
  // Mean 1e308: the sums of squares overflow; that is what the message says (exit 3).
  auto big = run_mixtool({"anova", cli_temp_file("mix,mean,sd,n\nA,1,0.1,6\nB,1e308,0.1,6\nC,2,0.1,6\n"), "--summary",
                          "--mean", "mean", "--sd", "sd", "--n", "n"});
  CHECK(big.code == 3);
  CHECK_THAT(big.err, Catch::Contains("mean: the sums of squares overflow double precision"));
  CHECK_THAT(big.err, !Catch::Contains("zero variance"));
}

TEST_CASE("anova: a non-finite observation is named by file:line:column", "[cli][anova][errors]") {
  // 1e999 overflows a double. Whether the CSV reader or the analysis rejects it, the
  // message names the cell (before: "observation 3 is not a finite number").
  const auto path = cli_temp_file("g,y\nA,1\nA,1e999\nA,2\nB,3\nB,4\n");
  auto r = run_mixtool({"anova", path});
  CHECK(r.code == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains(path + ":3:2 (column 'y')"));
  auto s = run_mixtool({"anova", cli_temp_file("t,g,y\n1,A,1\n1,A,2\n1,B,3\n1,B,-1e999\n2,A,1\n2,A,2\n2,B,3\n2,B,4\n"),
                        "--by", "t"});
  CHECK(s.code == 2);
  CHECK_THAT(s.err, Catch::Contains(":5:3 (column 'y')"));
}

TEST_CASE("anova FILE: a summary-shaped file needs no --summary, and says what it paired (issue 21 item 5)",
          "[cli][anova][summary]") {
  // The values are R's (tests/io/analysis_plan_test.cpp has the R code): stiffness at
  // 0 C, F = 5.166731992497873627, p = 0.000299491286226686.
  auto r = run_mixtool({"anova", std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv", "--format", "json"});
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["summary_input"]["recognised_by_name"] == true);
  CHECK(j["summary_input"]["sd_type"] == "sample");
  CHECK(j["summary_input"]["columns"][0]["mean"] == "stiffness_60s_GPa_mean");
  CHECK(j["summary_input"]["columns"][0]["cv_pct"] == "stiffness_60s_cv_pct");
  REQUIRE(j["analyses"].size() == 6);
  CHECK(j["analyses"][0]["between"]["f"].get<double>() == Approx(5.166731992497873627).epsilon(1e-12));
  CHECK(j["analyses"][0]["between"]["p"].get<double>() == Approx(0.000299491286226686).epsilon(1e-9));
  auto text = run_mixtool({"anova", std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv"});
  CHECK_THAT(text.out, Catch::Contains("summary input (recognised by column names): stiffness_60s_GPa_mean with "
                                       "stiffness_60s_cv_pct (CV, %) and n"));
  CHECK_THAT(text.out, Catch::Contains("SDs taken as sample (n - 1); --sd-type population"));
  // --sd-type population: R's F = 4.30560999374822817 (same file).
  auto pop = run_mixtool({"anova", std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv", "--sd-type",
                          "population", "--value", "stiffness_60s_GPa_mean", "--format", "json"});
  REQUIRE(pop.code == 0);
  CHECK(nlohmann::json::parse(pop.out)["analyses"][0]["between"]["f"].get<double>() ==
        Approx(4.30560999374822817).epsilon(1e-12));
  // --raw: the same file read as observations, one per mix and temperature: not analysable.
  auto raw = run_mixtool({"anova", std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv", "--raw"});
  CHECK(raw.code == 2);
  CHECK_THAT(raw.err, Catch::Contains("single observation"));
}

TEST_CASE("anova: --by none, descriptors ignored, one failing response skipped (issue 21 item 6)",
          "[cli][anova][roles]") {
  // R 4.2: d <- data.frame(mix = rep(c("A", "B"), each = 4), y = c(1, 1.2, 2, 2.3, 1.5, 1.9, 2.9, 2.6))
  //        summary(aov(y ~ mix, d))   # mix 1 0.720; Residuals 6 2.395; F 1.80376, Pr 0.22783
  const std::string csv = "mix,pg,temperature_C,y,z\n"
                          "A,64,0,1.0,5\nA,64,0,1.2,5\nA,64,10,2.0,5\nA,64,10,2.3,5\n"
                          "B,70,0,1.5,6\nB,70,0,1.9,6\nB,70,10,2.9,6\nB,70,10,2.6,6\n";
  auto path = cli_temp_file(csv);
  auto r = run_mixtool({"anova", path, "--by", "none", "--format", "json"});
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["analyses"].size() == 1);
  CHECK(j["analyses"][0]["response"] == "y");
  CHECK(j["analyses"][0]["between"]["f"].get<double>() == Approx(0.72 / (2.395 / 6)).epsilon(1e-12));
  CHECK(j["analyses"][0]["between"]["p"].get<double>() == Approx(0.22783).margin(5e-6));
  auto text = run_mixtool({"anova", path, "--by", "none"});
  CHECK_THAT(text.out, Catch::Contains("pg (descriptor: constant within each group)"));
  CHECK_THAT(text.out, Catch::Contains("temperature_C (factor-like column not in --by)"));
  // z named: zero variance within groups; y is still analysed, z reported, exit code 2.
  auto both = run_mixtool({"anova", path, "--by", "none", "--value", "z,y"});
  CHECK(both.code == 2);
  CHECK_THAT(both.out, Catch::Contains("ANOVA: y"));
  CHECK_THAT(both.out, Catch::Contains("Not analysed: z: zero variance within every group"));
  CHECK_THAT(both.err, Catch::Contains("mixtool: error: z: zero variance within every group"));
}

TEST_CASE("anova --format csv: one tidy table with the groups, the ANOVA, Brown-Forsythe and Welch", "[cli][anova][csv]") {
  // R 4.2: d <- data.frame(g = c(rep("A", 5), rep("B", 3)), y = c(4.1, 4.2, 4.0, 4.3, 4.2, 5.1, 5.3, 5.2))
  //   summary(aov(y ~ g, d))                          # g 1 2.028 F 169 Pr 1.276e-05; Residuals 6 0.072
  //   car::leveneTest(y ~ factor(g), d, center = median)  # F 0.05769 on 1 and 6, Pr 0.81818
  //   oneway.test(y ~ g, d)   # F = 182.2921348315, num df 1, denom df 4.858763993253, p 4.87898198244e-05
  //   mean(d$y[1:5])          # 4.16
  auto path = cli_temp_file("g,y\nA,4.1\nA,4.2\nA,4.0\nA,4.3\nA,4.2\nB,5.1\nB,5.3\nB,5.2\n");
  auto r = run_mixtool({"anova", path, "--format", "csv"});
  REQUIRE(r.code == 0);
  auto t = mix::io::read_csv(r.out, "out.csv");
  REQUIRE(t.find("table"));
  const auto& table = t.column("table");
  auto row = [&](const std::string& name) {
    for (std::size_t i = 0; i < t.rows(); ++i)
      if (table.text(i) == name) return i;
    FAIL("no row " << name);
    return std::size_t(0);
  };
  const auto g = row("groups");
  CHECK(t.column("group").text(g) == "A");
  CHECK(t.column("mean").text(g) == "4.16");  // exact-decimal mean
  CHECK(t.column("n").value(g) == 5);
  const auto a = row("anova");
  CHECK(t.column("source").text(a) == "Between Groups");
  CHECK(t.column("f").value(a) == Approx(169).epsilon(1e-12));
  CHECK(t.column("p_value").value(a) == Approx(1.276e-05).epsilon(1e-3));
  const auto bf = row("brown_forsythe");
  CHECK(t.column("f").value(bf) == Approx(0.05769).epsilon(1e-4));
  CHECK(t.column("df2").value(bf) == 6);
  CHECK(t.column("p_value").value(bf) == Approx(0.81818).epsilon(1e-5));
  const auto w = row("welch");
  CHECK(t.column("f").value(w) == Approx(182.2921348315).epsilon(1e-11));
  CHECK(t.column("df2").value(w) == Approx(4.858763993253).epsilon(1e-11));
  CHECK(t.column("p_value").value(w) == Approx(4.87898198244e-05).epsilon(1e-9));
  // Strata are columns of their own (temperature_C = 0), not one text cell.
  auto s = run_mixtool({"anova", std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv", "--format", "csv"});
  REQUIRE(s.code == 0);
  CHECK_THAT(s.out, Catch::StartsWith("table,response,temperature_C,group,"));
  CHECK_THAT(s.out, Catch::Contains("\ngroups,stiffness_60s_GPa_mean,0,B34,6,1.53,"));
  CHECK_THAT(s.out, Catch::Contains("\nanova,stiffness_60s_GPa_mean,-12,,,,,Between Groups,"));
}

// The library names OneWayRequest/RoleRequest fields; the CLI says which flag sets them
// (tools/cli_common.cpp, field_flags) — issue 24, item 3.
TEST_CASE("anova: the errors name the command line's flags, not the library's fields", "[cli][anova]") {
  auto path = cli_temp_file("mix,y\nA,1.0\nA,1.2\nB,1.5\nB,\n");
  auto value = run_mixtool({"anova", path, "--value", "mix"});
  CHECK(value.code == 2);
  CHECK(value.err == "mixtool: error: --value column 'mix' is also the group\n");
  auto by = run_mixtool({"anova", path, "--by", "mix"});
  CHECK(by.err == "mixtool: error: --by column 'mix' is also the group\n");
  auto missing = run_mixtool({"anova", path});
  CHECK(missing.code == 2);
  CHECK_THAT(missing.err, Catch::EndsWith("missing value (empty or NA); use --drop-missing to skip such rows\n"));
  auto numbers = run_mixtool({"anova", cli_temp_file("g,y\n1,1.0\n2,2.0\n")});
  CHECK_THAT(numbers.err, Catch::EndsWith("no text column to take as the group; name one with --group\n"));
  for (const auto* e : {&value, &by, &missing, &numbers}) CHECK(e->err.find("RoleRequest") == std::string::npos);
}

TEST_CASE("anova of summary input: sums of squares, mean squares and F from the exact decimals (issue 21)",
          "[cli][anova][summary][exact]") {
  // datasets/bbr_creep.csv, m-value at 0 C and stiffness at -24 C: n, means and CV % are
  // decimals, so SD = CV x mean / 100 and SS_between = sum n (mean - grand)^2, SS_within =
  // sum (n - 1) SD^2 (sample) or sum n SD^2 (population) are exact fractions. Computed in
  // rational arithmetic (Python 3, fractions.Fraction, over the file's cells):
  //   m-value 0 C:      SS_b 0.111777, SS_w 0.038633336, total 0.150410336, MS_w 0.0009658334,
  //                     F 16.533019936091314; population: SS_w 0.0463600032, F 13.777516613409428
  //   stiffness -24 C:  SS_b 167.5932, SS_w 148.5485359, total 316.1417359, MS_w 3.7137133975
  // (in doubles: 0.11177700000000002, 167.59320000000002, 148.54853590000002, 316.14173590000007).
  const std::string file = std::string(MIX_SOURCE_DIR) + "/datasets/bbr_creep.csv";
  auto r = run_mixtool({"anova", file, "--format", "json"});
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"ss\": 0.111777\n"));  // as printed
  auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["analyses"].size() == 6);
  const auto& m0 = j["analyses"][1];
  REQUIRE(m0["response"] == "m_value_60s_mean");
  CHECK(m0["between"]["ss"].dump() == "0.111777");
  CHECK(m0["within"]["ss"].dump() == "0.038633336");
  CHECK(m0["total"]["ss"].dump() == "0.150410336");
  CHECK(m0["within"]["ms"].dump() == "0.0009658334");
  CHECK(m0["between"]["f"].dump() == "16.533019936091314");
  const auto& s24 = j["analyses"][4];
  REQUIRE(s24["strata"]["temperature_C"] == "-24");
  CHECK(s24["between"]["ss"].dump() == "167.5932");
  CHECK(s24["within"]["ss"].dump() == "148.5485359");
  CHECK(s24["total"]["ss"].dump() == "316.1417359");
  CHECK(s24["within"]["ms"].dump() == "3.7137133975");
  auto pop = run_mixtool({"anova", file, "--sd-type", "population", "--value", "m_value_60s_mean", "--format", "json"});
  REQUIRE(pop.code == 0);
  const auto jp = nlohmann::json::parse(pop.out)["analyses"][0];
  CHECK(jp["within"]["ss"].dump() == "0.0463600032");
  CHECK(jp["between"]["f"].dump() == "13.777516613409428");
  // CSV: the same cells as written.
  auto csv = run_mixtool({"anova", file, "--format", "csv"});
  REQUIRE(csv.code == 0);
  CHECK_THAT(csv.out, Catch::Contains("\nanova,m_value_60s_mean,0,,,,,Between Groups,0.111777,7,"));
  CHECK_THAT(csv.out, Catch::Contains("\nanova,m_value_60s_mean,0,,,,,Within Groups,0.038633336,40,"));
  CHECK_THAT(csv.out, Catch::Contains("\nanova,stiffness_60s_GPa_mean,-24,,,,,Total,316.1417359,47,"));
}
