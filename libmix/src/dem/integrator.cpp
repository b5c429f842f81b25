// The velocity-Verlet integrator of the DEM engine (Eqs 3.5–3.6): half kick, implicit
// FAM drag, drift, neighbour-list check, contact and wall forces, reduction, half kick;
// and the particle–particle contact loop of the pair species.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine.hpp"
#include "mix/error.hpp"
#include "vec.hpp"

namespace mix::dem {

using namespace detail;

// entries of a body's pairs gathered at a time in its force sum
constexpr std::uint32_t kBodyRun = 64;

// Shared by the threads of one step.
struct Engine::StepState {
  Mould mo;
  bool failed = false;
  // a failed list build: its own flag, since st.failed is read by threads that may still
  // be entering the build (a late thread reading failed = true would skip the build's
  // barriers and the team would hang)
  bool list_failed = false;
  std::string error;
  bool stopped() const { return failed || list_failed; }  // after the list build's barriers
};

void Engine::run(std::size_t steps) {
  const std::size_t nb = bodies();
  if (nb == 0) return;
  const int nt = cfg_.threads;
  if (tmax_.size() != std::size_t(nt) * kLoad) tmax_.assign(std::size_t(nt) * kLoad, 0.0);
  if (need_rebuild_) rebuild();
  if (list_.chunk.size() != std::size_t(nt) + 1) {  // a new thread count: the work is shared anew
    list_.partition(nt);
    walls_.resize_threads(nt);
  }
  if (walls_.constants_stale(cfg_.material, damping_c_))
    walls_.refresh_constants(rad_.data(), sbody_.data(), mass_.data(), spheres(), cfg_.material, damping_c_);
  const bool lub = cfg_.lubrication.model != LubricationModel::none;
  if (lub) {  // work arrays of the implicit lubrication solve, sized outside the parallel region
    const std::size_t nd = 6 * nb;
    fam_.inc_count.resize(nb);
    fam_.cand.resize(std::size_t(nt));
    if (cfg_.lubrication_extrapolated_start && fam_.x_prev.size() != nd) {
      fam_.x_prev.assign(nd, 0.0);
      fam_.x_prev_valid = false;
    }
    for (auto* v : {&fam_.v.x, &fam_.v.r, &fam_.v.z, &fam_.v.p, &fam_.v.b}) v->resize(nd);
    if (fam_.pinv.size() != nb * 36) fam_.pinv_valid = false;
    fam_.pinv.resize(nb * 36);
    fam_.red.resize(std::size_t(nt) * kRed);
    fam_.block_red.resize(fam_.blocks(nb) * kRed);
    fam_.resize_pairs(list_.size());
  }

  for (std::size_t k = 0; k < steps; ++k) {
    Mould& mould = walls_.mould;
    mould.z_bottom += mould.v_bottom * cfg_.dt;
    mould.z_top += mould.v_top * cfg_.dt;
    StepState st;
    st.mo = mould;
    if (nt == 1) {
      step(0, st);  // the same code without a parallel region (orphaned worksharing)
    } else {
#pragma omp parallel num_threads(nt)
      step(omp_get_thread_num(), st);
    }
    if (st.stopped()) throw NumericalError(st.error);
    loads_ = walls_.loads(spheres());  // summed over the spheres in order: independent of the threads
    lubricated_last_ = lub ? lubricated_count_ : 0;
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
  const bool lub = cfg_.lubrication.model != LubricationModel::none;
  if (lub) {
    // lubrication (Eqs 3.17–3.18 or 3.3–3.4), backward Euler on the kicked velocities,
    // before the drift: the positions then move only with velocities the stiff FAM
    // drag has acted on (see solve_lubrication)
    solve_lubrication(t);  // its non-finite check after the barrier below
  }
  // drift; single-sphere bodies also place their sphere. Displacements since the list build.
  double maxd2 = 0.0;
  double *const sx = sx_.data(), *const sy = sy_.data(), *const sz = sz_.data();
  const double *const rx = list_.ref_x.data(), *const ry = list_.ref_y.data(), *const rz = list_.ref_z.data();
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
        const V3 ax = rotate(q0_[b], q1_[b], q2_[b], q3_[b], {0, 0, 1});
        ax_[b] = ax.x; ay_[b] = ax.y; az_[b] = ax.z;
      }
    }
    bhot[b] = {{vx[b], vy[b], vz[b]}, {wx[b], wy[b], wz[b]}};
    if (!single) {  // the body's spheres, by the thread that moved it (no barrier)
      for (std::size_t s = first_sphere_[b], s1 = s + nsph_[b]; s < s1; ++s) {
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
    } else {
      sx[b] = px[b]; sy[b] = py[b]; sz[b] = pz[b];
      sph[b] = {px[b], py[b], pz[b], rad_[b]};
      const double dx = px[b] - rx[b], dy = py[b] - ry[b], dz = pz[b] - rz[b];
      double d2 = dx * dx + dy * dy + dz * dz;
      if (!(d2 == d2)) d2 = std::numeric_limits<double>::infinity();
      maxd2 = maxd2 < d2 ? d2 : maxd2;
    }
  }
  tmax_[std::size_t(t) * kLoad] = maxd2;
#pragma omp barrier
  if (lub && lubrication_failed()) {  // every thread reads the same flags
#pragma omp single
    {
      st.failed = true;
      st.error = "DEM: the implicit lubrication solve diverged";
    }
  }
  {
    // every thread finds the same maximum, so all or none enter the single
    double m2 = 0.0;
    for (int u = 0; u < nt; ++u) m2 = std::max(m2, tmax_[std::size_t(u) * kLoad]);
    // (st.failed here was set, if at all, behind the lubrication check's barrier above)
    if (m2 > 0.25 * cfg_.skin * cfg_.skin && !st.failed) {
      // the list build: the team shares the pair search and the list's fill between
      // serial parts; each single ends in a barrier, so every thread reads the same
      // st.list_failed
      auto serial = [&st](auto&& part) {
#pragma omp single
        {
          if (!st.list_failed) try {
              part();
            } catch (const std::exception& e) {
              st.list_failed = true;
              st.error = e.what();
            }
        }
      };
      serial([this] { rebuild_prepare(); });
      if (!st.list_failed) list_.search();
      serial([this] { list_.merge(); });
      if (!st.list_failed) list_.fill();
      serial([this] { rebuild_finish(); });
    }
  }
  if (!st.stopped()) {
    // 3. contact forces, Eqs 3.1–3.2, kept per pair and per sphere (this thread's pair
    // chunk and sphere share)
    if (single) {
      pair_forces<true>(t);
      walls_.forces<true>(t, sph_.data(), aux_.data(), bhot_.data(), ns, dt, cfg_.material.wall_friction, st.mo);
    } else {
      pair_forces<false>(t);
      walls_.forces<false>(t, sph_.data(), aux_.data(), bhot_.data(), ns, dt, cfg_.material.wall_friction, st.mo);
    }
  }
#pragma omp barrier
  if (!st.stopped()) {
    // per body: gravity, then its pairs in ascending pair order, then its spheres' wall
    // forces — a fixed order, so the sums do not depend on the thread count; second half
    // kick. The end of the parallel region is the barrier.
    const double* const mass = mass_.data();
    const std::uint32_t *const bstart = list_.body_start.data(), *const bentry = list_.body_entry.data();
    const std::uint8_t* const touch = list_.touch.data();
    const double* const pf = list_.force.data();
    // the pair's b: +f and its torque q[6..8]; its a: −f and −q[3..5]. Branch-free on
    // the side: x + (−y) is x − y exactly.
    auto add_pair = [&](double* f, std::uint32_t en, const double* q) {
      const std::uint32_t side = en & 1u;
      const double sg = side ? 1.0 : -1.0;
      const double* tq = q + 3 + 3 * side;
      f[0] += sg * q[0]; f[1] += sg * q[1]; f[2] += sg * q[2]; f[3] += sg * tq[0]; f[4] += sg * tq[1]; f[5] += sg * tq[2];
    };
    // The touching entries of each body, kBodyRun at a time, are first gathered without
    // a branch (which would mispredict: touching and not alternate at random), then
    // summed in their order: the same sums, without the stalls.
#pragma omp for schedule(static) nowait
    for (std::size_t b = 0; b < nb; ++b) {
      double f[kBuf] = {mass[b] * gx, mass[b] * gy, mass[b] * gz, 0, 0, 0};
      for (std::uint32_t e0 = bstart[b], e1 = bstart[b + 1]; e0 < e1; e0 += kBodyRun) {
        std::uint32_t run[kBodyRun], c = 0;
        for (std::uint32_t e = e0, e_end = std::min(e1, e0 + kBodyRun); e < e_end; ++e) {
          const std::uint32_t en = bentry[e];
          run[c] = en;
          c += touch[en >> 1];  // 0 or 1
        }
        for (std::uint32_t i = 0; i < c; ++i) add_pair(f, run[i], pf + 9 * std::size_t(run[i] >> 1));
      }
      for (std::uint32_t s = first_sphere_[b], s1 = s + nsph_[b]; s < s1; ++s) {
        const double* w = walls_.sphere_force(s);
        for (int k = 0; k < kBuf; ++k) f[k] += w[k];
      }
      fx[b] = f[0]; fy[b] = f[1]; fz[b] = f[2]; tx[b] = f[3]; ty[b] = f[4]; tz[b] = f[5];
      const double im = inv_m[b];
      vx[b] += hdt * f[0] * im; vy[b] += hdt * f[1] * im; vz[b] += hdt * f[2] * im;
      lx[b] += hdt * f[3]; ly[b] += hdt * f[4]; lz[b] += hdt * f[5];
      omega(b);
    }
  }
}


