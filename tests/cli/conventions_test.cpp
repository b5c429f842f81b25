// Input/output conventions every subcommand shares (issue 21, "Conventions"; docs/io.md),
// through the command line: CLI manners, JSON numbers, one missing token, CSV without
// title lines, labels as written, what spreadsheets export, TeX that pdflatex compiles.
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"

namespace {

namespace fs = std::filesystem;

// One run of each kind of command over the shipped data (the outputs the conventions
// are checked on).
const std::vector<std::vector<std::string>> kCommands = {
    {"anova", "tests/data/bbr_m_value_raw.csv"},
    {"anova", "tests/data/bbr_m_value_raw.csv", "--factors", "mix,temperature_C"},
    {"tukey", "tests/data/bbr_m_value_raw.csv"},
    {"tukey", "datasets/bbr_creep.csv", "--summary", "--mean", "m_value_60s_mean", "--cv", "m_value_60s_cv_pct", "--n",
     "n", "--sd-type", "population"},
    {"pearson", "datasets/mixtures.csv", "--columns", "gmm,air_voids_pct,vma_pct,ndesign"},
    {"volumetrics", "datasets/volumetrics_rep_sp5.csv", "--p200", "2.5", "--nmas", "9.5", "--traffic", "5"},
    {"volumetrics", "datasets/volumetrics_rg3.csv"},
    {"gradation", "datasets/stockpile_gradations.csv"},
    {"blend", "datasets/stockpile_gradations.csv", "--target", "datasets/indiana_sp5_mix_design.csv", "--proportions",
     "11,12,39,38"},
    {"compaction", "datasets/compaction_loose_mixes.csv", "--specimen", "SP5-1,SP5-2", "--gmm", "2.431", "--gmb-final",
     "SP5-1=2.358,SP5-2=2.354", "--mass-g", "4800", "--ndes", "50", "--traffic-esals", "0.2", "--no-figure"},
    {"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34,RG3"},
};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += (s.empty() ? "" : " ") + a;
  return s;
}

// Every cell of a CSV text without quotes in it (the commands' numeric tables).
std::vector<std::string> csv_cells(const std::string& text) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (char c : text) {
    if (c == '"') quoted = !quoted;
    if (!quoted && (c == ',' || c == '\n')) {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += c;
    }
  }
  return cells;
}

}  // namespace

