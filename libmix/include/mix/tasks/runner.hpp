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

// Tasks a machine runs at once for `count` tasks of `threads_per_task` threads on
// `cores` cores: as many as fit (at least 1, at most count). bench/design_scale.sh
// measured 2 tasks x 1 thread faster than 1 task x 2 threads on 2 cores (docs/design.md).
int concurrent_tasks(std::size_t count, int threads_per_task, int cores);

}  // namespace mix::tasks
