// MPI task distribution (tools/task_mpi.hpp). Built with MPI when CMake finds it
// (MIXTOOL_HAVE_MPI); otherwise only the detection remains.
#include "task_mpi.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "mix/error.hpp"

#ifdef MIXTOOL_HAVE_MPI
#include <mpi.h>
#endif

namespace mixtool::mpi {

namespace {
int env_int(const char* name) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : 0;
}
}  // namespace

bool launched() {
  // OpenMPI's mpirun; srun (Slurm sets the task count, PMI-2 or PMIx the rank); MPICH's PMI
  const bool srun_rank = std::getenv("PMI_RANK") || std::getenv("PMIX_RANK");
  return env_int("OMPI_COMM_WORLD_SIZE") > 1 || (env_int("SLURM_STEP_NUM_TASKS") > 1 && srun_rank) ||
         (env_int("SLURM_NTASKS") > 1 && srun_rank) || env_int("PMI_SIZE") > 1;
}

#ifdef MIXTOOL_HAVE_MPI
bool available() { return true; }

namespace {
enum Tag : int { kReady = 1, kTask = 2, kStop = 3, kResult = 4, kFailed = 5 };

// What rank 0 prints when the job is ended under it (a rank died: mpirun sends SIGTERM
// to the others). Formatted outside the handler; the handler only write()s it.
std::string g_message[2];
std::atomic<int> g_current{0};

extern "C" void on_terminate(int) {
  const std::string& m = g_message[g_current.load()];
  if (!m.empty() && ::write(2, m.data(), m.size()) < 0) {
  }
  _exit(128 + SIGTERM);
}

void set_message(const std::string& m) {
  const int next = 1 - g_current.load();
  g_message[next] = m;
  g_current.store(next);
}

void send_text(const std::string& s, int dest, int tag) {
  MPI_Send(s.data(), int(s.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

// Waits for a message without spinning a core: probe, then sleep 1 ms (far below the
// cost of a DEM task; bench/design_scale.sh measures the overhead per task).
MPI_Status wait_message(int source) {
  MPI_Status st;
  int flag = 0;
  for (;;) {
    MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (flag) return st;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::string receive_text(const MPI_Status& probe) {
  int len = 0;
  MPI_Get_count(&probe, MPI_CHAR, &len);
  std::string s(std::size_t(len), '\0');
  MPI_Recv(s.data(), len, MPI_CHAR, probe.MPI_SOURCE, probe.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return s;
}
}  // namespace

Session::Session() {
  if (!launched()) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() {
  int init = 0, fin = 0;
  MPI_Initialized(&init);
  MPI_Finalized(&fin);
  if (init && !fin) {
    // rank 0 leaving early (an error before or between batches) still ends its workers
    if (rank_ == 0 && size_ > 1) stop_workers();
    MPI_Finalize();
  }
}

void Session::serve(const mix::tasks::PayloadWork& work) {
  // worker: ready, then task → result until stop
  send_text("", 0, kReady);
  for (;;) {
    const MPI_Status st = wait_message(0);
    const std::string msg = receive_text(st);
    if (st.MPI_TAG == kStop) return;
    const auto sp = msg.find(' ');
    const std::size_t task = std::stoul(msg.substr(0, sp));
    const std::string payload = sp == std::string::npos ? std::string() : msg.substr(sp + 1);
    try {
      const auto out = work(task, payload);
      send_text(fmt::format("{} {}", task, mix::tasks::encode(out)), 0, kResult);
    } catch (const std::exception& e) {
      send_text(fmt::format("{} {}", task, e.what()), 0, kFailed);
    }
  }
}

std::vector<mix::tasks::Output> Session::distribute(const std::vector<std::string>& keys,
                                                    const std::vector<std::string>& payloads,
                                                    const mix::tasks::PayloadWork&,
                                                    std::vector<std::optional<mix::tasks::Output>> done,
                                                    const mix::tasks::Options& options, const std::string& program) {
  const std::size_t count = keys.size();
  if (payloads.size() != count) throw mix::InputError(fmt::format("distribute: {} payloads for {} tasks", payloads.size(), count));
  if (unready_ < 0) {
    unready_ = size_ - 1;
    std::signal(SIGTERM, on_terminate);
  }
  done.resize(count);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < count; ++i)
    if (!done[i]) todo.push_back(i);
  std::size_t next = 0, finished = count - todo.size(), in_flight = 0;
  std::vector<long> running(std::size_t(size_), -1);  // task per rank
  std::string failure;
  auto describe = [&] {
    std::string m = fmt::format("{}: error: the MPI job was ended while tasks ran:", program);
    for (int r = 1; r < size_; ++r)
      if (running[std::size_t(r)] >= 0)
        m += fmt::format(" rank {} ran task {} ({});", r, running[std::size_t(r)], keys[std::size_t(running[std::size_t(r)])]);
    m += fmt::format(" {} of {} tasks finished are kept in the state file; rerun with --resume\n", finished, count);
    set_message(m);
  };
  for (;;) {
    while (failure.empty() && next < todo.size() && !idle_.empty()) {
      const int r = idle_.back();
      idle_.pop_back();
      const std::size_t task = todo[next++];
      running[std::size_t(r)] = long(task);
      ++in_flight;
      send_text(fmt::format("{} {}", task, payloads[task]), r, kTask);
    }
    describe();
    const bool more = failure.empty() && next < todo.size();
    if (in_flight == 0 && !(more && unready_ > 0)) break;
    const MPI_Status st = wait_message(MPI_ANY_SOURCE);
    const std::string msg = receive_text(st);
    const int src = st.MPI_SOURCE;
    if (st.MPI_TAG == kReady) {
      --unready_;
    } else if (st.MPI_TAG == kResult || st.MPI_TAG == kFailed) {
      const auto sp = msg.find(' ');
      const std::size_t task = std::stoul(msg.substr(0, sp));
      running[std::size_t(src)] = -1;
      --in_flight;
      if (st.MPI_TAG == kFailed) {
        if (failure.empty()) failure = fmt::format("task {} ({}) on rank {}: {}", task, keys[task], src, msg.substr(sp + 1));
      } else {
        auto out = mix::tasks::decode(msg.substr(sp + 1));
        if (options.on_finished && failure.empty()) {
          try {
            options.on_finished(task, out);
          } catch (const std::exception& e) {
            failure = e.what();
          }
        }
        done[task] = std::move(out);
        ++finished;
      }
    }
    idle_.push_back(src);
  }
  if (!failure.empty()) throw mix::NumericalError(failure);
  if (next < todo.size()) throw mix::NumericalError(fmt::format("{}: no MPI worker ranks to run the tasks", program));
  std::vector<mix::tasks::Output> out;
  for (auto& d : done) out.push_back(std::move(*d));
  return out;
}

void Session::stop_workers() {
  if (rank_ != 0 || size_ < 2 || stopped_) return;
  stopped_ = true;
  // a worker not heard from yet sends its ready first
  for (; unready_ != 0; unready_ = unready_ < 0 ? size_ - 2 : unready_ - 1) {
    const MPI_Status st = wait_message(MPI_ANY_SOURCE);
    (void)receive_text(st);
  }
  for (int r = 1; r < size_; ++r) send_text("", r, kStop);
  std::signal(SIGTERM, SIG_DFL);
}

std::vector<mix::tasks::Output> Session::run(std::size_t count, const mix::tasks::Work& work,
                                             std::vector<std::optional<mix::tasks::Output>> done,
                                             const mix::tasks::Options& options, const std::vector<std::string>& keys,
                                             const std::string& program) {
  const mix::tasks::PayloadWork by_index = [&](std::size_t task, const std::string&) { return work(task); };
  if (rank_ != 0) {
    serve(by_index);
    return {};
  }
  done.resize(count);
  auto out = distribute(keys, std::vector<std::string>(count), by_index, std::move(done), options, program);
  stop_workers();
  return out;
}

#else  // built without MPI

bool available() { return false; }

Session::Session() {
  if (launched())
    throw mix::IoError("this mixtool was built without MPI (Debian package libopenmpi-dev; reconfigure): run it without mpirun/srun");
}
Session::~Session() = default;

std::vector<mix::tasks::Output> Session::run(std::size_t count, const mix::tasks::Work& work,
                                             std::vector<std::optional<mix::tasks::Output>> done,
                                             const mix::tasks::Options& options, const std::vector<std::string>&,
                                             const std::string&) {
  return mix::tasks::run_local(count, work, std::move(done), options);
}

void Session::serve(const mix::tasks::PayloadWork&) {}
std::vector<mix::tasks::Output> Session::distribute(const std::vector<std::string>& keys,
                                                    const std::vector<std::string>& payloads,
                                                    const mix::tasks::PayloadWork& work,
                                                    std::vector<std::optional<mix::tasks::Output>> done,
                                                    const mix::tasks::Options& options, const std::string&) {
  return mix::tasks::LocalRunner().run(keys, payloads, work, std::move(done), options);
}
void Session::stop_workers() {}

#endif

namespace {
class MpiRunner final : public mix::tasks::Runner {
 public:
  MpiRunner(Session& s, std::string program) : s_(s), program_(std::move(program)) {}
  bool worker() const override { return s_.rank() != 0; }
  int processes() const override { return s_.size(); }
  std::vector<mix::tasks::Output> run(const std::vector<std::string>& keys, const std::vector<std::string>& payloads,
                                      const mix::tasks::PayloadWork& work,
                                      std::vector<std::optional<mix::tasks::Output>> done,
                                      const mix::tasks::Options& options) override {
    return s_.distribute(keys, payloads, work, std::move(done), options, program_);
  }
  void serve(const mix::tasks::PayloadWork& work) override { s_.serve(work); }

 private:
  Session& s_;
  std::string program_;
};
}  // namespace

std::unique_ptr<mix::tasks::Runner> runner(Session& session, std::string program) {
  if (!session.active()) return std::make_unique<mix::tasks::LocalRunner>();
  return std::make_unique<MpiRunner>(session, std::move(program));
}

}  // namespace mixtool::mpi
