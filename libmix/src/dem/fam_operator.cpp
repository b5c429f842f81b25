// The implicit FAM drag of one step: assembly of the lubricated pairs (the bridge part of
// the pair species), the operator and preconditioner handed to conjugate_gradients
// (fam_solver.hpp), and the velocities from its solution.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

#include "engine.hpp"
#include "vec.hpp"

namespace mix::dem {

using namespace detail;

// A = M/dt + Σ_p J_pᵀ C_p J_p over this thread's lubricated pairs, block-Jacobi plus the
// rigid-body coarse space as preconditioner (see solve_lubrication).
struct Engine::FamOperator {
  Engine& e;
  FamWorkspace& w;
  std::size_t s0, s1;                     // this thread's lubricated pairs' slots
  double* red;                            // this thread's counts and flags
  int nt;
  std::size_t nb, nd;
  double dt;
  double com[3] = {0, 0, 0}, m_tot = 0;
  const double* i_tot_inv = nullptr;
  V3 y_t{0, 0, 0}, y_r{0, 0, 0};

  std::size_t size() const { return nb; }
  std::size_t blocks() const { return FamWorkspace::blocks(nb); }
  double* block_red(std::size_t k) { return w.block_red.data() + k * kRed; }
  double reduce(int k) const {  // identical on every thread: the blocks' partials in block order
    double s = 0;
    for (std::size_t b = 0, n = FamWorkspace::blocks(nb); b < n; ++b) s += w.block_red[b * kRed + std::size_t(k)];
    return s;
  }
  double count(int k) const {  // per-thread integer counts and flags (exact in any order)
    double s = 0;
    for (int u = 0; u < nt; ++u) s += w.red[std::size_t(u) * kRed + std::size_t(k)];
    return s;
  }
  V3 inertia(std::size_t i, V3 om) const {  // world inertia: I_t ω + (I_a − I_t)(a·ω) a
    const V3 a{e.ax_[i], e.ay_[i], e.az_[i]};
    return e.i_trans_[i] * om + ((e.i_axial_[i] - e.i_trans_[i]) * dot(a, om)) * a;
  }
  // Pair part of the operator on u for this thread's pairs, kept per pair.
  void apply_pairs(const std::vector<double>& u) {
    apply_pairs_with([&u](std::size_t b, double* o) {
      for (std::size_t c = 0; c < 6; ++c) o[c] = u[6 * b + c];
    });
  }
  // the same for u = z + β p, formed as the pairs read it (the CG's direction update)
  void apply_pairs_update(const std::vector<double>& z, const std::vector<double>& p, double beta) {
    apply_pairs_with([&z, &p, beta](std::size_t b, double* o) {
      for (std::size_t c = 0; c < 6; ++c) o[c] = z[6 * b + c] + beta * p[6 * b + c];
    });
  }
  template <class Get>
  void apply_pairs_with(Get get) {
    for (std::size_t k = s0; k < s1; ++k) {
      const LubPair& q = w.pair[k];
      double ua[6], ub[6];
      get(q.A, ua);
      get(q.B, ub);
      const V3 n{q.n[0], q.n[1], q.n[2]}, ca{q.ca[0], q.ca[1], q.ca[2]}, cb{q.cb[0], q.cb[1], q.cb[2]};
      const V3 wa{ua[3], ua[4], ua[5]}, wb{ub[3], ub[4], ub[5]};
      const V3 vr = (V3{ub[0], ub[1], ub[2]} + cross(wb, cb)) - (V3{ua[0], ua[1], ua[2]} + cross(wa, ca));
      const double vn = dot(vr, n);
      const V3 f = (q.cn * vn) * n + q.ct * (vr - vn * n);  // C vr, drag on B is −f
      const V3 dw = q.cr * (wb - wa);                        // rolling/twisting
      const V3 tb = cross(cb, f) + dw, ta = cross(ca, f) + dw;
      double* o = &w.out[9 * std::size_t(k)];
      o[0] = f.x; o[1] = f.y; o[2] = f.z; o[3] = ta.x; o[4] = ta.y; o[5] = ta.z; o[6] = tb.x; o[7] = tb.y; o[8] = tb.z;
    }
  }
  // out_i = (M/dt) u_i
  void body_apply(std::size_t i, const double* ui, double* o) const {
    const double m = e.mass_[i] / dt;
    o[0] = m * ui[0]; o[1] = m * ui[1]; o[2] = m * ui[2];
    const V3 iw = inertia(i, {ui[3], ui[4], ui[5]});
    o[3] = iw.x / dt; o[4] = iw.y / dt; o[5] = iw.z / dt;
  }
  // (A u)_i after apply_pairs(u) and a barrier: the body's own term plus its pairs in
  // ascending pair order (A: −C v_rel, B: +C v_rel)
  void row(std::size_t i, const std::vector<double>& u, double* out) const {
    body_apply(i, &u[6 * i], out);
    const std::uint32_t* inc = w.inc.data() + e.list_.body_start[i];
    for (std::uint32_t x = 0, nx = w.inc_count[i]; x < nx; ++x) {
      const std::uint32_t en = inc[x], k = en >> 1;
      const double* o = &w.out[9 * std::size_t(k)];
      if (en & 1u) {
        out[0] += o[0]; out[1] += o[1]; out[2] += o[2]; out[3] += o[6]; out[4] += o[7]; out[5] += o[8];
      } else {
        out[0] -= o[0]; out[1] -= o[1]; out[2] -= o[2]; out[3] -= o[3]; out[4] -= o[4]; out[5] -= o[5];
      }
    }
  }
  void precondition(std::size_t i) {  // z_i = P_i⁻¹ r_i
    const Eigen::Map<const Eigen::Matrix<double, 6, 6>> pinv(w.pinv.data() + i * 36);
    const Eigen::Map<const Eigen::Matrix<double, 6, 1>> r(&w.v.r[6 * i]);
    Eigen::Map<Eigen::Matrix<double, 6, 1>> z(&w.v.z[6 * i]);
    z.noalias() = pinv * r;
  }
  void coarse_gather(std::size_t i, double* z) {  // this body's share of Zᵀ r
    const double* ri = &w.v.r[6 * i];
    const V3 d{e.px_[i] - com[0], e.py_[i] - com[1], e.pz_[i] - com[2]};
    const V3 t = cross(d, V3{ri[0], ri[1], ri[2]});
    z[0] += ri[0]; z[1] += ri[1]; z[2] += ri[2];
    z[3] += t.x + ri[3]; z[4] += t.y + ri[4]; z[5] += t.z + ri[5];
  }
  void coarse_solve() {  // y = A_c⁻¹ Zᵀ r (after a barrier)
    const Eigen::Map<const Eigen::Matrix3d> iinv(i_tot_inv);
    y_t = (dt / m_tot) * V3{reduce(kRedZr), reduce(kRedZr + 1), reduce(kRedZr + 2)};
    const Eigen::Vector3d yr = dt * (iinv * Eigen::Vector3d(reduce(kRedZr + 3), reduce(kRedZr + 4), reduce(kRedZr + 5)));
    y_r = {yr[0], yr[1], yr[2]};
  }
  void coarse_add(std::size_t i) {  // z_i += (Z y)_i
    const V3 d{e.px_[i] - com[0], e.py_[i] - com[1], e.pz_[i] - com[2]};
    const V3 v = y_t + cross(y_r, d);
    double* zi = &w.v.z[6 * i];
    zi[0] += v.x; zi[1] += v.y; zi[2] += v.z; zi[3] += y_r.x; zi[4] += y_r.y; zi[5] += y_r.z;
  }
  // the 6×6 diagonal block of body i, J_iᵀ C J_i over its pairs in ascending order, with
  // J_i = [s·1, −s·[arm]×] (s = −1 for A, +1 for B; the sign cancels in JᵀCJ), plus the
  // rolling term
  void add_pair_block(std::size_t i, Eigen::Matrix<double, 6, 6>& b) const {
    const std::uint32_t* inc = w.inc.data() + e.list_.body_start[i];
    for (std::uint32_t x = 0, nx = w.inc_count[i]; x < nx; ++x) {
      const std::uint32_t en = inc[x], k = en >> 1;
      const LubPair& q = w.pair[k];
      Eigen::Matrix3d c = q.ct * Eigen::Matrix3d::Identity();
      const Eigen::Vector3d n(q.n[0], q.n[1], q.n[2]);
      c += (q.cn - q.ct) * n * n.transpose();
      const double* arm = (en & 1u) ? q.cb : q.ca;
      Eigen::Matrix3d xm;  // [arm]×
      xm << 0, -arm[2], arm[1], arm[2], 0, -arm[0], -arm[1], arm[0], 0;
      b.topLeftCorner<3, 3>() += c;
      b.topRightCorner<3, 3>() -= c * xm;
      b.bottomLeftCorner<3, 3>() += xm * c;
      b.bottomRightCorner<3, 3>() -= xm * c * xm;
      b.bottomRightCorner<3, 3>().diagonal().array() += q.cr;
    }
  }
};

// Drags of the candidate pairs cand[0, n) under the mean-field FAM law, kLanes at a time:
// the same templates as the scalar path (lubrication_geometry, fam_mobility,
// FamBridge::drag), so a drag does not depend on the lane it was computed in. Appends the
// active pairs at slots p0 + n_act, … in candidate order.
void Engine::assemble_mean_field(const std::uint32_t* cand, std::size_t n, const FamState& fam,
                                 std::size_t p0, std::uint32_t& n_act) {
  const auto& law = cfg_.lubrication;
  const Pair* const pr = list_.pairs.data();
  const double *const sx = sx_.data(), *const sy = sy_.data(), *const sz = sz_.data(), *const rad = rad_.data();
  const double *const px = px_.data(), *const py = py_.data(), *const pz = pz_.data();
  const std::uint32_t* const sb = sbody_.data();
  for (std::size_t j = 0; j < n; j += kLanes) {
    const PairLanes pl = pair_lanes(cand, j, n, pr, [sb](std::size_t s) { return std::size_t(sb[s]); });
    const std::size_t m = pl.live;
    const auto &kk = pl.k, &ia = pl.a, &ib = pl.b, &A = pl.body_a, &B = pl.body_b;
    const V3L d{lanes([&](int l) { return sx[ib[l]] - sx[ia[l]]; }), lanes([&](int l) { return sy[ib[l]] - sy[ia[l]]; }),
                lanes([&](int l) { return sz[ib[l]] - sz[ia[l]]; })};
    const VD d2 = dot(d, d);
    const VD ra = lanes([&](int l) { return rad[ia[l]]; }), rb = lanes([&](int l) { return rad[ib[l]]; });
    const VD dist = vsqrt(d2);
    const V3L nv = (1.0 / dist) * d;
    const VD gap = dist - ra - rb;
    const V3L sa{lanes([&](int l) { return sx[ia[l]]; }), lanes([&](int l) { return sy[ia[l]]; }),
                 lanes([&](int l) { return sz[ia[l]]; })};
    const V3L c = sa + (ra + 0.5 * gap) * nv;
    const V3L ca = c - V3L{lanes([&](int l) { return px[A[l]]; }), lanes([&](int l) { return py[A[l]]; }),
                           lanes([&](int l) { return pz[A[l]]; })};
    const V3L cb = c - V3L{lanes([&](int l) { return px[B[l]]; }), lanes([&](int l) { return py[B[l]]; }),
                           lanes([&](int l) { return pz[B[l]]; })};
    const VD reff = ra * rb / (ra + rb);
    const LubGeometryT<VD> geo = lubrication_geometry<VD>(law, reff, gap);
    const FamMobilityT<VD> mob = fam_mobility<VD>(law, reff, geo, fam);
    const BridgeDragT<VD> drag = FamBridge::drag<VD>(law, mob.inv_cn, mob.inv_ct, reff, gap);
    const VM active = geo.active & ((drag.cn != 0.0) | (drag.ct != 0.0));
    for (std::size_t l = 0; l < m; ++l) {
      if (!active[l]) continue;
      const std::size_t slot = p0 + n_act++;
      fam_.pair[slot] = {std::uint32_t(A[l]), std::uint32_t(B[l]), {nv.x[l], nv.y[l], nv.z[l]},
                         {ca.x[l], ca.y[l], ca.z[l]}, {cb.x[l], cb.y[l], cb.z[l]}, drag.cn[l], drag.ct[l], drag.cr[l]};
      fam_.slot[kk[l]] = std::uint32_t(slot);
    }
  }
}

// The same for the velocity-dependent laws (the FAM law with the gap's own shear rate, the
// Newtonian law), pair by pair at the local pressure sigma.
void Engine::assemble_by_pair(const std::uint32_t* cand, std::size_t n, double sigma, std::size_t p0,
                              std::uint32_t& n_act) {
  const auto& law = cfg_.lubrication;
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t k = cand[j];
    const Pair& p = list_.pairs[k];
    const std::size_t a = p.a, b = p.b;
    const V3 d{sx_[b] - sx_[a], sy_[b] - sy_[a], sz_[b] - sz_[a]};
    const double d2 = dot(d, d);
    const double ra = rad_[a], rb = rad_[b];
    const double dist = std::sqrt(d2);
    const V3 n = (1.0 / dist) * d;
    const double gap = dist - ra - rb;
    const std::size_t A = sbody_[a], B = sbody_[b];
    const V3 c = V3{sx_[a], sy_[a], sz_[a]} + (ra + 0.5 * gap) * n;
    const V3 ca = c - V3{px_[A], py_[A], pz_[A]}, cb = c - V3{px_[B], py_[B], pz_[B]};
    const double reff = ra * rb / (ra + rb);
    const V3 va = V3{vx_[A], vy_[A], vz_[A]} + cross(V3{wx_[A], wy_[A], wz_[A]}, ca);
    const V3 vb = V3{vx_[B], vy_[B], vz_[B]} + cross(V3{wx_[B], wy_[B], wz_[B]}, cb);
    const V3 vr = vb - va;
    const double vn = dot(vr, n);
    const V3 vt = vr - vn * n;
    const PairMobility mob = lubrication_mobility(law, reff, gap, std::fabs(vn), std::sqrt(dot(vt, vt)), sigma);
    const BridgeDrag drag = PairLaw::bridge::drag(law, mob, reff, gap);
    if (!drag.active()) continue;
    const std::size_t slot = p0 + n_act++;
    fam_.pair[slot] = {std::uint32_t(A), std::uint32_t(B), {n.x, n.y, n.z}, {ca.x, ca.y, ca.z}, {cb.x, cb.y, cb.z},
                       drag.cn, drag.ct, drag.cr};
    fam_.slot[k] = std::uint32_t(slot);
  }
}

