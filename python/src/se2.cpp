// SE(2) elements, joint error models, links, chains and their factors.
#include <sstream>

#include "common.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/group.hpp"

namespace kinerr::python {

namespace {

std::string repr_double(double value) { return py::repr(py::float_(value)); }

std::string repr_se2(const SE2& g) {
  return "SE2(x=" + repr_double(g.x()) + ", y=" + repr_double(g.y()) +
         ", theta=" + repr_double(g.theta()) + ")";
}

}  // namespace

void bind_se2(py::module_& m) {
  m.def("wrap_angle", py::vectorize(&wrap_angle), py::arg("angle"),
        "Wraps angles (radians, scalar or array) to the half-open interval [-pi, pi).");

  py::class_<SE2>(
      m, "SE2",
      "An element g = (x, y, theta) of SE(2): rotation by theta, then translation (x, y) "
      "(paper eq. 1).\n\nHomogeneous matrix [[cos t, -sin t, x], [sin t, cos t, y], "
      "[0, 0, 1]]; group law (a, A)(b, B) = (a + A b, A B) via `*`. theta is kept in "
      "[-pi, pi).")
      .def(py::init<>(), "The identity.")
      .def(py::init<double, double, double>(), py::arg("x"), py::arg("y"), py::arg("theta"),
           "Translation (x, y) and rotation angle theta (radians, wrapped to [-pi, pi)).")
      .def_static("identity", &SE2::identity, "The identity element.")
      .def_static("from_polar", &SE2::from_polar, py::arg("r"), py::arg("phi"), py::arg("theta"),
                  "Translation (r cos phi, r sin phi) with orientation theta (eq. 1's polar "
                  "parameters).")
      .def_static("rotation", &SE2::rotation, py::arg("theta"), "Pure rotation by theta.")
      .def_static("translation", static_cast<SE2 (*)(double, double)>(&SE2::translation),
                  py::arg("x"), py::arg("y"), "Pure translation by (x, y).")
      .def_static("from_matrix", &SE2::from_matrix, py::arg("matrix"),
                  "Element of a 3x3 homogeneous matrix (the bottom row is ignored).")
      .def_property_readonly("x", &SE2::x, "Translation, x component.")
      .def_property_readonly("y", &SE2::y, "Translation, y component.")
      .def_property_readonly("theta", &SE2::theta, "Rotation angle in [-pi, pi).")
      .def_property_readonly("r", &SE2::r, "Polar radius |(x, y)| of eq. 1.")
      .def_property_readonly("phi", &SE2::phi,
                             "Polar angle atan2(y, x) of the translation; 0 at the origin.")
      .def("translation_vector", static_cast<Eigen::Vector2d (SE2::*)() const>(&SE2::translation),
           "The translation (x, y) as an array of shape (2,).")
      .def("inverse", &SE2::inverse, "g^-1 = (-A^T a, A^T).")
      .def("act", &SE2::act, py::arg("point"), "Action on a point q (shape (2,)): A q + a.")
      .def("matrix", &SE2::matrix, "The homogeneous 3x3 matrix of eq. 1.")
      .def("__mul__", &SE2::operator*, py::arg("other"), "Group product self * other.")
      .def("__repr__", &repr_se2, "SE2(x=..., y=..., theta=...).")
      .def(py::pickle([](const SE2& g) { return py::make_tuple(g.x(), g.y(), g.theta()); },
                      [](const py::tuple& t) {
                        return SE2(t[0].cast<double>(), t[1].cast<double>(), t[2].cast<double>());
                      }),
           "Pickling support: (x, y, theta).");
}

void bind_models(py::module_& m) {
  py::class_<AngleErrorModel, ModelHolder>(
      m, "AngleErrorModel",
      "A joint error model: the density f(e) of a joint's angle error e = theta - theta0 on the "
      "circle, w.r.t. de, integrating to 1 over one period. Concrete families (WrappedNormal, "
      "...) derive from it.")
      .def("pdf", py::vectorize([](AngleErrorModel& self, double e) { return self.pdf(e); }),
           py::arg("e"), "Density f(e) w.r.t. de (scalar or array; periodic in 2 pi).")
      .def("cdf", py::vectorize([](AngleErrorModel& self, double e) { return self.cdf(e); }),
           py::arg("e"), "Probability of [-pi, e) for e in [-pi, pi) (scalar or array).")
      .def("quantile",
           py::vectorize([](AngleErrorModel& self, double u) { return self.quantile(u); }),
           py::arg("u"), "Inverse of cdf(): the e in [-pi, pi) with cdf(e) = u, u in (0, 1).")
      .def("fourier_coefficient", &AngleErrorModel::fourier_coefficient, py::arg("n"),
           "c_n = int f(e) exp(i n e) de over one period (the integral in paper eq. 9); c_0 = 1.")
      .def(
          "fourier_coefficients",
          [](const AngleErrorModel& self, int band_limit) {
            if (band_limit < 0) throw InvalidInput("band_limit", "must be >= 0");
            std::vector<std::complex<double>> c;
            for (int n = -band_limit; n <= band_limit; ++n)
              c.push_back(self.fourier_coefficient(n));
            return complex_array(c);
          },
          py::arg("band_limit"), "c_n for n = -N..N as a complex array, index n + N.")
      .def(
          "sample",
          [](const AngleErrorModel& self, std::size_t count, std::uint64_t seed) {
            Rng rng(seed);
            py::array_t<double> out(static_cast<py::ssize_t>(count));
            double* data = out.mutable_data();
            for (std::size_t i = 0; i < count; ++i) data[i] = self.sample(rng);
            return out;
          },
          py::arg("count"), py::arg("seed") = 1,
          "`count` draws of e in [-pi, pi), from kinerr's generator Rng(seed) (the same numbers "
          "as the C++ library with that seed).")
      .def(
          "describe", [](const AngleErrorModel& self) { return to_python(self.describe()); },
          "Family name and parameters as a dict (as in reports and sidecars).")
      .def(
          "__repr__",
          [](const AngleErrorModel& self) {
            return "<kinerr joint error " + provenance_to_json(self.describe()).dump() + ">";
          },
          "Family and parameters.");

  auto wrapped = py::class_<WrappedNormal, AngleErrorModel, std::shared_ptr<WrappedNormal>>(
      m, "WrappedNormal",
      "Wrapped normal joint error: e = z mod 2 pi with z ~ N(0, s^2); c_n = exp(-n^2 s^2 / 2).\n\n"
      "Two constructors for the paper's two conventions (docs/conventions.md, section 5): "
      "standard(s) takes the standard deviation s of the joint error; paper_eq9(sigma2) "
      "reproduces the paper's eq. 9, c_n = exp(-n^2 sigma2), a wrapped normal of variance "
      "2 sigma2.");
  py::enum_<WrappedNormal::Convention>(wrapped, "Convention", "Which parameter the user gave.")
      .value("standard", WrappedNormal::Convention::standard, "stddev s of the joint error")
      .value("paper_eq9", WrappedNormal::Convention::paper_eq9, "sigma2 of the paper's eq. 9");
  wrapped
      .def_static(
          "standard",
          [](double stddev) {
            return std::make_shared<WrappedNormal>(WrappedNormal::standard(stddev));
          },
          py::arg("stddev"),
          "Wrapped normal whose underlying normal has standard deviation `stddev` (radians).\n"
          "Raises InvalidInput unless stddev is finite and > 0.")
      .def_static(
          "paper_eq9",
          [](double sigma2) {
            return std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(sigma2));
          },
          py::arg("sigma2"),
          "The paper's eq. 9 convention: c_n = exp(-n^2 sigma2) (rad^2), i.e. stddev "
          "sqrt(2 sigma2).\nRaises InvalidInput unless sigma2 is finite and > 0.")
      .def_property_readonly("stddev", &WrappedNormal::stddev,
                             "Standard deviation s of the underlying (unwrapped) normal.")
      .def_property_readonly("convention", &WrappedNormal::convention,
                             "The convention the model was built with.");
}

