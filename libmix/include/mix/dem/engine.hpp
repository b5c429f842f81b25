#pragma once
// The DEM engine: rigid bodies made of spheres (one sphere, or the two of a composite
// particle), Hertz–Mindlin contacts (Eqs 3.1–3.2), FAM/Newtonian lubrication integrated
// implicitly per pair, analytic mould walls (cylinder with a moving axis, two horizontal
// plates), velocity-Verlet integration of Eqs 3.5–3.6, cell + Verlet lists with a skin
// and spatial sorting at rebuilds, OpenMP over pairs with a deterministic reduction.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mix/dem/contact.hpp"
#include "mix/dem/lubrication.hpp"
#include "mix/dem/particles.hpp"

namespace mix::dem {

// Mould: a cylinder of `radius` about the line through `pivot` along `axis`, moving as
// a rigid body with angular velocity `omega` about the pivot (walls: v = ω × (x − pivot));
// bottom and top plates are horizontal planes z = z_bottom, z_top moving vertically.
struct Mould {
  bool cylinder = true;
  double radius = 0.05;
  std::array<double, 3> pivot{0, 0, 0};
  std::array<double, 3> axis{0, 0, 1};
  std::array<double, 3> omega{0, 0, 0};
  bool bottom = true, top = false;
  double z_bottom = 0, z_top = 1;
  double v_bottom = 0, v_top = 0;
};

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
};

// Loads the particles exert on the walls during the last step (N); plates: along −z
// for the bottom (pushing it down is positive) and +z for the top.
struct WallLoads {
  double bottom = 0, top = 0, cylinder_radial = 0;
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

  Mould& mould() { return mould_; }
  const Mould& mould() const { return mould_; }
  EngineConfig& config() { return cfg_; }
  const EngineConfig& config() const { return cfg_; }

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
  ContactStats contact_stats() const { return stats_; }
  EnergyBreakdown energy() const;
  double time() const { return time_; }
  std::size_t steps_done() const { return steps_; }
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t lubrication_iterations() const { return cg_iterations_; }
  double min_radius() const;
  double max_radius() const;
  double damping_constant() const { return damping_c_; }
  // Throws NumericalError on NaN, particles outside the mould, or speeds above vmax.
  void check_health(double vmax) const;
  void clear_velocities();

 private:
  struct Pair {
    std::uint32_t a, b;  // sphere indices, a < b
  };
  struct alignas(64) PairData {
    double ht[3];  // Mindlin tangential displacement history (valid while touch_ is set)
    // per-pair constants of Eqs 3.1–3.2, set at the list build: k_n = 4/3 E* √R*,
    // k_t = 8 G* √R*, and the damping prefactors c √(m* k)
    double kn, kt, dn, dt;
  };
  // hot copies for the contact loops, refreshed every step (the SoA arrays stay the state)
  struct alignas(32) SphHot {
    double x, y, z, r;
  };
  struct alignas(32) SphAux {  // composites: centre minus body centre (world axes), body
    double ox, oy, oz;
    std::uint32_t body;
  };
  struct alignas(64) BodyHot {
    double v[3], w[3];
  };
  struct WallConst {  // per sphere, Eqs 3.1–3.2 against a flat wall (R* = r, m* = body mass)
    double kn, kt, dn, dt;
  };
  struct WallHit {  // one sphere–wall contact of this step (wall k: bottom, top, cylinder)
    std::uint32_t s, k;
    bool had;        // touching at the last evaluation: its history carries on
    double n[3], delta, arm[3], vw[3];
  };
  struct StepState;
  void rebuild();
  void sort_bodies();
  void update_sphere_positions(std::size_t s0, std::size_t s1);
  void refresh_hot(std::size_t s0, std::size_t s1);
  void refresh_wall_constants();
  void partition_pairs();
  void update_omega(std::size_t b);
  void step(int thread, StepState& st);
  template <bool Single>
  void pair_forces(int thread, double* buf, double* load);
  template <bool Single>
  void wall_forces(int thread, double* buf, double* load, const StepState& st);
  // Called by every thread of the step's parallel region (barriers inside); returns
  // false when the solve produced non-finite velocities.
  bool solve_lubrication(int thread);

  EngineConfig cfg_;
  Mould mould_;
  double damping_c_ = 0;
  double time_ = 0;
  std::size_t steps_ = 0, rebuilds_ = 0, cg_iterations_ = 0, lubricated_count_ = 0;
  bool need_rebuild_ = true;

  // bodies (structure of arrays)
  std::vector<double> px_, py_, pz_, vx_, vy_, vz_, fx_, fy_, fz_;
  std::vector<double> lx_, ly_, lz_, wx_, wy_, wz_, tx_, ty_, tz_;  // angular momentum, ω, torque
  std::vector<double> q0_, q1_, q2_, q3_;
  std::vector<double> mass_, inv_mass_, i_axial_, i_trans_;
  std::vector<double> inv_iso_;  // 1/I of isotropic bodies (I_axial = I_trans), else 0
  std::vector<std::uint32_t> id_, first_sphere_, nsph_, nlist_;
  // spheres
  std::vector<double> ox_, oy_, oz_, rad_, rad0_, sx_, sy_, sz_, refx_, refy_, refz_;
  std::vector<std::uint32_t> sbody_, sid_;
  std::vector<std::array<double, 9>> wall_hist_;  // bottom, top, cylinder
  double offset_ = 0.0;

  struct LubPair {  // one lubricated pair of the implicit solve
    std::uint32_t A, B;  // bodies
    double n[3], ca[3], cb[3];
    double cn, ct, cr;
  };
  std::vector<std::vector<LubPair>> lub_;  // per thread, from that thread's pair chunk
  std::vector<double> cg_x_, cg_r_, cg_z_, cg_p_, cg_b_, cg_axis_;
  std::vector<double> cg_blk_;  // per-thread 6×6 diagonal blocks of the pair operator
  std::vector<double> cg_pinv_; // per body: inverse of its 6×6 block (block-Jacobi preconditioner)
  std::vector<double> cg_buf_;  // per-thread body accumulators of the operator (6 per body)
  std::vector<double> cg_red_;  // per-thread partial sums (deterministic reductions)
  std::size_t pinv_step_ = 0, pinv_rebuild_ = 0;  // when the preconditioner was last factored
  bool pinv_valid_ = false;
  double coarse_com_[3] = {0, 0, 0}, coarse_mtot_ = 0, coarse_iinv_[9] = {};  // coarse space, refactored with pinv

  std::vector<Pair> pairs_;
  std::vector<PairData> pdata_;
  std::vector<std::uint8_t> touch_;       // pair in contact at its last evaluation
  std::vector<std::vector<std::uint32_t>> cidx_;  // per thread: this step's touching pairs
  std::vector<std::vector<WallHit>> whits_;       // per thread: this step's wall contacts
  std::vector<SphHot> sph_;
  std::vector<SphAux> aux_;
  std::vector<BodyHot> bhot_;
  std::vector<WallConst> wconst_;
  std::vector<std::uint8_t> wtouch_;      // per sphere: bit k = wall k touched at the last evaluation
  double wconst_key_[3] = {-1, -1, -1};   // E*, G*, c the wall constants were made with
  std::vector<double> tmax_;              // per-thread maximum displacement² since the build
  std::vector<std::size_t> chunk_;        // pair range per thread
  std::vector<double> buf_;               // per-thread body accumulators (6 per body)
  std::vector<double> tload_;             // per-thread wall loads and stats
  WallLoads loads_;
  ContactStats stats_;
};

}  // namespace mix::dem
