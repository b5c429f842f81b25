#pragma once
// NIST StRD nonlinear regression problems (https://www.itl.nist.gov/div898/strd/nls/):
// a reader for the .dat files (start vectors, certified values and data, located by the
// line ranges each header states) and the 27 models, coded once as templates and
// differentiated exactly with a small forward-mode dual number. Shared by
// bench/nist_nls.cpp (the `nist-nls` benchmark) and tests/fit_test.cpp.
//
// The solver never sees the certified values: they are only used to score the result.
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mix/fit.hpp"

namespace nist {

// ---- forward-mode dual number with up to 9 partial derivatives -------------------
constexpr int max_params = 9;
struct Dual {
  double v = 0.0;
  std::array<double, max_params> d{};
  Dual() = default;
  Dual(double x) : v(x) {}  // NOLINT: constants promote implicitly
};
inline Dual operator+(const Dual& a, const Dual& b) {
  Dual r(a.v + b.v);
  for (int i = 0; i < max_params; ++i) r.d[i] = a.d[i] + b.d[i];
  return r;
}
inline Dual operator-(const Dual& a, const Dual& b) {
  Dual r(a.v - b.v);
  for (int i = 0; i < max_params; ++i) r.d[i] = a.d[i] - b.d[i];
  return r;
}
inline Dual operator-(const Dual& a) {
  Dual r(-a.v);
  for (int i = 0; i < max_params; ++i) r.d[i] = -a.d[i];
  return r;
}
inline Dual operator*(const Dual& a, const Dual& b) {
  Dual r(a.v * b.v);
  for (int i = 0; i < max_params; ++i) r.d[i] = a.d[i] * b.v + a.v * b.d[i];
  return r;
}
inline Dual operator/(const Dual& a, const Dual& b) {
  Dual r(a.v / b.v);
  const double ib = 1.0 / b.v;
  for (int i = 0; i < max_params; ++i) r.d[i] = (a.d[i] - r.v * b.d[i]) * ib;
  return r;
}
inline Dual chain(const Dual& a, double value, double derivative) {
  Dual r(value);
  for (int i = 0; i < max_params; ++i) r.d[i] = derivative * a.d[i];
  return r;
}
inline Dual exp(const Dual& a) {
  const double e = std::exp(a.v);
  return chain(a, e, e);
}
inline Dual log(const Dual& a) { return chain(a, std::log(a.v), 1.0 / a.v); }
inline Dual sin(const Dual& a) { return chain(a, std::sin(a.v), std::cos(a.v)); }
inline Dual cos(const Dual& a) { return chain(a, std::cos(a.v), -std::sin(a.v)); }
inline Dual atan(const Dual& a) { return chain(a, std::atan(a.v), 1.0 / (1.0 + a.v * a.v)); }
inline Dual pow(const Dual& a, double e) { return chain(a, std::pow(a.v, e), e * std::pow(a.v, e - 1.0)); }
inline Dual pow(const Dual& a, const Dual& e) { return exp(e * log(a)); }
using std::atan;
using std::cos;
using std::exp;
using std::log;
using std::pow;
using std::sin;

// ---- the models: f(b, x) with x the predictor row (x[0], x[1] for Nelson) --------
using ModelFn = std::function<Dual(const std::vector<Dual>& b, const double* x)>;

struct ModelDef {
  int k;
  int predictors;
  bool log_response;  // Nelson: the response is log(y)
  ModelFn f;
};

inline const std::map<std::string, ModelDef>& models() {
  static const double pi = 3.141592653589793238462643383279;
  static const std::map<std::string, ModelDef> m = {
      {"Misra1a", {2, 1, false, [](auto& b, const double* x) { return b[0] * (1.0 - exp(-b[1] * x[0])); }}},
      {"Chwirut2", {3, 1, false, [](auto& b, const double* x) { return exp(-b[0] * x[0]) / (b[1] + b[2] * x[0]); }}},
      {"Chwirut1", {3, 1, false, [](auto& b, const double* x) { return exp(-b[0] * x[0]) / (b[1] + b[2] * x[0]); }}},
      {"Lanczos3", {6, 1, false, [](auto& b, const double* x) {
                      return b[0] * exp(-b[1] * x[0]) + b[2] * exp(-b[3] * x[0]) + b[4] * exp(-b[5] * x[0]);
                    }}},
      {"Lanczos1", {6, 1, false, [](auto& b, const double* x) {
                      return b[0] * exp(-b[1] * x[0]) + b[2] * exp(-b[3] * x[0]) + b[4] * exp(-b[5] * x[0]);
                    }}},
      {"Lanczos2", {6, 1, false, [](auto& b, const double* x) {
                      return b[0] * exp(-b[1] * x[0]) + b[2] * exp(-b[3] * x[0]) + b[4] * exp(-b[5] * x[0]);
                    }}},
      {"Gauss1", {8, 1, false, [](auto& b, const double* x) {
                    const double t = x[0];
                    return b[0] * exp(-b[1] * t) + b[2] * exp(-(t - b[3]) * (t - b[3]) / (b[4] * b[4])) +
                           b[5] * exp(-(t - b[6]) * (t - b[6]) / (b[7] * b[7]));
                  }}},
      {"Gauss2", {8, 1, false, [](auto& b, const double* x) {
                    const double t = x[0];
                    return b[0] * exp(-b[1] * t) + b[2] * exp(-(t - b[3]) * (t - b[3]) / (b[4] * b[4])) +
                           b[5] * exp(-(t - b[6]) * (t - b[6]) / (b[7] * b[7]));
                  }}},
      {"Gauss3", {8, 1, false, [](auto& b, const double* x) {
                    const double t = x[0];
                    return b[0] * exp(-b[1] * t) + b[2] * exp(-(t - b[3]) * (t - b[3]) / (b[4] * b[4])) +
                           b[5] * exp(-(t - b[6]) * (t - b[6]) / (b[7] * b[7]));
                  }}},
      {"DanWood", {2, 1, false, [](auto& b, const double* x) { return b[0] * pow(Dual(x[0]), b[1]); }}},
      {"Misra1b", {2, 1, false, [](auto& b, const double* x) {
                     return b[0] * (1.0 - pow(1.0 + b[1] * x[0] / 2.0, -2.0));
                   }}},
      {"Kirby2", {5, 1, false, [](auto& b, const double* x) {
                    const double t = x[0];
                    return (b[0] + b[1] * t + b[2] * t * t) / (1.0 + b[3] * t + b[4] * t * t);
                  }}},
      {"Hahn1", {7, 1, false, [](auto& b, const double* x) {
                   const double t = x[0];
                   return (b[0] + b[1] * t + b[2] * t * t + b[3] * t * t * t) /
                          (1.0 + b[4] * t + b[5] * t * t + b[6] * t * t * t);
                 }}},
      {"Nelson", {3, 2, true, [](auto& b, const double* x) { return b[0] - b[1] * x[0] * exp(-b[2] * x[1]); }}},
      {"MGH17", {5, 1, false, [](auto& b, const double* x) {
                   return b[0] + b[1] * exp(-x[0] * b[3]) + b[2] * exp(-x[0] * b[4]);
                 }}},
      {"Misra1c", {2, 1, false, [](auto& b, const double* x) {
                     return b[0] * (1.0 - pow(1.0 + 2.0 * b[1] * x[0], -0.5));
                   }}},
      {"Misra1d", {2, 1, false, [](auto& b, const double* x) {
                     return b[0] * b[1] * x[0] * pow(1.0 + b[1] * x[0], -1.0);
                   }}},
      {"Roszman1", {4, 1, false, [](auto& b, const double* x) {
                      return b[0] - b[1] * x[0] - atan(b[2] / (x[0] - b[3])) / pi;
                    }}},
      {"ENSO", {9, 1, false, [](auto& b, const double* x) {
                  const double t = x[0];
                  return b[0] + b[1] * std::cos(2 * pi * t / 12) + b[2] * std::sin(2 * pi * t / 12) +
                         b[4] * cos(2 * pi * t / b[3]) + b[5] * sin(2 * pi * t / b[3]) +
                         b[7] * cos(2 * pi * t / b[6]) + b[8] * sin(2 * pi * t / b[6]);
                }}},
      {"MGH09", {4, 1, false, [](auto& b, const double* x) {
                   const double t = x[0];
                   return b[0] * (t * t + t * b[1]) / (t * t + t * b[2] + b[3]);
                 }}},
      {"Thurber", {7, 1, false, [](auto& b, const double* x) {
                     const double t = x[0];
                     return (b[0] + b[1] * t + b[2] * t * t + b[3] * t * t * t) /
                            (1.0 + b[4] * t + b[5] * t * t + b[6] * t * t * t);
                   }}},
      {"BoxBOD", {2, 1, false, [](auto& b, const double* x) { return b[0] * (1.0 - exp(-b[1] * x[0])); }}},
      {"Rat42", {3, 1, false, [](auto& b, const double* x) { return b[0] / (1.0 + exp(b[1] - b[2] * x[0])); }}},
      {"MGH10", {3, 1, false, [](auto& b, const double* x) { return b[0] * exp(b[1] / (x[0] + b[2])); }}},
      {"Eckerle4", {3, 1, false, [](auto& b, const double* x) {
                      const Dual z = (x[0] - b[2]) / b[1];
                      return (b[0] / b[1]) * exp(-0.5 * z * z);
                    }}},
      {"Rat43", {4, 1, false, [](auto& b, const double* x) {
                   return b[0] / pow(1.0 + exp(b[1] - b[2] * x[0]), 1.0 / b[3]);
                 }}},
      {"Bennett5", {3, 1, false, [](auto& b, const double* x) { return b[0] * pow(b[1] + x[0], -1.0 / b[2]); }}},
  };
  return m;
}

// ---- the .dat files -------------------------------------------------------------
struct Dataset {
  std::string name;
  std::vector<std::array<double, 2>> starts_by_param;  // [param][start]
  std::vector<double> certified, certified_se;
  double certified_rss = NAN;
  std::vector<double> y;
  std::vector<std::vector<double>> x;  // [observation][predictor]
  const ModelDef* model = nullptr;

