#include "contact.hpp"

#include <cmath>
#include <numbers>

#include "mix/error.hpp"

namespace mix::dem {

double rayleigh_time(double radius, const Material& m) {
  const double g = shear_modulus(m.youngs, m.poisson);
  return std::numbers::pi * radius * std::sqrt(m.density / g) / (0.1631 * m.poisson + 0.8766);
}

double restitution_from_damping_constant(double c) {
  // ξ'' = -ξ^1.5 - c ξ^0.25 ξ' from ξ=0, ξ'=1 (lengths scaled by (m v0²/k_n)^0.4, times
  // by that over v0, which makes the problem independent of v0). The contact force is
  // clamped at zero (no cohesion), so once it would turn attractive the spheres leave
  // with constant velocity: e is the normal speed at that instant. RK4, fine step.
  double x = 0.0, v = 1.0;
  const double h = 2e-4;
  auto acc = [c](double xi, double vi) {
    if (xi <= 0.0) return 0.0;
    const double f = -std::pow(xi, 1.5) - c * std::pow(xi, 0.25) * vi;
    return f < 0.0 ? f : 0.0;
  };
  for (int i = 0; i < 200000; ++i) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (v < 0.0 && (x <= 0.0 || acc(x, v) == 0.0)) return -v;
  }
  return 0.0;  // fully damped within the horizon
}

double damping_constant_from_restitution(double e) {
  if (!(e > 0.0 && e <= 1.0)) throw InputError("coefficient of restitution must be in (0, 1]");
  if (e == 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (restitution_from_damping_constant(hi) > e) hi *= 2.0;
  for (int i = 0; i < 60; ++i) {  // e(c) is decreasing
    const double mid = 0.5 * (lo + hi);
    (restitution_from_damping_constant(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double hertz_contact_duration(double reduced_mass, double reduced_radius, double effective_youngs,
                              double impact_speed) {
  const double dmax = std::pow(15.0 * reduced_mass * impact_speed * impact_speed /
                                   (16.0 * effective_youngs * std::sqrt(reduced_radius)),
                               0.4);
  // ∫0^1 (1-x^{5/2})^{-1/2} dx = (2/5) B(2/5, 1/2)
  const double integral = 0.4 * std::beta(0.4, 0.5);
  return 2.0 * integral * dmax / impact_speed;
}

HertzMindlin hertz_mindlin(double reduced_radius, double reduced_mass, const Material& m,
                           double damping_constant) {
  HertzMindlin c{};
  const double sr = std::sqrt(reduced_radius);
  c.kn = 4.0 / 3.0 * effective_youngs(m) * sr;  // Eq 3.1 elastic term
  c.kt = 8.0 * effective_shear(m) * sr;         // Eq 3.2 (Mindlin no-slip stiffness)
  c.eta_n = damping_constant * std::sqrt(reduced_mass * c.kn);
  c.eta_t = damping_constant * std::sqrt(reduced_mass * c.kt);
  return c;
}

}  // namespace mix::dem
