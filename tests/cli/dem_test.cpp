// mixtool dem end to end: a tiny prediction on the shipped datasets, and bad inputs.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <utility>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

namespace {
// dem predict on Rep. SP5 (Table 5.9 gradation, Table 5.11 volumetrics), then `extra`
std::vector<std::string> base(std::initializer_list<const char*> extra = {}) {
  std::vector<std::string> a{"dem", "predict", "--gradation", "datasets/sp5_gradations.csv", "--blend", "rep_sp5",
                             "--pb", "5.7", "--gsb", "2.72", "--gb", "1.03", "--gmm", "2.504"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}
// runs a command that must succeed and print JSON
nlohmann::json run_json(const std::vector<std::string>& args) {
  const auto r = run_mixtool(args);
  INFO(r.err);
  REQUIRE(r.code == 0);
  return nlohmann::json::parse(r.out);
}
}  // namespace

TEST_CASE("dem predict runs end to end and reports the RMSE against Table 5.10", "[cli][dem]") {
  const auto j = run_json(base({"--gyrations", "2", "--particles", "60", "--replicates", "1", "--threads", "1", "--shape",
                                "sphere", "--measured", "datasets/compaction_rep_sp5.csv", "--format", "json"}));
  REQUIRE(j["curve"].size() == 2);
  CHECK(j["curve"][0]["gyration"] == 1);
  // measured mean of Rep. SP5-1/-2 at N = 1 (Table 5.10): (80.1 + 81.1)/2
  CHECK(j["curve"][0]["measured_percent_gmm"].get<double>() == Approx(80.6).epsilon(1e-9));
  const double g1 = j["curve"][0]["percent_gmm_mean"].get<double>();
  CHECK(g1 > 50.0);
  CHECK(g1 < 100.0);
  CHECK(j["rmse_percent_gmm"].get<double>() >= 0.0);
  CHECK(j["diagnostics"]["particles"] == 60);
  CHECK(j["diagnostics"]["stiffness_reduction"].get<double>() == 5.0);  // the default numerics: E/5
}

TEST_CASE("dem predict --angle-deg sets the angle of gyration; the JSON names the compactor", "[cli][dem]") {
  auto curve = [](const char* angle) {
    const auto j = run_json(base({"--gyrations", "2", "--particles", "60", "--replicates", "1", "--threads", "1", "--shape",
                                  "sphere", "--angle-deg", angle, "--format", "json"}));
    REQUIRE(j["curve"].size() == 2);
    CHECK(j["diagnostics"]["angle_deg"].get<double>() == std::stod(angle));
    CHECK(j["diagnostics"]["rpm"].get<double>() == 30.0);
    CHECK(j["diagnostics"]["fam_bingham_number"].get<double>() == 0.0);
    return j["curve"][1]["percent_gmm_mean"].get<double>();
  };
  // the default is 1.25°: the same specimen; another angle moves the mould another way
  const double given = curve("1.25"), other = curve("3");
  CHECK(run_json(base({"--gyrations", "2", "--particles", "60", "--replicates", "1", "--threads", "1", "--shape",
                       "sphere", "--format", "json"}))["curve"][1]["percent_gmm_mean"]
            .get<double>() == given);
  CHECK(other != given);
}

TEST_CASE("dem predict --measured: the compaction slope of the prediction and of the measurement", "[cli][dem]") {
  // a measured curve exactly 80 + 8 log10 N: its slope is 8 %Gmm per log10 N
  std::string body = "gyration,percent_gmm\n";
  for (int n : {1, 2, 3}) body += fmt::format("{},{:.17g}\n", n, 80.0 + 8.0 * std::log10(double(n)));
  const std::string path = cli_temp_file(body);
  const auto j = run_json(base({"--gyrations", "3", "--particles", "60", "--replicates", "1", "--threads", "1", "--shape",
                                "sphere", "--measured", path.c_str(), "--format", "json"}));
  std::remove(path.c_str());
  REQUIRE(j.contains("compaction_slope"));
  CHECK(j["compaction_slope"]["measured_percent_gmm_per_log10_n"].get<double>() == Approx(8.0).epsilon(1e-12));
  CHECK(j["compaction_slope"]["gyrations"] == 3);
  // the predicted one is the least-squares line through the printed mean curve
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& row : j["curve"]) {
    const double x = std::log10(row["gyration"].get<double>()), y = row["percent_gmm_mean"].get<double>();
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double slope = (3 * sxy - sx * sy) / (3 * sxx - sx * sx);
  CHECK(j["compaction_slope"]["predicted_percent_gmm_per_log10_n"].get<double>() == Approx(slope).epsilon(1e-9));
  // one common gyration has no slope: the field is left out, not a made-up number
  const std::string one = cli_temp_file("gyration,percent_gmm\n1,80\n");
  const auto k = run_json(base({"--gyrations", "1", "--particles", "60", "--replicates", "1", "--threads", "1", "--shape",
                                "sphere", "--measured", one.c_str(), "--format", "json"}));
  std::remove(one.c_str());
  CHECK_FALSE(k.contains("compaction_slope"));
}

TEST_CASE("dem predict rejects bad inputs with exit code 2", "[cli][dem]") {
  auto a = base();
  a.push_back("--shape");
  a.push_back("cube");
  auto r = run_mixtool(a);
  CHECK(r.code == 2);
  CHECK(r.err.find("--shape") != std::string::npos);

  auto b = base();
  b[3] = "datasets/sp5_gradations.csv";
  b.erase(b.begin() + 4, b.begin() + 6);  // no --blend with two blends in the file
  r = run_mixtool(b);
  CHECK(r.code == 2);
  CHECK(r.err.find("--blend") != std::string::npos);

  auto c = base();
  c[c.size() - 1] = "9.0";  // Gmm
  r = run_mixtool(c);
  CHECK(r.code == 2);
  CHECK(r.err.find("--gmm") != std::string::npos);

  auto d = base();
  for (const char* x : {"--measured-model", "datasets/compaction_model_params.csv", "--curve", "Cat9:N1"}) d.push_back(x);
  r = run_mixtool(d);
  CHECK(r.code == 2);
  CHECK(r.err.find("Cat3:N50") != std::string::npos);

  // Non-finite or out-of-range numerics stop before any simulation (--cut-mm 0 used to
  // run forever; --time-compression inf printed an empty curve with exit 0).
  for (auto [option, value] : {std::pair{"--time-compression", "inf"}, {"--cut-mm", "0"}, {"--wall-friction", "nan"},
                               {"--fam-scale", "1e308"}, {"--stiffness-reduction", "inf"},
                               // beyond the convergence study's ranges, and a step above the FAM law's
                               // stable 0.6 t_R (issue 22; docs/dem/validation.md, Time step)
                               {"--time-compression", "1e5"}, {"--stiffness-reduction", "1000"},
                               {"--dt-fraction", "0.7"}, {"--dt-fraction", "-0.1"}, {"--fines-packing-ratio", "2"},
                               {"--angle-deg", "0.05"}, {"--angle-deg", "nan"}, {"--rpm", "0"},
                               {"--fam-bingham", "-1"}, {"--fam-bingham", "inf"}}) {
    auto e = base({"--particles", "20", "--gyrations", "1", "--replicates", "1"});
    e.push_back(option);
    e.push_back(value);
    r = run_mixtool(e);
    INFO(option << " " << value << ": " << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.rfind(std::string("mixtool: error: ") + option, 0) == 0);
    CHECK(r.out.empty());
  }
  // the FAM law's 0.6 t_R is refused without its implicit drag: the Newtonian law's contacts diverge there
  r = run_mixtool(base({"--particles", "20", "--gyrations", "1", "--replicates", "1", "--lubrication", "newtonian",
                        "--dt-fraction", "0.6"}));
  CHECK(r.code == 2);
  CHECK(r.err ==
        "mixtool: error: --dt-fraction 0.6: the time step must be in (0, 0.3] of the Rayleigh time under the newtonian "
        "law (0 = that largest stable step)\n");
  // --vtk under a path that is a file: an I/O error (exit 4), not an uncaught filesystem error
  r = run_mixtool(base({"--particles", "20", "--gyrations", "1", "--replicates", "1", "--vtk", "datasets/README.md/vtk"}));
  CHECK(r.code == 4);
  CHECK(r.err == "mixtool: error: datasets/README.md/vtk: Not a directory\n");
  auto f = base({"--extrapolate-from", "300,1000", "--diameter-mm", "nan"});
  r = run_mixtool(f);
  CHECK(r.code == 2);
  CHECK(r.err.find("--diameter-mm nan") != std::string::npos);
}

TEST_CASE("dem predict --fines-packing-ratio: phi* from the fines' CPM packing reaches the DEM", "[cli][dem]") {
  auto args = [](std::initializer_list<const char*> extra) {
    auto a = base({"--gyrations", "2", "--particles", "40", "--replicates", "1", "--threads", "1", "--shape", "sphere"});
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto plain = run_json(args({"--format", "json"}));
  const auto cpm = run_json(args({"--format", "json", "--fines-packing-ratio", "1.031214"}));
  CHECK(cpm["curve"][1]["percent_gmm_mean"].get<double>() != plain["curve"][1]["percent_gmm_mean"].get<double>());
  const auto text = run_mixtool(args({"--fines-packing-ratio", "1.031214"}));
  REQUIRE(text.code == 0);
  CHECK(text.out.find("FAM composition law: fines jam at") != std::string::npos);
  CHECK(text.out.find("× their CPM packing") != std::string::npos);
  const auto both = run_mixtool(args({"--fines-packing-ratio", "1.031214", "--fines-jamming", "0.74"}));
  CHECK(both.code == 2);
  CHECK(both.err.find("set one of the two") != std::string::npos);
}

TEST_CASE("dem predict --extrapolate-from: the 1/D law from two moulds to --diameter-mm", "[cli][dem]") {
  auto args = base({"--gyrations", "2", "--extrapolate-from", "80,40", "--diameter-mm", "150", "--replicates", "1",
                    "--threads", "1", "--shape", "sphere", "--format", "json"});
  const auto j = run_json(args);
  REQUIRE(j["curve"].size() == 2);
  CHECK(j["diagnostics"]["diameter_mm"].get<double>() == 150.0);
  for (const auto& row : j["curve"]) {
    const auto& m = row["moulds"];
    REQUIRE(m.size() == 2);
    const double d1 = m[0]["diameter_mm"], d2 = m[1]["diameter_mm"];
    const double g1 = m[0]["percent_gmm_mean"], g2 = m[1]["percent_gmm_mean"];
    CHECK(d1 < d2);  // the counts are sorted: 40 particles, then 80
    // the straight line through (1/D, %Gmm) of the two moulds, at 1/150 mm
    const double at150 = g2 + (g2 - g1) / (1 / d1 - 1 / d2) * (1 / d2 - 1 / 150.0);
    CHECK(row["percent_gmm_mean"].get<double>() == Approx(at150).epsilon(1e-12));
  }
  args.back() = "text";  // --format json -> text
  const auto t = run_mixtool(args);
  CHECK(t.out.find("mould-size extrapolation") != std::string::npos);
  CHECK(t.out.find("evaluated at D = 150 mm") != std::string::npos);

  for (const char* bad : {"300", "300,300", "300,abc", "10,300"}) {
    const auto e = run_mixtool(base({"--gyrations", "1", "--extrapolate-from", bad}));
    INFO(bad);
    CHECK(e.code == 2);
    CHECK(e.err.find("--extrapolate-from") != std::string::npos);
  }
  CHECK(run_mixtool(base({"--extrapolate-from", "40,80", "--particles", "100"})).code != 0);
}

TEST_CASE("dem predict --mould-dmax / --extrapolate-dmax: moulds in multiples of the gradation's d_max", "[cli][dem]") {
  // Rep. SP5: NMAS 9.5 mm (44.3 % retained on 4.75 mm), so d_max = 12.5 mm (M 323), though
  // 1.1 % is retained on 12.5 mm
  const auto j = run_json(base({"--gyrations", "1", "--mould-dmax", "2.5", "--replicates", "1", "--threads", "1",
                                "--shape", "sphere", "--format", "json"}));
  CHECK(j["diagnostics"]["max_size_mm"].get<double>() == 12.5);
  CHECK(j["diagnostics"]["diameter_mm"].get<double>() == Approx(31.25).epsilon(1e-14));
  const auto t = run_mixtool(base({"--gyrations", "1", "--mould-dmax", "2.5", "--replicates", "1", "--threads", "1",
                                   "--shape", "sphere"}));
  CHECK(t.out.find("mould D = 31.2 mm (2.50 d_max, d_max = 12.5 mm the gradation's maximum size") != std::string::npos);

  const auto e = run_json(base({"--gyrations", "1", "--extrapolate-dmax", "3,2.5", "--replicates", "1", "--threads", "1",
                                "--shape", "sphere", "--format", "json"}));
  CHECK(e["diagnostics"]["diameter_mm"].get<double>() == 150.0);
  const auto& m = e["curve"][0]["moulds"];
  REQUIRE(m.size() == 2);
  CHECK(m[0]["diameter_mm"].get<double>() == Approx(2.5 * 12.5).epsilon(1e-14));  // sorted
  CHECK(m[1]["diameter_mm"].get<double>() == Approx(3.0 * 12.5).epsilon(1e-14));

  // the library's field names come back as the flags
  for (auto [args, flag] : {std::pair{std::vector<std::string>{"--mould-dmax", "1.5"}, "--mould-dmax 1.5"},
                            {{"--mould-dmax", "nan"}, "--mould-dmax nan"},
                            {{"--mould-dmax", "1e6"}, "--mould-dmax 1000000: a 1.25e+07 mm mould"},
                            {{"--extrapolate-dmax", "3,1.5"}, "--extrapolate-dmax 1.5"},
                            {{"--extrapolate-dmax", "3,100"}, "--extrapolate-dmax 100"},
                            {{"--extrapolate-dmax", "3"}, "--extrapolate-dmax 3: give two or more"},
                            {{"--extrapolate-dmax", "3,x"}, "--extrapolate-dmax 'x'"}}) {
    auto a = base({"--gyrations", "1", "--replicates", "1"});
    a.insert(a.end(), args.begin(), args.end());
    const auto r = run_mixtool(a);
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.rfind(std::string("mixtool: error: ") + flag, 0) == 0);
    CHECK(r.out.empty());
  }
  CHECK(run_mixtool(base({"--mould-dmax", "3", "--particles", "100"})).code == 2);
  CHECK(run_mixtool(base({"--mould-dmax", "3", "--diameter-mm", "60"})).code == 2);
  CHECK(run_mixtool(base({"--extrapolate-dmax", "3,4", "--extrapolate-from", "300,1000"})).code == 2);
}

TEST_CASE("dem predict --full-size: 150 mm by extrapolation with the full-size calibration", "[cli][dem]") {
  // tiny moulds instead of the 300/2000 particles of the real route, to keep this fast
  auto j = run_json(base({"--gyrations", "1", "--full-size", "--extrapolate-from", "40,80", "--replicates", "1",
                          "--threads", "1", "--shape", "sphere", "--format", "json"}));
  CHECK(j["diagnostics"]["diameter_mm"].get<double>() == 150.0);
  CHECK(j["diagnostics"]["fam_scale"].get<double>() == Approx(3.422e6));
  CHECK(j["diagnostics"]["stiffness_reduction"].get<double>() == 100.0);  // the numerics of its calibration
  CHECK(j["diagnostics"]["friction"].get<double>() == Approx(0.4569));
  CHECK(j["curve"][0]["moulds"].size() == 2);
  // an option given explicitly wins over the full-size setting
  j = run_json(base({"--gyrations", "1", "--full-size", "--extrapolate-from", "40,80", "--friction", "0.2",
                     "--diameter-mm", "100", "--replicates", "1", "--threads", "1", "--shape", "sphere", "--format",
                     "json"}));
  CHECK(j["diagnostics"]["friction"].get<double>() == Approx(0.2));
  CHECK(j["diagnostics"]["diameter_mm"].get<double>() == 100.0);
  CHECK(j["diagnostics"]["fam_scale"].get<double>() == Approx(3.422e6));
  // one mould of a given size is not the full-size route
  CHECK(run_mixtool(base({"--full-size", "--particles", "100"})).code != 0);
}

TEST_CASE("dem calibrate fits the FAM scale to a measured curve end to end", "[cli][dem]") {
  // Cat 3 N50 inputs (Table 5.3 gradation, Table 4.1 volumetrics) against Eq 4.4 (Table 4.2);
  // tiny sphere specimens and three evaluations keep this fast
  std::vector<std::string> a{"dem", "calibrate", "--gradation", "datasets/indiana_sp5_mix_design.csv", "--pb", "6.0",
                             "--gsb", "2.692", "--gb", "1.03", "--gmm", "2.537", "--measured-model",
                             "datasets/compaction_model_params.csv", "--curve", "Cat3:N50", "--gyrations", "2",
                             "--particles", "60", "--shape", "sphere", "--replicates", "1", "--threads", "1",
                             "--stiffness-reduction", "100", "--fit", "fam_scale", "--fam-scale", "1e6",
                             "--initial-step", "0.3", "--max-evaluations", "3"};
  auto args = a;
  args.push_back("--format");
  args.push_back("json");
  const auto j = run_json(args);
  CHECK(j["evaluations"] == 3);
  const auto& h = j["history"];
  REQUIRE(h.size() == 3);
  CHECK(h[0]["fam_scale"].get<double>() == Approx(1e6).epsilon(1e-12));
  CHECK(h[1]["fam_scale"].get<double>() == Approx(1e6 * std::exp(0.3)).epsilon(1e-12));  // --initial-step
  double best = 1e300, best_fam = 0;
  for (const auto& e : h) {
    CHECK(e["friction"].get<double>() == Approx(0.1266));  // not fitted: the default (GyratorySettings)
    if (e["rmse_percent_gmm"].get<double>() < best) {
      best = e["rmse_percent_gmm"];
      best_fam = e["fam_scale"];
    }
  }
  CHECK(j["rmse_percent_gmm"].get<double>() == best);
  CHECK(j["fam_scale"].get<double>() == best_fam);
  CHECK(j["measured"].get<std::string>().find("Cat3:N50") != std::string::npos);

  // bad inputs: a parameter it cannot fit, a bad step, no measured curve
  args = a;
  args[args.size() - 7] = "fam_scale,viscosity";  // --fit
  auto r = run_mixtool(args);
  CHECK(r.code == 2);
  CHECK(r.err.find("--fit 'viscosity'") != std::string::npos);
  args = a;
  args[args.size() - 3] = "-0.3";  // --initial-step
  r = run_mixtool(args);
  CHECK(r.code == 2);
  CHECK(r.err.find("--initial-step") != std::string::npos);
  args = a;
  args.erase(args.begin() + 12, args.begin() + 16);  // --measured-model FILE --curve NAME
  r = run_mixtool(args);
  CHECK(r.code == 2);
  CHECK(r.err.find("needs a measured curve") != std::string::npos);
  args = a;
  args.back() = "1";  // --max-evaluations below the starting simplex (ran anyway before)
  r = run_mixtool(args);
  CHECK(r.code == 2);
  CHECK(r.err.find("--max-evaluations 1: need 2..10000") != std::string::npos);
}

TEST_CASE("dem predict: 0 % passing on every sieve is bad input naming the cell (issue 20)", "[cli][dem]") {
  const std::string path = cli_temp_file("sieve_mm,percent_passing\n12.5,0\n19,0\n4.75,0\n0.075,0\n");
  auto args = base({"--particles", "20", "--gyrations", "1", "--replicates", "1"});
  args[3] = path;
  args.erase(args.begin() + 4, args.begin() + 6);  // --blend rep_sp5
  const auto r = run_mixtool(args);
  CHECK(r.code == 2);
  // The reader of `mixtool gradation`: the gradation is named by the file's stem.
  const std::string stem = std::filesystem::path(path).stem().string();
  CHECK(r.err == "mixtool: error: " + path + ":3:2 (column 'percent_passing'): gradation '" + stem +
                 "': 0 % passes every sieve: there is no material to grade (is this % retained, or an empty "
                 "record?)\n");
  std::remove(path.c_str());
}

TEST_CASE("dem predict reads gradations as mixtool gradation does", "[cli][dem]") {
  // A % passing that grows on a smaller sieve is named by its cell.
  const std::string up = cli_temp_file("sieve_mm,percent_passing\n12.5,100\n9.5,90\n4.75,95\n2.36,40\n");
  auto args = base({"--particles", "20", "--gyrations", "1", "--replicates", "1"});
  args[3] = up;
  args.erase(args.begin() + 4, args.begin() + 6);  // --blend rep_sp5
  auto r = run_mixtool(args);
  CHECK(r.code == 2);
  CHECK(r.err.find(up + ":4:2 (column 'percent_passing'): gradation '") == 16);
  CHECK(r.err.find("95 % passing the 4.75 mm (#4) sieve exceeds 90 % passing the larger 9.5 mm") != std::string::npos);
  std::remove(up.c_str());
  // Gradations grouped by another column than 'blend' are chosen by --blend.
  const std::string two = cli_temp_file(
      "mix,sieve_mm,percent_passing\nA,12.5,100\nA,9.5,90\nA,4.75,60\nA,2.36,40\n"
      "B,12.5,100\nB,9.5,80\nB,4.75,50\nB,2.36,30\n");
  args[3] = two;
  r = run_mixtool(args);
  CHECK(r.code == 2);
  CHECK(r.err.find("several gradations (A, B); choose one with --blend") != std::string::npos);
  args.insert(args.begin() + 4, {"--blend", "C"});
  r = run_mixtool(args);
  CHECK(r.code == 2);
  CHECK(r.err.find("no blend 'C' (have A, B)") != std::string::npos);
  std::remove(two.c_str());
}

TEST_CASE("dem predict --measured: impossible measured values name the cell", "[cli][dem]") {
  for (auto [body, message] :
       {std::pair{"1,180\n", ":2:2 (column 'percent_gmm'): 180 %Gmm is outside (0, 100]"},
        {"1,80\n2.5,81\n", ":3:1 (column 'gyration'): gyration 2.5 is not a whole number >= 1"}}) {
    const std::string path = cli_temp_file(std::string("gyration,percent_gmm\n") + body);
    const auto r = run_mixtool(base({"--particles", "20", "--gyrations", "1", "--replicates", "1", "--measured", path.c_str()}));
    INFO(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(path + message) != std::string::npos);
    std::remove(path.c_str());
  }
}

// Issue 22 item 7: --vtk writes a ParaView time series per specimen: a .pvd listing every
// .vtp (particles as part 0, the mould as part 1, timestep = gyration), the particle
// arrays one value (or vector) per point, and the plate pressure in the field data.
namespace {
// the text between the first <tag ...> whose Name attribute is `name` and its </DataArray>
std::vector<double> data_array(const std::string& xml, const std::string& name, std::size_t* points) {
  const auto piece = xml.find("NumberOfPoints=\"");
  *points = std::stoul(xml.substr(piece + 16));
  const auto at = xml.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const auto open = xml.find('>', at) + 1, close = xml.find("</DataArray>", open);
  std::istringstream in(xml.substr(open, close - open));
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}
// well-formed enough for ParaView's parser: declaration, and every element closed in order
bool balanced_xml(const std::string& xml) {
  if (xml.rfind("<?xml", 0) != 0) return false;
  std::vector<std::string> stack;
  for (std::size_t i = xml.find("?>"); (i = xml.find('<', i)) != std::string::npos;) {
    const auto end = xml.find('>', i);
    if (end == std::string::npos) return false;
    const std::string tag = xml.substr(i + 1, end - i - 1);
    i = end;
    if (tag.empty()) return false;
    if (tag[0] == '/') {
      if (stack.empty() || stack.back() != tag.substr(1)) return false;
      stack.pop_back();
    } else if (tag.back() != '/') {
      stack.push_back(tag.substr(0, tag.find(' ')));
    }
  }
  return stack.empty();
}
std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}
}  // namespace

