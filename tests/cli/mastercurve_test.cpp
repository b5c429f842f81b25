// mixtool mastercurve end to end: Table 5.18 master curves, saved fits, creep S(t), errors.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "cli/cli_run.hpp"
#include "mix/io/figure.hpp"

namespace {

nlohmann::json curve_of(const nlohmann::json& j, const std::string& mix) {
  for (const auto& c : j["curves"])
    if (c["mix"] == mix) return c;
  FAIL("no curve for " << mix);
  return {};
}

// S(t) = S60 (t / 60)^-m exactly, at one temperature (MPa).
std::string power_law_csv(double s60, double m) {
  std::ostringstream s;
  s << "mix,temperature_C,time_s,stiffness_MPa\n";
  for (double t : {8.0, 15.0, 30.0, 60.0, 120.0, 240.0}) s << "B1,-12," << t << ',' << s60 * std::pow(t / 60.0, -m) << '\n';
  return s.str();
}

}  // namespace

TEST_CASE("mastercurve on Table 5.18: every mixture, shift factors, Se/Sy", "[cli][mastercurve][report]") {
  auto r = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--format", "json"});
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["kind"] == "estar");
  CHECK(j["unit"] == "GPa");
  CHECK(j["model"] == "sigmoid");
  CHECK(j["shift"] == "polynomial");
  REQUIRE(j["curves"].size() == 9);
  for (const auto& c : j["curves"]) {
    INFO(c["mix"]);
    CHECK(c["n"] == 24);
    // Six parameters, less any the data could not resolve (held fixed, see notes).
    int fixed = 0;
    for (const auto& p : c["parameters"]) fixed += p["fixed"].get<bool>() ? 1 : 0;
    CHECK(c["k"].get<int>() + fixed == 6);
    CHECK(c["notes"].size() == static_cast<std::size_t>(fixed));
    CHECK(c["se_sy"].get<double>() < 0.25);
    REQUIRE(c["shift_factors"].size() == 3);
    CHECK(c["shift_factors"][1]["temperature_C"] == 6.0);
    CHECK(c["shift_factors"][1]["log10_aT"] == 0.0);
    CHECK(c["shift_factors"][0]["log10_aT"].get<double>() > 0.5);
    CHECK(c["shift_factors"][2]["log10_aT"].get<double>() < -0.5);
    // Reduced frequency = f * a_T.
    for (const auto& p : c["points"])
      CHECK(p["reduced_frequency_Hz"].get<double>() ==
            Approx(p["frequency_Hz"].get<double>() * std::pow(10.0, p["log10_aT"].get<double>())).epsilon(1e-12));
  }
  // Measured values are Table 5.18's cells.
  auto b34 = curve_of(j, "B34");
  CHECK(b34["points"][0]["measured"].get<double>() == Approx(20.878).epsilon(1e-12));
  CHECK(b34["points"][0]["temperature_C"] == -12.0);
  CHECK(b34["points"][0]["frequency_Hz"] == 25.0);

  // Text output carries the three tables.
  auto t = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34", "--residuals"});
  REQUIRE(t.code == 0);
  CHECK_THAT(t.out, Catch::Contains("Master curve parameters"));
  CHECK_THAT(t.out, Catch::Contains("Fit statistics (log10 modulus)"));
  CHECK_THAT(t.out, Catch::Contains("Shift factors"));
  CHECK_THAT(t.out, Catch::Contains("Reduced frequencies and residuals"));
  CHECK_THAT(t.out, Catch::Contains("log10 GPa"));
}

TEST_CASE("mastercurve --shift free equals polynomial with three temperatures; wlf, arrhenius", "[cli][mastercurve]") {
  std::map<std::string, nlohmann::json> out;
  for (const char* s : {"free", "polynomial", "wlf", "arrhenius"}) {
    auto r = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--shift", s, "--format", "json"});
    INFO(s << ": " << r.err);
    REQUIRE(r.code == 0);
    out[s] = nlohmann::json::parse(r.out);
  }
  for (std::size_t i = 0; i < 9; ++i) {
    const double free = out["free"]["curves"][i]["ssr"];
    CHECK(out["polynomial"]["curves"][i]["ssr"].get<double>() == Approx(free).epsilon(1e-6));
    CHECK(out["wlf"]["curves"][i]["ssr"].get<double>() >= free * (1 - 1e-9));
    CHECK(out["arrhenius"]["curves"][i]["ssr"].get<double>() >= free * (1 - 1e-9));
  }
  // Where WLF has no convex curvature to fit, C2 is held and reported as such.
  auto b34 = curve_of(out["wlf"], "B34");
  bool held = false;
  for (const auto& p : b34["parameters"])
    if (p["name"] == "C2") held = p["fixed"].get<bool>();
  CHECK(held);
  CHECK_THAT(b34["notes"][0].get<std::string>(), Catch::Contains("C2 held at 1000"));
}

