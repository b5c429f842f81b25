// The saved master-curve fit (docs/json/README.md, "Saved fit"): mix::mastercurve::save / load.
#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "mix/error.hpp"
#include "mix/mastercurve.hpp"

namespace mix::mastercurve {
namespace {

constexpr const char* fit_format_name = "mixtool-mastercurve-fit";

nlohmann::json number_json(double v) {
  if (!std::isfinite(v)) return nullptr;
  return v;
}

}  // namespace

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(number_json(m(i, j)));
    a.push_back(row);
  }
  return a;
}

std::string save(const std::vector<NamedCurve>& curves) {
  if (curves.empty()) throw InputError("a saved master curve fit needs at least one curve");
  const auto& c0 = curves.front().curve;
  nlohmann::json j;
  j["format"] = fit_format_name;
  j["version"] = 1;
  j["kind"] = is_creep(c0.model) ? "creep" : "estar";
  j["model"] = std::string(model_name(c0.model));
  j["shift"] = std::string(shift_name(c0.shift));
  j["tref_C"] = c0.tref_C;
  j["unit"] = c0.unit;
  j["curves"] = nlohmann::json::array();
  for (const auto& n : curves) {
    nlohmann::json c;
    c["mix"] = n.mix;
    c["names"] = n.curve.names;
    nlohmann::json v = nlohmann::json::array();
    for (Eigen::Index i = 0; i < n.curve.p.size(); ++i) v.push_back(number_json(n.curve.p[i]));
    c["values"] = v;
    c["covariance"] = matrix_json(n.curve.covariance);
    c["dof"] = n.curve.dof;
    c["shift_temperatures_C"] = n.curve.shift_temperatures_C;
    j["curves"].push_back(c);
  }
  return j.dump(2) + "\n";
}

std::vector<NamedCurve> load(std::string_view text, const std::string& source) {
  const std::string& path = source;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: not a JSON master curve fit ({})", path, e.what()));
  }
  auto need = [&](const nlohmann::json& o, const char* key, const std::string& where) -> const nlohmann::json& {
    if (!o.is_object() || !o.contains(key))
      throw InputError(
          fmt::format("{}: {} has no \"{}\" (write the file with mix::mastercurve::save)", path, where, key));
    return o.at(key);
  };
  try {
    if (need(j, "format", "the fit file").get<std::string>() != fit_format_name)
      throw InputError(fmt::format("{}: \"format\" must be \"{}\"", path, fit_format_name));
    // Compared as a JSON value: a version beyond int (2e19, read as a double) is no UB.
    if (need(j, "version", "the fit file") != nlohmann::json(1))
      throw InputError(fmt::format("{}: unsupported fit file version (this mixtool reads version 1)", path));
    const auto model = parse_model(need(j, "model", "the fit file").get<std::string>());
    const auto shift = parse_shift(need(j, "shift", "the fit file").get<std::string>());
    // Every number of the file is checked where it is read, and named by its JSON path:
    // a hand-edited or truncated fit must not turn into NaN predictions.
    auto number = [&](const nlohmann::json& v, const std::string& field) {
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw InputError(fmt::format("{}: {} must be a finite number, not {}", path, field, v.dump()));
      return v.get<double>();
    };
    auto temperature = [&](const nlohmann::json& v, const std::string& field) {
      const double T = number(v, field);
      if (!(T > -273.15))
        throw InputError(fmt::format("{}: {} = {:g} °C is at or below absolute zero", path, field, T));
      return T;
    };
    const double tref = temperature(need(j, "tref_C", "the fit file"), "\"tref_C\"");
    const std::string unit = need(j, "unit", "the fit file").get<std::string>();
    std::vector<NamedCurve> out;
    std::size_t ci = 0;
    for (const auto& c : need(j, "curves", "the fit file")) {
      NamedCurve n;
      n.mix = need(c, "mix", "a curve").get<std::string>();
      const std::string where = "curve '" + n.mix + "'";
      const std::string field = fmt::format("curves[{}]", ci++);
      n.curve.model = model;
      n.curve.shift = shift;
      n.curve.tref_C = tref;
      n.curve.unit = unit;
      n.curve.names = need(c, "names", where).get<std::vector<std::string>>();
      const auto& temps = need(c, "shift_temperatures_C", where);
      if (!temps.is_array())
        throw InputError(fmt::format("{}: {}.shift_temperatures_C must be an array", path, field));
      for (std::size_t i = 0; i < temps.size(); ++i)
        n.curve.shift_temperatures_C.push_back(
            temperature(temps[i], fmt::format("{}.shift_temperatures_C[{}]", field, i)));
      const std::size_t expected = parameter_count(model, shift, n.curve.shift_temperatures_C.size());
      if (n.curve.names.size() != expected)
        throw InputError(fmt::format("{}: {}: {} parameter names, but the {} curve with {} shift factors has {}", path,
                                     where, n.curve.names.size(), model_name(model), shift_name(shift), expected));
      const auto& vals = need(c, "values", where);
      const auto k = static_cast<Eigen::Index>(n.curve.names.size());
      if (!vals.is_array() || static_cast<Eigen::Index>(vals.size()) != k)
        throw InputError(fmt::format("{}: {}: {} values for {} names", path, where, vals.size(), k));
      n.curve.p.resize(k);
      for (Eigen::Index i = 0; i < k; ++i)
        n.curve.p[i] = number(vals[static_cast<std::size_t>(i)],
                              fmt::format("{}.values[{}] ('{}')", field, i, n.curve.names[static_cast<std::size_t>(i)]));
      const auto& cov = need(c, "covariance", where);
      n.curve.covariance = Eigen::MatrixXd::Constant(k, k, NAN);
      if (!cov.is_array() || static_cast<Eigen::Index>(cov.size()) != k)
        throw InputError(fmt::format("{}: {}: covariance must be {} x {}", path, where, k, k));
      for (Eigen::Index a = 0; a < k; ++a) {
        const auto& row = cov[static_cast<std::size_t>(a)];
        if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != k)
          throw InputError(fmt::format("{}: {}: covariance must be {} x {}", path, where, k, k));
        for (Eigen::Index b = 0; b < k; ++b)
          n.curve.covariance(a, b) =
              number(row[static_cast<std::size_t>(b)], fmt::format("{}.covariance[{}][{}]", field, a, b));
        if (n.curve.covariance(a, a) < 0)
          throw InputError(fmt::format("{}: {}.covariance[{}][{}] is a variance and cannot be negative ({:g})", path,
                                       field, a, a, n.curve.covariance(a, a)));
      }
      const auto& dof = need(c, "dof", where);
      if (!dof.is_number_unsigned() || dof.get<std::size_t>() < 1)
        throw InputError(fmt::format("{}: {}.dof must be a whole number >= 1, not {}", path, field, dof.dump()));
      n.curve.dof = dof.get<std::size_t>();
      out.push_back(std::move(n));
    }
    if (out.empty()) throw InputError(fmt::format("{}: the fit file holds no curves", path));
    return out;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("{}: malformed master curve fit ({})", path, e.what()));
  }
}

}  // namespace mix::mastercurve
