// The DEM's specimens as tasks (mix/dem/tasks.hpp): the same numbers as one
// simulate_replicates / calibrate call, whatever order and runner the tasks ran on.
#include "mix/dem/tasks.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <string>
#include <unistd.h>
#include <vector>

#include "mix/error.hpp"

#include "dem/mixes.hpp"

using namespace mix::dem;
namespace tasks = mix::tasks;

namespace {
using testing::indiana_n50;
GyratorySettings tiny() {
  GyratorySettings s;
  s.particles = 40;
  s.gyrations = 3;
  s.shape = Shape::sphere;
  s.threads = 1;
  return s;
}

// A stand-in for a distributed runner: tasks run in reverse order (as workers may return
// them), every payload recorded.
struct ReversedRunner final : tasks::Runner {
  std::vector<std::vector<std::string>> batches;  // payloads per run() call
  int processes() const override { return 3; }
  std::vector<tasks::Output> run(const std::vector<std::string>& keys, const std::vector<std::string>& payloads,
                                 const tasks::PayloadWork& work, std::vector<std::optional<tasks::Output>> done,
                                 const tasks::Options& options) override {
    batches.push_back(payloads);
    done.resize(keys.size());
    for (std::size_t i = keys.size(); i-- > 0;)
      if (!done[i]) {
        done[i] = tasks::decode(tasks::encode(work(i, payloads[i])));  // through the wire format
        if (options.on_finished) options.on_finished(i, *done[i]);
      }
    std::vector<tasks::Output> out;
    for (auto& d : done) out.push_back(*d);
    return out;
  }
};

struct WorkerRunner final : tasks::Runner {
  int served = 0;
  bool worker() const override { return true; }
  int processes() const override { return 3; }
  std::vector<tasks::Output> run(const std::vector<std::string>&, const std::vector<std::string>&,
                                 const tasks::PayloadWork&, std::vector<std::optional<tasks::Output>>,
                                 const tasks::Options&) override {
    FAIL("a worker is never asked to coordinate");
    return {};
  }
  void serve(const tasks::PayloadWork&) override { ++served; }
};

void same_runs(const ReplicateSummary& a, const ReplicateSummary& b) {
  REQUIRE(a.runs.size() == b.runs.size());
  CHECK(a.mean == b.mean);
  CHECK(a.stdev == b.stdev);
  for (std::size_t i = 0; i < a.runs.size(); ++i) {
    CHECK(a.runs[i].percent_gmm == b.runs[i].percent_gmm);
    CHECK(a.runs[i].height_mm == b.runs[i].height_mm);
    CHECK(a.runs[i].initial_percent_gmm == b.runs[i].initial_percent_gmm);
    CHECK(a.runs[i].steps == b.runs[i].steps);
  }
}
}  // namespace

TEST_CASE("dem tasks: a replicate survives the task output's text exactly", "[dem][tasks]") {
  const auto one = simulate_replicates(indiana_n50(), tiny(), 1);
  ReplicateSummary back;
  add_replicate(tasks::decode(tasks::encode(replicate_output(one))), 0, back);
  summarise_replicates(back);
  same_runs(back, one);
  CHECK(back.runs[0].wall_seconds == one.runs[0].wall_seconds);
  CHECK(back.runs[0].fam_solves == one.runs[0].fam_solves);
  auto cut = replicate_output(one);
  cut.values.pop_back();
  CHECK_THROWS_AS(add_replicate(cut, 0, back), mix::InputError);
  auto longer = replicate_output(one);
  longer.values.push_back(1);
  CHECK_THROWS_AS(add_replicate(longer, 0, back), mix::InputError);
}

TEST_CASE("dem tasks: predict_replicates gives simulate_replicates' numbers on any runner", "[dem][tasks]") {
  const auto mix = indiana_n50();
  auto s = tiny();
  s.seed = 5;
  const auto direct = simulate_replicates(mix, s, 3);
  REQUIRE(direct.stdev.back() > 0);  // three different specimens
  ReplicateRequest r{mix, s, 3, 0, "", false, {}};
  std::vector<std::string> keys;
  r.on_finished = [&](std::size_t, std::size_t total, const std::string& key, double) {
    CHECK(total == 3);
    keys.push_back(key);
  };
  tasks::LocalRunner local;
  auto run = predict_replicates(r, local);
  REQUIRE(run);
  same_runs(run->summary, direct);
  CHECK(run->ran == 3);
  CHECK(run->jobs == 1);  // min(replicates, threads = 1)
  r.settings.threads = 2;  // 3 replicates on 2 threads: all three at once, one thread each
  run = predict_replicates(r, local);
  REQUIRE(run);
  CHECK(run->jobs == 3);
  same_runs(run->summary, direct);
  {
    ReplicateRequest two = r, four = r;  // as many as threads; twice as many: as many as threads
    two.on_finished = four.on_finished = {};
    two.replicates = 2;
    four.replicates = 4;
    CHECK(predict_replicates(two, local)->jobs == 2);
    CHECK(predict_replicates(four, local)->jobs == 2);
    four.jobs = 4;  // asked for: as asked
    CHECK(predict_replicates(four, local)->jobs == 4);
  }
  keys.clear();
  ReversedRunner reversed;
  run = predict_replicates(r, reversed);
  REQUIRE(run);
  same_runs(run->summary, direct);
  CHECK(run->jobs == 1);  // distributed: one task per process
  CHECK(keys == std::vector<std::string>{"seed7", "seed6", "seed5"});
  WorkerRunner worker;
  CHECK_FALSE(predict_replicates(r, worker));
  CHECK(worker.served == 1);
  r.jobs = -1;
  CHECK_THROWS_WITH(predict_replicates(r, local), Catch::Contains("jobs -1"));
}

