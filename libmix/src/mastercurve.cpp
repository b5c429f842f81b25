#include "mix/mastercurve.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "mix/error.hpp"
#include "mix/stats/distributions.hpp"
#include "mix/fit.hpp"

namespace mix::mastercurve {

namespace {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using Index = Eigen::Index;

constexpr double kelvin = -absolute_zero_C;
constexpr double gas_constant = 8.314462618;  // J/(mol K)
const double log10_60 = std::log10(60.0);
constexpr double c2_upper = 1000.0;  // °C, WLF/Kaelble C2 limit
constexpr double delta_span = 3.0;   // decades: lowest sigmoid asymptote allowed below the data

// ---- curve models: y = log10 modulus as a function of X = log10 reduced x --------

std::size_t curve_size(Model m) {
  switch (m) {
    case Model::sigmoid: return 4;
    case Model::richards: return 5;
    case Model::power: return 2;
    case Model::polynomial: return 3;
    case Model::cam: return 4;
  }
  return 0;
}

std::vector<std::string> curve_names(Model m) {
  switch (m) {
    case Model::sigmoid: return {"delta", "alpha", "beta", "gamma"};
    case Model::richards: return {"delta", "alpha", "beta", "gamma", "lambda"};
    case Model::power: return {"log_S60", "m"};
    case Model::polynomial: return {"A", "B", "C"};
    case Model::cam: return {"log_Sg", "log_tau", "v", "w"};
  }
  return {};
}

std::vector<std::string> curve_units(Model m, const std::string& unit) {
  const std::string lu = "log10 " + unit;
  switch (m) {
    case Model::sigmoid: return {lu, "log10", "-", "1/decade"};
    case Model::richards: return {lu, "log10", "-", "1/decade", "-"};
    case Model::power: return {lu, "-"};
    case Model::polynomial: return {lu, "-", "1/decade"};
    case Model::cam: return {lu, "log10 s", "-", "-"};
  }
  return {};
}

// log(1 + lambda e^u) without overflow.
double log1p_scaled_exp(double lambda, double u) {
  if (u > 30.0) return std::log(lambda) + u + std::log1p(std::exp(-u) / lambda);
  return std::log1p(lambda * std::exp(u));
}

// 1 / (1 + e^u) without overflow.
double logistic_of_minus(double u) {
  if (u >= 0) {
    const double e = std::exp(-u);
    return e / (1.0 + e);
  }
  return 1.0 / (1.0 + std::exp(u));
}

double curve_value(Model m, const double* c, double X) {
  switch (m) {
    case Model::sigmoid: return c[0] + c[1] * logistic_of_minus(c[2] + c[3] * X);
    case Model::richards: {
      // (1 + lambda e^u)^(-1/lambda)
      const double u = c[2] + c[3] * X;
      return c[0] + c[1] * std::exp(-log1p_scaled_exp(c[4], u) / c[4]);
    }
    case Model::power: return c[0] - c[1] * (X - log10_60);
    case Model::polynomial: {
      const double L = X - log10_60;
      return c[0] + c[1] * L + c[2] * L * L;
    }
    case Model::cam: {
      // log10(1 + 10^(v (X - log_tau)))
      const double z = c[2] * (X - c[1]) * std::numbers::ln10;
      const double l = (z > 30.0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z))) / std::numbers::ln10;
      return c[0] - c[3] / c[2] * l;
    }
  }
  return NAN;
}

// d y / d X: for creep curves the m-value is its negative (AASHTO T 313).
double curve_slope(Model m, const double* c, double X) {
  switch (m) {
    case Model::sigmoid: {
      const double u = c[2] + c[3] * X;
      const double s = logistic_of_minus(u);  // 1/(1+e^u)
      return -c[1] * c[3] * s * (1.0 - s);
    }
    case Model::richards: {
      const double u = c[2] + c[3] * X;
      // -alpha gamma e^u (1 + lambda e^u)^(-1/lambda - 1)
      return -c[1] * c[3] * std::exp(u - (1.0 / c[4] + 1.0) * log1p_scaled_exp(c[4], u));
    }
    case Model::power: return -c[1];
    case Model::polynomial: return c[1] + 2.0 * c[2] * (X - log10_60);
    case Model::cam: {
      const double z = c[2] * (X - c[1]) * std::numbers::ln10;
      const double frac = logistic_of_minus(-z);  // z'/(1+z') with z' = e^z
      return -c[3] * frac;
    }
  }
  return NAN;
}

// d y / d c_j for the curve parameters (g sized curve_size) and d y / d X.
void curve_gradient(Model m, const double* c, double X, double* g, double* dX) {
  switch (m) {
    case Model::sigmoid: {
      const double L = logistic_of_minus(c[2] + c[3] * X);
      const double dLdu = -L * (1.0 - L);
      g[0] = 1.0;
      g[1] = L;
      g[2] = c[1] * dLdu;
      g[3] = c[1] * dLdu * X;
      *dX = c[1] * dLdu * c[3];
      return;
    }
    case Model::richards: {
      const double u = c[2] + c[3] * X, lam = c[4];
      const double q = log1p_scaled_exp(lam, u);
      const double G = std::exp(-q / lam);
      const double eu_over = 1.0 / (std::exp(-u) + lam);  // e^u / (1 + lambda e^u)
      const double dGdu = -G * eu_over;
      g[0] = 1.0;
      g[1] = G;
      g[2] = c[1] * dGdu;
      g[3] = c[1] * dGdu * X;
      g[4] = c[1] * G * (q / (lam * lam) - eu_over / lam);
      *dX = c[1] * dGdu * c[3];
      return;
    }
    case Model::power:
      g[0] = 1.0;
      g[1] = -(X - log10_60);
      *dX = -c[1];
      return;
    case Model::polynomial: {
      const double L = X - log10_60;
      g[0] = 1.0;
      g[1] = L;
      g[2] = L * L;
      *dX = c[1] + 2.0 * c[2] * L;
      return;
    }
    case Model::cam: {
      const double z = c[2] * (X - c[1]) * std::numbers::ln10;
      const double ell = (z > 30.0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z))) / std::numbers::ln10;
      const double sg = logistic_of_minus(-z);
      g[0] = 1.0;
      g[1] = c[3] * sg;
      g[2] = c[3] / (c[2] * c[2]) * ell - c[3] / c[2] * sg * (X - c[1]);
      g[3] = -ell / c[2];
      *dX = -c[3] * sg;
      return;
    }
  }
}

// ---- shift factors ---------------------------------------------------------------

