// mixtool compaction end to end: the report's Table 5.4 from the heights, the JSON
// schema, the figure, and every bad input named in the issue.
#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_run.hpp"
#include "mix/io/figure.hpp"

namespace {

const std::string loose = "datasets/compaction_loose_mixes.csv";
const std::string gmm_all = "SP5-1=2.431,SP5-2=2.431,RG3-1=2.470,RG3-2=2.470";
const std::string gmb_all = "SP5-1=2.358,SP5-2=2.354,RG3-1=2.360,RG3-2=2.375";

std::string heights_csv(const std::string& rows) { return "specimen,N,height_mm\n" + rows; }

}  // namespace

TEST_CASE("compaction: Table 5.4 %Gmm from the heights (4800 g, 150 mm, uncorrected)", "[cli][compaction]") {
  auto r = run_mixtool({"compaction", loose, "--mass-g", "4800", "--gmm", gmm_all, "--format", "json", "--no-figure"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["specimens"].size() == 4);
  CHECK(j["input"] == "heights");
  // Printed values: SP5-1 at N = 1 and 50, RG3-2 at N = 90.
  auto pct = [&](int s, std::size_t i) { return j["specimens"][s]["points"][i]["percent_gmm"].get<double>(); };
  CHECK(j["specimens"][0]["id"] == "SP5-1");
  CHECK(std::abs(pct(0, 0) - 82.6) <= 0.1);
  CHECK(std::abs(pct(0, 13) - 94.7) <= 0.1);
  CHECK(j["specimens"][3]["id"] == "RG3-2");
  CHECK(std::abs(pct(3, 17) - 93.7) <= 0.1);
  CHECK(j["specimens"][0]["correction_factor"].is_null());
  // Models, indices, locking point and predictions are all there.
  const auto& s = j["specimens"][0];
  CHECK(s["models"].size() == 4);
  CHECK(s["models"][0]["model"] == "eq44");
  CHECK(s["models"][0]["ok"] == true);
  CHECK(s["models"][0]["parameters"].size() == 3);
  CHECK(s["locking_point"]["found"] == false);
  CHECK(s["locking_point"]["resolution_mm"] == 0.1);
  CHECK(s["indices"]["slope"].get<double>() > 5);
  CHECK(s["predictions"].size() >= 3);
  CHECK(j["figure"].is_null());
}

TEST_CASE("compaction: measured Gmb correction, criteria and the text report", "[cli][compaction]") {
  auto r = run_mixtool({"compaction", loose, "--gmm", gmm_all, "--gmb-final", gmb_all, "--mass-g", "4800", "--ndes",
                        "50", "--traffic-esals", "0.2", "--no-figure", "--format", "json"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  const auto& s = j["specimens"][0];
  CHECK(s["points"][13]["percent_gmm"].get<double>() == Approx(100 * 2.358 / 2.431));
  CHECK(s["correction_factor"].get<double>() == Approx(1.0244).margin(0.001));
  CHECK(j["criteria"]["table"] == "aashto");
  CHECK(j["criteria"]["ndesign"] == 50);
  CHECK(s["checks"][1]["name"] == "%Gmm at Ndesign");
  CHECK(s["checks"][1]["pass"] == true);
  CHECK(s["checks"][2]["pass"].is_null());  // Nmax not compacted
  auto t = run_mixtool({"compaction", loose, "--gmm", gmm_all, "--gmb-final", gmb_all, "--ndes", "50", "--no-figure",
                        "--specimen", "RG3-1", "--model", "eq44,loglinear", "--target", "94,95"});
  INFO(t.err);
  REQUIRE(t.code == 0);
  CHECK(t.out.find("Superpave criteria") != std::string::npos);
  CHECK(t.out.find("Locking point") != std::string::npos);
  CHECK(t.out.find("CDI") != std::string::npos);
  CHECK(t.out.find("eq44") != std::string::npos);
  CHECK(t.out.find("kww") == std::string::npos);
  CHECK(t.out.find("SP5-1") == std::string::npos);
  auto c = run_mixtool({"compaction", loose, "--gmm", gmm_all, "--gmb-final", gmb_all, "--no-figure", "--format", "csv"});
  REQUIRE(c.code == 0);
  CHECK(c.out.rfind("Specimen,N,", 0) == 0);  // no "# title" line (issue 21) unless --csv-comments
  c = run_mixtool({"compaction", loose, "--gmm", gmm_all, "--gmb-final", gmb_all, "--no-figure", "--format", "csv",
                   "--csv-comments"});
  CHECK(c.out.rfind("# %Gmm by gyration\nSpecimen,N,", 0) == 0);
}

TEST_CASE("compaction: %Gmm input, a locking point and the figure", "[cli][compaction]") {
  // Heights per gyration with the 2-2-3 pattern at 9.
  std::string rows;
  const double h[] = {130.0, 129.5, 129.1, 128.8, 128.6, 128.6, 128.5, 128.5, 128.4, 128.4, 128.4, 128.3};
  for (int i = 0; i < 12; ++i) rows += "A," + std::to_string(i + 1) + "," + std::to_string(h[i]) + "\n";
  const auto file = cli_temp_file(heights_csv(rows));
  const std::string stem = "/tmp/mixtool_compaction_fig_" + std::to_string(getpid());
  auto r = run_mixtool({"compaction", file, "--gmm", "2.5", "--mass-g", "4500", "--figure", stem, "--format", "json",
                        "--height-resolution", "0.1"});
  INFO(r.err);
  if (mix::io::gnuplot_available()) {
    REQUIRE(r.code == 0);
    auto j = nlohmann::json::parse(r.out);
    CHECK(j["specimens"][0]["locking_point"]["found"] == true);
    CHECK(j["specimens"][0]["locking_point"]["n"] == 9);
    CHECK(std::filesystem::exists(stem + ".svg"));
    CHECK(std::filesystem::exists(stem + ".gp"));
    CHECK(j["figure"]["images"][0] == stem + ".svg");
    std::filesystem::remove(stem + ".svg");
    std::filesystem::remove(stem + ".gp");
    std::filesystem::remove(stem + ".dat");
  }
  // %Gmm given directly: no mass or Gmm needed, no locking point (no heights).
  auto p = cli_temp_file("N,percent_gmm\n1,82\n2,84\n5,87\n10,89.5\n20,92\n30,93.2\n50,94.7\n");
  auto q = run_mixtool({"compaction", p, "--no-figure", "--format", "json"});
  INFO(q.err);
  REQUIRE(q.code == 0);
  auto jq = nlohmann::json::parse(q.out);
  CHECK(jq["input"] == "percent_gmm");
  CHECK(jq["specimens"][0]["locking_point"]["found"] == false);
  CHECK(jq["specimens"][0]["points"][6]["percent_gmm"] == 94.7);
  std::remove(file.c_str());
  std::remove(p.c_str());
}

TEST_CASE("compaction: bad input", "[cli][compaction]") {
  auto expect = [](const std::vector<std::string>& args, int code, const std::string& text) {
    auto r = run_mixtool(args);
    INFO(r.err);
    CHECK(r.code == code);
    CHECK(r.err.find(text) != std::string::npos);
    CHECK(r.err.rfind("mixtool: error: ", 0) == 0);
  };
  const auto repeated = cli_temp_file(heights_csv("A,1,130\nA,2,129\nA,2,128.5\nA,3,128\n"));
  expect({"compaction", repeated, "--gmm", "2.5", "--mass-g", "4500", "--no-figure"}, 2, "increase strictly");
  const auto backwards = cli_temp_file(heights_csv("A,3,128\nA,2,129\nA,1,130\n"));
  expect({"compaction", backwards, "--gmm", "2.5", "--mass-g", "4500", "--no-figure"}, 2, "increase strictly");
  const auto grows = cli_temp_file(heights_csv("A,1,130\nA,2,129\nA,3,129.4\nA,4,128\n"));
  expect({"compaction", grows, "--gmm", "2.5", "--mass-g", "4500", "--no-figure"}, 2, "height grows");
  const auto good = cli_temp_file(heights_csv("A,1,130\nA,2,129\nA,3,128.4\nA,4,128\n"));
  expect({"compaction", good, "--gmm", "2.5", "--no-figure"}, 2, "mass");
  expect({"compaction", good, "--mass-g", "4500", "--no-figure"}, 2, "Gmm");
  expect({"compaction", good, "--gmm", "2.5", "--mass-g", "4500", "--diameter-mm", "0", "--no-figure"}, 2, "diameter");
  const auto no_diam = cli_temp_file("specimen,N,height_mm,diameter_mm\nA,1,130,\nA,2,129,\nA,3,128,\n");
  expect({"compaction", no_diam, "--gmm", "2.5", "--mass-g", "4500", "--no-figure"}, 2, "diameter_mm");
  const auto no_mass = cli_temp_file("specimen,N,height_mm,mass_g\nA,1,130,\nA,2,129,\nA,3,128,\n");
  expect({"compaction", no_mass, "--gmm", "2.5", "--no-figure"}, 2, "mass_g");
  const auto single = cli_temp_file(heights_csv("A,50,118\n"));
  expect({"compaction", single, "--gmm", "2.5", "--mass-g", "4500", "--no-figure"}, 2, "at least 2");
  expect({"compaction", good, "--gmm", "2.5", "--mass-g", "4500", "--model", "cubic", "--no-figure"}, 2, "unknown compaction model");
  expect({"compaction", good, "--gmm", "B=2.5", "--mass-g", "4500", "--no-figure"}, 2, "no specimen 'B'");
  expect({"compaction", good, "--gmm", "2.5", "--mass-g", "4500", "--traffic-esals", "-3", "--no-figure"}, 2, "ESALs");
  const auto no_n = cli_temp_file("specimen,height_mm\nA,130\nA,129\n");
  expect({"compaction", no_n, "--gmm", "2.5", "--mass-g", "4500", "--no-figure"}, 2, "gyration column");
  expect({"compaction", "/nonexistent/file.csv", "--no-figure"}, 4, "");
  for (const auto& f : {repeated, backwards, grows, good, no_diam, no_mass, single, no_n}) std::remove(f.c_str());
}

// ---- fuzzing findings (reproducers from the fuzz pass, copied here) ---------------------

TEST_CASE("compaction: a specimen that does not densify is exit 3, never NaN statistics", "[cli][compaction]") {
  // fuzz8/repro/compaction_const.csv: constant heights printed RMSE 0, R² NaN, AIC NaN.
  const auto file = cli_temp_file("specimen,gyration,height_mm\nS1,1,120\nS1,2,120\nS1,3,120\nS1,5,120\nS1,10,120\n"
                                  "S1,20,120\nS1,50,120\n");
  for (const char* format : {"text", "json"}) {
    auto r = run_mixtool({"compaction", file, "--gmm", "2.5", "--mass-g", "4800", "--no-figure", "--format", format});
    INFO(r.err);
    CHECK(r.code == 3);
    CHECK(r.err == "mixtool: error: " + file + ": specimen 'S1': the height stays 120 mm from N = 1 to N = 50: the "
                   "specimen does not densify, so there is no compaction curve to analyse (check the height column)\n");
    CHECK(r.out.empty());
  }
  // Flat %Gmm input likewise.
  const auto flat = cli_temp_file("N,percent_gmm\n1,90\n2,90\n5,90\n10,90\n");
  auto p = run_mixtool({"compaction", flat, "--no-figure"});
  CHECK(p.code == 3);
  CHECK(p.err.find("does not densify") != std::string::npos);
  // A normal run prints no NaN anywhere.
  auto ok = run_mixtool({"compaction", loose, "--mass-g", "4800", "--gmm", gmm_all, "--no-figure"});
  REQUIRE(ok.code == 0);
  CHECK(ok.out.find("NaN") == std::string::npos);
  CHECK(ok.out.find("nan") == std::string::npos);
  std::remove(file.c_str());
  std::remove(flat.c_str());
}

TEST_CASE("compaction: specific gravities 1-4 and a plausible mass, from options and columns", "[cli][compaction]") {
  auto expect = [](const std::vector<std::string>& extra, const std::string& message) {
    std::vector<std::string> args{"compaction", loose, "--no-figure"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto r = run_mixtool(args);
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK(r.err == "mixtool: error: " + message + "\n");
  };
  expect({"--gmm", "10", "--mass-g", "4800"}, "--gmm 10: Gmm 10 is outside 1-4; it cannot be a specific gravity of a mixture");
  expect({"--gmm", "1e308", "--mass-g", "4800"},
         "--gmm 1e308: Gmm 1e+308 is outside 1-4; it cannot be a specific gravity of a mixture");
  expect({"--gmm", "SP5-1=2.431,SP5-2=0.5", "--mass-g", "4800"},
         "--gmm SP5-2=0.5: Gmm 0.5 is outside 1-4; it cannot be a specific gravity of a mixture");
  expect({"--gmm", "2.431", "--gmb-final", "1e-300"},
         "--gmb-final 1e-300: measured Gmb 1e-300 is outside 1-4; it cannot be a specific gravity of a compacted mixture");
  expect({"--gmm", "2.431", "--mass-g", "nan"}, "--mass-g nan: mass nan g is not positive");
  expect({"--gmm", "2.431", "--mass-g", "0"}, "--mass-g 0: mass 0 g is not positive");
  expect({"--gmm", "2.431", "--diameter-mm", "-150", "--mass-g", "4800"},
         "--diameter-mm -150: mould diameter -150 mm is not positive");
  // Positive but implausible: the estimated Gmb of the first specimen at its last gyration.
  expect({"--gmm", "2.431", "--mass-g", "1e308"},
         "--mass-g: specimen 'SP5-1': mass 1e+308 g in a 150 mm mould at a height of 118 mm (N = 50) gives an "
         "estimated Gmb of 4.796e+304, outside 1-4; check the mass, the diameter and the height units");
  expect({"--gmm", "2.431", "--mass-g", "4.8"},
         "--mass-g: specimen 'SP5-1': mass 4.8 g in a 150 mm mould at a height of 118 mm (N = 50) gives an "
         "estimated Gmb of 0.002302, outside 1-4; check the mass, the diameter and the height units");
  // Denser than the voidless mixture.
  auto dense = run_mixtool({"compaction", loose, "--no-figure", "--gmm", "2.431", "--gmb-final", "2.6"});
  CHECK(dense.code == 2);
  CHECK(dense.err.find("--gmb-final: specimen 'SP5-1': measured Gmb 2.6 exceeds Gmm 2.431") != std::string::npos);
  // Column values: the cell is named.
  CHECK(cli_input_error("compaction", "specimen,N,height_mm,gmm\nA,1,130,2.5\nA,2,129,2.5\nB,1,130,25\nB,2,129,25\n",
                        {"--mass-g", "4500", "--no-figure"}) ==
        ":4:4 (column 'gmm'): specimen 'B': Gmm 25 is outside 1-4; it cannot be a specific gravity of a mixture\n");
  CHECK(cli_input_error("compaction", "specimen,N,height_mm,mass_g\nA,1,130,4500\nA,2,129,4500\nB,1,130,-1\nB,2,129,-1\n",
                        {"--gmm", "2.5", "--no-figure"}) ==
        ":4:4 (column 'mass_g'): specimen 'B': mass -1 g is not positive\n");
  CHECK(cli_input_error("compaction", "specimen,N,height_mm,gmb_final\nA,1,130,1e-300\nA,2,129,1e-300\n",
                        {"--gmm", "2.5", "--no-figure"})
            .rfind(":2:4 (column 'gmb_final'): specimen 'A': measured Gmb 1e-300 is outside 1-4", 0) == 0);
}

TEST_CASE("compaction: cell errors name file:line:field (column)", "[cli][compaction]") {
  const std::vector<std::string> opts{"--gmm", "2.5", "--mass-g", "4500", "--no-figure"};
  CHECK(cli_input_error("compaction", heights_csv("SP5-1,1,130\nSP5-1,2,129\nSP5-1,3,-130\nSP5-1,4,127\n"), opts) ==
        ":4:3 (column 'height_mm'): specimen 'SP5-1': height -130 mm is not a positive length (N = 3)\n");
  CHECK(cli_input_error("compaction", heights_csv("A,1,130\nA,2.5,129\nA,3,128\nA,4,127\n"), opts) ==
        ":3:2 (column 'N'): specimen 'A': gyration 2.5 is not a whole number from 1 to 10000\n");
  CHECK(cli_input_error("compaction", heights_csv("A,1,130\nA,0,129\n"), opts) ==
        ":3:2 (column 'N'): specimen 'A': gyration 0 is not a whole number from 1 to 10000\n");
  // Issue 20: an impossible %Gmm was ignored when heights are given; it is an error.
  for (const char* v : {"1e308", "-1"})
    CHECK(cli_input_error("compaction", std::string("specimen,N,height_mm,percent_gmm\nA,1,130,82.1\nA,2,129,") + v +
                                            "\nA,3,128,83.5\n",
                          opts) == std::string(":3:4 (column 'percent_gmm'): %Gmm ") + (v[0] == '-' ? "-1" : "1e+308") +
                                       " is outside (0, 100] (the column is checked though the heights are used)\n");
  // Issue 20: gyration numbers near 1e300 spun forever; above 10,000 is bad input.
  CHECK(cli_input_error("compaction", heights_csv("A,1,130\nA,1e300,129\n"), opts) ==
        ":3:2 (column 'N'): specimen 'A': gyration 1e+300 is not a whole number from 1 to 10000\n");
  CHECK(cli_input_error("compaction", heights_csv("A,1,130\nA,10001,129\n"), opts) ==
        ":3:2 (column 'N'): specimen 'A': gyration 10001 is not a whole number from 1 to 10000\n");
  CHECK(cli_input_error("compaction", heights_csv("A,1,130\nA,2,129\nA,2,128\n"), opts) ==
        ":4:2 (column 'N'): specimen 'A': gyrations must increase strictly, but N = 2 follows N = 2\n");
  CHECK(cli_input_error("compaction", heights_csv("A,1,130\nA,2,129\nA,3,129.5\n"), opts)
            .rfind(":4:3 (column 'height_mm'): specimen 'A': the height grows from 129 mm", 0) == 0);
  // %Gmm input, and the lines of a second specimen with comments and blank lines.
  CHECK(cli_input_error("compaction", "N,percent_gmm\n1,82\n2,84\n5,187\n", {"--no-figure"}).find(
            ":4:2 (column 'percent_gmm'): specimen '") == 0);
  CHECK(cli_input_error("compaction", heights_csv("A,1,130\nA,2,129\n# B follows\n\nB,1,131\nB,2,-1\n"), opts) ==
        ":7:3 (column 'height_mm'): specimen 'B': height -1 mm is not a positive length (N = 2)\n");
}

TEST_CASE("compaction: criteria options 1 <= Ninitial < Ndesign <= Nmaximum, finite tolerance", "[cli][compaction]") {
  auto run = [](const std::vector<std::string>& extra) {
    std::vector<std::string> args{"compaction", loose, "--specimen", "SP5-1", "--gmm", "2.431", "--mass-g", "4800",
                                  "--no-figure"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_mixtool(args);
  };
  // The fuzz case: exit 0 with "96.0 +- nan FAIL" and "Ninitial 100, Ndesign 50, Nmaximum 10".
  auto r = run({"--ndes", "50", "--tolerance", "nan", "--ninitial", "100", "--nmax", "10"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: the tolerance on %Gmm at Ndesign, nan, is not a finite number >= 0\n");
  CHECK(r.out.empty());
  r = run({"--ndes", "50", "--ninitial", "100", "--nmax", "10"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: gyration levels Ninitial 100 (given), Ndesign 50 (given), Nmaximum 10 (given) are "
                 "out of order: AASHTO R 35 requires 1 <= Ninitial < Ndesign <= Nmaximum\n");
  for (const char* tol : {"-1", "inf"}) {
    r = run({"--tolerance", tol});
    CHECK(r.code == 2);
    CHECK(r.err.find("tolerance") != std::string::npos);
  }
  for (const char* n : {"-5", "0"}) {
    r = run({"--ninitial", n});
    CHECK(r.code == 2);
    CHECK(r.err == std::string("mixtool: error: Ninitial ") + n + " is not a number of gyrations >= 1\n");
  }
  r = run({"--ndes", "200"});  // above the table's Nmaximum 160
  CHECK(r.code == 2);
  CHECK(r.err.find("Nmaximum 160 (from the aashto table)") != std::string::npos);
  r = run({"--height-resolution", "inf"});
  CHECK(r.code == 2);
  CHECK(r.err.find("--height-resolution") != std::string::npos);
  // A fractional level is a parse error: one line, exit 2.
  r = run({"--ninitial", "2.5"});
  CHECK(r.code == 2);
  CHECK(r.err == "mixtool: error: Could not convert: --ninitial = 2.5 (run 'mixtool compaction --help')\n");
  // Valid levels still run.
  r = run({"--ndes", "50", "--ninitial", "6", "--nmax", "50", "--tolerance", "0"});
  INFO(r.err);
  CHECK(r.code == 0);
  CHECK(r.out.find("Ninitial 6, Ndesign 50, Nmaximum 50") != std::string::npos);
}

TEST_CASE("option-parsing errors are one line with exit code 2", "[cli]") {
  for (const auto& args : std::vector<std::vector<std::string>>{{"compaction", loose, "--ndes", "abc"},
                                                                 {"gradation", "x.csv", "--nmas", "abc"},
                                                                 {"compaction", loose, "--no-such-option"},
                                                                 {"compaction"},
                                                                 {"no-such-command"},
                                                                 {}}) {
    auto r = run_mixtool(args);
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.rfind("mixtool: error: ", 0) == 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find("--help')\n") != std::string::npos);
  }
  auto g = run_mixtool({"gradation", "x.csv", "--nmas", "abc"});
  CHECK(g.err == "mixtool: error: Could not convert: --nmas = abc (run 'mixtool gradation --help')\n");
}

TEST_CASE("compaction: a nearly flat 12-gyration curve answers; indices not reached are missing (issue 20)",
          "[cli][compaction]") {
  // 130.0 -> 129.3 mm: the models reach 92 %Gmm only at astronomical N. This never
  // returned (and grew past 16 GB); now each unreachable index is the missing-value token
  // of the format with a note saying why.
  std::string rows;
  const double h[] = {130.0, 129.9, 129.8, 129.8, 129.7, 129.6, 129.6, 129.5, 129.5, 129.4, 129.4, 129.3};
  for (int n = 1; n <= 12; ++n) rows += "F," + std::to_string(n) + "," + fmt::format("{:.1f}", h[n - 1]) + "\n";
  const auto flat = cli_temp_file(heights_csv(rows));
  for (const std::string model : {"loglinear", "eq44", "invlog", "all"}) {
    INFO(model);
    const std::vector<std::string> base{"compaction", flat, "--gmm", "2.537", "--mass-g", "4800", "--model", model,
                                        "--no-figure"};
    auto with = [&](const std::string& format) {
      auto args = base;
      args.insert(args.end(), {"--format", format});
      return run_mixtool(args);
    };
    auto j = with("json");
    INFO(j.err);
    REQUIRE(j.code == 0);
    const auto doc = nlohmann::json::parse(j.out);
    const auto& idx = doc["specimens"][0]["indices"];
    for (const char* k : {"cdi", "cei", "tdi", "n92", "n98"}) CHECK(idx[k].is_null());
    bool said = false;
    for (const auto& note : idx["notes"]) said = said || note.get<std::string>().find("does not reach") != std::string::npos;
    CHECK(said);
    // A prediction is within 10,000 gyrations (and its interval too), or missing with a note.
    for (const auto& p : doc["specimens"][0]["predictions"]) {
      if (p["n"].is_null()) CHECK_THAT(p["note"].get<std::string>(), Catch::Contains("within 10000 gyrations"));
      else CHECK(p["n"].get<double>() <= 10000);
      if (!p["ci_high"].is_null()) CHECK(p["ci_high"].get<double>() <= 10000);
    }
    // CSV: empty cells; text: an em dash; never "none" or "NaN".
    auto csv = with("csv");
    REQUIRE(csv.code == 0);
    CHECK_THAT(csv.out, Catch::Contains("\nF,,,,,,"));
    auto text = with("text");
    REQUIRE(text.code == 0);
    CHECK_THAT(text.out, Catch::Contains("within 10000 gyrations"));
    CHECK_THAT(text.out, Catch::Contains("—"));
    for (const auto* out : {&csv.out, &text.out}) {
      CHECK(out->find("NaN") == std::string::npos);
      CHECK(out->find("none") == std::string::npos);
    }
  }
}

TEST_CASE("compaction: --locking pine reads 'two at the same height' as at least two; pine-strict as exactly two",
          "[cli][compaction]") {
  // Eq. 4.4 (phi0 0.832, B 3.7, tau0 35), 5000 g, Gmm 2.5, 150 mm; heights rounded to
  // 0.1 mm. Runs of equal heights: 2 @ N49, 3 @ N51, 2 @ N54, 3 @ N56 (see
  // tests/compaction_test.cpp).
  std::string rows;
  const double area_cm2 = 3.14159265358979323846 * 7.5 * 7.5;
  for (int n = 1; n <= 58; ++n) {
    const double p = 1.0 - (1.0 - 0.832) / (1.0 + 3.7 * std::log1p(n / 35.0));
    rows += fmt::format("E,{},{:.1f}\n", n, std::round(5000.0 / (area_cm2 * 2.5 * p) * 100.0) / 10.0);
  }
  const auto file = cli_temp_file(heights_csv(rows));
  auto run = [&](std::vector<std::string> extra) {
    std::vector<std::string> args{"compaction", file, "--gmm", "2.5", "--mass-g", "5000", "--no-figure",
                                  "--model", "loglinear"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_mixtool(args);
  };
  auto def = run({"--format", "json"});
  INFO(def.err);
  REQUIRE(def.code == 0);
  const auto j = nlohmann::json::parse(def.out);
  CHECK(j["locking_rule"] == "pine");
  CHECK(j["specimens"][0]["locking_point"]["n"] == 56);
  auto strict = run({"--locking", "pine-strict", "--format", "json"});
  REQUIRE(strict.code == 0);
  const auto js = nlohmann::json::parse(strict.out);
  CHECK(js["locking_rule"] == "pine-strict");
  CHECK(js["specimens"][0]["locking_point"]["found"] == false);
  CHECK(js["specimens"][0]["locking_point"]["n"].is_null());
  // The missing locking point in CSV (empty), text and Markdown (em dash), LaTeX (---).
  auto csv = run({"--locking", "pine-strict", "--format", "csv"});
  CHECK_THAT(csv.out, Catch::Contains("\nE,,,0.1,no run of three equal heights preceded by two runs of exactly two (at 0.1 mm)\n"));
  auto text = run({"--locking", "pine-strict"});
  CHECK_THAT(text.out, Catch::Contains("Locking point (rule: pine-strict)"));
  CHECK_THAT(text.out, Catch::Matches("[\\s\\S]*\nE +— +— +0\\.1 +no run of three[\\s\\S]*"));
  auto md = run({"--locking", "pine-strict", "--format", "md"});
  CHECK_THAT(md.out, Catch::Contains("| E | — | — | 0.1 | no run of three"));
  auto tex = run({"--locking", "pine-strict", "--format", "tex"});
  CHECK_THAT(tex.out, Catch::Contains("E & --- & --- & 0.1 & no run of three"));
  for (const auto* out : {&csv.out, &text.out, &md.out, &tex.out}) CHECK(out->find("none") == std::string::npos);
  auto bad = run({"--locking", "3-2-2-lax"});
  CHECK(bad.code == 2);
  CHECK(bad.err == "mixtool: error: unknown locking-point rule '3-2-2-lax' (choose pine, pine-strict, three, two or rate)\n");
}