TEST_CASE("mastercurve --save then --predict evaluates the saved fit", "[cli][mastercurve]") {
  const std::string fitfile = cli_temp_file("", ".json");
  auto r = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34,MnSP5", "--save",
                        fitfile, "--format", "json"});
  REQUIRE(r.code == 0);
  auto fit = nlohmann::json::parse(r.out);
  auto saved = nlohmann::json::parse(cli_slurp(fitfile));
  CHECK(saved["format"] == "mixtool-mastercurve-fit");
  CHECK(saved["version"] == 1);
  CHECK(saved["curves"].size() == 2);
  // Predictions at tested (T, f) reproduce the fitted values of the fitting run.
  auto p = run_mixtool({"mastercurve", fitfile, "--predict", "-12,25", "--predict", "24,0.01", "--predict", "6,1",
                        "--format", "json"});
  REQUIRE(p.code == 0);
  auto pj = nlohmann::json::parse(p.out);
  REQUIRE(pj["predictions"].size() == 6);
  auto b34 = curve_of(fit, "B34");
  const auto& pr = pj["predictions"];
  CHECK(pr[0]["mix"] == "B34");
  CHECK(pr[0]["modulus"].get<double>() == Approx(b34["points"][0]["fitted"].get<double>()).epsilon(1e-9));   // -12 °C 25 Hz
  CHECK(pr[1]["modulus"].get<double>() == Approx(b34["points"][23]["fitted"].get<double>()).epsilon(1e-9));  // 24 °C 0.01 Hz
  CHECK(pr[2]["log10_aT"] == 0.0);
  CHECK(pr[2]["reduced_frequency_Hz"] == 1.0);
  for (const auto& q : pr) {
    CHECK(q["ci95_low"].get<double>() < q["modulus"].get<double>());
    CHECK(q["ci95_high"].get<double>() > q["modulus"].get<double>());
  }
  // Colder or faster is stiffer.
  CHECK(pr[0]["modulus"].get<double>() > pr[2]["modulus"].get<double>());
  CHECK(pr[2]["modulus"].get<double>() > pr[1]["modulus"].get<double>());
  std::remove(fitfile.c_str());
}

TEST_CASE("mastercurve on creep S(t): power law m-value and S at 60 s", "[cli][mastercurve][creep]") {
  const std::string csv = cli_temp_file(power_law_csv(1500.0, 0.30));
  auto r = run_mixtool({"mastercurve", csv, "--format", "json"});
  INFO(r.err);
  REQUIRE(r.code == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["kind"] == "creep");
  CHECK(j["model"] == "power");
  CHECK(j["unit"] == "MPa");
  const auto& sf = j["curves"][0]["shift_factors"][0];
  CHECK(sf["m_value"].get<double>() == Approx(0.30).epsilon(1e-6));
  CHECK(sf["stiffness"].get<double>() == Approx(1500.0).epsilon(1e-6));
  // T 313 polynomial on the same data: C = 0, same m.
  auto q = run_mixtool({"mastercurve", csv, "--model", "polynomial", "--format", "json"});
  REQUIRE(q.code == 0);
  auto qj = nlohmann::json::parse(q.out);
  CHECK(qj["curves"][0]["shift_factors"][0]["m_value"].get<double>() == Approx(0.30).epsilon(1e-6));
  std::remove(csv.c_str());
}

TEST_CASE("mastercurve figures", "[cli][mastercurve][figures]") {
  if (!mix::io::gnuplot_available()) return;
  const std::string dir = "/tmp/mixtool_mastercurve_fig_" + std::to_string(getpid());
  auto r = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34,A44", "--figures", dir});
  REQUIRE(r.code == 0);
  namespace fs = std::filesystem;
  for (const char* f : {"mastercurve_B34.svg", "shift_B34.svg", "mastercurve_A44.svg", "shift_A44.svg", "mastercurve_all.svg",
                        "mastercurve_all.gp", "mastercurve_all.dat"}) {
    INFO(f);
    CHECK(fs::exists(fs::path(dir) / f));
  }
  // The overlay data file holds one fitted curve per mix.
  const std::string gp = cli_slurp(dir + "/mastercurve_all.gp");
  CHECK_THAT(gp, Catch::Contains("B34"));
  CHECK_THAT(gp, Catch::Contains("A44"));
  fs::remove_all(dir);
}