TEST_CASE("dem tasks: a state file keeps finished replicates and a resume runs only the others", "[dem][tasks]") {
  const auto mix = indiana_n50();
  const auto path = (std::filesystem::temp_directory_path() / ("dem_tasks_state_" + std::to_string(::getpid()))).string();
  std::filesystem::remove(path);
  ReplicateRequest r{mix, tiny(), 2, 1, path, false, {}};
  tasks::LocalRunner local;
  const auto first = predict_replicates(r, local);
  REQUIRE(first);
  CHECK(first->ran == 2);
  r.resume = true;
  const auto again = predict_replicates(r, local);
  REQUIRE(again);
  CHECK(again->ran == 0);
  CHECK(again->from_state == 2);
  same_runs(again->summary, first->summary);
  r.settings.seed = 9;  // another run: its fingerprint differs
  CHECK_THROWS_AS(predict_replicates(r, local), mix::InputError);
  std::filesystem::remove(path);
  r.state_path.clear();  // resume without a file to continue is refused, naming the fields
  r.resume = true;
  CHECK_THROWS_WITH(predict_replicates(r, local), Catch::Contains("resume: needs state_path"));
  // a replicates' fingerprint adds the mix, gyrations, seed and count to the settings' text
  auto more = r.settings;
  more.gyrations += 1;
  CHECK(replicates_canonical_text(mix, r.settings, 2) != replicates_canonical_text(mix, more, 2));
  CHECK(replicates_canonical_text(mix, r.settings, 2) != replicates_canonical_text(mix, r.settings, 3));
  auto richer = mix;
  richer.pb_pct += 0.1;
  CHECK(replicates_canonical_text(mix, r.settings, 2) != replicates_canonical_text(richer, r.settings, 2));
}

