// The project file of `mixtool report` (mix/report/project.hpp): validation with
// file:line and the nearest key; and the example lab project's report end to end,
// against R on the same CSV files.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <unistd.h>

#include "mix/error.hpp"
#include "mix/io/csv.hpp"
#include "mix/report/project.hpp"
#include "mix/report/report.hpp"

namespace fs = std::filesystem;
using mix::report::parse_project;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_project(text, "lab/mixtool.toml");
  } catch (const mix::InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

const std::string header = "[report]\ntitle = \"T\"\n\n";  // 3 lines

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The example project copied to a scratch folder (its report is written there).
fs::path copy_lab(const std::string& name) {
  const fs::path d = temp_dir(name);
  for (const auto& e : fs::directory_iterator(fs::path(MIX_SOURCE_DIR) / "examples" / "lab-project"))
    if (e.is_regular_file()) fs::copy_file(e.path(), d / e.path().filename());
  return d;
}

const mix::report::Section& section(const mix::report::Report& r, const std::string& id) {
  for (const auto& s : r.sections)
    if (s.id == id) return s;
  FAIL("no section " << id);
  throw;
}

}  // namespace

TEST_CASE("project file: keys, types and kinds are checked with file:line", "[report][project]") {
  const std::string study = "[[study]]\nid = \"rut\"\nkind = \"anova\"\ndata = \"rut.csv\"\n";  // lines 4-7
  SECTION("a valid file") {
    const auto p = parse_project(header + study + "group = \"mix\"\nstrata = [\"temperature_C\"]\nalpha = 0.01\n",
                                 "lab/mixtool.toml");
    REQUIRE(p.studies.size() == 1);
    CHECK(p.title == "T");
    CHECK(p.dir == fs::path("lab"));
    const auto& s = p.studies[0];
    CHECK(s.line == 4);
    CHECK(p.text(s, "group") == "mix");
    CHECK(p.texts(s, "strata") == std::vector<std::string>{"temperature_C"});
    CHECK(*p.number(s, "alpha") == 0.01);
    CHECK(p.where(s, "alpha") == "lab/mixtool.toml:10: key 'alpha'");
  }
  SECTION("bytes that are not UTF-8 are refused with their line (found by fuzz_project)") {
    // toml11 3.7 read past the end of a literal string holding a malformed sequence.
    CHECK(error_of("'\xb3'") == "lab/mixtool.toml:1: not UTF-8 (byte 0xB3); save the project file as UTF-8 text");
    CHECK(error_of(header + study + "title = \"R\xe9" "sum\xe9\"\n") ==
          "lab/mixtool.toml:8: not UTF-8 (byte 0xE9); save the project file as UTF-8 text");
    CHECK_NOTHROW(parse_project(header + study + "title = \"R\xc3\xa9sum\xc3\xa9 \xe2\x80\x94 10 \xc2\xb0" "C\"\n",
                                "lab/mixtool.toml"));
  }
  SECTION("an unknown key names the line and the nearest key") {
    CHECK(error_of(header + study + "grup = \"mix\"\n") ==
          "lab/mixtool.toml:8: unknown key 'grup' in study 'rut' (kind anova); did you mean 'group'?");
    CHECK(error_of(header + study + "zzzzzz = 1\n") ==
          "lab/mixtool.toml:8: unknown key 'zzzzzz' in study 'rut' (kind anova) (valid keys: id, kind, title, notes, "
          "data, group, responses, strata, alpha, method, mean, sd, cv, n, sd_type)");
    CHECK(error_of("[reprot]\ntitle = \"x\"\n" + study) ==
          "lab/mixtool.toml:1: unknown key 'reprot' in the project file (top level); did you mean 'report'?");
    CHECK(error_of("[report]\ntitel = \"x\"\n" + study) ==
          "lab/mixtool.toml:2: unknown key 'titel' in [report]; did you mean 'title'?");
  }
  SECTION("a wrong type") {
    CHECK(error_of(header + study + "alpha = \"0.05\"\n") ==
          "lab/mixtool.toml:8: key 'alpha' of study 'rut': expected a number, not a text");
    CHECK(error_of(header + study + "strata = [1, 2]\n") ==
          "lab/mixtool.toml:8: key 'strata' of study 'rut': expected a list of texts, found an integer in it");
    CHECK(error_of(header + "[[study]]\nid = \"c\"\nkind = \"compaction\"\ndata = \"c.csv\"\nndesign = 100.5\n") ==
          "lab/mixtool.toml:8: key 'ndesign' of study 'c': expected an integer, not a number");
  }
  SECTION("kinds, ids and required keys") {
    CHECK(error_of(header + "[[study]]\nid = \"rut\"\nkind = \"anvoa\"\n") ==
          "lab/mixtool.toml:6: key 'kind': unknown study kind 'anvoa'; did you mean 'anova'?");
    CHECK(error_of(header + "[[study]]\nid = \"rut\"\nkind = \"anova\"\n") ==
          "lab/mixtool.toml:4: study 'rut' (kind anova) needs the key 'data'");
    CHECK(error_of(header + "[[study]]\nkind = \"anova\"\n") == "lab/mixtool.toml:4: [[study]] number 1 has no 'id' key");
    CHECK(error_of(header + "[[study]]\nid = \"a/b\"\nkind = \"anova\"\n") ==
          "lab/mixtool.toml:5: key 'id': 'a/b' must be 1 to 64 letters, digits, '-' or '_' (it names the study's files)");
    CHECK(error_of(header + study + study) == "lab/mixtool.toml:9: key 'id': study 'rut' is already defined at line 4");
    CHECK(error_of(header) == "lab/mixtool.toml: no [[study]] in the project file");
  }
  SECTION("TOML syntax errors are one line with the line number") {
    const std::string e = error_of(header + study + "group = \"mix\n");
    CHECK_THAT(e, Catch::StartsWith("lab/mixtool.toml:8: TOML syntax error: "));
    CHECK(e.find('\n') == std::string::npos);
    CHECK_THAT(error_of(header + study + "data = \"x.csv\"\n"), Catch::StartsWith("lab/mixtool.toml:8: TOML syntax error: "));
    CHECK(error_of("a = " + std::string(40, '[') + std::string(40, ']') + "\n") ==
          "lab/mixtool.toml:1: lists or tables nested deeper than 32 levels");
  }
  SECTION("nearest key") {
    using mix::report::nearest;
    CHECK(nearest("tref_c", {"tref_C", "model"}) == std::optional<std::string>("tref_C"));
    CHECK(nearest("respones", {"responses", "strata"}) == std::optional<std::string>("responses"));
    CHECK_FALSE(nearest("xyz", {"responses", "strata"}));
  }
}

