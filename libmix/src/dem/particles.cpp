#include "particles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include "mix/error.hpp"

namespace mix::dem {

namespace {
constexpr double pi = std::numbers::pi;
}

double nonsphericity(double ratio) {
  const double r1 = 1.0, r2 = ratio;
  const double l = std::max(r1 + r2 + r1 / std::sqrt(2.0), 2.0 * r1);  // Eq 4.1
  const double r = r1 + 0.5 * r2;
  return 1.0 - l / (2.0 * r);
}

CompositeGeometry composite_geometry(double r1, double r2) {
  if (!(r1 > 0) || r2 < 0 || r2 > r1) throw InputError("composite particle: need 0 <= R2 <= R1, R1 > 0");
  CompositeGeometry g;
  g.r1 = r1;
  g.r2 = r2;
  // Axis z from the main centre (z=0) through the peripheral centre (z=r1). Cross
  // sections are disks of radius² ρ²(z): main sphere below z_int, peripheral above.
  const double d = r1;
  const double zi = r2 > 0 ? (d * d + r1 * r1 - r2 * r2) / (2 * d) : r1;
  auto rho2 = [&](double z) { return z <= zi ? r1 * r1 - z * z : r2 * r2 - (z - d) * (z - d); };
  // 3-point Gauss–Legendre is exact for the quartic integrands (ρ⁴, ρ² z²).
  const std::array<double, 3> xg{-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const std::array<double, 3> wg{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double m0 = 0, m1 = 0, m2 = 0, m4 = 0;  // ∫ρ², ∫ρ²z, ∫ρ²z², ∫ρ⁴
  auto piece = [&](double a, double b) {
    if (b <= a) return;
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    for (int k = 0; k < 3; ++k) {
      const double z = c + h * xg[k], w = wg[k] * h, p = rho2(z);
      m0 += w * p;
      m1 += w * p * z;
      m2 += w * p * z * z;
      m4 += w * p * p;
    }
  };
  piece(-r1, zi);
  if (r2 > 0) piece(zi, d + r2);
  g.volume = pi * m0;
  const double zc = m1 / m0;
  g.z_main = -zc;
  g.z_peri = d - zc;
  g.inertia_axial = pi * m4 / 2.0;                                // disk: ρ⁴/2 per area element
  g.inertia_transverse = pi * m4 / 4.0 + pi * (m2 - m1 * m1 / m0);  // parallel-axis to COM
  return g;
}

CompositeGeometry composite_for_diameter(double diameter, double ratio) {
  const double target = pi / 6.0 * diameter * diameter * diameter;
  const auto unit = composite_geometry(1.0, ratio);
  const double r1 = std::cbrt(target / unit.volume);
  return composite_geometry(r1, ratio * r1);
}

MonteCarloMass monte_carlo_composite(double r1, double r2, std::size_t samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-r1, r1), uz(-r1, r1 + r2);
  const double box = (2 * r1) * (2 * r1) * (2 * r1 + r2);
  std::size_t hit = 0;
  double sz = 0, sz2 = 0, sr2 = 0;
  for (std::size_t i = 0; i < samples; ++i) {
    const double x = ux(rng), y = ux(rng), z = uz(rng);
    const double r2xy = x * x + y * y;
    const bool in1 = r2xy + z * z <= r1 * r1;
    const bool in2 = r2xy + (z - r1) * (z - r1) <= r2 * r2;
    if (in1 || in2) {
      ++hit;
      sz += z;
      sz2 += z * z;
      sr2 += r2xy;
    }
  }
  MonteCarloMass m;
  const double p = double(hit) / double(samples);
  m.volume = p * box;
  m.volume_std_error = std::sqrt(p * (1 - p) / double(samples)) * box;
  const double dv = box / double(samples);
  m.centroid_z = sz / double(hit);
  m.inertia_axial = sr2 * dv;
  // transverse about COM: ∫(x² + z²) − V zc² (x² ≡ half of ρ⊥²)
  m.inertia_transverse = (0.5 * sr2 + sz2) * dv - m.volume * m.centroid_z * m.centroid_z;
  return m;
}

double percent_passing_at(const gradation::Gradation& g, double size_mm) {
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < g.size_mm.size(); ++i) pts.emplace_back(g.size_mm[i], g.percent_passing[i]);
  std::sort(pts.begin(), pts.end());
  if (pts.empty()) throw InputError("gradation: no sieves");
  if (size_mm <= pts.front().first) return pts.front().second * size_mm / pts.front().first;
  if (size_mm >= pts.back().first) return pts.back().second;
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (size_mm <= pts[i].first) {
      const double t = std::log(size_mm / pts[i - 1].first) / std::log(pts[i].first / pts[i - 1].first);
      return pts[i - 1].second + t * (pts[i].second - pts[i - 1].second);
    }
  return pts.back().second;
}

std::vector<SizeClass> coarse_size_classes(const gradation::Gradation& g, double cut_mm) {
  if (g.size_mm.size() != g.percent_passing.size() || g.size_mm.size() < 2)
    throw InputError("gradation: need at least two sieves with percent passing");
  std::vector<std::pair<double, double>> pts;
  for (std::size_t i = 0; i < g.size_mm.size(); ++i) {
    if (!(g.size_mm[i] > 0 && g.size_mm[i] < 1000))
      throw InputError(fmt::format("gradation: sieve opening {} mm is not a positive size below 1000 mm", g.size_mm[i]));
    if (!(g.percent_passing[i] >= 0 && g.percent_passing[i] <= 100))
      throw InputError(fmt::format("gradation: percent passing {} on the {} mm sieve is outside 0..100",
                                   g.percent_passing[i], g.size_mm[i]));
    pts.emplace_back(g.size_mm[i], g.percent_passing[i]);
  }
  std::sort(pts.begin(), pts.end());
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].first == pts[i - 1].first)  // a zero-width size class has no particles to sample
      throw InputError(fmt::format("gradation: the {} mm sieve is listed twice", pts[i].first));
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (pts[i].second + 1e-9 < pts[i - 1].second)
      throw InputError(fmt::format("gradation: percent passing decreases from the {} mm to the {} mm sieve",
                                   pts[i - 1].first, pts[i].first));
  if (pts.back().second < 100.0 - 1e-9) pts.emplace_back(1.5 * pts.back().first, 100.0);
  const double p_cut = percent_passing_at(g, cut_mm);
  std::vector<SizeClass> out;
  double lower = cut_mm, p_low = p_cut;
  for (const auto& [s, p] : pts) {
    if (s <= cut_mm + 1e-12) continue;
    if (p > p_low) out.push_back({lower, s, p - p_low});
    lower = s;
    p_low = p;
  }
  double total = 0;
  for (const auto& c : out) total += c.mass_fraction;
  if (out.empty() || total <= 0)
    throw InputError(fmt::format("gradation: no aggregate is retained above {} mm (nothing to simulate)", cut_mm));
  for (auto& c : out) c.mass_fraction /= total;
  return out;
}

