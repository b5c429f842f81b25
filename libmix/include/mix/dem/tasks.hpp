#pragma once
// The DEM's specimens as tasks (mix/tasks/runner.hpp; docs/design.md, Tasks): one
// replicate of a prediction (seed + r, every mould of an extrapolation) or one specimen
// of a calibration evaluation per task (both resumable from a state file), run on this machine or handed out by a
// coordinator (MPI) through a tasks::Runner. A replicate travels as a tasks::Output that
// holds every field of its GyratoryResult exactly, so where it ran changes no bit: the
// same seeds give the same results as one simulate_replicates call.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mix/dem/gyratory.hpp"
#include "mix/tasks/runner.hpp"

namespace mix::dem {

// One replicate (replicates = 1: its run and, with an extrapolation, its moulds) as a
// task output, and back: appends the replicate to `into` (runs, mould_runs). `moulds` is
// settings.extrapolation.particles.size(). InputError when the record does not fit.
tasks::Output replicate_output(const ReplicateSummary& one);
void add_replicate(const tasks::Output& output, std::size_t moulds, ReplicateSummary& into);

// The settings that decide a specimen's curve, as the text a state file's fingerprint is
// made of: every field of GyratorySettings but gyrations, seed, threads and the callbacks
// (the one serializer of the settings; `mixtool dem` and `mixtool design` both use it).
std::string settings_canonical_text(const GyratorySettings& settings);

// What decides the replicates' results (not threads, callbacks): the fingerprint text of
// a state file.
std::string replicates_canonical_text(const MixDesign& mix, const GyratorySettings& settings, int replicates);

struct ReplicateRequest {
  MixDesign mix;
  // seed: the first replicate's; threads: this machine's, split between the tasks
  // running at once (a distributed runner's tasks each use them all); progress and
  // snapshot as in simulate_replicates (progress on this machine only).
  GyratorySettings settings;
  int replicates = 3;
  int jobs = 0;                // replicates at once here; 0 = min(replicates to run, threads), or all of
                               // them, one thread each, when there are more than threads but fewer than twice as many
  std::string state_path;      // tasks::StateFile of finished replicates; empty = none
  bool resume = false;         // continue state_path (see tasks::StateFile)
  // Per finished replicate, on the coordinator: tasks finished (with those read back),
  // total, the task's key ("seed3"), its wall seconds.
  std::function<void(std::size_t finished, std::size_t total, const std::string& key, double seconds)> on_finished;
};

struct ReplicateRun {
  ReplicateSummary summary;   // summarised, as simulate_replicates returns it
  std::size_t from_state = 0; // replicates read back from the state file
  std::size_t ran = 0;        // replicates run now
  int jobs = 1;               // replicates at once on this machine
};

// The replicates of a prediction as tasks on `runner`. nullopt on a worker process
// (runner.worker(): it served the coordinator's tasks). Errors as simulate_replicates;
// InputError naming jobs, replicates or the state file.
std::optional<ReplicateRun> predict_replicates(const ReplicateRequest& request, tasks::Runner& runner);

// calibrate (gyratory.hpp) with each evaluation's specimens as tasks on `runner`: the
// coordinator runs the Nelder–Mead search and hands every evaluation's replicates, with
// the evaluation's parameters in the task's payload, to the runner; workers compute
// specimens and never run the search. Results come back in task order, so the search
// sees the numbers of a serial run. `jobs` as ReplicateRequest::jobs. nullopt on a worker.
std::optional<CalibrationResult> calibrate(const MixDesign& mix, const GyratorySettings& start,
                                           const std::vector<int>& n_meas, const std::vector<double>& meas_percent_gmm,
                                           const CalibrationSettings& cs, tasks::Runner& runner, int jobs = 0);

// The same with a state file (docs/design.md, Tasks): every finished specimen of every
// evaluation is appended (tasks::StateFile, task eval<E>/seed<S>, index (E - 1) R + r,
// with the evaluation's parameters ahead of the specimen's numbers), and a resumed run
// takes the finished specimens from it. Nelder–Mead is deterministic, so the resumed
// search asks for the same evaluations in the same order and its result is the one of
// an uninterrupted run; a recorded specimen whose parameters are not the evaluation's
// is an InputError (the file belongs to another search). The fingerprint covers the mix,
// every DEM setting but threads, the measured curve and the calibration settings.
struct CalibrationTasks {
  int jobs = 0;             // as ReplicateRequest::jobs
  std::string state_path;   // empty = none
  bool resume = false;      // continue state_path (see tasks::StateFile)
};
struct CalibrationRun {
  CalibrationResult result;
  std::size_t from_state = 0;  // specimens read back from the state file
  std::size_t ran = 0;         // specimens run now
};
std::optional<CalibrationRun> calibrate(const MixDesign& mix, const GyratorySettings& start, const std::vector<int>& n_meas,
                                        const std::vector<double>& meas_percent_gmm, const CalibrationSettings& cs,
                                        tasks::Runner& runner, const CalibrationTasks& tasks);

}  // namespace mix::dem
