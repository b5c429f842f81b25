// mixtool report from the shipped datasets: every figure is a valid SVG/PNG with
// the expected number of plotted series, every table parses back as CSV with its
// rows, and the HTML is self-contained.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <unistd.h>

#include "mix/io/csv.hpp"
#include "mix/report/report.hpp"

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

void check_report(const mix::report::Report& report) {
  std::size_t figures = 0, tables = 0;
  for (const auto& s : report.sections) {
    INFO("section " << s.id << (s.failed ? ": FAILED " + s.error : ""));
    CHECK_FALSE(s.failed);
    for (const auto& b : s.blocks) {
      if (b.kind == mix::report::Block::Kind::figure) {
        ++figures;
        const std::string svg = slurp(b.svg);
        INFO("figure " << b.svg);
        CHECK(svg.find("<svg") != std::string::npos);
        CHECK(svg.find("</svg>") != std::string::npos);
        // gnuplot's SVG groups each plotted series as gnuplot_plot_N (an opaque
        // key draws the groups twice, so count the distinct ids).
        std::set<std::string> ids;
        const std::regex id_re("id=\"gnuplot_plot_([0-9]+)\"");
        for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id_re); it != std::sregex_iterator(); ++it)
          ids.insert((*it)[1]);
        CHECK(ids.size() == b.series);
        const std::string png = slurp(b.png);
        REQUIRE(png.size() > 8);
        CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
        CHECK(fs::exists(fs::path(b.svg).replace_extension(".gp")));
        CHECK(fs::exists(fs::path(b.svg).replace_extension(".dat")));
      } else if (b.kind == mix::report::Block::Kind::table) {
        ++tables;
      }
    }
  }
  CHECK(figures > 0);
  CHECK(tables > 0);
}

}  // namespace

TEST_CASE("report statistics and master-curve sections from the shipped datasets", "[report]") {
  mix::report::ReportOptions o;
  o.datasets = fs::path(MIX_SOURCE_DIR) / "datasets";
  o.out = fs::temp_directory_path() / ("mixtool_report_test_" + std::to_string(::getpid()));
  fs::remove_all(o.out);
  o.only = {"statistics", "mastercurves"};
  const auto report = mix::report::build_report(o);
  REQUIRE(report.sections.size() == 2);
  check_report(report);
  // Every table parses back as CSV with the rows it showed.
  std::size_t checked = 0;
  for (const auto& s : report.sections)
    for (const auto& b : s.blocks)
      if (b.kind == mix::report::Block::Kind::table) {
        const auto t = mix::io::read_csv_file((o.out / "tables" / (b.id + ".csv")).string());
        CHECK(t.rows() == b.table.rows.size());
        CHECK(t.columns.size() == b.table.header.size());
        ++checked;
      }
  CHECK(checked >= 40);
  // The statistics section reproduces the published ANOVA tables it can.
  const auto summary = mix::io::read_csv_file((o.out / "tables" / "anova_summary.csv").string());
  // BBR stiffness, m, strength, strain at 3 temperatures; IDT S(60 s), S(500 s);
  // SCB Gf and KIc at -21 and -12 C.
  CHECK(summary.rows() == 3 * 4 + 2 + 2 * 2);
  // Self-contained HTML: figures inlined as data URIs, no external references.
  const std::string html = slurp(o.out / "index.html");
  CHECK(count(html, "src=\"data:image/svg+xml;base64,") > 20);
  CHECK(html.find("src=\"http") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  const std::string md = slurp(o.out / "report.md");
  CHECK(md.find("## Statistics") != std::string::npos);
  CHECK(md.find("Dynamic modulus master curves") != std::string::npos);
  fs::remove_all(o.out);
}

TEST_CASE("a missing dataset fails its section only, naming the file", "[report]") {
  const fs::path dir = fs::temp_directory_path() / ("mixtool_report_missing_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "data");
  // Only the master-curve dataset is present.
  fs::copy_file(fs::path(MIX_SOURCE_DIR) / "datasets" / "estar_diametral.csv", dir / "data" / "estar_diametral.csv");
  mix::report::ReportOptions o;
  o.datasets = dir / "data";
  o.out = dir / "out";
  o.only = {"statistics", "mastercurves"};
  o.png = false;
  const auto report = mix::report::build_report(o);
  REQUIRE(report.sections.size() == 2);
  CHECK(report.sections[0].failed);
  CHECK_THAT(report.sections[0].error, Catch::Contains("dataset file not found"));
  CHECK_FALSE(report.sections[1].failed);
  CHECK_FALSE(report.ok());
  CHECK(fs::exists(o.out / "index.html"));
  CHECK_THAT(slurp(o.out / "index.html"), Catch::Contains("This section failed"));
  fs::remove_all(dir);
}

TEST_CASE("unknown report sections are rejected", "[report]") {
  mix::report::ReportOptions o;
  o.out = fs::temp_directory_path() / "mixtool_report_unknown";
  o.only = {"statistics", "nonsense"};
  CHECK_THROWS_WITH(mix::report::build_report(o), Catch::Contains("unknown report section 'nonsense'"));
}
