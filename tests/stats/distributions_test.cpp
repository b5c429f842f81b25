// Studentized range distribution against an independent reference computed here,
// closed forms for k = 2, and published critical values.
//
// The reference shares no code or variables with the library: it integrates
// P(Q <= q) = int_0^inf f_df(s) W_k(q s) ds directly in s (f_df the density of
// sqrt(chi2_df/df)) with composite 20-point Gauss-Legendre on a fixed mesh
// (uniform, dyadically graded towards s = 0, and refined around s = 1 for large
// df), and W_k / 1 - W_k by composite Gauss-Legendre in z on fixed panels, all
// in long double (64-bit mantissa); the infinite-df and k = 2 cases are computed
// in 50-digit arithmetic (Boost.Multiprecision).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include <boost/math/distributions/students_t.hpp>
#include <boost/math/quadrature/gauss.hpp>
#include <boost/math/special_functions/erf.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"

using mix::stats::studentized_range_distribution;
using boost::math::complement;
using big = boost::multiprecision::cpp_bin_float_50;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------
// Reference, long double.
using ld = long double;

struct range_pair {
  ld lower;  // W_k(x)
  ld upper;  // 1 - W_k(x), integrated directly for relative accuracy
};

ld Phi_ld(ld z) { return 0.5L * std::erfc(-z / std::sqrt(2.0L)); }

// Composite Gauss-Legendre over fixed panels [a, a + h] covering [lo, hi] of a
// unimodal integrand, skipping panels where the integrand (at both ends and the
// middle) is below 1e-25 of its largest value at the panel ends: since every
// panel is at least as wide as the integrands' peaks are narrow, this drops
// only mass below 1e-24 relative.
template <class Real, class G, class F>
Real panels(const F& f, Real lo, Real hi, Real h) {
  std::vector<Real> ends;
  for (Real a = lo; a < hi; a += h) ends.push_back(a);
  ends.push_back(hi);
  std::vector<Real> fe(ends.size());
  Real m = 0;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    fe[i] = f(ends[i]);
    if (fe[i] > m) m = fe[i];
  }
  Real sum = 0;
  for (std::size_t i = 0; i + 1 < ends.size(); ++i) {
    const Real cut = m * Real(1e-25);
    if (fe[i] < cut && fe[i + 1] < cut && f(Real((ends[i] + ends[i + 1]) / 2)) < cut) continue;
    sum += G::integrate(f, ends[i], ends[i + 1]);
  }
  return sum;
}

// W_k(x) and U_k(x) for infinite df by composite Gauss-Legendre in z (15-point
// rule on fixed panels of width 0.5 from z = -9), with Phi(z) and phi(z) at the
// nodes computed once per k. W sums the nodes on [-9, 9.5] where its integrand's
// bound k phi Phi^(k-1) exceeds 1e-40; U is summed directly (all nodes up to
// z = 9.5 + x/2, the integrand's peak being near x/2) where it is the smaller
// tail, else taken as 1 - W.
struct range_ref {
  using G = boost::math::quadrature::gauss<ld, 15>;
  ld k;
  std::vector<ld> z, weight_phi, Phi, Phi_pow;  // nodes, k * weight * phi(z), Phi(z), Phi(z)^(k-1)

  explicit range_ref(ld kk) : k(kk) {
    const ld c = 1 / std::sqrt(2 * M_PIl);
    const auto& a = G::abscissa();
    const auto& w = G::weights();
    for (ld lo = -9; lo < 30; lo += 0.5L) {
      for (std::size_t i = 0; i < a.size(); ++i) {
        for (int sign : {-1, 1}) {
          if (i == 0 && sign == 1) continue;  // the centre node once
          const ld zz = lo + 0.25L + sign * 0.25L * a[i];
          z.push_back(zz);
          weight_phi.push_back(k * 0.25L * w[i] * c * std::exp(-zz * zz / 2));
          Phi.push_back(Phi_ld(zz));
          Phi_pow.push_back(std::pow(Phi.back(), k - 1));
        }
      }
    }
  }