TEST_CASE("mastercurve bad input: exit code 2 and a message naming the problem", "[cli][mastercurve][errors]") {
  auto expect = [](const std::vector<std::string>& args, const std::string& text, const std::string& stdin_text = "") {
    auto r = run_mixtool(args, stdin_text);
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK_THAT(r.err, Catch::Contains(text));
  };
  expect({"mastercurve", "datasets/estar_diametral.csv"}, "--tref is required: the data have 3 test temperatures");
  expect({"mastercurve", "-", "--tref", "6"}, "<stdin>:3:3 (column 'frequency_Hz'): frequency must be positive, not 0",
         "mix,temperature_C,frequency_Hz,estar_GPa\nA,6,10,1.2\nA,6,0,1.0\n");
  expect({"mastercurve", "-", "--tref", "6"}, "<stdin>:2:4 (column 'estar_GPa'): |E*| must be positive, not -3",
         "mix,temperature_C,frequency_Hz,estar_GPa\nA,6,10,-3\n");
  expect({"mastercurve", "-", "--tref", "6"},
         "<stdin>:3:2 (column 'temperature_C'): temperature -300 °C is at or below absolute zero (-273.15 °C)",
         "mix,temperature_C,frequency_Hz,estar_GPa\nA,6,10,3\nA,-300,10,4\n");
  // One temperature with a shift model that needs several.
  expect({"mastercurve", "-", "--tref", "6", "--shift", "polynomial"}, "A: the polynomial shift model needs at least 3 test temperatures",
         "mix,temperature_C,frequency_Hz,estar_GPa\nA,6,25,9\nA,6,10,8\nA,6,5,7\nA,6,1,5\nA,6,0.1,3\nA,6,0.01,2\n");
  // Fewer points than parameters (sigmoid + free shifts over 2 temperatures = 5).
  expect({"mastercurve", "-", "--tref", "6", "--shift", "free"}, "A: 4 data points cannot determine the 5 parameters",
         "mix,temperature_C,frequency_Hz,estar_GPa\nA,6,25,9\nA,6,1,5\nA,24,25,3\nA,24,1,1\n");
  expect({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--shift", "kaelble"}, "cannot separate C1 and C2");
  expect({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--shift", "williams"}, "unknown shift factor model");
  expect({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--model", "cam"}, "--model cam is for creep data");
  expect({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--predict", "6"}, "--predict '6': expected T,f");
  expect({"mastercurve", "datasets/bbr_creep.csv", "--tref", "6"}, "needs a frequency_Hz column (|E*|) or a time_s column");
  // A saved free-shift fit knows a_T only at the tested temperatures.
  const std::string fitfile = cli_temp_file("", ".json");
  auto s = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--shift", "free", "--mix", "D44",
                        "--save", fitfile});
  REQUIRE(s.code == 0);
  expect({"mastercurve", fitfile, "--predict", "10,1"}, "free shift factors are known only at the tested temperatures");
  std::remove(fitfile.c_str());
  const std::string broken = cli_temp_file("{\"format\": \"something else\"}", ".json");
  expect({"mastercurve", broken, "--predict", "6,1"}, "\"format\" must be \"mixtool-mastercurve-fit\"");
  std::remove(broken.c_str());
}

TEST_CASE("mastercurve: constant |E*| exits 3; saved fits and --predict temperatures validated", "[cli][mastercurve][errors]") {
  // Fuzz repro mc_const_estar.csv: NaN Se/Sy and R2 with exit 0 before.
  std::string flat = "mix,temperature_C,frequency_Hz,estar_GPa,n\n";
  for (const char* T : {"-12", "6", "24"})
    for (const char* f : {"25", "10", "5", "1", "0.5", "0.1", "0.05", "0.01"}) flat += std::string("B34,") + T + "," + f + ",5,3\n";
  auto c = run_mixtool({"mastercurve", cli_temp_file(flat), "--tref", "6"});
  CHECK(c.code == 3);
  CHECK(c.out.empty());
  CHECK_THAT(c.err, Catch::Contains("B34: every |E*| is the same (5 GPa): the data have no variation (Sy = 0)"));

  const std::string fitfile = cli_temp_file("", ".json");
  REQUIRE(run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34,RG3", "--save", fitfile})
              .code == 0);
  const auto saved = nlohmann::json::parse(cli_slurp(fitfile));
  // Fuzz repro mc_bad_cov.json: non-numbers in the covariance became NaN columns.
  for (const auto& bad : {nlohmann::json("x"), nlohmann::json::object(), nlohmann::json(nullptr),
                          nlohmann::json::array(), nlohmann::json("NaN")}) {
    auto j = saved;
    j["curves"][1]["covariance"][0][2] = bad;
    auto path = cli_temp_file(j.dump(), ".json");
    auto r = run_mixtool({"mastercurve", path, "--predict", "6,10"});
    INFO(bad.dump() << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(r.out.empty());
    CHECK(r.err == "mixtool: error: " + path + ": curves[1].covariance[0][2] must be a finite number, not " + bad.dump() + "\n");
    std::remove(path.c_str());
  }
  auto edit = [&](auto change) {
    auto j = saved;
    change(j);
    auto path = cli_temp_file(j.dump(), ".json");
    auto r = run_mixtool({"mastercurve", path, "--predict", "20,10"});
    std::remove(path.c_str());
    return r;
  };
  auto neg = edit([](nlohmann::json& j) { j["curves"][0]["covariance"][3][3] = -1.0; });
  CHECK(neg.code == 2);
  CHECK_THAT(neg.err, Catch::Contains("curves[0].covariance[3][3] is a variance and cannot be negative"));
  auto val = edit([](nlohmann::json& j) { j["curves"][0]["values"][1] = "4.3"; });
  CHECK(val.code == 2);
  CHECK_THAT(val.err, Catch::Contains("curves[0].values[1] ('alpha') must be a finite number, not \"4.3\""));
  auto dof = edit([](nlohmann::json& j) { j["curves"][0]["dof"] = -1; });
  CHECK(dof.code == 2);
  CHECK_THAT(dof.err, Catch::Contains("curves[0].dof must be a whole number >= 1, not -1"));
  auto names = edit([](nlohmann::json& j) {
    j["curves"][0]["names"] = {"delta"};
    j["curves"][0]["values"] = {1.0};
    j["curves"][0]["covariance"] = {{1.0}};
  });
  CHECK(names.code == 2);
  CHECK_THAT(names.err, Catch::Contains("1 parameter names, but the sigmoid curve with polynomial shift factors has 6"));
  auto tref = edit([](nlohmann::json& j) { j["tref_C"] = -300; });
  CHECK(tref.code == 2);
  CHECK_THAT(tref.err, Catch::Contains("\"tref_C\" = -300 °C is at or below absolute zero"));
  // Absurd parameter values: a_T beyond double range is exit 3, not Inf printed.
  auto huge = edit([](nlohmann::json& j) { j["curves"][0]["values"][4] = 1e300; });
  CHECK(huge.code == 3);
  CHECK(huge.out.empty());
  CHECK_THAT(huge.err, Catch::Contains("--predict 20,10: mix 'B34': prediction at 20 °C, 10 Hz"));

  // Fuzz: --predict 1e308,10 printed -Inf/Inf, -300 °C (below absolute zero) was accepted.
  auto p1 = run_mixtool({"mastercurve", fitfile, "--predict", "1e308,10"});
  CHECK(p1.code == 3);
  CHECK(p1.out.empty());
  CHECK_THAT(p1.err, Catch::Contains("beyond the range of double precision"));
  for (const char* T : {"-300", "-273.15", "nan", "inf", "-inf"}) {
    auto p = run_mixtool({"mastercurve", fitfile, "--predict", std::string(T) + ",10"});
    INFO(T << ": " << p.err);
    CHECK(p.code == 2);
    CHECK(p.out.empty());
  }
  auto cold = run_mixtool({"mastercurve", fitfile, "--predict", "-300,10"});
  CHECK_THAT(cold.err, Catch::Contains("prediction temperature -300 °C is at or below absolute zero (-273.15 °C)"));
  // The same checks after a fit on a CSV.
  auto csvp = run_mixtool({"mastercurve", "datasets/estar_diametral.csv", "--tref", "6", "--mix", "B34", "--predict", "-300,10"});
  CHECK(csvp.code == 2);
  std::remove(fitfile.c_str());
}