namespace {
// Number of particles per unit mass-volume in a class with number density ∝ d⁻³ on
// [a, b]: mean volume = (π/6) ∫d³ d⁻³ / ∫d⁻³ = (π/6) (b − a) / ((a⁻² − b⁻²)/2).
double mean_volume(double a, double b) { return pi / 6.0 * (b - a) / (0.5 * (1 / (a * a) - 1 / (b * b))); }
}  // namespace

double particles_per_volume(const std::vector<SizeClass>& classes) {
  double n = 0;
  for (const auto& c : classes) n += c.mass_fraction / mean_volume(c.lower_mm * 1e-3, c.upper_mm * 1e-3);
  return n;
}

std::vector<double> sample_diameters(const std::vector<SizeClass>& classes, std::size_t count,
                                     std::mt19937_64& rng) {
  std::vector<double> weight;
  for (const auto& c : classes) weight.push_back(c.mass_fraction / mean_volume(c.lower_mm, c.upper_mm));
  const double total = std::accumulate(weight.begin(), weight.end(), 0.0);
  // largest-remainder rounding of the expected counts
  std::vector<std::size_t> n(classes.size());
  std::vector<std::pair<double, std::size_t>> rem;
  std::size_t used = 0;
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const double e = double(count) * weight[k] / total;
    n[k] = std::size_t(std::floor(e));
    used += n[k];
    rem.emplace_back(e - std::floor(e), k);
  }
  std::sort(rem.begin(), rem.end(), [](auto& a, auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  for (std::size_t i = 0; used < count; ++i, ++used) ++n[rem[i % rem.size()].second];
  std::vector<double> d;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const double a = classes[k].lower_mm * 1e-3, b = classes[k].upper_mm * 1e-3;
    const double ia = 1 / (a * a), ib = 1 / (b * b);
    // Stratified: the i-th particle of a class takes a quantile in [i/n, (i+1)/n), so a
    // small specimen's mass per class stays near its expectation (with iid quantiles the
    // 20-30 particles of a coarse class in a 300-particle mould scatter ±6-7 % in mass).
    for (std::size_t i = 0; i < n[k]; ++i) {
      const double q = (double(i) + u(rng)) / double(n[k]);
      d.push_back(1.0 / std::sqrt(ia - q * (ia - ib)));  // inverse CDF of d⁻³
    }
  }
  std::shuffle(d.begin(), d.end(), rng);
  return d;
}

}  // namespace mix::dem
