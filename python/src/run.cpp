// Configurations (YAML) and the run pipeline that `kinerr run` and `kinerr paper` execute.
#include "kinerr/app/run.hpp"
#include "common.hpp"
#include "kinerr/app/config.hpp"
#include "kinerr/app/output_set.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr::python {

namespace {

/// Densities of a result as {method: {grid: GridDensity}}; the GridDensity objects refer into
/// the result (no copies) and keep it alive.
py::dict result_densities(py::object self) {
  RunResult& result = self.cast<RunResult&>();
  py::dict methods;
  for (auto& [method, grids] : result.densities) {
    py::dict by_grid;
    for (auto& [grid, density] : grids)
      by_grid[py::str(to_string(grid))] =
          py::cast(&density, py::return_value_policy::reference_internal, self);
    methods[py::str(to_string(method))] = by_grid;
  }
  return methods;
}

}  // namespace

void bind_run(py::module_& m) {
  py::class_<CartesianGridSpec>(m, "CartesianGridSpec",
                                "grids.cartesian of a configuration: cells over [x_min, x_max] x "
                                "[y_min, y_max], values at the cell centres.")
      .def(py::init([](double x_min, double x_max, double y_min, double y_max, std::size_t x_count,
                       std::size_t y_count) {
             return CartesianGridSpec{x_min, x_max, y_min, y_max, x_count, y_count};
           }),
           py::arg("x_min") = -1.0, py::arg("x_max") = 1.0, py::arg("y_min") = -1.0,
           py::arg("y_max") = 1.0, py::arg("x_count") = 100, py::arg("y_count") = 100,
           "Extent and cell counts.")
      .def_readwrite("x_min", &CartesianGridSpec::x_min, "Left edge.")
      .def_readwrite("x_max", &CartesianGridSpec::x_max, "Right edge.")
      .def_readwrite("y_min", &CartesianGridSpec::y_min, "Bottom edge.")
      .def_readwrite("y_max", &CartesianGridSpec::y_max, "Top edge.")
      .def_readwrite("x_count", &CartesianGridSpec::x_count, "Cells along x.")
      .def_readwrite("y_count", &CartesianGridSpec::y_count, "Cells along y.");
  py::class_<PolarGridSpec>(
      m, "PolarGridSpec",
      "grids.polar: r_j = (j + 1/2) r_max / r_count, phi_l = 2 pi l / phi_count.")
      .def(py::init([](double r_max, std::size_t r_count, std::size_t phi_count) {
             return PolarGridSpec{r_max, r_count, phi_count};
           }),
           py::arg("r_max") = 1.0, py::arg("r_count") = 200, py::arg("phi_count") = 360,
           "Outer radius and counts.")
      .def_readwrite("r_max", &PolarGridSpec::r_max, "Outer radius.")
      .def_readwrite("r_count", &PolarGridSpec::r_count, "Number of radii.")
      .def_readwrite("phi_count", &PolarGridSpec::phi_count, "Number of angles.");
  py::class_<OrientationGridSpec>(m, "OrientationGridSpec",
                                  "grids.orientation: `count` cell centres over [-pi, pi).")
      .def(py::init([](std::size_t count) {
             OrientationGridSpec spec;
             spec.count = count;
             return spec;
           }),
           py::arg("count") = 180, "Number of cells.")
      .def_readwrite("count", &OrientationGridSpec::count, "Number of cells.")
      .def_readwrite("range", &OrientationGridSpec::range,
                     "(lo, hi) in rad (world orientation), or None: the whole circle.");
  py::class_<FullGridSpec>(m, "FullGridSpec",
                           "grids.full: a Cartesian plane times theta_count angles.")
      .def(py::init([](const CartesianGridSpec& plane, std::size_t theta_count) {
             return FullGridSpec{plane, theta_count};
           }),
           py::arg("plane") = CartesianGridSpec{}, py::arg("theta_count") = 36,
           "Plane and number of orientation cells.")
      .def_readwrite("plane", &FullGridSpec::plane, "The (x, y) cells.")
      .def_readwrite("theta_count", &FullGridSpec::theta_count,
                     "Orientation cells over [-pi, pi).");
  py::class_<FourierSpec>(m, "FourierSpec", "fourier: band limit and p-grid of a configuration.")
      .def(py::init([](int band_limit, const RadialQuadrature& quadrature,
                       std::optional<double> resolution_tolerance) {
             FourierSpec spec;
             spec.band_limit = band_limit;
             spec.quadrature = quadrature;
             spec.resolution_tolerance = resolution_tolerance;
             return spec;
           }),
           py::arg("band_limit") = 10,
           py::arg("quadrature") = RadialQuadrature::paper_uniform(0.2, 300),
           py::arg("resolution_tolerance") = py::none(),
           "Band limit M and p-grid rule, or a tolerance from which the run chooses both.")
      .def_readwrite("band_limit", &FourierSpec::band_limit, "M: |m|, |n| <= M.")
      .def_readwrite("quadrature", &FourierSpec::quadrature, "The p-grid rule.")
      .def_property(
          "frame", [](const FourierSpec& s) { return std::string(to_string(s.frame)); },
          [](FourierSpec& s, const std::string& name) {
            if (name != "base" && name != "tool")
              throw InvalidInput("fourier_spec.frame", "must be 'base' or 'tool'");
            s.frame = name == "tool" ? Frame::tool : Frame::base;
          },
          "fourier.frame: 'base' or 'tool' (the error in the nominal tool frame).")
      .def_readwrite("unresolved_error", &FourierSpec::unresolved_error,
                     "fourier.unresolved: True ('error') refuses a run the resolution assessment "
                     "warns about; False ('warn') reports it.")
      .def_readwrite("accuracy", &FourierSpec::accuracy,
                     "FourierAccuracySpec: tolerance, p_max and the accurate path's options.")
      .def_readwrite("resolution_tolerance", &FourierSpec::resolution_tolerance,
                     "fourier.resolution.tolerance: if set, the band limit and p-grid come from "
                     "choose_resolution() instead of band_limit and quadrature; None otherwise.");
  py::class_<OutputSpec>(m, "OutputSpec", "outputs: which files write_run_outputs() writes.")
      .def(py::init([](bool npy, bool png, bool report) {
             return OutputSpec{npy, png, report};
           }),
           py::arg("npy") = true, py::arg("png") = true, py::arg("report") = true,
           "Densities (.npy + .json), pictures, report.json.")
      .def_readwrite("npy", &OutputSpec::npy, "Densities as .npy with .json sidecars.")
      .def_readwrite("png", &OutputSpec::png, "Pictures.")
      .def_readwrite("report", &OutputSpec::report, "report.json with comparisons and timings.");

  py::class_<RunConfig>(
      m, "RunConfig",
      "A run: an arm, the methods and their resolution, the grids and the outputs (what a YAML "
      "configuration holds; docs/config.md). Optional members (brute_force, monte_carlo, "
      "cartesian, polar, orientation, full) are None when off; reading one gives a copy, so "
      "assign a whole spec to change it.")
      .def(py::init<>(), "Defaults: an empty chain, Fourier on at the paper's resolution, no grid.")
      .def_readwrite("name", &RunConfig::name, "Output file stem.")
      .def_readwrite("source", &RunConfig::source, "File name used in messages.")
      .def_readwrite("chain", &RunConfig::chain, "The arm.")
      .def_readwrite("angle_unit", &RunConfig::angle_unit, "'deg' or 'rad' (as the file gave it).")
      .def_readwrite("fourier", &RunConfig::fourier, "Whether the Fourier method runs.")
      .def_readwrite("fourier_spec", &RunConfig::fourier_spec, "Band limit and p-grid.")
      .def_readwrite("brute_force", &RunConfig::brute_force, "BruteForceOptions or None.")
      .def_readwrite("monte_carlo", &RunConfig::monte_carlo, "MonteCarloOptions or None.")
      .def_readwrite("exact", &RunConfig::exact,
                     "methods.exact: the 2R/3R exact reference (se2/exact.hpp).")
      .def_readwrite("gaussian_first_order", &RunConfig::gaussian_first_order,
                     "Whether the small-error Gaussian (adjoint compounding) runs.")
      .def_readwrite("gaussian_second_order", &RunConfig::gaussian_second_order,
                     "Whether the small-error Gaussian with second-order BCH terms runs.")
      .def_readwrite("threads", &RunConfig::threads,
                     "Threads for every method (0: all cores); results do not depend on it.")
      .def_readwrite("cartesian", &RunConfig::cartesian, "CartesianGridSpec or None.")
      .def_readwrite("polar", &RunConfig::polar, "PolarGridSpec or None.")
      .def_readwrite("orientation", &RunConfig::orientation, "OrientationGridSpec or None.")
      .def_readwrite("full", &RunConfig::full, "FullGridSpec or None.")
      .def_readwrite("outputs", &RunConfig::outputs, "Which files write_run_outputs() writes.")
      .def_readwrite("queries", &RunConfig::queries, "QuerySpec or None.")
      .def_readwrite("limits", &RunConfig::limits, "ResourceLimits of the run.")
      .def(
          "__repr__",
          [](const RunConfig& c) {
            return "<kinerr RunConfig '" + c.name + "', " + std::to_string(c.chain.links.size()) +
                   " links>";
          },
          "Name and number of links.");

  py::class_<RunResult>(m, "RunResult",
                        "What execute_run() returns: the configuration, every density and the "
                        "time of each method.")
      .def_readonly("config", &RunResult::config, "The configuration that was run.")
      .def_property_readonly("densities", &result_densities,
                             "{method: {grid: GridDensity}}, method in fourier, brute_force, "
                             "monte_carlo, gaussian_first_order, gaussian_second_order, grid in "
                             "cartesian, polar, orientation, full. The "
                             "densities are views into the result (no copies).")
      .def(
          "density",
          [](RunResult& r, const std::string& method, const std::string& grid) -> GridDensity& {
            const auto kind = parse_method(method);
            const auto m_it = kind ? r.densities.by_method.find(*kind) : r.densities.end();
            if (m_it == r.densities.end())
              throw py::key_error("no method '" + method + "' in this result");
            const auto name = parse_grid_name(grid);
            const auto g_it = name ? m_it->second.find(*name) : m_it->second.end();
            if (g_it == m_it->second.end())
              throw py::key_error("no grid '" + grid + "' for method '" + method + "'");
            return g_it->second;
          },
          py::arg("method"), py::arg("grid"), py::return_value_policy::reference_internal,
          "The density of `method` on `grid` (a view into the result). Raises KeyError.")
      .def_readonly("seconds", &RunResult::seconds, "Wall time of each method in seconds.")
      .def_property_readonly(
          "findings",
          [](const RunResult& r) {
            nlohmann::json list = nlohmann::json::array();
            for (const auto& f : r.findings) list.push_back(provenance_to_json(f.describe()));
            return to_python(list);
          },
          "The resolution assessment's findings (what the CLI prints as 'kinerr: warning: ...'): "
          "a list of dicts with field, check, severity, message, value and limit.")
      .def_property_readonly(
          "cross_check",
          [](const RunResult& r) -> py::object {
            return r.cross_check ? to_python(r.cross_check->to_json()) : py::none();
          },
          "Fourier against Monte Carlo (None without both): a dict with alpha, z_limit, "
          "noise_floor_factor, agrees and checks (quantity, reference, fourier, reference_value, "
          "statistic, limit, agrees).")
      .def_property_readonly("refused", &RunResult::refused,
                             "True when the cross-check disagrees and fourier.unresolved is error "
                             "(kinerr run exits with 3).")
      .def(
          "__repr__",
          [](const RunResult& r) {
            std::string text = "<kinerr RunResult '" + r.config.name + "':";
            for (const auto& [method, grids] : r.densities) {
              text += std::string(" ") + to_string(method) + "(";
              bool first = true;
              for (const auto& [grid, d] : grids) {
                text += std::string(first ? "" : ", ") + to_string(grid);
                first = false;
              }
              text += ")";
            }
            return text + ">";
          },
          "Methods and grids.");

  m.def("parse_run_config",
        static_cast<RunConfig (*)(const std::string&, const std::string&)>(&parse_run_config),
        py::arg("yaml_text"), py::arg("source") = "<string>",
        "Parses a YAML configuration (docs/config.md); `source` names it in messages. Raises "
        "ConfigError ('SOURCE: FIELD (line N): problem') for malformed YAML, unknown keys, wrong "
        "types, missing keys and bad values.");
  m.def("load_run_config", &load_run_config, py::arg("path"),
        "Reads and parses a YAML configuration file. Raises ConfigError (also if the file cannot "
        "be read) with the message `kinerr run` prints.");
  m.def("paper_run_config", &paper_run_config, py::arg("sigma2"),
        "The paper's section-4 example as a configuration: three unit links, theta0 = 30 deg, "
        "eq. 9 joints with parameter sigma2, M = 10, p_k = 0.2 k (k = 1..300), brute force with "
        "60 samples per joint, Monte Carlo 1e7, Cartesian, polar and orientation grids.");
  m.def("make_grids", &make_grids, py::arg("config"),
        "The grids a configuration asks for, as {name: GridDensity} with zero values.");
  m.def(
      "execute_run",
      [](const RunConfig& config) {
        const RunConfig copy = config;
        py::gil_scoped_release release;
        return execute_run(copy);
      },
      py::arg("config"),
      "Runs every enabled method on every grid, exactly as `kinerr run` does. Raises "
      "InvalidInput, ResourceLimit.");
  m.def(
      "compare_methods", [](const RunResult& r) { return to_python(compare_methods(r)); },
      py::arg("result"),
      "Per grid: total mass and most negative value of each method, L1 and L-infinity distances "
      "between each pair, as a dict (the report's 'comparison').");
  m.def("format_summary", &format_summary, py::arg("result"),
        "The short table `kinerr run` prints.");
  m.def("write_run_outputs", &write_run_outputs, py::arg("result"), py::arg("directory"),
        py::call_guard<py::gil_scoped_release>(),
        "Writes what the configuration's outputs enable into `directory`, as `kinerr run` does: "
        "NAME-METHOD-GRID.npy/.json, NAME-position.png, NAME-orientation.png, NAME-report.json, "
        "then NAME-manifest.json, last, which marks the set whole. Returns the file names, the "
        "manifest last. Raises OutputError.");
  m.def(
      "check_output_set",
      [](const std::filesystem::path& directory, const std::string& name) {
        const OutputSetCheck check = kinerr::check_output_set(directory, name);
        py::list files;
        for (const OutputFile& f : check.files)
          files.append(py::dict(py::arg("name") = f.name, py::arg("size") = f.size,
                                py::arg("sha256") = f.sha256));
        return py::dict(py::arg("complete") = check.complete, py::arg("problem") = check.problem,
                        py::arg("files") = files);
      },
      py::arg("directory"), py::arg("name"),
      "Whether output set NAME in `directory` is whole: its NAME-manifest.json is valid and every "
      "file it lists has the listed size and SHA-256. A dict with 'complete', 'problem' (empty "
      "when complete) and 'files'; a directory without the manifest is an unfinished set.");
  m.def("find_output_sets", &find_output_sets, py::arg("directory"),
        "Names of the output sets whose manifests lie in `directory`, sorted.");
}

}  // namespace kinerr::python
