#pragma once
// mixtool anova --factors A,B[,...]: the factorial ANOVA branch of `mixtool anova`.
#include <string>

#include "mix/stats/cld.hpp"
#include "mix/stats/tukey.hpp"
#include "stats_common.hpp"

namespace mixtool {

struct FactorialCliOptions {
  std::string factors;          // --factors
  int ss_type = 2;              // --ss-type 1|2|3
  bool additive = false;        // --additive: main effects only
  bool simple_effects = false;  // --simple-effects (two factors)
  std::string residual_figures; // --residual-figures STEM
  std::string figure_formats = "svg";
};

void add_factorial_options(CLI::App* cmd, FactorialCliOptions& f);
void run_factorial(const StatsOptions& o, const FactorialCliOptions& f);


}  // namespace mixtool
