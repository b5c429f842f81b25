// mix::tasks state file: append, resume, a line cut short by a kill, another run's file,
// an existing file not overwritten, a resume that starts a new run.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "mix/error.hpp"
#include "mix/tasks/checkpoint.hpp"

namespace tk = mix::tasks;

namespace {
tk::Output work(std::size_t i) {
  tk::Output o;
  for (int k = 0; k < 5; ++k) o.values.push_back(std::sin(double(i * 5 + std::size_t(k))) / 3.0);
  o.seconds = 0.25;
  return o;
}
std::string temp_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string(name) + std::to_string(::getpid()))).string();
}
}  // namespace

TEST_CASE("fingerprint: FNV-1a 64", "[tasks]") {
  // FNV-1a 64 reference values: "" -> cbf29ce484222325, "a" -> af63dc4c8601ec8c
  CHECK(tk::fingerprint("") == 0xcbf29ce484222325ull);
  CHECK(tk::fingerprint("a") == 0xaf63dc4c8601ec8cull);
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
  // The library names its own parameter (the CLI says --resume: tools/cli_common.cpp).
  CHECK_THROWS_WITH(tk::StateFile(path, 42, keys, false), Catch::Contains("continue it by passing resume = true"));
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
