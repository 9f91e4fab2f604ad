// Grids and densities on them, as numpy arrays with their axes; masses, distances and files.
#include <numeric>

#include "common.hpp"
#include "kinerr/app/io.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr::python {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::size_t product(const std::vector<py::ssize_t>& shape) {
  return std::accumulate(
      shape.begin(), shape.end(), std::size_t{1},
      [](std::size_t a, py::ssize_t b) { return a * static_cast<std::size_t>(b); });
}

std::string shape_text(const std::vector<py::ssize_t>& shape) {
  std::string text = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) text += (i ? ", " : "") + std::to_string(shape[i]);
  return text + (shape.size() == 1 ? ",)" : ")");
}

/// A numpy view of the values, shaped like the axes; it keeps `self` alive. The values are never
/// reallocated while the density exists (axes are read-only from Python), so the view stays valid.
py::array_t<double> values_view(py::object self) {
  GridDensity& d = self.cast<GridDensity&>();
  const auto shape = grid_shape(d);
  if (shape.empty() || product(shape) != d.values.size())
    throw InvalidInput("values", "the density holds " + std::to_string(d.values.size()) +
                                     " values, its axes need " + shape_text(shape));
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(double);
  for (std::size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  return py::array_t<double>(shape, strides, d.values.data(), self);
}

void set_values(GridDensity& d, const DoubleArray& values) {
  const auto shape = grid_shape(d);
  const std::vector<py::ssize_t> given(values.shape(), values.shape() + values.ndim());
  if (given != shape)
    throw InvalidInput("values",
                       "has shape " + shape_text(given) + ", the axes need " + shape_text(shape));
  d.values.assign(values.data(), values.data() + values.size());
}

py::array_t<double> axis_values(const Axis& axis) {
  py::array_t<double> out(static_cast<py::ssize_t>(axis.count));
  double* data = out.mutable_data();
  for (std::size_t i = 0; i < axis.count; ++i) data[i] = axis.value(i);
  return out;
}

std::string repr_axis(const Axis& a) {
  return "Axis(name=" + std::string(py::repr(py::str(a.name))) +
         ", unit=" + std::string(py::repr(py::str(a.unit))) +
         ", start=" + std::string(py::repr(py::float_(a.start))) +
         ", step=" + std::string(py::repr(py::float_(a.step))) +
         ", count=" + std::to_string(a.count) + ")";
}

}  // namespace

