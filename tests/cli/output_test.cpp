// Output through the CLI (issue 20, defects 2 and 4; issue 19, item 4): a write that
// fails is exit 4 naming the path (files, standard output, the report's files) and
// never leaves a truncated file; every error is one line whatever the labels hold;
// without gnuplot only an explicit figure request fails.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

struct RunSpec {
  std::string stdout_path;         // stdout to this file instead of a capture (e.g. /dev/full)
  rlim_t file_size_limit = RLIM_INFINITY;
  std::string path_env;            // PATH for mixtool when not empty
};

CliResult run_spec(const std::vector<std::string>& args, const RunSpec& spec) {
  return run_mixtool(args, "", [&spec] {
    if (!spec.stdout_path.empty()) dup2(open(spec.stdout_path.c_str(), O_WRONLY), 1);
    if (spec.file_size_limit != RLIM_INFINITY) {
      std::signal(SIGXFSZ, SIG_IGN);
      rlimit lim{spec.file_size_limit, spec.file_size_limit};
      setrlimit(RLIMIT_FSIZE, &lim);
    }
    if (!spec.path_env.empty()) setenv("PATH", spec.path_env.c_str(), 1);
  });
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mixtool_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

const std::string kAnova = "g,y\nA,1\nA,2\nB,3\nB,5\nC,4\nC,7\n";

}  // namespace

TEST_CASE("-o /dev/full and > /dev/full are exit 4 naming what could not be written", "[cli][output]") {
  const auto file = cli_temp_file(kAnova);
  auto r = run_mixtool({"anova", file, "-o", "/dev/full"});
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: /dev/full: cannot write (No space left on device)\n");
  RunSpec full;
  full.stdout_path = "/dev/full";
  r = run_spec({"anova", file}, full);
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: standard output: cannot write (No space left on device)\n");
  // A command that prints its own lines (report's section list) is checked at exit.
  r = run_spec({"report", "datasets", "--only", "bogus"}, full);
  CHECK(r.code == 2);  // the first error stands
  r = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34", "--save", "/dev/full"});
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: /dev/full: cannot write (No space left on device)\n");
}

TEST_CASE("-o: a failed write leaves the previous file as it was", "[cli][output]") {
  const fs::path dir = fresh_dir("keep");
  const auto file = cli_temp_file(kAnova);
  const fs::path out = dir / "anova.txt";
  auto good = run_mixtool({"anova", file, "-o", out.string()});
  REQUIRE(good.code == 0);
  const std::string before = cli_slurp(out.string());
  REQUIRE(before.size() > 200);
  // ulimit -f: writes past 100 bytes fail as on a full disk.
  RunSpec spec;
  spec.file_size_limit = 100;
  const auto r = run_spec({"anova", file, "--format", "json", "-o", out.string()}, spec);
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: " + out.string() + ": cannot write (File too large)\n");
  CHECK(cli_slurp(out.string()) == before);
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  CHECK(entries == 1);  // no temporary left behind
  // A path under a regular file.
  const auto under = run_mixtool({"anova", file, "-o", (out / "x.txt").string()});
  CHECK(under.code == 4);
  CHECK(under.err == "mixtool: error: " + (out / "x.txt").string() + ": cannot write (Not a directory)\n");
  fs::remove_all(dir);
}

TEST_CASE("report: unwritable files are exit 4; a failed section leaves none of its files", "[cli][output][report]") {
  const fs::path dir = fresh_dir("report");
  const fs::path out = dir / "out";
  // An unknown section creates nothing.
  auto bogus = run_mixtool({"report", "datasets", "-o", out.string(), "--only", "bogus"});
  CHECK(bogus.code == 2);
  CHECK(lines(bogus.err) == 1);
  CHECK_FALSE(fs::exists(out));
  const std::vector<std::string> run{"report", "datasets", "-o", out.string(), "--only", "mastercurves", "--no-png"};
  auto first = run_mixtool(run);
  INFO(first.out << first.err);
  REQUIRE(first.code == 0);
  REQUIRE(fs::exists(out / "tables" / "mastercurve_parameters.csv"));
  // A re-run removes the section's files it did not write and keeps other sections' files.
  std::ofstream(out / "tables" / "mastercurve_from_an_old_run.csv") << "x\n";
  std::ofstream(out / "tables" / "anova_other_section.csv") << "x\n";
  REQUIRE(run_mixtool(run).code == 0);
  CHECK_FALSE(fs::exists(out / "tables" / "mastercurve_from_an_old_run.csv"));
  CHECK(fs::exists(out / "tables" / "anova_other_section.csv"));
  // A table that cannot be written (its name taken by a directory: fails for root too).
  fs::remove(out / "tables" / "mastercurve_parameters.csv");
  fs::create_directory(out / "tables" / "mastercurve_parameters.csv");
  auto failed = run_mixtool(run);
  CHECK(failed.code == 4);
  CHECK(lines(failed.err) == 1);
  CHECK_THAT(failed.err, Catch::StartsWith("mixtool: error: 1 of 1 report sections failed; mastercurves: " +
                                           (out / "tables" / "mastercurve_parameters.csv").string() +
                                           ": cannot write (Is a directory)"));
  CHECK_THAT(failed.out, Catch::Contains("mastercurves   FAILED: "));
  for (const char* sub : {"tables", "figures"})
    for (const auto& e : fs::directory_iterator(out / sub)) {
      INFO(e.path().string());
      CHECK((!e.is_regular_file() || e.path().filename().string().rfind("mastercurve_", 0) != 0));
    }
  CHECK(fs::exists(out / "tables" / "anova_other_section.csv"));
  fs::remove(out / "tables" / "mastercurve_parameters.csv");
  // The index that cannot be written.
  fs::remove(out / "index.html");
  fs::create_directory(out / "index.html");
  auto index = run_mixtool(run);
  CHECK(index.code == 4);
  CHECK(index.err == "mixtool: error: " + (out / "index.html").string() + ": cannot write (Is a directory)\n");
  fs::remove_all(dir);
}