double arrhenius_factor(double T, double tref) {
  // log10 aT per kJ/mol of activation energy.
  return 1000.0 / (std::numbers::ln10 * gas_constant) * (1.0 / (T + kelvin) - 1.0 / (tref + kelvin));
}

std::size_t needed_temperatures(Shift s, std::size_t tested) {
  switch (s) {
    case Shift::free: return std::max<std::size_t>(tested, 1);
    case Shift::arrhenius: return 2;
    case Shift::polynomial:
    case Shift::wlf:
    case Shift::kaelble: return 3;
  }
  return 1;
}

std::string temperature_text(double t) { return fmt::format("{:g}", t); }

double shift_value(const Curve& cv, const double* s, double T) {
  const double d = T - cv.tref_C;
  if (d == 0.0) return 0.0;  // log10 aT(Tref) = 0 exactly (no -0)
  switch (cv.shift) {
    case Shift::free: {
      for (std::size_t j = 0; j < cv.shift_temperatures_C.size(); ++j)
        if (cv.shift_temperatures_C[j] == T) return s[j];
      std::string known = temperature_text(cv.tref_C);
      for (double t : cv.shift_temperatures_C) known += ", " + temperature_text(t);
      throw InputError(fmt::format("free shift factors are known only at the tested temperatures ({} °C), not at {} °C; "
                                   "refit with Options::shift polynomial, wlf, arrhenius or kaelble to interpolate",
                                   known, temperature_text(T)));
    }
    case Shift::polynomial: return s[0] * d + s[1] * d * d;
    case Shift::wlf: return -s[0] * d / (s[1] + d);
    case Shift::arrhenius: return s[0] * arrhenius_factor(T, cv.tref_C);
    case Shift::kaelble: return -s[0] * d / (s[1] + std::abs(d));
  }
  return NAN;
}

// d log10 aT / d s_j.
void shift_gradient(const Curve& cv, const double* s, double T, double* g) {
  const double d = T - cv.tref_C;
  switch (cv.shift) {
    case Shift::free:
      for (std::size_t j = 0; j < cv.shift_temperatures_C.size(); ++j) g[j] = cv.shift_temperatures_C[j] == T ? 1.0 : 0.0;
      return;
    case Shift::polynomial:
      g[0] = d;
      g[1] = d * d;
      return;
    case Shift::wlf:
    case Shift::kaelble: {
      const double den = s[1] + (cv.shift == Shift::wlf ? d : std::abs(d));
      g[0] = -d / den;
      g[1] = s[0] * d / (den * den);
      return;
    }
    case Shift::arrhenius: g[0] = arrhenius_factor(T, cv.tref_C); return;
  }
}

// E*: f_r = f a_T; creep: t_r = t / a_T.
double reduced_log(const Curve& cv, double log_x, double log_aT) {
  return is_creep(cv.model) ? log_x - log_aT : log_x + log_aT;
}

double model_log(const Curve& cv, const Vector& p, double T, double log_x) {
  const double* c = p.data();
  const double* s = c + curve_size(cv.model);
  return curve_value(cv.model, c, reduced_log(cv, log_x, shift_value(cv, s, T)));
}

// ---- small linear least squares for starting values -----------------------------

// Solves min |A b - y| (QR); returns the residual sum of squares, NaN if rank deficient.
double linear_ls(const Matrix& A, const Vector& y, Vector& b) {
  Eigen::ColPivHouseholderQR<Matrix> qr(A);
  if (qr.rank() < A.cols()) return NAN;
  b = qr.solve(y);
  return (A * b - y).squaredNorm();
}

struct Data {
  std::vector<double> T, lx, ly;       // per point
  std::vector<double> temps;           // distinct, ascending
  std::vector<std::size_t> ti;         // temperature index of each point
  std::size_t n() const { return ly.size(); }
};

// Horizontal shift (in log10 x) of the colder temperature j relative to the warmer
// j + 1 that lets one quadratic in X describe both sets best (grid, then refined).
double pair_shift(const Data& d, std::size_t j, double sign) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < d.n(); ++i)
    if (d.ti[i] == j || d.ti[i] == j + 1) rows.push_back(i);
  const Index m = static_cast<Index>(rows.size());
  auto sse = [&](double delta) {
    Matrix A(m, 3);
    Vector y(m), b;
    for (Index r = 0; r < m; ++r) {
      const std::size_t i = rows[static_cast<std::size_t>(r)];
      const double X = d.lx[i] + (d.ti[i] == j ? sign * delta : 0.0);
      A(r, 0) = 1.0;
      A(r, 1) = X;
      A(r, 2) = X * X;
      y[r] = d.ly[i];
    }
    const double s = linear_ls(A, y, b);
    return std::isfinite(s) ? s : std::numeric_limits<double>::infinity();
  };
  double best = 0.0, best_s = std::numeric_limits<double>::infinity();
  for (double delta = -2.0; delta <= 12.0 + 1e-9; delta += 0.05) {
    const double s = sse(delta);
    if (s < best_s) best_s = s, best = delta;
  }
  double step = 0.025;
  for (int it = 0; it < 30; ++it, step *= 0.5) {
    const double a = sse(best - step), b = sse(best + step);
    if (a < best_s) best_s = a, best -= step;
    else if (b < best_s) best_s = b, best += step;
  }
  return best;
}

// Shift estimates per distinct temperature relative to the temperature `ref`.
std::vector<double> pairwise_shifts(const Data& d, std::size_t ref, double sign) {
  const std::size_t nt = d.temps.size();
  std::vector<double> s(nt, 0.0);
  for (std::size_t j = nt - 1; j-- > 0;) s[j] = s[j + 1] + pair_shift(d, j, sign);
  const double at_ref = s[ref];
  for (double& v : s) v -= at_ref;
  return s;
}