TEST_CASE("the shipped project files parse", "[report][project]") {
  for (const char* f : {"datasets/mixtool.toml", "examples/lab-project/mixtool.toml"}) {
    INFO(f);
    const auto p = mix::report::read_project(fs::path(MIX_SOURCE_DIR) / f);
    CHECK(p.studies.size() >= 5);
  }
  CHECK_THROWS_WITH(mix::report::read_project(fs::path(MIX_SOURCE_DIR) / "tests"),
                    Catch::Contains("no project file mixtool.toml in this folder (write one with 'mixtool init"));
}

TEST_CASE("the example lab project's report, against R", "[report][project]") {
  const fs::path dir = copy_lab("mixtool_lab_report");
  mix::report::ReportOptions o;
  o.project = dir / "mixtool.toml";
  o.out = dir / "report";
  o.png = false;
  const auto report = mix::report::build_report(o);
  REQUIRE(report.sections.size() == 8);
  CHECK(report.ok());
  CHECK(report.laboratory == "Example Materials Laboratory");
  std::size_t tables = 0, figures = 0;
  for (const auto& s : report.sections) {
    INFO("study " << s.id << ": " << s.error);
    CHECK_FALSE(s.failed);
    CHECK_FALSE(s.findings.empty());
    for (const auto& b : s.blocks) {
      if (b.kind == mix::report::Block::Kind::table) {
        // Every table parses back as CSV with its rows and columns.
        const auto t = mix::io::read_csv_file((o.out / "tables" / (b.id + ".csv")).string());
        CHECK(t.rows() == b.table.rows.size());
        CHECK(t.columns.size() == b.table.header.size());
        CHECK(b.id.rfind(s.id + "_", 0) == 0);
        ++tables;
      } else if (b.kind == mix::report::Block::Kind::figure) {
        const std::string svg = slurp(b.svg);
        CHECK(svg.find("</svg>") != std::string::npos);
        std::set<std::string> ids;
        const std::regex id_re("id=\"gnuplot_plot_([0-9]+)\"");
        for (auto it = std::sregex_iterator(svg.begin(), svg.end(), id_re); it != std::sregex_iterator(); ++it)
          ids.insert((*it)[1]);
        CHECK(ids.size() == b.series);
        ++figures;
      }
    }
  }
  // rutting: 2 strata x (groups, ANOVA, letters, pairs) + summary; its: groups, ANOVA; cracking-means:
  // 2 responses x 4 + summary; cracking: matrix, pairs; volumetrics 1; compaction: criteria, indices;
  // aggregate: passing, properties, proportions, combined, blend check; stiffness: parameters, fit, shifts.
  CHECK(tables == 9 + 2 + 9 + 2 + 1 + 5 + 2 + 3);
  CHECK(figures == 4 + 4 + 1 + 1 + 1);  // letters and intervals per analysis; 0.45-power chart; compaction; stiffness

  // The job-mix blend 25/15/35/25 of stockpiles.csv, by hand: at 2.36 mm
  // 0.25*2.15 + 0.15*1.31 + 0.35*37.56 + 0.25*71.52 = 31.76 % passing; at 0.075 mm
  // 0.25*1.14 + 0.15*0.96 + 0.35*4.15 + 0.25*1.71 = 2.309 (M 323, 12.5 mm: 28-58 and 2-10, so it passes).
  const auto comb = mix::io::read_csv_file((o.out / "tables" / "aggregate_combined.csv").string());
  REQUIRE(comb.rows() == 10);
  CHECK(comb.column("Size, mm").value(4) == 2.36);
  CHECK(comb.column("given blend, %").value(4) == Approx(31.76).margin(1e-9));
  CHECK(comb.column("given blend, %").value(9) == Approx(2.309).margin(1e-9));
  const auto props = mix::io::read_csv_file((o.out / "tables" / "aggregate_proportions.csv").string());
  // The optimised blend keeps the bounds (half_inch_ca 20-40 %, half_inch_taconite 10-25 %) and sums to 100.
  CHECK(props.column("optimised, %").value(0) >= 20.0 - 1e-9);
  CHECK(props.column("optimised, %").value(1) >= 10.0 - 1e-9);
  double sum = 0.0;
  for (std::size_t r = 0; r < props.rows(); ++r) sum += props.column("optimised, %").value(r);
  CHECK(sum == Approx(100.0).margin(1e-9));
  const auto check = mix::io::read_csv_file((o.out / "tables" / "aggregate_blend_check.csv").string());
  CHECK(check.column("Control points (M 323)").text(1) == "pass (12.5 mm NMAS)");

  // R 4.2: d45 <- subset(read.csv("rut_depth.csv"), temperature_C == 45)
  //        anova(lm(rut_depth_mm ~ mix, d45)); TukeyHSD(aov(rut_depth_mm ~ mix, d45))
  const auto a = mix::io::read_csv_file((o.out / "tables" / "rutting_1_anova.csv").string());
  CHECK(a.column("SS").value(0) == Approx(20.50081875).epsilon(1e-9));
  CHECK(a.column("SS").value(1) == Approx(1.467875).epsilon(1e-9));
  CHECK(a.column("F").value(0) == Approx(55.8653).epsilon(1e-5));
  CHECK(a.column("P-value").value(0) == Approx(2.5337e-07).epsilon(1e-3));
  const auto pairs = mix::io::read_csv_file((o.out / "tables" / "rutting_1_pairs.csv").string());
  REQUIRE(pairs.rows() == 6);
  // In R's order and sign: "RAP25-Control" = mean(RAP25) - mean(Control).
  const std::vector<std::pair<double, double>> r_diff_p = {{0.6675, 7.927890275e-02}, {0.9375, 1.189481502e-02},
                                                           {-1.9575, 2.170389618e-05}, {0.2700, 7.009492070e-01},
                                                           {-2.6250, 9.860122484e-07}, {-2.8950, 3.363316028e-07}};
  for (std::size_t i = 0; i < 6; ++i) {
    CHECK(pairs.column("Difference").value(i) == Approx(r_diff_p[i].first).margin(1e-9));
    // R's upper tail is 1 - ptukey: about 1e-9 absolute, so 1e-3 relative at p = 1e-6.
    CHECK(pairs.column("p adj").value(i) == Approx(r_diff_p[i].second).epsilon(1e-6).margin(1e-9));
  }
  // Summary rows (its_summary.csv): F and p by R from the means, SDs and n.
  const auto its = mix::io::read_csv_file((o.out / "tables" / "its_1_anova.csv").string());
  CHECK(its.column("F").value(0) == Approx(8.799558344).epsilon(1e-6));
  CHECK(its.column("P-value").value(0) == Approx(0.0006386796901).epsilon(1e-3));
  // cor.test(ct_index, fracture_energy_J_m2): r = 0.8515542746, p = 1.914664e-06.
  const auto cor = mix::io::read_csv_file((o.out / "tables" / "cracking_pairs.csv").string());
  bool found = false;
  for (std::size_t r = 0; r < cor.rows(); ++r)
    if (cor.column("Row").text(r) == "fracture_energy_J_m2" && cor.column("Column").text(r) == "ct_index") {
      found = true;
      CHECK(cor.column("r").value(r) == Approx(0.8515542746).epsilon(1e-9));
      CHECK(cor.column("p").value(r) == Approx(1.914664e-06).epsilon(1e-4));
    }
  CHECK(found);
  // The summary of findings is at the top of both documents.
  const std::string md = slurp(o.out / "report.md");
  CHECK(md.find("## Summary of findings") < md.find("## Hamburg wheel-tracking rut depth"));
  CHECK_THAT(md, Catch::Contains("RAP40-G1: 96.69 %Gmm at Ndesign = 100; fails the aashto criteria"));
  CHECK_THAT(slurp(o.out / "index.html"), Catch::Contains("<h2>Summary of findings</h2>"));
  fs::remove_all(dir);
}

