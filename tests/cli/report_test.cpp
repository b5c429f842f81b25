// mixtool report end to end: bad arguments (the full report runs in the README's set-up
// command; its sections are tested in tests/report/report_test.cpp).
#include <catch2/catch.hpp>

#include <string>

#include "cli/cli_run.hpp"

TEST_CASE("report: a datasets path that is not a directory is an I/O error", "[cli][report]") {
  for (const std::string path : {"/nonexistent-datasets", "README.md"}) {
    const auto r = run_mixtool({"report", path, "-o", "/tmp/mixtool_report_unused"});
    CHECK(r.code == 4);
    CHECK(r.err == "mixtool: error: " + path + ": not a directory of dataset CSV files\n");
    CHECK(r.out.empty());
  }
  const auto r = run_mixtool({"report", "datasets", "--format", "pdf", "-o", "/tmp/mixtool_report_unused"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: --format for report takes md and/or html, not 'pdf'\n");
}
