// The one-way analysis plan (mix/io/analysis_plan.hpp): summary-shaped tables
// recognised by column names, raw tables left raw, descriptors ignored, --by none,
// and an analysis that cannot be computed carried with its reason.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/analysis_plan.hpp"
#include "mix/io/csv.hpp"

using mix::io::InputShape;
using mix::io::OneWayRequest;
using mix::io::plan_one_way;
using mix::io::read_csv;
using mix::io::read_csv_file;

namespace {
std::string dataset(const char* name) { return std::string(MIX_SOURCE_DIR) + "/datasets/" + name; }
}  // namespace

TEST_CASE("summary columns are paired by name: the stem, or the stem less its unit words", "[io][plan]") {
  const auto bbr = mix::io::summary_columns_by_name(read_csv_file(dataset("bbr_creep.csv")));
  REQUIRE(bbr.size() == 2);
  CHECK(bbr[0].mean == "stiffness_60s_GPa_mean");
  CHECK(bbr[0].spread == "stiffness_60s_cv_pct");
  CHECK(bbr[0].spread_is_cv);
  CHECK(bbr[0].n == "n");
  CHECK(bbr[1].mean == "m_value_60s_mean");
  CHECK(bbr[1].spread == "m_value_60s_cv_pct");
  // Two stiffness means, each with its own CV (60 s and 500 s are not confused).
  const auto idt = mix::io::summary_columns_by_name(read_csv_file(dataset("idt_creep.csv")));
  REQUIRE(idt.size() == 2);
  CHECK(idt[1].mean == "stiffness_500s_GPa_mean");
  CHECK(idt[1].spread == "stiffness_500s_cv_pct");
  // Units of two words (kJ_m2, MPa_m05).
  const auto scb = mix::io::summary_columns_by_name(read_csv_file(dataset("scb.csv")));
  REQUIRE(scb.size() == 2);
  CHECK(scb[0].spread == "fracture_energy_cv_pct");
  CHECK(scb[1].mean == "fracture_toughness_MPa_m05_mean");
  CHECK(scb[1].spread == "fracture_toughness_cv_pct");
  // An SD in the mean's unit, named before or after the unit.
  const auto sd = mix::io::summary_columns_by_name(
      read_csv("mix,n,rut_mm_mean,rut_sd_mm,gmb_mean,gmb_sd\nA,3,1,0.1,2.3,0.01\nB,3,2,0.2,2.4,0.01\n", "x.csv"));
  REQUIRE(sd.size() == 2);
  CHECK(sd[0].spread == "rut_sd_mm");
  CHECK_FALSE(sd[0].spread_is_cv);
  CHECK(sd[1].spread == "gmb_sd");
  // No n column, or n without means (estar_diametral.csv): not a summary.
  CHECK(mix::io::summary_columns_by_name(read_csv("mix,y_mean,y_sd\nA,1,0.1\nB,2,0.1\n", "x.csv")).empty());
  CHECK(mix::io::summary_columns_by_name(read_csv_file(dataset("estar_diametral.csv"))).empty());
  // The bare names of a single response: mean with sd (or cv_pct) and n; with both sd and cv
  // the pairing is ambiguous and the mean is left unpaired.
  const auto bare = mix::io::summary_columns_by_name(read_csv("mix,mean,sd,n\nA,10.2,1.1,5\nB,12.5,0.9,5\n", "x.csv"));
  REQUIRE(bare.size() == 1);
  CHECK(bare[0].mean == "mean");
  CHECK(bare[0].spread == "sd");
  CHECK_FALSE(bare[0].spread_is_cv);
  const auto bare_cv = mix::io::summary_columns_by_name(read_csv("mix,Mean,CV_pct,n\nA,10.2,11,5\nB,12.5,7,5\n", "x.csv"));
  REQUIRE(bare_cv.size() == 1);
  CHECK(bare_cv[0].spread == "CV_pct");
  CHECK(bare_cv[0].spread_is_cv);
  CHECK(mix::io::summary_columns_by_name(read_csv("mix,mean,sd,cv,n\nA,1,0.1,10,5\nB,2,0.1,5,5\n", "x.csv")).empty());
  // A prefixed SD does not pair with the bare mean, nor a bare SD with a prefixed mean.
  CHECK(mix::io::summary_columns_by_name(read_csv("mix,mean,rut_sd,n\nA,1,0.1,5\nB,2,0.1,5\n", "x.csv")).empty());
  CHECK(mix::io::summary_columns_by_name(read_csv("mix,rut_mean,sd,n\nA,1,0.1,5\nB,2,0.1,5\n", "x.csv")).empty());
}