TEST_CASE("a failing study is marked in place; the others are written; no stale tables", "[report][project]") {
  const fs::path dir = copy_lab("mixtool_lab_fail");
  mix::report::ReportOptions o;
  o.project = dir / "mixtool.toml";
  o.out = dir / "report";
  o.png = false;
  o.only = {"rutting", "its", "cracking"};
  REQUIRE(mix::report::build_report(o).ok());
  REQUIRE(fs::exists(o.out / "tables" / "rutting_1_anova.csv"));
  // The rutting study now names a column that does not exist, the ITS study a missing file.
  std::string text = slurp(o.project);
  text.replace(text.find("group = \"mix\""), 13, "group = \"mixture\"");
  text.replace(text.find("its_summary.csv"), 15, "its_missing.csv");
  spit(o.project, text);
  const auto r = mix::report::build_report(o);
  CHECK_FALSE(r.ok());
  const auto& rut = section(r, "rutting");
  REQUIRE(rut.failed);
  CHECK(rut.error == (dir / "mixtool.toml").string() +
                         ":17: key 'group': no column 'mixture' in rut_depth.csv (columns: mix, temperature_C, "
                         "replicate, rut_depth_mm)");
  const auto& its = section(r, "its");
  REQUIRE(its.failed);
  CHECK(its.error == (dir / "mixtool.toml").string() + ":27: key 'data': " + (dir / "its_missing.csv").string() +
                         ": file not found");
  CHECK_FALSE(section(r, "cracking").failed);
  CHECK(fs::exists(o.out / "tables" / "cracking_pairs.csv"));
  for (const auto& e : fs::directory_iterator(o.out / "tables")) {
    INFO(e.path());
    CHECK(e.path().filename().string().rfind("rutting_", 0) != 0);
    CHECK(e.path().filename().string().rfind("its_", 0) != 0);
  }
  const std::string html = slurp(o.out / "index.html");
  CHECK_THAT(html, Catch::Contains("no column &#39;mixture&#39;") || Catch::Contains("no column 'mixture'"));
  // An unknown study in `only` creates nothing.
  mix::report::ReportOptions bad = o;
  bad.out = dir / "never";
  bad.only = {"ruting"};
  CHECK_THROWS_WITH(mix::report::build_report(bad), Catch::Contains("unknown report section 'ruting'") &&
                                                        Catch::Contains("did you mean 'rutting'?"));
  CHECK_FALSE(fs::exists(bad.out));
  fs::remove_all(dir);
}

