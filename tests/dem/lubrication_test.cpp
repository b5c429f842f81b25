// FAM and Newtonian lubrication against Eqs 3.3–3.4, 3.7–3.18, 4.3, 4.5, and the
// implicit pair integration against the analytic decay.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "dem/engine.hpp"  // private header (libmix/src)
#include "dem/lubrication.hpp"  // private header (libmix/src)

using namespace mix::dem;
constexpr double pi = std::numbers::pi;

TEST_CASE("Eq 4.3 rheology constants", "[dem][lubrication]") {
  FamRheology r;
  // at I = I0 and Iv = I1 each fraction is one half: 0.265 + 0.36/2 + 1.15/2
  CHECK(mu_effective(r, 0.35, 0.05) == Approx(0.265 + 0.18 + 0.575).epsilon(1e-12));
  CHECK(mu_effective(r, 0.0, 0.0) == Approx(0.265).epsilon(1e-12));
  CHECK(mu_effective(r, 1e9, 1e9) == Approx(0.265 + 0.36 + 1.15).epsilon(1e-6));
  // Eq 3.12 limits: φ → φm as I, Iv → 0
  CHECK(solid_fraction(r, 0.0, 0.0) == Approx(0.585).epsilon(1e-12));
}

TEST_CASE("Eq 4.5 coating thickness", "[dem][lubrication]") {
  CHECK(coating_thickness(1.0, 2e-3) == Approx((std::cbrt(2.0) - 1.0) * 2e-3).epsilon(1e-12));
  // coated spheres of radius R + t_c hold V_ca + V_FAM: (1 + t/R)³ = 1 + 1/φ_vol
  const double phi = 1.214, t = coating_thickness(phi, 1.0);
  CHECK(std::pow(1.0 + t, 3) == Approx(1.0 + 1.0 / phi).epsilon(1e-12));
}

namespace {
LubricationLaw fam_law() {
  LubricationLaw law;
  law.model = LubricationModel::fam;
  law.eta_f = 0.25;
  law.roughness = 10e-6;
  law.h_max = 0.5e-3;
  law.fluid_volume = 2e-9;
  law.d_mean = 4e-3;
  law.rho_s = 2650;
  return law;
}
// Eqs 3.7–3.18 written out directly from the report.
struct Expected {
  double fn, ft;
};
Expected fam_by_hand(const LubricationLaw& law, double r, double h, double vn, double vt, double sigma) {
  const auto& c = law.rheology;
  const double gd = std::sqrt(vn * vn + vt * vt) / h;
  const double i = gd * law.d_mean / std::sqrt(sigma / law.rho_s);  // Eq 3.7
  const double iv = law.eta_f * gd / sigma;                          // Eq 3.9
  const double phi = c.phi_m / ((1 + c.alpha * i) * (1 + c.xi * std::pow(iv, 0.5 + i)));  // Eq 3.12
  const double phic = c.phi_m / (1 + c.alpha * i);
  const double muc = c.mu1 + (c.mu2 - c.mu1) / (1 + c.i0 / i);
  const double etat = 1 + 2.5 * phi / (1 - phi / phic) + muc * std::pow(phi / (phic - phi), 2);  // Eq 3.13
  const double etan = std::pow(phi / (phic - phi), 2);                                       // Eq 3.14
  const double sn = etan * law.eta_f * vn / h;                                               // Eq 3.15
  const double tau = etat * law.eta_f * vt / h;                                              // Eq 3.16
  const double fn = 6 * pi * r * r * sn * (1 - 1 / std::sqrt(1 + law.fluid_volume / (pi * r * h * h)));  // Eq 3.17
  const double ft = 6 * pi * r * h * tau * (8.0 / 15.0 * std::log(r / h) + 0.9588);                  // Eq 3.18
  return {fn, ft};
}
}  // namespace

TEST_CASE("FAM forces match Eqs 3.17–3.18 for prescribed gaps and velocities", "[dem][lubrication]") {
  const auto law = fam_law();
  for (double h : {50e-6, 200e-6, 0.9e-3})
    for (double vn : {1e-4, 1e-2})
      for (double vt : {0.0, 3e-3}) {
        const auto f = lubrication_force(law, 1e-3, h, vn, vt, 6e5);
        const auto e = fam_by_hand(law, 1e-3, h, vn, vt, 6e5);
        INFO("h " << h << " vn " << vn << " vt " << vt);
        CHECK(f.normal == Approx(e.fn).epsilon(1e-9));
        CHECK(f.tangential == Approx(e.ft).epsilon(1e-9).margin(1e-300));
      }
}