  range_pair operator()(ld x) const {
    if (x <= 0) return {0, 1};
    if (x > 40) return {1, 0};  // U < 1e-150: below anything tested here
    ld w = 0;
    for (std::size_t i = 0; i < z.size() && z[i] < 9.5L; ++i) {
      if (weight_phi[i] * Phi_pow[i] < 1e-40L) continue;
      const ld d = Phi[i] - Phi_ld(z[i] - x);
      if (d > 0) w += weight_phi[i] * std::pow(d, k - 1);
    }
    if (w < 0.5L) return {w, 1 - w};
    ld u = 0;
    for (std::size_t i = 0; i < z.size() && z[i] < 9.5L + x / 2; ++i) {
      const ld r = Phi_ld(z[i] - x) / Phi[i];
      u += weight_phi[i] * Phi_pow[i] * -std::expm1((k - 1) * std::log1p(-r));
    }
    return {1 - u, u};
  }
};

// log of the density of s = sqrt(chi2_df / df).
ld log_chi_density(ld s, ld df) {
  const ld a = df / 2;
  return std::log(2.0L) + a * std::log(a) - std::lgamma(a) + (df - 1) * std::log(s) - a * s * s;
}

// P(Q <= q) and P(Q > q) for finite df by a 2-D fixed-mesh quadrature in (s, z).
range_pair tukey_ref(ld q, ld k, ld df) {
  const auto& nodes = boost::math::quadrature::gauss<ld, 20>::abscissa();
  const auto& weights = boost::math::quadrature::gauss<ld, 20>::weights();
  const ld sd = 1 / std::sqrt(2 * df);
  const ld s_max = std::min<ld>(1 + 16 * sd, 10);
  std::set<ld> mesh{0, s_max};
  for (ld s = 0.25L; s < s_max; s += 0.25L) mesh.insert(s);                 // uniform
  for (int j = 1; j <= 40; ++j) mesh.insert(s_max * std::ldexp(1.0L, -j));  // graded towards 0
  for (int j = -16; j <= 16; ++j) {                                        // around the peak
    const ld s = 1 + j * sd;
    if (s > 0 && s < s_max) mesh.insert(s);
  }
  const std::vector<ld> b(mesh.begin(), mesh.end());
  const range_ref range(k);
  range_pair out{0, 0};
  ld total = 0;  // the quadrature of f itself, to normalise (lgamma(df/2) loses digits at df = 1e6)
  auto add = [&](ld s, ld weight) {
    const ld lf = log_chi_density(s, df);
    if (lf < -80) return;  // f < 1e-35
    total += weight * std::exp(lf);
    if (q * s < 1e-12) {  // W < 1e-12 on a set of s of negligible mass
      out.upper += weight * std::exp(lf);
      return;
    }
    const auto r = range(q * s);
    out.lower += weight * std::exp(lf) * r.lower;
    out.upper += weight * std::exp(lf) * r.upper;
  };
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    const ld mid = (b[i] + b[i + 1]) / 2, half = (b[i + 1] - b[i]) / 2;
    for (std::size_t j = 0; j < nodes.size(); ++j) {  // 10 non-negative nodes of the 20-point rule
      add(mid + half * nodes[j], half * weights[j]);
      add(mid - half * nodes[j], half * weights[j]);
    }
  }
  return {out.lower / total, out.upper / total};
}

// ---------------------------------------------------------------------------
// Reference, 50 digits, infinite df: W_k(x) and U_k(x) by composite Gauss-Legendre.
range_pair range_ref_big(double x_in, int k) {
  using G = boost::math::quadrature::gauss<big, 20>;
  const big x = x_in;
  const big c = 1 / sqrt(2 * boost::math::constants::pi<big>());
  const big rt2 = sqrt(big(2));
  auto Phi = [&](const big& z) { return big(boost::math::erfc(big(-z / rt2)) / 2); };
  auto w_integrand = [&](const big& z) {
    const big d = Phi(z) - Phi(z - x);
    return big(k * c * exp(-z * z / 2) * pow(d, k - 1));
  };
  auto u_integrand = [&](const big& z) {
    const big pz = Phi(z);
    const big r = Phi(z - x) / pz;
    return big(-k * c * exp(-z * z / 2) * pow(pz, k - 1) * boost::math::expm1(big((k - 1) * boost::math::log1p(big(-r)))));
  };
  const big lo = panels<big, G>(w_integrand, big(-10), big(10), big(0.5));
  const big up = panels<big, G>(u_integrand, big(-10), big(10 + x / 2), big(0.5));
  return {static_cast<ld>(lo), static_cast<ld>(up)};
}