TEST_CASE("a misspelt command is named with the nearest one", "[cli][manners]") {
  auto r = run_mixtool({"tuky", "tests/data/bbr_m_value_raw.csv"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: unknown command 'tuky': did you mean 'tukey'? (run 'mixtool --help')\n");
  r = run_mixtool({"dem", "predct"});
  CHECK(r.code == 2);
  CHECK(r.err ==
        "mixtool: error: unknown command 'predct' for 'mixtool dem': did you mean 'predict'? (run 'mixtool dem --help')\n");
  r = run_mixtool({"qwertyuiop"});
  CHECK(r.code == 2);
  CHECK(r.err.find("unknown command 'qwertyuiop' (commands: volumetrics, gradation, blend, anova, tukey") !=
        std::string::npos);
}

TEST_CASE("a misspelt option is named with the nearest; errors point at the command's own --help", "[cli][manners]") {
  auto r = run_mixtool({"anova", "tests/data/bbr_m_value_raw.csv", "--formt", "json"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: unknown option '--formt': did you mean '--format'? (run 'mixtool anova --help')\n");
  r = run_mixtool({"compaction", "datasets/compaction_loose_mixes.csv", "--gmm=2.4", "--specimn", "SP5-1"});
  CHECK(r.err.find("unknown option '--specimn': did you mean '--specimen'?") != std::string::npos);
  r = run_mixtool({"dem", "predict", "--bogus-option"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: unknown option '--bogus-option' (run 'mixtool dem predict --help')\n");
}

TEST_CASE("Usage: shows mixtool, not the path it was run by", "[cli][manners]") {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"}, {"anova", "--help"},
                                                {"dem", "predict", "--help"}}) {
    const auto r = run_mixtool(args);
    CHECK(r.code == 0);
    CHECK(r.out.find("Usage: mixtool") != std::string::npos);
    CHECK(r.out.find(MIXTOOL_PATH) == std::string::npos);
  }
}

TEST_CASE("an I/O error carries the operating system's reason", "[cli][manners]") {
  auto r = run_mixtool({"anova", "/nonexistent/bbr.csv"});
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: /nonexistent/bbr.csv: cannot open file (No such file or directory)\n");
  const fs::path unreadable = fs::temp_directory_path() / ("mixtool_unreadable_" + std::to_string(getpid()) + ".csv");
  std::ofstream(unreadable) << "g,y\nA,1\n";
  fs::permissions(unreadable, fs::perms::none);
  r = run_mixtool({"anova", unreadable.string()});
  if (geteuid() != 0) CHECK(r.err.find("cannot open file (Permission denied)") != std::string::npos);
  fs::remove(unreadable);
}

TEST_CASE("JSON: every number in its shortest round-trip form, whole numbers as integers", "[cli][json]") {
  const std::regex number(R"((?:^|[\[:,]\s*)(-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?)(?=\s*[,\]}\n]))");
  for (const auto& cmd : kCommands) {
    INFO(joined(cmd));
    const auto r = run_mixtool(with(cmd, {"--format", "json"}));
    REQUIRE(r.code == 0);
    REQUIRE_NOTHROW(nlohmann::json::parse(r.out));
    std::size_t seen = 0;
    for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), number); it != std::sregex_iterator(); ++it) {
      const std::string token = (*it)[1];
      const double v = std::stod(token);
      INFO(token);
      // fmt's "{}" is the shortest text that reads back to the double; a whole number
      // below 2^53 is printed as an integer ("df": 2, not 2.0).
      if (v == std::trunc(v) && std::fabs(v) < 9007199254740992.0) CHECK(token == fmt::format("{}", (long long)v));
      else CHECK(token == fmt::format("{}", v));
      ++seen;
    }
    CHECK(seen > 0);
  }
  // The counts of an ANOVA table in particular.
  const auto r = run_mixtool({"anova", "-", "--format", "json"}, "g,y\nA,1\nA,2\nB,3\nB,5\nC,4\nC,7\n");
  REQUIRE(r.code == 0);
  CHECK(r.out.find("\"df\": 2,") != std::string::npos);
  CHECK(r.out.find(".0,") == std::string::npos);
}

TEST_CASE("one missing token: no '-', NA, NaN or none for a missing number", "[cli][missing]") {
  for (const auto& cmd : kCommands) {
    INFO(joined(cmd));
    const auto csv = run_mixtool(with(cmd, {"--format", "csv"}));
    REQUIRE(csv.code == 0);
    for (const auto& cell : csv_cells(csv.out)) {
      INFO(cell);
      CHECK(cell != "-");
      CHECK(cell != "NA");
      CHECK(cell != "NaN");
      CHECK(cell != "nan");
    }
    const auto json = run_mixtool(with(cmd, {"--format", "json"}));
    CHECK(json.out.find("NaN") == std::string::npos);
    const auto text = run_mixtool(cmd);
    CHECK(text.out.find(" NaN") == std::string::npos);
    // A lone hyphen as a cell: between column gaps of two spaces, or at a line's end.
    const std::regex lone_hyphen("(^|  )-(  |$)");
    std::istringstream lines(text.out);
    for (std::string line; std::getline(lines, line);) {
      INFO(line);
      CHECK_FALSE(std::regex_search(line, lone_hyphen));
    }
  }
  // The gradation of a stockpile with no 19 mm sieve: empty in CSV, an em dash in text.
  const auto csv = run_mixtool({"gradation", "datasets/stockpile_gradations.csv", "--format", "csv"});
  CHECK(csv.out.find("\"3/4\"\"\",19,,,,,100,100,100\n") != std::string::npos);
  const auto text = run_mixtool({"gradation", "datasets/stockpile_gradations.csv"});
  CHECK(text.out.find("3/4\"         19                —") != std::string::npos);
}

TEST_CASE("CSV: no '#' title line unless --csv-comments", "[cli][csv]") {
  for (const auto& cmd : kCommands) {
    INFO(joined(cmd));
    const auto r = run_mixtool(with(cmd, {"--format", "csv"}));
    REQUIRE(r.code == 0);
    CHECK(r.out.rfind("# ", 0) != 0);
    CHECK(r.out.find("\n# ") == std::string::npos);  // "#4" sieve rows are data
  }
  const auto& compaction = kCommands[9];
  const auto r = run_mixtool(with(compaction, {"--format", "csv", "--csv-comments"}));
  CHECK(r.out.rfind("# %Gmm by gyration\n", 0) == 0);
  CHECK(r.out.find("\n# Locking point") != std::string::npos);
}

TEST_CASE("labels are printed as written: 007, 5.10", "[cli][labels]") {
  const std::string csv = "specimen,y\n007,1.0\n007,2.0\n007,1.5\n010,3.0\n010,5.0\n010,4.1\n";
  auto r = run_mixtool({"tukey", "-", "--group", "specimen", "--format", "csv"}, csv);
  REQUIRE(r.code == 0);
  CHECK(r.out.find(",010,007,") != std::string::npos);  // R's order: 010-007
  const std::string tables = "table,y\n5.10,1.0\n5.10,2.0\n5.10,1.5\n5.20,3.0\n5.20,5.0\n5.20,4.1\n5.40,2\n5.40,2.5\n";
  r = run_mixtool({"tukey", "-", "--group", "table", "--format", "csv"}, tables);
  REQUIRE(r.code == 0);
  CHECK(r.out.find(",5.20,5.10,") != std::string::npos);
  CHECK(r.out.find(",5.40,5.20,") != std::string::npos);
  CHECK(r.out.find("5.1,") == std::string::npos);
  CHECK(r.out.find("5.4,") == std::string::npos);
}

TEST_CASE("spreadsheet exports: decimal comma, empty trailing columns, Windows-1252, any case", "[cli][excel]") {
  // Semicolons and decimal commas (Excel in much of Europe): detected and said so.
  auto r = run_mixtool({"anova", "-", "--format", "json"}, "mix;rut_mm\nA;1,5\nA;2,5\nB;3,5\nB;4,0\nC;5,25\nC;6\n");
  REQUIRE(r.code == 0);
  CHECK(r.err == "mixtool: <stdin>: fields separated by ';', decimal separator ',' (detected)\n");
  CHECK(r.out.find("\"mean\": 3.75") != std::string::npos);
  CHECK(r.out.find("\"mean\": 5.625") != std::string::npos);
  // An explicit --decimal is taken as given.
  r = run_mixtool({"anova", "-", "--decimal", ".", "--format", "json"}, "mix;rut_mm\nA;1.5\nA;2.5\nB;3.5\nB;4.0\n");
  CHECK(r.code == 0);
  CHECK(r.err.empty());
  // Excel's empty trailing header fields.
  r = run_mixtool({"anova", "-", "--format", "csv"}, "mix,rut_mm,,\nA,1.5,,\nA,2.5,,\nB,3.5,,\nB,4.0,,\n");
  CHECK(r.code == 0);
  // Windows-1252: converted, and said so.
  r = run_mixtool({"anova", "-"}, "mix,rut_mm\nB\xE9ton,1.5\nB\xE9ton,2.5\nAsphalt,3.5\nAsphalt,4.0\n");
  CHECK(r.code == 0);
  CHECK(r.out.find("Béton") != std::string::npos);
  CHECK(r.err.find("read as Windows-1252 and converted to UTF-8") != std::string::npos);
  // Column names in any case, in every subcommand that names columns.
  r = run_mixtool({"anova", "-", "--group", "MIX", "--value", "Rut_MM", "--format", "csv"},
                  "mix,rut_mm\nA,1.5\nA,2.5\nB,3.5\nB,4.0\n");
  CHECK(r.code == 0);
  r = run_mixtool({"pearson", "datasets/mixtures.csv", "--columns", "GMM,Air_Voids_Pct"});
  CHECK(r.code == 0);
}

TEST_CASE("TeX output: units as LaTeX, and pdflatex compiles it", "[cli][tex]") {
  const fs::path dir = fs::temp_directory_path() / ("mixtool_tex_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string body;
  for (const auto& cmd : kCommands) {
    const auto r = run_mixtool(with(cmd, {"--format", "tex"}));
    INFO(joined(cmd));
    REQUIRE(r.code == 0);
    for (const char* raw : {"≤", "±", "°", "²", "—", "−", "×"}) CHECK(r.out.find(raw) == std::string::npos);
    body += r.out + "\\clearpage\n";
  }
  std::ofstream(dir / "all.tex") << "\\documentclass{article}\n\\usepackage[margin=1cm,landscape]{geometry}\n"
                                    "\\begin{document}\n\\tiny\n"
                                 << body << "\\end{document}\n";
  const std::string cmd = "cd " + dir.string() +
                          " && pdflatex -interaction=nonstopmode -halt-on-error all.tex > pdflatex.log 2>&1";
  const int rc = std::system(cmd.c_str());
  INFO(cli_slurp((dir / "pdflatex.log").string()));
  REQUIRE(rc == 0);
  CHECK(fs::file_size(dir / "all.pdf") > 1000);
  const std::string log = cli_slurp((dir / "all.log").string());
  CHECK(log.find("Unicode character") == std::string::npos);
  fs::remove_all(dir);
}

TEST_CASE("compaction reads heights in inches and one height column per specimen", "[cli][compaction]") {
  std::string long_mm = "specimen,gyration,height_mm\n", wide_mm = "gyration,A_height_mm,B_height_mm\n",
              wide_in = "gyration,A_height_in,B_height_in\n", long_in = "specimen,gyration,height_in\n";
  const std::vector<double> a = {135.2, 132.2, 130.3, 128.9, 127.7, 126.1, 125.4, 124.9, 124.4, 121.3};
  const std::vector<double> b = {135.4, 132.0, 130.1, 128.8, 127.5, 126.3, 125.1, 124.6, 124.0, 121.0};
  for (std::size_t i = 0; i < a.size(); ++i) {
    long_mm += fmt::format("A,{},{}\n", i + 1, a[i]);
    wide_mm += fmt::format("{},{},{}\n", i + 1, a[i], b[i]);
    wide_in += fmt::format("{},{},{}\n", i + 1, a[i] / 25.4, b[i] / 25.4);
    long_in += fmt::format("A,{},{}\n", i + 1, a[i] / 25.4);
  }
  for (std::size_t i = 0; i < b.size(); ++i) long_mm += fmt::format("B,{},{}\n", i + 1, b[i]);
  for (std::size_t i = 0; i < b.size(); ++i) long_in += fmt::format("B,{},{}\n", i + 1, b[i] / 25.4);
  auto curves = [](const std::string& csv) {
    const auto r =
        run_mixtool({"compaction", "-", "--gmm", "2.431", "--mass-g", "4800", "--no-figure", "--format", "json"}, csv);
    REQUIRE(r.code == 0);
    std::vector<std::vector<double>> out;
    const auto doc = nlohmann::json::parse(r.out);
    for (const auto& s : doc["specimens"]) {
      out.emplace_back();
      for (const auto& p : s["points"]) out.back().push_back(p["percent_gmm"].get<double>());
    }
    return std::pair{out, r.err};
  };
  const auto [reference, err0] = curves(long_mm);
  REQUIRE(reference.size() == 2);
  CHECK(err0.empty());
  const auto [wide, err1] = curves(wide_mm);
  CHECK(wide == reference);
  CHECK(err1 == "mixtool: <stdin>: one height column per specimen (2 specimens) read as one row per specimen and gyration\n");
  for (const std::string& csv : {wide_in, long_in}) {
    const auto [inches, err] = curves(csv);
    REQUIRE(inches.size() == 2);
    for (std::size_t s = 0; s < 2; ++s)
      for (std::size_t i = 0; i < reference[s].size(); ++i) CHECK(inches[s][i] == Approx(reference[s][i]).epsilon(1e-12));
    CHECK(err.find("converted to mm (x 25.4)") != std::string::npos);
  }
}

TEST_CASE("column names in any case: tukey, blend, gradation and the factorial anova", "[cli][excel]") {
  auto r = run_mixtool({"tukey", "-", "--group", "MIX", "--value", "Rut_MM", "--format", "csv"},
                       "mix,rut_mm\nA,1.5\nA,2.5\nB,3.5\nB,4.0\nC,6.0\nC,6.5\n");
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("\npairs,rut_mm,tukey,B,A,1.75,"));  // the file's spelling
  r = run_mixtool({"blend", "datasets/stockpile_gradations.csv", "--group", "STOCKPILE", "--proportions",
                   "25,15,35,25", "--format", "csv"});
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("\nhalf_inch_ca,25\n"));
  r = run_mixtool({"gradation", "datasets/stockpile_gradations.csv", "--group", "Stockpile", "--format", "csv"});
  CHECK(r.code == 0);
  // Factor names as the file spells them, whatever the case given.
  r = run_mixtool({"anova", "tests/data/bbr_m_value_raw.csv", "--factors", "MIX,Temperature_C", "--format", "csv"});
  CHECK(r.code == 0);
  CHECK_THAT(r.out, Catch::Contains("\nm_value_60s,mix,3,"));
  CHECK_THAT(r.out, Catch::Contains("\nm_value_60s,mix:temperature_C,"));
}
