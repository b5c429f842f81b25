// mix::mastercurve: fit a |E*| or creep-stiffness master curve with its shift factors,
// and predict from a fitted (or saved) curve.
#include <fmt/format.h>

#include <string>

#include "bind.hpp"
#include "mix/error.hpp"
#include "mix/mastercurve.hpp"

namespace mixpy {
namespace {

namespace mc = mix::mastercurve;

py::dict curve_dict(const mc::Curve& c) {
  py::dict d;
  d["model"] = std::string(mc::model_name(c.model));
  d["shift"] = std::string(mc::shift_name(c.shift));
  d["tref_C"] = c.tref_C;
  d["unit"] = c.unit;
  d["names"] = c.names;
  d["p"] = nums(c.p);
  d["covariance"] = matrix(c.covariance);
  d["dof"] = c.dof;
  d["shift_temperatures_C"] = c.shift_temperatures_C;
  return d;
}

// Numbers of a saved curve; None (a non-finite value, as num() writes it) is NaN.
std::vector<double> doubles(const py::handle& list, const char* key) {
  if (!py::isinstance<py::sequence>(list) || py::isinstance<py::str>(list))
    throw mix::InputError(fmt::format("master curve: '{}' is not a list of numbers", key));
  std::vector<double> out;
  for (const auto& x : list) {
    if (x.is_none()) out.push_back(NAN);
    else if (py::isinstance<py::float_>(x) || py::isinstance<py::int_>(x)) out.push_back(x.cast<double>());
    else throw mix::InputError(fmt::format("master curve: '{}' holds a value that is not a number", key));
  }
  return out;
}

// The inverse of curve_dict (a curve saved with to_dict()).
mc::Curve curve_from(const py::dict& d) {
  auto need = [&](const char* key) -> py::object {
    if (!d.contains(key)) throw mix::InputError(fmt::format("master curve: no '{}'", key));
    return d[key];
  };
  mc::Curve c;
  c.model = mc::parse_model(need("model").cast<std::string>());
  c.shift = mc::parse_shift(need("shift").cast<std::string>());
  c.tref_C = need("tref_C").cast<double>();
  c.unit = need("unit").cast<std::string>();
  c.names = need("names").cast<std::vector<std::string>>();
  const auto p = doubles(need("p"), "p");
  c.p = Eigen::Map<const Eigen::VectorXd>(p.data(), Eigen::Index(p.size()));
  std::vector<std::vector<double>> cov;
  for (const auto& row : need("covariance")) cov.push_back(doubles(row, "covariance"));
  c.covariance.resize(Eigen::Index(cov.size()), Eigen::Index(cov.size()));
  for (std::size_t i = 0; i < cov.size(); ++i) {
    if (cov[i].size() != cov.size()) throw mix::InputError("master curve: the covariance is not a square matrix");
    for (std::size_t j = 0; j < cov.size(); ++j) c.covariance(Eigen::Index(i), Eigen::Index(j)) = cov[i][j];
  }
  if (cov.size() != p.size())
    throw mix::InputError(fmt::format("master curve: {} parameters but a {}x{} covariance", p.size(), cov.size(), cov.size()));
  c.dof = need("dof").cast<std::size_t>();
  c.shift_temperatures_C = doubles(need("shift_temperatures_C"), "shift_temperatures_C");
  return c;
}

}  // namespace

void bind_mastercurve(py::module_& m) {
  m.def(
      "fit_master_curve",
      [](const std::vector<double>& temperature_C, const std::vector<double>& x, const std::vector<double>& modulus,
         const std::string& model, const std::string& shift, double tref_C, double creep_time_s,
         const std::string& unit, const std::string& label) {
        if (x.size() != temperature_C.size() || modulus.size() != temperature_C.size())
          throw mix::InputError(fmt::format("{}: temperature_C, x and modulus must have the same length (got {}, {}, {})",
                                            label, temperature_C.size(), x.size(), modulus.size()));
        std::vector<mc::Point> points;
        for (std::size_t i = 0; i < x.size(); ++i) points.push_back({temperature_C[i], x[i], modulus[i]});
        mc::Options o;
        o.model = mc::parse_model(model);
        o.shift = mc::parse_shift(shift);
        o.tref_C = tref_C;
        o.creep_time_s = creep_time_s;
        o.unit = unit;
        mc::Fit f;
        {
          py::gil_scoped_release unlocked;
          f = mc::fit_master_curve(points, o, label);
        }
        py::dict d;
        d["label"] = label;
        d["creep"] = mc::is_creep(o.model);
        d["creep_time_s"] = creep_time_s;
        d["curve"] = curve_dict(f.curve);
        py::list params;
        for (const auto& p : f.parameters) {
          py::dict e;
          e["name"] = p.name, e["unit"] = p.unit, e["value"] = num(p.value), e["std_error"] = num(p.std_error);
          e["fixed"] = p.fixed, e["at_bound"] = p.at_bound;
          params.append(e);
        }
        d["parameters"] = params;
        py::list shifts;
        for (const auto& s : f.shift_factors) {
          py::dict e;
          e["temperature_C"] = s.temperature_C, e["points"] = s.points;
          e["log10_aT"] = num(s.log10_aT), e["std_error"] = num(s.std_error);
          if (mc::is_creep(o.model)) {
            e["stiffness"] = num(s.stiffness), e["stiffness_se_log10"] = num(s.stiffness_se_log10);
            e["m_value"] = num(s.m_value), e["m_value_se"] = num(s.m_value_se);
          }
          shifts.append(e);
        }
        d["shift_factors"] = shifts;
        py::list pts;
        for (const auto& p : f.points) {
          py::dict e;
          e["temperature_C"] = p.temperature_C, e["x"] = p.x, e["log10_aT"] = num(p.log10_aT);
          e["reduced_x"] = num(p.reduced_x), e["measured"] = num(p.measured), e["fitted"] = num(p.fitted);
          e["residual_log10"] = num(p.residual_log10);
          pts.append(e);
        }
        d["points"] = pts;
        d["n"] = f.n, d["k"] = f.k;
        d["ssr"] = num(f.ssr), d["se_log10"] = num(f.se), d["sy_log10"] = num(f.sy);
        d["se_sy"] = num(f.se_sy), d["r_squared"] = num(f.r_squared);
        d["iterations"] = f.iterations;
        d["start_ssr"] = nums(f.start_ssr);
        d["notes"] = f.notes;
        return d;
      },
      py::arg("temperature_C"), py::arg("x"), py::arg("modulus"), py::arg("model"), py::arg("shift"),
      py::arg("tref_C"), py::arg("creep_time_s"), py::arg("unit"), py::arg("label"));

  // Predictions at (T, x) pairs from a curve dict; columns of equal length.
  m.def(
      "predict_master_curve",
      [](const py::dict& curve, const std::vector<double>& temperature_C, const std::vector<double>& x) {
        const mc::Curve c = curve_from(curve);
        if (x.size() != temperature_C.size())
          throw mix::InputError(fmt::format("temperature_C and x must have the same length (got {}, {})",
                                            temperature_C.size(), x.size()));
        std::vector<mc::Prediction> out;
        {
          py::gil_scoped_release unlocked;
          for (std::size_t i = 0; i < x.size(); ++i) out.push_back(mc::predict(c, temperature_C[i], x[i]));
        }
        py::dict d;
        auto column = [&](const char* key, double mc::Prediction::*member) {
          py::list l;
          for (const auto& p : out) l.append(num(p.*member));
          d[key] = l;
        };
        column("temperature_C", &mc::Prediction::temperature_C);
        column("x", &mc::Prediction::x);
        column("log10_aT", &mc::Prediction::log10_aT);
        column("reduced_x", &mc::Prediction::reduced_x);
        column("modulus", &mc::Prediction::modulus);
        column("se_log10", &mc::Prediction::se_log10);
        column("lower", &mc::Prediction::lower);
        column("upper", &mc::Prediction::upper);
        if (mc::is_creep(c.model)) {
          column("m_value", &mc::Prediction::m_value);
          column("m_value_se", &mc::Prediction::m_value_se);
        }
        return d;
      },
      py::arg("curve"), py::arg("temperature_C"), py::arg("x"));
}

}  // namespace mixpy
