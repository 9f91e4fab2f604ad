// Configurations built from Python objects (kinerr.config) and the parts of a run's result that
// are not densities: query answers, their Monte Carlo counterparts and the report.
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common.hpp"
#include "kinerr/app/config.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr::python {

/// A Python tree (dict, list, tuple, str, int, float, bool; None entries of a dict left out) as
/// the YAML node tree a file would give. Numbers become the scalars YAML would hold (Python's
/// repr: the shortest text that reads back as the same double); strings are tagged as quoted,
/// so that a string is never taken for a number or a boolean. Nodes built here have no position
/// in a file, so messages name the field without "(line N)".
YAML::Node to_node(py::handle object, const std::string& path) {
  if (py::isinstance<py::dict>(object)) {
    YAML::Node map(YAML::NodeType::Map);
    for (auto item : py::reinterpret_borrow<py::dict>(object)) {
      if (!py::isinstance<py::str>(item.first))
        throw py::type_error(path + ": configuration keys are strings");
      if (item.second.is_none()) continue;
      const std::string key = item.first.cast<std::string>();
      map[key] = to_node(item.second, path.empty() ? key : path + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::list>(object) || py::isinstance<py::tuple>(object)) {
    YAML::Node list(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (auto item : py::reinterpret_borrow<py::sequence>(object))
      list.push_back(to_node(item, path + "[" + std::to_string(i++) + "]"));
    return list;
  }
  if (py::isinstance<py::bool_>(object)) return YAML::Node(object.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(object)) return YAML::Node(py::str(object).cast<std::string>());
  if (py::isinstance<py::float_>(object)) return YAML::Node(py::repr(object).cast<std::string>());
  if (py::isinstance<py::str>(object)) {
    YAML::Node text(object.cast<std::string>());
    text.SetTag("!");
    return text;
  }
  throw py::type_error(path + ": cannot be written as a configuration value: " +
                       py::repr(object).cast<std::string>());
}

namespace {

/// The report `kinerr run` writes (NAME-report.json), written by write_run_outputs() itself into
/// a temporary directory (the CLI's own code path, so the two cannot differ) and read back.
std::string report_text(RunResult& result) {
  std::string pattern = (std::filesystem::temp_directory_path() / "kinerr-report-XXXXXX").string();
  const char* directory = mkdtemp(pattern.data());
  if (directory == nullptr) throw OutputError("cannot create a temporary directory for the report");
  const OutputSpec saved = result.config.outputs;
  result.config.outputs = OutputSpec{false, false, true};
  const std::filesystem::path dir(directory);
  try {
    write_run_outputs(result, dir);
  } catch (...) {
    result.config.outputs = saved;
    std::filesystem::remove_all(dir);
    throw;
  }
  result.config.outputs = saved;
  std::ifstream in(dir / (result.config.name + "-report.json"), std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  std::filesystem::remove_all(dir);
  return text.str();
}

py::dict estimate_dict(const Estimate& e) {
  py::dict d;
  d["value"] = e.value;
  d["standard_error"] = e.standard_error;
  return d;
}

}  // namespace

void bind_results(py::module_& m) {
  py::class_<FourierAccuracySpec>(
      m, "FourierAccuracySpec",
      "fourier.tolerance / p_max / singular_terms / clamp_support / nonnegative of a RunConfig "
      "(se2/accuracy.hpp; a window is set through kinerr.config).")
      .def(py::init<>(), "Defaults: no tolerance, no p_max, singular terms and clamp on.")
      .def_readwrite("tolerance", &FourierAccuracySpec::tolerance,
                     "Error control: the L1 error of the position density, or None.")
      .def_readwrite("p_max", &FourierAccuracySpec::p_max, "The accurate path's p_max, or None.")
      .def_readwrite("singular_terms", &FourierAccuracySpec::singular_terms,
                     "Subtract the boundary and fold-circle terms.")
      .def_readwrite("clamp_support", &FourierAccuracySpec::clamp_support,
                     "Zero outside the reachable disk.")
      .def_readwrite("nonnegative", &FourierAccuracySpec::nonnegative,
                     "Clip negative values and rescale to the mass before clipping.")
      .def_property_readonly(
          "has_window", [](const FourierAccuracySpec& a) { return a.window.has_value(); },
          "Whether a window tapers the p-integral.");
  py::class_<ResourceLimits>(m, "ResourceLimits", "limits: the memory and time a run may need.")
      .def(py::init<>(), "Defaults: half the physical memory, 3600 s.")
      .def_readwrite("max_memory_bytes", &ResourceLimits::max_memory_bytes,
                     "Peak memory in bytes (0: the default fraction of the machine's).")
      .def_readwrite("max_seconds", &ResourceLimits::max_seconds, "Estimated wall time (s).");
  py::class_<QuerySpec>(m, "QuerySpec",
                        "queries of a RunConfig (lengths in the length unit, "
                        "angles in rad).")
      .def(py::init<>(), "Defaults: no eps; radii 0.5, 0.9, 0.95, 0.99; hdr 0.5, 0.9, 0.99.")
      .def_readwrite("target", &QuerySpec::target, "x0 and theta0 (world frame, an SE2).")
      .def_readwrite("eps", &QuerySpec::eps, "Disc radii.")
      .def_readwrite("delta", &QuerySpec::delta, "Orientation half-widths (rad).")
      .def_readwrite("radius_probabilities", &QuerySpec::radius_probabilities, "queries.radii.")
      .def_readwrite("hdr_probabilities", &QuerySpec::hdr_probabilities, "queries.hdr.")
      .def_readwrite("moments", &QuerySpec::moments, "queries.moments.")
      .def_readwrite("hdr_grid_count", &QuerySpec::hdr_grid_count, "queries.hdr_grid.");

  m.def(
      "_run_config_from_tree",
      [](py::dict tree, const std::string& source) {
        return parse_run_config(to_node(tree, ""), source);
      },
      py::arg("tree"), py::arg("source") = "<python>",
      "The RunConfig of a configuration tree (the mapping a YAML file holds, as Python dicts and "
      "lists), read by the same code and rules as a file. Raises ConfigError.");

  py::class_<DiscAnswer>(m, "DiscAnswer", "P(|x - x0| < eps) (docs/conventions.md §20).")
      .def_readonly("eps", &DiscAnswer::eps, "Disc radius (length unit).")
      .def_readonly("probability", &DiscAnswer::probability, "The probability.")
      .def("__repr__", [](const DiscAnswer& a) {
        return "<DiscAnswer eps=" + std::to_string(a.eps) + " P=" + std::to_string(a.probability) +
               ">";
      });
  py::class_<JointAnswer>(m, "JointAnswer", "P(|x - x0| < eps, |theta - theta0| < delta).")
      .def_readonly("eps", &JointAnswer::eps, "Disc radius (length unit).")
      .def_readonly("delta", &JointAnswer::delta, "Orientation half-width (rad).")
      .def_readonly("probability", &JointAnswer::probability, "The probability.")
      .def_readonly("period", &JointAnswer::period, "Period P of the window's series (rad).")
      .def_readonly("frequencies", &JointAnswer::frequencies, "Frequencies used.")
      .def_readonly("truncation", &JointAnswer::truncation, "Bound on the neglected tail.");
  py::class_<RadiusAnswer>(m, "RadiusAnswer", "The radius about x0 holding a probability.")
      .def_readonly("probability", &RadiusAnswer::probability, "Requested probability.")
      .def_readonly("radius", &RadiusAnswer::radius, "Radius (length unit).");
  py::class_<HdrAnswer>(m, "HdrAnswer", "A highest-density region of the position density.")
      .def_readonly("probability", &HdrAnswer::probability, "Requested probability.")
      .def_readonly("level", &HdrAnswer::level, "Density threshold (1 / length unit^2).")
      .def_readonly("area", &HdrAnswer::area, "Area of the region (length unit^2).")
      .def_readonly("mass", &HdrAnswer::mass, "Fourier mass of the cells above the level.")
      .def_readonly("cells", &HdrAnswer::cells, "Number of cells above the level.");
  py::class_<MomentAnswer>(m, "MomentAnswer", "Mean, covariance and circular orientation moment.")
      .def_readonly("radius", &MomentAnswer::radius, "Support radius about the frame origin.")
      .def_readonly("mass", &MomentAnswer::mass, "Mass the moments are of (1).")
      .def_readonly("mean", &MomentAnswer::mean, "Mean position (world frame).")
      .def_readonly("covariance", &MomentAnswer::covariance, "Position covariance (world frame).")
      .def_readonly("orientation", &MomentAnswer::orientation, "E[exp(i (theta - theta0))].");
  py::class_<QueryAnswers>(m, "QueryAnswers", "The queries answered from the Fourier transform.")
      .def_readonly("disc", &QueryAnswers::disc, "DiscAnswer per queries.eps.")
      .def_readonly("joint", &QueryAnswers::joint, "JointAnswer per (eps, delta), eps major.")
      .def_readonly("radii", &QueryAnswers::radii, "RadiusAnswer per queries.radii.")
      .def_readonly("hdr", &QueryAnswers::hdr, "HdrAnswer per queries.hdr.")
      .def_readonly("moments", &QueryAnswers::moments, "MomentAnswer.")
      .def_readonly("hdr_grid", &QueryAnswers::hdr_grid,
                    "Position density on the HDR grid (model frame, relative to hdr_origin).")
      .def_readonly("hdr_origin", &QueryAnswers::hdr_origin, "Origin of the HDR grid.")
      .def_readonly("frame", &QueryAnswers::frame, "The model's frame (an SE2).")
      .def_readonly("target_local", &QueryAnswers::target_local, "x0 in the model's frame.")
      .def_readonly("seconds", &QueryAnswers::seconds, "Wall time.")
      .def_readonly("warnings", &QueryAnswers::warnings, "Resolution problems noticed.");
  py::class_<QueryMonteCarlo>(m, "QueryMonteCarlo",
                              "The queries' Monte Carlo counterparts: dicts {value, "
                              "standard_error}, in the order of the Fourier answers.")
      .def_property_readonly(
          "disc",
          [](const QueryMonteCarlo& q) {
            py::list l;
            for (const auto& e : q.disc) l.append(estimate_dict(e));
            return l;
          },
          "Per queries.eps: P(|x - x0| < eps).")
      .def_property_readonly(
          "joint",
          [](const QueryMonteCarlo& q) {
            py::list l;
            for (const auto& e : q.joint) l.append(estimate_dict(e));
            return l;
          },
          "Per (eps, delta), eps major.")
      .def_property_readonly(
          "radii",
          [](const QueryMonteCarlo& q) {
            py::list l;
            for (const auto& e : q.radii) l.append(estimate_dict(e));
            return l;
          },
          "P(|x - x0| < the Fourier radius), per probability.")
      .def_property_readonly(
          "hdr",
          [](const QueryMonteCarlo& q) {
            py::list l;
            for (const auto& e : q.hdr) l.append(estimate_dict(e));
            return l;
          },
          "Mass of the Fourier HDR cells, per probability.")
      .def_readonly("samples", &QueryMonteCarlo::samples, "Samples drawn.")
      .def_readonly("seed", &QueryMonteCarlo::seed, "Seed.")
      .def_readonly("seconds", &QueryMonteCarlo::seconds, "Wall time.");

  m.def(
      "_result_queries",
      [](py::object self) -> py::object {
        RunResult& r = self.cast<RunResult&>();
        if (!r.queries) return py::none();
        return py::cast(&*r.queries, py::return_value_policy::reference_internal, self);
      },
      py::arg("result"));
  m.def(
      "_result_query_monte_carlo",
      [](py::object self) -> py::object {
        RunResult& r = self.cast<RunResult&>();
        if (!r.query_monte_carlo) return py::none();
        return py::cast(&*r.query_monte_carlo, py::return_value_policy::reference_internal, self);
      },
      py::arg("result"));
  m.def("nominal_arm", &nominal_arm, py::arg("chain"),
        "The nominal arm as a polyline [(x, y), ...]: the base, every joint and the tool point "
        "(world frame), as the CLI draws it.");
  m.def("_result_report_text", &report_text, py::arg("result"),
        "The text of NAME-report.json as `kinerr run` writes it for this result.");
}

}  // namespace kinerr::python
