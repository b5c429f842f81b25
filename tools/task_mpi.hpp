#pragma once
// MPI distribution of independent tasks (optional build dependency, OpenMPI): rank 0
// hands task indices to the other ranks one at a time as they become free (dynamic),
// appends each result to the state file as it arrives, and returns every output; the
// other ranks compute and return nothing. Outputs travel exactly (mix::tasks::encode),
// so a run is bit-identical to a serial one with the same seeds and per-task threads.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mix/tasks/runner.hpp"

namespace mixtool::mpi {

// True when the process was started by mpirun/srun with more than one rank.
bool launched();
// Whether this mixtool was built with MPI.
bool available();

class Session {
 public:
  Session();   // MPI_Init when launched(); IoError when launched but built without MPI
  ~Session();  // MPI_Finalize
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  bool active() const { return size_ > 1; }
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Rank 0: the outputs of every task (done ones copied), tasks run on ranks 1..size-1,
  // on_finished called per arriving result. Other ranks: an empty vector. A task that
  // throws ends the run on every rank with that task's message (NumericalError). When a
  // rank is killed, MPI ends the job; rank 0 then prints which task each rank was running.
  std::vector<mix::tasks::Output> run(std::size_t count, const mix::tasks::Work& work,
                                      std::vector<std::optional<mix::tasks::Output>> done,
                                      const mix::tasks::Options& options, const std::vector<std::string>& keys,
                                      const std::string& program);

  // The same in steps, for a coordinator that hands out several batches (a calibration's
  // evaluations). Workers: serve() computes the tasks handed to it (index and payload)
  // until rank 0 ends them. Rank 0: distribute() runs one batch on the workers and
  // returns its outputs in task order (a failed task: NumericalError naming it, after the
  // running ones are back); stop_workers() ends them (the destructor does, too).
  void serve(const mix::tasks::PayloadWork& work);
  std::vector<mix::tasks::Output> distribute(const std::vector<std::string>& keys, const std::vector<std::string>& payloads,
                                             const mix::tasks::PayloadWork& work,
                                             std::vector<std::optional<mix::tasks::Output>> done,
                                             const mix::tasks::Options& options, const std::string& program);
  void stop_workers();

 private:
  int rank_ = 0, size_ = 1;
  int unready_ = -1;        // rank 0: workers not yet heard from (-1: before the first batch)
  std::vector<int> idle_;   // rank 0: workers waiting for a task
  bool stopped_ = false;
};

// The runner of the library's task functions (mix::tasks::Runner): the session's ranks
// when it is active, else this machine (mix::tasks::LocalRunner). `program` names the
// run in messages ("mixtool dem calibrate").
std::unique_ptr<mix::tasks::Runner> runner(Session& session, std::string program);

}  // namespace mixtool::mpi
