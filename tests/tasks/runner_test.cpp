// mix::tasks runner: exact encoding, the local runner (serial = concurrent, done tasks
// skipped, failures), the concurrency rule.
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
