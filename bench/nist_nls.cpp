// nist-nls: the fitting engine (mix::fit) on the NIST StRD nonlinear regression suite.
// Solves all 27 problems from both NIST start vectors and prints CSV
//   problem,start,min_lre
// where min_lre is the minimum over the parameters of the log relative error of the
// estimate against NIST's certified value (capped at 15; 0 when the fit failed).
//
// usage: nist-nls [DIR] [--verbose]
//   DIR defaults to tests/data/nist/nls in the source tree.
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

#include "nist_problems.hpp"

int main(int argc, char** argv) {
  std::string dir = MIX_SOURCE_DIR "/tests/data/nist/nls";
  bool verbose = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--verbose") || !std::strcmp(argv[i], "-v")) verbose = true;
    else if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::puts("usage: nist-nls [DIR] [--verbose]\nprints CSV problem,start,min_lre for the NIST StRD NLS suite");
      return 0;
    } else dir = argv[i];
  }
  std::puts("problem,start,min_lre");
  int below6 = 0;
  double worst = 15.0;
  for (const auto& name : nist::problem_names()) {
    nist::Dataset d;
    try {
      d = nist::read_dataset(dir + "/" + name + ".dat", name);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "nist-nls: %s\n", e.what());
      return 4;
    }
    for (int s = 0; s < 2; ++s) {
      auto t0 = std::chrono::steady_clock::now();
      auto out = nist::solve(d, s);
      double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      std::printf("%s,%d,%.1f\n", name.c_str(), s + 1, out.min_lre);
      if (out.min_lre < 6) ++below6;
      worst = std::min(worst, out.min_lre);
      if (verbose)
        std::fprintf(stderr, "%-9s start %d: LRE %.2f, %d iterations, %.1f ms, SSR %.10e (certified %.10e): %s\n",
                     name.c_str(), s + 1, out.min_lre, out.result.iterations, ms, out.result.ssr, d.certified_rss,
                     out.message.c_str());
    }
  }
  if (verbose) std::fprintf(stderr, "worst LRE %.2f; %d of 54 below 6\n", worst, below6);
  return 0;
}