TEST_CASE("dem predict --vtk writes a .pvd time series with the mould and the particle data", "[cli][dem]") {
  const auto dir = std::filesystem::temp_directory_path() / fmt::format("mixtool_vtk_{}", ::getpid());
  std::filesystem::remove_all(dir);
  const auto j = run_json(base({"--particles", "30", "--gyrations", "2", "--replicates", "2", "--threads", "1",
                                "--shape", "sphere", "--vtk", dir.string().c_str(), "--format", "json"}));
  std::set<std::string> vtp;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".vtp") vtp.insert(e.path().filename().string());
  CHECK(vtp.size() == 2 * 2 * 2);  // specimens × gyrations × (particles, mould)
  std::set<std::string> listed;
  for (int specimen = 1; specimen <= 2; ++specimen) {
    const std::string pvd = slurp(dir / fmt::format("specimen{}.pvd", specimen));
    REQUIRE(balanced_xml(pvd));
    CHECK(pvd.find("type=\"Collection\"") != std::string::npos);
    for (std::size_t at = 0; (at = pvd.find("file=\"", at)) != std::string::npos; at += 6)
      listed.insert(pvd.substr(at + 6, pvd.find('"', at + 6) - at - 6));
    for (int gyr = 1; gyr <= 2; ++gyr) {
      const std::string p = slurp(dir / fmt::format("specimen{}_N{:03d}.vtp", specimen, gyr));
      REQUIRE(balanced_xml(p));
      std::size_t n = 0;
      CHECK(data_array(p, "radius", &n).size() == n);
      CHECK(n >= 30);
      CHECK(data_array(p, "particle", &n).size() == n);
      CHECK(data_array(p, "velocity", &n).size() == 3 * n);
      CHECK(data_array(p, "contacts", &n).size() == n);
      CHECK(data_array(p, "fam_gap", &n).size() == n);
      const auto pressure = data_array(p, "plate_pressure_kPa", &n);
      REQUIRE(pressure.size() == 1);
      CHECK(pressure[0] == Approx(j["curve"][gyr - 1]["pressure_kPa"].get<double>()).epsilon(0.05));  // its specimen vs the mean
      const std::string m = slurp(dir / fmt::format("specimen{}_mould_N{:03d}.vtp", specimen, gyr));
      REQUIRE(balanced_xml(m));
      CHECK(m.find("NumberOfPolys=\"50\"") != std::string::npos);  // 48 wall quads and two plates
    }
  }
  CHECK(listed == vtp);  // the .pvd files list every .vtp, and only those
  std::filesystem::remove_all(dir);
}

