#include "mix/stats/p_adjust.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "mix/error.hpp"

namespace mix::stats {

std::vector<double> p_adjust(const std::vector<double>& p, PAdjust method) {
  std::vector<double> out = p;
  if (method == PAdjust::none) return out;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!std::isnan(p[i])) idx.push_back(i);
  const double m = double(idx.size());
  if (method == PAdjust::bonferroni) {
    for (auto i : idx) out[i] = std::min(1.0, p[i] * m);
    return out;
  }
  // Holm (1979): ascending order, multiply the i-th smallest (0-based) by m - i, keep
  // the running maximum so the adjusted values stay in order.
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  double run = 0;
  for (std::size_t r = 0; r < idx.size(); ++r) {
    run = std::max(run, std::min(1.0, p[idx[r]] * (m - double(r))));
    out[idx[r]] = run;
  }
  return out;
}

PAdjust parse_p_adjust(const std::string& name, const std::string& what) {
  if (name == "none") return PAdjust::none;
  if (name == "bonferroni") return PAdjust::bonferroni;
  if (name == "holm") return PAdjust::holm;
  throw InputError(fmt::format("{} must be 'none', 'bonferroni' or 'holm', not '{}'", what, name));
}

std::string p_adjust_name(PAdjust method) {
  switch (method) {
    case PAdjust::bonferroni: return "bonferroni";
    case PAdjust::holm: return "holm";
    default: return "none";
  }
}

}  // namespace mix::stats