// Starting curve parameters for data already on reduced X.
Vector curve_start(Model m, const std::vector<double>& X, const std::vector<double>& y) {
  const Index n = static_cast<Index>(y.size());
  Vector yv = Eigen::Map<const Vector>(y.data(), n);
  const double xmin = *std::min_element(X.begin(), X.end()), xmax = *std::max_element(X.begin(), X.end());
  Vector best;
  double best_s = std::numeric_limits<double>::infinity();
  switch (m) {
    case Model::sigmoid:
    case Model::richards: {
      // Grid over slope gamma and inflection point X_c = -beta/gamma; delta, alpha
      // (linear given beta, gamma) by least squares with alpha > 0.
      for (int gi = 0; gi < 16; ++gi) {
        const double gamma = -0.15 - 0.1 * gi;
        for (int ci = 0; ci <= 30; ++ci) {
          const double xc = xmin - 4.0 + (xmax - xmin + 8.0) * ci / 30.0;
          const double beta = -gamma * xc;
          Matrix A(n, 2);
          for (Index i = 0; i < n; ++i) {
            A(i, 0) = 1.0;
            A(i, 1) = logistic_of_minus(beta + gamma * X[static_cast<std::size_t>(i)]);
          }
          Vector b;
          const double s = linear_ls(A, yv, b);
          if (!std::isfinite(s) || !(b[1] > 0.0) || s >= best_s) continue;
          best_s = s;
          best.resize(static_cast<Index>(curve_size(m)));
          best.head(4) << b[0], b[1], beta, gamma;
          if (m == Model::richards) best[4] = 1.0;
        }
      }
      break;
    }
    case Model::power:
    case Model::polynomial: {
      const Index q = m == Model::power ? 2 : 3;
      Matrix A(n, q);
      for (Index i = 0; i < n; ++i) {
        const double L = X[static_cast<std::size_t>(i)] - log10_60;
        for (Index j = 0; j < q; ++j) A(i, j) = std::pow(L, static_cast<double>(j));
      }
      Vector b;
      if (std::isfinite(linear_ls(A, yv, b))) {
        best = b;
        if (m == Model::power) best[1] = -b[1];
      }
      break;
    }
    case Model::cam: {
      // Grid over log_tau and v; log_Sg and w/v are then linear.
      for (int ti = 0; ti <= 40; ++ti) {
        const double ltau = xmin - 6.0 + (xmax - xmin + 8.0) * ti / 40.0;
        for (double v : {0.1, 0.2, 0.35, 0.5, 0.75, 1.0, 1.5}) {
          Matrix A(n, 2);
          for (Index i = 0; i < n; ++i) {
            const double z = v * (X[static_cast<std::size_t>(i)] - ltau) * std::numbers::ln10;
            A(i, 0) = 1.0;
            A(i, 1) = -(z > 30.0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z))) / std::numbers::ln10;
          }
          Vector b;
          const double s = linear_ls(A, yv, b);
          if (!std::isfinite(s) || !(b[1] > 0.0) || s >= best_s) continue;
          best_s = s;
          best.resize(4);
          best << b[0], ltau, v, b[1] * v;
        }
      }
      break;
    }
  }
  if (best.size() == 0) throw NumericalError("no starting values found for the master curve");
  return best;
}

// Shift parameters that reproduce per-temperature estimates s_k (relative to a
// temperature that may differ from Tref: then a constant is absorbed, returned in *c).
Vector shift_start(const Curve& cv, const Data& d, const std::vector<double>& s, bool with_constant, double* c) {
  const Index nt = static_cast<Index>(d.temps.size());
  Vector y = Eigen::Map<const Vector>(s.data(), nt);
  Vector out;
  *c = 0.0;
  const double tr = cv.tref_C;
  switch (cv.shift) {
    case Shift::free: {
      out.resize(static_cast<Index>(cv.shift_temperatures_C.size()));
      for (std::size_t j = 0; j < cv.shift_temperatures_C.size(); ++j)
        for (std::size_t k = 0; k < d.temps.size(); ++k)
          if (d.temps[k] == cv.shift_temperatures_C[j]) out[static_cast<Index>(j)] = s[k];
      return out;
    }
    case Shift::polynomial:
    case Shift::arrhenius: {
      const Index q = cv.shift == Shift::polynomial ? 2 : 1;
      Matrix A(nt, q + (with_constant ? 1 : 0));
      for (Index k = 0; k < nt; ++k) {
        const double T = d.temps[static_cast<std::size_t>(k)];
        if (q == 2) {
          A(k, 0) = T - tr;
          A(k, 1) = (T - tr) * (T - tr);
        } else {
          A(k, 0) = arrhenius_factor(T, tr);
        }
        if (with_constant) A(k, q) = 1.0;
      }
      Vector b;
      if (!std::isfinite(linear_ls(A, y, b))) b = Vector::Zero(A.cols());
      out = b.head(q);
      if (with_constant) *c = b[q];
      return out;
    }
    case Shift::wlf:
    case Shift::kaelble: {
      const bool wlf = cv.shift == Shift::wlf;
      double lower = 0.0;
      for (double T : d.temps) lower = std::max(lower, wlf ? tr - T : -std::abs(T - tr));
      double best_s = std::numeric_limits<double>::infinity();
      for (double add : {2.0, 5.0, 10.0, 20.0, 35.0, 50.0, 75.0, 100.0, 150.0, 250.0, 500.0, 900.0}) {
        const double c2 = lower + add;
        Matrix A(nt, with_constant ? 2 : 1);
        for (Index k = 0; k < nt; ++k) {
          const double dT = d.temps[static_cast<std::size_t>(k)] - tr;
          A(k, 0) = -dT / (c2 + (wlf ? dT : std::abs(dT)));
          if (with_constant) A(k, 1) = 1.0;
        }
        Vector b;
        const double sse = linear_ls(A, y, b);
        if (!std::isfinite(sse) || sse >= best_s) continue;
        best_s = sse;
        out.resize(2);
        out << b[0], c2;
        *c = with_constant ? b[1] : 0.0;
      }
      if (out.size() == 0) out = (Vector(2) << 10.0, lower + 50.0).finished();
      return out;
    }
  }
  return out;
}

void shift_bounds(const Curve& cv, const Data& d, std::vector<double>& lo, std::vector<double>& hi) {
  const std::size_t nc = curve_size(cv.model);
  lo.assign(cv.names.size(), -fit::inf);
  hi.assign(cv.names.size(), fit::inf);
  if (cv.model == Model::richards) lo[4] = 0.0;                 // lambda > 0
  if (cv.model == Model::cam) lo[2] = 0.0, lo[3] = 0.0;          // v, w > 0
  if (cv.shift == Shift::wlf || cv.shift == Shift::kaelble) {
    // Denominator positive at every tested temperature.
    double lower = -fit::inf;
    for (double T : d.temps)
      lower = std::max(lower, cv.shift == Shift::wlf ? cv.tref_C - T : -std::abs(T - cv.tref_C));
    lo[nc + 1] = lower;
  }
}