namespace {
// The JSON of a run without its wall time (the only field a run's timing changes).
nlohmann::json without_wall(nlohmann::json j) {
  j["diagnostics"].erase("wall_seconds");
  return j;
}
}  // namespace

TEST_CASE("dem predict --replicates as tasks: serial, --jobs 2, mpirun -np 3 and --resume give identical JSON",
          "[cli][dem]") {
  const auto args = base({"--particles", "40", "--gyrations", "5", "--shape", "sphere", "--replicates", "3",
                          "--format", "json"});
  auto with = [&](std::initializer_list<const char*> extra) {
    auto a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto serial = run_json(with({"--jobs", "1", "--threads", "1"}));
  REQUIRE(serial["curve"].size() == 5);
  // three seeds: the replicates differ (a spread), so the comparisons below see each one
  CHECK(serial["curve"][4]["percent_gmm_sd"].get<double>() > 0);
  CHECK(serial["curve"][4]["percent_gmm_min"].get<double>() < serial["curve"][4]["percent_gmm_max"].get<double>());
  const auto concurrent = run_json(with({"--jobs", "2", "--threads", "2"}));
  CHECK(without_wall(concurrent) == without_wall(serial));

  // --state: every replicate appended; a state cut to one finished replicate resumes to
  // the same JSON, running only the two others
  const auto state = (std::filesystem::temp_directory_path() / fmt::format("dem_state_{}", ::getpid())).string();
  std::filesystem::remove(state);
  auto stated = with({"--threads", "1", "--state"});
  stated.push_back(state);
  CHECK(without_wall(run_json(stated)) == without_wall(serial));
  std::vector<std::string> lines;
  {
    std::istringstream s(cli_slurp(state));
    for (std::string l; std::getline(s, l);) lines.push_back(l);
  }
  REQUIRE(lines.size() == 4);  // header + 3 replicates
  CHECK(lines[0].rfind("# mixtool state v1 fingerprint ", 0) == 0);
  {
    std::ofstream f(state, std::ios::trunc);
    f << lines[0] << "\n" << lines[2] << "\n" << lines[3].substr(0, lines[3].size() / 2);  // the last cut by a kill
  }
  stated.push_back("--resume");
  auto resumed = run_mixtool(stated);
  INFO(resumed.err);
  REQUIRE(resumed.code == 0);
  CHECK(resumed.err.find("1 of 3 replicates from the state file") != std::string::npos);
  // the JSON carries each replicate's own wall time, so even it is the serial run's for
  // the replicate read back; the curves are the same bits
  CHECK(without_wall(nlohmann::json::parse(resumed.out)) == without_wall(serial));
  std::size_t tasks = 0;
  {
    std::istringstream s(cli_slurp(state));
    for (std::string l; std::getline(s, l);) tasks += l.rfind("task ", 0) == 0;
  }
  CHECK(tasks == 3);
  // without --resume an existing state is not overwritten; another run's state is refused
  stated.pop_back();
  auto refused = run_mixtool(stated);
  CHECK(refused.code != 0);
  CHECK(refused.err.find("the state file exists") != std::string::npos);
  auto other = stated;
  other.push_back("--resume");
  other.push_back("--seed");
  other.push_back("7");
  refused = run_mixtool(other);
  CHECK(refused.code != 0);
  CHECK(refused.err.find("belongs to another run") != std::string::npos);
  CHECK(run_mixtool(with({"--resume"})).err == "mixtool: error: --resume needs --state FILE\n");
  std::filesystem::remove(state);

  // mpirun: rank 0 hands the replicates to two workers
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    WARN("mpirun not found: the MPI run is not tested");
    return;
  }
  const auto out = state + ".out", err = state + ".err";
  std::string cmd = fmt::format("cd '{}' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 3 '{}'",
                                MIX_SOURCE_DIR, MIXTOOL_PATH);
  for (const auto& a : args) cmd += " '" + a + "'";
  const int code = std::system((cmd + " >'" + out + "' 2>'" + err + "'").c_str());
  const std::string mpi_err = cli_slurp(err);
  INFO(mpi_err);
  if (mpi_err.find("built without MPI") != std::string::npos) {
    WARN("this mixtool was built without MPI: the MPI run is not tested");
  } else {
    REQUIRE(code == 0);
    CHECK(mpi_err.find("replicate 3/3") != std::string::npos);
    CHECK(without_wall(nlohmann::json::parse(cli_slurp(out))) == without_wall(serial));
  }
  std::filesystem::remove(out);
  std::filesystem::remove(err);
}

