// Sweeps from Python: a run configuration tree with its sweep section read by the file reader's
// code (parse_sweep_config), the per-pose table, the worst pose and the sidecar.
#include <yaml-cpp/yaml.h>

#include "common.hpp"
#include "kinerr/app/sweep.hpp"
#include "kinerr/se2/queries.hpp"

namespace kinerr::python {

namespace {

SweepConfig parse_sweep_config_text(const std::string& yaml_text, const std::string& source) {
  return parse_sweep_config(yaml_text, source);
}

}  // namespace

void bind_sweep(py::module_& m) {
  py::class_<SweepConfig>(m, "SweepConfig",
                          "A sweep as parse_sweep_config() reads it (docs/config.md, 'sweep'); "
                          "build it with kinerr.config.Run(..., sweep=kinerr.config.Sweep(...)).")
      .def_readonly("run", &SweepConfig::run, "The run configuration without its sweep section.")
      .def_property_readonly(
          "poses", [](const SweepConfig& c) { return c.sweep.poses.size(); }, "Number of poses.")
      .def_property_readonly(
          "kind", [](const SweepConfig& c) { return c.sweep.kind; }, "'grid', 'list' or 'csv'.")
      .def_property_readonly(
          "fixed_target", [](const SweepConfig& c) { return c.sweep.fixed_target; },
          "Whether queries.target holds for every pose.")
      .def(
          "pose", [](const SweepConfig& c, std::size_t i) { return c.sweep.poses.at(i); },
          py::arg("index"), "Nominal joint angles of pose `index` (rad).")
      .def(
          "nominal_arm",
          [](const SweepConfig& c, std::size_t i) {
            return nominal_arm(chain_at_pose(c.run.chain, c.sweep.poses.at(i)));
          },
          py::arg("index"), "The nominal arm of pose `index` as [(x, y), ...] (world frame).")
      .def("__repr__", [](const SweepConfig& c) {
        return "<kinerr SweepConfig '" + c.run.name + "', " + std::to_string(c.sweep.poses.size()) +
               " poses>";
      });

  py::class_<SweepTable>(m, "SweepTable", "Per-pose results: columns and values[pose, column].")
      .def_readonly("columns", &SweepTable::columns, "Column names (docs/config.md, 'sweep').")
      .def_readonly("first_pose", &SweepTable::first_pose, "Index of the first row's pose.")
      .def_readonly("rows", &SweepTable::rows, "Number of poses.")
      .def_property_readonly(
          "values",
          [](const SweepTable& t) {
            py::array_t<double> a(
                {static_cast<py::ssize_t>(t.rows), static_cast<py::ssize_t>(t.columns.size())});
            std::copy(t.values.begin(), t.values.end(), a.mutable_data());
            return a;
          },
          "values[pose, column] as a (rows, columns) float64 array (a copy).");

  m.def(
      "_sweep_config_from_tree",
      [](py::dict tree, const std::string& source) {
        const std::filesystem::path p(source);
        return parse_sweep_config(
            to_node(tree, ""), source,
            p.has_parent_path() ? p.parent_path() : std::filesystem::path("."));
      },
      py::arg("tree"), py::arg("source") = "<python>",
      "The SweepConfig of a configuration tree with a sweep section, read by the same code and "
      "rules as a file (sweep.csv relative to the folder of `source`). Raises ConfigError.");
  m.def("parse_sweep_config", &parse_sweep_config_text, py::arg("yaml_text"),
        py::arg("source") = "<string>",
        "Parses a configuration with a sweep section (docs/config.md, 'sweep'). Raises "
        "ConfigError.");
  m.def(
      "run_sweep",
      [](const SweepConfig& config) {
        py::gil_scoped_release release;
        return run_sweep(config, shard_range(config.sweep.poses.size(), 1, 1));
      },
      py::arg("config"), "Every pose of the sweep, as `kinerr sweep` computes them.");
  m.def("worst_pose", &worst_pose, py::arg("config"), py::arg("table"),
        "Row of the worst pose: smallest picture probability, or largest picture radius.");
  m.def(
      "sweep_sidecar",
      [](const SweepConfig& c, const SweepTable& t) { return to_python(sweep_sidecar(c, t)); },
      py::arg("config"), py::arg("table"), "NAME-sweep.json as `kinerr sweep` writes it.");
  m.def("write_sweep_outputs", &write_sweep_outputs, py::arg("config"), py::arg("table"),
        py::arg("directory"), py::call_guard<py::gil_scoped_release>(),
        "NAME-sweep.csv, .npy, .json and .png, as `kinerr sweep` writes them.");
}

}  // namespace kinerr::python
