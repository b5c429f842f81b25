#pragma once
// The DEM engine (implementation header; the public interface is mix/dem/gyratory.hpp):
// rigid bodies made of spheres (one sphere, or the two of a composite particle), composed
// from parts that own their state — the neighbour list (neighbour_list.hpp), the contact
// law (contact_law.hpp: Hertz normal + Mindlin tangential + FAM bridge), the mould walls
// (walls.hpp), the FAM solver (fam_solver.hpp: conjugate gradients over the implicit drag
// operator) and the velocity-Verlet integrator of Eqs 3.5–3.6 (integrator.cpp). OpenMP
// over pairs, bodies and spheres.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "contact_law.hpp"
#include "fam_solver.hpp"
#include "contact.hpp"
#include "lubrication.hpp"
#include "particles.hpp"
#include "neighbour_list.hpp"
#include "walls.hpp"

namespace mix::dem {

struct EngineConfig {
  Material material;
  LubricationLaw lubrication;          // model none = no FAM forces
  double lubrication_pressure = 1e3;   // σ in I and Iv (Pa), set by the driver
  std::array<double, 3> gravity{0, 0, -9.81};
  double dt = 1e-6;                    // s
  double skin = 0;                     // Verlet skin (m); 0 = 0.3 × smallest radius
  int threads = 1;
  double lubrication_tolerance = 1e-2;   // CG relative residual of the implicit solve
  int lubrication_max_iterations = 40;
  // warm start of the FAM solve: the previous step's solution extrapolated linearly from
  // the last two (GyratorySettings::fam_warm_start), instead of the previous one
  bool lubrication_extrapolated_start = false;
};

struct EnergyBreakdown {
  double kinetic = 0, rotational = 0, elastic = 0, gravitational = 0;
  double total() const { return kinetic + rotational + elastic + gravitational; }
};

struct ContactStats {
  std::size_t contacts = 0;         // particle–particle sphere contacts
  double mean_overlap_ratio = 0;    // mean δ/(R_i + R_j) over them
  double max_overlap_ratio = 0;
  std::size_t lubricated = 0;       // pairs inside the lubrication range
};

class Engine {
 public:
  explicit Engine(const EngineConfig& config);

  // Bodies. Positions in m, velocities in m/s; returns the body index (before any sort).
  std::size_t add_sphere(const std::array<double, 3>& x, double radius);
  // Composite: orientation as a unit quaternion (w, x, y, z) of the body axis from +z.
  std::size_t add_composite(const std::array<double, 3>& x, const std::array<double, 4>& q,
                            const CompositeGeometry& g);

  void set_velocity(std::size_t body, const std::array<double, 3>& v);
  void set_angular_velocity(std::size_t body, const std::array<double, 3>& w);

  // Advances `steps` velocity-Verlet steps.
  void run(std::size_t steps);

  // The mould's kinematic state, driven by the compactor between steps.
  Mould& mould() { return walls_.mould; }
  const Mould& mould() const { return walls_.mould; }
  // Settings, by value (the pair constants follow a material change at the next list build).
  const EngineConfig& config() const { return cfg_; }
  void set_gravity(const std::array<double, 3>& g) { cfg_.gravity = g; }
  void set_material(const Material& m) { cfg_.material = m; }
  void set_time_step(double dt);
  void set_lubrication(const LubricationLaw& law) { cfg_.lubrication = law; }
  void set_lubrication_pressure(double sigma) { cfg_.lubrication_pressure = sigma; }
  void set_air_dilation(double x_air) { cfg_.lubrication.air_dilation = x_air; }
  void set_lubrication_scale(double scale) { cfg_.lubrication.scale = scale; }
  void set_threads(int threads);
  void set_lubrication_max_iterations(int n) { cfg_.lubrication_max_iterations = n < 1 ? 1 : n; }
  void set_lubrication_extrapolated_start(bool on) { cfg_.lubrication_extrapolated_start = on; }

  std::size_t bodies() const { return mass_.size(); }
  std::size_t spheres() const { return rad_.size(); }
  // Body state by current index (the order changes at spatial sorts; `body_id` is stable).
  std::array<double, 3> position(std::size_t b) const { return {px_[b], py_[b], pz_[b]}; }
  std::array<double, 3> velocity(std::size_t b) const { return {vx_[b], vy_[b], vz_[b]}; }
  std::array<double, 3> angular_velocity(std::size_t b) const { return {wx_[b], wy_[b], wz_[b]}; }
  std::array<double, 4> orientation(std::size_t b) const { return {q0_[b], q1_[b], q2_[b], q3_[b]}; }
  double mass(std::size_t b) const { return mass_[b]; }
  std::size_t body_id(std::size_t b) const { return id_[b]; }
  // Spheres in world coordinates (for snapshots and volume measures).
  std::array<double, 3> sphere_position(std::size_t s) const { return {sx_[s], sy_[s], sz_[s]}; }
  double sphere_radius(std::size_t s) const { return rad_[s]; }
  std::size_t sphere_body(std::size_t s) const { return sbody_[s]; }
  // Contact radii = true radii + offset (m), masses unchanged: settling with the FAM
  // coating gaps of Section 4.6.2 uses offset = coating thickness, compaction 0.
  void set_contact_offset(double offset);
  double contact_offset() const { return offset_; }

