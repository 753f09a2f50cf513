#include "strata/core/errors.h"

#include "bindings.h"

namespace py = pybind11;

namespace strata::python {

// strata.Error and its kinds; InvalidArgument is also a ValueError and IoError an OSError, as Python users expect.
void bindErrors(py::module_& m) {
  static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
  static py::exception<ParseError> parse_error(m, "ParseError", error.ptr());
  // Owned by the module for the interpreter's life (never released: the translator may run until it ends).
  static PyObject* invalid =
      PyErr_NewException("strata.InvalidArgument", py::make_tuple(error, py::handle(PyExc_ValueError)).ptr(), nullptr);
  static PyObject* io =
      PyErr_NewException("strata.IoError", py::make_tuple(error, py::handle(PyExc_OSError)).ptr(), nullptr);
  m.attr("InvalidArgument") = py::handle(invalid);
  m.attr("IoError") = py::handle(io);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
      PyErr_SetString(parse_error.ptr(), e.what());
    } catch (const InvalidArgument& e) {
      PyErr_SetString(invalid, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(io, e.what());
    } catch (const Error& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });
}

}  // namespace strata::python
