#include "mix/packing.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "mix/error.hpp"

namespace mix::packing {

PackingResult compressible_packing(const std::vector<SizeClass>& classes, double compaction_index) {
  if (!(compaction_index > 0 && std::isfinite(compaction_index)))
    throw InputError(fmt::format("compaction_index {}: must be positive and finite", compaction_index));
  double total = 0;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const SizeClass& c = classes[i];
    if (!(c.size_mm > 0 && std::isfinite(c.size_mm)))
      throw InputError(fmt::format("classes[{}].size_mm {}: must be positive", i, c.size_mm));
    if (!(c.volume_fraction >= 0 && std::isfinite(c.volume_fraction)))
      throw InputError(fmt::format("classes[{}].volume_fraction {}: must be at least 0", i, c.volume_fraction));
    if (!(c.residual_packing > 0 && c.residual_packing < 1))
      throw InputError(fmt::format("classes[{}].residual_packing {}: must be in (0, 1)", i, c.residual_packing));
    total += c.volume_fraction;
  }
  if (!(total > 0)) throw InputError("classes: no class has a positive volume_fraction");
  std::vector<std::size_t> present;  // coarsest first (the model's order d_1 ≥ d_2 ≥ ...)
  for (std::size_t i = 0; i < classes.size(); ++i)
    if (classes[i].volume_fraction > 0) present.push_back(i);
  std::stable_sort(present.begin(), present.end(),
                   [&](std::size_t a, std::size_t b) { return classes[a].size_mm > classes[b].size_mm; });
  PackingResult r;
  r.class_virtual_packing.assign(classes.size(), 0.0);
  r.virtual_packing = std::numeric_limits<double>::infinity();
  for (std::size_t ii = 0; ii < present.size(); ++ii) {
    const SizeClass& ci = classes[present[ii]];
    const double bi = ci.residual_packing;
    double s = 0;
    for (std::size_t jj = 0; jj < present.size(); ++jj) {
      if (jj == ii) continue;
      const SizeClass& cj = classes[present[jj]];
      const double yj = cj.volume_fraction / total, bj = cj.residual_packing;
      if (cj.size_mm > ci.size_mm) {  // coarser grain j: wall effect on the dominant i
        const double b = 1.0 - std::pow(1.0 - ci.size_mm / cj.size_mm, 1.50);
        s += (1.0 - bi + b * bi * (1.0 - 1.0 / bj)) * yj;
      } else if (cj.size_mm < ci.size_mm) {  // finer grain j: loosening of the dominant i
        const double a = std::sqrt(1.0 - std::pow(1.0 - cj.size_mm / ci.size_mm, 1.02));
        s += (1.0 - a * bi / bj) * yj;
      } else {  // the same size: a = b = 1
        s += (1.0 - bi / bj) * yj;
      }
    }
    const double g = bi / (1.0 - s);
    r.class_virtual_packing[present[ii]] = g;
    if (g < r.virtual_packing) {
      r.virtual_packing = g;
      r.dominant_class = present[ii];
    }
  }
  // K = Σ (y_i/β_i)/(1/φ − 1/γ_i) rises from 0 to ∞ as φ goes from 0 to γ.
  auto excess = [&](double phi) {
    double k = 0;
    for (std::size_t i : present)
      k += (classes[i].volume_fraction / total / classes[i].residual_packing) /
           (1.0 / phi - 1.0 / r.class_virtual_packing[i]);
    return k - compaction_index;
  };
  const double hi = r.virtual_packing * (1.0 - 1e-15);
  if (excess(hi) <= 0) {  // K beyond what double precision resolves below γ
    r.packing = hi;
    return r;
  }
  std::uintmax_t iterations = 200;
  const auto root = boost::math::tools::toms748_solve(excess, r.virtual_packing * 1e-12, hi,
                                                      boost::math::tools::eps_tolerance<double>(52), iterations);
  r.packing = 0.5 * (root.first + root.second);
  return r;
}

std::vector<SizeClass> classes_passing(const gradation::Gradation& g, double top_mm, double residual_packing,
                                       double pan_size_ratio) {
  if (!(top_mm > 0)) throw InputError(fmt::format("top_mm {}: must be positive", top_mm));
  if (!(pan_size_ratio > 0 && pan_size_ratio < 1))
    throw InputError(fmt::format("pan_size_ratio {}: must be in (0, 1)", pan_size_ratio));
  if (g.size_mm.empty() || g.size_mm.size() != g.percent_passing.size())
    throw InputError("gradation: needs sieves with a % passing each");
  std::vector<std::size_t> order(g.size_mm.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return g.size_mm[a] > g.size_mm[b]; });
  // sieves at or below top_mm, largest first; the top one bounds the material
  std::vector<std::size_t> below;
  for (std::size_t i : order)
    if (g.size_mm[i] <= top_mm || gradation::same_sieve(g.size_mm[i], top_mm)) below.push_back(i);
  std::vector<SizeClass> out;
  if (below.empty()) return out;
  if (!gradation::same_sieve(g.size_mm[below.front()], top_mm) && g.size_mm[order.front()] > top_mm)
    throw InputError(fmt::format("top_mm {}: not one of the gradation's sieves", top_mm));
  const double top_pass = g.percent_passing[below.front()];
  if (!(top_pass > 0)) return out;
  for (std::size_t k = 0; k + 1 < below.size(); ++k) {
    const double upper = g.size_mm[below[k]], lower = g.size_mm[below[k + 1]];
    const double frac = (g.percent_passing[below[k]] - g.percent_passing[below[k + 1]]) / top_pass;
    out.push_back({std::sqrt(upper * lower), std::max(frac, 0.0), residual_packing});
  }
  out.push_back({pan_size_ratio * g.size_mm[below.back()], g.percent_passing[below.back()] / top_pass, residual_packing});
  return out;
}

}  // namespace mix::packing
