#pragma once
// The tails and density of the studentized range distribution, reached by the
// public cdf/pdf/quantile functions (implementation header, not installed).
#include "mix/stats/distributions.hpp"

namespace mix::stats::detail {

struct studentized_range_access {
  // log P(Q > q) (upper) or log P(Q <= q).
  static double log_tail(const studentized_range_distribution& dist, double q, bool upper);
  // The density of Q at q.
  static double density(const studentized_range_distribution& dist, double q);
};

}  // namespace mix::stats::detail