// Sphere–sphere contacts of this thread's pair chunk: a cheap overlap test over the list,
// then Eqs 3.1–3.2 on the touching pairs, kLanes at a time. Single: every body is one
// sphere (zero offsets from the body centre, body index = sphere index).
template <bool Single>
void Engine::pair_forces(int t) {
  const double dt = cfg_.dt, mu = cfg_.material.friction;
  const std::size_t p0 = list_.chunk[std::size_t(t)], p1 = list_.chunk[std::size_t(t) + 1];
  const Pair* const pr = list_.pairs.data();
  const SphHot* const sp = sph_.data();
  const BodyHot* const bh = bhot_.data();
  const SphAux* const aux = aux_.data();
  PairData* const pd = list_.data.data();
  std::uint8_t* const touch = list_.touch.data();
  std::uint32_t* const cl = list_.touching[std::size_t(t)].data();
  double* const pf = list_.force.data();
  double* const ov = list_.overlap.data();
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
  for (std::size_t i = 0; i < nc; i += kLanes) {
    const PairLanes pl =
        pair_lanes(cl, i, nc, pr, [aux](std::size_t s) { return Single ? s : std::size_t(aux[s].body); });
    const std::size_t m = pl.live;
    const auto &kk = pl.k, &ia = pl.a, &ib = pl.b, &A = pl.body_a, &B = pl.body_b;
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
    const VD fn = PairLaw::evaluate(n, delta, vr, lanes([&](int l) { return pd[kk[l]].kn; }),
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
      double* q = pf + 9 * k;  // on B; −fb on A; the torques on A and B
      q[0] = fb.x[l]; q[1] = fb.y[l]; q[2] = fb.z[l];
      q[3] = ta.x[l]; q[4] = ta.y[l]; q[5] = ta.z[l];
      q[6] = tb.x[l]; q[7] = tb.y[l]; q[8] = tb.z[l];
      ov[k] = ratio[l];
    }
  }
}

// Analytic walls: the two plates and the cylinder, each with its own Mindlin history.
// The spheres of this thread's share are tested (most touch no wall), the contacts
// listed, then evaluated kLanes at a time in list order.
template void Engine::pair_forces<true>(int);
template void Engine::pair_forces<false>(int);

ContactStats Engine::contact_stats() const {
  // over the pairs in order (independent of the thread count)
  ContactStats cs;
  double sum_ratio = 0;
  for (std::size_t k = 0; k < list_.size(); ++k)
    if (list_.touch[k]) {
      ++cs.contacts;
      sum_ratio += list_.overlap[k];
      cs.max_overlap_ratio = std::max(cs.max_overlap_ratio, list_.overlap[k]);
    }
  cs.mean_overlap_ratio = cs.contacts ? sum_ratio / double(cs.contacts) : 0.0;
  cs.lubricated = lubricated_last_;
  return cs;
}

}  // namespace mix::dem