TEST_CASE("errors quoting a label with a line break stay on one line", "[cli][errors]") {
  // anova --welch and tukey --method games-howell: a group of one observation (which
  // neither accepts), its label holding a line break.
  const auto file = cli_temp_file("g,y\nA,1\nA,2\n\"B\nline two\",3\n");
  for (const auto& args : {std::vector<std::string>{"anova", file, "--welch"},
                           std::vector<std::string>{"tukey", file, "--method", "games-howell"}}) {
    INFO(args[0]);
    const auto r = run_mixtool(args);
    CHECK(r.code == 2);
    CHECK(lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains("group 'B\\nline two' has 1 observation"));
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

TEST_CASE("without gnuplot: figures skipped with a note unless asked for (exit 4 naming gnuplot-nox)", "[cli][figure]") {
  const fs::path dir = fresh_dir("nognuplot");
  fs::create_directories(dir / "bin");  // a PATH without gnuplot (mixtool needs nothing else)
  RunSpec spec;
  spec.path_env = (dir / "bin").string();
  std::string rows = "specimen,N,height_mm\n";
  const double h[] = {130.0, 129.5, 129.1, 128.8, 128.6, 128.6, 128.5, 128.5, 128.4, 128.4, 128.4, 128.3};
  for (int i = 0; i < 12; ++i) rows += "A," + std::to_string(i + 1) + "," + std::to_string(h[i]) + "\n";
  const fs::path input = dir / "c.csv";
  std::ofstream(input) << rows;
  const std::vector<std::string> base{"compaction", input.string(), "--gmm", "2.5", "--mass-g", "4500"};
  // The figure is on by default: the results are printed and the figure skipped.
  auto args = base;
  args.insert(args.end(), {"-o", (dir / "out.txt").string()});
  auto r = run_spec(args, spec);
  CHECK(r.code == 0);
  CHECK(r.err == "mixtool: note: gnuplot not found on PATH: figure skipped (install the Debian package gnuplot-nox "
                 "to draw it)\n");
  CHECK_THAT(cli_slurp((dir / "out.txt").string()), Catch::Contains("Locking point"));
  CHECK_FALSE(fs::exists(dir / "c_compaction.gp"));
  CHECK_FALSE(fs::exists(dir / "c_compaction.svg"));
  args = base;
  args.insert(args.end(), {"--no-figure"});
  r = run_spec(args, spec);
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  // Asked for explicitly: exit 4 before anything is computed or written.
  const std::string message = ": gnuplot not found on PATH (install the Debian package gnuplot-nox)\n";
  args = base;
  args.insert(args.end(), {"--figure", (dir / "fig").string()});
  r = run_spec(args, spec);
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: --figure" + message);
  CHECK(r.out.empty());
  CHECK_FALSE(fs::exists(dir / "fig.dat"));
  args = base;
  args.insert(args.end(), {"--figure-format", "png"});
  r = run_spec(args, spec);
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: --figure-format" + message);
  r = run_spec({"gradation", "datasets/sp5_gradations.csv", "--figure", (dir / "g").string()}, spec);
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: --figure" + message);
  r = run_spec({"gradation", "datasets/sp5_gradations.csv"}, spec);
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  r = run_spec({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--figures", (dir / "m").string()}, spec);
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: --figures" + message);
  // The report: tables written, figures skipped and counted.
  r = run_spec({"report", "datasets", "-o", (dir / "report").string(), "--only", "mastercurves", "--no-png"}, spec);
  CHECK(r.code == 0);
  CHECK_THAT(r.err, Catch::Matches("mixtool: note: gnuplot not found on PATH: [0-9]+ figures skipped \\(install the "
                                   "Debian package gnuplot-nox to draw them\\)\n"));
  CHECK(fs::exists(dir / "report" / "tables" / "mastercurve_parameters.csv"));
  CHECK(fs::exists(dir / "report" / "index.html"));
  CHECK_FALSE(fs::exists(dir / "report" / "figures" / "mastercurve_overlay.svg"));
  fs::remove_all(dir);
}
