#include "walls.hpp"

#include <algorithm>
#include <cmath>

namespace mix::dem::detail {

void MouldWalls::add_sphere() {
  hist_.push_back({});
  touched_.push_back(0);
}

void MouldWalls::permute(const std::vector<std::uint32_t>& order) {
  auto permute_s = [&](auto& v) {
    auto old = v;
    for (std::size_t s = 0; s < order.size(); ++s) v[s] = old[order[s]];
  };
  permute_s(hist_);
  permute_s(touched_);
}

void MouldWalls::refresh_constants(const double* radius, const std::uint32_t* body, const double* body_mass,
                                   std::size_t ns, const Material& m, double damping) {
  force_.assign(6 * ns, 0.0);
  load_.assign(3 * ns, 0.0);
  const double e_star = effective_youngs(m), g_star = effective_shear(m), cd = damping;
  constants_.resize(ns);
  for (std::size_t s = 0; s < ns; ++s)
    constants_[s] = WallLaw::constants(std::sqrt(radius[s]), body_mass[body[s]], e_star, g_star, cd);
  key_[0] = e_star;
  key_[1] = g_star;
  key_[2] = cd;
}

bool MouldWalls::constants_stale(const Material& m, double damping) const {
  return effective_youngs(m) != key_[0] || effective_shear(m) != key_[1] || damping != key_[2];
}

// The spheres of this thread's share are tested (most touch no wall), the contacts
// listed, then evaluated kLanes at a time in list order.
template <bool Single>
void MouldWalls::forces(int t, const SphHot* sph, const SphAux* aux, const BodyHot* bh, std::size_t ns, double dt,
                        double mu_w, const Mould& mo) {
  const V3 axis{mo.axis[0], mo.axis[1], mo.axis[2]}, pivot{mo.pivot[0], mo.pivot[1], mo.pivot[2]};
  const V3 omega_m{mo.omega[0], mo.omega[1], mo.omega[2]};
  const std::uint8_t enabled = std::uint8_t((mo.bottom ? 1 : 0) | (mo.top ? 2 : 0) | (mo.cylinder ? 4 : 0));
  std::vector<WallHit>& hits = hits_[std::size_t(t)];
  if (hits.size() < 3 * ns) hits.resize(3 * ns);
  WallHit* const hit = hits.data();
  std::size_t nh = 0;
  // n from wall to particle; arm = contact point − sphere centre; vw the wall's velocity there
  auto add = [&](std::uint32_t s, int k, bool had, V3 n, double delta, V3 arm, V3 vw) {
    hit[nh++] = {s, std::uint32_t(k), had, {n.x, n.y, n.z}, delta, {arm.x, arm.y, arm.z}, {vw.x, vw.y, vw.z}};
  };
#pragma omp for schedule(static) nowait
  for (std::size_t s = 0; s < ns; ++s) {
    const SphHot& x = sph[s];
    const double r = x.r;
    const std::uint8_t was = touched_[s];
    std::uint8_t now = 0;
    for (int k = 0; k < 6; ++k) force_[6 * s + std::size_t(k)] = 0.0;
    for (int k = 0; k < 3; ++k) load_[3 * s + std::size_t(k)] = 0.0;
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
    if (now != (was & enabled)) touched_[s] = std::uint8_t((was & ~enabled) | now);
  }
  const ContactConstants* const wc = constants_.data();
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
    const V3L h0{lanes([&](int l) { return h[l]->had ? hist_[S[l]][3 * h[l]->k] : 0.0; }),
                 lanes([&](int l) { return h[l]->had ? hist_[S[l]][3 * h[l]->k + 1] : 0.0; }),
                 lanes([&](int l) { return h[l]->had ? hist_[S[l]][3 * h[l]->k + 2] : 0.0; })};
    V3L ht, ft;
    const VD fn = WallLaw::evaluate(n, lanes([&](int l) { return h[l]->delta; }), vr,
                                    lanes([&](int l) { return wc[S[l]].kn; }), lanes([&](int l) { return wc[S[l]].dn; }),
                                    lanes([&](int l) { return wc[S[l]].kt; }), lanes([&](int l) { return wc[S[l]].dt; }),
                                    h0, mu_w, dt, ht, ft);
    const V3L f = fn * n + ft;
    const V3L tq = cross(arm, f);
    for (std::size_t l = 0; l < m; ++l) {
      double* hh = hist_[S[l]].data() + 3 * h[l]->k;
      hh[0] = ht.x[l]; hh[1] = ht.y[l]; hh[2] = ht.z[l];
      double* bb = &force_[6 * S[l]];
      bb[0] += f.x[l]; bb[1] += f.y[l]; bb[2] += f.z[l]; bb[3] += tq.x[l]; bb[4] += tq.y[l]; bb[5] += tq.z[l];
      load_[3 * S[l] + h[l]->k] = fn[l];
    }
  }
}

template void MouldWalls::forces<true>(int, const SphHot*, const SphAux*, const BodyHot*, std::size_t, double, double,
                                       const Mould&);
template void MouldWalls::forces<false>(int, const SphHot*, const SphAux*, const BodyHot*, std::size_t, double, double,
                                        const Mould&);

WallLoads MouldWalls::loads(std::size_t ns) const {
  WallLoads w;
  for (std::size_t s = 0; s < ns; ++s) {
    w.bottom += load_[3 * s];
    w.top += load_[3 * s + 1];
    w.cylinder_radial += load_[3 * s + 2];
  }
  return w;
}

void MouldWalls::add_elastic_energy(const double* x, const double* y, const double* z, const double* radius,
                                    std::size_t ns, double e_star, double& e) const {
  const V3 axis{mould.axis[0], mould.axis[1], mould.axis[2]};
  const V3 pivot{mould.pivot[0], mould.pivot[1], mould.pivot[2]};
  for (std::size_t s = 0; s < ns; ++s) {
    const double r = radius[s];
    const double kn = 4.0 / 3.0 * e_star * std::sqrt(r);
    auto add = [&](double delta) {
      if (delta > 0) e += 0.4 * kn * std::pow(delta, 2.5);
    };
    if (mould.bottom) add(r - (z[s] - mould.z_bottom));
    if (mould.top) add(r - (mould.z_top - z[s]));
    if (mould.cylinder) {
      const V3 rel = V3{x[s], y[s], z[s]} - pivot;
      const V3 radial = rel - dot(rel, axis) * axis;
      add(std::sqrt(dot(radial, radial)) + r - mould.radius);
    }
  }
}

bool MouldWalls::outside(V3 x, double r) const {
  bool out = false;
  if (mould.cylinder) {
    const V3 axis{mould.axis[0], mould.axis[1], mould.axis[2]};
    const V3 pivot{mould.pivot[0], mould.pivot[1], mould.pivot[2]};
    const V3 rel = x - pivot;
    const V3 radial = rel - dot(rel, axis) * axis;
    out = out || std::sqrt(dot(radial, radial)) > mould.radius + r;
  }
  if (mould.bottom) out = out || x.z < mould.z_bottom - r;
  if (mould.top) out = out || x.z > mould.z_top + r;
  return out;
}

}  // namespace mix::dem::detail
