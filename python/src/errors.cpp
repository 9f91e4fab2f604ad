// kinerr's C++ exceptions as Python exceptions. str(exception) is the C++ what(), the text the CLI
// prints after "kinerr: "; `field` (and `file` for ConfigError) are attributes as well.
#include "kinerr/core/errors.hpp"
#include "common.hpp"

namespace kinerr::python {

namespace {

// Owned by the module (module attributes hold a reference); never released before exit.
PyObject* error_type = nullptr;
PyObject* invalid_input_type = nullptr;
PyObject* config_error_type = nullptr;
PyObject* resource_limit_type = nullptr;
PyObject* output_error_type = nullptr;

PyObject* new_exception(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string qualified = std::string("kinerr.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // steals nothing: add_object increments the count
  return type;
}

void raise(PyObject* type, const char* message,
           std::initializer_list<std::pair<const char*, std::string>> attributes) {
  py::object exception = py::reinterpret_borrow<py::object>(type)(message);
  for (const auto& [name, value] : attributes) exception.attr(name) = value;
  PyErr_SetObject(type, exception.ptr());
}

}  // namespace

void bind_errors(py::module_& m) {
  const py::handle value_error(PyExc_ValueError), memory_error(PyExc_MemoryError),
      os_error(PyExc_OSError), exception(PyExc_Exception);
  error_type = new_exception(m, "Error", "Base class of every exception kinerr raises.",
                             py::make_tuple(exception));
  const py::handle error(error_type);
  invalid_input_type = new_exception(
      m, "InvalidInput",
      "A parameter or input that violates a documented rule (negative deviation, NaN, impossible "
      "grid, ...).\n\nstr(e) reads 'FIELD: rule' (`kinerr run` prints it after the "
      "configuration's file name); e.field names the offending field. A ValueError.",
      py::make_tuple(error, value_error));
  config_error_type = new_exception(
      m, "ConfigError",
      "A configuration that cannot be used: malformed YAML, unknown key, wrong type, bad value.\n\n"
      "str(e) reads 'FILE: FIELD (line N): problem', as the CLI prints it; e.file and e.field "
      "name the source and the field. A ValueError.",
      py::make_tuple(error, value_error));
  resource_limit_type = new_exception(
      m, "ResourceLimit",
      "A request that would need more memory or time than kinerr allows (too many grid values, "
      "samples or brute-force poses). Both a ValueError and a MemoryError.",
      py::make_tuple(error, value_error, memory_error));
  output_error_type =
      new_exception(m, "OutputError", "An output file that could not be written. An OSError.",
                    py::make_tuple(error, os_error));

  // Registered after pybind11's defaults, so tried first; the most derived types come first.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ConfigError& e) {
      raise(config_error_type, e.what(), {{"file", e.file()}, {"field", e.field()}});
    } catch (const InvalidInput& e) {
      raise(invalid_input_type, e.what(), {{"field", e.field()}});
    } catch (const ResourceLimit& e) {
      raise(resource_limit_type, e.what(), {});
    } catch (const OutputError& e) {
      raise(output_error_type, e.what(), {});
    }
  });
}

}  // namespace kinerr::python