double rel_err(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

}  // namespace

TEST_CASE("k = 2 matches the Student t and normal closed forms", "[distributions][tukey]") {
  // For two means, P(Q <= q) = 2 T_df(q / sqrt 2) - 1, and for infinite df
  // P(Q <= q) = 2 Phi(q / sqrt 2) - 1 = erf(q / 2). Reference in 50 digits.
  const double dfs[] = {1, 1.5, 2, 3, 7.3, 10, 30, 120, 750, 1e4, 1e6};
  const double qs[] = {0.05, 0.5, 1, 2, 2.77, 3.5, 5, 8, 15, 40, 300};
  double worst_abs = 0, worst_rel = 0;
  for (double df : dfs) {
    const boost::math::students_t_distribution<big> t{big(df)};
    const studentized_range_distribution dist(2, df);
    for (double q : qs) {
      const big x = big(q) / sqrt(big(2));
      const double upper = static_cast<double>(2 * boost::math::cdf(complement(t, x)));
      const double lower = static_cast<double>(2 * boost::math::cdf(t, x) - 1);
      const double got_upper = cdf(complement(dist, q));
      const double got_lower = cdf(dist, q);
      INFO("df = " << df << ", q = " << q << ", upper tail " << upper);
      CHECK(std::fabs(got_upper - upper) <= 1e-12);
      CHECK(std::fabs(got_lower - lower) <= 1e-12);
      if (upper < 1e-300) continue;  // underflows
      CHECK(rel_err(got_upper, upper) <= 1e-11);
      worst_abs = std::max({worst_abs, std::fabs(got_upper - upper), std::fabs(got_lower - lower)});
      worst_rel = std::max(worst_rel, rel_err(got_upper, upper));
    }
  }
  const studentized_range_distribution normal(2, kInf);
  for (double q : {0.01, 0.3, 1.0, 2.772, 4.0, 10.0, 20.0, 30.0}) {
    const big upper = boost::math::erfc(big(q) / 2);
    INFO("df = inf, q = " << q);
    CHECK(rel_err(cdf(complement(normal, q)), static_cast<double>(upper)) <= 1e-11);
    CHECK(std::fabs(cdf(normal, q) - static_cast<double>(1 - upper)) <= 1e-14);
  }
  WARN("k = 2: worst abs error " << worst_abs << ", worst relative error of the upper tail " << worst_rel);
}

TEST_CASE("infinite df against a 50-digit quadrature", "[distributions][tukey]") {
  struct point { int k; double q; };
  const point points[] = {{3, 3.314}, {10, 4.474}, {50, 2.5}, {200, 5.0}, {200, 12.0}};
  for (const auto& pt : points) {
    const auto ref = range_ref_big(pt.q, pt.k);
    const studentized_range_distribution dist(pt.k, kInf);
    INFO("k = " << pt.k << ", q = " << pt.q << ", reference upper tail " << static_cast<double>(ref.upper));
    CHECK(std::fabs(cdf(dist, pt.q) - static_cast<double>(ref.lower)) <= 1e-12);
    CHECK(rel_err(cdf(complement(dist, pt.q)), static_cast<double>(ref.upper)) <= 1e-10);
    // Quantile of the reference probability gives back q.
    CHECK(rel_err(quantile(complement(dist, static_cast<double>(ref.upper))), pt.q) <= 1e-8);
  }
}