fit::Problem make_problem(const Curve& cv, const Data& d) {
  fit::Problem pr;
  pr.n_residuals = d.n();
  pr.names = cv.names;
  pr.observations = d.ly;
  pr.residuals = [&cv, &d](const Vector& p, Vector& r) {
    r.resize(static_cast<Index>(d.n()));
    for (std::size_t i = 0; i < d.n(); ++i) r[static_cast<Index>(i)] = d.ly[i] - model_log(cv, p, d.T[i], d.lx[i]);
  };
  pr.jacobian = [&cv, &d](const Vector& p, Matrix& J) {
    const std::size_t nc = curve_size(cv.model), k = cv.names.size();
    J.resize(static_cast<Index>(d.n()), static_cast<Index>(k));
    std::array<double, 8> gc{};
    const double sign = is_creep(cv.model) ? -1.0 : 1.0;
    for (std::size_t i = 0; i < d.n(); ++i) {
      const double* s = p.data() + nc;
      const double X = reduced_log(cv, d.lx[i], shift_value(cv, s, d.T[i]));
      double dX = 0.0;
      curve_gradient(cv.model, p.data(), X, gc.data(), &dX);
      const Index row = static_cast<Index>(i);
      for (std::size_t j = 0; j < nc; ++j) J(row, static_cast<Index>(j)) = -gc[j];
      if (k > nc) {
        std::vector<double> g(k - nc, 0.0);
        shift_gradient(cv, s, d.T[i], g.data());
        for (std::size_t j = nc; j < k; ++j) J(row, static_cast<Index>(j)) = -dX * sign * g[j - nc];
      }
    }
  };
  shift_bounds(cv, d, pr.lower, pr.upper);
  return pr;
}

std::vector<std::string> shift_names(Shift s, const std::vector<double>& free_temps) {
  switch (s) {
    case Shift::free: {
      std::vector<std::string> out;
      for (double t : free_temps) out.push_back(fmt::format("log_aT({}C)", temperature_text(t)));
      return out;
    }
    case Shift::polynomial: return {"a1", "a2"};
    case Shift::wlf:
    case Shift::kaelble: return {"C1", "C2"};
    case Shift::arrhenius: return {"Ea"};
  }
  return {};
}

std::vector<std::string> shift_units(Shift s, std::size_t count) {
  switch (s) {
    case Shift::free: return std::vector<std::string>(count, "log10");
    case Shift::polynomial: return {"1/°C", "1/°C²"};
    case Shift::wlf:
    case Shift::kaelble: return {"-", "°C"};
    case Shift::arrhenius: return {"kJ/mol"};
  }
  return {};
}

fit::Result as_result(const Curve& cv) {
  fit::Result r;
  r.p = cv.p;
  r.covariance = cv.covariance;
  r.se = cv.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return r;
}

fit::Options fit_options() {
  fit::Options o;
  o.max_iterations = 2000;
  o.restarts = 20;
  return o;
}

// The same problem over the free parameters only; fixed ones keep `values`.
fit::Problem reduce(const fit::Problem& full, const std::vector<bool>& fixed, const Vector& values) {
  std::vector<Index> free_idx;
  for (std::size_t j = 0; j < fixed.size(); ++j)
    if (!fixed[j]) free_idx.push_back(static_cast<Index>(j));
  fit::Problem pr;
  pr.n_residuals = full.n_residuals;
  pr.observations = full.observations;
  for (Index j : free_idx) {
    pr.names.push_back(full.names[static_cast<std::size_t>(j)]);
    if (!full.lower.empty()) pr.lower.push_back(full.lower[static_cast<std::size_t>(j)]);
    if (!full.upper.empty()) pr.upper.push_back(full.upper[static_cast<std::size_t>(j)]);
  }
  auto expand = [free_idx, values](const Vector& q) {
    Vector p = values;
    for (std::size_t j = 0; j < free_idx.size(); ++j) p[free_idx[j]] = q[static_cast<Index>(j)];
    return p;
  };
  auto res = full.residuals;
  auto jac = full.jacobian;
  const Index n = static_cast<Index>(full.n_residuals), k = values.size();
  pr.residuals = [res, expand](const Vector& q, Vector& r) { res(expand(q), r); };
  pr.jacobian = [jac, expand, free_idx, n, k](const Vector& q, Matrix& J) {
    Matrix Jf(n, k);
    jac(expand(q), Jf);
    J.resize(n, static_cast<Index>(free_idx.size()));
    for (std::size_t j = 0; j < free_idx.size(); ++j) J.col(static_cast<Index>(j)) = Jf.col(free_idx[j]);
  };
  return pr;
}

// Fits curve + shift from the given (full) starts with some parameters held at their
// start values; keeps the best start. The result is expanded to all parameters
// (fixed ones: se 0, no covariance).
fit::Result run_fit(const Curve& cv, const Data& d, const std::vector<Vector>& starts, const std::vector<bool>& fixed,
                    bool throw_on_failure) {
  const auto full = make_problem(cv, d);
  const Index k = static_cast<Index>(cv.names.size());
  fit::Options o = fit_options();
  o.throw_on_failure = throw_on_failure;
  if (std::none_of(fixed.begin(), fixed.end(), [](bool b) { return b; })) return fit::least_squares(full, starts, o);
  const auto pr = reduce(full, fixed, starts.front());
  std::vector<Vector> reduced;
  for (const auto& st : starts) {
    Vector q(static_cast<Index>(pr.names.size()));
    Index m = 0;
    for (Index j = 0; j < k; ++j)
      if (!fixed[static_cast<std::size_t>(j)]) q[m++] = st[j];
    reduced.push_back(q);
  }
  auto r = fit::least_squares(pr, reduced, o);
  fit::Result out = r;
  out.names = cv.names;
  out.p = starts.front();
  out.se = Vector::Zero(k);
  out.covariance = Matrix::Zero(k, k);
  out.at_bound.assign(static_cast<std::size_t>(k), false);
  std::vector<Index> idx;
  for (Index j = 0; j < k; ++j)
    if (!fixed[static_cast<std::size_t>(j)]) idx.push_back(j);
  if (r.p.size() != static_cast<Index>(idx.size())) return out;
  for (std::size_t a = 0; a < idx.size(); ++a) {
    out.p[idx[a]] = r.p[static_cast<Index>(a)];
    out.se[idx[a]] = r.se.size() ? r.se[static_cast<Index>(a)] : NAN;
    if (a < r.at_bound.size()) out.at_bound[static_cast<std::size_t>(idx[a])] = r.at_bound[a];
    for (std::size_t b = 0; b < idx.size(); ++b)
      if (r.covariance.rows() == static_cast<Index>(idx.size()))
        out.covariance(idx[a], idx[b]) = r.covariance(static_cast<Index>(a), static_cast<Index>(b));
  }
  return out;
}

