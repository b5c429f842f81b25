#pragma once
// Independent tasks 0..n-1 on this thread and, when there are two cores or more, one
// helper thread, each taking the next task from a shared counter: on a busy machine a
// helper that starts late takes fewer tasks instead of holding the caller up. Each task
// writes only its own results, so they do not depend on which thread ran it. No
// spin-waiting: the helper is joined. Shared by the CSV-free numerical code (Brown-Forsythe,
// Tukey's p-values, the studentized-range table).
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>

namespace mix::detail {

template <class F>
void parallel_tasks(std::size_t n, F&& task) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  auto run = [&](std::exception_ptr& err) {
    try {
      for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < n;) task(i);
    } catch (...) {
      err = std::current_exception();
      next.store(n, std::memory_order_relaxed);  // the other thread stops at its next task
    }
  };
  std::thread helper;
  std::exception_ptr helper_error;
  if (n > 1 && std::thread::hardware_concurrency() > 1) {
    try {
      helper = std::thread([&] { run(helper_error); });
    } catch (...) {
    }
  }
  run(error);
  if (helper.joinable()) helper.join();
  if (error) std::rethrow_exception(error);
  if (helper_error) std::rethrow_exception(helper_error);
}

}  // namespace mix::detail
