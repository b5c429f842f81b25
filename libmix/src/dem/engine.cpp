#include "mix/dem/engine.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Core>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "mix/error.hpp"

namespace mix::dem {

namespace {

struct V3 {
  double x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(double s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
inline double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }

// Rotates v by the unit quaternion (w, x, y, z).
inline V3 rotate(double w, double x, double y, double z, V3 v) {
  const V3 u{x, y, z};
  const V3 t = 2.0 * cross(u, v);
  return v + w * t + cross(u, t);
}

// Lanes: the touching pairs are evaluated kLanes at a time with GCC/Clang vector
// extensions (SSE2 pairs by default, AVX quadruples when the build enables AVX), so that
// the square roots and divisions of neighbouring contacts overlap.
#if defined(__AVX__)
constexpr int kLanes = 4;
#else
constexpr int kLanes = 2;
#endif
typedef double VD __attribute__((vector_size(8 * kLanes)));
typedef std::int64_t VM __attribute__((vector_size(8 * kLanes)));  // lane masks (−1 / 0)

inline VD vsqrt(VD x) {
#if defined(__AVX__)
  return _mm256_sqrt_pd(x);
#elif defined(__SSE2__)
  return _mm_sqrt_pd(x);
#else
  for (int l = 0; l < kLanes; ++l) x[l] = std::sqrt(x[l]);
  return x;
#endif
}
inline VD vsel(VM m, VD a, VD b) { return m ? a : b; }

struct V3L {  // a 3-vector per lane
  VD x, y, z;
};
inline V3L operator+(const V3L& a, const V3L& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3L operator-(const V3L& a, const V3L& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3L operator*(VD s, const V3L& a) { return {s * a.x, s * a.y, s * a.z}; }
inline V3L operator*(double s, const V3L& a) { return {s * a.x, s * a.y, s * a.z}; }
inline VD dot(const V3L& a, const V3L& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3L cross(const V3L& a, const V3L& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline V3L vsel(VM m, const V3L& a, const V3L& b) { return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z}; }

// Eqs 3.1–3.2 on kLanes contacts: n from the partner (or wall) to the body that receives
// +f, overlap δ, vr the velocity of that body's contact point relative to the partner,
// the per-contact constants k_n, c_n, k_t, c_t (δ-free parts) and the previous tangential
// history h0 (zero for a new contact). Returns F_n; the new history and the tangential
// force in ht, ft.
inline VD lane_contact(const V3L& n, VD delta, const V3L& vr, VD kn, VD cn, VD kt0, VD ct0, const V3L& h0,
                       double mu, double dt, V3L& ht, V3L& ft) {
  const VD vn = dot(vr, n);  // < 0 approaching
  const VD sd = vsqrt(delta), qd = vsqrt(sd);
  // Eq 3.1: F_n = k_n δ^1.5 + η_n δ^0.25 (−v_n), repulsive only
  VD fn = kn * delta * sd - cn * qd * vn;
  fn = vsel(fn < 0.0, VD{}, fn);
  // Eq 3.2: Mindlin spring on the history, turned into the current tangent plane at its
  // length, advanced by dt v_t; dashpot; Coulomb cap mu F_n, the history then set to the
  // spring displacement of the capped force
  const V3L vt = vr - vn * n;
  const VD h2 = dot(h0, h0);
  const V3L hp = h0 - dot(h0, n) * n;
  const VD h2n = dot(hp, hp);
  const VD rescale = vsel((h2 > 0.0) & (h2n > 0.0), vsqrt(h2 / h2n), VD{} + 1.0);
  ht = rescale * hp + dt * vt;
  const VD kt = kt0 * sd;
  ft = (-kt) * ht - (ct0 * qd) * vt;
  const VD ft2 = dot(ft, ft), lim = mu * fn;
  const VM slide = ft2 > lim * lim;
  const VD w = 1.0 / (vsqrt(ft2) * kt);  // lim/|ft| = lim k_t w
  ht = vsel(slide, (-lim * w) * ft, ht);
  ft = vsel(slide, lim * kt * w, VD{} + 1.0) * ft;
  return fn;
}

constexpr int kBuf = 6;    // per-body accumulator: force xyz, torque xyz
constexpr int kLoad = 8;   // per-thread: bottom, top, cylinder, contacts, Σratio, max ratio, lubricated, pad
// CG partial sums per thread, each quantity in its own slot so that a thread can clear its
// slot while others still read the last sums (fewer barriers); padded to two cache lines
constexpr int kRed = 16;   // active pairs, r·r, |F|², pAp, Zᵀr (6), r·z, non-finite flag
constexpr int kRedActive = 0, kRedRR = 1, kRedF = 2, kRedPAP = 3, kRedZr = 4, kRedRZ = 10, kRedBad = 11;

}  // namespace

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
  mass_.push_back(rho * g.volume);
  inv_mass_.push_back(1.0 / (rho * g.volume));
  i_axial_.push_back(rho * g.inertia_axial);
  i_trans_.push_back(rho * g.inertia_transverse);
  inv_iso_.push_back(g.inertia_axial == g.inertia_transverse ? 1.0 / (rho * g.inertia_transverse) : 0.0);
  id_.push_back(std::uint32_t(b));
  first_sphere_.push_back(std::uint32_t(rad_.size()));
  nlist_.push_back(0);
  auto add = [&](double oz, double r) {
    ox_.push_back(0); oy_.push_back(0); oz_.push_back(oz);
    rad0_.push_back(r); rad_.push_back(r + offset_);
    for (auto* v : {&sx_, &sy_, &sz_, &refx_, &refy_, &refz_}) v->push_back(0.0);
    sbody_.push_back(std::uint32_t(b));
    sid_.push_back(std::uint32_t(sid_.size()));
    wall_hist_.push_back({});
    wtouch_.push_back(0);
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
  const V3 a = rotate(q0_[b], q1_[b], q2_[b], q3_[b], {0, 0, 1});
  const V3 l{lx_[b], ly_[b], lz_[b]};
  const V3 w = (1.0 / it) * l + ((1.0 / ia - 1.0 / it) * dot(a, l)) * a;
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
  auto permute = [&](auto& v) {
    auto old = v;
    for (std::size_t b = 0; b < nb; ++b) v[b] = old[key[b].second];
  };
  for (auto* v : {&px_, &py_, &pz_, &vx_, &vy_, &vz_, &fx_, &fy_, &fz_, &lx_, &ly_, &lz_, &wx_, &wy_, &wz_,
                  &tx_, &ty_, &tz_, &q0_, &q1_, &q2_, &q3_, &mass_, &inv_mass_, &i_axial_, &i_trans_, &inv_iso_})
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
  for (auto* v : {&ox_, &oy_, &oz_, &rad_, &rad0_, &sx_, &sy_, &sz_, &refx_, &refy_, &refz_}) permute_s(*v);
  permute_s(sid_);
  permute_s(wall_hist_);
  permute_s(wtouch_);
  first_sphere_ = first;
  for (std::size_t b = 0; b < nb; ++b)
    for (std::uint32_t k = 0; k < nsph_[b]; ++k) sbody_[first[b] + k] = std::uint32_t(b);
}

void Engine::rebuild() {
  const std::size_t ns = spheres();
  // carry the tangential histories of touching pairs over by stable sphere ids: bucketed
  // by the smaller id (counting sort), then found among that sphere's few entries
  std::vector<std::uint32_t> hstart(ns + 1, 0), hkey, hsrc;
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (touch_[k]) ++hstart[std::min(sid_[pairs_[k].a], sid_[pairs_[k].b]) + 1];
  for (std::size_t s = 0; s < ns; ++s) hstart[s + 1] += hstart[s];
  hkey.resize(hstart[ns]);
  hsrc.resize(hstart[ns]);
  {
    std::vector<std::uint32_t> fill(hstart.begin(), hstart.end() - 1);
    for (std::size_t k = 0; k < pairs_.size(); ++k)
      if (touch_[k]) {
        const std::uint32_t ia = sid_[pairs_[k].a], ib = sid_[pairs_[k].b];
        const std::uint32_t f = fill[std::min(ia, ib)]++;
        hkey[f] = std::max(ia, ib);
        hsrc[f] = std::uint32_t(k);
      }
  }
  const std::vector<PairData> old = std::move(pdata_);
  pdata_.clear();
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
  const double pad = range + cfg_.skin;
  double rmax = 0, rsum = 0;
  for (double r : rad_) { rmax = std::max(rmax, r); rsum += r; }
  double lo[3] = {sx_[0], sy_[0], sz_[0]}, hi[3] = {sx_[0], sy_[0], sz_[0]};
  for (std::size_t s = 0; s < ns; ++s) {
    lo[0] = std::min(lo[0], sx_[s]); hi[0] = std::max(hi[0], sx_[s]);
    lo[1] = std::min(lo[1], sy_[s]); hi[1] = std::max(hi[1], sy_[s]);
    lo[2] = std::min(lo[2], sz_[s]); hi[2] = std::max(hi[2], sz_[s]);
  }
  {
    const double coarse = 2.0 * rmax + pad;
    double cells = 1;
    for (int k = 0; k < 3; ++k) cells *= std::floor((hi[k] - lo[k]) / coarse) + 1;
    if (cells > 5e7) throw NumericalError("DEM: particles spread over an implausibly large region (escaped the mould)");
  }
  // Each pair is found once, from its larger sphere (order: radius, then index), which
  // searches the cells within 2 r + range + skin of its centre. Cells are sized for the
  // mean sphere, so that polydisperse packings do not scan large cells.
  double cell = 2.0 * rsum / double(ns) + pad;
  {
    const double vol = (hi[0] - lo[0] + cell) * (hi[1] - lo[1] + cell) * (hi[2] - lo[2] + cell);
    cell = std::max(cell, std::cbrt(vol / (4.0 * double(ns))));  // at most ~4 cells per sphere
  }
  const long n[3] = {long((hi[0] - lo[0]) / cell) + 1, long((hi[1] - lo[1]) / cell) + 1,
                     long((hi[2] - lo[2]) / cell) + 1};
  const std::size_t ncell = std::size_t(n[0] * n[1] * n[2]);
  std::vector<std::uint32_t> start(ncell + 1, 0), item(ns), cellof(ns);
  auto cell_index = [&](double x, int k) { return std::clamp(long((x - lo[k]) / cell), 0L, n[k] - 1); };
  for (std::size_t s = 0; s < ns; ++s) {
    const long c = (cell_index(sz_[s], 2) * n[1] + cell_index(sy_[s], 1)) * n[0] + cell_index(sx_[s], 0);
    cellof[s] = std::uint32_t(c);
    ++start[std::size_t(c) + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t s = 0; s < ns; ++s) item[fill[cellof[s]]++] = std::uint32_t(s);
  }
  // by (radius, index) within each cell, so that a search stops at the first larger sphere
  auto before = [&](std::uint32_t u, std::uint32_t s) { return rad_[u] < rad_[s] || (rad_[u] == rad_[s] && u < s); };
  for (std::size_t c = 0; c < ncell; ++c)
    std::sort(item.begin() + start[c], item.begin() + start[c + 1], before);
  std::vector<SphHot> cpos(ns);
  for (std::size_t i = 0; i < ns; ++i) cpos[i] = {sx_[item[i]], sy_[item[i]], sz_[item[i]], rad_[item[i]]};

  const Material& m = cfg_.material;
  const double e_star = effective_youngs(m), g_star = effective_shear(m);
  pairs_.clear();
  touch_.clear();
  std::fill(nlist_.begin(), nlist_.end(), 0u);
  for (std::size_t s = 0; s < ns; ++s) {
    const double xs = sx_[s], ys = sy_[s], zs = sz_[s], rs = rad_[s], reach = 2.0 * rs + pad;
    const long x0 = cell_index(xs - reach, 0), x1 = cell_index(xs + reach, 0);
    const long y0 = cell_index(ys - reach, 1), y1 = cell_index(ys + reach, 1);
    const long z0 = cell_index(zs - reach, 2), z1 = cell_index(zs + reach, 2);
    for (long jz = z0; jz <= z1; ++jz)
      for (long jy = y0; jy <= y1; ++jy)
        for (long jx = x0; jx <= x1; ++jx) {
          const std::size_t c = std::size_t((jz * n[1] + jy) * n[0] + jx);
          for (std::uint32_t i = start[c]; i < start[c + 1]; ++i) {
            const std::uint32_t u = item[i];
            const SphHot& q = cpos[i];
            if (q.r > rs || (q.r == rs && u >= s)) break;
            const double ddx = q.x - xs, ddy = q.y - ys, ddz = q.z - zs;
            const double lim = rs + q.r + pad;
            if (ddx * ddx + ddy * ddy + ddz * ddz >= lim * lim || sbody_[u] == sbody_[s]) continue;
            const std::uint32_t pa = std::min(std::uint32_t(s), u), pb = std::max(std::uint32_t(s), u);
            pairs_.push_back({pa, pb});
            PairData p{};
            {
              const double sr = std::sqrt(rad_[pa] * rad_[pb] / (rad_[pa] + rad_[pb]));
              const double ma = mass_[sbody_[pa]], mb = mass_[sbody_[pb]], mstar = ma * mb / (ma + mb);
              p.kn = 4.0 / 3.0 * e_star * sr;
              p.kt = 8.0 * g_star * sr;
              p.dn = damping_c_ * std::sqrt(mstar * p.kn);
              p.dt = damping_c_ * std::sqrt(mstar * p.kt);
            }
            const std::uint32_t ia = sid_[s], ib = sid_[u], key_lo = std::min(ia, ib), key_hi = std::max(ia, ib);
            std::uint8_t carried = 0;
            for (std::uint32_t h = hstart[key_lo]; h < hstart[key_lo + 1]; ++h)
              if (hkey[h] == key_hi) {
                const PairData& o = old[hsrc[h]];
                p.ht[0] = o.ht[0]; p.ht[1] = o.ht[1]; p.ht[2] = o.ht[2];
                carried = 1;
                break;
              }
            pdata_.push_back(p);
            touch_.push_back(carried);
            ++nlist_[sbody_[s]];
            ++nlist_[sbody_[u]];
          }
        }
  }
  {
    // by (a, b) (two stable counting sorts): pairs of a spatially sorted list then touch
    // nearby memory in order, and equal-count chunks share the threads' work evenly
    std::vector<Pair> sp(pairs_.size());
    std::vector<PairData> sd(pairs_.size());
    std::vector<std::uint8_t> st(pairs_.size());
    std::vector<std::uint32_t> at(ns + 1);
    for (int pass = 0; pass < 2; ++pass) {
      auto key = [&](const Pair& p) { return pass == 0 ? p.b : p.a; };
      std::fill(at.begin(), at.end(), 0u);
      for (const Pair& p : pairs_) ++at[key(p) + 1];
      for (std::size_t s = 0; s < ns; ++s) at[s + 1] += at[s];
      for (std::size_t k = 0; k < pairs_.size(); ++k) {
        const std::uint32_t j = at[key(pairs_[k])]++;
        sp[j] = pairs_[k];
        sd[j] = pdata_[k];
        st[j] = touch_[k];
      }
      pairs_.swap(sp);
      pdata_.swap(sd);
      touch_.swap(st);
    }
  }
  for (std::size_t s = 0; s < ns; ++s) { refx_[s] = sx_[s]; refy_[s] = sy_[s]; refz_[s] = sz_[s]; }
  refresh_hot(0, ns);
  refresh_wall_constants();
  partition_pairs();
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

void Engine::refresh_wall_constants() {
  const Material& m = cfg_.material;
  const double e_star = effective_youngs(m), g_star = effective_shear(m), cd = damping_c_;
  wconst_.resize(spheres());
  for (std::size_t s = 0; s < spheres(); ++s) {
    const double sr = std::sqrt(rad_[s]), mb = mass_[sbody_[s]];
    WallConst& w = wconst_[s];
    w.kn = 4.0 / 3.0 * e_star * sr;
    w.kt = 8.0 * g_star * sr;
    w.dn = cd * std::sqrt(mb * w.kn);
    w.dt = cd * std::sqrt(mb * w.kt);
  }
  wconst_key_[0] = e_star;
  wconst_key_[1] = g_star;
  wconst_key_[2] = cd;
}

void Engine::partition_pairs() {
  // contiguous chunks of equal pair count, one per thread (deterministic)
  const std::size_t t = std::size_t(cfg_.threads);
  chunk_.assign(t + 1, 0);
  for (std::size_t k = 0; k <= t; ++k) chunk_[k] = pairs_.size() * k / t;
  cidx_.resize(t);
  whits_.resize(t);
  for (std::size_t k = 0; k < t; ++k) cidx_[k].resize(chunk_[k + 1] - chunk_[k]);
}

// Shared by the threads of one step.
struct Engine::StepState {
  Mould mo;
  double axis[3], pivot[3], omega[3];
  bool failed = false;
  std::string error;
};

void Engine::run(std::size_t steps) {
  const std::size_t nb = bodies();
  if (nb == 0) return;
  const int nt = cfg_.threads;
  if (buf_.size() != std::size_t(nt) * nb * kBuf) buf_.assign(std::size_t(nt) * nb * kBuf, 0.0);
  if (tload_.size() != std::size_t(nt) * kLoad) tload_.assign(std::size_t(nt) * kLoad, 0.0);
  if (tmax_.size() != std::size_t(nt) * kLoad) tmax_.assign(std::size_t(nt) * kLoad, 0.0);
  if (need_rebuild_ || chunk_.size() != std::size_t(nt) + 1) rebuild();
  {
    const Material& mat = cfg_.material;
    if (effective_youngs(mat) != wconst_key_[0] || effective_shear(mat) != wconst_key_[1] ||
        damping_c_ != wconst_key_[2])
      refresh_wall_constants();
  }
  const bool lub = cfg_.lubrication.model != LubricationModel::none;
  if (lub) {  // work arrays of the implicit lubrication solve, sized outside the parallel region
    const std::size_t nd = 6 * nb;
    lub_.resize(std::size_t(nt));
    for (auto* v : {&cg_x_, &cg_r_, &cg_z_, &cg_p_, &cg_b_}) v->resize(nd);
    if (cg_pinv_.size() != nb * 36) pinv_valid_ = false;
    cg_blk_.resize(std::size_t(nt) * nb * 36);
    cg_pinv_.resize(nb * 36);
    cg_axis_.resize(3 * nb);
    cg_buf_.resize(std::size_t(nt) * nd);
    cg_red_.resize(std::size_t(nt) * kRed);
  }

  for (std::size_t k = 0; k < steps; ++k) {
    mould_.z_bottom += mould_.v_bottom * cfg_.dt;
    mould_.z_top += mould_.v_top * cfg_.dt;
    StepState st;
    st.mo = mould_;
    for (int i = 0; i < 3; ++i) {
      st.axis[i] = mould_.axis[i];
      st.pivot[i] = mould_.pivot[i];
      st.omega[i] = mould_.omega[i];
    }
    if (nt == 1) {
      step(0, st);  // the same code without a parallel region (orphaned worksharing)
    } else {
#pragma omp parallel num_threads(nt)
      step(omp_get_thread_num(), st);
    }
    if (st.failed) {
      std::fill(buf_.begin(), buf_.end(), 0.0);  // the reduction that clears them did not run
      throw NumericalError(st.error);
    }

    WallLoads wl;
    ContactStats cs;
    double sum_ratio = 0;
    for (int u = 0; u < nt; ++u) {
      const double* l = tload_.data() + std::size_t(u) * kLoad;
      wl.bottom += l[0];
      wl.top += l[1];
      wl.cylinder_radial += l[2];
      cs.contacts += std::size_t(l[3]);
      sum_ratio += l[4];
      cs.max_overlap_ratio = std::max(cs.max_overlap_ratio, l[5]);
    }
    cs.mean_overlap_ratio = cs.contacts ? sum_ratio / double(cs.contacts) : 0.0;
    cs.lubricated = lub ? lubricated_count_ : 0;
    loads_ = wl;
    stats_ = cs;
    time_ += cfg_.dt;
    ++steps_;
  }
}

// One velocity-Verlet step, run by every thread of the team (or by the caller alone).
void Engine::step(int t, StepState& st) {
  const std::size_t nb = bodies(), ns = spheres();
  const bool single = ns == nb;  // every body one sphere: sphere i is body i
  const int nt = cfg_.threads;
  const double dt = cfg_.dt, hdt = 0.5 * dt;
  const double gx = cfg_.gravity[0], gy = cfg_.gravity[1], gz = cfg_.gravity[2];
  double* const mybuf = buf_.data() + std::size_t(t) * nb * kBuf;
  double* const myload = tload_.data() + std::size_t(t) * kLoad;
  double *const vx = vx_.data(), *const vy = vy_.data(), *const vz = vz_.data();
  double *const lx = lx_.data(), *const ly = ly_.data(), *const lz = lz_.data();
  double *const wx = wx_.data(), *const wy = wy_.data(), *const wz = wz_.data();
  double *const px = px_.data(), *const py = py_.data(), *const pz = pz_.data();
  double *const fx = fx_.data(), *const fy = fy_.data(), *const fz = fz_.data();
  double *const tx = tx_.data(), *const ty = ty_.data(), *const tz = tz_.data();
  const double *const inv_m = inv_mass_.data(), *const inv_iso = inv_iso_.data();
  auto omega = [&](std::size_t b) {
    if (const double inv = inv_iso[b]; inv > 0) {  // isotropic: ω = L / I
      wx[b] = lx[b] * inv; wy[b] = ly[b] * inv; wz[b] = lz[b] * inv;
    } else {
      update_omega(b);
    }
  };

  // 1. half kick (Eqs 3.5–3.6, velocity Verlet). No barrier: the drift below and the
  // lubrication solve's per-body loops use the same static partition of the bodies.
#pragma omp for schedule(static) nowait
  for (std::size_t b = 0; b < nb; ++b) {
    const double im = inv_m[b];
    vx[b] += hdt * fx[b] * im; vy[b] += hdt * fy[b] * im; vz[b] += hdt * fz[b] * im;
    lx[b] += hdt * tx[b]; ly[b] += hdt * ty[b]; lz[b] += hdt * tz[b];
    omega(b);
  }
  if (cfg_.lubrication.model != LubricationModel::none) {
    // lubrication (Eqs 3.17–3.18 or 3.3–3.4), backward Euler on the kicked velocities,
    // before the drift: the positions then move only with velocities the stiff FAM
    // drag has acted on (see solve_lubrication)
    if (!solve_lubrication(t)) {
#pragma omp single
      {
        st.failed = true;
        st.error = "DEM: the implicit lubrication solve diverged";
      }
    }
  }
  // drift; single-sphere bodies also place their sphere. Displacements since the list build.
  double maxd2 = 0.0;
  double *const sx = sx_.data(), *const sy = sy_.data(), *const sz = sz_.data();
  const double *const rx = refx_.data(), *const ry = refy_.data(), *const rz = refz_.data();
  SphHot* const sph = sph_.data();
  BodyHot* const bhot = bhot_.data();
#pragma omp for schedule(static) nowait
  for (std::size_t b = 0; b < nb; ++b) {
    px[b] += dt * vx[b]; py[b] += dt * vy[b]; pz[b] += dt * vz[b];
    if (nsph_[b] > 1) {
      const double w2 = wx[b] * wx[b] + wy[b] * wy[b] + wz[b] * wz[b];
      if (w2 > 0) {
        const double wn = std::sqrt(w2), ang = 0.5 * wn * dt;
        const double sa = std::sin(ang) / wn, c = std::cos(ang);
        const double dw = c, dx = sa * wx[b], dy = sa * wy[b], dz = sa * wz[b];
        const double a = q0_[b], bq = q1_[b], cq = q2_[b], d = q3_[b];
        double nw = dw * a - dx * bq - dy * cq - dz * d;
        double nx = dw * bq + dx * a + dy * d - dz * cq;
        double ny = dw * cq - dx * d + dy * a + dz * bq;
        double nz = dw * d + dx * cq - dy * bq + dz * a;
        const double inv = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
        q0_[b] = nw * inv; q1_[b] = nx * inv; q2_[b] = ny * inv; q3_[b] = nz * inv;
      }
    }
    bhot[b] = {{vx[b], vy[b], vz[b]}, {wx[b], wy[b], wz[b]}};
    if (single) {
      sx[b] = px[b]; sy[b] = py[b]; sz[b] = pz[b];
      sph[b] = {px[b], py[b], pz[b], rad_[b]};
      const double dx = px[b] - rx[b], dy = py[b] - ry[b], dz = pz[b] - rz[b];
      double d2 = dx * dx + dy * dy + dz * dz;
      if (!(d2 == d2)) d2 = std::numeric_limits<double>::infinity();
      maxd2 = maxd2 < d2 ? d2 : maxd2;
    }
  }
  if (!single) {
#pragma omp barrier
#pragma omp for schedule(static) nowait
    for (std::size_t s = 0; s < ns; ++s) {
      const std::size_t b = sbody_[s];
      SphAux& o = aux_[s];
      if (oz_[s] == 0.0 && ox_[s] == 0.0 && oy_[s] == 0.0) {
        o.ox = o.oy = o.oz = 0.0;
      } else {
        const V3 r = rotate(q0_[b], q1_[b], q2_[b], q3_[b], {ox_[s], oy_[s], oz_[s]});
        o.ox = r.x; o.oy = r.y; o.oz = r.z;
      }
      sx[s] = px[b] + o.ox; sy[s] = py[b] + o.oy; sz[s] = pz[b] + o.oz;
      sph[s] = {sx[s], sy[s], sz[s], rad_[s]};
      const double dx = sx[s] - rx[s], dy = sy[s] - ry[s], dz = sz[s] - rz[s];
      double d2 = dx * dx + dy * dy + dz * dz;
      if (!(d2 == d2)) d2 = std::numeric_limits<double>::infinity();
      maxd2 = maxd2 < d2 ? d2 : maxd2;
    }
  }
  tmax_[std::size_t(t) * kLoad] = maxd2;
#pragma omp barrier
  {
    // every thread finds the same maximum, so all or none enter the single
    double m2 = 0.0;
    for (int u = 0; u < nt; ++u) m2 = std::max(m2, tmax_[std::size_t(u) * kLoad]);
    if (m2 > 0.25 * cfg_.skin * cfg_.skin && !st.failed) {
#pragma omp single
      {
        try {
          rebuild();
        } catch (const std::exception& e) {
          st.failed = true;
          st.error = e.what();
        }
      }
    }
  }
  if (!st.failed) {
    // 3. contact forces, Eqs 3.1–3.2, into this thread's accumulators
    // (one thread: the accumulators were zeroed by the previous step's reduction; several:
    // each clears its own, so that no cache line of it is written by another thread)
    if (nt > 1) std::fill(mybuf, mybuf + nb * kBuf, 0.0);
    std::fill(myload, myload + kLoad, 0.0);
    if (single) {
      pair_forces<true>(t, mybuf, myload);
      wall_forces<true>(t, mybuf, myload, st);
    } else {
      pair_forces<false>(t, mybuf, myload);
      wall_forces<false>(t, mybuf, myload, st);
    }
  }
#pragma omp barrier
  if (!st.failed) {
    // reduction in thread order (deterministic), gravity, second half kick; the end of
    // the parallel region is the barrier
    const double* const mass = mass_.data();
    double* const buf = buf_.data();
#pragma omp for schedule(static) nowait
    for (std::size_t b = 0; b < nb; ++b) {
      double f[kBuf] = {mass[b] * gx, mass[b] * gy, mass[b] * gz, 0, 0, 0};
      if (nt == 1) {
        double* src = buf + b * kBuf;
        for (int k = 0; k < kBuf; ++k) {
          f[k] += src[k];
          src[k] = 0.0;  // ready for the next step
        }
      } else {
        for (int u = 0; u < nt; ++u) {
          const double* src = buf + (std::size_t(u) * nb + b) * kBuf;
          for (int k = 0; k < kBuf; ++k) f[k] += src[k];
        }
      }
      fx[b] = f[0]; fy[b] = f[1]; fz[b] = f[2]; tx[b] = f[3]; ty[b] = f[4]; tz[b] = f[5];
      const double im = inv_m[b];
      vx[b] += hdt * f[0] * im; vy[b] += hdt * f[1] * im; vz[b] += hdt * f[2] * im;
      lx[b] += hdt * f[3]; ly[b] += hdt * f[4]; lz[b] += hdt * f[5];
      omega(b);
    }
  }
}

namespace {
// kLanes values, one per lane: VD r = lanes([&](int l) { return ...; })
template <class F>
inline VD lanes(F f) {
  VD r;
  for (int l = 0; l < kLanes; ++l) r[l] = f(l);
  return r;
}
}  // namespace

// Sphere–sphere contacts of this thread's pair chunk: a cheap overlap test over the list,
// then Eqs 3.1–3.2 on the touching pairs, kLanes at a time. Single: every body is one
// sphere (zero offsets from the body centre, body index = sphere index).
template <bool Single>
void Engine::pair_forces(int t, double* buf, double* load) {
  const double dt = cfg_.dt, mu = cfg_.material.friction;
  const std::size_t p0 = chunk_[std::size_t(t)], p1 = chunk_[std::size_t(t) + 1];
  const Pair* const pr = pairs_.data();
  const SphHot* const sp = sph_.data();
  const BodyHot* const bh = bhot_.data();
  const SphAux* const aux = aux_.data();
  PairData* const pd = pdata_.data();
  std::uint8_t* const touch = touch_.data();
  std::uint32_t* const cl = cidx_[std::size_t(t)].data();
  std::size_t nc = 0;
  for (std::size_t k = p0; k < p1; ++k) {
    const SphHot& a = sp[pr[k].a];
    const SphHot& b = sp[pr[k].b];
    const double dx = b.x - a.x, dy = b.y - a.y, dz = b.z - a.z, rs = a.r + b.r;
    const bool in = dx * dx + dy * dy + dz * dz < rs * rs;
    cl[nc] = std::uint32_t(k);
    nc += in;
    touch[k] &= std::uint8_t(in);  // a pair that separates forgets its history
  }
  double count = 0, sum_ratio = 0, max_ratio = load[5];
  for (std::size_t i = 0; i < nc; i += kLanes) {
    const std::size_t m = std::min<std::size_t>(kLanes, nc - i);  // live lanes; the rest repeat the last
    std::size_t kk[kLanes], ia[kLanes], ib[kLanes], A[kLanes], B[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      kk[l] = cl[i + std::min<std::size_t>(std::size_t(l), m - 1)];
      ia[l] = pr[kk[l]].a;
      ib[l] = pr[kk[l]].b;
      A[l] = Single ? ia[l] : aux[ia[l]].body;
      B[l] = Single ? ib[l] : aux[ib[l]].body;
    }
    const V3L d{lanes([&](int l) { return sp[ib[l]].x - sp[ia[l]].x; }),
                lanes([&](int l) { return sp[ib[l]].y - sp[ia[l]].y; }),
                lanes([&](int l) { return sp[ib[l]].z - sp[ia[l]].z; })};
    const VD ra = lanes([&](int l) { return sp[ia[l]].r; }), rb = lanes([&](int l) { return sp[ib[l]].r; });
    const VD rs = ra + rb;
    const VD dist = vsqrt(dot(d, d));
    const V3L n = (1.0 / dist) * d;
    const VD delta = rs - dist;
    // lever arms from the body centres to the contact point, which lies δ/2 inside each sphere
    const VD arm_a = ra - 0.5 * delta, arm_b = 0.5 * delta - rb;
    const V3L wa{lanes([&](int l) { return bh[A[l]].w[0]; }), lanes([&](int l) { return bh[A[l]].w[1]; }),
                 lanes([&](int l) { return bh[A[l]].w[2]; })};
    const V3L wb{lanes([&](int l) { return bh[B[l]].w[0]; }), lanes([&](int l) { return bh[B[l]].w[1]; }),
                 lanes([&](int l) { return bh[B[l]].w[2]; })};
    const V3L dv{lanes([&](int l) { return bh[B[l]].v[0] - bh[A[l]].v[0]; }),
                 lanes([&](int l) { return bh[B[l]].v[1] - bh[A[l]].v[1]; }),
                 lanes([&](int l) { return bh[B[l]].v[2] - bh[A[l]].v[2]; })};
    V3L ca, cb, vr;
    if (Single) {
      vr = dv + cross(arm_b * wb - arm_a * wa, n);  // ω_B × c_B − ω_A × c_A with c ∥ n
    } else {
      ca = arm_a * n + V3L{lanes([&](int l) { return aux[ia[l]].ox; }), lanes([&](int l) { return aux[ia[l]].oy; }),
                           lanes([&](int l) { return aux[ia[l]].oz; })};
      cb = arm_b * n + V3L{lanes([&](int l) { return aux[ib[l]].ox; }), lanes([&](int l) { return aux[ib[l]].oy; }),
                           lanes([&](int l) { return aux[ib[l]].oz; })};
      vr = dv + (cross(wb, cb) - cross(wa, ca));
    }
    // a pair that was not touching starts from a zero history
    const V3L h0{lanes([&](int l) { return touch[kk[l]] ? pd[kk[l]].ht[0] : 0.0; }),
                 lanes([&](int l) { return touch[kk[l]] ? pd[kk[l]].ht[1] : 0.0; }),
                 lanes([&](int l) { return touch[kk[l]] ? pd[kk[l]].ht[2] : 0.0; })};
    V3L ht, ft;
    const VD fn = lane_contact(n, delta, vr, lanes([&](int l) { return pd[kk[l]].kn; }),
                               lanes([&](int l) { return pd[kk[l]].dn; }), lanes([&](int l) { return pd[kk[l]].kt; }),
                               lanes([&](int l) { return pd[kk[l]].dt; }), h0, mu, dt, ht, ft);
    const V3L fb = fn * n + ft;  // on B; −fb on A
    V3L ta, tb;
    if (Single) {
      const V3L nf = cross(n, fb);
      ta = arm_a * nf;
      tb = arm_b * nf;
    } else {
      ta = cross(ca, fb);
      tb = cross(cb, fb);
    }
    const VD ratio = delta / rs;
    for (std::size_t l = 0; l < m; ++l) {
      const std::size_t k = kk[l];
      touch[k] = 1;
      pd[k].ht[0] = ht.x[l]; pd[k].ht[1] = ht.y[l]; pd[k].ht[2] = ht.z[l];
      double* ba = buf + A[l] * kBuf;
      double* bb = buf + B[l] * kBuf;
      ba[0] -= fb.x[l]; ba[1] -= fb.y[l]; ba[2] -= fb.z[l]; ba[3] -= ta.x[l]; ba[4] -= ta.y[l]; ba[5] -= ta.z[l];
      bb[0] += fb.x[l]; bb[1] += fb.y[l]; bb[2] += fb.z[l]; bb[3] += tb.x[l]; bb[4] += tb.y[l]; bb[5] += tb.z[l];
      count += 1.0;
      sum_ratio += ratio[l];
      max_ratio = std::max(max_ratio, ratio[l]);
    }
  }
  load[3] += count;
  load[4] += sum_ratio;
  load[5] = max_ratio;
}

// Analytic walls: the two plates and the cylinder, each with its own Mindlin history.
// The spheres of this thread's share are tested (most touch no wall), the contacts
// listed, then evaluated kLanes at a time in list order.
template <bool Single>
void Engine::wall_forces(int t, double* buf, double* load, const StepState& st) {
  const Mould& mo = st.mo;
  const double dt = cfg_.dt, mu_w = cfg_.material.wall_friction;
  const V3 axis{st.axis[0], st.axis[1], st.axis[2]}, pivot{st.pivot[0], st.pivot[1], st.pivot[2]};
  const V3 omega_m{st.omega[0], st.omega[1], st.omega[2]};
  const std::uint8_t enabled = std::uint8_t((mo.bottom ? 1 : 0) | (mo.top ? 2 : 0) | (mo.cylinder ? 4 : 0));
  const std::size_t ns = spheres();
  std::vector<WallHit>& hits = whits_[std::size_t(t)];
  if (hits.size() < 3 * ns) hits.resize(3 * ns);
  WallHit* const hit = hits.data();
  std::size_t nh = 0;
  // n from wall to particle; arm = contact point − sphere centre; vw the wall's velocity there
  auto add = [&](std::uint32_t s, int k, bool had, V3 n, double delta, V3 arm, V3 vw) {
    hit[nh++] = {s, std::uint32_t(k), had, {n.x, n.y, n.z}, delta, {arm.x, arm.y, arm.z}, {vw.x, vw.y, vw.z}};
  };
#pragma omp for schedule(static) nowait
  for (std::size_t s = 0; s < ns; ++s) {
    const SphHot& x = sph_[s];
    const double r = x.r;
    const std::uint8_t was = wtouch_[s];
    std::uint8_t now = 0;
    if (mo.bottom) {
      const double delta = r - (x.z - mo.z_bottom);
      if (delta > 0) {
        add(std::uint32_t(s), 0, was & 1, {0, 0, 1}, delta, {0, 0, mo.z_bottom - x.z}, {0, 0, mo.v_bottom});
        now |= 1;
      }
    }
    if (mo.top) {
      const double delta = r - (mo.z_top - x.z);
      if (delta > 0) {
        add(std::uint32_t(s), 1, was & 2, {0, 0, -1}, delta, {0, 0, mo.z_top - x.z}, {0, 0, mo.v_top});
        now |= 2;
      }
    }
    if (mo.cylinder) {
      const V3 rel = V3{x.x, x.y, x.z} - pivot;
      const V3 radial = rel - dot(rel, axis) * axis;
      const double rr2 = dot(radial, radial), gap = mo.radius - r;
      // cheap rejection well inside the wall; the exact test below decides otherwise
      if (gap <= 0 || rr2 > gap * gap * (1.0 - 1e-9)) {
        const double rr = std::sqrt(rr2);
        const double delta = rr + r - mo.radius;
        if (delta > 0 && rr > 0) {
          const V3 u = (1.0 / rr) * radial;
          const V3 c = V3{x.x, x.y, x.z} + r * u;
          add(std::uint32_t(s), 2, was & 4, (-1.0) * u, delta, r * u, cross(omega_m, c - pivot));
          now |= 4;
        }
      }
    }
    if (now != (was & enabled)) wtouch_[s] = std::uint8_t((was & ~enabled) | now);
  }
  const BodyHot* const bh = bhot_.data();
  const SphAux* const aux = aux_.data();
  const WallConst* const wc = wconst_.data();
  for (std::size_t i = 0; i < nh; i += kLanes) {
    const std::size_t m = std::min<std::size_t>(kLanes, nh - i);
    const WallHit* h[kLanes];
    std::size_t S[kLanes], B[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      h[l] = hit + i + std::min<std::size_t>(std::size_t(l), m - 1);
      S[l] = h[l]->s;
      B[l] = Single ? S[l] : aux[S[l]].body;
    }
    const V3L n{lanes([&](int l) { return h[l]->n[0]; }), lanes([&](int l) { return h[l]->n[1]; }),
                lanes([&](int l) { return h[l]->n[2]; })};
    V3L arm{lanes([&](int l) { return h[l]->arm[0]; }), lanes([&](int l) { return h[l]->arm[1]; }),
            lanes([&](int l) { return h[l]->arm[2]; })};
    if (!Single)
      arm = arm + V3L{lanes([&](int l) { return aux[S[l]].ox; }), lanes([&](int l) { return aux[S[l]].oy; }),
                      lanes([&](int l) { return aux[S[l]].oz; })};
    const V3L w{lanes([&](int l) { return bh[B[l]].w[0]; }), lanes([&](int l) { return bh[B[l]].w[1]; }),
                lanes([&](int l) { return bh[B[l]].w[2]; })};
    const V3L vr = V3L{lanes([&](int l) { return bh[B[l]].v[0] - h[l]->vw[0]; }),
                       lanes([&](int l) { return bh[B[l]].v[1] - h[l]->vw[1]; }),
                       lanes([&](int l) { return bh[B[l]].v[2] - h[l]->vw[2]; })} +
                   cross(w, arm);  // particle relative to the wall
    const V3L h0{lanes([&](int l) { return h[l]->had ? wall_hist_[S[l]][3 * h[l]->k] : 0.0; }),
                 lanes([&](int l) { return h[l]->had ? wall_hist_[S[l]][3 * h[l]->k + 1] : 0.0; }),
                 lanes([&](int l) { return h[l]->had ? wall_hist_[S[l]][3 * h[l]->k + 2] : 0.0; })};
    V3L ht, ft;
    const VD fn = lane_contact(n, lanes([&](int l) { return h[l]->delta; }), vr, lanes([&](int l) { return wc[S[l]].kn; }),
                               lanes([&](int l) { return wc[S[l]].dn; }), lanes([&](int l) { return wc[S[l]].kt; }),
                               lanes([&](int l) { return wc[S[l]].dt; }), h0, mu_w, dt, ht, ft);
    const V3L f = fn * n + ft;
    const V3L tq = cross(arm, f);
    for (std::size_t l = 0; l < m; ++l) {
      double* hh = wall_hist_[S[l]].data() + 3 * h[l]->k;
      hh[0] = ht.x[l]; hh[1] = ht.y[l]; hh[2] = ht.z[l];
      double* bb = buf + B[l] * kBuf;
      bb[0] += f.x[l]; bb[1] += f.y[l]; bb[2] += f.z[l]; bb[3] += tq.x[l]; bb[4] += tq.y[l]; bb[5] += tq.z[l];
      load[h[l]->k] += fn[l];
    }
  }
}

bool Engine::solve_lubrication(int thread) {
  // The FAM damping time m/c falls to ~1e-8 s ≪ dt, so the drag is integrated implicitly:
  //   (M/dt + Σ_p J_pᵀ C_p J_p) u = (M/dt) u*,
  // u = (v, ω) of every body, u* the velocities after the contact kick, J_p the relative
  // velocity of pair p at its mid-gap point and C_p = c_n n nᵀ + c_t (1 − n nᵀ). For an
  // isolated pair this gives v/(1 + c dt/m*): the explicit −c v when c dt ≪ m*, and at
  // most the arrest of the relative motion when c dt ≫ m*, so no cap on c is needed.
  // The coefficients depend on the gaps only (mean-field shear rate) or are frozen at u*,
  // so the system is linear and SPD: Jacobi-preconditioned conjugate gradients, warm
  // started at u*, to a relative residual `lubrication_tolerance`. Every thread assembles
  // the pairs of its own chunk and applies them into its own accumulator; sums are
  // combined in thread order, so the result depends only on the thread count.
  const auto& law = cfg_.lubrication;
  const double dt = cfg_.dt;
  const double sigma = cfg_.lubrication_pressure;
  const double range = 2.0 * law.h_max;
  const int nt = cfg_.threads;
  const std::size_t nb = bodies(), nd = 6 * nb;
  const bool mean_field = law.shear_rate > 0 && law.model == LubricationModel::fam;
  const FamState fam = mean_field ? fam_state(law, law.shear_rate, sigma) : FamState{};

  // the half kick before this ran without a barrier; the velocities of other threads'
  // bodies are read only by the velocity-dependent law
  if (!mean_field) {
#pragma omp barrier
  }
  // 1. active pairs of this thread's chunk
  auto& act = lub_[std::size_t(thread)];
  act.clear();
  const std::size_t p0 = chunk_[std::size_t(thread)], p1 = chunk_[std::size_t(thread) + 1];
  for (std::size_t k = p0; k < p1; ++k) {
    const Pair& p = pairs_[k];
    const std::size_t a = p.a, b = p.b;
    const V3 d{sx_[b] - sx_[a], sy_[b] - sy_[a], sz_[b] - sz_[a]};
    const double d2 = dot(d, d);
    const double ra = rad_[a], rb = rad_[b], lim = ra + rb + range;
    if (d2 >= lim * lim) continue;
    const double dist = std::sqrt(d2);
    const V3 n = (1.0 / dist) * d;
    const double gap = dist - ra - rb;
    const std::size_t A = sbody_[a], B = sbody_[b];
    const V3 c = V3{sx_[a], sy_[a], sz_[a]} + (ra + 0.5 * gap) * n;
    const V3 ca = c - V3{px_[A], py_[A], pz_[A]}, cb = c - V3{px_[B], py_[B], pz_[B]};
    const double reff = ra * rb / (ra + rb);
    PairMobility mob;
    if (mean_field) {
      mob = lubrication_mobility(law, reff, gap, fam);
    } else {
      const V3 va = V3{vx_[A], vy_[A], vz_[A]} + cross(V3{wx_[A], wy_[A], wz_[A]}, ca);
      const V3 vb = V3{vx_[B], vy_[B], vz_[B]} + cross(V3{wx_[B], wy_[B], wz_[B]}, cb);
      const V3 vr = vb - va;
      const double vn = dot(vr, n);
      const V3 vt = vr - vn * n;
      mob = lubrication_mobility(law, reff, gap, std::fabs(vn), std::sqrt(dot(vt, vt)), sigma);
    }
    if (!mob.active) continue;
    const double cmax = 1e12;
    const double cn = std::isfinite(mob.inv_cn) ? (mob.inv_cn > 1.0 / cmax ? 1.0 / mob.inv_cn : cmax) : 0.0;
    const double ct = std::isfinite(mob.inv_ct) ? (mob.inv_ct > 1.0 / cmax ? 1.0 / mob.inv_ct : cmax) : 0.0;
    if (cn == 0 && ct == 0) continue;
    // Relative rotation shears the FAM bridge too (not in Eqs 3.17–3.18, which act at
    // one point): a film of radius a, a² = 2 R_eff h, resists with torque c_t a² Δω.
    const double heff = std::max(gap, 2.0 * law.roughness);
    const double cr = law.rolling ? ct * 2.0 * reff * heff : 0.0;
    act.push_back({std::uint32_t(A), std::uint32_t(B), {n.x, n.y, n.z}, {ca.x, ca.y, ca.z}, {cb.x, cb.y, cb.z}, cn, ct, cr});
  }
  double* buf = cg_buf_.data() + std::size_t(thread) * nd;
  double* red = cg_red_.data() + std::size_t(thread) * kRed;
  auto reduce = [&](int k) {  // identical on every thread: sum of the partials in thread order
    double s = 0;
    for (int u = 0; u < nt; ++u) s += cg_red_[std::size_t(u) * kRed + std::size_t(k)];
    return s;
  };
  auto inertia = [&](std::size_t i, V3 w) {  // world inertia: I_t ω + (I_a − I_t)(a·ω) a
    const V3 a{cg_axis_[3 * i], cg_axis_[3 * i + 1], cg_axis_[3 * i + 2]};
    return i_trans_[i] * w + ((i_axial_[i] - i_trans_[i]) * dot(a, w)) * a;
  };
  // Pair part of the operator on u, into this thread's accumulator.
  auto apply_pairs = [&](const std::vector<double>& u) {
    std::fill(buf, buf + nd, 0.0);
    for (const auto& q : act) {
      const double* ua = &u[6 * q.A];
      const double* ub = &u[6 * q.B];
      const V3 n{q.n[0], q.n[1], q.n[2]}, ca{q.ca[0], q.ca[1], q.ca[2]}, cb{q.cb[0], q.cb[1], q.cb[2]};
      const V3 wa{ua[3], ua[4], ua[5]}, wb{ub[3], ub[4], ub[5]};
      const V3 vr = (V3{ub[0], ub[1], ub[2]} + cross(wb, cb)) - (V3{ua[0], ua[1], ua[2]} + cross(wa, ca));
      const double vn = dot(vr, n);
      const V3 f = (q.cn * vn) * n + q.ct * (vr - vn * n);  // C vr, drag on B is −f
      const V3 dw = q.cr * (wb - wa);                        // rolling/twisting
      const V3 tb = cross(cb, f) + dw, ta = cross(ca, f) + dw;
      double* oa = buf + 6 * q.A;
      double* ob = buf + 6 * q.B;
      oa[0] -= f.x; oa[1] -= f.y; oa[2] -= f.z; oa[3] -= ta.x; oa[4] -= ta.y; oa[5] -= ta.z;
      ob[0] += f.x; ob[1] += f.y; ob[2] += f.z; ob[3] += tb.x; ob[4] += tb.y; ob[5] += tb.z;
    }
  };
  // out_i = (M/dt) u_i + Σ_threads buf_i  (after a barrier)
  auto body_apply = [&](std::size_t i, const double* ui, double* o) {
    const double m = mass_[i] / dt;
    o[0] = m * ui[0]; o[1] = m * ui[1]; o[2] = m * ui[2];
    const V3 iw = inertia(i, {ui[3], ui[4], ui[5]});
    o[3] = iw.x / dt; o[4] = iw.y / dt; o[5] = iw.z / dt;
  };

  // (A u)_i after apply_pairs(u) and a barrier: the body's own term plus every thread's pairs
  auto operator_row = [&](std::size_t i, const std::vector<double>& u, double* out) {
    body_apply(i, &u[6 * i], out);
    for (std::size_t k = 0; k < 6; ++k)
      for (int t = 0; t < nt; ++t) out[k] += cg_buf_[std::size_t(t) * nd + 6 * i + k];
  };
  auto precondition = [&](std::size_t i) {  // z_i = P_i⁻¹ r_i
    const Eigen::Map<const Eigen::Matrix<double, 6, 6>> pinv(cg_pinv_.data() + i * 36);
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> r(&cg_r_[6 * i]);
    Eigen::Map<Eigen::Matrix<double, 6, 1>> z(&cg_z_[6 * i]);
    z.noalias() = pinv * r;
  };

  // 2. block-Jacobi preconditioner: the 6×6 diagonal block of every body, J_Aᵀ C J_A
  // with J_A = [−1, [c_A]×] (the body's share of the relative velocity), plus the
  // rolling term and M/dt; accumulated per thread from this thread's pairs.
  // The preconditioner only has to be SPD and close: it is refactored every 32 steps
  // and after every list rebuild (the pairs and the body order change there).
  const bool refactor = !pinv_valid_ || rebuilds_ != pinv_rebuild_ || steps_ >= pinv_step_ + 32;
  double* blk = cg_blk_.data() + std::size_t(thread) * nb * 36;
  if (refactor) std::fill(blk, blk + nb * 36, 0.0);
  for (const auto& q : act) {
    if (!refactor) break;
    Eigen::Matrix3d c = q.ct * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d n(q.n[0], q.n[1], q.n[2]);
    c += (q.cn - q.ct) * n * n.transpose();
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t body = side == 0 ? q.A : q.B;
      const double* arm = side == 0 ? q.ca : q.cb;
      Eigen::Matrix3d x;  // [arm]×
      x << 0, -arm[2], arm[1], arm[2], 0, -arm[0], -arm[1], arm[0], 0;
      Eigen::Map<Eigen::Matrix<double, 6, 6>> b(blk + std::size_t(body) * 36);
      // J = [s·1, −s·[arm]×] with s = −1 for A, +1 for B; the sign cancels in JᵀCJ
      b.topLeftCorner<3, 3>() += c;
      b.topRightCorner<3, 3>() -= c * x;
      b.bottomLeftCorner<3, 3>() += x * c;
      b.bottomRightCorner<3, 3>() -= x * c * x;
      b.bottomRightCorner<3, 3>().diagonal().array() += q.cr;
    }
  }
  red[kRedActive] = double(act.size());
  red[kRedF] = 0;
#pragma omp barrier
  const std::size_t active_total = std::size_t(reduce(kRedActive));
  if (active_total == 0) {
#pragma omp single
    lubricated_count_ = 0;
    return true;
  }
  // 3. x = u*, b = (M/dt) u*, diag; axis per body
#pragma omp for schedule(static)
  for (std::size_t i = 0; i < nb; ++i) {
    const V3 a = rotate(q0_[i], q1_[i], q2_[i], q3_[i], {0, 0, 1});
    cg_axis_[3 * i] = a.x; cg_axis_[3 * i + 1] = a.y; cg_axis_[3 * i + 2] = a.z;
    // b = (M/dt) u*; warm start at the velocities before this step's two half kicks,
    // x0 = u* − dt M⁻¹F (the previous solution, as both half kicks use the same F):
    // then r0 = F − C x0 is the force imbalance, and the tolerance is taken relative to
    // the kick's force |F| rather than to |C u*|, which would leave a creep set by the
    // tolerance instead of by the drag when c dt ≫ m.
    double us[6] = {vx_[i], vy_[i], vz_[i], wx_[i], wy_[i], wz_[i]};
    body_apply(i, us, &cg_b_[6 * i]);
    double* xi = &cg_x_[6 * i];
    const double im = inv_mass_[i];
    xi[0] = us[0] - dt * fx_[i] * im; xi[1] = us[1] - dt * fy_[i] * im; xi[2] = us[2] - dt * fz_[i] * im;
    {
      // ω0 = I⁻¹ (L* − dt τ)
      const V3 l0{lx_[i] - dt * tx_[i], ly_[i] - dt * ty_[i], lz_[i] - dt * tz_[i]};
      const double it = i_trans_[i], ia = i_axial_[i];
      const V3 w0 = (1.0 / it) * l0 + ((1.0 / ia - 1.0 / it) * dot(a, l0)) * a;
      xi[3] = w0.x; xi[4] = w0.y; xi[5] = w0.z;
    }
    red[kRedF] += fx_[i] * fx_[i] + fy_[i] * fy_[i] + fz_[i] * fz_[i] + tx_[i] * tx_[i] + ty_[i] * ty_[i] + tz_[i] * tz_[i];
    if (!refactor) continue;
    Eigen::Matrix<double, 6, 6> b = Eigen::Matrix<double, 6, 6>::Zero();
    for (int u = 0; u < nt; ++u) b += Eigen::Map<const Eigen::Matrix<double, 6, 6>>(cg_blk_.data() + (std::size_t(u) * nb + i) * 36);
    b.topLeftCorner<3, 3>().diagonal().array() += mass_[i] / dt;
    const Eigen::Vector3d ax(a.x, a.y, a.z);
    b.bottomRightCorner<3, 3>() += (i_trans_[i] * Eigen::Matrix3d::Identity() + (i_axial_[i] - i_trans_[i]) * ax * ax.transpose()) / dt;
    Eigen::Map<Eigen::Matrix<double, 6, 6>> pinv(cg_pinv_.data() + i * 36);
    pinv = b.llt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  }  // implicit barrier
  // Coarse correction (two-level additive preconditioner P⁻¹ = B⁻¹ + Z A_c⁻¹ Zᵀ): Z spans
  // the six rigid motions of the whole specimen, which the pair drag cannot resist (no
  // relative velocity anywhere) and block-Jacobi scales by ~1/c instead of dt/m — the
  // slowest modes once c dt ≫ m. With the origin at the centre of mass, A_c = Zᵀ(M/dt)Z
  // is diag(M_tot, I_tot)/dt; like the blocks it is refreshed with the preconditioner
  // (a slightly stale A_c is still SPD, so still a valid preconditioner).
  if (refactor) {
#pragma omp single
    {
      double c[3] = {0, 0, 0}, mt = 0;
      for (std::size_t i = 0; i < nb; ++i) {
        c[0] += mass_[i] * px_[i]; c[1] += mass_[i] * py_[i]; c[2] += mass_[i] * pz_[i];
        mt += mass_[i];
      }
      for (double& v : c) v /= mt;
      Eigen::Matrix3d it = Eigen::Matrix3d::Zero();
      for (std::size_t i = 0; i < nb; ++i) {
        const Eigen::Vector3d d(px_[i] - c[0], py_[i] - c[1], pz_[i] - c[2]);
        const Eigen::Vector3d ax(cg_axis_[3 * i], cg_axis_[3 * i + 1], cg_axis_[3 * i + 2]);
        it += i_trans_[i] * Eigen::Matrix3d::Identity() + (i_axial_[i] - i_trans_[i]) * ax * ax.transpose();
        it += mass_[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
      Eigen::Map<Eigen::Matrix3d> iinv(coarse_iinv_);
      iinv = it.inverse();
      for (int k = 0; k < 3; ++k) coarse_com_[k] = c[k];
      coarse_mtot_ = mt;
    }  // implicit barrier
  }
  const double com[3] = {coarse_com_[0], coarse_com_[1], coarse_com_[2]}, m_tot = coarse_mtot_;
  const Eigen::Map<const Eigen::Matrix3d> i_tot_inv(coarse_iinv_);
  auto coarse_gather = [&](std::size_t i) {  // this body's share of Zᵀ r into red[4..9]
    const double* ri = &cg_r_[6 * i];
    const V3 d{px_[i] - com[0], py_[i] - com[1], pz_[i] - com[2]};
    const V3 t = cross(d, V3{ri[0], ri[1], ri[2]});
    double* z = red + kRedZr;
    z[0] += ri[0]; z[1] += ri[1]; z[2] += ri[2];
    z[3] += t.x + ri[3]; z[4] += t.y + ri[4]; z[5] += t.z + ri[5];
  };
  V3 y_t{0, 0, 0}, y_r{0, 0, 0};
  auto coarse_solve = [&] {  // y = A_c⁻¹ Zᵀ r (after a barrier)
    y_t = (dt / m_tot) * V3{reduce(kRedZr), reduce(kRedZr + 1), reduce(kRedZr + 2)};
    const Eigen::Vector3d yr =
        dt * (i_tot_inv * Eigen::Vector3d(reduce(kRedZr + 3), reduce(kRedZr + 4), reduce(kRedZr + 5)));
    y_r = {yr[0], yr[1], yr[2]};
  };
  auto coarse_add = [&](std::size_t i) {  // z_i += (Z y)_i
    const V3 d{px_[i] - com[0], py_[i] - com[1], pz_[i] - com[2]};
    const V3 v = y_t + cross(y_r, d);
    double* zi = &cg_z_[6 * i];
    zi[0] += v.x; zi[1] += v.y; zi[2] += v.z; zi[3] += y_r.x; zi[4] += y_r.y; zi[5] += y_r.z;
  };
  auto zero_coarse = [&] { for (int k = kRedZr; k < kRedZr + 6; ++k) red[k] = 0; };

  // 4. r = b − A x, z = P⁻¹ r, p = z
  apply_pairs(cg_x_);
  red[kRedRZ] = red[kRedRR] = 0;
  zero_coarse();
#pragma omp barrier
#pragma omp for schedule(static)
  for (std::size_t i = 0; i < nb; ++i) {
    double ax[6];
    operator_row(i, cg_x_, ax);
    for (std::size_t k = 0; k < 6; ++k) {
      const std::size_t j = 6 * i + k;
      cg_r_[j] = cg_b_[j] - ax[k];
      red[kRedRR] += cg_r_[j] * cg_r_[j];
    }
    coarse_gather(i);
  }  // implicit barrier
  coarse_solve();
#pragma omp for schedule(static)
  for (std::size_t i = 0; i < nb; ++i) {
    precondition(i);
    coarse_add(i);
    for (std::size_t k = 0; k < 6; ++k) {
      const std::size_t j = 6 * i + k;
      cg_p_[j] = cg_z_[j];
      red[kRedRZ] += cg_r_[j] * cg_z_[j];
    }
  }
  double rz = reduce(kRedRZ), rr = reduce(kRedRR);
  // ‖r‖ ≤ tol (‖F‖ + tol ‖r0‖): relative to the kick's forces, or, without forces (a
  // free decay), tol² of the first residual
  const double tol = cfg_.lubrication_tolerance;
  const double tol2 = tol * tol * (reduce(kRedF) + tol * tol * rr);
  int it = 0;
  // Barriers: the loops' implicit ones only, plus one after apply_pairs. Each slot of red
  // is cleared by its thread after the barrier that follows every thread's last read of it.
  while (it < cfg_.lubrication_max_iterations && rr > tol2 && rr > 0) {
    // ap = A p, kept in the accumulators; pAp (p is complete: the last loop's barrier)
    apply_pairs(cg_p_);
    red[kRedPAP] = 0;
#pragma omp barrier
    // cg_z_ temporarily holds A p
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < nb; ++i) {
      operator_row(i, cg_p_, &cg_z_[6 * i]);
      for (std::size_t k = 0; k < 6; ++k) red[kRedPAP] += cg_p_[6 * i + k] * cg_z_[6 * i + k];
    }
    const double pap = reduce(kRedPAP);
    if (!(pap > 0)) break;
    const double alpha = rz / pap;
    red[kRedRR] = 0;
    zero_coarse();
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < nb; ++i) {
      for (std::size_t j = 6 * i; j < 6 * i + 6; ++j) {
        cg_x_[j] += alpha * cg_p_[j];
        cg_r_[j] -= alpha * cg_z_[j];
        red[kRedRR] += cg_r_[j] * cg_r_[j];
      }
      coarse_gather(i);
    }  // implicit barrier
    coarse_solve();
    red[kRedRZ] = 0;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < nb; ++i) {
      precondition(i);
      coarse_add(i);
      for (std::size_t j = 6 * i; j < 6 * i + 6; ++j) red[kRedRZ] += cg_r_[j] * cg_z_[j];
    }
    const double rz_new = reduce(kRedRZ);
    rr = reduce(kRedRR);
    const double beta = rz_new / rz;
    rz = rz_new;
#pragma omp for schedule(static)
    for (std::size_t j = 0; j < nd; ++j) cg_p_[j] = cg_z_[j] + beta * cg_p_[j];
    ++it;
  }
  // 5. velocities and angular momenta from the solution (each thread its own bodies: the
  // same static partition wrote their x)
  red[kRedBad] = 0;
#pragma omp for schedule(static)
  for (std::size_t i = 0; i < nb; ++i) {
    const double* xi = &cg_x_[6 * i];
    if (!std::isfinite(xi[0]) || !std::isfinite(xi[1]) || !std::isfinite(xi[2]) || !std::isfinite(xi[3]) ||
        !std::isfinite(xi[4]) || !std::isfinite(xi[5]))
      red[kRedBad] = 1;
    vx_[i] = xi[0]; vy_[i] = xi[1]; vz_[i] = xi[2];
    const V3 l = inertia(i, {xi[3], xi[4], xi[5]});
    lx_[i] = l.x; ly_[i] = l.y; lz_[i] = l.z;
    update_omega(i);
  }
  const bool finite = reduce(kRedBad) == 0;
#pragma omp single nowait
  {
    cg_iterations_ += std::size_t(it);
    lubricated_count_ = active_total;
    if (refactor) {
      pinv_valid_ = true;
      pinv_rebuild_ = rebuilds_;
      pinv_step_ = steps_;
    }
  }
  return finite;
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
  for (const auto& p : pairs_) {
    const double dx = sx_[p.b] - sx_[p.a], dy = sy_[p.b] - sy_[p.a], dz = sz_[p.b] - sz_[p.a];
    const double rs = rad_[p.a] + rad_[p.b];
    const double delta = rs - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (delta > 0) e.elastic += 0.4 * (4.0 / 3.0 * e_star * std::sqrt(rad_[p.a] * rad_[p.b] / rs)) * std::pow(delta, 2.5);
  }
  const V3 axis{mould_.axis[0], mould_.axis[1], mould_.axis[2]};
  const V3 pivot{mould_.pivot[0], mould_.pivot[1], mould_.pivot[2]};
  for (std::size_t s = 0; s < spheres(); ++s) {
    const double r = rad_[s];
    const double kn = 4.0 / 3.0 * e_star * std::sqrt(r);
    auto add = [&](double delta) {
      if (delta > 0) e.elastic += 0.4 * kn * std::pow(delta, 2.5);
    };
    if (mould_.bottom) add(r - (sz_[s] - mould_.z_bottom));
    if (mould_.top) add(r - (mould_.z_top - sz_[s]));
    if (mould_.cylinder) {
      const V3 rel = V3{sx_[s], sy_[s], sz_[s]} - pivot;
      const V3 radial = rel - dot(rel, axis) * axis;
      add(std::sqrt(dot(radial, radial)) + r - mould_.radius);
    }
  }
  return e;
}

void Engine::check_health(double vmax) const {
  const V3 axis{mould_.axis[0], mould_.axis[1], mould_.axis[2]};
  const V3 pivot{mould_.pivot[0], mould_.pivot[1], mould_.pivot[2]};
  for (std::size_t s = 0; s < spheres(); ++s) {
    const V3 x{sx_[s], sy_[s], sz_[s]};
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
      throw NumericalError(fmt::format("DEM: particle {} has a non-finite position after {} steps (diverged)",
                                       id_[sbody_[s]], steps_));
    const double r = rad_[s];
    bool out = false;
    if (mould_.cylinder) {
      const V3 rel = x - pivot;
      const V3 radial = rel - dot(rel, axis) * axis;
      out = out || std::sqrt(dot(radial, radial)) > mould_.radius + r;
    }
    if (mould_.bottom) out = out || x.z < mould_.z_bottom - r;
    if (mould_.top) out = out || x.z > mould_.z_top + r;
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
