#pragma once
// Shapiro–Wilk test of normality by Royston's (1995) algorithm AS R94, as R's
// shapiro.test: W and its p-value for 3 <= n <= 5000.
#include <vector>

namespace mix::stats {

struct ShapiroWilk {
  double w = 1, p = 1;
  std::size_t n = 0;
};

// NaN values are dropped. InputError for fewer than 3 or more than 5000 values, or
// all values identical (no test possible).
ShapiroWilk shapiro_wilk(std::vector<double> x);

}  // namespace mix::stats
