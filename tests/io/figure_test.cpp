// Figure output conventions shared by every subcommand (mix/io/figure.hpp).
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "mix/error.hpp"
#include "mix/io/figure.hpp"

using mix::io::figure_formats;

TEST_CASE("figure formats: svg, png and pdf, as a comma list", "[figure]") {
  CHECK(figure_formats("svg") == std::vector<std::string>{"svg"});
  CHECK(figure_formats("svg, png,pdf") == std::vector<std::string>{"svg", "png", "pdf"});
  CHECK_THROWS_WITH(figure_formats("bogus"), "figure format 'bogus' is not svg, png or pdf");
  CHECK_THROWS_WITH(figure_formats("png,jpg"), "figure format 'jpg' is not svg, png or pdf");
  CHECK_THROWS_WITH(figure_formats(""), "figure format '' is not svg, png or pdf");
  CHECK_THROWS_WITH(figure_formats("svg,"), "figure format '' is not svg, png or pdf");
  CHECK_THROWS_AS(figure_formats("SVG"), mix::InputError);
}

TEST_CASE("write_figure refuses an unknown format before writing anything", "[figure]") {
  mix::io::Figure fig;
  CHECK_THROWS_WITH(mix::io::write_figure(fig, "/nonexistent-dir-for-test/fig", {"gif"}),
                    "figure format 'gif' is not svg, png or pdf");
}

// ---- labels from the input are inert and shown as written (issue 20, defect 0) ----

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <set>
#include <sstream>

namespace {

namespace fs = std::filesystem;

// Labels a contractor's CSV could carry: shell substitutions, gnuplot's own string
// operators, enhanced-text markup, both quotes, backslashes and a line break.
const std::vector<std::string> kNasty = {
    "S`touch PWNED_a`",
    "$(touch PWNED_b) $HOME ${x}",
    "@x ^2 _3 {a} &b ~c <d>",
    "both \"double\" and 'single' quotes",
    "back\\slash \\n \\\\ \\101 \\",
    "system(\"touch PWNED_c\")",
    "'.system('touch PWNED_d').'",
    "\".system(\"touch PWNED_e\").\"",
};
const std::string kTwoLines = "line one `touch PWNED_f`\nline two";

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Text as gnuplot's SVG terminal writes it (& and < escaped).
std::string xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else out += c;
  }
  return out;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// gnuplot SCRIPT in DIR, without a shell.
int gnuplot_in(const fs::path& dir, const std::string& script) {
  pid_t pid = fork();
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("figure text from the input cannot run a command and is shown as written", "[figure]") {
  if (!mix::io::gnuplot_available()) return;
  const fs::path dir = fs::temp_directory_path() / ("mixtool_figure_labels_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  mix::io::Figure fig;
  fig.title = kNasty[0];
  fig.xlabel = kNasty[1];
  fig.ylabel = kTwoLines;
  for (std::size_t i = 0; i < kNasty.size(); ++i) fig.xtics.emplace_back(double(i + 1), kNasty[i]);
  for (std::size_t i = 0; i < kNasty.size(); ++i) {
    mix::io::Series s;
    s.title = kNasty[i];
    s.x = {double(i + 1)};
    s.y = {double(i + 1)};
    s.color = "#1f77b4";
    fig.series.push_back(s);
  }
  mix::io::Series labels;
  labels.style = "labels";
  for (std::size_t i = 0; i < kNasty.size(); ++i) {
    labels.x.push_back(double(i + 1));
    labels.y.push_back(0.5 + double(i));
    labels.labels.push_back(kNasty[i]);
  }
  fig.series.push_back(labels);
  // The file name is text from the input too (compaction names the figure after the CSV).
  const std::string stem = "fig'`touch PWNED_g`$(touch PWNED_h)\"";
  const auto files = mix::io::write_figure(fig, dir / stem, {"svg"});
  const std::set<std::string> expected{stem + ".dat", stem + ".gp", stem + ".svg"};
  CHECK(listing(dir) == expected);
  const std::string svg = slurp(dir / (stem + ".svg"));
  for (const auto& label : kNasty) {
    INFO(label);
    // the title, a tic label, a key entry and a per-point label
    std::size_t count = 0;
    for (auto at = svg.find(xml(label)); at != std::string::npos; at = svg.find(xml(label), at + 1)) ++count;
    CHECK(count >= 3);
  }
  CHECK(svg.find(">line one `touch PWNED_f`<") != std::string::npos);
  // Still XML: every & starts an entity.
  for (auto at = svg.find('&'); at != std::string::npos; at = svg.find('&', at + 1)) {
    const std::string rest = svg.substr(at, 6);
    CHECK((rest.rfind("&amp;", 0) == 0 || rest.rfind("&lt;", 0) == 0 || rest.rfind("&gt;", 0) == 0 ||
           rest.rfind("&quot;", 0) == 0 || rest.rfind("&#", 0) == 0));
  }
  CHECK(svg.find(">line two<") != std::string::npos);
  // The saved script, re-run as a user would, is just as inert.
  fs::remove(dir / (stem + ".svg"));
  fs::copy_file(dir / (stem + ".gp"), dir / "again.gp");
  CHECK(gnuplot_in(dir, "again.gp") == 0);
  CHECK(listing(dir) == std::set<std::string>{stem + ".dat", stem + ".gp", stem + ".svg", "again.gp"});
  CHECK(slurp(dir / (stem + ".svg")) == svg);
  if (std::getenv("MIX_KEEP_FIGURE_TEST") == nullptr) fs::remove_all(dir);
}

TEST_CASE("figure file names with control characters are refused before anything is run", "[figure]") {
  mix::io::Figure fig;
  const fs::path dir = fs::temp_directory_path() / ("mixtool_figure_ctl_" + std::to_string(getpid()));
  fs::remove_all(dir);
  CHECK_THROWS_WITH(mix::io::write_figure(fig, dir / "a\nsystem('touch x')", {"svg"}),
                    Catch::Contains("a\\nsystem('touch x')") && Catch::Contains("control characters"));
  fs::remove_all(dir);
}

TEST_CASE("gnuplot script: every label is a single-quoted string", "[figure]") {
  mix::io::Figure fig;
  fig.title = "a`b`";
  fig.xlabel = "it's";
  fig.ylabel = "x_y^2\nz";
  const std::string g = mix::io::gnuplot_script(fig, "d.dat", "d.svg");
  CHECK(g.find("set title 'a`b`'\n") != std::string::npos);
  CHECK(g.find("set xlabel 'it'.\"'\".'s'\n") != std::string::npos);
  CHECK(g.find("set ylabel 'x\\_y\\^2'.\"\\n\".'z'\n") != std::string::npos);
  fig.xlabel = "a&b_c";
  CHECK(mix::io::gnuplot_script(fig, "d.dat", "d.svg").find("set xlabel 'a&b_c' noenhanced\n") != std::string::npos);
  CHECK(g.find("plot") != std::string::npos);
}
