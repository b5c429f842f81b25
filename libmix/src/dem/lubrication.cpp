#include "lubrication.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

namespace mix::dem {

namespace {
constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

}  // namespace

double fam_dilation(const FamRheology& r, double inertial, double viscous, double x_air) {
  const double flow = viscous > 0 ? r.xi * std::pow(viscous, 0.5 + inertial) : 0.0;  // Eq 3.12
  const double air = std::max(x_air, 0.0);
  return flow + air + flow * air;
}

double mu_collisional(const FamRheology& r, double inertial) {
  if (inertial <= 0) return r.mu1;
  return r.mu1 + (r.mu2 - r.mu1) / (1.0 + r.i0 / inertial);  // Eq 3.8
}

double mu_effective(const FamRheology& r, double inertial, double viscous) {
  const double lub = viscous > 0 ? r.mu3 / (1.0 + r.i1 / viscous) : 0.0;
  return mu_collisional(r, inertial) + lub;  // Eq 3.11 with Eq 4.3
}

double solid_fraction(const FamRheology& r, double inertial, double viscous) {
  return r.phi_m / ((1.0 + r.alpha * inertial) * (1.0 + fam_dilation(r, inertial, viscous)));  // Eq 3.12
}

double eta_eff_n(const FamRheology& r, double inertial, double viscous, double x_air) {
  const double x = fam_dilation(r, inertial, viscous, x_air);  // (φc−φ)/φ
  return x > 0 ? 1.0 / (x * x) : inf;               // Eq 3.14: (φ/(φc−φ))²
}

double eta_eff_t(const FamRheology& r, double inertial, double viscous, double x_air) {
  const double x = fam_dilation(r, inertial, viscous, x_air);
  if (x <= 0) return inf;
  const double phi_c = r.phi_m / (1.0 + r.alpha * inertial);
  // Eq 3.13: 1 + (5/2) φ (1 − φ/φc)⁻¹ + μc (φ/(φc−φ))², with φ(1 − φ/φc)⁻¹ = φc/x
  return 1.0 + 2.5 * phi_c / x + mu_collisional(r, inertial) / (x * x);
}

double inv_eta_eff_n(const FamRheology& r, double inertial, double viscous, double x_air) {
  const double x = fam_dilation(r, inertial, viscous, x_air);
  return x * x;
}

double inv_eta_eff_t(const FamRheology& r, double inertial, double viscous, double x_air) {
  const double x = fam_dilation(r, inertial, viscous, x_air);
  const double phi_c = r.phi_m / (1.0 + r.alpha * inertial);
  return x * x / (x * x + 2.5 * phi_c * x + mu_collisional(r, inertial));
}

double coating_thickness(double phi_vol, double mean_radius) {
  return (std::cbrt(1.0 + 1.0 / phi_vol) - 1.0) * mean_radius;  // Eq 4.5
}

FamState fam_state(const LubricationLaw& law, double shear_rate, double pressure) {
  FamState f;
  f.inertial = inertial_number(shear_rate, law.d_mean, pressure, law.rho_s);  // Eq 3.7
  f.viscous = viscous_number(law.eta_f, shear_rate, pressure);              // Eq 3.9
  f.inv_eta_n = inv_eta_eff_n(law.rheology, f.inertial, f.viscous, law.air_dilation);
  f.inv_eta_t = inv_eta_eff_t(law.rheology, f.inertial, f.viscous, law.air_dilation);
  return f;
}

PairMobility lubrication_mobility(const LubricationLaw& law, double r_eff, double gap, double v_n,
                                  double v_t, double pressure) {
  PairMobility m;
  m.inv_cn = m.inv_ct = inf;
  const detail::LubGeometry geo = detail::lubrication_geometry<double>(law, r_eff, gap);
  if (!geo.active) return m;
  m.active = true;
  if (law.model == LubricationModel::newtonian) {
    // Eq 3.3: c_n = 6π η_f R² g / h;  Eq 3.4: c_t = 6π η_f R [8/15 ln(R/h) + 0.9588]
    const double cn = 6.0 * pi * law.eta_f * r_eff * r_eff * geo.g / geo.h;
    const double ct = 6.0 * pi * law.eta_f * r_eff * geo.ln_t;
    m.inv_cn = cn > 0 ? 1.0 / cn : inf;
    m.inv_ct = ct > 0 ? 1.0 / ct : inf;
    return m;
  }
  // FAM. Shear rate: the system's (mean field) or, if not given, the gap's own
  // |v_rel|/h (the v_rel,n + v_rel,t of Eq 3.15 read as a magnitude); then I (Eq 3.7)
  // and Iv (Eq 3.9) give the effective viscosities of Eqs 3.13–3.14.
  const double shear_rate = law.shear_rate > 0 ? law.shear_rate : std::sqrt(v_n * v_n + v_t * v_t) / geo.h;
  return detail::fam_mobility(law, r_eff, geo, fam_state(law, shear_rate, pressure));
}

PairForce lubrication_force(const LubricationLaw& law, double r_eff, double gap, double v_n, double v_t,
                            double pressure) {
  const auto m = lubrication_mobility(law, r_eff, gap, v_n, v_t, pressure);
  PairForce f;
  if (!m.active) return f;
  // inv_c = 0 only where the relative speed is zero, which makes the force zero too
  f.normal = (std::isfinite(m.inv_cn) && v_n != 0.0) ? v_n / m.inv_cn : 0.0;
  f.tangential = (std::isfinite(m.inv_ct) && v_t != 0.0) ? v_t / m.inv_ct : 0.0;
  return f;
}

}  // namespace mix::dem
