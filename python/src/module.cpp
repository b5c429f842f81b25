// _mixtool: the compiled half of the `mixtool` Python package (python/mixtool/). It
// binds libmix's request/result functions thinly; the package adds the Python-side
// input conversion and result objects. Long computations release the GIL.
#include "bind.hpp"

#include "mix/error.hpp"

PYBIND11_MODULE(_mixtool, m) {
  namespace py = pybind11;
  m.doc() = "libmix bindings (use the `mixtool` package, not this module directly)";
  m.attr("__version__") = MIX_VERSION;
  // mix::Error and its subclasses become mixtool.Error, InputError (also a ValueError),
  // NumericalError (ArithmeticError) and IoError (OSError) with the same message; the
  // most derived class is caught first.
  // The classes live as long as the process (never destroyed after the interpreter).
  static const auto* error = new py::exception<mix::Error>(m, "Error", PyExc_Exception);
  static const auto* input =
      new py::exception<mix::InputError>(m, "InputError", py::make_tuple(*error, py::handle(PyExc_ValueError)));
  static const auto* numerical = new py::exception<mix::NumericalError>(
      m, "NumericalError", py::make_tuple(*error, py::handle(PyExc_ArithmeticError)));
  static const auto* io = new py::exception<mix::IoError>(m, "IoError", py::make_tuple(*error, py::handle(PyExc_OSError)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mix::InputError& e) {
      PyErr_SetString(input->ptr(), e.what());
    } catch (const mix::NumericalError& e) {
      PyErr_SetString(numerical->ptr(), e.what());
    } catch (const mix::IoError& e) {
      PyErr_SetString(io->ptr(), e.what());
    } catch (const mix::Error& e) {
      PyErr_SetString(error->ptr(), e.what());
    }
  });
  mixpy::bind_stats(m);
  mixpy::bind_materials(m);
  mixpy::bind_compaction(m);
  mixpy::bind_mastercurve(m);
  mixpy::bind_dem(m);
}