TEST_CASE("mixtool init proposes the studies the example project declares", "[report][project]") {
  const fs::path dir = copy_lab("mixtool_lab_init");
  fs::remove(dir / "mixtool.toml");
  std::vector<std::string> proposals;
  const std::string text = mix::report::propose_project(dir, &proposals);
  const auto proposed = parse_project(text, dir / "mixtool.toml");  // what init writes parses
  const auto shipped = mix::report::read_project(fs::path(MIX_SOURCE_DIR) / "examples" / "lab-project");
  // (data, kind, group) of every study, titles and ids aside.
  auto signature = [](const mix::report::Project& p) {
    std::multiset<std::string> out;
    for (const auto& s : p.studies) out.insert(p.text(s, "data") + " " + s.kind + " " + p.text(s, "group"));
    return out;
  };
  CHECK(signature(proposed) == signature(shipped));
  CHECK(proposals.size() == shipped.studies.size());
  // The guesses are marked; the specimen labels are not taken as strata.
  CHECK_THAT(text, Catch::Contains("strata = [\"temperature_C\"]"));
  CHECK_THAT(text, Catch::Contains("# guessed: none (specimen labels the rows)"));
  CHECK_THAT(text, Catch::Contains("# nmas_mm = 12.5"));
  fs::remove_all(dir);
  CHECK_THROWS_WITH(mix::report::propose_project(fs::path(MIX_SOURCE_DIR) / "docs"),
                    Catch::Contains("no CSV files to propose studies for"));
}