  mix::fit::Vector start(int which) const {
    mix::fit::Vector s(static_cast<Eigen::Index>(starts_by_param.size()));
    for (std::size_t j = 0; j < starts_by_param.size(); ++j) s[static_cast<Eigen::Index>(j)] = starts_by_param[j][which];
    return s;
  }
};

inline std::pair<int, int> line_range(const std::string& header_line) {
  auto p = header_line.find("lines");
  if (p == std::string::npos) throw std::runtime_error("NIST file: no line range in '" + header_line + "'");
  int a = 0, b = 0;
  if (std::sscanf(header_line.c_str() + p, "lines %d to %d", &a, &b) != 2)
    throw std::runtime_error("NIST file: bad line range in '" + header_line + "'");
  return {a, b};
}

inline Dataset read_dataset(const std::string& path, const std::string& name) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read " + path);
  std::vector<std::string> lines;
  for (std::string s; std::getline(f, s);) {
    if (!s.empty() && s.back() == '\r') s.pop_back();
    lines.push_back(s);
  }
  Dataset d;
  d.name = name;
  auto it = models().find(name);
  if (it == models().end()) throw std::runtime_error("no model coded for NIST problem " + name);
  d.model = &it->second;
  std::pair<int, int> start_lines{0, 0}, data_lines{0, 0};
  for (const auto& s : lines) {
    if (s.find("Starting Values") != std::string::npos && s.find("lines") != std::string::npos && !start_lines.first)
      start_lines = line_range(s);
    if (s.find("Data") != std::string::npos && s.find("(lines") != std::string::npos && !data_lines.first)
      data_lines = line_range(s);
  }
  for (int i = start_lines.first; i <= start_lines.second; ++i) {
    const std::string& s = lines.at(static_cast<std::size_t>(i - 1));
    auto eq = s.find('=');
    std::istringstream in(s.substr(eq + 1));
    double s1, s2, c, se;
    if (!(in >> s1 >> s2 >> c >> se)) throw std::runtime_error(path + ": bad start line: " + s);
    d.starts_by_param.push_back({s1, s2});
    d.certified.push_back(c);
    d.certified_se.push_back(se);
  }
  for (const auto& s : lines)
    if (s.rfind("Residual Sum of Squares:", 0) == 0) d.certified_rss = std::stod(s.substr(s.find(':') + 1));
  for (int i = data_lines.first; i <= data_lines.second; ++i) {
    std::istringstream in(lines.at(static_cast<std::size_t>(i - 1)));
    double y;
    if (!(in >> y)) throw std::runtime_error(path + ": bad data line " + std::to_string(i));
    std::vector<double> x;
    for (double v; in >> v;) x.push_back(v);
    if (static_cast<int>(x.size()) != d.model->predictors)
      throw std::runtime_error(path + ": wrong number of predictors on line " + std::to_string(i));
    d.y.push_back(d.model->log_response ? std::log(y) : y);
    d.x.push_back(x);
  }
  if (static_cast<int>(d.certified.size()) != d.model->k)
    throw std::runtime_error(path + ": parameter count does not match the model");
  return d;
}

