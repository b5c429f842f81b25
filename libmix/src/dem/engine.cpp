#include "engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "mix/error.hpp"
#include "vec.hpp"

namespace mix::dem {

using namespace detail;


Engine::Engine(const EngineConfig& config) : cfg_(config) {
  if (!(cfg_.dt > 0)) throw InputError("DEM: time step must be positive");
  if (cfg_.threads < 1) cfg_.threads = 1;
  damping_c_ = damping_constant_from_restitution(cfg_.material.restitution);
}

std::size_t Engine::add_sphere(const std::array<double, 3>& x, double radius) {
  CompositeGeometry g;
  g.r1 = radius;
  g.r2 = 0;
  const double pi = 3.14159265358979323846;
  g.volume = 4.0 / 3.0 * pi * radius * radius * radius;
  g.inertia_axial = g.inertia_transverse = 0.4 * g.volume * radius * radius;
  return add_composite(x, {1, 0, 0, 0}, g);
}

std::size_t Engine::add_composite(const std::array<double, 3>& x, const std::array<double, 4>& q,
                                  const CompositeGeometry& g) {
  const std::size_t b = mass_.size();
  const double rho = cfg_.material.density;
  px_.push_back(x[0]); py_.push_back(x[1]); pz_.push_back(x[2]);
  for (auto* v : {&vx_, &vy_, &vz_, &lx_, &ly_, &lz_, &wx_, &wy_, &wz_, &tx_, &ty_, &tz_}) v->push_back(0.0);
  // initial force = weight, so that the first half kick is consistent
  fx_.push_back(rho * g.volume * cfg_.gravity[0]);
  fy_.push_back(rho * g.volume * cfg_.gravity[1]);
  fz_.push_back(rho * g.volume * cfg_.gravity[2]);
  const double qn = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  q0_.push_back(q[0] / qn); q1_.push_back(q[1] / qn); q2_.push_back(q[2] / qn); q3_.push_back(q[3] / qn);
  {
    const V3 a = rotate(q0_.back(), q1_.back(), q2_.back(), q3_.back(), {0, 0, 1});
    ax_.push_back(a.x); ay_.push_back(a.y); az_.push_back(a.z);
  }
  mass_.push_back(rho * g.volume);
  inv_mass_.push_back(1.0 / (rho * g.volume));
  i_axial_.push_back(rho * g.inertia_axial);
  i_trans_.push_back(rho * g.inertia_transverse);
  inv_iso_.push_back(g.inertia_axial == g.inertia_transverse ? 1.0 / (rho * g.inertia_transverse) : 0.0);
  inv_it_.push_back(1.0 / i_trans_.back());
  inv_da_.push_back(1.0 / i_axial_.back() - 1.0 / i_trans_.back());
  id_.push_back(std::uint32_t(b));
  first_sphere_.push_back(std::uint32_t(rad_.size()));
  auto add = [&](double oz, double r) {
    ox_.push_back(0); oy_.push_back(0); oz_.push_back(oz);
    rad0_.push_back(r); rad_.push_back(r + offset_);
    for (auto* v : {&sx_, &sy_, &sz_}) v->push_back(0.0);
    sbody_.push_back(std::uint32_t(b));
    sid_.push_back(std::uint32_t(sid_.size()));
    walls_.add_sphere();
  };
  if (g.r2 > 0) {
    add(g.z_main, g.r1);
    add(g.z_peri, g.r2);
    nsph_.push_back(2);
  } else {
    add(0.0, g.r1);
    nsph_.push_back(1);
  }
  need_rebuild_ = true;
  return b;
}

void Engine::set_velocity(std::size_t b, const std::array<double, 3>& v) {
  vx_[b] = v[0]; vy_[b] = v[1]; vz_[b] = v[2];
}

void Engine::set_angular_velocity(std::size_t b, const std::array<double, 3>& w) {
  // L = I ω for the axisymmetric inertia in world axes
  const V3 a = rotate(q0_[b], q1_[b], q2_[b], q3_[b], {0, 0, 1});
  const V3 om{w[0], w[1], w[2]};
  const double wa = dot(om, a);
  const V3 l = i_trans_[b] * om + (i_axial_[b] - i_trans_[b]) * wa * a;
  lx_[b] = l.x; ly_[b] = l.y; lz_[b] = l.z;
  update_omega(b);
}

void Engine::clear_velocities() {
  for (std::size_t b = 0; b < bodies(); ++b) {
    vx_[b] = vy_[b] = vz_[b] = 0;
    lx_[b] = ly_[b] = lz_[b] = 0;
    wx_[b] = wy_[b] = wz_[b] = 0;
  }
}

void Engine::set_contact_offset(double offset) {
  offset_ = offset;
  for (std::size_t s = 0; s < rad_.size(); ++s) rad_[s] = rad0_[s] + offset;
  need_rebuild_ = true;
}

double Engine::min_radius() const { return rad0_.empty() ? 0 : *std::min_element(rad0_.begin(), rad0_.end()); }
double Engine::max_radius() const { return rad0_.empty() ? 0 : *std::max_element(rad0_.begin(), rad0_.end()); }

void Engine::update_omega(std::size_t b) {
  const double it = i_trans_[b], ia = i_axial_[b];
  if (ia == it) {
    wx_[b] = lx_[b] / it; wy_[b] = ly_[b] / it; wz_[b] = lz_[b] / it;
    return;
  }
  // ω = I⁻¹L with I⁻¹ = (1/I_t)(1 − a aᵀ) + (1/I_a) a aᵀ, a the body axis in world axes
  const V3 a{ax_[b], ay_[b], az_[b]};
  const V3 l{lx_[b], ly_[b], lz_[b]};
  const V3 w = inv_it_[b] * l + (inv_da_[b] * dot(a, l)) * a;  // (1/I_t) L + (1/I_a − 1/I_t)(a·L) a
  wx_[b] = w.x; wy_[b] = w.y; wz_[b] = w.z;
}

void Engine::update_sphere_positions(std::size_t s0, std::size_t s1) {
  for (std::size_t s = s0; s < s1; ++s) {
    const std::size_t b = sbody_[s];
    if (oz_[s] == 0.0 && ox_[s] == 0.0 && oy_[s] == 0.0) {
      sx_[s] = px_[b]; sy_[s] = py_[b]; sz_[s] = pz_[b];
    } else {
      const V3 o = rotate(q0_[b], q1_[b], q2_[b], q3_[b], {ox_[s], oy_[s], oz_[s]});
      sx_[s] = px_[b] + o.x; sy_[s] = py_[b] + o.y; sz_[s] = pz_[b] + o.z;
    }
  }
}


void Engine::sort_bodies() {
  // Spatial sort: bodies ordered by the cell of their centre (z-major), so that pairs
  // and accumulators touch nearby memory. Spheres follow their bodies.
  const std::size_t nb = bodies();
  if (nb < 2) return;
  double lo[3] = {px_[0], py_[0], pz_[0]}, hi[3] = {px_[0], py_[0], pz_[0]};
  for (std::size_t b = 0; b < nb; ++b) {
    lo[0] = std::min(lo[0], px_[b]); hi[0] = std::max(hi[0], px_[b]);
    lo[1] = std::min(lo[1], py_[b]); hi[1] = std::max(hi[1], py_[b]);
    lo[2] = std::min(lo[2], pz_[b]); hi[2] = std::max(hi[2], pz_[b]);
  }
  const double cell = 2.0 * max_radius() + 1e-12;
  const long nx = long((hi[0] - lo[0]) / cell) + 1, ny = long((hi[1] - lo[1]) / cell) + 1;
  std::vector<std::pair<long, std::uint32_t>> key(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const long ix = long((px_[b] - lo[0]) / cell), iy = long((py_[b] - lo[1]) / cell), iz = long((pz_[b] - lo[2]) / cell);
    key[b] = {(iz * ny + iy) * nx + ix, std::uint32_t(b)};
  }
  std::sort(key.begin(), key.end());
  bool identity = true;
  for (std::size_t b = 0; b < nb; ++b) identity = identity && key[b].second == b;
  if (identity) return;
  fam_.x_prev_valid = false;  // per body in the old order
  auto permute = [&](auto& v) {
    auto old = v;
    for (std::size_t b = 0; b < nb; ++b) v[b] = old[key[b].second];
  };
  for (auto* v : {&px_, &py_, &pz_, &vx_, &vy_, &vz_, &fx_, &fy_, &fz_, &lx_, &ly_, &lz_, &wx_, &wy_, &wz_,
                  &tx_, &ty_, &tz_, &q0_, &q1_, &q2_, &q3_, &mass_, &inv_mass_, &i_axial_, &i_trans_, &inv_iso_, &inv_it_, &inv_da_,
                  &ax_, &ay_, &az_})
    permute(*v);
  permute(id_);
  permute(nsph_);
  // spheres in the new body order
  const std::size_t ns = spheres();
  std::vector<std::uint32_t> order;
  order.reserve(ns);
  std::vector<std::uint32_t> first(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const std::uint32_t ob = key[b].second;
    first[b] = std::uint32_t(order.size());
    for (std::uint32_t k = 0; k < nsph_[b]; ++k) order.push_back(first_sphere_[ob] + k);
  }
  auto permute_s = [&](auto& v) {
    auto old = v;
    for (std::size_t s = 0; s < ns; ++s) v[s] = old[order[s]];
  };
  for (auto* v : {&ox_, &oy_, &oz_, &rad_, &rad0_, &sx_, &sy_, &sz_}) permute_s(*v);
  permute_s(sid_);
  walls_.permute(order);
  first_sphere_ = first;
  for (std::size_t b = 0; b < nb; ++b)
    for (std::uint32_t k = 0; k < nsph_[b]; ++k) sbody_[first[b] + k] = std::uint32_t(b);
}


void Engine::rebuild() {
  rebuild_prepare();
  list_.search();
  list_.merge();
  list_.fill();
  rebuild_finish();
}

void Engine::rebuild_prepare() {
  const std::size_t ns = spheres();
  // carry the tangential histories of touching pairs over by stable sphere ids
  NeighbourList::Carry carry = list_.take_histories(sid_.data(), ns);
  // spatial sort at every 8th build: the order decays slowly, and sorting costs a copy
  // of every array
  if (rebuilds_ % 8 == 0) sort_bodies();
  update_sphere_positions(0, ns);
  for (std::size_t s = 0; s < ns; ++s)
    if (!std::isfinite(sx_[s]) || !std::isfinite(sy_[s]) || !std::isfinite(sz_[s]))
      throw NumericalError("DEM: particle position is not finite (the run diverged; reduce the time step)");

  if (cfg_.skin <= 0) cfg_.skin = 0.3 * min_radius();
  const auto& law = cfg_.lubrication;
  const double range = law.model == LubricationModel::none ? 0.0 : 2.0 * law.h_max;
  SphereView view;
  view.n = ns;
  view.x = sx_.data();
  view.y = sy_.data();
  view.z = sz_.data();
  view.r = rad_.data();
  view.body = sbody_.data();
  view.id = sid_.data();
  view.body_mass = mass_.data();
  view.bodies = bodies();
  list_.prepare(view, range, cfg_.skin, cfg_.material, damping_c_, std::move(carry), cfg_.threads);
}

void Engine::rebuild_finish() {
  const std::size_t ns = spheres();
  list_.index();
  refresh_hot(0, ns);
  walls_.refresh_constants(rad_.data(), sbody_.data(), mass_.data(), ns, cfg_.material, damping_c_);
  list_.partition(cfg_.threads);
  fam_.resize_pairs(list_.size());
  walls_.resize_threads(cfg_.threads);
  ++rebuilds_;
  need_rebuild_ = false;
}

void Engine::refresh_hot(std::size_t s0, std::size_t s1) {
  sph_.resize(spheres());
  aux_.resize(spheres());
  bhot_.resize(bodies());
  for (std::size_t s = s0; s < s1; ++s) {
    const std::uint32_t b = sbody_[s];
    sph_[s] = {sx_[s], sy_[s], sz_[s], rad_[s]};
    aux_[s] = {sx_[s] - px_[b], sy_[s] - py_[b], sz_[s] - pz_[b], b};
  }
  for (std::size_t b = 0; b < bodies(); ++b) bhot_[b] = {{vx_[b], vy_[b], vz_[b]}, {wx_[b], wy_[b], wz_[b]}};
}


void Engine::set_time_step(double dt) {
  if (!(dt > 0)) throw InputError("DEM: time step must be positive");
  cfg_.dt = dt;
}

void Engine::set_threads(int threads) {
  cfg_.threads = threads < 1 ? 1 : threads;
}

std::vector<std::size_t> Engine::body_contacts() const {
  std::vector<std::size_t> c(bodies(), 0);
  for (std::size_t k = 0; k < list_.size(); ++k) {
    const auto& p = list_.pairs[k];
    const double dx = sx_[p.b] - sx_[p.a], dy = sy_[p.b] - sy_[p.a], dz = sz_[p.b] - sz_[p.a];
    const double rs = rad_[p.a] + rad_[p.b];
    if (dx * dx + dy * dy + dz * dz < rs * rs) {
      ++c[sbody_[p.a]];
      ++c[sbody_[p.b]];
    }
  }
  return c;
}

std::vector<double> Engine::body_min_gaps() const {
  std::vector<double> g(bodies(), std::numeric_limits<double>::infinity());
  const double range = cfg_.lubrication.model == LubricationModel::none ? 0.0 : 2.0 * cfg_.lubrication.h_max;
  for (std::size_t k = 0; k < list_.size(); ++k) {
    const auto& p = list_.pairs[k];
    const double dx = sx_[p.b] - sx_[p.a], dy = sy_[p.b] - sy_[p.a], dz = sz_[p.b] - sz_[p.a];
    const double gap = std::sqrt(dx * dx + dy * dy + dz * dz) - rad_[p.a] - rad_[p.b];
    if (gap > range) continue;
    g[sbody_[p.a]] = std::min(g[sbody_[p.a]], gap);
    g[sbody_[p.b]] = std::min(g[sbody_[p.b]], gap);
  }
  return g;
}

EnergyBreakdown Engine::energy() const {
  EnergyBreakdown e;
  const Material& mat = cfg_.material;
  const double e_star = effective_youngs(mat);
  for (std::size_t b = 0; b < bodies(); ++b) {
    e.kinetic += 0.5 * mass_[b] * (vx_[b] * vx_[b] + vy_[b] * vy_[b] + vz_[b] * vz_[b]);
    e.rotational += 0.5 * (wx_[b] * lx_[b] + wy_[b] * ly_[b] + wz_[b] * lz_[b]);
    e.gravitational -= mass_[b] * (cfg_.gravity[0] * px_[b] + cfg_.gravity[1] * py_[b] + cfg_.gravity[2] * pz_[b]);
  }
  // Hertz potential 2/5 k_n δ^2.5 for pairs and walls
  for (const auto& p : list_.pairs) {
    const double dx = sx_[p.b] - sx_[p.a], dy = sy_[p.b] - sy_[p.a], dz = sz_[p.b] - sz_[p.a];
    const double rs = rad_[p.a] + rad_[p.b];
    const double delta = rs - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (delta > 0) e.elastic += 0.4 * (4.0 / 3.0 * e_star * std::sqrt(rad_[p.a] * rad_[p.b] / rs)) * std::pow(delta, 2.5);
  }
  walls_.add_elastic_energy(sx_.data(), sy_.data(), sz_.data(), rad_.data(), spheres(), e_star, e.elastic);
  return e;
}

void Engine::check_health(double vmax) const {
  for (std::size_t s = 0; s < spheres(); ++s) {
    const V3 x{sx_[s], sy_[s], sz_[s]};
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
      throw NumericalError(fmt::format("DEM: particle {} has a non-finite position after {} steps (diverged)",
                                       id_[sbody_[s]], steps_));
    const bool out = walls_.outside(x, rad_[s]);
    if (out)
      throw NumericalError(fmt::format("DEM: particle {} escaped the mould after {} steps (unstable run)",
                                       id_[sbody_[s]], steps_));
  }
  for (std::size_t b = 0; b < bodies(); ++b) {
    const double v2 = vx_[b] * vx_[b] + vy_[b] * vy_[b] + vz_[b] * vz_[b];
    if (!(v2 <= vmax * vmax))
      throw NumericalError(fmt::format("DEM: particle {} moves at {:.3g} m/s after {} steps (energy blow-up)",
                                       id_[b], std::sqrt(v2), steps_));
  }
}


}  // namespace mix::dem
