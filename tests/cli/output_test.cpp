// Errors through the CLI (issue 20, defect 4): every error is one line whatever the
// labels quoted into it hold.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"

namespace {

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("errors quoting a label with a line break stay on one line", "[cli][errors]") {
  // anova and tukey: a group of one observation, its label holding a line break.
  const auto file = cli_temp_file("g,y\nA,1\nA,2\n\"B\nline two\",3\n");
  for (const char* command : {"anova", "tukey"}) {
    INFO(command);
    const auto r = run_mixtool({command, file});
    CHECK(r.code == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains("group 'B\\nline two' has a single observation"));
  }
  // blend: the stockpiles listed in the message.
  std::ifstream in(std::string(MIX_SOURCE_DIR) + "/datasets/stockpile_gradations.csv");
  std::string line, csv;
  while (std::getline(in, line)) {
    if (line.rfind("half_inch_ca,", 0) == 0) line = "\"half\ninch\r\x01\"" + line.substr(12);
    csv += line + "\n";
  }
  const auto stockpiles = cli_temp_file(csv);
  const auto r = run_mixtool({"blend", stockpiles, "--target", "datasets/indiana_sp5_mix_design.csv", "--bounds",
                              "nosuch:0:10"});
  CHECK(r.code == 2);
  CHECK(lines(r.err) == 1);
  CHECK_THAT(r.err, Catch::Contains("half\\ninch\\r\\x01"));
}
