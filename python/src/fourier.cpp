// The Fourier method: p-grid quadratures, the spectrum plan and chain product, and the syntheses
// (polar grid, arbitrary points, orientation, full density); Bessel functions and the IUR.
#include "common.hpp"
#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"

namespace kinerr::python {

namespace {

using ComplexArray = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>;

py::array_t<double> double_array(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

/// Spectra as one (nodes, 2M+1, 2M+1) complex array, [k, m + M, n + M].
py::array_t<std::complex<double>> spectrum_array(const std::vector<Eigen::MatrixXcd>& spectrum) {
  const py::ssize_t nodes = static_cast<py::ssize_t>(spectrum.size());
  const py::ssize_t dim = spectrum.empty() ? 0 : static_cast<py::ssize_t>(spectrum[0].rows());
  py::array_t<std::complex<double>> out({nodes, dim, dim});
  auto view = out.mutable_unchecked<3>();
  for (py::ssize_t k = 0; k < nodes; ++k)
    for (py::ssize_t i = 0; i < dim; ++i)
      for (py::ssize_t j = 0; j < dim; ++j) view(k, i, j) = spectrum[k](i, j);
  return out;
}

std::vector<Eigen::MatrixXcd> spectrum_from_array(const ComplexArray& array) {
  if (array.ndim() != 3 || array.shape(1) != array.shape(2))
    throw InvalidInput("spectrum", "must have shape (nodes, 2M+1, 2M+1)");
  auto view = array.unchecked<3>();
  std::vector<Eigen::MatrixXcd> spectrum(static_cast<std::size_t>(array.shape(0)));
  for (py::ssize_t k = 0; k < array.shape(0); ++k) {
    auto& matrix = spectrum[static_cast<std::size_t>(k)];
    matrix.resize(array.shape(1), array.shape(2));
    for (py::ssize_t i = 0; i < array.shape(1); ++i)
      for (py::ssize_t j = 0; j < array.shape(2); ++j) matrix(i, j) = view(k, i, j);
  }
  return spectrum;
}

}  // namespace

void bind_fourier(py::module_& m) {
  m.attr("MAX_BAND_LIMIT") = kMaxBandLimit;
  m.def("bessel_j", py::vectorize([](int n, double x) { return bessel_j(n, x); }), py::arg("n"),
        py::arg("x"),
        "J_n(x) for integer orders n (any sign) and finite x; scalars or broadcast arrays.");
  m.def(
      "bessel_j_orders",
      [](int max_order, double x) {
        if (max_order < 0) throw InvalidInput("max_order", "must be >= 0");
        std::vector<double> out(static_cast<std::size_t>(max_order) + 1);
        bessel_j_orders(max_order, x, out);
        return double_array(out);
      },
      py::arg("max_order"), py::arg("x"), "J_n(x) for n = 0..max_order as an array.");
  m.def(
      "bessel_j_table",
      [](int max_order, py::array_t<double, py::array::c_style | py::array::forcecast> x) {
        if (max_order < 0) throw InvalidInput("max_order", "must be >= 0");
        const auto count = static_cast<std::size_t>(x.size());
        py::array_t<double> out(
            {static_cast<py::ssize_t>(max_order) + 1, static_cast<py::ssize_t>(count)});
        bessel_j_order_major(
            max_order, std::span<const double>(x.data(), count),
            std::span<double>(out.mutable_data(), static_cast<std::size_t>(out.size())));
        return out;
      },
      py::arg("max_order"), py::arg("x"),
      "J_n(x_i) for n = 0..max_order and every value of x (flattened) at once, as an array of "
      "shape\n"
      "(max_order + 1, x.size): the vectorised table kernels of BesselTable.");
  m.def("se2_iur", &se2_iur, py::arg("g"), py::arg("p"), py::arg("band_limit"),
        "The IUR matrix U(g, p) of eq. 4 truncated to |m|, |n| <= M, indexed [m + M, n + M]:\n"
        "u_mn = i^(n-m) exp(-i [n theta + (m-n) phi]) J_{n-m}(p r).");

  py::class_<RadialQuadrature>(
      m, "RadialQuadrature",
      "A rule sum_k weights[k] h(nodes[k]) for int_0^pmax h(p) p dp: the measure p dp is folded "
      "into the weights (docs/conventions.md, section 6).")
      .def(py::init([](std::vector<double> nodes, std::vector<double> weights, std::string rule,
                       py::object parameters) {
             RadialQuadrature q;
             q.nodes = std::move(nodes);
             q.weights = std::move(weights);
             q.rule = std::move(rule);
             q.parameters =
                 parameters.is_none() ? Provenance::object() : provenance_from_python(parameters);
             q.validate();
             return q;
           }),
           py::arg("nodes"), py::arg("weights"), py::arg("rule") = "custom",
           py::arg("parameters") = py::none(),
           "A custom rule. Raises InvalidInput unless nodes and weights have the same, non-zero "
           "length, nodes are finite and >= 0 and weights finite.")
      .def_static("paper_uniform", &RadialQuadrature::paper_uniform, py::arg("dp"),
                  py::arg("count"),
                  "The paper's rule: p_k = k dp (k = 1..count), weight dp p_k. Misses the p = 0 "
                  "end correction, shifting the position density by about -dp^2 / (24 pi).")
      .def_static("trapezoid", &RadialQuadrature::trapezoid, py::arg("dp"), py::arg("count"),
                  "Trapezoid on p_k = k dp (k = 0..count) with the Euler-Maclaurin end correction "
                  "dp^2/12 at p = 0.")
      .def_static(
          "gauss_legendre", &RadialQuadrature::gauss_legendre, py::arg("pmax"), py::arg("panels"),
          py::arg("order"),
          "Gauss-Legendre with `order` nodes on each of `panels` equal panels of [0, pmax].")
      .def_property_readonly(
          "nodes", [](const RadialQuadrature& q) { return double_array(q.nodes); },
          "The nodes p_k >= 0 (a copy).")
      .def_property_readonly(
          "weights", [](const RadialQuadrature& q) { return double_array(q.weights); },
          "The weights mu_k, the measure p dp included (a copy).")
      .def_readonly("rule", &RadialQuadrature::rule,
                    "'paper_uniform', 'trapezoid', 'gauss_legendre' or 'custom'.")
      .def_property_readonly(
          "parameters", [](const RadialQuadrature& q) { return to_python(q.parameters); },
          "The rule's parameters as a dict.")
      .def("pmax", &RadialQuadrature::pmax, "The largest node.")
      .def("size", &RadialQuadrature::size, "Number of nodes.")
      .def("__len__", &RadialQuadrature::size, "Number of nodes.")
      .def("validate", &RadialQuadrature::validate, "Raises InvalidInput for an invalid rule.")
      .def(
          "__repr__",
          [](const RadialQuadrature& q) {
            return "<kinerr RadialQuadrature " + q.rule + " " +
                   provenance_to_json(q.parameters).dump() + ", " + std::to_string(q.size()) +
                   " nodes>";
          },
          "Rule, parameters and size.");

  py::class_<SE2SpectrumPlan>(
      m, "SE2SpectrumPlan",
      "A band limit M (|m|, |n| <= M) and a p-grid, with cached Bessel values per translation "
      "length: computes chain spectra F_K(p_k) ... F_1(p_k) (base first, reversed product). "
      "Reuse one plan for chains with the same lengths. Not thread-safe.")
      .def(py::init<int, RadialQuadrature>(), py::arg("band_limit"), py::arg("quadrature"),
           "Raises InvalidInput for band_limit outside [0, MAX_BAND_LIMIT] or an invalid "
           "quadrature.")
      .def_property_readonly("band_limit", &SE2SpectrumPlan::band_limit, "M.")
      .def_property_readonly("dimension", &SE2SpectrumPlan::dimension, "2M + 1.")
      .def_property_readonly("quadrature", &SE2SpectrumPlan::quadrature, "The p-grid (a copy).")
      .def_property_readonly("node_count", &SE2SpectrumPlan::node_count, "Number of p nodes.")
      .def_property_readonly(
          "nodes", [](const SE2SpectrumPlan& p) { return double_array(p.quadrature().nodes); },
          "The p nodes as an array.")
      .def(
          "position_row",
          [](const SE2SpectrumPlan& p, const py::object& source) {
            return p.position_row(factors_of(source));
          },
          py::arg("source"),
          "Row m = 0 of the chain's spectrum at every node, a complex array (nodes, 2M+1) whose "
          "row k is e_0^T F_K(p_k) ... F_1(p_k), column n + M: all the position marginal needs. "
          "`source` is an SE2Chain or a sequence of SE2Factor (base first).")
      .def(
          "full_spectrum",
          [](const SE2SpectrumPlan& p, const py::object& source) {
            return spectrum_array(p.full_spectrum(factors_of(source)));
          },
          py::arg("source"),
          "The truncated spectrum F_K ... F_1 at every node, a complex array (nodes, 2M+1, 2M+1) "
          "indexed [k, m + M, n + M]. `source`: an SE2Chain or a sequence of SE2Factor.")
      .def(
          "orientation_coefficients",
          [](const SE2SpectrumPlan& p, const py::object& source, int band_limit) {
            return complex_array(p.orientation_coefficients(factors_of(source), band_limit));
          },
          py::arg("source"), py::arg("band_limit") = -1,
          "E[exp(i n theta_ee)] for n = -N..N (index n + N), exact up to N (default -1: the "
          "plan's M). `source`: an SE2Chain or a sequence of SE2Factor.");

  // Defined here rather than with SE2Factor because its signature names SE2SpectrumPlan.
  py::object factor_class = m.attr("SE2Factor");
  factor_class.attr("fourier_matrix") = py::cpp_function(
      [](const SE2Factor& f, const SE2SpectrumPlan& plan, std::size_t k) {
        if (k >= plan.node_count()) throw InvalidInput("k", "must be below the plan's node count");
        Eigen::MatrixXcd out(plan.dimension(), plan.dimension());
        f.fourier_matrix(plan, k, out);
        return out;
      },
      py::name("fourier_matrix"), py::is_method(factor_class), py::arg("plan"), py::arg("k"),
      "The factor's Fourier matrix F(p_k) = int f(g) U(g^-1, p_k) dg (eq. 2) on |m|, |n| <= M, "
      "indexed [m + M, n + M], at the plan's node k.");

  py::class_<SE2PolarSynthesis>(
      m, "SE2PolarSynthesis",
      "Plan for the position marginal on a polar grid (r_j, phi_l): Bessel table and angular "
      "matrix are built once, execute() is cheap.")
      .def(py::init<const SE2SpectrumPlan&, const GridDensity&>(), py::arg("plan"),
           py::arg("polar_grid"),
           "Raises InvalidInput unless `polar_grid` is a polar_rphi grid with r >= 0.")
      .def("execute",
           static_cast<GridDensity (SE2PolarSynthesis::*)(const Eigen::MatrixXcd&) const>(
               &SE2PolarSynthesis::execute),
           py::arg("position_row"), py::call_guard<py::gil_scoped_release>(),
           "p(r_j, phi_l) (w.r.t. dx dy) from SE2SpectrumPlan.position_row(), as a GridDensity "
           "of point values:\np(r, phi) = (1/2pi) [Re a_0(r) + 2 sum_{n>=1} Re(a_n(r) e^{-i n "
           "phi})].");

  py::class_<SE2RadialTable>(
      m, "SE2RadialTable",
      "Complex radial functions a_c(r) = sum_k mu_k C[k, c] J_{o_c}(p_k r), tabulated on a "
      "uniform r grid of step 0.5 / pmax and interpolated by a local 16-point Lagrange polynomial "
      "(error ~5e-11 relative to sum_k |mu_k C[k, c]|).")
      .def(py::init<const RadialQuadrature&, const Eigen::MatrixXcd&, std::vector<int>, double>(),
           py::arg("quadrature"), py::arg("coefficients"), py::arg("orders"), py::arg("r_max"),
           "Coefficients C (nodes, columns) with Bessel order orders[c] per column, tabulated on "
           "[0, r_max]. Raises InvalidInput for r_max not finite and > 0 or mismatched shapes.")
      .def_property_readonly("columns", &SE2RadialTable::columns, "Number of functions.")
      .def_property_readonly("r_max", &SE2RadialTable::r_max, "End of the table.")
      .def(
          "evaluate",
          [](const SE2RadialTable& t, double r) {
            std::vector<std::complex<double>> out(t.columns());
            t.evaluate(r, out.data());
            return complex_array(out);
          },
          py::arg("r"), "a_c(r) for every column (interpolated for r <= r_max, else direct).")
      .def(
          "direct",
          [](const SE2RadialTable& t, double r) {
            std::vector<std::complex<double>> out(t.columns());
            t.direct(r, out.data());
            return complex_array(out);
          },
          py::arg("r"), "a_c(r) by the p-sum itself (reference path).");

  py::class_<SE2PositionDensity>(
      m, "SE2PositionDensity",
      "The position density p(x, y) (w.r.t. dx dy, in the base frame) as a function, from the "
      "radial coefficient functions a_n(r), n = 0..M, tabulated up to r_max.")
      .def(py::init<const SE2SpectrumPlan&, const Eigen::MatrixXcd&, double>(), py::arg("plan"),
           py::arg("position_row"), py::arg("r_max"),
           "From SE2SpectrumPlan.position_row(). Raises InvalidInput if r_max is not finite and "
           "> 0 or the row does not match the plan.")
      .def("__call__",
           py::vectorize([](SE2PositionDensity& d, double x, double y) { return d(x, y); }),
           py::arg("x"), py::arg("y"),
           "Density at (x, y) (scalars or broadcast arrays), by interpolation of the radial table.")
      .def("direct",
           py::vectorize([](SE2PositionDensity& d, double x, double y) { return d.direct(x, y); }),
           py::arg("x"), py::arg("y"), "The same without interpolation (reference path; slow).")
      .def("on_grid", &SE2PositionDensity::on_grid, py::arg("cartesian_grid"),
           py::call_guard<py::gil_scoped_release>(),
           "Point values on a cartesian_xy grid, as a GridDensity.");

  m.def(
      "orientation_marginal",
      [](const std::vector<std::complex<double>>& coefficients, const GridDensity& grid) {
        return orientation_marginal(coefficients, grid);
      },
      py::arg("coefficients"), py::arg("orientation_grid"),
      "p(theta) = (1/2pi) sum_{|n|<=N} c_n e^{-i n theta} (w.r.t. dtheta) on an orientation "
      "grid, from c_n = E[exp(i n theta)], n = -N..N (SE2SpectrumPlan.orientation_coefficients).");
  m.def(
      "full_density",
      [](const SE2SpectrumPlan& plan, const ComplexArray& spectrum, const GridDensity& grid) {
        const auto matrices = spectrum_from_array(spectrum);
        return full_density(plan, matrices, grid);
      },
      py::arg("plan"), py::arg("spectrum"), py::arg("xytheta_grid"),
      "rho(x, y, theta) (w.r.t. dx dy dtheta) on a cartesian_xytheta grid from the full "
      "spectrum (SE2SpectrumPlan.full_spectrum). Raises InvalidInput if the grid or the spectrum "
      "does not match the plan.");
}

}  // namespace kinerr::python
