// The DEM engine's Verlet neighbour list (libmix/src/dem/neighbour_list.hpp): complete
// against a brute-force search, sorted by (a, b), independent of the threads that share
// the search, and carrying the Mindlin histories by stable sphere id.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "dem/engine.hpp"          // private header (libmix/src)
#include "dem/neighbour_list.hpp"  // private header (libmix/src)
#include "mix/error.hpp"

using namespace mix::dem;
using namespace mix::dem::detail;

namespace {

// A polydisperse cloud: bodies of one or two spheres (m), radii 0.5–3 mm, in a 60 mm box.
struct Cloud {
  std::vector<double> x, y, z, r, body_mass;
  std::vector<std::uint32_t> body, id;
  std::size_t bodies = 0;
  SphereView view() const {
    SphereView v;
    v.n = x.size();
    v.x = x.data();
    v.y = y.data();
    v.z = z.data();
    v.r = r.data();
    v.body = body.data();
    v.id = id.data();
    v.body_mass = body_mass.data();
    v.bodies = bodies;
    return v;
  }
};

Cloud make_cloud(std::size_t nbodies, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pos(0.0, 0.06), rad(0.0005, 0.003), u(0, 1);
  Cloud c;
  for (std::size_t b = 0; b < nbodies; ++b) {
    const double x = pos(rng), y = pos(rng), z = pos(rng), r = rad(rng);
    const int spheres = u(rng) < 0.5 ? 2 : 1;
    for (int k = 0; k < spheres; ++k) {
      c.x.push_back(x + k * r);
      c.y.push_back(y);
      c.z.push_back(z);
      c.r.push_back(k == 0 ? r : 0.5 * r);
      c.body.push_back(std::uint32_t(b));
      c.id.push_back(std::uint32_t(c.id.size()));
    }
    c.body_mass.push_back(2650.0 * 4.18879 * r * r * r);
  }
  c.bodies = nbodies;
  return c;
}

constexpr double kRange = 0.0004, kSkin = 0.0002;  // m
constexpr double kDamping = 0.5;                   // c of the damping prefactor c √(m* k) (dimensionless)

void build_with_team(NeighbourList& list, const Cloud& c, NeighbourList::Carry carry, int threads) {
  list.prepare(c.view(), kRange, kSkin, Material{}, kDamping, std::move(carry), threads);
#pragma omp parallel num_threads(threads)
  list.search();
  list.merge();
#pragma omp parallel num_threads(threads)
  list.fill();
  list.index();
}

}  // namespace

TEST_CASE("the neighbour list holds exactly the pairs within reach, sorted by (a, b)", "[dem][neighbour]") {
  const Cloud c = make_cloud(3000, 7);
  NeighbourList list;
  list.build(c.view(), kRange, kSkin, Material{}, 0.0, NeighbourList::Carry{});
  std::vector<std::pair<std::uint32_t, std::uint32_t>> brute;
  for (std::uint32_t a = 0; a < c.x.size(); ++a)
    for (std::uint32_t b = a + 1; b < c.x.size(); ++b) {
      const double dx = c.x[b] - c.x[a], dy = c.y[b] - c.y[a], dz = c.z[b] - c.z[a];
      const double lim = c.r[a] + c.r[b] + kRange + kSkin;
      if (c.body[a] != c.body[b] && dx * dx + dy * dy + dz * dz < lim * lim) brute.emplace_back(a, b);
    }
  REQUIRE(brute.size() > 1000);  // the cloud is dense enough to test anything
  REQUIRE(list.size() == brute.size());
  for (std::size_t k = 0; k < brute.size(); ++k) {
    REQUIRE(list.pairs[k].a == brute[k].first);
    REQUIRE(list.pairs[k].b == brute[k].second);
  }
  // each body's incidence lists its pairs in ascending pair order, each pair twice overall
  REQUIRE(list.body_start.size() == c.bodies + 1);
  REQUIRE(list.body_start.back() == 2 * list.size());
  for (std::size_t b = 0; b < c.bodies; ++b)
    for (std::uint32_t e = list.body_start[b]; e + 1 < list.body_start[b + 1]; ++e)
      REQUIRE(list.body_entry[e] < list.body_entry[e + 1]);
}

