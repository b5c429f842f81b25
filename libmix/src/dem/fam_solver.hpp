#pragma once
// The FAM solver of the DEM engine (implementation header): the implicit pair drag
//   (M/dt + Σ_p J_pᵀ C_p J_p) u = (M/dt) u*
// solved by preconditioned conjugate gradients, a free function over an operator (the
// model is Ceres' ConjugateGradientsSolver: a linear operator, a preconditioner, and a
// Summary of how the solve ended). It runs inside the step's parallel region: every
// thread calls it, the operator's per-body work is shared by orphaned `omp for` loops,
// and scalar sums come from per-thread partial sums combined in a fixed order.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mix::dem {

// How the FAM solves of a run ended (counts over every step's solve).
struct FamSolveStats {
  std::size_t solves = 0;           // steps with at least one lubricated pair
  std::size_t converged = 0;
  std::size_t iteration_limit = 0;  // stopped at the iteration limit above the tolerance
  std::size_t breakdown = 0;        // pᵀAp ≤ 0 or a non-finite residual
  std::size_t iterations = 0;       // summed over the solves
};

namespace detail {

struct CgSummary {
  enum class Termination { converged, iteration_limit, breakdown };
  Termination termination = Termination::converged;
  int iterations = 0;
  double residual = 0;   // ‖r‖ at the end
  double tolerance = 0;  // the ‖r‖ to reach
};

struct CgOptions {
  double tolerance = 1e-2;  // relative to the kick's forces (see solve_lubrication)
  int max_iterations = 40;
};

struct CgVectors {
  std::vector<double> x, r, z, p, b;  // 6 per body: v, ω
};

// Slots of the partial sums. Sums over bodies are taken per fixed block of kBlock
// bodies, each block's partial in body order, and the blocks' partials in block order:
// the result does not depend on how many threads share the blocks. (Per-thread slots
// hold only integer counts and flags, exact in any order.)
constexpr int kRed = 16;  // active pairs, r·r, |F|², pAp, Zᵀr (6), r·z, non-finite flag
constexpr int kRedActive = 0, kRedRR = 1, kRedF = 2, kRedPAP = 3, kRedZr = 4, kRedRZ = 10, kRedBad = 11;
constexpr std::size_t kBlock = 32;

// Preconditioned CG on A x = b from the x in v (warm start), to ‖r‖² ≤ tol² (force2 +
// tol² ‖r0‖²). Called by every thread of the team (or by one without a team). The
// operator provides:
//   size(), blocks()             bodies (6 unknowns each), and blocks of kBlock bodies
//   block_red(k)                 the partial-sum slots of block k
//   reduce(slot)                 the blocks' partials of a slot, summed in block order
//   apply_pairs(u)               this thread's pairs' part of A u (kept per pair)
//   apply_pairs_update(z, p, β)  the same for u = z + β p, formed per pair as it is read
//   row(i, u, out)               (A u)_i after apply_pairs(u) and a barrier
//   precondition(i)              z_i = B_i⁻¹ r_i (block-Jacobi)
//   coarse_gather(i, z), coarse_solve(), coarse_add(i)
//                                the coarse correction z += Z A_c⁻¹ Zᵀ r (Zᵀr into z[0..5])
// Each slot is written only in the loop that computes it, and read after that loop's
// barrier and before the next write (barriers of the loops in between).
template <class Op>
CgSummary conjugate_gradients(Op& op, CgVectors& v, double force2, const CgOptions& opt) {
  const std::size_t nb = op.size(), nblk = op.blocks();
  auto first = [](std::size_t k) { return k * kBlock; };
  auto last = [nb](std::size_t k) { return std::min(nb, (k + 1) * kBlock); };
  // z = P⁻¹ r (block-Jacobi plus the coarse correction, after the loop that gathered
  // Zᵀr) and r·z per block; at the start also p = z
  auto precondition_all = [&](bool start) {
    op.coarse_solve();
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < nblk; ++k) {
      double rz = 0;
      for (std::size_t i = first(k); i < last(k); ++i) {
        op.precondition(i);
        op.coarse_add(i);
        for (std::size_t j = 6 * i; j < 6 * i + 6; ++j) {
          if (start) v.p[j] = v.z[j];
          rz += v.r[j] * v.z[j];
        }
      }
      op.block_red(k)[kRedRZ] = rz;
    }
  };
  // r = b − A x, z = P⁻¹ r, p = z
  op.apply_pairs(v.x);
#pragma omp barrier
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < nblk; ++k) {
    double* br = op.block_red(k);
    double rr = 0;
    for (int c = 0; c < 6; ++c) br[kRedZr + c] = 0;
    for (std::size_t i = first(k); i < last(k); ++i) {
      double ax[6];
      op.row(i, v.x, ax);
      for (std::size_t c = 0; c < 6; ++c) {
        const std::size_t j = 6 * i + c;
        v.r[j] = v.b[j] - ax[c];
        rr += v.r[j] * v.r[j];
      }
      op.coarse_gather(i, br + kRedZr);
    }
    br[kRedRR] = rr;
  }  // implicit barrier
  precondition_all(true);
  double rz = op.reduce(kRedRZ), rr = op.reduce(kRedRR);
  // ‖r‖ ≤ tol (‖F‖ + tol ‖r0‖): relative to the kick's forces, or, without forces (a
  // free decay), tol² of the first residual
  const double tol = opt.tolerance;
  const double tol2 = tol * tol * (force2 + tol * tol * rr);
  CgSummary sum;
  int it = 0;
  bool broke = false;
  // From the second iteration on, the update p = z + β p of the last iteration is not a
  // loop (and a barrier) of its own: the pairs form z + β p of their bodies as they read
  // them, and each body's p is updated in place before its row (the same operations, so
  // the same numbers).
  bool update = false;
  double beta = 0;
  while (it < opt.max_iterations && rr > tol2 && rr > 0) {
    // ap = A p, kept per pair; pAp (z and p are complete: the last loop's barrier)
    if (update) op.apply_pairs_update(v.z, v.p, beta);
    else op.apply_pairs(v.p);
#pragma omp barrier
    // z temporarily holds A p
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < nblk; ++k) {
      double pap = 0;
      for (std::size_t i = first(k); i < last(k); ++i) {
        if (update)
          for (std::size_t j = 6 * i; j < 6 * i + 6; ++j) v.p[j] = v.z[j] + beta * v.p[j];
        op.row(i, v.p, &v.z[6 * i]);
        for (std::size_t c = 0; c < 6; ++c) pap += v.p[6 * i + c] * v.z[6 * i + c];
      }
      op.block_red(k)[kRedPAP] = pap;
    }
    const double pap = op.reduce(kRedPAP);
    if (!(pap > 0)) {
      broke = true;
      break;
    }
    const double alpha = rz / pap;
