// mixtool compaction end to end: the report's Table 5.4 from the heights, the JSON
// schema, the figure, and every bad input named in the issue.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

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
  CHECK(c.out.find("# %Gmm by gyration") != std::string::npos);
  CHECK(c.out.find("Specimen,N,") != std::string::npos);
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