void bind_grid(py::module_& m) {
  py::class_<Axis>(m, "Axis",
                   "Uniformly spaced axis: value(i) = start + i * step, i = 0..count-1. For "
                   "histograms the points are cell centres, cell i being "
                   "[value(i) - step/2, value(i) + step/2).")
      .def(py::init([](std::string name, std::string unit, double start, double step,
                       std::size_t count) {
             Axis a{std::move(name), std::move(unit), start, step, count};
             a.validate();
             return a;
           }),
           py::arg("name"), py::arg("unit"), py::arg("start"), py::arg("step"), py::arg("count"),
           "Axis `name` ('x', 'y', 'r', 'phi', 'theta') in `unit`. Raises InvalidInput if "
           "count == 0, step <= 0 or a value is not finite.")
      .def_readonly("name", &Axis::name, "'x', 'y', 'r', 'phi' or 'theta'.")
      .def_readonly("unit", &Axis::unit, "Unit of the values ('m', 'rad', ...).")
      .def_readonly("start", &Axis::start, "value(0).")
      .def_readonly("step", &Axis::step, "Spacing of the values (> 0).")
      .def_readonly("count", &Axis::count, "Number of values.")
      .def_property_readonly("values", &axis_values, "The axis values as a numpy array (count,).")
      .def("value", &Axis::value, py::arg("i"), "start + i * step.")
      .def(
          "to_json", [](const Axis& a) { return to_python(a.describe()); },
          "The axis as a dict (name, unit, start, step, count), as in sidecars.")
      .def(
          "__len__", [](const Axis& a) { return a.count; }, "count.")
      .def("__repr__", &repr_axis, "Axis(name=..., unit=..., start=..., step=..., count=...).");

  py::enum_<GridKind>(m, "GridKind",
                      "What a grid's values are densities with respect to (fixes the cell measure "
                      "of total_mass() and l1_distance()).")
      .value("cartesian_xy", GridKind::cartesian_xy, "axes (x, y); density w.r.t. dx dy")
      .value("polar_rphi", GridKind::polar_rphi, "axes (r, phi); density w.r.t. dx dy = r dr dphi")
      .value("orientation", GridKind::orientation, "axis (theta); density w.r.t. dtheta")
      .value("cartesian_xytheta", GridKind::cartesian_xytheta,
             "axes (x, y, theta); density w.r.t. dx dy dtheta");

  py::class_<GridDensity>(
      m, "GridDensity",
      "A density sampled on a tensor grid: `values` is a numpy array shaped like the axes "
      "(values[i_x, i_y] = p(x_i, y_j) for cartesian_xy), `axes` and `axis_values` describe the "
      "grid, `kind` the measure, `method`, `sampling` and `parameters` how the values were made.")
      .def(py::init([](GridKind kind, std::vector<Axis> axes, std::optional<DoubleArray> values,
                       std::string method, std::string sampling, py::object parameters) {
             GridDensity d;
             d.kind = kind;
             d.axes = std::move(axes);
             for (const Axis& a : d.axes) a.validate();
             d.allocate();
             if (values) set_values(d, *values);
             d.method = std::move(method);
             d.sampling = std::move(sampling);
             d.parameters =
                 parameters.is_none() ? Provenance::object() : provenance_from_python(parameters);
             return d;
           }),
           py::arg("kind"), py::arg("axes"), py::arg("values") = py::none(), py::arg("method") = "",
           py::arg("sampling") = "", py::arg("parameters") = py::none(),
           "A density of `kind` on `axes`, values zero or copied from `values` (shape: the axes' "
           "counts). Raises InvalidInput for invalid axes or a shape mismatch, ResourceLimit past "
           "MAX_GRID_VALUES.")
      .def_property_readonly(
          "kind", [](const GridDensity& d) { return d.kind; },
          "The GridKind (measure of the values).")
      .def_property_readonly(
          "axes", [](const GridDensity& d) { return d.axes; },
          "The axes (a list of Axis, first axis slowest in `values`).")
      .def_property_readonly(
          "axis_values",
          [](const GridDensity& d) {
            py::tuple t(d.axes.size());
            for (std::size_t i = 0; i < d.axes.size(); ++i) t[i] = axis_values(d.axes[i]);
            return t;
          },
          "The axes' values as a tuple of numpy arrays, one per axis.")
      .def_property_readonly(
          "shape", [](const GridDensity& d) { return py::tuple(py::cast(grid_shape(d))); },
          "The axes' counts, the shape of `values`.")
      .def_property("values", &values_view, &set_values,
                    "The values as a writable numpy view (no copy), shaped like the axes, C order. "
                    "Assigning copies an array of the same shape in.")
      .def_readwrite("method", &GridDensity::method,
                     "'fourier', 'brute_force', 'monte_carlo', 'exact' or ''.")
      .def_readwrite("sampling", &GridDensity::sampling,
                     "'point values' or 'cell averages (histogram)'.")
      .def_property(
          "parameters",
          [](const GridDensity& d) {
            return d.parameters.is_null() ? py::object(py::dict()) : to_python(d.parameters);
          },
          [](GridDensity& d, py::object p) { d.parameters = provenance_from_python(p); },
          "Every parameter the method used, as a dict (a copy; assign a dict to change it).")
      .def("size", &GridDensity::size, "Number of values (the product of the axes' counts).")
      .def(
          "cell_measures",
          [](const GridDensity& d) {
            py::array_t<double> out(grid_shape(d));
            double* data = out.mutable_data();
            for (std::size_t i = 0; i < d.size(); ++i) data[i] = d.cell_measure(i);
            return out;
          },
          "Cell measure of every grid point (dx dy, r dr dphi, dtheta or dx dy dtheta), shaped "
          "like `values`: total_mass = (values * cell_measures).sum().")
      .def("normalisation", &GridDensity::normalisation,
           "Human-readable normalisation statement (as written to sidecars).")
      .def(
          "copy", [](const GridDensity& d) { return d; }, "A deep copy.")
      .def(
          "__copy__", [](const GridDensity& d) { return d; }, "A deep copy.")
      .def(
          "__deepcopy__", [](const GridDensity& d, py::dict) { return d; }, py::arg("memo"),
          "A deep copy.")
      .def(
          "__repr__",
          [](const GridDensity& d) {
            std::string text = "<kinerr GridDensity " + std::string(to_string(d.kind));
            for (const Axis& a : d.axes) text += " " + a.name + "[" + std::to_string(a.count) + "]";
            if (!d.method.empty()) text += " method=" + d.method;
            return text + ">";
          },
          "Kind, axes and method.");

  m.attr("MAX_GRID_VALUES") = kMaxGridValues;
  m.def("make_cartesian_grid", &make_cartesian_grid, py::arg("lo"), py::arg("hi"), py::arg("count"),
        py::arg("unit") = "m",
        "Cartesian grid of cell centres covering [lo, hi]^2 with `count` points per axis (zeros).");
  m.def("make_polar_grid", &make_polar_grid, py::arg("r_start"), py::arg("r_step"),
        py::arg("r_count"), py::arg("phi_count"), py::arg("unit") = "m",
        "Polar grid r_j = r_start + j r_step (j < r_count), phi_l = 2 pi l / phi_count (zeros). "
        "With r_start = r_step / 2 the cell measure r_j dr dphi is the exact sector area.");
  m.def("make_orientation_grid", &make_orientation_grid, py::arg("count"),
        "Orientation grid theta_l = -pi + (l + 1/2) 2 pi / count (cell centres of [-pi, pi)).");
  m.def("total_mass", &total_mass, py::arg("density"),
        "Sum of value * cell measure: the integral by the midpoint rule.");
  m.def("most_negative", &most_negative, py::arg("density"),
        "Most negative value (0 if none is negative).");
  m.def("l1_distance", &l1_distance, py::arg("a"), py::arg("b"),
        "int |a - b| by the midpoint rule. Raises InvalidInput unless both are on the same grid.");
  m.def("linf_distance", &linf_distance, py::arg("a"), py::arg("b"),
        "max |a - b| over the grid points. Raises InvalidInput unless both are on the same grid.");

  m.def(
      "density_sidecar",
      [](const GridDensity& d, py::object extra) {
        return to_python(
            density_sidecar(d, extra.is_none() ? nlohmann::json() : from_python(extra)));
      },
      py::arg("density"), py::arg("extra") = py::none(),
      "The JSON sidecar kinerr writes next to a density's .npy (kind, axes, normalisation, "
      "sampling, method, parameters, shape, dtype, order, index), `extra` merged in, as a dict.");
  m.def(
      "write_density",
      [](const std::filesystem::path& stem, const GridDensity& d, py::object extra) {
        write_density(stem, d, extra.is_none() ? nlohmann::json() : from_python(extra));
      },
      py::arg("stem"), py::arg("density"), py::arg("extra") = py::none(),
      "Writes STEM.npy (float64, C order) and STEM.json (density_sidecar), each atomically. "
      "Raises OutputError if a file cannot be written.");
}

}  // namespace kinerr::python