TEST_CASE("the neighbour list does not depend on the threads that share its search", "[dem][neighbour]") {
  const Cloud c = make_cloud(4000, 11);
  NeighbourList serial;
  serial.build(c.view(), kRange, kSkin, Material{}, kDamping, NeighbourList::Carry{});
  for (int threads : {2, 3}) {
    NeighbourList team;
    build_with_team(team, c, NeighbourList::Carry{}, threads);
    REQUIRE(team.size() == serial.size());
    bool same = true;
    for (std::size_t k = 0; k < serial.size(); ++k) {
      same = same && team.pairs[k].a == serial.pairs[k].a && team.pairs[k].b == serial.pairs[k].b;
      same = same && team.data[k].kn == serial.data[k].kn && team.data[k].kt == serial.data[k].kt &&
             team.data[k].dn == serial.data[k].dn && team.data[k].dt == serial.data[k].dt;  // bitwise
    }
    CHECK(same);
    CHECK(team.touch == serial.touch);
    CHECK(team.body_start == serial.body_start);
    CHECK(team.body_entry == serial.body_entry);
  }
}

TEST_CASE("the neighbour list carries the tangential histories of touching pairs by sphere id",
          "[dem][neighbour]") {
  Cloud c = make_cloud(2000, 3);
  NeighbourList list;
  list.build(c.view(), kRange, kSkin, Material{}, 0.0, NeighbourList::Carry{});
  // every other pair touching, its history naming its spheres' ids
  for (std::size_t k = 0; k < list.size(); ++k) {
    list.touch[k] = std::uint8_t(k % 2);
    const std::uint32_t ia = c.id[list.pairs[k].a], ib = c.id[list.pairs[k].b];
    list.data[k].ht[0] = std::min(ia, ib);
    list.data[k].ht[1] = std::max(ia, ib);
    list.data[k].ht[2] = 1.0;
  }
  const std::size_t touching = list.size() / 2;
  NeighbourList::Carry carry = list.take_histories(c.id.data(), c.x.size());
  // the spheres reordered (reversed), their ids with them
  Cloud p = c;
  const std::size_t ns = c.x.size();
  for (std::size_t s = 0; s < ns; ++s) {
    const std::size_t o = ns - 1 - s;
    p.x[s] = c.x[o]; p.y[s] = c.y[o]; p.z[s] = c.z[o]; p.r[s] = c.r[o];
    p.body[s] = c.body[o];
    p.id[s] = c.id[o];
  }
  NeighbourList next;
  build_with_team(next, p, std::move(carry), 2);
  std::size_t carried = 0, wrong = 0;
  for (std::size_t k = 0; k < next.size(); ++k) {
    if (!next.touch[k]) {
      if (next.data[k].ht[2] != 0.0) ++wrong;
      continue;
    }
    ++carried;
    const std::uint32_t ia = p.id[next.pairs[k].a], ib = p.id[next.pairs[k].b];
    if (next.data[k].ht[0] != std::min(ia, ib) || next.data[k].ht[1] != std::max(ia, ib) || next.data[k].ht[2] != 1.0)
      ++wrong;
  }
  CHECK(carried == touching);
  CHECK(wrong == 0);
}

// A build inside a step fails on one thread (its serial part); the whole team must leave
// the step and run() report the error, on one thread as on two. (Before the build had a
// failure flag of its own, a thread arriving late read the flag its partner had just set,
// skipped the build's barriers, and the team hung: about 1 run in 20, every run beside a
// busy core.)
TEST_CASE("a list build that fails inside a step stops the run with its error", "[dem][neighbour]") {
  for (int round = 0; round < 20; ++round)
    for (int threads : {1, 2}) {
      EngineConfig cfg;
      cfg.gravity = {0, 0, 0};
      cfg.dt = 1e-7;
      cfg.threads = threads;
      cfg.lubrication.model = LubricationModel::none;
      Engine eng(cfg);
      eng.mould().cylinder = false;
      eng.mould().bottom = false;
      eng.mould().top = false;
      for (int k = 0; k < 20; ++k) eng.add_sphere({0.003 * k, 0, 0}, 0.001);
      eng.run(2);  // a sound start: the first build and two steps
      eng.set_velocity(7, {std::numeric_limits<double>::quiet_NaN(), 0, 0});
      std::string what;
      try {
        eng.run(5);
      } catch (const mix::NumericalError& e) {
        what = e.what();
      }
      INFO(threads << " thread(s): " << what);
      REQUIRE(what.find("not finite") != std::string::npos);
    }
}
