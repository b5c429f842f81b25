#include "neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <new>

#include <omp.h>

#include "mix/error.hpp"

namespace mix::dem::detail {

NeighbourList::Carry NeighbourList::take_histories(const std::uint32_t* sid, std::size_t ns) {
  // bucketed by the smaller id (counting sort), then found among that sphere's few entries
  Carry c;
  c.start.assign(ns + 1, 0);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (touch[k]) ++c.start[std::min(sid[pairs[k].a], sid[pairs[k].b]) + 1];
  for (std::size_t s = 0; s < ns; ++s) c.start[s + 1] += c.start[s];
  c.key.resize(c.start[ns]);
  c.src.resize(c.start[ns]);
  {
    std::vector<std::uint32_t> fill(c.start.begin(), c.start.end() - 1);
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (touch[k]) {
        const std::uint32_t ia = sid[pairs[k].a], ib = sid[pairs[k].b];
        const std::uint32_t f = fill[std::min(ia, ib)]++;
        c.key[f] = std::max(ia, ib);
        c.src[f] = std::uint32_t(k);
      }
  }
  c.old = std::move(data);
  data.clear();
  return c;
}

void NeighbourList::prepare(const SphereView& sv, double range, double skin, const Material& m, double damping,
                            Carry carry, int threads) {
  Grid& g = grid_;
  g.view = sv;
  g.carry = std::move(carry);
  g.damping = damping;
  g.e_star = effective_youngs(m);
  g.g_star = effective_shear(m);
  const std::size_t ns = sv.n;
  const double *const sx = sv.x, *const sy = sv.y, *const sz = sv.z, *const rad = sv.r;
  g.pad = range + skin;
  double rmax = 0, rsum = 0;
  for (std::size_t s = 0; s < ns; ++s) { rmax = std::max(rmax, rad[s]); rsum += rad[s]; }
  double lo[3] = {sx[0], sy[0], sz[0]}, hi[3] = {sx[0], sy[0], sz[0]};
  for (std::size_t s = 0; s < ns; ++s) {
    lo[0] = std::min(lo[0], sx[s]); hi[0] = std::max(hi[0], sx[s]);
    lo[1] = std::min(lo[1], sy[s]); hi[1] = std::max(hi[1], sy[s]);
    lo[2] = std::min(lo[2], sz[s]); hi[2] = std::max(hi[2], sz[s]);
  }
  {
    const double coarse = 2.0 * rmax + g.pad;
    double cells = 1;
    for (int k = 0; k < 3; ++k) cells *= std::floor((hi[k] - lo[k]) / coarse) + 1;
    if (cells > 5e7) throw NumericalError("DEM: particles spread over an implausibly large region (escaped the mould)");
  }
  // Each pair is found once, from its larger sphere (order: radius, then index), which
  // searches the cells within 2 r + range + skin of its centre. Cells are sized for the
  // mean sphere, so that polydisperse packings do not scan large cells.
  double cell = 2.0 * rsum / double(ns) + g.pad;
  {
    const double vol = (hi[0] - lo[0] + cell) * (hi[1] - lo[1] + cell) * (hi[2] - lo[2] + cell);
    cell = std::max(cell, std::cbrt(vol / (4.0 * double(ns))));  // at most ~4 cells per sphere
  }
  g.cell = cell;
  for (int k = 0; k < 3; ++k) {
    g.lo[k] = lo[k];
    g.n[k] = long((hi[k] - lo[k]) / cell) + 1;
  }
  const std::size_t ncell = std::size_t(g.n[0] * g.n[1] * g.n[2]);
  g.start.assign(ncell + 1, 0);
  g.item.resize(ns);
  std::vector<std::uint32_t> cellof(ns);
  auto cell_index = [&](double x, int k) { return std::clamp(long((x - lo[k]) / cell), 0L, g.n[k] - 1); };
  for (std::size_t s = 0; s < ns; ++s) {
    const long c = (cell_index(sz[s], 2) * g.n[1] + cell_index(sy[s], 1)) * g.n[0] + cell_index(sx[s], 0);
    cellof[s] = std::uint32_t(c);
    ++g.start[std::size_t(c) + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) g.start[c + 1] += g.start[c];
  {
    std::vector<std::uint32_t> fill(g.start.begin(), g.start.end() - 1);
    for (std::size_t s = 0; s < ns; ++s) g.item[fill[cellof[s]]++] = std::uint32_t(s);
  }
  // by (radius, index) within each cell, so that a search stops at the first larger sphere
  auto before = [&](std::uint32_t u, std::uint32_t s) { return rad[u] < rad[s] || (rad[u] == rad[s] && u < s); };
  for (std::size_t c = 0; c < ncell; ++c)
    std::sort(g.item.begin() + g.start[c], g.item.begin() + g.start[c + 1], before);
  g.pos.resize(ns);
  for (std::size_t i = 0; i < ns; ++i) g.pos[i] = {sx[g.item[i]], sy[g.item[i]], sz[g.item[i]], rad[g.item[i]]};
  found_.resize(std::size_t(std::max(threads, 1)));
  for (Found& f : found_) {
    f.pairs.clear();
    f.out_of_memory = false;
  }
}

void NeighbourList::search() {
  const Grid& g = grid_;
  const SphereView& sv = g.view;
  const double *const sx = sv.x, *const sy = sv.y, *const sz = sv.z, *const rad = sv.r;
  const std::uint32_t* const sbody = sv.body;
  const std::uint32_t *const start = g.start.data(), *const item = g.item.data();
  const SphHot* const cpos = g.pos.data();
  const long n0 = g.n[0], n1 = g.n[1];
  auto cell_index = [&](double x, int k) { return std::clamp(long((x - g.lo[k]) / g.cell), 0L, g.n[k] - 1); };
  // the caller's share: found_ holds one buffer per thread of the team (prepare's threads)
  Found& f = found_[std::size_t(omp_get_thread_num())];
  // dynamic: a thread on a busy core takes fewer chunks; the order found does not matter
#pragma omp for schedule(dynamic, 512)
  for (std::size_t s = 0; s < sv.n; ++s) try {
    const double xs = sx[s], ys = sy[s], zs = sz[s], rs = rad[s], reach = 2.0 * rs + g.pad;
    const long x0 = cell_index(xs - reach, 0), x1 = cell_index(xs + reach, 0);
    const long y0 = cell_index(ys - reach, 1), y1 = cell_index(ys + reach, 1);
    const long z0 = cell_index(zs - reach, 2), z1 = cell_index(zs + reach, 2);
    for (long jz = z0; jz <= z1; ++jz)
      for (long jy = y0; jy <= y1; ++jy)
        for (long jx = x0; jx <= x1; ++jx) {
          const std::size_t c = std::size_t((jz * n1 + jy) * n0 + jx);
          for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
            const std::uint32_t u = item[i];
            const SphHot& q = cpos[i];
            if (q.r > rs || (q.r == rs && u >= s)) break;
            const double ddx = q.x - xs, ddy = q.y - ys, ddz = q.z - zs;
            const double lim = rs + q.r + g.pad;
            if (ddx * ddx + ddy * ddy + ddz * ddz >= lim * lim || sbody[u] == sbody[s]) continue;
            f.pairs.push_back({std::min(std::uint32_t(s), u), std::max(std::uint32_t(s), u)});
          }
        }
  } catch (const std::bad_alloc&) {  // no exception may leave the worksharing loop
    f.out_of_memory = true;
  }
}

void NeighbourList::merge() {
  for (const Found& f : found_)
    if (f.out_of_memory) throw NumericalError("DEM: out of memory building the neighbour list");
  // by (a, b): pairs of a spatially sorted list then touch nearby memory in order, and
  // equal-count chunks share the threads' work evenly. A counting sort by a here (each
  // a's partners b, in the order found); fill sorts each a's few partners (unique).
  const std::size_t ns = grid_.view.n;
  std::vector<std::uint32_t>& at = grid_.at;
  at.assign(ns + 1, 0);
  for (const Found& f : found_)
    for (const Pair& p : f.pairs) ++at[p.a + 1];
  for (std::size_t s = 0; s < ns; ++s) at[s + 1] += at[s];
  const std::size_t total = at[ns];
  std::vector<std::uint32_t>& partner = grid_.partner;
  partner.resize(total);
  {
    std::vector<std::uint32_t> fill(at.begin(), at.end() - 1);
    for (const Found& f : found_)
      for (const Pair& p : f.pairs) partner[fill[p.a]++] = p.b;
  }
  pairs.resize(total);
  data.resize(total);
  touch.resize(total);
}

void NeighbourList::fill() {
  // per sphere a: its partners in ascending order, and each pair's contact constants
  // (Eqs 3.1–3.2) and carried Mindlin history, written in the list's final order
  const Grid& g = grid_;
  const SphereView& sv = g.view;
  const double* const rad = sv.r;
  const std::uint32_t *const sbody = sv.body, *const sid = sv.id;
  const Carry& carry = g.carry;
  const std::uint32_t* const at = g.at.data();
  std::uint32_t* const partner = grid_.partner.data();
#pragma omp for schedule(dynamic, 256)
  for (std::size_t a = 0; a < sv.n; ++a) {
    std::sort(partner + at[a], partner + at[a + 1]);
    for (std::uint32_t j = at[a]; j < at[a + 1]; ++j) {
      const std::uint32_t pa = std::uint32_t(a), pb = partner[j];
      pairs[j] = {pa, pb};
      PairData p{};
      {
        const double sr = std::sqrt(rad[pa] * rad[pb] / (rad[pa] + rad[pb]));
        const double ma = sv.body_mass[sbody[pa]], mb = sv.body_mass[sbody[pb]], mstar = ma * mb / (ma + mb);
        const ContactConstants k = PairLaw::constants(sr, mstar, g.e_star, g.g_star, g.damping);
        p.kn = k.kn;
        p.kt = k.kt;
        p.dn = k.dn;
        p.dt = k.dt;
      }
      const std::uint32_t ia = sid[pa], ib = sid[pb], key_lo = std::min(ia, ib), key_hi = std::max(ia, ib);
      std::uint8_t carried = 0;
      if (key_lo + 1 < carry.start.size())  // an empty carry (the first build) has no histories
        for (std::uint32_t h = carry.start[key_lo]; h < carry.start[key_lo + 1]; ++h)
          if (carry.key[h] == key_hi) {
            const PairData& o = carry.old[carry.src[h]];
            p.ht[0] = o.ht[0]; p.ht[1] = o.ht[1]; p.ht[2] = o.ht[2];
            carried = 1;
            break;
          }
      data[j] = p;
      touch[j] = carried;
    }
  }
}

void NeighbourList::index() {
  const SphereView& sv = grid_.view;
  const std::size_t ns = sv.n;
  const std::uint32_t* const sbody = sv.body;
  // incidence by body, in ascending pair order (counting sort by body)
  body_start.assign(sv.bodies + 1, 0);
  for (const Pair& p : pairs) {
    ++body_start[sbody[p.a] + 1];
    ++body_start[sbody[p.b] + 1];
  }
  for (std::size_t b = 0; b < sv.bodies; ++b) body_start[b + 1] += body_start[b];
  body_entry.resize(2 * pairs.size());
  {
    std::vector<std::uint32_t> fill(body_start.begin(), body_start.end() - 1);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      body_entry[fill[sbody[pairs[k].a]]++] = std::uint32_t(2 * k);
      body_entry[fill[sbody[pairs[k].b]]++] = std::uint32_t(2 * k + 1);
    }
  }
  force.resize(9 * pairs.size());
  overlap.resize(pairs.size());
  ref_x.assign(sv.x, sv.x + ns);
  ref_y.assign(sv.y, sv.y + ns);
  ref_z.assign(sv.z, sv.z + ns);
  grid_.carry = Carry{};
}

void NeighbourList::partition(int threads) {
  const std::size_t t = std::size_t(threads);
  chunk.assign(t + 1, 0);
  for (std::size_t k = 0; k <= t; ++k) chunk[k] = pairs.size() * k / t;
  touching.resize(t);
  for (std::size_t k = 0; k < t; ++k) touching[k].resize(chunk[k + 1] - chunk[k]);
}

}  // namespace mix::dem::detail