// The text preamble's wall time is the run's elapsed time; it once printed the specimens'
// own times summed, which with specimens at once exceeds the time the run took. Three
// replicates at once: the printed wall time is at most what the caller measured, and the
// summed time stands beside it, named.
TEST_CASE("dem predict: the wall time printed is the run's, the specimens' summed time beside it", "[cli][dem]") {
  const auto args = base({"--particles", "40", "--gyrations", "3", "--shape", "sphere", "--replicates", "3",
                          "--jobs", "3", "--threads", "2"});
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = run_mixtool(args);
  const double outer = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(r.out << r.err);
  REQUIRE(r.code == 0);
  const auto at = r.out.find("wall time ");
  REQUIRE(at != std::string::npos);
  double wall = 0, summed = 0;
  REQUIRE(std::sscanf(r.out.c_str() + at, "wall time %lf s (the specimens' own times summed: %lf s)", &wall, &summed) == 2);
  CHECK(wall > 0);
  CHECK(wall <= outer + 0.05);  // printed to 0.1 s
  CHECK(summed > 0);
}

TEST_CASE("dem predict --extrapolate-from: replicates as tasks give the serial run's JSON", "[cli][dem]") {
  const auto args = base({"--gyrations", "2", "--extrapolate-from", "60,30", "--diameter-mm", "150", "--replicates", "2",
                          "--shape", "sphere", "--format", "json"});
  auto serial_args = args, concurrent_args = args;
  for (const char* a : {"--jobs", "1", "--threads", "1"}) serial_args.push_back(a);
  for (const char* a : {"--jobs", "2", "--threads", "2"}) concurrent_args.push_back(a);
  const auto serial = run_json(serial_args);
  REQUIRE(serial["curve"].size() == 2);
  REQUIRE(serial["curve"][0]["moulds"].size() == 2);
  CHECK(without_wall(run_json(concurrent_args)) == without_wall(serial));
}