// Data on reduced X given per-temperature shift estimates.
std::vector<double> reduced_with(const Curve& cv, const Data& d, const std::vector<double>& s) {
  std::vector<double> X(d.n());
  for (std::size_t i = 0; i < d.n(); ++i) X[i] = reduced_log(cv, d.lx[i], s[d.ti[i]]);
  return X;
}

}  // namespace

// ---- names ----------------------------------------------------------------------

Model parse_model(std::string_view name) {
  for (Model m : {Model::sigmoid, Model::richards, Model::power, Model::polynomial, Model::cam})
    if (name == model_name(m)) return m;
  throw InputError(fmt::format("unknown master curve model '{}' (choose sigmoid or richards for |E*|, "
                               "power, polynomial or cam for creep stiffness)", name));
}

Shift parse_shift(std::string_view name) {
  for (Shift s : {Shift::free, Shift::polynomial, Shift::wlf, Shift::arrhenius, Shift::kaelble})
    if (name == shift_name(s)) return s;
  throw InputError(fmt::format("unknown shift factor model '{}' (choose free, polynomial, wlf, arrhenius or kaelble)", name));
}

std::string_view model_name(Model m) {
  switch (m) {
    case Model::sigmoid: return "sigmoid";
    case Model::richards: return "richards";
    case Model::power: return "power";
    case Model::polynomial: return "polynomial";
    case Model::cam: return "cam";
  }
  return "?";
}

std::string_view shift_name(Shift s) {
  switch (s) {
    case Shift::free: return "free";
    case Shift::polynomial: return "polynomial";
    case Shift::wlf: return "wlf";
    case Shift::arrhenius: return "arrhenius";
    case Shift::kaelble: return "kaelble";
  }
  return "?";
}

bool is_creep(Model m) { return m == Model::power || m == Model::polynomial || m == Model::cam; }

std::size_t Curve::n_curve_parameters() const { return curve_size(model); }

std::size_t parameter_count(Model model, Shift shift, std::size_t free_temperatures) {
  return curve_size(model) + shift_names(shift, std::vector<double>(free_temperatures, 0.0)).size();
}

// ---- evaluation -----------------------------------------------------------------

double log10_shift(const Curve& curve, double temperature_C) {
  return shift_value(curve, curve.p.data() + curve_size(curve.model), temperature_C);
}

double log10_master(const Curve& curve, double log10_reduced_x) {
  return curve_value(curve.model, curve.p.data(), log10_reduced_x);
}

double sum_of_squares(const Curve& curve, const std::vector<Point>& points, const Eigen::VectorXd& p) {
  double s = 0.0;
  for (const auto& pt : points) {
    const double r = std::log10(pt.modulus) - model_log(curve, p, pt.temperature_C, std::log10(pt.x));
    s += r * r;
  }
  return s;
}

std::vector<double> residuals_log10(const Curve& curve, const std::vector<Point>& points, const Eigen::VectorXd& p) {
  std::vector<double> r;
  for (const auto& pt : points) r.push_back(std::log10(pt.modulus) - model_log(curve, p, pt.temperature_C, std::log10(pt.x)));
  return r;
}

Prediction predict(const Curve& curve, double temperature_C, double x) {
  if (!std::isfinite(temperature_C)) throw InputError("prediction temperature must be a finite number");
  if (!(temperature_C > -kelvin))
    throw InputError(fmt::format("prediction temperature {:g} °C is at or below absolute zero (-273.15 °C)",
                                 temperature_C));
  if (!(x > 0.0) || !std::isfinite(x))
    throw InputError(fmt::format("prediction {} must be positive, not {:g}", is_creep(curve.model) ? "time" : "frequency", x));
  const auto k = static_cast<Index>(parameter_count(curve.model, curve.shift, curve.shift_temperatures_C.size()));
  if (curve.p.size() != static_cast<Index>(curve.names.size()) || curve.p.size() != k)
    throw InputError("saved master curve: parameter count does not match the model");
  if (!(curve.tref_C > -kelvin) || !std::isfinite(curve.tref_C))
    throw InputError(fmt::format("saved master curve: reference temperature {:g} °C is not a finite temperature above "
                                 "absolute zero",
                                 curve.tref_C));
  Prediction out;
  out.temperature_C = temperature_C;
  out.x = x;
  out.log10_aT = log10_shift(curve, temperature_C);
  const double X = reduced_log(curve, std::log10(x), out.log10_aT);
  out.reduced_x = std::pow(10.0, X);
  const double y = model_log(curve, curve.p, temperature_C, std::log10(x));
  out.modulus = std::pow(10.0, y);
  const auto r = as_result(curve);
  out.se_log10 = fit::delta_method_se([&](const Vector& p) { return model_log(curve, p, temperature_C, std::log10(x)); }, r);
  const double t = curve.dof > 0 ? stats::student_t_quantile(0.975, static_cast<double>(curve.dof)) : NAN;
  out.lower = std::pow(10.0, y - t * out.se_log10);
  out.upper = std::pow(10.0, y + t * out.se_log10);
  if (is_creep(curve.model)) {
    auto m_of = [&](const Vector& p) {
      const double s = shift_value(curve, p.data() + curve_size(curve.model), temperature_C);
      return -curve_slope(curve.model, p.data(), reduced_log(curve, std::log10(x), s));
    };
    out.m_value = m_of(curve.p);
    out.m_value_se = fit::delta_method_se(m_of, r);
  }
  // Far from Tref (or with absurd saved parameters) a_T or the modulus leave double
  // range: 10^X overflows to Inf or underflows to 0. That is no prediction.
  const bool finite = std::isfinite(out.log10_aT) && std::isfinite(X) && std::isfinite(y) && out.reduced_x > 0 &&
                      std::isfinite(out.reduced_x) && out.modulus > 0 && std::isfinite(out.modulus) &&
                      std::isfinite(out.se_log10) && out.lower > 0 && std::isfinite(out.upper) &&
                      (!is_creep(curve.model) || (std::isfinite(out.m_value) && std::isfinite(out.m_value_se)));
  if (!finite)
    throw NumericalError(fmt::format("prediction at {:g} °C, {:g} {}: the master curve gives log10 aT = {:.6g}, "
                                     "log10 modulus = {:.6g}, standard error {:.3g}: beyond the range of double "
                                     "precision (too far from Tref = {:g} °C, or unusable parameters)",
                                     temperature_C, x, is_creep(curve.model) ? "s" : "Hz", out.log10_aT, y,
                                     out.se_log10, curve.tref_C));
  return out;
}

