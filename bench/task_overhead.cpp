// Coordination cost of the task layer: N trivial tasks (a 160-value curve each, no DEM)
// through the local runner or, under mpirun, through the MPI coordinator (tools/task_mpi),
// optionally appending each to a state file (fsync per task). Prints the wall time per
// task, which is then all coordination (bench/design_scale.sh):
//   task-overhead [TASKS] [STATE_FILE]            serial
//   mpirun -np 3 task-overhead [TASKS] [STATE]    rank 0 + 2 workers
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "mix/tasks/checkpoint.hpp"
#include "mix/tasks/runner.hpp"
#include "task_mpi.hpp"

int main(int argc, char** argv) {
  const std::size_t n = argc > 1 ? std::size_t(std::atol(argv[1])) : 1000;
  const std::string state_path = argc > 2 ? argv[2] : "";
  mixtool::mpi::Session session;
  std::vector<std::string> keys;
  for (std::size_t i = 0; i < n; ++i) keys.push_back(fmt::format("t{}", i));
  std::unique_ptr<mix::tasks::StateFile> state;
  if (!state_path.empty() && session.rank() == 0) {
    std::filesystem::remove(state_path);
    state = std::make_unique<mix::tasks::StateFile>(state_path, 1, keys, false);
  }
  mix::tasks::Options o;
  o.on_finished = [&](std::size_t i, const mix::tasks::Output& out) {
    if (state) state->append(i, out);
  };
  const mix::tasks::Work work = [](std::size_t i) {
    mix::tasks::Output out;
    for (int k = 0; k < 160; ++k) out.values.push_back(80.0 + 1e-3 * double(i) + 0.1 * k);
    return out;
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto res = session.active() ? session.run(n, work, {}, o, keys, "task-overhead")
                                    : mix::tasks::run_local(n, work, {}, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (session.rank() == 0)
    fmt::print("task-overhead: {} tasks, {} ({}), state file {}: {:.3f} s, {:.3f} ms per task\n", res.size(),
               session.active() ? fmt::format("MPI {} ranks", session.size()) : std::string("serial"),
               "160-value outputs", state ? "yes (fsync per task)" : "no", wall, 1e3 * wall / double(n));
  return 0;
}