inline mix::fit::Problem problem_of(const Dataset& d) {
  mix::fit::Problem pr;
  pr.n_residuals = d.y.size();
  for (int j = 0; j < d.model->k; ++j) pr.names.push_back(std::string("b").append(std::to_string(j + 1)));
  pr.observations = d.y;
  const Dataset* dp = &d;
  pr.residuals = [dp](const mix::fit::Vector& p, mix::fit::Vector& r) {
    std::vector<Dual> b(static_cast<std::size_t>(p.size()));
    for (Eigen::Index j = 0; j < p.size(); ++j) b[static_cast<std::size_t>(j)] = Dual(p[j]);
    r.resize(static_cast<Eigen::Index>(dp->y.size()));
    for (std::size_t i = 0; i < dp->y.size(); ++i) r[static_cast<Eigen::Index>(i)] = dp->y[i] - dp->model->f(b, dp->x[i].data()).v;
  };
  pr.jacobian = [dp](const mix::fit::Vector& p, mix::fit::Matrix& J) {
    std::vector<Dual> b(static_cast<std::size_t>(p.size()));
    for (Eigen::Index j = 0; j < p.size(); ++j) {
      b[static_cast<std::size_t>(j)] = Dual(p[j]);
      b[static_cast<std::size_t>(j)].d[static_cast<std::size_t>(j)] = 1.0;
    }
    J.resize(static_cast<Eigen::Index>(dp->y.size()), p.size());
    for (std::size_t i = 0; i < dp->y.size(); ++i) {
      Dual v = dp->model->f(b, dp->x[i].data());
      for (Eigen::Index j = 0; j < p.size(); ++j) J(static_cast<Eigen::Index>(i), j) = -v.d[static_cast<std::size_t>(j)];
    }
  };
  return pr;
}