// ---- fitting --------------------------------------------------------------------

namespace {

// fit_master_curve in its steps: the checked data, the curve to fit, starting values,
// the fit with parameters the data cannot resolve held at stated limits, the results.

// The points in log10 form with their temperatures; InputError for a point that is not
// physical, NumericalError when the modulus does not vary.
Data checked_data(const std::vector<Point>& points, const Options& options, const std::string& label) {
  const bool creep = is_creep(options.model);
  const char* xname = creep ? "time" : "frequency";
  const char* yname = creep ? "creep stiffness" : "|E*|";
  if (!std::isfinite(options.tref_C)) throw InputError(fmt::format("{}: the reference temperature must be a number", label));
  if (!(options.tref_C > -kelvin))
    throw InputError(fmt::format("{}: the reference temperature {:g} °C is at or below absolute zero (-273.15 °C)",
                                 label, options.tref_C));
  if (points.empty()) throw InputError(fmt::format("{}: no data points", label));
  Data d;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& pt = points[i];
    if (!std::isfinite(pt.temperature_C))
      throw InputError(fmt::format("{}: point {}: temperature is not a finite number", label, i + 1));
    if (!(pt.temperature_C > -kelvin))
      throw InputError(fmt::format("{}: point {}: temperature {:g} °C is at or below absolute zero (-273.15 °C)",
                                   label, i + 1, pt.temperature_C));
    if (!(pt.x > 0.0) || !std::isfinite(pt.x))
      throw InputError(fmt::format("{}: point {} ({} °C): {} must be positive, not {:g}", label, i + 1,
                                   temperature_text(pt.temperature_C), xname, pt.x));
    if (!(pt.modulus > 0.0) || !std::isfinite(pt.modulus))
      throw InputError(fmt::format("{}: point {} ({} °C, {:g} {}): {} must be positive, not {:g}", label, i + 1,
                                   temperature_text(pt.temperature_C), pt.x, creep ? "s" : "Hz", yname, pt.modulus));
    d.T.push_back(pt.temperature_C);
    d.lx.push_back(std::log10(pt.x));
    d.ly.push_back(std::log10(pt.modulus));
  }
  // A modulus that does not vary has no master curve: Sy = 0, so Se/Sy and R² are
  // undefined and every parameter is arbitrary.
  const auto [ly_min, ly_max] = std::minmax_element(d.ly.begin(), d.ly.end());
  if (*ly_min == *ly_max)
    throw NumericalError(fmt::format("{}: every {} is the same ({:g} {}): the data have no variation (Sy = 0), so no "
                                     "master curve can be fitted",
                                     label, yname, points.front().modulus, options.unit));
  d.temps = d.T;
  std::sort(d.temps.begin(), d.temps.end());
  d.temps.erase(std::unique(d.temps.begin(), d.temps.end()), d.temps.end());
  for (double T : d.T)
    d.ti.push_back(static_cast<std::size_t>(std::lower_bound(d.temps.begin(), d.temps.end(), T) - d.temps.begin()));
  return d;
}

// The curve to fit (model, shift model, parameter names), after the checks that the
// tested temperatures and the number of points can determine it.
Curve target_curve(const Data& d, const Options& options, const std::string& label) {
  const std::size_t nt = d.temps.size();
  Curve cv;
  cv.model = options.model;
  cv.shift = options.shift;
  cv.tref_C = options.tref_C;
  cv.unit = options.unit;
  const bool tref_tested = std::find(d.temps.begin(), d.temps.end(), options.tref_C) != d.temps.end();
  std::string tested;
  for (double T : d.temps) tested += (tested.empty() ? "" : ", ") + temperature_text(T);
  if (options.shift == Shift::free && !tref_tested)
    throw InputError(fmt::format("{}: free shift factors need the reference temperature {} °C among the tested "
                                 "temperatures ({} °C); choose a reference temperature (Options::tref_C) from these or a parametric shift model",
                                 label, temperature_text(options.tref_C), tested));
  if (nt < needed_temperatures(options.shift, nt))
    throw InputError(fmt::format("{}: the {} shift model needs at least {} test temperatures, the data have {} ({} °C)",
                                 label, shift_name(options.shift), needed_temperatures(options.shift, nt), nt, tested));
  if (options.shift == Shift::kaelble) {
    // Kaelble depends on T only through (T - Tr) / (C2 + |T - Tr|): with every tested
    // temperature equally far from Tref, C1 and C2 cannot be separated.
    std::vector<double> dist;
    for (double T : d.temps)
      if (T != options.tref_C) dist.push_back(std::abs(T - options.tref_C));
    std::sort(dist.begin(), dist.end());
    dist.erase(std::unique(dist.begin(), dist.end()), dist.end());
    if (dist.size() < 2)
      throw InputError(fmt::format("{}: the kaelble shift model cannot separate C1 and C2 when the tested "
                                   "temperatures ({} °C) lie at only one distance from Tref = {} °C; choose another "
                                   "reference temperature (Options::tref_C) or shift model",
                                   label, tested, temperature_text(options.tref_C)));
  }
  if (options.shift == Shift::free)
    for (double T : d.temps)
      if (T != options.tref_C) cv.shift_temperatures_C.push_back(T);
  cv.names = curve_names(options.model);
  for (auto& nm : shift_names(options.shift, cv.shift_temperatures_C)) cv.names.push_back(nm);
  const std::size_t k = cv.names.size();
  if (d.n() <= k)
    throw InputError(fmt::format("{}: {} data points cannot determine the {} parameters of the {} curve with {} shift "
                                 "factors (at least {} points are needed)",
                                 label, d.n(), k, model_name(options.model), shift_name(options.shift), k + 1));
  return cv;
}

// Staged estimates of the shifts per tested temperature and of the curve parameters
// (in the staging shape: sigmoid for richards), one pair per stage that succeeded.
struct Staging {
  std::vector<std::vector<double>> shift_sets;
  std::vector<Vector> curve_starts;
};