void bind_chain(py::module_& m) {
  py::class_<SE2Link>(m, "SE2Link",
                      "One link of a planar serial arm: a revolute joint at nominal angle theta0 "
                      "(relative to the previous link) with an error model, then a rigid "
                      "translation by `length` along the rotated x axis (paper eq. 7).")
      .def(py::init([](double length, double nominal_angle, ModelHolder joint_error,
                       LengthHolder length_error, FrameHolder end_frame_error) {
             SE2Link link;
             link.length = length;
             link.nominal_angle = nominal_angle;
             link.joint_error = std::move(joint_error);
             link.length_error = std::move(length_error);
             link.end_frame_error = std::move(end_frame_error);
             return link;
           }),
           py::arg("length") = 1.0, py::arg("nominal_angle") = 0.0,
           py::arg("joint_error") = py::none(), py::arg("length_error") = py::none(),
           py::arg("end_frame_error") = py::none(),
           "Link of `length` (>= 0, chain's length unit), joint at `nominal_angle` (radians) with "
           "error model `joint_error` (None: an exact joint), optional length error (a "
           "LengthErrorModel: the link is T(L + delta)) and measured end-frame errors "
           "(FrameErrorSamples, applied after T(L + delta)).")
      .def_readwrite("length", &SE2Link::length, "L >= 0, in the chain's length unit.")
      .def_readwrite("nominal_angle", &SE2Link::nominal_angle,
                     "theta0 in radians, relative to the previous link.")
      .def_property(
          "joint_error", [](const SE2Link& self) { return to_holder(self.joint_error); },
          [](SE2Link& self, ModelHolder model) { self.joint_error = std::move(model); },
          "Density of e = theta - theta0 (an AngleErrorModel), or None for an exact joint.")
      .def_property(
          "length_error", [](const SE2Link& self) { return to_holder(self.length_error); },
          [](SE2Link& self, LengthHolder model) { self.length_error = std::move(model); },
          "Density of delta = L_actual - L (a LengthErrorModel), or None for an exact length.")
      .def_property(
          "end_frame_error", [](const SE2Link& self) { return to_holder(self.end_frame_error); },
          [](SE2Link& self, FrameHolder samples) { self.end_frame_error = std::move(samples); },
          "Measured end-frame errors (FrameErrorSamples) applied after T(L + delta), or None.")
      .def(
          "__repr__",
          [](const SE2Link& self) {
            return "SE2Link(length=" + repr_double(self.length) +
                   ", nominal_angle=" + repr_double(self.nominal_angle) + ", joint_error=" +
                   (self.joint_error ? provenance_to_json(self.joint_error->describe()).dump()
                                     : std::string("None")) +
                   (self.length_error ? ", length_error=" +
                                            provenance_to_json(self.length_error->describe()).dump()
                                      : std::string()) +
                   (self.end_frame_error
                        ? ", end_frame_error=" +
                              provenance_to_json(self.end_frame_error->describe()).dump()
                        : std::string()) +
                   ")";
          },
          "SE2Link(length=..., nominal_angle=..., joint_error=...).");

  py::class_<SE2Chain>(m, "SE2Chain",
                       "A planar serial chain of revolute joints and rigid links, base first, with "
                       "fixed base and tool poses. Its end pose is base R(theta0_1 + e_1) T(L_1) "
                       "... R(theta0_n + e_n) T(L_n) tool.")
      .def(py::init([](std::vector<SE2Link> links, const SE2& base, const SE2& tool,
                       std::string length_unit) {
             SE2Chain chain;
             chain.links = std::move(links);
             chain.base = base;
             chain.tool = tool;
             chain.length_unit = std::move(length_unit);
             return chain;
           }),
           py::arg("links") = std::vector<SE2Link>{}, py::arg("base") = SE2(),
           py::arg("tool") = SE2(), py::arg("length_unit") = "m",
           "Chain of `links` (base first) between the fixed poses `base` and `tool`.")
      .def_readwrite("links", &SE2Chain::links,
                     "The links, base first. Reading gives a copy: assign a whole list to change "
                     "them (chain.links = [...]).")
      .def_readwrite("base", &SE2Chain::base, "Pose of the first joint in the world frame.")
      .def_readwrite("tool", &SE2Chain::tool, "Fixed offset of the tool frame after the last link.")
      .def_readwrite("length_unit", &SE2Chain::length_unit, "Unit of the lengths, e.g. 'm'.")
      .def("validate", &SE2Chain::validate,
           "Raises InvalidInput (naming links[i].length etc.) for negative or non-finite values.")
      .def("nominal_end_pose", &SE2Chain::nominal_end_pose,
           "End pose with every joint at its nominal angle.")
      .def(
          "end_pose",
          [](const SE2Chain& self, const std::vector<double>& errors) {
            return self.end_pose(errors);
          },
          py::arg("joint_errors"),
          "End pose for given joint errors e_i (one per link; exact joints ignore theirs).")
      .def("reach", &SE2Chain::reach, "Sum of the link lengths.")
      .def(
          "describe", [](const SE2Chain& self) { return to_python(self.describe()); },
          "The chain as a dict (as written to reports and sidecars).")
      .def(
          "__len__", [](const SE2Chain& self) { return self.links.size(); }, "Number of links.")
      .def(
          "__repr__",
          [](const SE2Chain& self) {
            return "<kinerr SE2Chain " + provenance_to_json(self.describe()).dump() + ">";
          },
          "The chain's description.");

  m.def("paper_chain", &paper_chain, py::arg("sigma2"), py::arg("link_count") = 3,
        "The paper's example arm (section 4): `link_count` links of length 1, theta0 = 30 deg, "
        "wrapped-normal joints in the eq. 9 convention with parameter sigma2.");

  py::class_<SE2Factor, FactorHolder>(
      m, "SE2Factor",
      "One independent random SE(2) element of a chain (a joint rotation or a fixed transform), "
      "as factorize() produces them. Immutable.")
      .def("nominal", &SE2Factor::nominal, "The element when there is no error.")
      .def("deterministic", &SE2Factor::deterministic, "True if the factor has no randomness.")
      .def(
          "enumerate",
          [](const SE2Factor& self, int count) {
            std::vector<std::pair<SE2, double>> result;
            for (const auto& [pose, weight] : self.enumerate(count))
              result.emplace_back(pose, weight);
            return result;
          },
          py::arg("count"),
          "`count` representative (pose, weight) pairs with weights summing to 1, as brute force "
          "uses them (one pair if deterministic).")
      .def("orientation_coefficient", &SE2Factor::orientation_coefficient, py::arg("n"),
           "E[exp(i n theta)] of the factor's orientation (the diagonal of its transform at p = "
           "0).");

  m.def(
      "make_joint_rotation",
      [](double nominal_angle, ModelHolder model) {
        return to_holder(make_joint_rotation(nominal_angle, std::move(model)));
      },
      py::arg("nominal_angle"), py::arg("model") = py::none(),
      "Joint rotation R(theta0 + e), e ~ model (None: exact); transform diag(exp(i n theta0) "
      "c_n).");
  m.def(
      "make_fixed_transform", [](const SE2& h) { return to_holder(make_fixed_transform(h)); },
      py::arg("h"), "Fixed element h; transform U(h^-1, p).");
  m.def(
      "factorize", [](const SE2Chain& chain) { return to_holders(factorize(chain)); },
      py::arg("chain"),
      "The chain as independent factors, base first: [base] R_1 T(L_1) ... R_n T(L_n) [tool], "
      "identities dropped. Raises InvalidInput for an invalid chain.");
}

}  // namespace kinerr::python
