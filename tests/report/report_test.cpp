// mixtool report from the shipped datasets: every figure is a valid SVG/PNG with
// the expected number of plotted series, every table parses back as CSV with its
// rows, and the HTML is self-contained.
#include <catch2/catch.hpp>

#include <filesystem>
#include <cstdlib>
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

namespace {

mix::report::Block table_block(mix::io::TextTable t, const std::string& id) {
  mix::report::Block b;
  b.kind = mix::report::Block::Kind::table;
  b.id = id;
  b.text = t.title;
  b.table = std::move(t);
  return b;
}

}  // namespace

TEST_CASE("the HTML and Markdown display rules", "[report][html]") {
  using mix::io::Cell;
  mix::report::Report r;
  r.provenance.generator = "mixtool 9.9.9 (commit abc1234)";
  r.provenance.date = "2026-12-24 03:40 UTC";
  r.provenance.inputs.push_back({"datasets/x.csv", 3, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"});
  r.provenance.project_name = "mixtool.toml";
  r.provenance.project_text = "[report]\ntitle = \"<Lab> & co\"\n";
  mix::report::Section s;
  s.id = "statistics";
  s.title = "Statistics at -12 C";
  mix::report::Block h;
  h.kind = mix::report::Block::Kind::heading;
  h.text = "BBR at -24 C";
  s.blocks.push_back(h);
  mix::io::TextTable anova;
  anova.title = "ANOVA";
  anova.header = {"Source", "SS", "P-value", "Temperature, C", "TDI", "Inertial number", "a2, 1/C2"};
  anova.rows.push_back({"Between", Cell::sig(123456.7, 5), Cell::sci(1.41e-3, 2), Cell::integer(-12), Cell::fixed(12.5, 1),
                        Cell::sci(1.23e-4, 1), "x"});
  anova.rows.push_back({"Within", Cell::sig(0.012345, 5), Cell::sci(2.0e-9, 2), Cell::integer(0), Cell::fixed(NAN, 1),
                        Cell::sci(9.96e-7, 1), "y"});
  s.blocks.push_back(table_block(anova, "anova_x"));
  // A correlation matrix: row labels are the column names.
  mix::io::TextTable m;
  m.title = "Pearson r";
  m.header = {"variable", "vma_pct", "air_voids_pct", "gmb"};
  m.rows.push_back({"vma_pct", Cell::fixed(1, 2), "", ""});
  m.rows.push_back({"air_voids_pct", Cell::fixed(-0.5, 2), Cell::fixed(1, 2), ""});
  m.rows.push_back({"gmb", Cell::fixed(0.25, 2), Cell::missing(), Cell::fixed(1, 2)});
  s.blocks.push_back(table_block(m, "correlation_x"));
  r.sections.push_back(s);

  const std::string html = mix::report::render_html(r);
  // Numbered tables, a contents list with the subsection, the provenance and appendices.
  CHECK_THAT(html, Catch::Contains("<b>Table 1.</b> ANOVA"));
  CHECK_THAT(html, Catch::Contains("<b>Table 2.</b> Pearson r"));
  CHECK_THAT(html, Catch::Contains("<a href=\"#statistics-0\">BBR at -24 °C</a>"));
  CHECK_THAT(html, Catch::Contains("mixtool 9.9.9 (commit abc1234)"));
  CHECK_THAT(html, Catch::Contains("2026-12-24 03:40 UTC"));
  CHECK_THAT(html, Catch::Contains("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
  CHECK_THAT(html, Catch::Contains("title = &quot;&lt;Lab&gt; &amp; co&quot;"));
  CHECK_THAT(html, Catch::Contains("@page{size:A4"));
  CHECK_THAT(html, Catch::Contains("thead{display:table-header-group}"));
  // Degrees, one precision per column (SS: 6 decimals for 0.012345, so 123456.700000),
  // p-values as 0.0014 and < 0.0001, field names as labels, the missing-value dash.
  CHECK_THAT(html, Catch::Contains("Statistics at −12 °C") || Catch::Contains("Statistics at -12 °C"));
  CHECK_THAT(html, Catch::Contains("<th>Temperature, °C</th>"));
  CHECK_THAT(html, Catch::Contains("<th>a2, 1/°C²</th>"));
  CHECK_THAT(html, Catch::Contains(">123456.700000<"));
  CHECK_THAT(html, Catch::Contains(">0.012345<"));
  CHECK_THAT(html, Catch::Contains(">0.0014<"));
  CHECK_THAT(html, Catch::Contains(">&lt; 0.0001<"));
  CHECK_THAT(html, Catch::Contains(">−12<"));
  CHECK_THAT(html, Catch::Contains(">1.2 × 10⁻⁴<"));
  CHECK_THAT(html, Catch::Contains(">1.0 × 10⁻⁶<"));  // 9.96E-07 rounds up a decade
  CHECK(html.find("e+05") == std::string::npos);
  CHECK(html.find("E-03") == std::string::npos);
  CHECK(html.find("NaN") == std::string::npos);
  CHECK_THAT(html, Catch::Contains("<td class=\"num missing\">—</td>"));
  CHECK_THAT(html, Catch::Contains("— no value:"));
  CHECK_THAT(html, Catch::Contains("<td>1 VMA, %</td>"));
  CHECK_THAT(html, Catch::Contains("<td>2 Air voids, %</td>"));
  CHECK_THAT(html, Catch::Contains("<th>Variable</th><th>1</th><th>2</th><th>3</th>"));

  const std::string md = mix::report::render_markdown(r);
  CHECK_THAT(md, Catch::Contains("**Table 1.** ANOVA"));
  CHECK_THAT(md, Catch::Contains("| Temperature, °C |"));
  CHECK_THAT(md, Catch::Contains("| 1 VMA, % |"));
  CHECK_THAT(md, Catch::Contains("## Appendix A: inputs"));
  CHECK_THAT(md, Catch::Contains("## Appendix B: project file mixtool.toml"));
  CHECK(md.find("NaN") == std::string::npos);
  CHECK(md.find("e+05") == std::string::npos);

  r.provenance.paper = "letter";
  CHECK_THAT(mix::report::render_html(r), Catch::Contains("@page{size:letter"));
}

TEST_CASE("the report's provenance: every dataset read with its SHA-256, and the project file", "[report]") {
  const fs::path dir = fs::temp_directory_path() / ("mixtool_report_prov_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A project file stand-in: its text is shown, its digest listed ("abc", FIPS 180-4).
  { std::ofstream(dir / "lab.toml", std::ios::binary) << "abc"; }
  mix::report::ReportOptions o;
  o.datasets = fs::path(MIX_SOURCE_DIR) / "datasets";
  o.out = dir / "out";
  o.only = {"mastercurves"};
  o.png = false;
  o.generator = "mixtool test";
  o.date = "2026-12-24 00:00 UTC";
  o.project_file = dir / "lab.toml";
  const auto report = mix::report::build_report(o);
  REQUIRE(report.ok());
  const auto& pv = report.provenance;
  CHECK(pv.generator == "mixtool test");
  REQUIRE(pv.inputs.size() == 2);
  CHECK(pv.inputs[0].path == o.datasets / "estar_diametral.csv");
  CHECK(pv.inputs[0].bytes == fs::file_size(o.datasets / "estar_diametral.csv"));
  CHECK(pv.inputs[0].sha256.size() == 64);
  CHECK(pv.inputs[1].sha256 == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(pv.project_name == "lab.toml");
  CHECK(pv.project_text == "abc");
  const std::string html = slurp(o.out / "index.html");
  CHECK_THAT(html, Catch::Contains("Appendix B: project file lab.toml"));
  CHECK_THAT(html, Catch::Contains(pv.inputs[0].sha256));
  fs::remove_all(dir);
}

TEST_CASE("the workbook: one sheet per table", "[report][xlsx]") {
  if (!mix::report::xlsx_available()) {
    mix::report::Report r;
    CHECK_THROWS_WITH(mix::report::write_xlsx(r, "x.xlsx"), Catch::Contains("without libxlsxwriter"));
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("mixtool_report_xlsx_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  mix::report::ReportOptions o;
  o.datasets = fs::path(MIX_SOURCE_DIR) / "datasets";
  o.out = dir;
  o.only = {"mastercurves"};
  o.png = false;
  const auto report = mix::report::build_report(o);
  mix::report::write_xlsx(report, dir / "report.xlsx");
  const std::string zip = slurp(dir / "report.xlsx");
  REQUIRE(zip.size() > 4);
  CHECK(zip.compare(0, 2, "PK") == 0);
  std::size_t tables = 0;
  for (const auto& s : report.sections)
    for (const auto& b : s.blocks) tables += b.kind == mix::report::Block::Kind::table;
  // Zip member names are stored uncompressed (local header + central directory).
  std::set<std::string> sheets;
  const std::regex sheet_re("xl/worksheets/sheet([0-9]+)\\.xml");
  for (auto it = std::sregex_iterator(zip.begin(), zip.end(), sheet_re); it != std::sregex_iterator(); ++it)
    sheets.insert((*it)[1]);
  CHECK(sheets.size() == tables + 1);
  CHECK_FALSE(fs::exists(dir / ".report.xlsx.partial"));
  fs::remove_all(dir);
}

TEST_CASE("--pdf without Chromium: one line saying so, nothing written", "[report][pdf]") {
  const fs::path dir = fs::temp_directory_path() / ("mixtool_report_nochrome_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "bin");
  { std::ofstream(dir / "index.html") << "<!DOCTYPE html><title>x</title>"; }
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  ::setenv("PATH", (dir / "bin").c_str(), 1);
  CHECK(mix::report::find_chromium().empty());
  std::string message;
  const bool ok = mix::report::print_pdf(dir / "index.html", dir / "report.pdf", message);
  ::setenv("PATH", saved.c_str(), 1);
  CHECK_FALSE(ok);
  CHECK_THAT(message, Catch::Contains("Chromium is not installed"));
  CHECK(message.find('\n') == std::string::npos);
  CHECK_FALSE(fs::exists(dir / "report.pdf"));
  fs::remove_all(dir);
}
