// mix::tasks: exact encoding, the local runner (serial = concurrent, done tasks skipped,
// failures), and the state file (append, resume, a cut line, another run's file).
#include <catch2/catch.hpp>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <thread>

#include "mix/error.hpp"
#include "mix/tasks/checkpoint.hpp"
#include "mix/tasks/runner.hpp"

namespace tk = mix::tasks;

namespace {
tk::Output work(std::size_t i) {
  tk::Output o;
  double x = 0.1 * double(i + 1);
  for (int k = 0; k < 5; ++k) o.values.push_back(x = std::sin(x) * 1e3 / 7.0 + 1.0 / 3.0);
  o.seconds = 0.5;
  return o;
}
std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string(name) + std::to_string(::getpid()))).string();
}
}  // namespace

TEST_CASE("encode/decode round-trips every double exactly", "[tasks]") {
  tk::Output o;
  o.values = {0.1, -1.0 / 3.0, 1e-310, std::numeric_limits<double>::max(), 0.0, -0.0, 96.12345678901234};
  o.seconds = 12.75;
  const auto back = tk::decode(tk::encode(o));
  REQUIRE(back.values.size() == o.values.size());
  for (std::size_t i = 0; i < o.values.size(); ++i) {
    CHECK(back.values[i] == o.values[i]);
    CHECK(std::signbit(back.values[i]) == std::signbit(o.values[i]));
  }
  CHECK(back.seconds == 12.75);
  CHECK_THROWS_AS(tk::decode("0x1p+0 3 0x1p+0"), mix::InputError);   // fewer values than counted
  CHECK_THROWS_AS(tk::decode("0x1p+0 1 0x1p+0 junk"), mix::InputError);
  CHECK_THROWS_AS(tk::decode(""), mix::InputError);
}

TEST_CASE("run_local: concurrent equals serial, done tasks are not run, one report per task", "[tasks]") {
  const std::size_t n = 17;
  const auto serial = tk::run_local(n, work, {}, {});
  std::atomic<int> calls{0};
  std::set<std::size_t> reported;
  tk::Options o;
  o.concurrent = 3;
  o.on_finished = [&](std::size_t i, const tk::Output&) { CHECK(reported.insert(i).second); };
  std::vector<std::optional<tk::Output>> done(n);
  done[2] = work(2);
  done[9] = work(9);
  const auto conc = tk::run_local(n, [&](std::size_t i) { ++calls; return work(i); }, done, o);
  CHECK(calls == int(n - 2));
  CHECK(reported.size() == n - 2);
  CHECK(reported.count(2) == 0);
  for (std::size_t i = 0; i < n; ++i) CHECK(conc[i].values == serial[i].values);
}

TEST_CASE("run_local: a failing task stops the run and is rethrown; finished ones were reported", "[tasks]") {
  std::atomic<int> reported{0};
  tk::Options o;
  o.on_finished = [&](std::size_t, const tk::Output&) { ++reported; };
  auto failing = [](std::size_t i) -> tk::Output {
    if (i == 3) throw mix::NumericalError("task 3 diverged");
    return work(i);
  };
  CHECK_THROWS_WITH(tk::run_local(10, failing, {}, o), "task 3 diverged");
  CHECK(reported == 3);  // serial: 0, 1, 2 finished, nothing after the failure
}

TEST_CASE("concurrent_tasks: as many as fit on the cores", "[tasks]") {
  CHECK(tk::concurrent_tasks(18, 1, 2) == 2);
  CHECK(tk::concurrent_tasks(18, 2, 2) == 1);
  CHECK(tk::concurrent_tasks(1, 1, 8) == 1);
  CHECK(tk::concurrent_tasks(0, 1, 8) == 1);
  CHECK(tk::concurrent_tasks(10, 4, 16) == 4);
}

TEST_CASE("state file: append, resume, a line cut short, another run's file", "[tasks]") {
  const auto path = temp_path("mix_state_");
  std::filesystem::remove(path);
  const std::vector<std::string> keys{"C1/pb5/s1", "C1/pb6/s1", "C2/pb5/s1"};
  {
    tk::StateFile s(path, 42, keys, false);
    CHECK(s.finished_count() == 0);
    s.append(2, work(2));
    s.append(0, work(0));
  }
  // a kill in the middle of a line
  {
    std::ofstream f(path, std::ios::app);
    f << "task 1 C1/pb6/s1 0x1.8p+0 5 0x1p+";
  }
  CHECK_THROWS_AS(tk::StateFile(path, 42, keys, false), mix::IoError);  // exists: not overwritten
  CHECK_THROWS_WITH(tk::StateFile(path, 43, keys, true), Catch::Contains("another run"));
  {
    tk::StateFile s(path, 42, keys, true);
    CHECK(s.finished_count() == 2);
    REQUIRE(s.finished()[2]);
    CHECK(s.finished()[2]->values == work(2).values);
    CHECK_FALSE(s.finished()[1]);
    s.append(1, work(1));
  }
  tk::StateFile s(path, 42, keys, true);
  CHECK(s.finished_count() == 3);
  CHECK(s.finished()[1]->values == work(1).values);
  auto other = keys;
  other[0] = "C9/pb5/s1";
  CHECK_THROWS_WITH(tk::StateFile(path, 42, other, true), Catch::Contains("not a task of this run"));
  std::filesystem::remove(path);
  {  // --resume of a run that never started: starts it
    tk::StateFile fresh(path, 42, keys, true);
    CHECK(fresh.finished_count() == 0);
    fresh.append(0, work(0));
  }
  CHECK(tk::StateFile(path, 42, keys, true).finished_count() == 1);
  std::filesystem::remove(path);
}
