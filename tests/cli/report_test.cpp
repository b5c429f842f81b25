// mixtool report end to end: bad arguments (the full report runs in the README's set-up
// command; its sections are tested in tests/report/report_test.cpp).
#include <catch2/catch.hpp>

#include <string>

#include "cli/cli_run.hpp"

TEST_CASE("report: a path that is neither a project file nor a folder is an I/O error", "[cli][report]") {
  auto r = run_mixtool({"report", "/nonexistent-datasets", "-o", "/tmp/mixtool_report_unused"});
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: /nonexistent-datasets: no such project file or folder\n");
  CHECK(r.out.empty());
  r = run_mixtool({"report", "README.md", "-o", "/tmp/mixtool_report_unused"});
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: README.md: not a project file (.toml) or a folder holding mixtool.toml\n");
  // A folder of CSV files without a project file: what to do next.
  r = run_mixtool({"report", "tests", "-o", "/tmp/mixtool_report_unused"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: tests: no project file mixtool.toml in this folder (write one with 'mixtool init "
                 "tests')\n");
  r = run_mixtool({"report", "datasets", "--format", "pdf", "-o", "/tmp/mixtool_report_unused"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: --format for report takes md and/or html, not 'pdf'\n");
}

TEST_CASE("report: an unknown --only creates nothing; a failed study exits 1", "[cli][report]") {
  const std::string out = "/tmp/mixtool_report_only_" + std::to_string(::getpid());
  auto r = run_mixtool({"report", "examples/lab-project", "-o", out, "--only", "ruting"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: unknown report section 'ruting' (studies: rutting, its, cracking-means, cracking, "
                 "volumetrics, aggregate, compaction, stiffness); did you mean 'rutting'?\n");
  CHECK(::access(out.c_str(), F_OK) != 0);
  // A project whose one study fails: marked, the report still written, exit 1.
  const std::string dir = out + "_project";
  std::system(("mkdir -p " + dir + " && cp examples/lab-project/rut_depth.csv " + dir).c_str());
  {
    std::ofstream f(dir + "/mixtool.toml");
    f << "[report]\ntitle = \"t\"\n[[study]]\nid = \"ok\"\nkind = \"anova\"\ndata = \"rut_depth.csv\"\n"
         "[[study]]\nid = \"bad\"\nkind = \"anova\"\ndata = \"rut_depth.csv\"\nresponses = [\"rut_mm\"]\n";
  }
  r = run_mixtool({"report", dir + "/mixtool.toml", "--no-png"});  // 2 strata x (groups, ANOVA) + summary, md, html
  CHECK(r.code == 1);
  CHECK(r.out == "ok             ok\nbad            FAILED: " + dir + "/mixtool.toml:11: key 'responses': no column "
                 "'rut_mm' in rut_depth.csv (columns: mix, temperature_C, replicate, rut_depth_mm)\nwrote 7 files under " +
                 dir + "/report/ (index.html, report.md)\n");
  CHECK(r.err == "mixtool: error: 1 of 2 report sections failed (marked in the report)\n");
  std::system(("rm -rf " + dir).c_str());
}

TEST_CASE("anova on a shipped raw-replicate file needs no options", "[cli][report]") {
  const auto r = run_mixtool({"anova", "examples/lab-project/rut_depth.csv", "--format", "csv"});
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  // R: anova(lm(rut_depth_mm ~ mix, subset(read.csv("rut_depth.csv"), temperature_C == 45)))
  CHECK_THAT(r.out, Catch::Contains("anova,rut_depth_mm,45,,,,,Between Groups,20.50081875,3,"));
}