// Starting values. (1) shift estimates per temperature from pairwise overlap,
// relative to Tref or the tested temperature nearest to it; (2) curve start on the
// shifted data; (3) a free-shift fit refines the per-temperature shifts; (4) the
// chosen shift model is fitted to them (full_starts) and everything refined together.
Staging staged_estimates(const Data& d, const Curve& cv, const Options& options) {
  const std::size_t nt = d.temps.size();
  const bool creep = is_creep(options.model);
  std::size_t ref = 0;
  for (std::size_t j = 1; j < nt; ++j)
    if (std::abs(d.temps[j] - options.tref_C) < std::abs(d.temps[ref] - options.tref_C)) ref = j;
  const double sign = creep ? -1.0 : 1.0;
  std::vector<double> s0 = nt > 1 ? pairwise_shifts(d, ref, sign) : std::vector<double>(1, 0.0);

  // The shape used for staging: sigmoid for richards (then lambda from 1).
  const Model stage_model = options.model == Model::richards ? Model::sigmoid : options.model;
  Curve free_cv;
  free_cv.model = stage_model;
  free_cv.shift = Shift::free;
  free_cv.tref_C = d.temps[ref];
  for (double T : d.temps)
    if (T != d.temps[ref]) free_cv.shift_temperatures_C.push_back(T);
  free_cv.names = curve_names(stage_model);
  for (auto& nm : shift_names(Shift::free, free_cv.shift_temperatures_C)) free_cv.names.push_back(nm);

  Staging st{{s0}, {}};
  const Vector c0 = curve_start(stage_model, reduced_with(cv, d, s0), d.ly);
  st.curve_starts.push_back(c0);
  if (d.n() > free_cv.names.size()) {
    Vector start(static_cast<Index>(free_cv.names.size()));
    start.head(static_cast<Index>(curve_size(stage_model))) = c0;
    double cst = 0.0;
    start.tail(static_cast<Index>(free_cv.shift_temperatures_C.size())) = shift_start(free_cv, d, s0, false, &cst);
    fit::Options o = fit_options();
    o.throw_on_failure = false;
    auto pr = make_problem(free_cv, d);
    auto r = fit::least_squares(pr, start, o);
    if (r.converged && r.p.allFinite()) {
      std::vector<double> s1(nt, 0.0);
      for (std::size_t j = 0; j < nt; ++j)
        s1[j] = shift_value(free_cv, r.p.data() + curve_size(stage_model), d.temps[j]);
      st.shift_sets.push_back(s1);
      st.curve_starts.push_back(r.p.head(static_cast<Index>(curve_size(stage_model))));
    }
  }
  return st;
}

// Full starts for the curve `target` from the staged estimates.
std::vector<Vector> starts_for(const Curve& target, const Data& d, const Staging& st, bool tref_tested) {
  const bool creep = is_creep(target.model);
  std::vector<Vector> starts;
  const std::size_t ncs = curve_size(target.model);
  for (std::size_t a = 0; a < st.shift_sets.size(); ++a) {
    double cst = 0.0;
    const Vector sh = shift_start(target, d, st.shift_sets[a], !tref_tested && target.shift != Shift::free, &cst);
    Vector c = st.curve_starts[std::min(a, st.curve_starts.size() - 1)];
    // Parametric shifts differ from the estimates by a constant cst: move the curve.
    // E*: X_param = X_est - cst; creep: X_param = X_est + cst.
    Vector full(static_cast<Index>(target.names.size()));
    const double dx = creep ? cst : -cst;
    Vector cc(static_cast<Index>(ncs));
    cc.head(c.size()) = c;
    if (target.model == Model::richards) cc[4] = 1.0;
    switch (target.model) {
      case Model::sigmoid:
      case Model::richards: cc[2] = c[2] - c[3] * dx; break;  // beta + gamma X constant
      case Model::cam: cc[1] = c[1] + dx; break;
      case Model::power: cc[0] = c[0] - c[1] * dx; break;
      case Model::polynomial: {
        // y(L) = A + B L + C L^2 with L -> L - dx
        cc[0] = c[0] - c[1] * dx + c[2] * dx * dx;
        cc[1] = c[1] - 2.0 * c[2] * dx;
        break;
      }
    }
    full.head(static_cast<Index>(ncs)) = cc;
    full.tail(sh.size()) = sh;
    starts.push_back(full);
    if (target.model == Model::richards) {
      for (double lam : {0.5, 2.0}) {
        Vector f2 = full;
        f2[4] = lam;
        starts.push_back(f2);
      }
    }
  }
  return starts;
}

// Every start for `cv`; for richards a sigmoid fit with the same shift model first
// (lambda = 1), the natural start.
std::vector<Vector> full_starts(const Curve& cv, const Data& d, const Options& options) {
  const bool tref_tested = std::find(d.temps.begin(), d.temps.end(), options.tref_C) != d.temps.end();
  const Staging st = staged_estimates(d, cv, options);
  std::vector<Vector> starts = starts_for(cv, d, st, tref_tested);
  if (options.model == Model::richards) {
    const std::size_t k = cv.names.size();
    Curve sg = cv;
    sg.model = Model::sigmoid;
    sg.names = curve_names(Model::sigmoid);
    for (auto& nm : shift_names(cv.shift, cv.shift_temperatures_C)) sg.names.push_back(nm);
    fit::Options o = fit_options();
    o.throw_on_failure = false;
    auto pr = make_problem(sg, d);
    auto r = fit::least_squares(pr, starts_for(sg, d, st, tref_tested), o);
    if (r.converged) {
      Vector full(static_cast<Index>(k));
      full.head(4) = r.p.head(4);
      full[4] = 1.0;
      full.tail(static_cast<Index>(k - 5)) = r.p.tail(static_cast<Index>(k - 4));
      starts.insert(starts.begin(), full);
    }
  }
  return starts;
}

// The fit, and which parameters it holds fixed (with the notes saying so).
struct HeldFit {
  fit::Result result;
  std::vector<bool> held;
  std::vector<std::string> notes;
};