// A lab's own gradation and DEM studies on a small hand-made data set.
namespace {
const std::string lab_piles =
    "stockpile,sieve_mm,percent_passing\n"
    "coarse,19,100\ncoarse,12.5,90\ncoarse,9.5,60\ncoarse,4.75,10\ncoarse,2.36,4\n"
    "coarse,1.18,3\ncoarse,0.6,2\ncoarse,0.3,2\ncoarse,0.15,1.5\ncoarse,0.075,1\n"
    "fine,19,100\nfine,12.5,100\nfine,9.5,100\nfine,4.75,95\nfine,2.36,70\n"
    "fine,1.18,48\nfine,0.6,32\nfine,0.3,20\nfine,0.15,11\nfine,0.075,6\n";
const std::string gradation_study =
    "[[study]]\nid = \"agg\"\nkind = \"gradation\"\ndata = \"piles.csv\"\n";  // lines 4-7
const std::string dem_study =
    "[[study]]\nid = \"sim\"\nkind = \"dem\"\ndata = \"piles.csv\"\n"
    "pb_pct = 5.5\ngsb = 2.65\ngb = 1.03\ngmm = 2.45\n";  // lines 4-11
}  // namespace

TEST_CASE("gradation and dem studies: keys are checked with file:line", "[report][project]") {
  CHECK(error_of(header + gradation_study + "proportion = [60, 40]\n") ==
        "lab/mixtool.toml:8: unknown key 'proportion' in study 'agg' (kind gradation); did you mean 'proportions'?");
  CHECK(error_of(header + gradation_study + "proportions = [60, \"40\"]\n") ==
        "lab/mixtool.toml:8: key 'proportions' of study 'agg': expected a list of numbers, found a text in it");
  CHECK(error_of(header + gradation_study + "optimise = \"yes\"\n") ==
        "lab/mixtool.toml:8: key 'optimise' of study 'agg': expected true or false, not a text");
  CHECK(error_of(header + dem_study + "particle = 30\n") ==
        "lab/mixtool.toml:12: unknown key 'particle' in study 'sim' (kind dem); did you mean 'particles'?");
  CHECK(error_of(header + "[[study]]\nid = \"sim\"\nkind = \"dem\"\ndata = \"piles.csv\"\n") ==
        "lab/mixtool.toml:4: study 'sim' (kind dem) needs the key 'pb_pct'");
  const auto p = parse_project(header + gradation_study + "proportions = [60, 40.5]\n", "lab/mixtool.toml");
  CHECK(p.numbers(p.studies[0], "proportions") == std::vector<double>{60, 40.5});
}