TEST_CASE("finite df against an independent 2-D quadrature", "[distributions][tukey]") {
  struct point { double k, df, q; };
  const point points[] = {
      {3, 10, 3.877}, {10, 60, 4.646}, {3, 1, 2.0},      {4, 2, 30.0},   {20, 5, 1.5},
      {150, 750, 5.8}, {150, 750, 8.5}, {200, 1e6, 6.0}, {200, 3, 20.0},
  };
  double worst_abs = 0, worst_rel = 0, worst_q = 0;
  for (const auto& pt : points) {
    const auto ref = tukey_ref(pt.q, pt.k, pt.df);
    const studentized_range_distribution dist(pt.k, pt.df);
    const double lower = cdf(dist, pt.q), upper = cdf(complement(dist, pt.q));
    worst_abs = std::max({worst_abs, std::fabs(lower - static_cast<double>(ref.lower)),
                          std::fabs(upper - static_cast<double>(ref.upper))});
    worst_rel = std::max(worst_rel, rel_err(upper, static_cast<double>(ref.upper)));
    worst_q = std::max(worst_q, rel_err(quantile(complement(dist, static_cast<double>(ref.upper))), pt.q));
    INFO("k = " << pt.k << ", df = " << pt.df << ", q = " << pt.q << ": reference lower "
                << static_cast<double>(ref.lower) << ", upper " << static_cast<double>(ref.upper) << "; got "
                << lower << ", " << upper);
    CHECK(std::fabs(static_cast<double>(ref.lower + ref.upper) - 1) <= 1e-15);  // the reference itself
    CHECK(std::fabs(lower - static_cast<double>(ref.lower)) <= 1e-10);
    CHECK(std::fabs(upper - static_cast<double>(ref.upper)) <= 1e-10);
    CHECK(rel_err(upper, static_cast<double>(ref.upper)) <= 1e-9);
    const double p_ref = static_cast<double>(ref.upper);
    CHECK(rel_err(quantile(complement(dist, p_ref)), pt.q) <= 1e-8);
    if (ref.lower < 0.5) CHECK(rel_err(quantile(dist, static_cast<double>(ref.lower)), pt.q) <= 1e-8);
  }
  WARN("finite df: worst abs error " << worst_abs << ", worst relative error of the upper tail " << worst_rel
                                     << ", worst relative error of the quantile " << worst_q);
}

TEST_CASE("published critical values q_alpha(k, df)", "[distributions][tukey]") {
  // Upper 5% and 1% points as printed (3 decimals) in the standard tables
  // (Harter 1960; reproduced e.g. in Montgomery, Design and Analysis of
  // Experiments, Table VII). The 2-D reference above confirms P at several of
  // them independently.
  struct entry { double alpha, k, df, q; };
  const entry table[] = {
      {0.05, 2, 10, 3.151},  {0.05, 3, 10, 3.877},  {0.05, 5, 10, 4.654},  {0.05, 5, 20, 4.232},
      {0.05, 10, 60, 4.646}, {0.05, 2, kInf, 2.772}, {0.05, 3, kInf, 3.314}, {0.05, 10, kInf, 4.474},
      {0.05, 3, 5, 4.602},   {0.05, 2, 1, 17.97},   {0.01, 3, 10, 5.270},  {0.01, 2, 10, 4.482},
      {0.01, 2, kInf, 3.643}, {0.01, 3, kInf, 4.120},
  };
  for (const auto& e : table) {
    const studentized_range_distribution dist(e.k, e.df);
    const double q = quantile(complement(dist, e.alpha));
    INFO("q_" << e.alpha << "(" << e.k << ", " << e.df << ") = " << q << ", printed " << e.q);
    const double half_unit = e.q >= 10 ? 0.005 : 0.0005;  // printed to 4 significant digits
    CHECK(std::fabs(q - e.q) <= half_unit + 1e-9);
  }
}

