#pragma once
// Hertz–Mindlin contact between coarse aggregates (report Eqs 3.1–3.2, Section 3.2):
//   F_n = -k_n δ_n^1.5 - η_n δ_n^0.25 v_n,   F_t = min(-k_t δ_n^0.5 δ_t - η_t δ_n^0.25 v_t, μ F_n)
// with k_n = 4/3 E* √R*, k_t = 8 G* √R* (Mindlin) and η from the coefficient of
// restitution. The damping constant is obtained by solving the dimensionless impact
// problem once, so that a binary collision rebounds with exactly the requested e.
#include "mix/dem/types.hpp"

namespace mix::dem {


inline double shear_modulus(double youngs, double poisson) { return youngs / (2.0 * (1.0 + poisson)); }
// Effective moduli of two bodies of the same material: 1/E* = 2(1-ν²)/E, 1/G* = 2(2-ν)/G.
inline double effective_youngs(const Material& m) { return m.youngs / (2.0 * (1.0 - m.poisson * m.poisson)); }
inline double effective_shear(const Material& m) {
  return shear_modulus(m.youngs, m.poisson) / (2.0 * (2.0 - m.poisson));
}

// Rayleigh time t_R = πR√(ρ/G)/(0.1631ν + 0.8766) of a sphere of radius R (s).
double rayleigh_time(double radius, const Material& m);

// Dimensionless damping constant c of the impact problem ξ'' = -ξ^1.5 - c ξ^0.25 ξ'
// (repulsive force only) that rebounds with restitution e; η_n = c √(m* k_n).
double damping_constant_from_restitution(double e);
// Restitution of that problem for a given c (the inverse map; used by tests).
double restitution_from_damping_constant(double c);

// Hertz duration of an elastic head-on impact: t_c = 2 (δ_max/v0) ∫0^1 (1-x^2.5)^-1/2 dx,
// δ_max = (15 m* v0² / (16 E* √R*))^0.4.
double hertz_contact_duration(double reduced_mass, double reduced_radius, double effective_youngs,
                              double impact_speed);

// Coefficients of Eqs 3.1–3.2 for one pair (force = coefficient × powers of δ).
struct HertzMindlin {
  double kn;     // N/m^1.5: F = kn δ^1.5
  double kt;     // N/m^1.5: tangential stiffness k_t √δ
  double eta_n;  // N·s/m^1.25: η_n δ^0.25
  double eta_t;
};
HertzMindlin hertz_mindlin(double reduced_radius, double reduced_mass, const Material& m,
                           double damping_constant);

}  // namespace mix::dem
