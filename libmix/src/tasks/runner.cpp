// Task runner: serial, or a small pool of std::threads taking task indices from one
// atomic counter (dynamic distribution; waits are on joins and a mutex, no spinning).
#include "mix/tasks/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

#include "mix/error.hpp"

namespace mix::tasks {

std::string encode(const Output& o) {
  std::string s = fmt::format("{:a} {}", o.seconds, o.values.size());
  for (double v : o.values) s += fmt::format(" {:a}", v);
  return s;
}

Output decode(std::string_view text) {
  const std::string t(text);
  const char* p = t.c_str();
  char* end = nullptr;
  auto number = [&](const char* what) {
    errno = 0;
    const double v = std::strtod(p, &end);
    if (end == p) throw InputError(fmt::format("task output: {} missing or not a number in '{}'", what, t));
    p = end;
    return v;
  };
  Output o;
  o.seconds = number("seconds");
  const double n = number("value count");
  if (!(n >= 0 && n <= 1e7 && n == std::floor(n))) throw InputError(fmt::format("task output: bad value count in '{}'", t));
  o.values.reserve(std::size_t(n));
  for (std::size_t i = 0; i < std::size_t(n); ++i) o.values.push_back(number("value"));
  while (*p == ' ') ++p;
  if (*p != '\0') throw InputError(fmt::format("task output: trailing text in '{}'", t));
  return o;
}

std::vector<Output> run_local(std::size_t count, const Work& work, std::vector<std::optional<Output>> done,
                              const Options& options) {
  if (!done.empty() && done.size() != count)
    throw InputError(fmt::format("run_local: done has {} entries for {} tasks", done.size(), count));
  done.resize(count);
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < count; ++i)
    if (!done[i]) todo.push_back(i);
  std::mutex mu;  // guards done, failure and the on_finished calls
  std::exception_ptr failure;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mu);
        if (failure) return;
      }
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const std::size_t task = todo[k];
      try {
        Output out = work(task);
        std::lock_guard<std::mutex> lock(mu);
        if (options.on_finished) options.on_finished(task, out);
        done[task] = std::move(out);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  const int n = std::max(1, std::min<int>(options.concurrent, int(std::max<std::size_t>(1, todo.size()))));
  if (n == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    for (int i = 0; i < n; ++i) pool.emplace_back(worker);
    for (auto& th : pool) th.join();
  }
  if (failure) std::rethrow_exception(failure);
  std::vector<Output> out;
  out.reserve(count);
  for (auto& d : done) out.push_back(std::move(*d));
  return out;
}

std::vector<Output> LocalRunner::run(const std::vector<std::string>& keys, const std::vector<std::string>& payloads,
                                     const PayloadWork& work, std::vector<std::optional<Output>> done,
                                     const Options& options) {
  if (payloads.size() != keys.size())
    throw InputError(fmt::format("LocalRunner: {} payloads for {} tasks", payloads.size(), keys.size()));
  return run_local(keys.size(), [&](std::size_t i) { return work(i, payloads[i]); }, std::move(done), options);
}

int concurrent_tasks(std::size_t count, int threads_per_task, int cores) {
  const int per = std::max(1, threads_per_task);
  const int fit = std::max(1, std::max(1, cores) / per);
  return int(std::max<std::size_t>(1, std::min<std::size_t>(count, std::size_t(fit))));
}

}  // namespace mix::tasks