TEST_CASE("invariants: monotone, complementary, quantile inverts cdf", "[distributions][tukey]") {
  for (double k : {2.0, 3.0, 17.0, 150.0, 200.0}) {
    for (double df : {1.0, 4.5, 30.0, 750.0, 1e6, kInf}) {
      const studentized_range_distribution dist(k, df);
      INFO("k = " << k << ", df = " << df);
      double prev = 0;
      for (double q = 0.25; q < 30; q *= 1.25) {
        const double lo = cdf(dist, q), up = cdf(complement(dist, q));
        CHECK(lo >= prev);
        CHECK(std::fabs(lo + up - 1) <= 1e-12);  // two separate integrals
        prev = lo;
        if (up > 1e-300 && up < 0.5) CHECK(rel_err(quantile(complement(dist, up)), q) <= 1e-9);
        if (lo > 1e-300 && lo <= 0.5) CHECK(rel_err(quantile(dist, lo), q) <= 1e-9);
      }
      CHECK(cdf(dist, 0.0) == 0.0);
      CHECK(cdf(complement(dist, 0.0)) == 1.0);
      CHECK(cdf(dist, kInf) == 1.0);
      CHECK(quantile(dist, 0.0) == 0.0);
      CHECK(quantile(complement(dist, 0.0)) == kInf);
    }
  }
  // Critical values grow with k and shrink with df; large df tends to infinite df.
  double prev_k = 0;
  for (double k : {2.0, 5.0, 20.0, 100.0, 200.0}) {
    const double q = mix::stats::qtukey_upper(0.05, k, 40);
    CHECK(q > prev_k);
    prev_k = q;
  }
  double prev_df = kInf;
  for (double df : {1.0, 2.0, 5.0, 20.0, 100.0, 1e4, kInf}) {
    const double q = mix::stats::qtukey_upper(0.05, 200, df);
    CHECK(q < prev_df);
    prev_df = q;
  }
  const studentized_range_distribution big_df(200, 1e6), inf_df(200, kInf);
  for (double q : {5.0, 6.0, 7.0}) CHECK(std::fabs(cdf(big_df, q) - cdf(inf_df, q)) < 1e-5);
  // Wrappers agree with the distribution object.
  CHECK(mix::stats::ptukey_upper(4.0, 6, 33) == cdf(complement(studentized_range_distribution(6, 33), 4.0)));
  CHECK(mix::stats::ptukey(4.0, 6, 33) == cdf(studentized_range_distribution(6, 33), 4.0));
  CHECK(rel_err(mix::stats::qtukey(0.95, 6, 33), mix::stats::qtukey_upper(0.05, 6, 33)) <= 1e-12);
}

TEST_CASE("random stress: extreme q and df stay consistent", "[distributions][tukey]") {
  // Seeded random (k, df, q) over q in [1e-300, 1e300] and df in [1, 1e7] (some
  // infinite): probabilities in [0, 1], the two tails adding up to one, and
  // quantiles returning their probability, with no failure anywhere.
  std::mt19937_64 rng(20261212);
  std::uniform_real_distribution<double> unit(0, 1);
  const double ks[] = {2, 7, 50, 200};
  double worst = 0;
  for (int i = 0; i < 3000; ++i) {
    const double k = ks[i % 4];
    const double df = unit(rng) < 0.05 ? kInf : std::exp(unit(rng) * std::log(1e7));
    const double q = std::exp((unit(rng) * 600 - 300) * std::log(10.0));
    const studentized_range_distribution dist(k, df);
    const double lo = cdf(dist, q), up = cdf(complement(dist, q));
    INFO("k = " << k << ", df = " << df << ", q = " << q);
    REQUIRE(lo >= 0);
    REQUIRE(up <= 1);
    REQUIRE(std::fabs(lo + up - 1) <= 1e-12);
    worst = std::max(worst, std::fabs(lo + up - 1));
    if (i % 10 == 0) {
      const double p = std::exp(unit(rng) * std::log(1e-300));
      const double qp = quantile(complement(dist, p));
      INFO("p = " << p << ", quantile " << qp);
      CHECK(rel_err(cdf(complement(dist, qp)), p) <= 1e-8);
    }
  }
  WARN("random stress: worst |P + (1 - P) - 1| = " << worst);
}