#pragma omp for schedule(static)
    for (std::size_t k = 0; k < nblk; ++k) {
      double* br = op.block_red(k);
      double rrk = 0;
      for (int c = 0; c < 6; ++c) br[kRedZr + c] = 0;
      for (std::size_t i = first(k); i < last(k); ++i) {
        for (std::size_t j = 6 * i; j < 6 * i + 6; ++j) {
          v.x[j] += alpha * v.p[j];
          v.r[j] -= alpha * v.z[j];
          rrk += v.r[j] * v.r[j];
        }
        op.coarse_gather(i, br + kRedZr);
      }
      br[kRedRR] = rrk;
    }  // implicit barrier
    precondition_all(false);
    const double rz_new = op.reduce(kRedRZ);
    rr = op.reduce(kRedRR);
    beta = rz_new / rz;
    rz = rz_new;
    update = true;
    ++it;
  }
  sum.iterations = it;
  sum.residual = rr >= 0 ? std::sqrt(rr) : rr;
  sum.tolerance = tol2 >= 0 ? std::sqrt(tol2) : tol2;
  if (broke || !(rr == rr)) sum.termination = CgSummary::Termination::breakdown;
  else if (rr > tol2 && rr > 0) sum.termination = CgSummary::Termination::iteration_limit;
  else sum.termination = CgSummary::Termination::converged;
  return sum;
}

// Work arrays of the implicit lubrication solve, kept between steps.
struct LubPair {  // one lubricated pair of the implicit solve
  std::uint32_t A, B;  // bodies
  double n[3], ca[3], cb[3];
  double cn, ct, cr;
};
struct FamWorkspace {
  // The lubricated pairs of a step are stored densely: a thread's chunk [p0, p1) of the
  // list puts its n lubricated pairs, in list order, at slots p0 .. p0 + n − 1 (so no
  // prefix over the threads is needed), and each body lists its lubricated pairs' slots
  // in ascending pair order — the operator then never visits an unlubricated pair.
  std::vector<LubPair> pair;         // per slot: the pair's drag this step
  std::vector<std::uint32_t> slot;   // per list pair: its slot, or kOff when not lubricated
  std::vector<double> out;           // per slot: C v_rel and the torques on A, B (9)
  // per body: its lubricated pairs, entries 2·slot + side from inc[body_start[i]] on
  // (side 1 = the pair's b), inc_count[i] of them, in ascending pair order
  std::vector<std::uint32_t> inc, inc_count;
  static constexpr std::uint32_t kOff = 0xffffffffu;
  std::vector<std::vector<std::uint32_t>> cand;  // per thread: its chunk's pairs within range
  CgVectors v;
  std::vector<double> pinv;       // per body: inverse of its 6×6 block (block-Jacobi preconditioner)
  std::vector<double> red;        // per-thread counts and flags
  std::vector<double> block_red;  // per-block partial sums
  std::size_t pinv_step = 0, pinv_rebuild = 0;  // when the preconditioner was last factored
  bool pinv_valid = false;
  double coarse_com[3] = {0, 0, 0}, coarse_mtot = 0, coarse_iinv[9] = {};  // coarse space, refactored with pinv
  CgSummary last;  // the last step's solve
  // the extrapolated warm start: the solution before the last, per body (6), valid when
  // saved at step x_prev_step in the current body order
  std::vector<double> x_prev;
  std::size_t x_prev_step = 0;
  bool x_prev_valid = false;

  static std::size_t blocks(std::size_t bodies) { return (bodies + kBlock - 1) / kBlock; }
  void resize_pairs(std::size_t n) {  // every slot is set by the step's assembly
    pair.resize(n);
    slot.resize(n);
    out.resize(9 * n);
    inc.resize(2 * n);
  }
};

}  // namespace detail
}  // namespace mix::dem