TEST_CASE("a summary-shaped file is analysed as summary input; R's ANOVA and Tukey on the same data",
          "[io][plan]") {
  // R 4.2 (the summary ANOVA by hand, and aov/TukeyHSD on raw data built to have exactly
  // the means and SDs of the file):
  //   d <- read.csv("datasets/bbr_creep.csv"); s <- d[d$temperature_C == 0, ]
  //   m <- s$stiffness_60s_GPa_mean; sd <- s$stiffness_60s_cv_pct / 100 * abs(m); n <- s$n
  //   k <- length(m); N <- sum(n); gm <- sum(n * m) / N
  //   ssb <- sum(n * (m - gm)^2); ssw <- sum((n - 1) * sd^2); f <- (ssb / (k - 1)) / (ssw / (N - k))
  //   c(ssb, ssw, f, pf(f, k - 1, N - k, lower.tail = FALSE))
  //   # 3.0129  3.3321975  5.166731992497873627  0.000299491286226686
  //   ssw2 <- sum((n - 1) * (sd * sqrt(n / (n - 1)))^2)   # --sd-type population
  //   f2 <- (ssb / (k - 1)) / (ssw2 / (N - k)); c(ssw2, f2, pf(f2, k - 1, N - k, lower.tail = FALSE))
  //   # 3.99863699999999955  4.30560999374822817  0.00124640324131457
  //   s <- d[d$temperature_C == -12, ]; m <- s$m_value_60s_mean; sd <- s$m_value_60s_cv_pct / 100 * m
  //   set.seed(1); x <- unlist(lapply(seq_along(m), function(i) { z <- rnorm(n[i]); m[i] + sd[i] * (z - mean(z)) / sd(z) }))
  //   g <- factor(rep(s$mix, n), levels = s$mix); summary(aov(x ~ g))
  //   # g 7 0.0492592500 ... F 12.33591 Pr 2.7665e-08; Residuals 40 0.0228180425
  //   TukeyHSD(aov(x ~ g))$g[c("A44-B34", "MnSP5-D43"), ]
  //   # A44-B34   -0.0150 -0.0590781595221064 0.0290781595221061 9.55734537703917e-01
  //   # MnSP5-D43  0.0970  0.0529218404778937 0.1410781595221062 4.50819193753560e-07
  const auto t = read_csv_file(dataset("bbr_creep.csv"));
  OneWayRequest req;
  auto plan = plan_one_way(t, req);
  CHECK(plan.summary);
  CHECK(plan.detected);
  REQUIRE(plan.roles.strata.size() == 1);
  CHECK(t.columns[plan.roles.strata[0]].name == "temperature_C");
  REQUIRE(plan.analyses.size() == 6);  // 3 temperatures x 2 responses
  const auto& a = plan.analyses[0];
  CHECK(a.response == "stiffness_60s_GPa_mean");
  CHECK(a.strata == std::vector<std::pair<std::string, std::string>>{{"temperature_C", "0"}});
  CHECK_FALSE(a.raw);
  REQUIRE(a.anova);
  CHECK(a.anova->ss_between == Approx(3.0129).epsilon(1e-13));
  CHECK(a.anova->ss_within == Approx(3.3321975).epsilon(1e-13));
  CHECK(a.anova->f == Approx(5.166731992497873627).epsilon(1e-12));
  CHECK(a.anova->p == Approx(0.000299491286226686).epsilon(1e-9));
  CHECK(a.anova->df_within == 40);
  // The description names the pairs and the SD type.
  bool said = false;
  for (const auto& d : plan.description)
    said = said || d.find("stiffness_60s_GPa_mean with stiffness_60s_cv_pct (CV, %) and n") != std::string::npos;
  CHECK(said);

  const auto& m12 = plan.analyses[3];
  CHECK(m12.response == "m_value_60s_mean");
  CHECK(m12.strata.front().second == "-12");
  REQUIRE(m12.anova);
  CHECK(m12.anova->ss_between == Approx(0.0492592500).epsilon(1e-12));
  CHECK(m12.anova->ss_within == Approx(0.0228180425).epsilon(1e-12));
  CHECK(m12.anova->p == Approx(2.7665e-08).epsilon(1e-4));

  req.sd_type = mix::stats::SdType::population;
  plan = plan_one_way(t, req);
  REQUIRE(plan.analyses[0].anova);
  CHECK(plan.analyses[0].anova->ss_within == Approx(3.99863699999999955).epsilon(1e-13));
  CHECK(plan.analyses[0].anova->f == Approx(4.30560999374822817).epsilon(1e-12));
  CHECK(plan.analyses[0].anova->p == Approx(0.00124640324131457).epsilon(1e-9));

  // One response chosen by its mean column; raw forced: the file is then raw (and
  // every mix has one row per temperature: nothing varies within a stratum's group).
  req.responses = {"m_value_60s_mean"};
  plan = plan_one_way(t, req);
  REQUIRE(plan.analyses.size() == 3);
  CHECK_THROWS_WITH(([&] {
                      OneWayRequest r;
                      r.responses = {"n"};
                      plan_one_way(t, r);
                    }()),
                    Catch::Contains("'n' is not a mean column"));
  OneWayRequest raw;
  raw.shape = InputShape::raw;
  raw.responses = {"m_value_60s_mean"};
  plan = plan_one_way(t, raw);
  CHECK_FALSE(plan.summary);
  REQUIRE(plan.analyses.size() == 3);
  CHECK_FALSE(plan.analyses[0].anova);
  CHECK_THAT(plan.analyses[0].problem, Catch::Contains("single observation"));
}

