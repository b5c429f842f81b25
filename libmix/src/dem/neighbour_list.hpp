#pragma once
// Verlet neighbour list of the DEM engine (implementation header): sphere pairs within
// 2 r + lubrication range + skin, found on a cell grid, ordered by (a, b), with the
// per-pair contact constants and Mindlin histories; contiguous pair chunks per thread.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "contact_law.hpp"
#include "contact.hpp"
#include "vec.hpp"

namespace mix::dem::detail {

struct Pair {
  std::uint32_t a, b;  // sphere indices, a < b
};
// kLanes pairs of a list of pair indices, from position i of n on: per lane the pair
// index, its two spheres and their bodies (body_of: sphere → body); the lanes past the end
// repeat the last pair (their results are not stored).
struct PairLanes {
  std::size_t live;  // lanes holding a pair of their own
  std::size_t k[kLanes], a[kLanes], b[kLanes], body_a[kLanes], body_b[kLanes];
};
template <class BodyOf>
inline PairLanes pair_lanes(const std::uint32_t* list, std::size_t i, std::size_t n, const Pair* pairs, BodyOf body_of) {
  PairLanes p;
  p.live = std::min<std::size_t>(kLanes, n - i);
  for (int l = 0; l < kLanes; ++l) {
    p.k[l] = list[i + std::min<std::size_t>(std::size_t(l), p.live - 1)];
    p.a[l] = pairs[p.k[l]].a;
    p.b[l] = pairs[p.k[l]].b;
    p.body_a[l] = body_of(p.a[l]);
    p.body_b[l] = body_of(p.b[l]);
  }
  return p;
}

struct alignas(64) PairData {
  double ht[3];  // Mindlin tangential displacement history (valid while touching)
  // per-pair constants of Eqs 3.1–3.2, set at the list build
  double kn, kt, dn, dt;
};

// What a build reads of the spheres (current order) and their bodies.
struct SphereView {
  std::size_t n = 0;
  const double *x = nullptr, *y = nullptr, *z = nullptr, *r = nullptr;
  const std::uint32_t *body = nullptr, *id = nullptr;  // owning body, stable sphere id
  const double* body_mass = nullptr;
  std::size_t bodies = 0;
};

class NeighbourList {
 public:
  // Tangential histories of the touching pairs keyed by stable sphere ids: taken before
  // the spheres are reordered, handed to the next build.
  struct Carry {
    std::vector<std::uint32_t> start, key, src;
    std::vector<PairData> old;
  };
  Carry take_histories(const std::uint32_t* sphere_id, std::size_t spheres);
  // A build in parts, so that a team of threads shares the pair search and the filling of
  // the list: prepare and merge on one thread (prepare's threads = the team's size),
  // search and fill by every thread of the team or by the caller alone (orphaned
  // worksharing; each ends in a barrier), index on one thread. The list does not depend on
  // the team's size or schedule: the pairs end sorted by (a, b), a total order.
  // prepare throws NumericalError when the spheres spread over an implausibly large
  // region, merge when the search ran out of memory.
  void prepare(const SphereView& s, double range, double skin, const Material& m, double damping, Carry carry,
               int threads);
  void search();
  void merge();
  void fill();
  void index();
  // every part on the calling thread
  void build(const SphereView& s, double range, double skin, const Material& m, double damping, Carry carry) {
    prepare(s, range, skin, m, damping, std::move(carry), 1);
    search();
    merge();
    fill();
    index();
  }
  // contiguous chunks of equal pair count, one per thread (deterministic)
  void partition(int threads);

  std::size_t size() const { return pairs.size(); }
  std::size_t chunks() const { return chunk.empty() ? 0 : chunk.size() - 1; }

  std::vector<Pair> pairs;
  std::vector<PairData> data;
  std::vector<std::uint8_t> touch;                 // pair in contact at its last evaluation
  std::vector<std::size_t> chunk;                  // pair range per thread
  std::vector<std::vector<std::uint32_t>> touching;  // per thread: this step's touching pairs
  std::vector<double> ref_x, ref_y, ref_z;         // sphere positions at the build
  // Pairs of each body in ascending pair order (entry = 2 k + side, side 1 = the pair's b):
  // per-body sums over them are in a fixed order, whatever the thread count.
  std::vector<std::uint32_t> body_start, body_entry;
  // per pair: this step's contact force on b and the torques on a and b (9 doubles),
  // and the overlap ratio δ/(r_a + r_b); valid where touch is set
  std::vector<double> force;
  std::vector<double> overlap;

 private:
  // the cell grid of a build, its inputs, and what each thread of the search found
  struct Grid {
    SphereView view;
    double pad = 0, cell = 0, lo[3] = {0, 0, 0}, e_star = 0, g_star = 0, damping = 0;
    long n[3] = {0, 0, 0};
    std::vector<std::uint32_t> start, item;  // spheres by cell, by (radius, index) within one
    std::vector<SphHot> pos;                 // their positions and radii, in that order
    Carry carry;
    std::vector<std::uint32_t> at, partner;  // merge: the pairs by a (at[a] ..), their b
  } grid_;
  struct alignas(64) Found {  // a cache line of its own: the threads push back at once
    std::vector<Pair> pairs;
    bool out_of_memory = false;
  };
  std::vector<Found> found_;
};

}  // namespace mix::dem::detail