TEST_CASE("tiny upper tails keep relative accuracy", "[distributions][tukey]") {
  // k = 2: P(Q > q) = 2 P(T > q/sqrt 2) in 50 digits, far into the tail.
  for (double df : {5.0, 750.0}) {
    const boost::math::students_t_distribution<big> t{big(df)};
    const studentized_range_distribution dist(2, df);
    for (double q : {20.0, 60.0, 200.0}) {
      const double ref = static_cast<double>(2 * boost::math::cdf(complement(t, big(q) / sqrt(big(2)))));
      if (ref < 1e-290) continue;
      INFO("df = " << df << ", q = " << q << ", reference " << ref);
      CHECK(rel_err(cdf(complement(dist, q)), ref) <= 1e-9);
    }
  }
  // k = 10, infinite df, q = 20: upper tail ~ 1e-43 against the 50-digit reference.
  const auto ref = range_ref_big(20.0, 10);
  CHECK(rel_err(cdf(complement(studentized_range_distribution(10, kInf), 20.0)), static_cast<double>(ref.upper)) <=
        1e-9);
}

TEST_CASE("pdf is the derivative of the cdf", "[distributions][tukey]") {
  // k = 2: density sqrt(2) t_df(q / sqrt 2).
  for (double df : {1.0, 10.0, 1e5}) {
    const boost::math::students_t t(df);
    const studentized_range_distribution dist(2, df);
    for (double q : {0.5, 2.0, 6.0}) {
      INFO("df = " << df << ", q = " << q);
      CHECK(rel_err(pdf(dist, q), std::sqrt(2.0) * boost::math::pdf(t, q / std::sqrt(2.0))) <= 1e-9);
    }
  }
  const studentized_range_distribution dist(12, 25);
  for (double q : {2.0, 4.5, 7.0}) {
    const double h = 1e-4;
    const double numeric = (cdf(dist, q + h) - cdf(dist, q - h)) / (2 * h);
    CHECK(rel_err(pdf(dist, q), numeric) <= 1e-6);
  }
}

TEST_CASE("bad parameters are input errors", "[distributions][tukey]") {
  CHECK_THROWS_AS(studentized_range_distribution(1, 10), mix::InputError);
  CHECK_THROWS_AS(studentized_range_distribution(201, 10), mix::InputError);
  CHECK_THROWS_AS(studentized_range_distribution(2.5, 10), mix::InputError);
  CHECK_THROWS_AS(studentized_range_distribution(3, 0.5), mix::InputError);
  CHECK_THROWS_AS(studentized_range_distribution(3, std::nan("")), mix::InputError);
  CHECK_THROWS_WITH(studentized_range_distribution(1, 10), Catch::Contains("number of means"));
  const studentized_range_distribution dist(3, 10);
  CHECK_THROWS_AS(quantile(dist, 1.5), mix::InputError);
  CHECK_THROWS_AS(quantile(complement(dist, -0.1)), mix::InputError);
}

TEST_CASE("F and t helpers", "[distributions]") {
  // F(2, 12) upper 5% point 3.885 and t(10) 97.5% point 2.228 (standard tables).
  CHECK(mix::stats::fisher_f_critical(0.05, 2, 12) == Approx(3.8853).margin(5e-5));
  CHECK(mix::stats::fisher_f_upper(3.8853, 2, 12) == Approx(0.05).margin(1e-5));
  // F(2, df2) upper tail has the closed form (1 + 2 f / df2)^(-df2 / 2).
  CHECK(mix::stats::fisher_f_upper(4.0, 2, 9) == Approx(std::pow(1 + 8.0 / 9, -4.5)).epsilon(1e-13));
  CHECK(mix::stats::student_t_quantile(0.975, 10) == Approx(2.2281).margin(5e-5));
  // t with 1 df is Cauchy: P(|T| > 1) = 1/2.
  CHECK(mix::stats::student_t_two_sided_p(-1.0, 1) == Approx(0.5).epsilon(1e-14));
}

