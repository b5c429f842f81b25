// Labels from the input cannot run a command through gnuplot (issue 20, defect 0):
// every command that draws, fed labels holding shell and gnuplot syntax, writes no
// stray file and shows each label as written (XML-escaped in the SVG).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"
#include "mix/io/figure.hpp"

namespace {

namespace fs = std::filesystem;

// A label that would run `touch PWNED_<tag>` through every route into a shell or a
// gnuplot command: backquotes, $( ), system() outside and inside both kinds of quotes;
// with @, enhanced-text markup and a backslash to be shown as written.
std::string nasty(const std::string& tag) {
  return "L`touch PWNED_" + tag + "a`$(touch PWNED_" + tag + "b) '.system('touch PWNED_" + tag +
         "c').' \".system(\"touch PWNED_" + tag + "d\").\" @x_{y}^2 & \\ $HOME";
}

// The field as a CSV cell.
std::string csv_cell(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string xml(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '&' ? std::string("&amp;") : c == '<' ? std::string("&lt;") : std::string(1, c);
  return out;
}

// The text of one SVG element.
std::string element(const std::string& s) {
  std::string out(">");
  out += xml(s);
  out += '<';
  return out;
}

std::string slurp(const fs::path& p) { return cli_slurp(p.string()); }

// `source` with the label of the rows starting "PREFIX," replaced by `label`, written to `to`.
void relabel(const fs::path& source, const std::string& prefix, const std::string& label, const fs::path& to) {
  std::ifstream in(source);
  std::string line, csv;
  while (std::getline(in, line)) {
    if (line.rfind(prefix + ",", 0) == 0) line = csv_cell(label) + line.substr(prefix.size());
    csv += line + "\n";
  }
  in.close();
  std::ofstream(to) << csv;
}

// No PWNED file anywhere the commands could have run one: the output directory, the
// source root (the CLI's working directory) and /tmp.
void check_nothing_ran(const fs::path& dir) {
  auto check = [](const fs::path& p) {
    INFO(p.string());
    CHECK(p.filename().string().rfind("PWNED", 0) != 0);
  };
  for (const auto& e : fs::recursive_directory_iterator(dir)) check(e.path());
  for (const fs::path& d : {fs::path(MIX_SOURCE_DIR), fs::temp_directory_path()})
    for (const auto& e : fs::directory_iterator(d)) check(e.path());
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mixtool_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("compaction: a specimen label and a file name holding shell syntax stay text", "[cli][figure]") {
  if (!mix::io::gnuplot_available()) return;
  const fs::path dir = fresh_dir("labels_compaction");
  const std::string id = nasty("c");
  const std::string two_lines = "S`touch PWNED_cn`\nline two";
  std::string csv = "specimen,N,height_mm\n";
  const double h[] = {130.0, 129.5, 129.1, 128.8, 128.6, 128.6, 128.5, 128.5, 128.4, 128.4, 128.4, 128.3};
  for (int i = 0; i < 12; ++i) csv += csv_cell(id) + "," + std::to_string(i + 1) + "," + std::to_string(h[i]) + "\n";
  for (int i = 0; i < 12; ++i) csv += csv_cell(two_lines) + "," + std::to_string(i + 1) + "," + std::to_string(h[i] + 1) + "\n";
  // The default figure is named after the input file.
  const fs::path input = dir / "c'`touch PWNED_cf`$(touch PWNED_cg).csv";
  std::ofstream(input) << csv;
  const auto r = run_mixtool({"compaction", input.string(), "--gmm", "2.5", "--mass-g", "4500", "-o",
                              (dir / "out.txt").string()});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const fs::path svg = dir / "c'`touch PWNED_cf`$(touch PWNED_cg)_compaction.svg";
  REQUIRE(fs::exists(svg));
  const std::string text = slurp(svg);
  CHECK(text.find(element(id)) != std::string::npos);
  CHECK(text.find(">S`touch PWNED_cn`<") != std::string::npos);
  CHECK(text.find(">line two<") != std::string::npos);
  check_nothing_ran(dir);
  fs::remove_all(dir);
}

TEST_CASE("gradation: a gradation name holding shell syntax stays text", "[cli][figure]") {
  if (!mix::io::gnuplot_available()) return;
  const fs::path dir = fresh_dir("labels_gradation");
  const std::string name = nasty("g");
  const fs::path input = dir / "g.csv";
  relabel(fs::path(MIX_SOURCE_DIR) / "datasets" / "sp5_gradations.csv", "rep_sp5", name, input);
  const fs::path stem = dir / "chart'`touch PWNED_gf`";
  const auto r = run_mixtool({"gradation", input.string(), "--figure", stem.string()});
  INFO(r.err);
  REQUIRE(r.code == 0);
  const std::string text = slurp(stem.string() + ".svg");
  CHECK(text.find(element(name)) != std::string::npos);
  // The program's own markup is still drawn (the superscript of the axis label).
  CHECK(text.find(">0.45<") != std::string::npos);
  check_nothing_ran(dir);
  fs::remove_all(dir);
}

TEST_CASE("mastercurve: a mix name holding shell syntax stays text", "[cli][figure]") {
  if (!mix::io::gnuplot_available()) return;
  const fs::path dir = fresh_dir("labels_mastercurve");
  const std::string name = nasty("m");
  const fs::path input = dir / "e.csv";
  relabel(fs::path(MIX_SOURCE_DIR) / "datasets" / "estar_diametral.csv", "B34", name, input);
  const auto r = run_mixtool({"mastercurve", input.string(), "--tref", "6", "--mix", "A44," + name, "--figures",
                              (dir / "figs").string(), "--save", (dir / "fit.json").string()});
  INFO(r.err);
  REQUIRE(r.code == 0);
  // The overlay's key names the mix; each mix's own figure has it in the title.
  const std::string overlay = slurp(dir / "figs" / "mastercurve_all.svg");
  CHECK(overlay.find(element(name)) != std::string::npos);
  check_nothing_ran(dir);
  fs::remove_all(dir);
}

TEST_CASE("report: a mix label in a dataset holding shell syntax stays text", "[cli][figure][report]") {
  if (!mix::io::gnuplot_available()) return;
  const fs::path dir = fresh_dir("labels_report");
  fs::copy(fs::path(MIX_SOURCE_DIR) / "datasets", dir / "datasets");
  const std::string name = nasty("r");
  relabel(fs::path(MIX_SOURCE_DIR) / "datasets" / "estar_diametral.csv", "B34", name,
          dir / "datasets" / "estar_diametral.csv");
  const auto r = run_mixtool({"report", (dir / "datasets").string(), "-o", (dir / "out").string(), "--only",
                              "mastercurves", "--no-png"});
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const std::string overlay = slurp(dir / "out" / "figures" / "mastercurve_overlay.svg");
  CHECK(overlay.find(element(name)) != std::string::npos);
  // The mix's own figure is named after it, with the file-name characters replaced.
  std::set<std::string> figures;
  for (const auto& e : fs::directory_iterator(dir / "out" / "figures")) figures.insert(e.path().filename().string());
  for (const auto& f : figures) {
    INFO(f);
    CHECK(std::regex_match(f, std::regex("[A-Za-z0-9_.-]+")));
  }
  check_nothing_ran(dir);
  fs::remove_all(dir);
}
