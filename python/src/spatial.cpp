// Spatial (SE(3)) runs from Python: the configuration tree of kinerr.config's spatial objects read
// by the file reader's code (parse_spatial_config), the run, its densities and its report.
#include <yaml-cpp/yaml.h>

#include "common.hpp"
#include "kinerr/app/io.hpp"
#include "kinerr/app/spatial.hpp"

namespace kinerr::python {

namespace {

/// {stem: GridDensity}: the densities the CLI writes as NAME-STEM.npy, each carrying its
/// sidecar's parameters (copies; built once per call).
py::dict spatial_density_dict(const SpatialRunResult& r) {
  py::dict out;
  for (SpatialDensity& d : spatial_densities(r)) {
    if (d.extra.contains("parameters"))
      d.density.parameters = provenance_from_json(d.extra["parameters"]);
    out[py::str(d.stem)] = py::cast(std::move(d.density));
  }
  return out;
}

py::dict spatial_sidecar_dict(const SpatialRunResult& r) {
  py::dict out;
  for (const SpatialDensity& d : spatial_densities(r))
    out[py::str(d.stem)] = to_python(density_sidecar(d.density, d.extra));
  return out;
}

}  // namespace

void bind_spatial(py::module_& m) {
  py::class_<SpatialRunConfig>(m, "SpatialRunConfig",
                               "A spatial (SE(3)) run as parse_spatial_config() reads it "
                               "(docs/config.md, 'Spatial arms'); build it with "
                               "kinerr.config.SpatialRun.")
      .def_readonly("name", &SpatialRunConfig::name, "Output file stem.")
      .def_readonly("source", &SpatialRunConfig::source, "File name used in messages.")
      .def_readonly("description", &SpatialRunConfig::description,
                    "'dh standard', 'dh modified', 'poe' or 'urdf FILE'.")
      .def_readonly("length_unit", &SpatialRunConfig::length_unit, "units.length.")
      .def_readonly("angle_unit", &SpatialRunConfig::angle_unit, "units.angle.")
      .def_property_readonly(
          "joints", [](const SpatialRunConfig& c) { return c.chain.joints.size(); },
          "Number of joints.")
      .def_property_readonly(
          "samples", [](const SpatialRunConfig& c) { return c.monte_carlo.samples; },
          "methods.monte_carlo.samples.")
      .def_property_readonly(
          "seed", [](const SpatialRunConfig& c) { return c.monte_carlo.seed; },
          "methods.monte_carlo.seed.")
      .def_property_readonly(
          "threads", [](const SpatialRunConfig& c) { return c.monte_carlo.threads; },
          "threads (0: all cores).")
      .def_property_readonly(
          "qmc",
          [](const SpatialRunConfig& c) {
            return c.monte_carlo.points == SE3SamplingOptions::Points::sobol;
          },
          "Whether methods.monte_carlo.qmc asks for scrambled Sobol' points.")
      .def_property_readonly(
          "replicates", [](const SpatialRunConfig& c) { return c.monte_carlo.replicates; },
          "methods.monte_carlo.qmc.replicates.")
      .def_property_readonly(
          "gaussian_orders",
          [](const SpatialRunConfig& c) {
            std::vector<std::string> out;
            for (const SE3GaussianOrder o : c.gaussian_orders) out.push_back(to_string(o));
            return out;
          },
          "methods.gaussian.")
      .def_readonly("so3_band_limit", &SpatialRunConfig::so3_band_limit,
                    "methods.so3_orientation.band_limit, or None.")
      .def_readonly("angle_bins", &SpatialRunConfig::angle_bins, "angle_density.bins.")
      .def_readonly("angle_max", &SpatialRunConfig::angle_max,
                    "angle_density.max (rad), or None: from the Monte Carlo sample.")
      .def_readonly("npy", &SpatialRunConfig::npy, "outputs.npy.")
      .def_readonly("png", &SpatialRunConfig::png, "outputs.png.")
      .def_readonly("report", &SpatialRunConfig::report, "outputs.report.")
      .def_property_readonly(
          "queries", [](const SpatialRunConfig& c) { return c.queries.size(); },
          "Number of queries.")
      .def("__repr__", [](const SpatialRunConfig& c) {
        return "<kinerr SpatialRunConfig '" + c.name + "', " + c.description + ", " +
               std::to_string(c.chain.joints.size()) + " joints>";
      });

  py::class_<SpatialRunResult>(m, "SpatialRunResult",
                               "What execute_spatial_run() returns; kinerr.SpatialResult wraps it.")
      .def_readonly("config", &SpatialRunResult::config, "The configuration that was run.")
      .def_readonly("seconds", &SpatialRunResult::seconds, "Wall time of the run.")
      .def_readonly("angle_max", &SpatialRunResult::angle_max,
                    "The angle-error densities' range [0, angle_max] (rad).")
      .def_property_readonly(
          "nominal_joints",
          [](const SpatialRunResult& r) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(r.nominal_joints.size()), static_cast<py::ssize_t>(3)});
            auto v = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < r.nominal_joints.size(); ++i)
              for (int k = 0; k < 3; ++k)
                v(static_cast<py::ssize_t>(i), k) = r.nominal_joints[i][k];
            return a;
          },
          "Nominal joint origins, base to tool, as an (n, 3) array (length unit).")
      .def_property_readonly("densities", &spatial_density_dict,
                             "{stem: GridDensity}: angle-error-monte_carlo, angle-error-so3 (with "
                             "methods.so3_orientation), position-xy, position-xz, position-yz; "
                             "the arrays of NAME-STEM.npy, parameters as in the sidecars.")
      .def_property_readonly("sidecars", &spatial_sidecar_dict,
                             "{stem: dict}: the JSON sidecars NAME-STEM.json the CLI writes.")
      .def(
          "report", [](const SpatialRunResult& r) { return to_python(spatial_report(r)); },
          "NAME-report.json as `kinerr run` writes it, as a dict.")
      .def("summary", &format_spatial_summary, "The table `kinerr run` prints.")
      .def("__repr__", [](const SpatialRunResult& r) {
        return "<kinerr SpatialRunResult '" + r.config.name +
               "': " + std::to_string(r.answers.size()) + " queries>";
      });

  m.def(
      "_spatial_config_from_tree",
      [](py::dict tree, const std::string& source) {
        return parse_spatial_config(to_node(tree, ""), source);
      },
      py::arg("tree"), py::arg("source") = "<python>",
      "The SpatialRunConfig of a configuration tree (what a YAML file holds), read by the same "
      "code and rules as a file. Raises ConfigError.");
  m.def("parse_spatial_config",
        static_cast<SpatialRunConfig (*)(const std::string&, const std::string&)>(
            &parse_spatial_config),
        py::arg("yaml_text"), py::arg("source") = "<string>",
        "Parses a spatial YAML configuration (docs/config.md, 'Spatial arms'). Raises "
        "ConfigError.");
  m.def(
      "execute_spatial_run",
      [](const SpatialRunConfig& config) {
        const SpatialRunConfig copy = config;
        py::gil_scoped_release release;
        return execute_spatial_run(copy);
      },
      py::arg("config"), "Runs a spatial configuration exactly as `kinerr run` does.");
  m.def("write_spatial_outputs", &write_spatial_outputs, py::arg("result"), py::arg("directory"),
        py::call_guard<py::gil_scoped_release>(),
        "Writes what the configuration's outputs enable, as `kinerr run` does.");
}

}  // namespace kinerr::python