TEST_CASE("F and t tails: R's values and the stated edge-case policy", "[distributions]") {
  using namespace mix::stats;
  const double inf = std::numeric_limits<double>::infinity();
  // R 4.2:
  //   options(digits = 17)
  //   pf(3.5, 3, 20, lower.tail = FALSE)        # 0.034493103885124429
  //   qf(0.01, 4, 7.5, lower.tail = FALSE)      # 7.385066485954101978
  //   pchisq(3 * 2.6, 3, lower.tail = FALSE)    # 0.050331097859853346  (F(3, Inf) upper at 2.6)
  //   qchisq(0.05, 3, lower.tail = FALSE) / 3   # 2.604909301083726536  (F(3, Inf) 5% point)
  //   pt(2.1, 7.3, lower.tail = FALSE)          # 0.036123356712426676
  //   pt(-2.1, 7.3)                             # 0.036123356712426676
  //   2 * pt(-3.3, 4)                           # 0.029933420084126069
  //   qt(0.9, 6.5)                              # 1.426285955450522502
  //   qt(1e-12, 12, lower.tail = FALSE)         # 28.687656649331756853
  //   pnorm(1.7, lower.tail = FALSE)            # 0.044565462758543041  (t with Inf df)
  //   qnorm(0.995)                              # 2.575829303548899940
  CHECK(fisher_f_upper(3.5, 3, 20) == Approx(0.034493103885124429).epsilon(1e-13));
  CHECK(fisher_f_critical(0.01, 4, 7.5) == Approx(7.385066485954101978).epsilon(1e-12));
  CHECK(fisher_f_upper(2.6, 3, inf) == Approx(0.050331097859853346).epsilon(1e-13));
  CHECK(fisher_f_critical(0.05, 3, inf) == Approx(2.604909301083726536).epsilon(1e-12));
  CHECK(student_t_upper(2.1, 7.3) == Approx(0.036123356712426676).epsilon(1e-12));
  CHECK(student_t_lower(-2.1, 7.3) == Approx(0.036123356712426676).epsilon(1e-12));
  CHECK(student_t_two_sided_p(3.3, 4) == Approx(0.029933420084126069).epsilon(1e-12));
  CHECK(student_t_quantile(0.9, 6.5) == Approx(1.426285955450522502).epsilon(1e-12));
  CHECK(student_t_upper_quantile(1e-12, 12) == Approx(28.687656649331756853).epsilon(1e-11));
  CHECK(student_t_upper(1.7, inf) == Approx(0.044565462758543041).epsilon(1e-13));
  CHECK(student_t_quantile(0.995, inf) == Approx(2.575829303548899940).epsilon(1e-13));
  // Limits and NaN.
  CHECK(fisher_f_upper(0, 2, 5) == 1.0);
  CHECK(fisher_f_upper(-1, 2, 5) == 1.0);
  CHECK(fisher_f_upper(inf, 2, 5) == 0.0);
  CHECK(std::isnan(fisher_f_upper(std::nan(""), 2, 5)));
  CHECK(student_t_upper(inf, 3) == 0.0);
  CHECK(student_t_upper(-inf, 3) == 1.0);
  CHECK(std::isnan(student_t_two_sided_p(std::nan(""), 3)));
  // Bad arguments are InputErrors naming the function and argument, never std::domain_error.
  CHECK_THROWS_WITH(fisher_f_upper(1, 0, 5), Catch::Contains("fisher_f_upper") && Catch::Contains("df1"));
  CHECK_THROWS_AS(fisher_f_upper(1, 2, std::nan("")), mix::InputError);
  CHECK_THROWS_AS(fisher_f_critical(1.0, 2, 5), mix::InputError);
  CHECK_THROWS_AS(student_t_quantile(0.0, 5), mix::InputError);
  CHECK_THROWS_AS(student_t_quantile(0.5, -1), mix::InputError);
  CHECK_THROWS_WITH(student_t_upper_quantile(2.0, 5), Catch::Contains("alpha"));
  CHECK_THROWS_AS(student_t_upper(1.0, 0), mix::InputError);
}
