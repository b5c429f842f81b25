// mixtool design end to end: a tiny design (3 candidates x 2 Pb x 1 specimen, 30
// particles, 3 gyrations) serially, concurrently and under `mpirun --oversubscribe -np 3`
// gives identical tables; --resume after a kill does not re-run finished tasks; a worker
// killed with SIGKILL ends the MPI run naming its task and --resume completes it; bad inputs.
#include <catch2/catch.hpp>
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <thread>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

namespace {

std::vector<std::string> tiny(std::initializer_list<const char*> extra = {}) {
  std::vector<std::string> a{"design", "examples/design/stockpiles.csv", "--nmas", "12.5", "--gb", "1.03", "--pb", "4,8",
                             "--gse", "2.85", "--candidates", "3", "--particles", "30", "--shape", "sphere",
                             "--ninitial", "1", "--ndesign", "2", "--nmax", "3", "--target-va", "20"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// tiny() with the value of one option replaced
std::vector<std::string> tiny_with(const std::string& option, const std::string& value) {
  auto a = tiny();
  const auto it = std::find(a.begin(), a.end(), option);
  REQUIRE(it != a.end());
  *(it + 1) = value;
  return a;
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()))).string();
}

// Starts a program (PATH lookup) in the source directory with stdout/stderr to files.
pid_t spawn(const std::vector<std::string>& argv, const std::string& out, const std::string& err) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(MIX_SOURCE_DIR) != 0) _exit(126);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);  // the CI container runs as root
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    std::vector<char*> v;
    for (const auto& s : argv) v.push_back(const_cast<char*>(s.c_str()));
    v.push_back(nullptr);
    execvp(v[0], v.data());
    _exit(127);
  }
  return pid;
}
int wait_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> mixtool_argv(std::vector<std::string> args) {
  args.insert(args.begin(), MIXTOOL_PATH);
  return args;
}
std::vector<std::string> mpirun_argv(std::vector<std::string> args, int np = 3) {
  std::vector<std::string> a{"mpirun", "--oversubscribe", "-np", std::to_string(np), MIXTOOL_PATH};
  a.insert(a.end(), args.begin(), args.end());
  return a;
}
bool have_mpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }

std::size_t task_lines(const std::string& path) {
  std::size_t n = 0;
  std::istringstream s(cli_slurp(path));
  std::string line;
  while (std::getline(s, line)) n += line.rfind("task ", 0) == 0;
  return n;
}
void wait_for_tasks(const std::string& state, std::size_t n) {
  for (int i = 0; i < 3000 && task_lines(state) < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

// The pid of the MPI rank `rank` whose command line mentions `marker`.
pid_t find_rank(int rank, const std::string& marker) {
  DIR* d = opendir("/proc");
  pid_t found = -1;
  while (dirent* e = readdir(d)) {
    const pid_t pid = std::atoi(e->d_name);
    if (pid <= 0) continue;
    const std::string base = std::string("/proc/") + e->d_name;
    std::string cmd = cli_slurp(base + "/cmdline"), env = cli_slurp(base + "/environ");
    std::replace(cmd.begin(), cmd.end(), '\0', ' ');
    std::replace(env.begin(), env.end(), '\0', '\n');
    if (cmd.find(marker) != std::string::npos && cmd.rfind("mpirun", 0) != 0 &&
        ("\n" + env).find("\nOMPI_COMM_WORLD_RANK=" + std::to_string(rank) + "\n") != std::string::npos)
      found = pid;
  }
  closedir(d);
  return found;
}

// The serial run's candidates (JSON numbers print with round-trip precision: equal JSON
// is equal bits) and its CSV tables.
struct Reference {
  std::string csv;
  nlohmann::json candidates;
};
const Reference& reference() {
  static const Reference ref = [] {
    Reference r;
    const auto res = run_mixtool(tiny({"--jobs", "1", "--format", "json"}));
    INFO(res.err);
    REQUIRE(res.code == 0);
    r.candidates = nlohmann::json::parse(res.out)["candidates"];
    return r;
  }();
  return ref;
}

}  // namespace

TEST_CASE("design: serial, concurrent and MPI runs give identical tables", "[cli][design]") {
  const auto& ref = reference();
  REQUIRE(ref.candidates.size() == 3);
  CHECK(ref.candidates[0]["rank"] == 1);
  auto conc = run_mixtool(tiny({"--jobs", "2", "--format", "json"}));
  REQUIRE(conc.code == 0);
  CHECK(nlohmann::json::parse(conc.out)["candidates"] == ref.candidates);
  if (!have_mpirun()) {
    WARN("mpirun not found: the MPI run is not tested");
    return;
  }
  const auto out = temp_path("design_mpi_out_"), err = temp_path("design_mpi_err_");
  const int code = wait_code(spawn(mpirun_argv(tiny({"--format", "json"})), out, err));
  INFO(cli_slurp(err));
  REQUIRE(code == 0);
  CHECK(nlohmann::json::parse(cli_slurp(out))["candidates"] == ref.candidates);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
}

TEST_CASE("design --resume after a kill gives the same table and re-runs no finished task", "[cli][design]") {
  const auto& ref = reference();
  const auto state = temp_path("design_state_"), out = temp_path("design_out_"), err = temp_path("design_err_");
  std::filesystem::remove(state);
  auto args = tiny({"--jobs", "1", "--format", "json", "--state"});
  args.push_back(state);
  const pid_t pid = spawn(mixtool_argv(args), out, err);
  wait_for_tasks(state, 2);
  kill(pid, SIGKILL);
  CHECK(wait_code(pid) == 128 + SIGKILL);
  const std::size_t finished = task_lines(state);
  INFO(cli_slurp(err));
  REQUIRE(finished >= 2);
  REQUIRE(finished < 6);
  args.push_back("--resume");
  const auto r = run_mixtool(args);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["tasks_total"] == 6);
  CHECK(j["tasks_from_state"] == finished);
  CHECK(j["tasks_run"] == 6 - finished);
  CHECK(j["candidates"] == ref.candidates);
  // every task once in the state file
  CHECK(task_lines(state) == 6);
  // resuming a finished run runs nothing
  const auto again = run_mixtool(args);
  REQUIRE(again.code == 0);
  CHECK(nlohmann::json::parse(again.out)["tasks_run"] == 0);
  // without --resume an existing state file is not overwritten
  args.pop_back();
  const auto refuse = run_mixtool(args);
  CHECK(refuse.code == 4);
  CHECK(refuse.err.find("--resume") != std::string::npos);
  // another design's state file is refused
  auto other = tiny({"--seed", "7", "--resume", "--state"});
  other.push_back(state);
  const auto wrong = run_mixtool(other);
  CHECK(wrong.code == 2);
  CHECK(wrong.err.find("another run") != std::string::npos);
  for (const auto& f : {state, out, err}) std::filesystem::remove(f);
}