void Engine::solve_lubrication(int thread) {
  // The FAM damping time m/c falls to ~1e-8 s ≪ dt, so the drag is integrated implicitly:
  //   (M/dt + Σ_p J_pᵀ C_p J_p) u = (M/dt) u*,
  // u = (v, ω) of every body, u* the velocities after the contact kick, J_p the relative
  // velocity of pair p at its mid-gap point and C_p = c_n n nᵀ + c_t (1 − n nᵀ). For an
  // isolated pair this gives v/(1 + c dt/m*): the explicit −c v when c dt ≪ m*, and at
  // most the arrest of the relative motion when c dt ≫ m*; c is capped at
  // FamBridge::kMaxDrag (contact_law.hpp) to keep the operator well conditioned.
  // The coefficients depend on the gaps only (mean-field shear rate) or are frozen at u*,
  // so the system is linear and SPD: preconditioned conjugate gradients, warm started,
  // to a relative residual `lubrication_tolerance`. Every thread assembles the pairs of
  // its own chunk and applies them per pair; every body sums its pairs in ascending pair
  // order and scalar sums go over fixed blocks of bodies, so the result does not depend
  // on the thread count.
  fam_.red[std::size_t(thread) * kRed + kRedBad] = 0;  // this thread's non-finite flag, set by step 5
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
  // 1. active pairs of this thread's chunk: the bridge part of the pair species, stored
  // at the slots p0, p0 + 1, … in list order
  std::uint32_t n_act = 0;
  const std::size_t p0 = list_.chunk[std::size_t(thread)], p1 = list_.chunk[std::size_t(thread) + 1];
  // the pairs within range first (branch-free), then their drags
  auto& cand = fam_.cand[std::size_t(thread)];
  if (cand.size() < p1 - p0) cand.resize(p1 - p0);
  std::size_t n_cand = 0;
  for (std::size_t k = p0; k < p1; ++k) {
    fam_.slot[k] = FamWorkspace::kOff;
    const Pair& p = list_.pairs[k];
    const std::size_t a = p.a, b = p.b;
    const V3 d{sx_[b] - sx_[a], sy_[b] - sy_[a], sz_[b] - sz_[a]};
    const double d2 = dot(d, d);
    const double lim = rad_[a] + rad_[b] + range;
    cand[n_cand] = std::uint32_t(k);
    n_cand += d2 < lim * lim;
  }
  // the mean-field FAM law (the default) kLanes pairs at a time; the velocity-dependent
  // laws pair by pair
  if (mean_field) assemble_mean_field(cand.data(), n_cand, fam, p0, n_act);
  else assemble_by_pair(cand.data(), n_cand, sigma, p0, n_act);
  FamOperator op{*this, fam_, p0, p0 + n_act, fam_.red.data() + std::size_t(thread) * kRed, nt, nb, nd, dt};
  double* const red = op.red;

  // 2. block-Jacobi preconditioner: the 6×6 diagonal block of every body, J_Aᵀ C J_A
  // with J_A = [−1, [c_A]×] (the body's share of the relative velocity), plus the
  // rolling term and M/dt; each body sums its own pairs (after the barrier below).
  // The preconditioner only has to be SPD and close: it is refactored every 32 steps
  // and after every list rebuild (the pairs and the body order change there).
  const bool refactor = !fam_.pinv_valid || rebuilds_ != fam_.pinv_rebuild || steps_ >= fam_.pinv_step + 32;
  // the extrapolated warm start needs the solution of the step before the last one in
  // this body order (no sort since, and a solve in every step between)
  const bool extrapolate = cfg_.lubrication_extrapolated_start;
  const bool extrapolate_now = extrapolate && fam_.x_prev_valid && fam_.x_prev_step + 1 == steps_;
  red[kRedActive] = double(n_act);
#pragma omp barrier
  const std::size_t active_total = std::size_t(op.count(kRedActive));
  if (active_total == 0) {
#pragma omp single
    lubricated_count_ = 0;
    return;
  }
  // 3. x = u*, b = (M/dt) u*, diag; axis per body
#pragma omp for schedule(static)
  for (std::size_t blk = 0; blk < op.blocks(); ++blk) {
   double f2 = 0;
   for (std::size_t i = blk * kBlock, i1 = std::min(nb, (blk + 1) * kBlock); i < i1; ++i) {
    {  // this body's lubricated pairs, in ascending pair order
      std::uint32_t* inc = fam_.inc.data() + list_.body_start[i];
      std::uint32_t c = 0;
      for (std::uint32_t x = list_.body_start[i]; x < list_.body_start[i + 1]; ++x) {
        const std::uint32_t en = list_.body_entry[x], sl = fam_.slot[en >> 1];
        inc[c] = 2 * sl + (en & 1u);  // branch-free: kept only where lubricated
        c += sl != FamWorkspace::kOff;
      }
      fam_.inc_count[i] = c;
    }
    const V3 a{ax_[i], ay_[i], az_[i]};
    // b = (M/dt) u*; warm start at the velocities before this step's two half kicks,
    // x0 = u* − dt M⁻¹F (the previous solution, as both half kicks use the same F):
    // then r0 = F − C x0 is the force imbalance, and the tolerance is taken relative to
    // the kick's force |F| rather than to |C u*|, which would leave a creep set by the
    // tolerance instead of by the drag when c dt ≫ m.
    double us[6] = {vx_[i], vy_[i], vz_[i], wx_[i], wy_[i], wz_[i]};
    op.body_apply(i, us, &fam_.v.b[6 * i]);
    double* xi = &fam_.v.x[6 * i];
    const double im = inv_mass_[i];
    xi[0] = us[0] - dt * fx_[i] * im; xi[1] = us[1] - dt * fy_[i] * im; xi[2] = us[2] - dt * fz_[i] * im;
    {
      // ω0 = I⁻¹ (L* − dt τ)
      const V3 l0{lx_[i] - dt * tx_[i], ly_[i] - dt * ty_[i], lz_[i] - dt * tz_[i]};
      const V3 w0 = inv_it_[i] * l0 + (inv_da_[i] * dot(a, l0)) * a;
      xi[3] = w0.x; xi[4] = w0.y; xi[5] = w0.z;
    }
    if (extrapolate) {  // x0 = 2 u(n−1) − u(n−2); u(n−1) kept for the next step
      double* xp = &fam_.x_prev[6 * i];
      for (int c = 0; c < 6; ++c) {
        const double last = xi[c];
        if (extrapolate_now) xi[c] = 2.0 * last - xp[c];
        xp[c] = last;
      }
    }
    f2 += fx_[i] * fx_[i] + fy_[i] * fy_[i] + fz_[i] * fz_[i] + tx_[i] * tx_[i] + ty_[i] * ty_[i] + tz_[i] * tz_[i];
    if (!refactor) continue;
    Eigen::Matrix<double, 6, 6> b = Eigen::Matrix<double, 6, 6>::Zero();
    op.add_pair_block(i, b);
    b.topLeftCorner<3, 3>().diagonal().array() += mass_[i] / dt;
    const Eigen::Vector3d ax(a.x, a.y, a.z);
    b.bottomRightCorner<3, 3>() += (i_trans_[i] * Eigen::Matrix3d::Identity() + (i_axial_[i] - i_trans_[i]) * ax * ax.transpose()) / dt;
    Eigen::Map<Eigen::Matrix<double, 6, 6>> pinv(fam_.pinv.data() + i * 36);
    pinv = b.llt().solve(Eigen::Matrix<double, 6, 6>::Identity());
   }
   op.block_red(blk)[kRedF] = f2;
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
        const Eigen::Vector3d ax(ax_[i], ay_[i], az_[i]);
        it += i_trans_[i] * Eigen::Matrix3d::Identity() + (i_axial_[i] - i_trans_[i]) * ax * ax.transpose();
        it += mass_[i] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
      Eigen::Map<Eigen::Matrix3d> iinv(fam_.coarse_iinv);
      iinv = it.inverse();
      for (int k = 0; k < 3; ++k) fam_.coarse_com[k] = c[k];
      fam_.coarse_mtot = mt;
    }  // implicit barrier
  }
  for (int k = 0; k < 3; ++k) op.com[k] = fam_.coarse_com[k];
  op.m_tot = fam_.coarse_mtot;
  op.i_tot_inv = fam_.coarse_iinv;

  // 4. conjugate gradients from the warm start
  CgOptions opt;
  opt.tolerance = cfg_.lubrication_tolerance;
  opt.max_iterations = cfg_.lubrication_max_iterations;
  const CgSummary summary = conjugate_gradients(op, fam_.v, op.reduce(kRedF), opt);

  // 5. velocities and angular momenta from the solution (each thread its own bodies: the
  // same static partition wrote their x)
  // No barrier after it: the drift that follows moves the same static share of the
  // bodies, and the non-finite flags are read after the step's next barrier
  // (Engine::lubrication_failed).