TEST_CASE("roughness and H_max cut-offs of Fig 3.2", "[dem][lubrication]") {
  const auto law = fam_law();
  // beyond 2 H_max: no force
  CHECK(lubrication_force(law, 1e-3, 1.01e-3, 1e-2, 1e-2, 6e5).normal == 0.0);
  CHECK_FALSE(lubrication_mobility(law, 1e-3, 1.01e-3, 1e-2, 1e-2, 6e5).active);
  // below 2t the force no longer depends on the gap (also in overlap)
  const auto a = lubrication_force(law, 1e-3, 20e-6, 1e-2, 1e-3, 6e5);
  const auto b = lubrication_force(law, 1e-3, 5e-6, 1e-2, 1e-3, 6e5);
  const auto c = lubrication_force(law, 1e-3, -3e-6, 1e-2, 1e-3, 6e5);
  CHECK(a.normal == Approx(b.normal).epsilon(1e-12));
  CHECK(a.normal == Approx(c.normal).epsilon(1e-12));
  const auto e = fam_by_hand(law, 1e-3, 20e-6, 1e-2, 1e-3, 6e5);
  CHECK(b.normal == Approx(e.fn).epsilon(1e-9));
}

TEST_CASE("Newtonian lubrication matches Eqs 3.3–3.4", "[dem][lubrication]") {
  auto law = fam_law();
  law.model = LubricationModel::newtonian;
  const double r = 1.5e-3, h = 100e-6, vn = 2e-3, vt = 5e-3;
  const auto f = lubrication_force(law, r, h, vn, vt, 6e5);
  const double fn = 6 * pi * law.eta_f * r * r * vn / h * (1 - 1 / std::sqrt(1 + law.fluid_volume / (pi * r * h * h)));
  const double ft = 6 * pi * law.eta_f * r * vt * (8.0 / 15.0 * std::log(r / h) + 0.9588);
  CHECK(f.normal == Approx(fn).epsilon(1e-12));
  CHECK(f.tangential == Approx(ft).epsilon(1e-12));
}

namespace {
// Two equal spheres at a fixed gap sliding tangentially; only the Newtonian drag acts.
// Translation and rotation couple: d v_t/dt = −c_t (2/m + 2 ℓ²/I) v_t with ℓ = R + h/2
// the lever arm to the mid-gap point and I = 2/5 m R²: rate k c_t/m, k = 2 + 5 (ℓ/R)².
double sliding_decay(double c_dt_over_m, int steps, double* c_t_out, double* m_out, double* dt_out, double* k_out) {
  const double r = 2e-3;
  Material mat;
  const double m = mat.density * 4.0 / 3.0 * pi * r * r * r;
  const double dt = 1e-6;
  LubricationLaw law;
  law.model = LubricationModel::newtonian;
  law.h_max = 0.5e-3;
  law.roughness = 1e-6;
  law.fluid_volume = 1e-9;
  const double h = 0.2e-3, reff = 0.5 * r;
  const double lt = 8.0 / 15.0 * std::log(reff / h) + 0.9588;
  const double ct = c_dt_over_m * m / dt;
  law.eta_f = ct / (6 * pi * reff * lt);  // Eq 3.4 coefficient = ct
  EngineConfig cfg;
  cfg.material = mat;
  cfg.gravity = {0, 0, 0};
  cfg.dt = dt;
  cfg.lubrication = law;
  Engine eng(cfg);
  eng.mould().cylinder = eng.mould().bottom = eng.mould().top = false;
  eng.add_sphere({0, 0, -(r + 0.5 * h)}, r);
  eng.add_sphere({0, 0, r + 0.5 * h}, r);
  const double v0 = 1e-4;
  eng.set_velocity(0, {-0.5 * v0, 0, 0});
  eng.set_velocity(1, {0.5 * v0, 0, 0});
  eng.run(std::size_t(steps));
  const auto va = eng.velocity(0), vb = eng.velocity(1);
  const auto wa = eng.angular_velocity(0), wb = eng.angular_velocity(1);
  const auto pa = eng.position(0), pb = eng.position(1);
  // contact-point relative velocity along x (lower body may be index 0 or 1 after sorting)
  const bool a_low = pa[2] < pb[2];
  const auto& vl = a_low ? va : vb;
  const auto& vu = a_low ? vb : va;
  const auto& wl = a_low ? wa : wb;
  const auto& wu = a_low ? wb : wa;
  const double arm = r + 0.5 * h;
  const double rel = (vu[0] + wu[1] * (-arm)) - (vl[0] + wl[1] * arm);  // (ω × ℓ)_x = ω_y ℓ_z
  *k_out = 2.0 + 5.0 * (arm / r) * (arm / r);
  *c_t_out = ct;
  *m_out = m;
  *dt_out = dt;
  return rel / v0;
}
}  // namespace

