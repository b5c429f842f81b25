#pragma once
// Helpers shared by the binding units of the _mixtool extension: results go to Python
// as plain dicts (the Python package wraps them in small result objects); a number that
// is not finite becomes None, as in the CLI's JSON.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Dense>

#include <cmath>
#include <optional>
#include <vector>

namespace mixpy {

namespace py = pybind11;

inline py::object num(double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); }
inline py::object num(const std::optional<double>& v) { return v ? num(*v) : py::object(py::none()); }

template <class Seq>
py::list nums(const Seq& v) {
  py::list out;
  for (auto x : v) out.append(num(static_cast<double>(x)));
  return out;
}

inline py::list matrix(const Eigen::MatrixXd& m) {
  py::list rows;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    py::list row;
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.append(num(m(i, j)));
    rows.append(row);
  }
  return rows;
}

void bind_stats(py::module_& m);
void bind_materials(py::module_& m);    // volumetrics, gradation, blend
void bind_compaction(py::module_& m);
void bind_mastercurve(py::module_& m);
void bind_dem(py::module_& m);

}  // namespace mixpy