// The data may not determine every parameter: a sigmoid whose lower asymptote runs
// away (the tested temperatures do not reach the rubbery plateau), or WLF/Kaelble
// shift factors without convex curvature (C2 -> infinity). Such a parameter is held
// at a stated limit and the fit repeated; the result says so.
HeldFit fit_holding_unresolved(const Curve& cv, const Data& d, const std::vector<Vector>& starts, const Options& options,
                               const std::string& label) {
  const std::size_t k = cv.names.size();
  const bool sig = options.model == Model::sigmoid || options.model == Model::richards;
  const bool c2 = options.shift == Shift::wlf || options.shift == Shift::kaelble;
  const double ymin = *std::min_element(d.ly.begin(), d.ly.end());
  const double delta_min = ymin - delta_span;
  const std::size_t c2_index = curve_size(options.model) + 1;
  auto plausible = [&](const fit::Result& r, const std::vector<bool>& plan) {
    if (!r.converged) return false;
    if (sig && !plan[0] && r.p[0] < delta_min) return false;
    if (c2 && !plan[c2_index] && r.p[static_cast<Index>(c2_index)] > c2_upper) return false;
    return true;
  };
  std::vector<std::vector<bool>> plans{std::vector<bool>(k, false)};
  if (c2) {
    plans.push_back(std::vector<bool>(k, false));
    plans.back()[c2_index] = true;
  }
  if (sig) {
    plans.push_back(std::vector<bool>(k, false));
    plans.back()[0] = true;
    if (c2) {
      plans.push_back(plans.back());
      plans.back()[c2_index] = true;
    }
  }
  HeldFit out;
  std::string why;
  for (const auto& plan : plans) {
    std::vector<Vector> st = starts;
    for (auto& v : st) {
      if (plan[0] && sig) {
        // Keep the upper asymptote of the start: delta + alpha.
        v[1] += v[0] - delta_min;
        v[0] = delta_min;
      }
      if (c2 && plan[c2_index]) {
        // Same initial slope at Tref: C1 / C2 kept.
        v[static_cast<Index>(c2_index - 1)] *= c2_upper / v[static_cast<Index>(c2_index)];
        v[static_cast<Index>(c2_index)] = c2_upper;
      }
    }
    fit::Result r;
    try {
      r = run_fit(cv, d, st, plan, false);
    } catch (const NumericalError& e) {
      why = e.what();
      continue;
    }
    if (plausible(r, plan)) {
      out.result = r;
      out.held = plan;
      break;
    }
    if (!r.converged) why = r.message;
  }
  if (out.held.empty())
    throw NumericalError(fmt::format("{}: {} curve with {} shift factors: the fit did not converge ({}){}", label,
                                     model_name(options.model), shift_name(options.shift), why,
                                     options.model == Model::richards
                                         ? "; the data may not determine the Richards lambda, try the sigmoid"
                                         : ""));
  if (sig && out.held[0])
    out.notes.push_back(fmt::format("delta held at {:.4g} ({} decades below the lowest measured modulus): the data "
                                    "do not reach the lower asymptote",
                                    delta_min, delta_span));
  if (c2 && out.held[c2_index])
    out.notes.push_back(fmt::format("C2 held at {:g} °C: the shift factors show no {} curvature (C1, C2 -> infinity, "
                                    "a straight line in T)",
                                    c2_upper, shift_name(options.shift)));
  return out;
}

// The fitted curve with its statistics, parameters, shift factors and points.
Fit fit_results(const std::vector<Point>& points, const Options& options, const std::string& label, const Data& d,
                Curve cv, const HeldFit& held) {
  const bool creep = is_creep(options.model);
  const auto& res = held.result;
  const std::size_t k = cv.names.size();
  const std::size_t nt = d.temps.size();
  Fit out;
  out.notes = held.notes;
  cv.p = res.p;
  cv.covariance = res.covariance;
  cv.dof = res.dof;
  out.curve = cv;
  out.n = res.n;
  out.k = res.k;
  out.ssr = res.ssr;
  out.se = res.sigma;
  out.iterations = res.iterations;
  out.start_ssr = res.start_ssr;
  double mean = 0.0;
  for (double y : d.ly) mean += y;
  mean /= static_cast<double>(d.n());
  double sst = 0.0;
  for (double y : d.ly) sst += (y - mean) * (y - mean);
  out.sy = d.n() > 1 ? std::sqrt(sst / static_cast<double>(d.n() - 1)) : NAN;
  out.se_sy = out.se / out.sy;
  out.r_squared = 1.0 - res.ssr / sst;
  if (!std::isfinite(out.se) || !std::isfinite(out.sy) || !(out.sy > 0) || !std::isfinite(out.se_sy) ||
      !std::isfinite(out.r_squared))
    throw NumericalError(fmt::format("{}: the fit statistics are not finite (Se = {:.3g}, Sy = {:.3g}): the modulus "
                                     "varies too little for a master curve",
                                     label, out.se, out.sy));

  auto units = curve_units(options.model, options.unit);
  for (auto& u : shift_units(options.shift, cv.shift_temperatures_C.size())) units.push_back(u);
  for (std::size_t j = 0; j < k; ++j) {
    Parameter prm;
    prm.name = cv.names[j];
    prm.unit = units[j];
    prm.value = res.p[static_cast<Index>(j)];
    prm.std_error = res.se[static_cast<Index>(j)];
    prm.at_bound = j < res.at_bound.size() && res.at_bound[j];
    prm.fixed = held.held[j];
    if (prm.fixed) prm.std_error = NAN;
    out.parameters.push_back(prm);
  }

  for (std::size_t j = 0; j < nt; ++j) {
    ShiftFactor sf;
    sf.temperature_C = d.temps[j];
    sf.log10_aT = log10_shift(cv, d.temps[j]);
    sf.std_error = d.temps[j] == cv.tref_C
                       ? 0.0
                       : fit::delta_method_se(
                             [&](const Vector& p) { return shift_value(cv, p.data() + curve_size(cv.model), d.temps[j]); }, res);
    sf.points = static_cast<std::size_t>(std::count(d.ti.begin(), d.ti.end(), j));
    if (creep) {
      const auto pr = predict(cv, d.temps[j], options.creep_time_s);
      sf.stiffness = pr.modulus;
      sf.stiffness_se_log10 = pr.se_log10;
      sf.m_value = pr.m_value;
      sf.m_value_se = pr.m_value_se;
    }
    out.shift_factors.push_back(sf);
  }
  for (std::size_t i = 0; i < d.n(); ++i) {
    PointFit pf;
    pf.temperature_C = d.T[i];
    pf.x = points[i].x;
    pf.log10_aT = out.shift_factors[d.ti[i]].log10_aT;
    pf.reduced_x = std::pow(10.0, reduced_log(cv, d.lx[i], pf.log10_aT));
    pf.measured = points[i].modulus;
    const double y = model_log(cv, cv.p, d.T[i], d.lx[i]);
    pf.fitted = std::pow(10.0, y);
    pf.residual_log10 = d.ly[i] - y;
    out.points.push_back(pf);
  }
  return out;
}

}  // namespace

Fit fit_master_curve(const std::vector<Point>& points, const Options& options, const std::string& label) {
  const Data d = checked_data(points, options, label);
  const Curve cv = target_curve(d, options, label);
  const auto starts = full_starts(cv, d, options);
  const HeldFit held = fit_holding_unresolved(cv, d, starts, options, label);
  return fit_results(points, options, label, d, cv, held);
}

}  // namespace mix::mastercurve
