// Analytic verification of the contact law and integrator (issue 6, "Verification tests").
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "dem/contact.hpp"  // private header (libmix/src)
#include "dem/engine.hpp"  // private header (libmix/src)

using namespace mix::dem;

namespace {

// Two equal spheres approaching head-on along x, no walls, no gravity.
struct Impact {
  double e_measured = 0, duration = 0, v0 = 0;
};
Impact two_sphere_impact(const Material& m, double radius, double v0, double dt) {
  EngineConfig cfg;
  cfg.material = m;
  cfg.gravity = {0, 0, 0};
  cfg.dt = dt;
  cfg.lubrication.model = LubricationModel::none;
  Engine eng(cfg);
  eng.mould().cylinder = false;
  eng.mould().bottom = false;
  eng.mould().top = false;
  const double gap = 0.2 * radius;
  eng.add_sphere({-radius - 0.5 * gap, 0, 0}, radius);
  eng.add_sphere({radius + 0.5 * gap, 0, 0}, radius);
  eng.set_velocity(0, {0.5 * v0, 0, 0});
  eng.set_velocity(1, {-0.5 * v0, 0, 0});
  Impact out;
  out.v0 = v0;
  double t_on = -1, t_off = -1;
  for (int i = 0; i < 2000000 && t_off < 0; ++i) {
    eng.run(1);
    const auto st = eng.contact_stats();
    if (st.contacts > 0 && t_on < 0) t_on = eng.time() - 0.5 * dt;
    if (st.contacts == 0 && t_on >= 0) t_off = eng.time() - 0.5 * dt;
  }
  // bodies may be re-sorted: identify by position
  auto p0 = eng.position(0), p1 = eng.position(1);
  auto v0v = eng.velocity(0), v1v = eng.velocity(1);
  const double vrel = (p0[0] < p1[0]) ? v1v[0] - v0v[0] : v0v[0] - v1v[0];
  out.e_measured = vrel / v0;
  out.duration = t_off - t_on;
  return out;
}

}  // namespace

TEST_CASE("Rayleigh time follows the closed form", "[dem][contact]") {
  Material m;
  const double g = m.youngs / (2 * (1 + m.poisson));
  const double expected = 3.141592653589793 * 1e-3 * std::sqrt(2650.0 / g) / (0.1631 * 0.2 + 0.8766);
  CHECK(rayleigh_time(1e-3, m) == Approx(expected).epsilon(1e-12));
  // 29 GPa, ν = 0.2, R = 1.18 mm: about 1.9e-6 s
  CHECK(rayleigh_time(1.18e-3, m) == Approx(1.91e-6).epsilon(0.01));
}

TEST_CASE("damping constant reproduces the requested restitution in the reduced problem", "[dem][contact]") {
  for (double e : {0.2, 0.5, 0.9}) {
    const double c = damping_constant_from_restitution(e);
    CHECK(c > 0);
    CHECK(restitution_from_damping_constant(c) == Approx(e).epsilon(1e-6));
  }
  CHECK(restitution_from_damping_constant(0.0) == Approx(1.0).epsilon(1e-4));
  CHECK_THROWS(damping_constant_from_restitution(0.0));
  CHECK_THROWS(damping_constant_from_restitution(1.5));
}

TEST_CASE("two-sphere impact: restitution within 2 % of the input", "[dem][contact]") {
  Material m;
  m.youngs = 29e9 / 100;
  for (double e : {0.2, 0.6}) {
    m.restitution = e;
    const double r = 2e-3;
    const double dt = 0.02 * rayleigh_time(r, m);  // resolve the contact well
    for (double v : {0.1, 1.0}) {
      const auto imp = two_sphere_impact(m, r, v, dt);
      INFO("e = " << e << ", v0 = " << v << ", measured " << imp.e_measured);
      CHECK(imp.e_measured == Approx(e).epsilon(0.02));
    }
  }
}

TEST_CASE("two-sphere elastic impact lasts the Hertz contact time within 2 %", "[dem][contact]") {
  Material m;
  m.restitution = 1.0;
  const double r = 2e-3, v = 0.5;
  const double dt = 0.02 * rayleigh_time(r, m);
  const auto imp = two_sphere_impact(m, r, v, dt);
  const double mass = m.density * 4.0 / 3.0 * 3.141592653589793 * r * r * r;
  const double tc = hertz_contact_duration(0.5 * mass, 0.5 * r, effective_youngs(m), v);
  CHECK(imp.duration == Approx(tc).epsilon(0.02));
  CHECK(imp.e_measured == Approx(1.0).epsilon(0.002));
  // the textbook constant: t_c = 2.9432 δ_max / v0
  const double dmax = std::pow(15.0 * 0.5 * mass * v * v / (16.0 * effective_youngs(m) * std::sqrt(0.5 * r)), 0.4);
  CHECK(tc == Approx(2.9432 * dmax / v).epsilon(1e-4));
}

TEST_CASE("energy drift below 1e-4 over 1e5 steps without damping", "[dem][contact]") {
  Material m;
  m.youngs = 29e9 / 100;
  m.restitution = 1.0;
  m.friction = 0.0;
  m.wall_friction = 0.0;
  const double r = 1.5e-3;
  EngineConfig cfg;
  cfg.material = m;
  // 0.1 t_R of the smallest sphere (0.8 r); at 0.2 t_R the drift is about 3e-4 (README)
  cfg.dt = 0.1 * rayleigh_time(0.8 * r, m);
  cfg.gravity = {0, 0, -9.81};
  cfg.lubrication.model = LubricationModel::none;
  Engine eng(cfg);
  eng.mould().radius = 6 * r;
  eng.mould().bottom = true;
  eng.mould().top = true;
  eng.mould().z_bottom = 0;
  eng.mould().z_top = 12 * r;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int n = 0;
  for (int iz = 0; iz < 3; ++iz)
    for (int iy = -1; iy <= 1; ++iy)
      for (int ix = -1; ix <= 1; ++ix) {
        const double rr = r * (0.8 + 0.1 * (n % 4));
        eng.add_sphere({ix * 3.2 * r, iy * 3.2 * r, 2 * r + iz * 3.5 * r}, rr);
        eng.set_velocity(std::size_t(n), {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)});
        ++n;
      }
  eng.run(10);
  const double e0 = eng.energy().total();
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    eng.run(1000);
    worst = std::max(worst, std::fabs(eng.energy().total() - e0) / e0);
  }
  const double drift = std::fabs(eng.energy().total() - e0) / e0;
  INFO("final drift " << drift << " worst " << worst << " contacts " << eng.contact_stats().contacts);
  CHECK(eng.steps_done() >= 100000);
  CHECK(eng.rebuilds() > 1);
  INFO("max relative drift " << worst);
  CHECK(worst < 1e-4);
}