TEST_CASE("dem tasks: the settings' fingerprint text names every field that changes a curve, and only those",
          "[dem][tasks]") {
  using Edit = std::function<void(GyratorySettings&)>;
  const GyratorySettings base;  // the defaults: a mould of mould_diameter_dmax, the FAM law
  REQUIRE(uses_mould_dmax(base));
  const auto text = settings_canonical_text(base);
  const std::vector<std::pair<const char*, Edit>> changing{
      {"mould_diameter_dmax", [](auto& s) { s.mould_diameter_dmax = 4; }},
      {"particles", [](auto& s) { s.particles = 300; }},
      {"diameter_mm", [](auto& s) { s.diameter_mm = 40; }},
      {"shape", [](auto& s) { s.shape = Shape::sphere; }},
      {"shape_ratio", [](auto& s) { s.shape_ratio = 0.4; }},
      {"viscosity_cP", [](auto& s) { s.viscosity_cP = 300; }},
      {"lubrication", [](auto& s) { s.lubrication = LubricationModel::newtonian; }},
      {"fam_scale", [](auto& s) { s.fam_scale *= 2; }},
      {"air_dilation", [](auto& s) { s.air_dilation = 0.9; }},
      {"fines_jamming_fraction", [](auto& s) { s.fines_jamming_fraction = 0.7473; }},
      {"fines_packing_ratio", [](auto& s) { s.fines_packing_ratio = kFinesPackingRatioCat3; }},
      {"fam_bingham_number", [](auto& s) { s.fam_bingham_number = 20; }},
      {"roughness_fraction", [](auto& s) { s.roughness_fraction = 0.04; }},
      {"time_compression", [](auto& s) { s.time_compression = 200; }},
      {"stiffness_reduction", [](auto& s) { s.stiffness_reduction = 4; }},
      {"dt_fraction", [](auto& s) { s.dt_fraction = 0.3; }},
      {"pressure_kPa", [](auto& s) { s.pressure_kPa = 500; }},
      {"tilt_deg", [](auto& s) { s.tilt_deg = 1.16; }},
      {"rpm", [](auto& s) { s.rpm = 60; }},
      {"height_ratio", [](auto& s) { s.height_ratio = 0.8; }},
      {"material.density", [](auto& s) { s.material.density = 2700; }},
      {"material.youngs", [](auto& s) { s.material.youngs = 30e9; }},
      {"material.poisson", [](auto& s) { s.material.poisson = 0.25; }},
      {"material.restitution", [](auto& s) { s.material.restitution = 0.3; }},
      {"material.friction", [](auto& s) { s.material.friction = 0.36; }},
      {"material.wall_friction", [](auto& s) { s.material.wall_friction = 0.2; }},
      {"checks.pressure_tolerance", [](auto& s) { s.checks.pressure_tolerance = 0.2; }},
      {"checks.max_inertial_number", [](auto& s) { s.checks.max_inertial_number = 0.02; }},
      {"checks.max_mean_overlap", [](auto& s) { s.checks.max_mean_overlap = 0.025; }},
      {"checks.max_overlap", [](auto& s) { s.checks.max_overlap = 0.1; }},
      {"checks.max_percent_gmm", [](auto& s) { s.checks.max_percent_gmm = 99; }},
      {"checks.max_solver_limit_fraction", [](auto& s) { s.checks.max_solver_limit_fraction = 0.05; }},
      {"fam_max_iterations", [](auto& s) { s.fam_max_iterations = 80; }},
      {"fam_warm_start", [](auto& s) { s.fam_warm_start = FamWarmStart::previous; }},
      {"extrapolation.particles", [](auto& s) { s.extrapolation.particles = {300, 1000}; }},
      {"extrapolation.diameters_dmax", [](auto& s) { s.extrapolation.diameters_dmax = {3.5, 5}; }},
  };
  for (const auto& [field, edit] : changing) {
    auto s = base;
    edit(s);
    INFO(field);
    CHECK(settings_canonical_text(s) != text);
  }
  // the extrapolation's target, once there are moulds to extrapolate from
  auto route = base;
  route.extrapolation.diameters_dmax = {3.5, 5};
  auto wider = route;
  wider.extrapolation.target_diameter_mm = 100;
  CHECK(settings_canonical_text(route) != settings_canonical_text(wider));
  // what does not change a curve does not change the text: threads, callbacks, the
  // effective step and start spelled out, a mould field the moulds do not use
  const std::vector<std::pair<const char*, Edit>> same{
      {"threads", [](auto& s) { s.threads = 2; }},
      {"gyrations (the replicates' text has it)", [](auto& s) { s.gyrations = 10; }},
      {"seed (the replicates' text has it)", [](auto& s) { s.seed = 7; }},
      {"progress", [](auto& s) { s.progress = [](double, const std::string&) {}; }},
      {"dt_fraction = the law's step", [](auto& s) { s.dt_fraction = kMaxDtFractionFam; }},
      {"fam_warm_start = the law's start", [](auto& s) { s.fam_warm_start = FamWarmStart::extrapolated; }},
      {"target_diameter_mm of a single mould", [](auto& s) { s.extrapolation.target_diameter_mm = 100; }},
  };
  for (const auto& [field, edit] : same) {
    auto s = base;
    edit(s);
    INFO(field);
    CHECK(settings_canonical_text(s) == text);
  }
  auto counted = base;
  counted.particles = 300;
  auto counted_dmax = counted;
  counted_dmax.mould_diameter_dmax = 4;  // unused: the count sizes the mould
  CHECK(settings_canonical_text(counted) == settings_canonical_text(counted_dmax));
  auto moulds = route;
  moulds.particles = 300;  // unused: the extrapolation's moulds are simulated
  CHECK(settings_canonical_text(route) == settings_canonical_text(moulds));
}

TEST_CASE("dem tasks: calibrate with specimens as tasks is the serial search, parameters in the payloads",
          "[dem][tasks]") {
  const auto mix = indiana_n50();
  const auto s = tiny();
  // Eq 4.4 with Table 4.2's Cat 3 N50 parameters would do; any smooth target serves here
  const std::vector<int> n{1, 2, 3};
  const std::vector<double> meas{80.0, 82.0, 83.5};
  CalibrationSettings cs;
  cs.fit_fam_scale = cs.fit_friction = true;
  cs.replicates = 2;
  cs.max_evaluations = 4;
  cs.initial_step = 0.3;
  const auto serial = calibrate(mix, s, n, meas, cs);
  REQUIRE(serial.history.size() == 4);
  ReversedRunner runner;
  const auto tasked = calibrate(mix, s, n, meas, cs, runner);
  REQUIRE(tasked);
  CHECK(tasked->history == serial.history);
  CHECK(tasked->fam_scale == serial.fam_scale);
  CHECK(tasked->rmse == serial.rmse);
  same_runs(tasked->best, serial.best);
  // one batch per evaluation, each of `replicates` tasks carrying that evaluation's parameters
  REQUIRE(runner.batches.size() == 4);
  for (std::size_t e = 0; e < 4; ++e) {
    REQUIRE(runner.batches[e].size() == 2);
    CHECK(runner.batches[e][0] == runner.batches[e][1]);
    const char* p = runner.batches[e][0].c_str();
    char* end = nullptr;
    CHECK(std::strtod(p, &end) == serial.history[e][0]);  // fam_scale
    CHECK(std::strtod(end, &end) == serial.history[e][1]);  // friction
    CHECK(std::strtod(end, &end) == serial.history[e][2]);  // shape ratio
  }
  WorkerRunner worker;
  CHECK_FALSE(calibrate(mix, s, n, meas, cs, worker));
  CHECK(worker.served == 1);
}
