// The compiled part of the kinerr Python package (kinerr._core). The package's __init__.py
// re-exports everything defined here; kinerr/_core.pyi holds the type stubs.
#include "common.hpp"

namespace kinerr::python {

py::object to_python(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(value.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : value) list.append(to_python(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, item] : value.items()) dict[py::str(key)] = to_python(item);
      return dict;
    }
    default:
      return py::none();  // binary and discarded values never occur in kinerr's JSON
  }
}

nlohmann::json from_python(py::handle object) {
  if (object.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(object)) return object.cast<bool>();
  if (py::isinstance<py::int_>(object)) {
    // Python ints are unbounded; JSON keeps 64-bit integers.
    try {
      return object.cast<std::int64_t>();
    } catch (const py::cast_error&) {
      return object.cast<std::uint64_t>();
    }
  }
  if (py::isinstance<py::float_>(object)) return object.cast<double>();
  if (py::isinstance<py::str>(object)) return object.cast<std::string>();
  if (py::isinstance<py::dict>(object)) {
    nlohmann::json result = nlohmann::json::object();
    for (const auto& [key, item] : object.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) throw py::type_error("JSON object keys must be str");
      result[key.cast<std::string>()] = from_python(item);
    }
    return result;
  }
  if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {
    nlohmann::json result = nlohmann::json::array();
    for (const auto& item : object) result.push_back(from_python(item));
    return result;
  }
  // numpy scalars and 0-d arrays: through their Python value.
  if (py::hasattr(object, "item") && py::hasattr(object, "dtype"))
    return from_python(object.attr("item")());
  throw py::type_error("cannot convert an object of type " +
                       std::string(py::str(object.get_type().attr("__name__"))) + " to JSON");
}

std::vector<SE2FactorPtr> to_factors(const std::vector<FactorHolder>& factors) {
  return {factors.begin(), factors.end()};
}

std::vector<FactorHolder> to_holders(const std::vector<SE2FactorPtr>& factors) {
  std::vector<FactorHolder> result;
  result.reserve(factors.size());
  for (const auto& f : factors) result.push_back(to_holder(f));
  return result;
}

std::vector<SE2FactorPtr> factors_of(const py::object& source) {
  if (py::isinstance<SE2Chain>(source)) return factorize(source.cast<const SE2Chain&>());
  try {
    return to_factors(source.cast<std::vector<FactorHolder>>());
  } catch (const py::cast_error&) {
    throw py::type_error("expected an SE2Chain or a sequence of SE2Factor, got " +
                         std::string(py::str(source.get_type().attr("__name__"))));
  }
}

std::vector<py::ssize_t> grid_shape(const GridDensity& density) {
  std::vector<py::ssize_t> shape;
  for (const Axis& axis : density.axes) shape.push_back(static_cast<py::ssize_t>(axis.count));
  return shape;
}

py::array_t<std::complex<double>> complex_array(const std::vector<std::complex<double>>& values) {
  py::array_t<std::complex<double>> result(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), result.mutable_data());
  return result;
}

}  // namespace kinerr::python

namespace kinerr::python {
void bind_allocate(py::module_& m);  // python/src/allocate.cpp
}  // namespace kinerr::python

PYBIND11_MODULE(_core, m) {
  using namespace kinerr::python;
  m.doc() =
      "kinerr: large kinematic error propagation on the motion group SE(2) (Wang & Chirikjian).\n\n"
      "Compiled core of the kinerr package; import `kinerr` rather than this module.";
  m.attr("__version__") = KINERR_VERSION;
  bind_errors(m);
  bind_se2(m);
  bind_models(m);
  bind_families(m);
  bind_link_errors(m);
  bind_chain(m);
  bind_link_factors(m);
  bind_grid(m);
  bind_fourier(m);
  bind_sampling(m);
  bind_run(m);
  bind_results(m);
  bind_spatial(m);
  bind_sweep(m);
  bind_allocate(m);
}
