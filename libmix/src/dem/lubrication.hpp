#pragma once
// Non-contact forces of the fine aggregate matrix (FAM) between coarse aggregates.
//  - FAM law (Section 3.3): μ(I, Iv) rheology, Eqs 3.7–3.16 with the constants of Eq 4.3,
//    and the pair forces of Eqs 3.17–3.18;
//  - Newtonian lubrication of Eqs 3.3–3.4 (Chapter 3 comparison).
// Forces are written as drags F = −c v; the engine integrates them implicitly per pair,
// so only the mobility 1/c (finite everywhere, zero where c is unbounded) is returned.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "mix/dem/types.hpp"
#include "vec.hpp"

namespace mix::dem {

// μ_eff(I, Iv) = μ1 + (μ2−μ1)/(1 + I0/I) + μ3/(1 + I1/Iv)   (Eq 3.11, constants Eq 4.3)
// φ = φm / ((1 + αI)(1 + ξ Iv^(0.5+I)))                          (Eq 3.12)
// The report does not print φm, α, ξ: defaults φm = 0.585 and ξ = 1 are Boyer et al.'s
// (2011) φ(Iv) fit, α = 1 a dense-flow dilatancy of order one.
struct FamRheology {
  double mu1 = 0.265, mu2 = 0.625, i0 = 0.35;  // Eq 4.3: μ1 = 0.265, μ2 − μ1 = 0.36, I0 = 0.35
  double mu3 = 1.15, i1 = 0.05;                // Eq 4.3
  double phi_m = 0.585, alpha = 1.0, xi = 1.0;
};

double mu_collisional(const FamRheology& r, double inertial);                 // μ_c(I), Eq 3.8
double mu_effective(const FamRheology& r, double inertial, double viscous);   // Eq 3.11 / 4.3
double solid_fraction(const FamRheology& r, double inertial, double viscous); // Eq 3.12
// Dilation x = (φc − φ)/φ of the FAM. Flow alone (Eq 3.12): x = ξ Iv^(0.5+I). Air voids
// in the FAM dilate it further by x_air; the two combine like the factors of Eq 3.12,
// 1 + x = (1 + ξ Iv^(0.5+I))(1 + x_air).
double fam_dilation(const FamRheology& r, double inertial, double viscous, double x_air = 0.0);
// Relative effective viscosities (dimensionless), Eqs 3.13–3.14, at FAM air dilation x_air.
double eta_eff_t(const FamRheology& r, double inertial, double viscous, double x_air = 0.0);
double eta_eff_n(const FamRheology& r, double inertial, double viscous, double x_air = 0.0);
// Their inverses, finite as Iv → 0 (where the viscosities diverge).
double inv_eta_eff_t(const FamRheology& r, double inertial, double viscous, double x_air = 0.0);
double inv_eta_eff_n(const FamRheology& r, double inertial, double viscous, double x_air = 0.0);

// Inertial and viscous numbers, Eqs 3.7 and 3.9.
inline double inertial_number(double shear_rate, double d, double pressure, double rho_s) {
  return shear_rate * d / std::sqrt(pressure / rho_s);
}
inline double viscous_number(double eta_f, double shear_rate, double pressure) { return eta_f * shear_rate / pressure; }

// FAM coating thickness, Eq 4.5: t_c = [(1 + 1/φ_vol)^(1/3) − 1] R_a with φ_vol = V_ca/V_FAM.
double coating_thickness(double phi_vol, double mean_radius);


struct LubricationLaw {
  LubricationModel model = LubricationModel::fam;
  double eta_f = 0.25;          // binder viscosity in the simulation (Pa·s), already ÷ k
  double roughness = 0;         // t (m): below a gap of 2t the force no longer grows (Fig 3.2)
  double h_max = 0;             // H_max (m): beyond a gap of 2 H_max the force is zero
  double fluid_volume = 0;      // V (m³): FAM volume of one pair bridge, Eqs 3.3 and 3.17
  double scale = 1.0;           // calibration multiplier on the FAM stresses
  double d_mean = 0;            // mean particle diameter for I (m), Eq 3.7
  // Shear rate of the system in I and Iv (1/s). The report's "local shear rate" is taken
  // as the specimen's (mean field: the gyratory shear rate θ·2π/T_gyr), together with
  // the confining pressure as the local pressure. 0 = use the gap's own |v_rel|/h.
  double shear_rate = 0;
  // Resist relative rotation of a bonded pair by the bridge's shear (an addition to the
  // report's point forces; without it loose bonded packings collapse by rolling).
  bool rolling = true;
  double rho_s = 2650;          // particle density for I (kg/m³)
  // Air-void dilation of the FAM, x_air = β V_air / V_FAM, set by the driver from the
  // specimen height (volume conservation of the FAM: all air voids are in the FAM, so
  // the FAM approaches its jammed state, and its viscosities diverge, as V_air → 0).
  double air_dilation = 0;
  FamRheology rheology;
};

// Eqs 3.13–3.14 depend on the pair only through the gap when the shear rate is the
// system's: the inverse relative viscosities are then one pair of numbers per step.
struct FamState {
  double inv_eta_n = 0, inv_eta_t = 0;  // 1/η_eff,n and 1/η_eff,t
  double inertial = 0, viscous = 0;
};
FamState fam_state(const LubricationLaw& law, double shear_rate, double pressure);

// Mobilities of one pair at surface gap h (m) and relative velocities (m/s), under the
// local pressure σ (Pa): normal force F_n = −v_n / inv_cn, tangential F_t = −v_t / inv_ct.
struct PairMobility {
  double inv_cn = 0, inv_ct = 0;  // s/kg; +inf means no force (out of range)
  double inertial = 0, viscous = 0;
  bool active = false;
};
PairMobility lubrication_mobility(const LubricationLaw& law, double r_eff, double gap, double v_n,
                                  double v_t, double pressure);

namespace detail {
// Gap geometry of one bridge, Eqs 3.3–3.4 / 3.17–3.18, for one pair (T = double) or
// kLanes pairs (T = VD) with the same operations (inline: evaluated for every lubricated
// pair at every step). Only `active` is meaningful where it is false.
template <class T>
struct LubGeometryT {
  T h{};             // effective gap (roughness cut-off applied)
  T g{};             // 1 − 1/√(1 + V/(π R h²)), Eqs 3.3/3.17
  T ln_t{};          // 8/15 ln(R/h) + 0.9588, Eqs 3.4/3.18
  mask_t<T> active{};
};
using LubGeometry = LubGeometryT<double>;
template <class T>
inline LubGeometryT<T> lubrication_geometry(const LubricationLaw& law, T r_eff, T gap) {
  LubGeometryT<T> o;
  const double two_t = 2.0 * law.roughness;
  o.h = sel(gap < two_t, T{} + two_t, gap);  // Fig 3.2: gap-independent below 2t
  o.h = sel(o.h <= 0.0, 1e-3 * r_eff, o.h);
  o.g = 1.0 - 1.0 / vsqrt(1.0 + law.fluid_volume / (std::numbers::pi * r_eff * o.h * o.h));
  const T ln_t = 8.0 / 15.0 * vlog(r_eff / o.h) + 0.9588;
  o.ln_t = sel(ln_t < 0.0, T{}, ln_t);
  // Fig 3.2: zero beyond 2 H_max
  o.active = (gap <= 2.0 * law.h_max) & ((o.g > 0.0) | (o.ln_t > 0.0));
  if (law.model == LubricationModel::none) o.active = mask_t<T>{};
  return o;
}
// Eqs 3.15–3.18 as mobilities 1/c (+inf: no force) at the FAM state of the step.
template <class T>
struct FamMobilityT {
  T inv_cn{}, inv_ct{};
};
template <class T>
inline FamMobilityT<T> fam_mobility(const LubricationLaw& law, T r_eff, const LubGeometryT<T>& geo,
                                    const FamState& fam) {
  constexpr double pi = std::numbers::pi, inf = std::numeric_limits<double>::infinity();
  FamMobilityT<T> m;
  const double s = law.scale * law.eta_f;
  // Eq 3.15 σ_n = η_eff,n η_f v_n/h into Eq 3.17: F_n = 6π R² σ_n g  →  1/c_n
  const T an = 6.0 * pi * r_eff * r_eff * geo.g * s / geo.h;
  m.inv_cn = sel(an > 0.0, fam.inv_eta_n / an, T{} + inf);
  // Eq 3.16 τ = η_eff,t η_f v_t/h into Eq 3.18: F_t = 6π R h τ [..] →  1/c_t
  const T at = 6.0 * pi * r_eff * geo.ln_t * s;
  m.inv_ct = sel(at > 0.0, fam.inv_eta_t / at, T{} + inf);
  return m;
}
inline PairMobility fam_mobility(const LubricationLaw& law, double r_eff, const LubGeometry& geo, const FamState& fam) {
  const FamMobilityT<double> f = fam_mobility<double>(law, r_eff, geo, fam);
  PairMobility m;
  m.active = true;
  m.inertial = fam.inertial;
  m.viscous = fam.viscous;
  m.inv_cn = f.inv_cn;
  m.inv_ct = f.inv_ct;
  return m;
}
}  // namespace detail

// Force magnitudes of Eqs 3.17/3.18 (FAM) or 3.3/3.4 (Newtonian) for given velocities,
// explicit evaluation (for tests and diagnostics): returns {F_n, F_t} opposing v.
struct PairForce {
  double normal = 0, tangential = 0;
};
PairForce lubrication_force(const LubricationLaw& law, double r_eff, double gap, double v_n, double v_t,
                            double pressure);

}  // namespace mix::dem