TEST_CASE("dem calibrate: each evaluation's specimens as tasks, serially, --jobs 2 and mpirun -np 3 give identical JSON",
          "[cli][dem]") {
  // Cat 3 N50 (Table 5.3 gradation, Table 4.1 volumetrics) against Eq 4.4 (Table 4.2): tiny
  // sphere specimens, two replicates, a simplex of two parameters and one more point
  const std::vector<std::string> args{
      "dem", "calibrate", "--gradation", "datasets/indiana_sp5_mix_design.csv", "--pb", "6.0", "--gsb", "2.692", "--gb",
      "1.03", "--gmm", "2.537", "--measured-model", "datasets/compaction_model_params.csv", "--curve", "Cat3:N50",
      "--gyrations", "3", "--particles", "40", "--shape", "sphere", "--replicates", "2", "--fit", "fam_scale,friction",
      "--initial-step", "0.3", "--max-evaluations", "4", "--format", "json"};
  auto with = [&](std::initializer_list<const char*> extra) {
    auto a = args;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const auto serial_run = run_mixtool(with({"--jobs", "1", "--threads", "1"}));
  INFO(serial_run.err);
  REQUIRE(serial_run.code == 0);
  const auto serial = nlohmann::json::parse(serial_run.out);
  REQUIRE(serial["history"].size() == 4);
  // the search moved (different parameters, different RMSE), so each evaluation is compared
  CHECK(serial["history"][0]["rmse_percent_gmm"] != serial["history"][1]["rmse_percent_gmm"]);
  CHECK(serial["history"][3]["rmse_percent_gmm"].get<double>() < 1000);  // no diverged point
  const auto concurrent = run_mixtool(with({"--jobs", "2", "--threads", "2"}));
  REQUIRE(concurrent.code == 0);
  CHECK(concurrent.out == serial_run.out);  // byte for byte (calibrate's JSON has no wall time)
  CHECK(run_mixtool(with({"--jobs", "-1"})).err.find("--jobs -1: must be at least 1") != std::string::npos);

  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) {
    WARN("mpirun not found: the MPI run is not tested");
    return;
  }
  const auto base = (std::filesystem::temp_directory_path() / fmt::format("dem_calibrate_mpi_{}", ::getpid())).string();
  const auto out = base + ".out", err = base + ".err";
  std::string cmd = fmt::format("cd '{}' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 3 '{}'",
                                MIX_SOURCE_DIR, MIXTOOL_PATH);
  for (const auto& a : with({"--threads", "1"})) cmd += " '" + a + "'";
  const int code = std::system((cmd + " >'" + out + "' 2>'" + err + "'").c_str());
  const std::string mpi_err = cli_slurp(err);
  INFO(mpi_err);
  if (mpi_err.find("built without MPI") != std::string::npos) {
    WARN("this mixtool was built without MPI: the MPI run is not tested");
  } else {
    REQUIRE(code == 0);
    CHECK(cli_slurp(out) == serial_run.out);
    // rank 0 alone ran the search: one progress line per evaluation
    std::size_t lines = 0;
    for (auto at = mpi_err.find("evaluation "); at != std::string::npos; at = mpi_err.find("evaluation ", at + 1)) ++lines;
    CHECK(lines == 4);
  }
  std::filesystem::remove(out);
  std::filesystem::remove(err);
}