// Log relative error -log10(|est - cert| / |cert|), capped at 15.
inline double lre(double estimate, double certified) {
  if (!std::isfinite(estimate)) return 0.0;
  const double e = std::abs(estimate - certified) / std::abs(certified);
  if (e == 0.0) return 15.0;
  return std::max(0.0, std::min(15.0, -std::log10(e)));
}

// Solver settings used for the NIST suite: tight tolerances, geodesic acceleration,
// restarts from the converged point.
inline mix::fit::Options options() {
  mix::fit::Options o;
  o.geodesic = true;
  o.xtol = 1e-15;
  o.gtol = 1e-15;
  o.max_iterations = 5000;
  o.restarts = 5;
  o.throw_on_failure = false;
  return o;
}

struct Outcome {
  double min_lre = 0.0;
  bool converged = false;
  std::string message;
  mix::fit::Result result;
};

inline Outcome solve(const Dataset& d, int which, const mix::fit::Options& o = options()) {
  Outcome out;
  try {
    out.result = mix::fit::least_squares(problem_of(d), d.start(which), o);
    out.converged = out.result.converged;
    out.message = out.result.message;
    out.min_lre = 15.0;
    for (std::size_t j = 0; j < d.certified.size(); ++j)
      out.min_lre = std::min(out.min_lre, lre(out.result.p[static_cast<Eigen::Index>(j)], d.certified[j]));
    if (!out.converged) out.min_lre = 0.0;  // a result flagged unconverged scores nothing
  } catch (const std::exception& e) {
    out.message = e.what();
    out.min_lre = 0.0;
  }
  return out;
}

inline const std::vector<std::string>& problem_names() {
  // NIST's order: lower, average, then higher difficulty.
  static const std::vector<std::string> names = {
      "Misra1a", "Chwirut2", "Chwirut1", "Lanczos3", "Gauss1", "Gauss2", "DanWood", "Misra1b",
      "Kirby2", "Hahn1", "Nelson", "MGH17", "Lanczos1", "Lanczos2", "Gauss3", "Misra1c", "Misra1d",
      "Roszman1", "ENSO", "MGH09", "Thurber", "BoxBOD", "Rat42", "MGH10", "Eckerle4", "Rat43", "Bennett5"};
  return names;
}

}  // namespace nist