TEST_CASE("design studies: keys are checked with file:line", "[report][project]") {
  const std::string design =
      "[[study]]\nid = \"screen\"\nkind = \"design\"\ndata = \"piles.csv\"\nnmas_mm = 12.5\ngb = 1.03\n";  // lines 4-9
  CHECK(error_of(header + design) == "lab/mixtool.toml:4: study 'screen' (kind design) needs the key 'pb_pct'");
  CHECK(error_of(header + design + "pb_pct = \"4:6:0.5\"\n") ==
        "lab/mixtool.toml:10: key 'pb_pct' of study 'screen': expected a list of numbers, not a text");
  CHECK(error_of(header + design + "pb_pct = [4, 5]\nsample-seed = 4\n") ==
        "lab/mixtool.toml:11: unknown key 'sample-seed' in study 'screen' (kind design); did you mean 'sample_seed'?");
  CHECK(error_of(header + design + "pb_pct = [4, 5]\ncandidates = 2.5\n") ==
        "lab/mixtool.toml:11: key 'candidates' of study 'screen': expected an integer, not a number");
  CHECK(error_of(header + design + "pb_pct = [4, 5]\nbounds = [\"rock:0:10\", 3]\n") ==
        "lab/mixtool.toml:11: key 'bounds' of study 'screen': expected a list of texts, found an integer in it");
  CHECK(error_of(header + "[[study]]\nid = \"screen\"\nkind = \"desing\"\n") ==
        "lab/mixtool.toml:6: key 'kind': unknown study kind 'desing'; did you mean 'design'?");
  const auto p = parse_project(header + design + "pb_pct = [4, 5.5]\ngmm = 2.45\ngmm_pb_pct = 5\nspecimens = 3\n",
                               "lab/mixtool.toml");
  CHECK(p.numbers(p.studies[0], "pb_pct") == std::vector<double>{4, 5.5});
  CHECK(p.number(p.studies[0], "specimens") == 3);
}