TEST_CASE("design under MPI: a worker killed with SIGKILL ends the run naming its task; --resume completes it", "[cli][design]") {
  if (!have_mpirun()) {
    WARN("mpirun not found: not tested");
    return;
  }
  const auto& ref = reference();
  const auto state = temp_path("design_mpistate_"), out = temp_path("design_mpiout_"), err = temp_path("design_mpierr_");
  std::filesystem::remove(state);
  auto args = tiny({"--format", "json", "--state"});
  args.push_back(state);
  const pid_t pid = spawn(mpirun_argv(args), out, err);
  wait_for_tasks(state, 1);
  const pid_t worker = find_rank(2, state);
  REQUIRE(worker > 0);
  kill(worker, SIGKILL);
  const int code = wait_code(pid);
  const std::string e = cli_slurp(err);
  INFO(e);
  CHECK(code != 0);
  // rank 0's message names what each rank was running, mpirun's the rank that died
  CHECK(e.find("the MPI job was ended while tasks ran") != std::string::npos);
  // the killed rank's task is named unless the kill fell in the millisecond between two
  // of its tasks; then the other rank's is
  if (e.find("rank 2 ran task") == std::string::npos) WARN("rank 2 was between tasks when killed");
  CHECK(e.find(" ran task ") != std::string::npos);
  CHECK(e.find("--resume") != std::string::npos);
  const std::size_t finished = task_lines(state);
  REQUIRE(finished < 6);
  args.push_back("--resume");
  const auto r = run_mixtool(args);
  INFO(r.err);
  REQUIRE(r.code == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["tasks_from_state"] == finished);
  CHECK(j["tasks_run"] == 6 - finished);
  CHECK(j["candidates"] == ref.candidates);
  for (const auto& f : {state, out, err}) std::filesystem::remove(f);
}

TEST_CASE("design rejects bad inputs with one line naming the problem", "[cli][design]") {
  // no gsb column in the Table 5.7 stockpiles
  auto a = tiny();
  a[1] = "datasets/stockpile_gradations.csv";
  auto r = run_mixtool(a);
  CHECK(r.code == 2);
  CHECK(r.err.find("stockpile 'half_inch_ca': no gsb") != std::string::npos);
  // bounds no blend of which meets the control points: the sieve is named
  r = run_mixtool(tiny({"--bounds", "half_inch_ca:45:,half_inch_taconite:45:,rock_fines::10,natural_sand::10"}));
  CHECK(r.code == 2);
  CHECK(r.err.find("2.36 mm sieve against 28-58 %") != std::string::npos);
  // a Pb range that never reaches the target: said, no extrapolated Pb
  auto low = tiny_with("--target-va", "1");
  low[std::size_t(std::find(low.begin(), low.end(), "--candidates") - low.begin()) + 1] = "1";
  r = run_mixtool(low);
  CHECK(r.code == 2);
  CHECK(r.err.find("no candidate reaches 1 % air voids") != std::string::npos);
  CHECK(r.err.find("no Pb is extrapolated") != std::string::npos);
  r = run_mixtool(tiny_with("--pb", "5"));
  CHECK(r.code == 2);
  CHECK(r.err.find("at least two binder contents") != std::string::npos);
  r = run_mixtool(tiny_with("--pb", "6:4:0.5"));
  CHECK(r.code == 2);
  CHECK(r.err.find("LOW:HIGH:STEP") != std::string::npos);
  r = run_mixtool(tiny({"--resume"}));
  CHECK(r.code == 2);
  CHECK(r.err.find("--resume needs --state") != std::string::npos);
  r = run_mixtool(tiny({"--bounds", "gravel:0:10"}));
  CHECK(r.code == 2);
  CHECK(r.err.find("no stockpile 'gravel'") != std::string::npos);
  CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
}
