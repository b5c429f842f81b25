// The DEM's specimens as tasks (mix/dem/tasks.hpp): the same numbers as one
// simulate_replicates / calibrate call, whatever order and runner the tasks ran on.
#include "mix/dem/tasks.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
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
  // the mould in d_max is part of the fingerprint only when it sizes the mould
  auto s = tiny();
  REQUIRE(s.particles > 0);
  auto other = s;
  other.mould_diameter_dmax = 4;
  CHECK(replicates_canonical_text(mix, s, 2) == replicates_canonical_text(mix, other, 2));
  s.particles = other.particles = 0;
  s.diameter_mm = other.diameter_mm = 0;
  CHECK(replicates_canonical_text(mix, s, 2) != replicates_canonical_text(mix, other, 2));
  // the fines-packing law: in the fingerprint when set, absent (the old text) when 0
  auto cpm = s;
  cpm.fines_packing_ratio = 1.031214;
  const auto plain = replicates_canonical_text(mix, s, 2), with = replicates_canonical_text(mix, cpm, 2);
  CHECK(plain != with);
  CHECK(plain.find("fines_packing_ratio") == std::string::npos);
  CHECK(with.find("fines_packing_ratio") != std::string::npos);
  // the FAM warm start always (the default changed under runs of an unchanged step)
  auto ws = s;
  ws.fam_warm_start = FamWarmStart::previous;
  CHECK(plain.find("fam_start extrapolated\n") != std::string::npos);
  CHECK(replicates_canonical_text(mix, ws, 2).find("fam_start previous\n") != std::string::npos);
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