TEST_CASE("summary input: a group of one with an SD is an error at its cell, population SDs too", "[io][plan]") {
  const auto t = read_csv("mix,n,y_mean,y_sd\nA,1,1.0,0.5\nB,3,2.0,0\nC,3,3.0,0\n", "one.csv");
  for (const auto sd_type : {mix::stats::SdType::sample, mix::stats::SdType::population}) {
    OneWayRequest req;
    req.sd_type = sd_type;
    CHECK_THROWS_WITH(plan_one_way(t, req), Catch::Contains("one.csv:2:4 (column 'y_sd'): a group of one observation"));
  }
}

TEST_CASE("raw data stays raw; descriptors are ignored; by = {} means no strata", "[io][plan]") {
  // The n column of estar_diametral.csv is an identifier of a raw file.
  const auto e = read_csv_file(dataset("estar_diametral.csv"));
  auto p = plan_one_way(e, {});
  CHECK_FALSE(p.summary);

  const auto t = read_csv("mix,pg,temperature_C,y\n"
                          "A,64,0,1.0\nA,64,0,1.2\nA,64,10,2.0\nA,64,10,2.3\n"
                          "B,70,0,1.5\nB,70,0,1.9\nB,70,10,2.9\nB,70,10,2.6\n",
                          "x.csv");
  p = plan_one_way(t, {});
  REQUIRE(p.roles.responses.size() == 1);
  CHECK(t.columns[p.roles.responses[0]].name == "y");
  bool pg_ignored = false;
  for (const auto& [c, why] : p.roles.ignored)
    pg_ignored = pg_ignored || (t.columns[c].name == "pg" && why == "descriptor: constant within each group");
  CHECK(pg_ignored);
  CHECK(p.analyses.size() == 2);  // temperature_C inferred as a stratum
  OneWayRequest none;
  none.by = std::vector<std::string>{};
  p = plan_one_way(t, none);
  CHECK(p.roles.strata.empty());
  REQUIRE(p.analyses.size() == 1);
  REQUIRE(p.analyses[0].anova);
  CHECK(p.analyses[0].anova->df_within == 6);
  // Named, the descriptor is a response, and its zero within-group variance is that
  // analysis's problem; the other response still runs.
  OneWayRequest named;
  named.by = std::vector<std::string>{};
  named.responses = {"pg", "y"};
  p = plan_one_way(t, named);
  REQUIRE(p.analyses.size() == 2);
  CHECK_FALSE(p.analyses[0].anova);
  CHECK_THAT(p.analyses[0].problem, Catch::Contains("zero variance within every group"));
  CHECK(p.analyses[0].problem_code == mix::ExitCode::bad_input);
  CHECK(p.analyses[1].anova);
  // Summary requested of a raw file: an error naming what is missing.
  OneWayRequest s;
  s.shape = InputShape::summary;
  CHECK_THROWS_WITH(plan_one_way(t, s), Catch::Contains("no column of group sizes (n)"));
}

// Library messages name the request's fields, not the CLI's flags (issue 24, item 3);
// the CLI maps them to its flags in one table (tools/cli_common.cpp, field_flags).
TEST_CASE("plan errors name OneWayRequest/RoleRequest fields, never a command-line flag", "[io][plan]") {
  const auto t = read_csv("mix,y\nA,1.0\nA,1.2\nB,1.5\nB,\n", "f.csv");
  auto message = [&](const OneWayRequest& req) {
    try {
      (void)plan_one_way(t, req);
    } catch (const mix::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  OneWayRequest req;
  req.responses = {"mix"};
  CHECK(message(req) == "RoleRequest::responses column 'mix' is also the group");
  req = {};
  req.by = std::vector<std::string>{"mix"};
  CHECK(message(req) == "RoleRequest::by column 'mix' is also the group");
  // The empty y in B's second row, line 5 of the file.
  CHECK(message({}) == "f.csv:5:2 (column 'y'): missing value (empty or NA); set drop_missing to skip such rows");
  req = {};
  req.drop_missing = true;
  CHECK(message(req) == "no error");
  const auto numbers = read_csv("g,y\n1,1.0\n2,2.0\n", "n.csv");
  CHECK_THROWS_WITH(plan_one_way(numbers, {}), "n.csv: no text column to take as the group; name one in RoleRequest::group");
  // The description of a summary file says which field to set.
  const auto bbr = plan_one_way(read_csv_file(dataset("bbr_creep.csv")), {});
  REQUIRE(bbr.summary);
  bool names_field = false;
  for (const auto& d : bbr.description) {
    CHECK(d.find("--") == std::string::npos);
    names_field = names_field || d.find("set OneWayRequest::sd_type to population if") != std::string::npos;
  }
  CHECK(names_field);
}