namespace {
// The "task INDEX KEY ..." lines of a state file.
std::vector<std::string> state_tasks(const std::string& path) {
  std::vector<std::string> lines;
  std::istringstream s(cli_slurp(path));
  for (std::string line; std::getline(s, line);)
    if (line.rfind("task ", 0) == 0) lines.push_back(line);
  return lines;
}
}  // namespace

TEST_CASE("dem calibrate --state / --resume: a killed calibration resumes to the same JSON without re-running specimens",
          "[cli][dem]") {
  // the calibration of the test above: 4 evaluations x 2 specimens = 8 tasks
  const std::vector<std::string> args{
      "dem", "calibrate", "--gradation", "datasets/indiana_sp5_mix_design.csv", "--pb", "6.0", "--gsb", "2.692", "--gb",
      "1.03", "--gmm", "2.537", "--measured-model", "datasets/compaction_model_params.csv", "--curve", "Cat3:N50",
      "--gyrations", "3", "--particles", "40", "--shape", "sphere", "--replicates", "2", "--fit", "fam_scale,friction",
      "--initial-step", "0.3", "--max-evaluations", "4", "--format", "json", "--threads", "1"};
  const auto plain = run_mixtool(args);
  INFO(plain.err);
  REQUIRE(plain.code == 0);
  const auto base = (std::filesystem::temp_directory_path() / fmt::format("dem_calibrate_state_{}", ::getpid())).string();
  const auto state = base + ".state", out = base + ".out", err = base + ".err";
  std::filesystem::remove(state);
  auto stated = args;
  stated.insert(stated.end(), {"--jobs", "1", "--state", state});

  // killed after three specimens (the second evaluation's first one)
  const pid_t pid = cli_spawn(mixtool_argv(stated), out, err);
  for (int i = 0; i < 3000 && state_tasks(state).size() < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const auto before = state_tasks(state);
  INFO(cli_slurp(err));
  REQUIRE(WIFSIGNALED(status));
  REQUIRE(before.size() >= 3);
  REQUIRE(before.size() < 8);
  CHECK(cli_slurp(state).rfind("# mixtool state v1 fingerprint ", 0) == 0);

  stated.push_back("--resume");
  const auto resumed = run_mixtool(stated);
  INFO(resumed.err);
  REQUIRE(resumed.code == 0);
  CHECK(resumed.out == plain.out);  // byte for byte: the search replayed its path
  CHECK(resumed.err.find(fmt::format("{} of 8 specimens from the state file", before.size())) != std::string::npos);
  // no finished specimen was run again: each of the 8 once, the earlier lines kept as written
  const auto after = state_tasks(state);
  REQUIRE(after.size() == 8);
  std::set<std::string> keys;
  for (std::size_t i = 0; i < after.size(); ++i) {
    keys.insert(after[i].substr(0, after[i].find(' ', 5)));
    if (i < before.size()) CHECK(after[i] == before[i]);
  }
  CHECK(keys.size() == 8);
  // a finished calibration resumes without running anything
  const auto again = run_mixtool(stated);
  REQUIRE(again.code == 0);
  CHECK(again.out == plain.out);
  CHECK(again.err.find("8 of 8 specimens from the state file") != std::string::npos);
  CHECK(state_tasks(state).size() == 8);

  // another calibration's state file is refused; so is an existing one without --resume
  auto other = stated;
  *(std::find(other.begin(), other.end(), "0.3")) = "0.4";
  const auto wrong = run_mixtool(other);
  CHECK(wrong.code == 2);
  CHECK(wrong.err.find("belongs to another run") != std::string::npos);
  stated.pop_back();
  const auto refused = run_mixtool(stated);
  CHECK(refused.code == 4);
  CHECK(refused.err.find("the state file exists") != std::string::npos);
  // a recorded specimen whose parameters are not the search's evaluation (an edited file)
  {
    auto lines = state_tasks(state);
    std::istringstream s(cli_slurp(state));
    std::string header;
    std::getline(s, header);
    auto& l = lines[2];  // task 2 eval2/seed1 SECONDS COUNT FAM_SCALE ...
    std::size_t at = 0;
    for (int k = 0; k < 5; ++k) at = l.find(' ', at) + 1;
    l.replace(at, l.find(' ', at) - at, "0x1p+0");
    std::ofstream f(state, std::ios::trunc);
    f << header << '\n';
    for (const auto& x : lines) f << x << '\n';
  }
  stated.push_back("--resume");
  const auto edited = run_mixtool(stated);
  CHECK(edited.code == 2);
  CHECK(edited.err.find("eval2/seed1 was recorded with other parameters than the search's evaluation 2") != std::string::npos);
  auto no_state = args;
  no_state.push_back("--resume");
  CHECK(run_mixtool(no_state).err == "mixtool: error: --resume needs --state FILE\n");

  // under MPI: resumed from the first three specimens (and half a line, as a kill leaves it)
  if (std::system("command -v mpirun >/dev/null 2>&1") == 0) {
    std::filesystem::remove(state);
    const auto fresh = run_mixtool(stated);  // --resume on a missing file starts it
    REQUIRE(fresh.code == 0);
    CHECK(fresh.out == plain.out);
    auto lines = state_tasks(state);
    REQUIRE(lines.size() == 8);
    const std::string header = cli_slurp(state).substr(0, cli_slurp(state).find('\n'));
    {
      std::ofstream f(state, std::ios::trunc);
      f << header << '\n' << lines[0] << '\n' << lines[1] << '\n' << lines[2] << '\n' << lines[3].substr(0, 40);
    }
    std::string cmd = fmt::format("cd '{}' && OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 3 '{}'",
                                  MIX_SOURCE_DIR, MIXTOOL_PATH);
    for (const auto& a : stated) cmd += " '" + a + "'";
    const int code = std::system((cmd + " >'" + out + "' 2>'" + err + "'").c_str());
    const std::string mpi_err = cli_slurp(err);
    INFO(mpi_err);
    if (mpi_err.find("built without MPI") != std::string::npos) {
      WARN("this mixtool was built without MPI: the MPI resume is not tested");
    } else {
      REQUIRE(code == 0);
      CHECK(cli_slurp(out) == plain.out);
      CHECK(mpi_err.find("3 of 8 specimens from the state file") != std::string::npos);
      CHECK(state_tasks(state).size() == 8);
    }
  } else {
    WARN("mpirun not found: the MPI resume is not tested");
  }
  for (const auto& f : {state, out, err}) std::filesystem::remove(f);
}
