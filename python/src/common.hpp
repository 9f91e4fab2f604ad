#pragma once
// Shared helpers of the kinerr Python bindings: JSON <-> Python objects, numpy views of grid
// values, factor lists, and the bind_* functions each translation unit defines.
#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <complex>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/app/provenance_json.hpp"
#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/link_error.hpp"

namespace YAML {
class Node;
}

namespace kinerr::python {

namespace py = pybind11;

/// JSON value as the equivalent Python object (dict, list, str, int, float, bool, None).
py::object to_python(const nlohmann::json& value);
/// Python object (dict with str keys, list/tuple, str, int, float, bool, None, numpy scalars) as
/// JSON. @throws py::type_error for anything else.
nlohmann::json from_python(py::handle object);
/// Provenance (core/provenance.hpp) through its JSON form.
inline py::object to_python(const Provenance& value) {
  return to_python(provenance_to_json(value));
}
inline Provenance provenance_from_python(py::handle object) {
  return provenance_from_json(from_python(object));
}

/// The factors are immutable once built; Python holds them through non-const shared pointers
/// because pybind11's holders cannot be pointers to const.
using FactorHolder = std::shared_ptr<SE2Factor>;
using ModelHolder = std::shared_ptr<AngleErrorModel>;
using LengthHolder = std::shared_ptr<LengthErrorModel>;
using FrameHolder = std::shared_ptr<FrameErrorSamples>;

inline FactorHolder to_holder(const SE2FactorPtr& factor) {
  return std::const_pointer_cast<SE2Factor>(factor);
}
inline ModelHolder to_holder(const AngleErrorModelPtr& model) {
  return std::const_pointer_cast<AngleErrorModel>(model);
}
inline LengthHolder to_holder(const LengthErrorModelPtr& model) {
  return std::const_pointer_cast<LengthErrorModel>(model);
}
inline FrameHolder to_holder(const FrameErrorSamplesPtr& samples) {
  return std::const_pointer_cast<FrameErrorSamples>(samples);
}
std::vector<SE2FactorPtr> to_factors(const std::vector<FactorHolder>& factors);
std::vector<FactorHolder> to_holders(const std::vector<SE2FactorPtr>& factors);
/// The factors of `source`: factorize() of an SE2Chain, or a sequence of SE2Factor as is.
/// @throws py::type_error for anything else.
std::vector<SE2FactorPtr> factors_of(const py::object& source);

/// Shape of a grid's values: one entry per axis (its count).
std::vector<py::ssize_t> grid_shape(const GridDensity& density);
/// One-dimensional complex numpy array holding a copy of `values`.
py::array_t<std::complex<double>> complex_array(const std::vector<std::complex<double>>& values);

/// A Python configuration tree (dicts, lists, str, int, float, bool) as the YAML node tree a file
/// would give (results.cpp); `path` names the node in type errors.
YAML::Node to_node(py::handle object, const std::string& path);

void bind_errors(py::module_& m);
void bind_se2(py::module_& m);
void bind_models(py::module_& m);
void bind_families(py::module_& m);
void bind_link_errors(py::module_& m);
void bind_chain(py::module_& m);
void bind_link_factors(py::module_& m);
void bind_grid(py::module_& m);
void bind_fourier(py::module_& m);
void bind_sampling(py::module_& m);
void bind_run(py::module_& m);
void bind_results(py::module_& m);
void bind_spatial(py::module_& m);
void bind_sweep(py::module_& m);

}  // namespace kinerr::python