TEST_CASE("implicit lubrication: explicit-rate accuracy and stiff-rate stability", "[dem][lubrication]") {
  double ct, m, dt, k;
  // mild: c dt/m = 0.002 → exp(−k c t/m) after 100 steps
  const double mild = sliding_decay(0.002, 100, &ct, &m, &dt, &k);
  const double x = k * ct * dt / m;
  CHECK(mild == Approx(std::pow(1.0 / (1.0 + x), 100)).epsilon(0.005));  // backward Euler
  CHECK(mild == Approx(std::exp(-100 * x)).epsilon(0.015));              // exact ODE
  // stiff: c dt/m = 50 (damping time 140× shorter than dt): backward Euler decay, no
  // sign change or growth
  const double s1 = sliding_decay(50, 1, &ct, &m, &dt, &k);
  const double s3 = sliding_decay(50, 3, &ct, &m, &dt, &k);
  CHECK(s1 > 0);
  // without forces the solve stops at tol² = 1e-4 of its first residual: ~1e-4 v0 left
  CHECK(s1 == Approx(1.0 / (1.0 + k * 50.0)).margin(2e-4));
  CHECK(s3 >= 0);
  CHECK(s3 < s1);
}

TEST_CASE("implicit lubrication: a stiff squeeze under a steady load moves at F/c_n", "[dem][lubrication]") {
  // Sphere B rests on sphere A through a Newtonian film, A on the bottom plate; gravity
  // pushes B into the film. With c_n dt/m = 1000 the drag is far stiffer than the step,
  // yet the quasi-steady approach speed must be the physical m g/c_n — not a creep set
  // by the solver's tolerance (which an iteration started from the kicked velocity and
  // stopped relative to its own first residual produced, at any viscosity).
  const double r = 2e-3, h = 0.2e-3, dt = 1e-6;
  Material mat;
  mat.youngs /= 100;
  const double m = mat.density * 4.0 / 3.0 * pi * r * r * r;
  LubricationLaw law;
  law.model = LubricationModel::newtonian;
  law.h_max = 0.5e-3;
  law.roughness = 1e-6;
  law.fluid_volume = 1e-9;
  const double reff = 0.5 * r;
  const double g_v = 1.0 - 1.0 / std::sqrt(1.0 + law.fluid_volume / (pi * reff * h * h));
  for (double stiffness : {1000.0, 10.0}) {
    const double cn = stiffness * m / dt;
    law.eta_f = cn * h / (6 * pi * reff * reff * g_v);  // Eq 3.3 coefficient = cn
    EngineConfig cfg;
    cfg.material = mat;
    cfg.dt = dt;
    cfg.lubrication = law;
    Engine eng(cfg);
    eng.mould().cylinder = eng.mould().top = false;
    eng.mould().bottom = true;
    eng.mould().z_bottom = 0;
    eng.add_sphere({0, 0, r}, r);
    eng.add_sphere({0, 0, 3 * r + h}, r);
    // the speed from the displacement (the velocities held between steps carry half a
    // kick of the unbalanced contact and gravity forces, which the drag then absorbs)
    auto gap = [&] { return std::fabs(eng.position(1)[2] - eng.position(0)[2]); };
    eng.run(2000);  // A's wall contact rings down; B creeps
    const double g0 = gap();
    eng.run(2000);
    const double speed = (gap() - g0) / (2000 * dt);
    const double c_now = 6 * pi * law.eta_f * reff * reff * g_v / h;  // gap has not moved measurably
    INFO("c dt/m = " << stiffness << ", approach speed " << speed);
    CHECK(speed == Approx(-m * 9.81 / c_now).epsilon(0.03));
  }
}
