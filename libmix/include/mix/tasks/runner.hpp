#pragma once
// Independent units of work (one DEM specimen each: a (candidate, Pb, seed) run of a
// design, one replicate of a prediction) run serially or concurrently on one machine.
// A task's output is plain numbers, encoded exactly (hexadecimal floating point), so a
// checkpoint file or an MPI message carries it without rounding: a task computed
// anywhere gives the same bits. No I/O here; checkpoint.hpp writes the state file.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mix::tasks {

struct Output {
  std::vector<double> values;  // the task's numbers (e.g. %Gmm at N = 1..Nmax)
  double seconds = 0;          // wall time of the task (not part of the result's identity)
};

// One line, no newline: "<seconds> <count> <value>..." with every number in %a form
// (exact round trip). decode throws InputError on anything else.
std::string encode(const Output& o);
Output decode(std::string_view text);

using Work = std::function<Output(std::size_t task)>;

struct Options {
  // Tasks running at the same time (each with its own per-task thread count); 1 = serial.
  int concurrent = 1;
  // Called once per finished task, one call at a time, in completion order (the
  // checkpoint appends here); an exception thrown by it stops the run like a failed task.
  std::function<void(std::size_t task, const Output&)> on_finished;
};

// Runs every task i with !done[i] (done may be empty = none finished), returns the
// outputs of all tasks in task order (done ones copied). The first exception of a task
// stops handing out new tasks; running ones finish (and are reported), then it is
// rethrown. Results do not depend on `concurrent`.
std::vector<Output> run_local(std::size_t count, const Work& work, std::vector<std::optional<Output>> done,
                              const Options& options);

// Where tasks run, for library functions that plan their own tasks (mix::dem's
// replicate and calibration tasks): on this machine (LocalRunner) or handed out by a
// coordinator to workers elsewhere (the CLI's MPI runner). A task is its index and a
// payload text: what a worker needs beyond the run's inputs, which every process holds
// (e.g. the parameters of a calibration evaluation). A coordinator may call run() many
// times (one batch per evaluation); workers serve() until it ends them.
using PayloadWork = std::function<Output(std::size_t task, const std::string& payload)>;

class Runner {
 public:
  virtual ~Runner() = default;
  // True on a process that only computes the tasks it is handed (an MPI worker rank).
  virtual bool worker() const { return false; }
  // Processes the tasks are spread over (1: this machine; each task then runs with the
  // caller's share of the threads, see `concurrent`).
  virtual int processes() const { return 1; }
  // Coordinator: runs every task i with !done[i] (done may be empty) with payloads[i]
  // and returns the outputs of all in task order, as run_local; keys name the tasks in
  // messages. options.concurrent applies on this machine only.
  virtual std::vector<Output> run(const std::vector<std::string>& keys, const std::vector<std::string>& payloads,
                                  const PayloadWork& work, std::vector<std::optional<Output>> done,
                                  const Options& options) = 0;
  // Worker: computes the tasks handed to it until the coordinator ends the run.
  virtual void serve(const PayloadWork& work) { (void)work; }
};

// run_local over the payloads.
class LocalRunner final : public Runner {
 public:
  std::vector<Output> run(const std::vector<std::string>& keys, const std::vector<std::string>& payloads,
                          const PayloadWork& work, std::vector<std::optional<Output>> done,
                          const Options& options) override;
};

// Tasks a machine runs at once for `count` tasks of `threads_per_task` threads on
// `cores` cores: as many as fit (at least 1, at most count). bench/design_scale.sh
// measured 2 tasks x 1 thread faster than 1 task x 2 threads on 2 cores (docs/design.md).
int concurrent_tasks(std::size_t count, int threads_per_task, int cores);

}  // namespace mix::tasks
