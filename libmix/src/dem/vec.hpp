#pragma once
// Small-vector arithmetic of the DEM engine: 3-vectors, quaternion rotation, and the
// kLanes-wide SIMD lanes the contact loops evaluate contacts in (implementation header).
#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace mix::dem::detail {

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

// kLanes values, one per lane: VD r = lanes([&](int l) { return ...; })
template <class F>
inline VD lanes(F f) {
  VD r;
  for (int l = 0; l < kLanes; ++l) r[l] = f(l);
  return r;
}

// The same formula for one value (double, bool masks) or kLanes values (VD, VM masks):
// selection, square root, logarithm (one libm call per lane), finiteness.
template <class T>
struct MaskOf {
  using type = bool;
};
template <>
struct MaskOf<VD> {
  using type = VM;
};
template <class T>
using mask_t = typename MaskOf<T>::type;
inline double sel(bool m, double a, double b) { return m ? a : b; }
inline VD sel(VM m, VD a, VD b) { return m ? a : b; }
inline double vsqrt(double x) { return std::sqrt(x); }
inline double vlog(double x) { return std::log(x); }
inline VD vlog(VD x) {
  for (int l = 0; l < kLanes; ++l) x[l] = std::log(x[l]);
  return x;
}
inline bool finite(double x) { return std::isfinite(x); }
inline VM finite(VD x) {
  constexpr double inf = __builtin_inf();
  return (x == x) & (x < inf) & (x > -inf);
}

// Hot copies of the state for the contact loops, refreshed every step (the engine's
// structure-of-arrays stay the state).
struct alignas(32) SphHot {
  double x, y, z, r;
};
struct alignas(32) SphAux {  // composites: centre minus body centre (world axes), body
  double ox, oy, oz;
  std::uint32_t body;
};
struct alignas(64) BodyHot {
  double v[3], w[3];
};

constexpr int kBuf = 6;    // per-body accumulator: force xyz, torque xyz
constexpr int kLoad = 8;   // per-thread: bottom, top, cylinder, contacts, Σratio, max ratio, lubricated, pad

}  // namespace mix::dem::detail