#pragma omp for schedule(static) nowait
  for (std::size_t i = 0; i < nb; ++i) {
    const double* xi = &fam_.v.x[6 * i];
    if (!std::isfinite(xi[0]) || !std::isfinite(xi[1]) || !std::isfinite(xi[2]) || !std::isfinite(xi[3]) ||
        !std::isfinite(xi[4]) || !std::isfinite(xi[5]))
      red[kRedBad] = 1;
    vx_[i] = xi[0]; vy_[i] = xi[1]; vz_[i] = xi[2];
    const V3 l = op.inertia(i, {xi[3], xi[4], xi[5]});
    lx_[i] = l.x; ly_[i] = l.y; lz_[i] = l.z;
    update_omega(i);
  }
#pragma omp single nowait
  {
    fam_stats_.solves += 1;
    fam_stats_.iterations += std::size_t(summary.iterations);
    switch (summary.termination) {
      case CgSummary::Termination::converged: ++fam_stats_.converged; break;
      case CgSummary::Termination::iteration_limit: ++fam_stats_.iteration_limit; break;
      case CgSummary::Termination::breakdown: ++fam_stats_.breakdown; break;
    }
    fam_.last = summary;
    if (extrapolate) {
      fam_.x_prev_valid = true;
      fam_.x_prev_step = steps_;
    }
    lubricated_count_ = active_total;
    if (refactor) {
      fam_.pinv_valid = true;
      fam_.pinv_rebuild = rebuilds_;
      fam_.pinv_step = steps_;
    }
  }
}

bool Engine::lubrication_failed() const {
  for (int u = 0; u < cfg_.threads; ++u)
    if (fam_.red[std::size_t(u) * kRed + kRedBad] != 0) return true;
  return false;
}

}  // namespace mix::dem
