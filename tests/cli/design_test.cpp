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
#include <utility>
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

int wait_code(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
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
// Waits until the state file holds n tasks (at most 5 minutes: a busy CI machine can take
// more than the 30 s this once allowed, and the test then killed the run too early).
void wait_for_tasks(const std::string& state, std::size_t n) {
  for (int i = 0; i < 30000 && task_lines(state) < n; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  REQUIRE(task_lines(state) >= n);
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
  const int code = wait_code(cli_spawn(mpirun_argv(tiny({"--format", "json"})), out, err));
  INFO(cli_slurp(err));
  REQUIRE(code == 0);
  CHECK(nlohmann::json::parse(cli_slurp(out))["candidates"] == ref.candidates);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
}

TEST_CASE("design --fines-jamming and --fines-packing-ratio reach the DEM: the FAM composition laws move the "
          "predicted Va",
          "[cli][design]") {
  const auto& ref = reference();
  // phi* fixed, and phi* from each candidate blend's fines
  for (auto [option, value] : {std::pair{"--fines-jamming", "0.7473"}, {"--fines-packing-ratio", "1.031214"}}) {
    const auto res = run_mixtool(tiny({"--jobs", "1", "--format", "json", option, value}));
    INFO(option << ": " << res.err);
    REQUIRE(res.code == 0);
    const auto c = nlohmann::json::parse(res.out)["candidates"];
    REQUIRE(c.size() == ref.candidates.size());
    CHECK(c != ref.candidates);
  }
}

TEST_CASE("design --resume after a kill gives the same table and re-runs no finished task", "[cli][design]") {
  const auto& ref = reference();
  const auto state = temp_path("design_state_"), out = temp_path("design_out_"), err = temp_path("design_err_");
  std::filesystem::remove(state);
  auto args = tiny({"--jobs", "1", "--format", "json", "--state"});
  args.push_back(state);
  const pid_t pid = cli_spawn(mixtool_argv(args), out, err);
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
  auto args = tiny({"--format", "json", "--state"});
  args.push_back(state);
  // Rank 0 writes its message when mpirun's SIGTERM reaches it, and exits. mpirun reads
  // rank 0's stderr pipe only after its kill sequence, and on a loaded machine it has
  // ended the job without reading it (OpenMPI 4.1's I/O forwarding on abort). So up to
  // three runs: a message that is never printed fails.
  std::string e;
  const std::string said = "the MPI job was ended while tasks ran";
  for (int attempt = 0; attempt < 3 && e.find(said) == std::string::npos; ++attempt) {
    if (attempt > 0) WARN("mpirun did not forward rank 0's message; run " << attempt + 1 << " of 3");
    std::filesystem::remove(state);
    const pid_t pid = cli_spawn(mpirun_argv(args), out, err);
    wait_for_tasks(state, 1);
    const pid_t worker = find_rank(2, state);
    REQUIRE(worker > 0);
    kill(worker, SIGKILL);
    const int code = wait_code(pid);
    e = cli_slurp(err);
    INFO(e);
    REQUIRE(code != 0);
    // mpirun names the rank that died
    CHECK(e.find("rank 2 with PID") != std::string::npos);
  }
  INFO(e);
  // rank 0's message names what each rank was running
  CHECK(e.find(said) != std::string::npos);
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
  r = run_mixtool(tiny({"--fines-jamming", "0.99"}));
  CHECK(r.code == 2);
  CHECK(r.err.find("fines_jamming_fraction 0.99") != std::string::npos);  // as --fam-scale: the DEM field
  r = run_mixtool(tiny({"--fines-packing-ratio", "2"}));
  CHECK(r.code == 2);
  CHECK(r.err.find("fines_packing_ratio 2") != std::string::npos);
  r = run_mixtool(tiny({"--bounds", "gravel:0:10"}));
  CHECK(r.code == 2);
  CHECK(r.err.find("no stockpile 'gravel'") != std::string::npos);
  CHECK(r.err.find('\n') == r.err.size() - 1);  // one line
}

// The report's design study (docs/project-file.md) on the tiny design's inputs prints
// what `mixtool design` prints: each of its tables, in full precision, is one of the
// tables of `mixtool design --format csv`, and the optimum Pb are the JSON's bits.
TEST_CASE("report: a design study shows mixtool design's tables and figures", "[cli][design][report]") {
  const std::filesystem::path dir = temp_path("mixtool_design_project");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string stockpiles = std::string(MIX_SOURCE_DIR) + "/examples/design/stockpiles.csv";
  {
    std::ofstream f(dir / "mixtool.toml");
    f << "[report]\ntitle = \"Screening\"\n\n[[study]]\nid = \"screen\"\nkind = \"design\"\n"
      << "data = \"" << stockpiles << "\"\n"
      << "nmas_mm = 12.5\ngb = 1.03\npb_pct = [4, 8]\ngse = 2.85\ncandidates = 3\nspecimens = 2\nparticles = 30\n"
         "shape = \"sphere\"\nninitial = 1\nndesign = 2\nnmax = 3\ntarget_va_pct = 22\n";
  }
  const auto rep = run_mixtool({"report", dir.string(), "-o", (dir / "out").string()});
  INFO(rep.err);
  REQUIRE(rep.code == 0);
  auto design = tiny_with("--target-va", "22");
  design.insert(design.end(), {"--specimens", "2"});
  auto csv_args = design;
  csv_args.insert(csv_args.end(), {"--format", "csv"});
  const auto cli_csv = run_mixtool(csv_args);
  REQUIRE(cli_csv.code == 0);
  auto json_args = design;
  json_args.insert(json_args.end(), {"--format", "json"});
  const auto cli_json = run_mixtool(json_args);
  REQUIRE(cli_json.code == 0);
  const auto j = nlohmann::json::parse(cli_json.out);
  for (const char* t : {"ranking", "candidates", "levels", "criteria"}) {
    const std::string table = cli_slurp((dir / "out" / "tables" / (std::string("screen_") + t + ".csv")).string());
    INFO(t << ":\n" << table);
    CHECK(table.size() > 100);
    CHECK(cli_csv.out.find(table) != std::string::npos);
  }
  // Ranked rows: C3 and C1 reach 22 % air voids (tied: their Pb differ by less than the
  // noise), C2 does not; the Pb in the report's CSV are the bits of the JSON's.
  std::istringstream ranking(cli_slurp((dir / "out" / "tables" / "screen_ranking.csv").string()));
  std::string line;
  std::getline(ranking, line);
  CHECK(line.rfind("Rank,Candidate,Origin,Side of MDL,Pb %,Pb SE %", 0) == 0);
  std::size_t row = 0;
  while (std::getline(ranking, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    const auto& jc = j["candidates"][row];
    CHECK(cells[0] == std::to_string(row + 1));
    CHECK(cells[1] == jc["candidate"].get<std::string>());
    if (jc["optimum"].is_null()) {
      CHECK(cells[4].empty());
      CHECK(cells[13] == "target Va not reached");
    } else {
      CHECK(std::stod(cells[4]) == jc["optimum"]["pb_pct"].get<double>());
      CHECK(std::stod(cells[8]) == jc["optimum"]["vfa_pct"].get<double>());
    }
    ++row;
  }
  CHECK(row == 3);
  CHECK(j["candidates"][0]["tied_with"] == nlohmann::json::array({"C1"}));
  for (const char* f : {"gradations", "pb_va", "curves"})
    CHECK(std::filesystem::exists(dir / "out" / "figures" / (std::string("screen_") + f + ".gp")));
  const std::string md = cli_slurp((dir / "out" / "report.md").string());
  CHECK(md.find("3 candidates x 2 Pb levels x 2 specimen(s) = 12 DEM tasks") != std::string::npos);
  CHECK(md.find("tied with C1") != std::string::npos);  // the finding

  // Errors of the data fail the study with the key's line.
  auto study_error = [&](const std::string& extra, int code = 1) {
    std::ofstream(dir / "mixtool.toml") << "[[study]]\nid = \"screen\"\nkind = \"design\"\ndata = \"" << stockpiles
                                        << "\"\nnmas_mm = 12.5\ngb = 1.03\npb_pct = [4, 8]\nparticles = 30\n" << extra;
    const auto r = run_mixtool({"report", dir.string(), "-o", (dir / "out").string()});
    CHECK(r.code == code);
    return r.out + r.err;
  };
  const std::string file = (dir / "mixtool.toml").string();
  CHECK(study_error("gse = 2.85\nspecimen = 1\n", 2).find(file + ":10: unknown key 'specimen' in study 'screen' (kind design); did you mean 'specimens'?") != std::string::npos);
  CHECK(study_error("gse = 2.85\nbounds = [\"gravel:0:10\"]\n").find(file + ":10: key 'bounds': no stockpile 'gravel'") !=
        std::string::npos);
  CHECK(study_error("gmm = 2.6\n").find(file + ":9: key 'gmm': gmm needs gmm_pb_pct") != std::string::npos);
  CHECK(study_error("gse = 0.5\n").find(file + ":9: key 'gse': gse: 0.5 is not a specific gravity") != std::string::npos);
  CHECK(study_error("gse = 2.85\nshape = \"cube\"\n").find(file + ":10: key 'shape': 'cube' is not one of composite, sphere") !=
        std::string::npos);
  // one specimen: the hint under the ranking is in the project file's words
  std::ofstream(dir / "mixtool.toml") << "[[study]]\nid = \"screen\"\nkind = \"design\"\ndata = \"" << stockpiles
                                      << "\"\nnmas_mm = 12.5\ngb = 1.03\npb_pct = [4, 8]\ngse = 2.85\ncandidates = 2\n"
                                         "particles = 30\nshape = \"sphere\"\nninitial = 1\nndesign = 2\nnmax = 3\n"
                                         "target_va_pct = 22\n";
  const auto one = run_mixtool({"report", dir.string(), "-o", (dir / "out").string()});
  INFO(one.err);
  REQUIRE(one.code == 0);
  CHECK(cli_slurp((dir / "out" / "report.md").string()).find("ties cannot be judged (use specimens = 3)") !=
        std::string::npos);
  std::filesystem::remove_all(dir);
}
