// _mixtool: the compiled half of the `mixtool` Python package (python/mixtool/). It
// binds libmix's request/result functions thinly; the package adds the Python-side
// input conversion and result objects. Long computations release the GIL.
#include "bind.hpp"

#include "mix/error.hpp"

PYBIND11_MODULE(_mixtool, m) {
  namespace py = pybind11;
  m.doc() = "libmix bindings (use the `mixtool` package, not this module directly)";
  m.attr("__version__") = MIX_VERSION;
  // mix::Error and its subclasses keep their message; translators registered later are
  // tried first, so the subclasses are registered after the base.
  static py::exception<mix::Error> error(m, "Error", PyExc_Exception);
  const py::tuple input_bases = py::make_tuple(error, py::handle(PyExc_ValueError));
  static py::exception<mix::InputError> input(m, "InputError", input_bases);
  const py::tuple numerical_bases = py::make_tuple(error, py::handle(PyExc_ArithmeticError));
  static py::exception<mix::NumericalError> numerical(m, "NumericalError", numerical_bases);
  const py::tuple io_bases = py::make_tuple(error, py::handle(PyExc_OSError));
  static py::exception<mix::IoError> io(m, "IoError", io_bases);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mix::InputError& e) {
      PyErr_SetString(input.ptr(), e.what());
    } catch (const mix::NumericalError& e) {
      PyErr_SetString(numerical.ptr(), e.what());
    } catch (const mix::IoError& e) {
      PyErr_SetString(io.ptr(), e.what());
    } catch (const mix::Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
  mixpy::bind_stats(m);
  mixpy::bind_materials(m);
  mixpy::bind_compaction(m);
  mixpy::bind_mastercurve(m);
  mixpy::bind_dem(m);
}