  const WallLoads& loads() const { return loads_; }
  ContactStats contact_stats() const;
  // Per body: particle–particle sphere contacts, and the smallest surface gap to another
  // body within the lubrication range (m; +inf when none), at the last step.
  std::vector<std::size_t> body_contacts() const;
  std::vector<double> body_min_gaps() const;
  EnergyBreakdown energy() const;
  double time() const { return time_; }
  std::size_t steps_done() const { return steps_; }
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t lubrication_iterations() const { return fam_stats_.iterations; }
  const FamSolveStats& lubrication_solves() const { return fam_stats_; }
  double min_radius() const;
  double max_radius() const;
  double damping_constant() const { return damping_c_; }
  // Throws NumericalError on NaN, particles outside the mould, or speeds above vmax.
  void check_health(double vmax) const;
  void clear_velocities();

 private:
  using Pair = detail::Pair;
  using PairData = detail::PairData;
  using SphHot = detail::SphHot;
  using SphAux = detail::SphAux;
  using BodyHot = detail::BodyHot;
  struct StepState;
  struct FamOperator;  // the implicit FAM drag operator of one step (fam_operator.cpp)
  // the neighbour-list build on the calling thread; inside a step, its team runs the
  // parts (prepare, the list's merge and rebuild_finish on one thread; the pair search
  // and the list's fill shared)
  void rebuild();
  void rebuild_prepare();
  void rebuild_finish();
  void sort_bodies();
  void update_sphere_positions(std::size_t s0, std::size_t s1);
  void refresh_hot(std::size_t s0, std::size_t s1);
  void update_omega(std::size_t b);
  void step(int thread, StepState& st);
  template <bool Single>
  void pair_forces(int thread);
  // Called by every thread of the step's parallel region (barriers inside; none after
  // its last loop, whose non-finite velocities lubrication_failed reports after the
  // step's next barrier).
  void solve_lubrication(int thread);
  void assemble_mean_field(const std::uint32_t* cand, std::size_t n, const FamState& fam, std::size_t p0,
                           std::uint32_t& n_act);
  void assemble_by_pair(const std::uint32_t* cand, std::size_t n, double sigma, std::size_t p0, std::uint32_t& n_act);
  bool lubrication_failed() const;

  EngineConfig cfg_;
  double damping_c_ = 0;
  double time_ = 0;
  std::size_t steps_ = 0, rebuilds_ = 0, lubricated_count_ = 0, lubricated_last_ = 0;
  FamSolveStats fam_stats_;
  bool need_rebuild_ = true;

  // bodies (structure of arrays)
  std::vector<double> px_, py_, pz_, vx_, vy_, vz_, fx_, fy_, fz_;
  std::vector<double> lx_, ly_, lz_, wx_, wy_, wz_, tx_, ty_, tz_;  // angular momentum, ω, torque
  std::vector<double> q0_, q1_, q2_, q3_;
  std::vector<double> ax_, ay_, az_;  // body axis in world axes, rotate(q, e_z), kept with q
  std::vector<double> mass_, inv_mass_, i_axial_, i_trans_;
  std::vector<double> inv_iso_;  // 1/I of isotropic bodies (I_axial = I_trans), else 0
  std::vector<double> inv_it_, inv_da_;  // 1/I_trans and 1/I_axial − 1/I_trans (update_omega)
  std::vector<std::uint32_t> id_, first_sphere_, nsph_;
  // spheres
  std::vector<double> ox_, oy_, oz_, rad_, rad0_, sx_, sy_, sz_;
  std::vector<std::uint32_t> sbody_, sid_;
  double offset_ = 0.0;

  detail::NeighbourList list_;
  detail::MouldWalls walls_;
  detail::FamWorkspace fam_;

  // hot copies for the contact loops, refreshed every step (the SoA arrays stay the state)
  std::vector<SphHot> sph_;
  std::vector<SphAux> aux_;
  std::vector<BodyHot> bhot_;
  std::vector<double> tmax_;              // per-thread maximum displacement² since the build
  WallLoads loads_;
};

}  // namespace mix::dem
