#pragma once
// The contact law of the DEM engine, composed from its parts as a species is in
// MercuryDPM (normal + tangential + liquid bridge): Hertz normal force (Eq 3.1),
// Mindlin tangential spring with Coulomb cap (Eq 3.2), and the FAM bridge, a pair drag
// (Eqs 3.17–3.18 or 3.3–3.4) integrated implicitly by the FAM solver. Particle pairs use
// all three parts, the mould walls the first two (the report's walls carry no FAM).
// Implementation header.
#include <algorithm>
#include <cmath>

#include "contact.hpp"
#include "lubrication.hpp"
#include "vec.hpp"

namespace mix::dem::detail {

// δ-free coefficients of Eqs 3.1–3.2 of one contact: k_n = 4/3 E* √R*, k_t = 8 G* √R*
// and the damping prefactors c √(m* k).
struct ContactConstants {
  double kn, kt, dn, dt;
};

// Eq 3.1: F_n = k_n δ^1.5 + η_n δ^0.25 (−v_n), repulsive only.
struct HertzNormal {
  static ContactConstants constants(double sqrt_reduced_radius, double reduced_mass, double e_star, double g_star,
                                    double damping) {
    ContactConstants c;
    c.kn = 4.0 / 3.0 * e_star * sqrt_reduced_radius;
    c.kt = 8.0 * g_star * sqrt_reduced_radius;
    c.dn = damping * std::sqrt(reduced_mass * c.kn);
    c.dt = damping * std::sqrt(reduced_mass * c.kt);
    return c;
  }
  // sd = √δ, qd = δ^0.25, vn the normal relative velocity (< 0 approaching)
  static VD force(VD delta, VD sd, VD qd, VD vn, VD kn, VD cn) {
    VD fn = kn * delta * sd - cn * qd * vn;
    return vsel(fn < 0.0, VD{}, fn);
  }
};

// Eq 3.2: Mindlin spring on the history, turned into the current tangent plane at its
// length, advanced by dt v_t; dashpot; Coulomb cap μ F_n, the history then set to the
// spring displacement of the capped force.
struct MindlinTangential {
  static void force(const V3L& n, const V3L& vr, VD vn, VD sd, VD qd, VD fn, VD kt0, VD ct0, const V3L& h0, double mu,
                    double dt, V3L& ht, V3L& ft) {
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
  }
};

// Drag coefficients of one FAM bridge for the implicit solve: F = −C v_rel with
// C = c_n n nᵀ + c_t (1 − n nᵀ), and c_r on the relative rotation; for one pair
// (T = double) or kLanes pairs (T = VD).
template <class T>
struct BridgeDragT {
  T cn{}, ct{}, cr{};
};
struct BridgeDrag : BridgeDragT<double> {
  bool active() const { return cn != 0 || ct != 0; }
};
struct FamBridge {
  // c = 1/mobility, capped at 1e12 kg/s: beyond it c dt ≫ m already arrests the relative
  // motion in one step, and the cap keeps the operator's condition number finite.
  static constexpr double kMaxDrag = 1e12;
  template <class T>
  static BridgeDragT<T> drag(const LubricationLaw& law, T inv_cn, T inv_ct, T reff, T gap) {
    constexpr double cmax = kMaxDrag;
    BridgeDragT<T> d;
    d.cn = sel(finite(inv_cn), sel(inv_cn > 1.0 / cmax, 1.0 / inv_cn, T{} + cmax), T{});
    d.ct = sel(finite(inv_ct), sel(inv_ct > 1.0 / cmax, 1.0 / inv_ct, T{} + cmax), T{});
    // Relative rotation shears the FAM bridge too (not in Eqs 3.17–3.18, which act at
    // one point): a film of radius a, a² = 2 R_eff h, resists with torque c_t a² Δω.
    const double two_t = 2.0 * law.roughness;
    const T heff = sel(gap < two_t, T{} + two_t, gap);  // std::max(gap, 2t)
    d.cr = law.rolling ? d.ct * 2.0 * reff * heff : T{};
    return d;
  }
  static BridgeDrag drag(const LubricationLaw& law, const PairMobility& mob, double reff, double gap) {
    BridgeDrag d;
    if (!mob.active) return d;
    static_cast<BridgeDragT<double>&>(d) = drag<double>(law, mob.inv_cn, mob.inv_ct, reff, gap);
    if (!d.active()) d.cr = 0;
    return d;
  }
};
struct NoBridge {};

// A species: the elastic-frictional contact of kLanes contacts at once, plus its bridge.
template <class Normal, class Tangential, class Bridge>
struct ContactLaw {
  using bridge = Bridge;
  static ContactConstants constants(double sqrt_reduced_radius, double reduced_mass, double e_star, double g_star,
                                    double damping) {
    return Normal::constants(sqrt_reduced_radius, reduced_mass, e_star, g_star, damping);
  }
  // n from the partner (or wall) to the body that receives +f, overlap δ, vr the velocity
  // of that body's contact point relative to the partner, the per-contact constants and
  // the previous tangential history h0 (zero for a new contact). Returns F_n; the new
  // history and the tangential force in ht, ft.
  static VD evaluate(const V3L& n, VD delta, const V3L& vr, VD kn, VD cn, VD kt0, VD ct0, const V3L& h0, double mu,
                     double dt, V3L& ht, V3L& ft) {
    const VD vn = dot(vr, n);  // < 0 approaching
    const VD sd = vsqrt(delta), qd = vsqrt(sd);
    const VD fn = Normal::force(delta, sd, qd, vn, kn, cn);
    Tangential::force(n, vr, vn, sd, qd, fn, kt0, ct0, h0, mu, dt, ht, ft);
    return fn;
  }
};

using PairLaw = ContactLaw<HertzNormal, MindlinTangential, FamBridge>;
using WallLaw = ContactLaw<HertzNormal, MindlinTangential, NoBridge>;

}  // namespace mix::dem::detail