TEST_CASE("a lab's gradation, blend and DEM studies", "[report][project]") {
  const fs::path dir = temp_dir("mixtool_lab_gradation");
  spit(dir / "piles.csv", lab_piles);
  spit(dir / "measured.csv", "gyration,percent_gmm,specimen\n1,84.0,A\n2,85.5,A\n3,86.3,A\n1,85.0,B\n2,86.5,B\n3,87.3,B\n");
  const std::string blend = "nmas_mm = 12.5\nproportions = [60, 40]\noptimise = true\nbounds = [\"coarse:55:70\"]\n";
  const std::string dem = "blends = [\"fine\"]\nparticles = 30\ngyrations = 3\nreplicates = 2\nmeasured = \"measured.csv\"\n";
  spit(dir / "mixtool.toml", header + gradation_study + blend + "\n" + dem_study + dem);
  mix::report::ReportOptions o;
  o.project = dir / "mixtool.toml";
  o.out = dir / "report";
  o.png = false;
  const auto r = mix::report::build_report(o);
  for (const auto& s : r.sections) INFO(s.id << ": " << s.error);
  REQUIRE(r.ok());
  auto table = [&](const std::string& id) { return mix::io::read_csv_file((o.out / "tables" / (id + ".csv")).string()); };

  // 60/40 by hand: 0.6 coarse + 0.4 fine on each sieve.
  const auto c = table("agg_combined");
  REQUIRE(c.rows() == 10);
  const std::vector<double> given = {100, 94, 76, 44, 30.4, 21, 14, 9.2, 5.3, 3};
  for (std::size_t i = 0; i < given.size(); ++i) CHECK(c.column("given blend, %").value(i) == Approx(given[i]).margin(1e-9));
  // NMAS of the blend: 9.5 mm is the first sieve retaining more than 10 % (24 %), so 12.5 mm;
  // M 323 12.5 mm: 90-100 on 12.5 (94), <= 90 on 9.5 (76), 28-58 on 2.36 (30.4), 2-10 on 0.075 (3).
  const auto chk = table("agg_blend_check");
  REQUIRE(chk.rows() == 2);
  CHECK(chk.column("Control points (M 323)").text(1) == "pass (12.5 mm NMAS)");
  CHECK(chk.column("Band deviation, sum of squares, %²").value(1) == Approx(0).margin(1e-12));
  // The coarse stockpile alone: 4 % on 2.36 (< 28) and 1 % on 0.075 (< 2) fail.
  const auto props = table("agg_properties");
  CHECK(props.column("Control points (M 323)").text(0) == "fail at 2.36, 0.075 mm (12.5 mm NMAS)");
  CHECK(props.column("NMAS, mm").value(1) == Approx(4.75));  // fine: 9.5 retains 0 %, 4.75 retains 5 %, 2.36 30 %
  // The optimised blend keeps the bound and meets every band; proportions sum to 100.
  const auto pr = table("agg_proportions");
  REQUIRE(pr.rows() == 2);
  const double oc = pr.column("optimised, %").value(0), of = pr.column("optimised, %").value(1);
  CHECK(oc + of == Approx(100).margin(1e-6));
  CHECK(oc >= 55 - 1e-6);
  CHECK(oc <= 70 + 1e-6);
  CHECK(chk.column("Control points (M 323)").text(0) == "pass (12.5 mm NMAS)");
  CHECK(pr.column("given, %").value(0) == 60);

  // DEM: 2 replicates of 30 particles, 3 gyrations; the RMSE is the one of the table's
  // mean against the measured mean of A and B (84.5, 86, 86.8).
  const auto curves = table("sim_curves");
  REQUIRE(curves.rows() == 3);
  const std::vector<double> meas = {84.5, 86.0, 86.8};
  double ss = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double m = curves.column("fine mean").value(i);
    CHECK(m > 50);
    CHECK(m < 100);
    if (i > 0) CHECK(m >= curves.column("fine mean").value(i - 1));  // compaction only densifies
    CHECK(curves.column("fine SD").value(i) >= 0);
    CHECK(curves.column("Measured").value(i) == Approx(meas[i]).margin(1e-9));
    ss += (m - meas[i]) * (m - meas[i]);
  }
  const auto sum = table("sim_summary");
  REQUIRE(sum.rows() == 1);
  CHECK(sum.column("RMSE against measured, %Gmm").value(0) == Approx(std::sqrt(ss / 3)).epsilon(1e-9));
  CHECK(sum.column("%Gmm at N = 3").value(0) == Approx(curves.column("fine mean").value(2)));
  // Every file read is hashed in Appendix A (sha256sum of a file holding lab_piles).
  std::set<std::string> hashed;
  for (const auto& in : r.provenance.inputs) {
    hashed.insert(in.path.filename().string());
    if (in.path.filename() == "piles.csv")
      CHECK(in.sha256 == "8379963606ed8c1269e205022043b905ba38d761b2b1d098f630e70015843b67");
  }
  CHECK(hashed == std::set<std::string>{"piles.csv", "measured.csv", "mixtool.toml"});

  // Errors of the data: wrong number of proportions, an unknown blend, bounds without optimise.
  auto error_for = [&](const std::string& text) {
    spit(dir / "mixtool.toml", header + text);
    const auto rr = mix::report::build_report(o);
    return rr.sections.at(0).error;
  };
  const std::string f = (dir / "mixtool.toml").string();
  CHECK(error_for(gradation_study + "proportions = [60, 30, 10]\n") ==
        f + ":8: key 'proportions': 3 values for 2 stockpiles (coarse, fine)");
  CHECK(error_for(gradation_study + "bounds = [\"coarse:55:70\"]\n") == f + ":8: key 'bounds': only with optimise = true");
  CHECK(error_for(gradation_study + "nmas_mm = 12.5\noptimise = true\nbounds = [\"gravel:55:70\"]\n") ==
        f + ":10: key 'bounds': no stockpile 'gravel' (stockpiles: coarse, fine)");
  CHECK(error_for(dem_study + "blends = [\"fines\"]\n") ==
        f + ":12: key 'blends': no gradation 'fines' in piles.csv (have coarse, fine)");
  fs::remove_all(dir);
}
