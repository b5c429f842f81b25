#pragma once
// The mould walls of the DEM engine (implementation header): an analytic cylinder with a
// moving axis and two horizontal plates, each sphere with its own Mindlin history per
// wall, evaluated with the wall species of contact_law.hpp (R* = r, m* = body mass).
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_law.hpp"
#include "contact.hpp"
#include "vec.hpp"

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

// Loads the particles exert on the walls during the last step (N); plates: along −z
// for the bottom (pushing it down is positive) and +z for the top.
struct WallLoads {
  double bottom = 0, top = 0, cylinder_radial = 0;
};

namespace detail {

class MouldWalls {
 public:
  void add_sphere();
  // spheres reordered: new sphere s was old order[s]
  void permute(const std::vector<std::uint32_t>& order);
  // per-sphere constants, remade when the material or the damping changes
  void refresh_constants(const double* radius, const std::uint32_t* body, const double* body_mass, std::size_t spheres,
                         const Material& m, double damping);
  bool constants_stale(const Material& m, double damping) const;
  void resize_threads(int threads) { hits_.resize(std::size_t(threads)); }
  // Forces of the walls on the spheres of this thread's share (orphaned `omp for`), kept
  // per sphere (force and torque about the body centre) with each wall's normal load, so
  // that the sums over them do not depend on the thread count. Single: body = sphere.
  template <bool Single>
  void forces(int thread, const SphHot* sph, const SphAux* aux, const BodyHot* bh, std::size_t spheres, double dt,
              double mu, const Mould& mo);
  const double* sphere_force(std::size_t s) const { return &force_[6 * s]; }
  // the loads of the last evaluation, summed over the spheres in their order
  WallLoads loads(std::size_t spheres) const;
  // adds the Hertz potential 2/5 k_n δ^2.5 of the wall contacts (E* of the material) to e
  void add_elastic_energy(const double* x, const double* y, const double* z, const double* radius, std::size_t spheres,
                          double e_star, double& e) const;
  // whether a sphere centre lies outside the mould by more than its radius
  bool outside(V3 x, double r) const;

  Mould mould;

 private:
  struct WallHit {  // one sphere–wall contact of this step (wall k: bottom, top, cylinder)
    std::uint32_t s, k;
    bool had;        // touching at the last evaluation: its history carries on
    double n[3], delta, arm[3], vw[3];
  };
  std::vector<std::array<double, 9>> hist_;   // per sphere: bottom, top, cylinder
  std::vector<std::uint8_t> touched_;          // per sphere: bit k = wall k touched at the last evaluation
  std::vector<ContactConstants> constants_;    // per sphere
  double key_[3] = {-1, -1, -1};               // E*, G*, c the constants were made with
  std::vector<std::vector<WallHit>> hits_;     // per thread: this step's wall contacts
  std::vector<double> force_;                  // per sphere: force xyz, torque xyz of this step
  std::vector<double> load_;                   // per sphere: normal load of bottom, top, cylinder
};

}  // namespace detail
}  // namespace mix::dem
