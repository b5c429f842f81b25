// mixtool pearson end to end: Table 5.44's volumetric block from Tables 5.12-5.13.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <map>

#include "cli/cli_run.hpp"
#include "mix/io/csv.hpp"

TEST_CASE("pearson over Tables 5.12-5.13 reproduces Table 5.44 to two decimals", "[cli][pearson][report]") {
  // Report labels -> mixtures.csv columns (% AC is the design asphalt content).
  std::map<std::string, std::string> column = {{"binder_content_pct", "design_binder_content_pct"},
                                               {"gmm", "gmm"},
                                               {"air_voids_pct", "air_voids_pct"},
                                               {"vma_pct", "vma_pct"},
                                               {"nmas_mm", "nmas_mm"},
                                               {"ndesign", "ndesign"}};
  auto r = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns",
                        "design_binder_content_pct,gmm,air_voids_pct,vma_pct,nmas_mm,ndesign", "--format", "json"});
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < j["columns"].size(); ++i) index[j["columns"][i]] = i;
  auto pub = mix::io::read_csv_file(std::string(MIX_SOURCE_DIR) + "/datasets/correlation_published.csv");
  int compared = 0;
  for (std::size_t row = 0; row < pub.rows(); ++row) {
    const std::string a = pub.column("row").text(row), b = pub.column("column").text(row);
    if (!column.count(a) || !column.count(b)) continue;
    const double expected = pub.column("r").value(row);
    const double got = j["r"][index[column[a]]][index[column[b]]];
    INFO("Table " << pub.column("table").text(row) << ": r(" << a << ", " << b << ") = " << got << ", printed "
                  << expected);
    CHECK(std::fabs(got - expected) <= 0.005 + 1e-9);
    CHECK(j["n"][index[column[a]]][index[column[b]]] == 9);
    ++compared;
  }
  CHECK(compared == 42);  // 21 lower-triangle cells in each of Tables 5.44 and 5.45
}

TEST_CASE("pearson text output is a lower triangle with two decimals; spearman; csv", "[cli][pearson]") {
  auto path = cli_temp_file("x,y,z\n1,2,9\n2,4,7\n3,6,8\n4,8.5,1\n5,10,3\n");
  auto r = run_mixtool({"pearson", path});
  REQUIRE(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("n = 5 for every pair"));
  CHECK_THAT(r.out, Catch::Contains("1.00"));
  auto s = run_mixtool({"pearson", path, "--spearman", "--format", "json"});
  auto j = nlohmann::json::parse(s.out);
  CHECK(j["method"] == "spearman");
  CHECK(j["r"][1][0].get<double>() == Approx(1.0));  // y is monotone in x
  // Spearman x,z: ranks of z = 5,3,4,1,2 -> d^2 = 16+1+1+9+9 = 36; rho = 1 - 6*36/(5*24)
  CHECK(j["r"][2][0].get<double>() == Approx(1 - 6.0 * 36 / 120));
  auto c = run_mixtool({"pearson", path, "--format", "csv"});
  CHECK_THAT(c.out, Catch::StartsWith("row,column,r,n,p,lower,upper\n"));  // Pearson adds the Fisher-z interval
  // Pairwise-complete n with a missing cell.
  auto m = run_mixtool({"pearson", cli_temp_file("x,y\n1,2\n2,NA\n3,5\n4,4\n"), "--format", "json"});
  CHECK(nlohmann::json::parse(m.out)["n"][1][0] == 3);
}

TEST_CASE("pearson bad input", "[cli][pearson][errors]") {
  auto r = run_mixtool({"pearson", cli_temp_file("x,y\n1,2\n2,3\n"), "--columns", "x,w"});
  CHECK(r.code == 2);
  CHECK_THAT(r.err, Catch::Contains("no column 'w'"));
  auto t = run_mixtool({"pearson", cli_temp_file("name,y\na,2\nb,3\n"), "--columns", "name,y"});
  CHECK(t.code == 2);
  CHECK_THAT(t.err, Catch::Contains("column 'name' is text"));
  auto one = run_mixtool({"pearson", cli_temp_file("name,y\na,2\nb,3\n")});
  CHECK(one.code == 2);
  CHECK_THAT(one.err, Catch::Contains("at least 2 numeric columns"));
}

TEST_CASE("pearson: data of any magnitude, constant columns exit 3 naming the column", "[cli][pearson][errors]") {
  // Fuzz repros pearson_big.csv / pearson_tiny.csv: overflow gave r = 0, underflow NA.
  for (const char* csv : {"x,y\n1e200,1\n2e200,2\n3e200,4\n4e200,3\n", "x,y\n1e-300,1\n2e-300,2\n3e-300,4\n4e-300,3\n"}) {
    auto r = run_mixtool({"pearson", cli_temp_file(csv), "--format", "json"});
    INFO(csv << r.err);
    REQUIRE(r.code == 0);
    auto j = nlohmann::json::parse(r.out);
    CHECK(std::fabs(j["r"][1][0].get<double>() - 0.8) <= 1e-12);
    CHECK(j["r"][0][0].get<double>() == 1.0);
  }
  // Fuzz repro pearson_const.csv: r = NA with exit 0 before.
  const auto path = cli_temp_file("x,y\n1,2\n1,3\n1,5\n1,4\n");
  for (const char* extra : {"--format=csv", "--spearman"}) {
    auto c = run_mixtool({"pearson", path, extra});
    CHECK(c.code == 3);
    CHECK(c.out.empty());
    CHECK(c.err == "mixtool: error: " + path + ": correlation: column 'x' has zero variance (all 4 values are equal): "
                   "its correlation with any column is undefined; leave it out\n");
  }
  auto few = run_mixtool({"pearson", cli_temp_file("x,y\n1,2\n2,3\n")});
  CHECK(few.code == 2);
  CHECK_THAT(few.err, Catch::Contains("column 'x' has 2 complete row(s); a correlation and its p-value need at least 3"));
}
