// Timing of the studentized range distribution (mix/stats/distributions.hpp).
// The target case is Tukey HSD on 150 groups x 6 replicates: 11,175 adjusted
// p-values with k = 150 means and df = 750, which must take well under 0.2 s.
//   build/release/bench/ptukey [repeats]
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <random>
#include <vector>

#include <fmt/format.h>

#include "mix/stats/distributions.hpp"

namespace {

using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// Studentized differences of 150 group means drawn as in a real experiment:
// group effects of a few standard errors, so that p spans 1 down to ~1e-30.
std::vector<double> tukey_q_values(int groups, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> effect(0.0, 3.0);
  std::vector<double> mean(groups);
  for (double& m : mean) m = effect(rng);
  std::vector<double> q;
  q.reserve(static_cast<std::size_t>(groups) * (groups - 1) / 2);
  for (int i = 0; i < groups; ++i)
    for (int j = i + 1; j < groups; ++j) q.push_back(std::abs(mean[i] - mean[j]));
  return q;
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::atoi(argv[1]) : 3;
  using mix::stats::studentized_range_distribution;

  // 1. Table construction for a new k (done once per k, memoised).
  auto t0 = clock_type::now();
  std::clock_t c_first = std::clock();
  studentized_range_distribution first(150, 750);
  fmt::print("table for k = 150 (first use): {:.2f} ms wall, {:.2f} ms CPU\n", 1e3 * seconds_since(t0),
             1e3 * static_cast<double>(std::clock() - c_first) / CLOCKS_PER_SEC);

  // 2. The Tukey case: 11,175 upper tails.
  const auto q = tukey_q_values(150, 42);
  // Wall time and process CPU time (the latter is what matters on a shared machine).
  double best = 1e300, best_cpu = 1e300, checksum = 0;
  for (int r = 0; r < repeats; ++r) {
    t0 = clock_type::now();
    const std::clock_t c0 = std::clock();
    studentized_range_distribution dist(150, 750);
    double sum = 0;
    for (double x : q) sum += cdf(complement(dist, x));
    best = std::min(best, seconds_since(t0));
    best_cpu = std::min(best_cpu, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    checksum = sum;
  }
  fmt::print(
      "Tukey k = 150, df = 750: {} upper-tail p-values in {:.4f} s wall, {:.4f} s CPU ({:.2f} us/call CPU, "
      "checksum {:.6g})\n",
      q.size(), best, best_cpu, 1e6 * best_cpu / q.size(), checksum);

  // 3. Per-call cost over a spread of (k, df).
  for (double k : {2.0, 10.0, 50.0, 200.0}) {
    for (double df : {1.0, 10.0, 750.0, 1e6, std::numeric_limits<double>::infinity()}) {
      studentized_range_distribution dist(k, df);
      const int n = 2000;
      const std::clock_t c0 = std::clock();
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += cdf(complement(dist, 0.5 + 12.0 * i / n));
      const double per = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / n;
      fmt::print("  k = {:>3}, df = {:>7}: {:6.2f} us CPU per cdf(complement)   (checksum {:.6g})\n", k, df, 1e6 * per,
                 sum);
    }
  }

  // 4. Quantiles (critical values), e.g. q_0.05(k, df).
  {
    const int n = 200;
    const std::clock_t c0 = std::clock();
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += mix::stats::qtukey_upper(0.05, 150, 5 + i);
    fmt::print("quantile(complement(dist, 0.05)): {:.1f} us CPU per call (k = 150, df = 5..204; checksum {:.6g})\n",
               1e6 * static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / n, sum);
  }
  return 0;
}
