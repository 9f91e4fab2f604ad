// Joint error families beyond the wrapped normal, link errors (random lengths, measured end
// frames) and the factors they become. Each model class is one bind_*_model() call plus its
// constructor and accessors, so that a new family is a few lines here and in _core.pyi.
#include "common.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/link_error.hpp"
#include "kinerr/se2/tool_frame.hpp"

namespace kinerr::python {

namespace {

template <class Model>
using ModelClass = py::class_<Model, AngleErrorModel, std::shared_ptr<Model>>;

/// Registers a concrete AngleErrorModel; the base class supplies pdf, cdf, quantile, c_n,
/// sample and describe.
template <class Model>
ModelClass<Model> bind_angle_model(py::module_& m, const char* name, const char* doc) {
  return ModelClass<Model>(m, name, doc);
}

template <class Model>
using LengthClass = py::class_<Model, LengthErrorModel, std::shared_ptr<Model>>;

py::array_t<double> array_of(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

}  // namespace

void bind_families(py::module_& m) {
  bind_angle_model<VonMises>(m, "VonMises",
                             "von Mises joint error: f(e) = exp(kappa cos e) / (2 pi I_0(kappa)), "
                             "c_n = I_n(kappa) / I_0(kappa); close to a normal of variance "
                             "1/kappa for large kappa.")
      .def(py::init([](double kappa) { return std::make_shared<VonMises>(kappa); }),
           py::arg("kappa"),
           "Concentration kappa. Raises InvalidInput unless 0 < kappa <= MAX_KAPPA.")
      .def_property_readonly("kappa", &VonMises::kappa, "The concentration.")
      .attr("MAX_KAPPA") = VonMises::kMaxKappa;  // a standard deviation of 1e-5 rad

  bind_angle_model<UniformBacklash>(m, "UniformBacklash",
                                    "Uniform backlash (play) of total width w, centred: f = 1/w on "
                                    "[-w/2, w/2); c_n = sin(n w/2) / (n w/2).")
      .def(py::init([](double width) { return std::make_shared<UniformBacklash>(width); }),
           py::arg("width"),
           "Total width w in radians, 0 < w <= 2 pi. Raises InvalidInput otherwise.")
      .def_property_readonly("width", &UniformBacklash::width, "The total width w (radians).");

  bind_angle_model<WrappedCauchy>(m, "WrappedCauchy",
                                  "Wrapped Cauchy joint error: f(e) = (1 - rho^2) / (2 pi (1 + "
                                  "rho^2 - 2 rho cos e)), c_n = rho^|n|, rho = exp(-gamma).")
      .def_static(
          "from_rho",
          [](double rho) { return std::make_shared<WrappedCauchy>(WrappedCauchy::from_rho(rho)); },
          py::arg("rho"), "From rho in (0, 1). Raises InvalidInput otherwise.")
      .def_static(
          "from_scale",
          [](double gamma) {
            return std::make_shared<WrappedCauchy>(WrappedCauchy::from_scale(gamma));
          },
          py::arg("gamma"),
          "From the Cauchy scale gamma > 0 (half width at half maximum of the unwrapped density).")
      .def_property_readonly("rho", &WrappedCauchy::rho, "rho = exp(-gamma).")
      .def_property_readonly("scale", &WrappedCauchy::scale, "The Cauchy scale gamma.");

  bind_angle_model<ShiftedAngleError>(m, "ShiftedAngleError",
                                      "A model shifted by a fixed offset mu: e = wrap(e0 + mu), "
                                      "e0 ~ base; c_n = e^{i n mu} c_n(base).")
      .def(py::init([](ModelHolder base, double offset) {
             return std::make_shared<ShiftedAngleError>(std::move(base), offset);
           }),
           py::arg("base"), py::arg("offset"),
           "`base` shifted by `offset` (radians). Raises InvalidInput for a missing base or a "
           "non-finite offset.")
      .def_property_readonly(
          "base", [](const ShiftedAngleError& s) { return to_holder(s.base()); }, "The base model.")
      .def_property_readonly("offset", &ShiftedAngleError::offset, "The offset mu (radians).");

  bind_angle_model<MixtureAngleError>(m, "MixtureAngleError",
                                      "Finite mixture sum_k w_k f_k of joint error models.")
      .def(py::init([](const std::vector<std::pair<double, ModelHolder>>& components) {
             std::vector<MixtureAngleError::Component> parts;
             for (const auto& [weight, model] : components) parts.push_back({weight, model});
             return std::make_shared<MixtureAngleError>(std::move(parts));
           }),
           py::arg("components"),
           "Components as (weight, model) pairs; weights > 0 summing to 1 (within 1e-9). Raises "
           "InvalidInput otherwise.")
      .def_property_readonly(
          "components",
          [](const MixtureAngleError& mixture) {
            std::vector<std::pair<double, ModelHolder>> out;
            for (const auto& c : mixture.components())
              out.emplace_back(c.weight, to_holder(c.model));
            return out;
          },
          "The (weight, model) pairs.");

  bind_angle_model<EmpiricalAngleError>(
      m, "EmpiricalAngleError",
      "Empirical joint error from measured angle errors: a kernel density estimate with a "
      "wrapped-normal kernel of bandwidth h, c_n = [(1/N) sum_j e^{i n e_j}] e^{-n^2 h^2 / 2}.")
      .def(py::init([](std::vector<double> samples, double bandwidth) {
             return std::make_shared<EmpiricalAngleError>(std::move(samples), bandwidth);
           }),
           py::arg("samples"), py::arg("bandwidth") = 0.0,
           "Measured errors (radians); bandwidth <= 0: Silverman's rule on the circle. Raises "
           "InvalidInput for no or non-finite samples, or no spread to set a bandwidth from.")
      .def_static("silverman_bandwidth", &EmpiricalAngleError::silverman_bandwidth,
                  py::arg("samples"),
                  "h = 1.06 sigma_c N^(-1/5) with the circular standard deviation sigma_c; 0 if "
                  "the samples determine no spread.")
      .def_property_readonly(
          "samples", [](const EmpiricalAngleError& e) { return array_of(e.samples()); },
          "The samples, wrapped to [-pi, pi).")
      .def_property_readonly("bandwidth", &EmpiricalAngleError::bandwidth,
                             "The kernel bandwidth h.")
      .def_property_readonly("bandwidth_from_rule", &EmpiricalAngleError::bandwidth_from_rule,
                             "True if h came from Silverman's rule.")
      .def_property_readonly("circular_mean", &EmpiricalAngleError::circular_mean,
                             "Circular mean direction of the samples (radians).")
      .def_property_readonly("circular_stddev", &EmpiricalAngleError::circular_stddev,
                             "Circular standard deviation sqrt(-2 ln R) (radians).");

  py::class_<AngleQuadrature>(m, "AngleQuadrature",
                              "Nodes e_q and weights w_q (sum 1) with sum_q w_q h(e_q) ~ E[h(e)].")
      .def_property_readonly(
          "nodes", [](const AngleQuadrature& q) { return array_of(q.nodes); }, "The nodes e_q.")
      .def_property_readonly(
          "weights", [](const AngleQuadrature& q) { return array_of(q.weights); },
          "The weights w_q.")
      .def_readonly("support_bound", &AngleQuadrature::support_bound,
                    "A bound on |e| over the support the rule covers.")
      .def("max_abs", &AngleQuadrature::max_abs, "max_q |e_q|.");
  m.def(
      "angle_error_quadrature",
      [](const AngleErrorModel& model, double max_panel) {
        return angle_error_quadrature(model, max_panel);
      },
      py::arg("model"), py::arg("max_panel"),
      "Composite Gauss-Legendre rule (32 nodes per panel, panels at most `max_panel` wide) over "
      "the model's effective support. Raises InvalidInput unless max_panel is finite and > 0.");
}

void bind_link_errors(py::module_& m) {
  py::class_<LengthErrorModel, LengthHolder>(
      m, "LengthErrorModel",
      "Distribution of a link's length error delta = L_actual - L (chain's length unit).")
      .def("pdf", py::vectorize([](LengthErrorModel& self, double d) { return self.pdf(d); }),
           py::arg("delta"), "Density of delta (scalar or array).")
      .def("cdf", py::vectorize([](LengthErrorModel& self, double d) { return self.cdf(d); }),
           py::arg("delta"), "Cumulative probability of delta (scalar or array).")
      .def("quantile",
           py::vectorize([](LengthErrorModel& self, double u) { return self.quantile(u); }),
           py::arg("u"), "Inverse of cdf() for u in (0, 1); InvalidInput otherwise.")
      .def(
          "sample",
          [](const LengthErrorModel& self, std::size_t count, std::uint64_t seed) {
            Rng rng(seed);
            py::array_t<double> out(static_cast<py::ssize_t>(count));
            for (std::size_t i = 0; i < count; ++i) out.mutable_data()[i] = self.sample(rng);
            return out;
          },
          py::arg("count"), py::arg("seed") = 1, "`count` draws from kinerr's Rng(seed).")
      .def("support", &LengthErrorModel::support,
           "(lo, hi) holding all but < 1e-18 of the probability.")
      .def(
          "describe", [](const LengthErrorModel& self) { return to_python(self.describe()); },
          "Family and parameters as a dict.");
  LengthClass<NormalLengthError>(m, "NormalLengthError", "delta ~ N(0, s^2).")
      .def(py::init([](double stddev) { return std::make_shared<NormalLengthError>(stddev); }),
           py::arg("stddev"), "Raises InvalidInput unless stddev is finite and > 0.")
      .def_property_readonly("stddev", &NormalLengthError::stddev, "s.");
  LengthClass<UniformLengthError>(m, "UniformLengthError",
                                  "delta uniform on [-w/2, w/2] (a tolerance of +-w/2).")
      .def(py::init([](double width) { return std::make_shared<UniformLengthError>(width); }),
           py::arg("width"), "Raises InvalidInput unless width is finite and > 0.")
      .def_property_readonly("width", &UniformLengthError::width, "w.");

  py::class_<FrameErrorSamples, FrameHolder>(
      m, "FrameErrorSamples",
      "Measured errors of a link's end frame: samples g_s of the actual end frame in the nominal "
      "one, each of weight 1/S, optionally blurred in position and angle.")
      .def(py::init([](std::vector<SE2> samples, double position_smoothing, double angle_smoothing,
                       std::string source) {
             auto frames = std::make_shared<FrameErrorSamples>();
             frames->samples = std::move(samples);
             frames->position_smoothing = position_smoothing;
             frames->angle_smoothing = angle_smoothing;
             frames->source = std::move(source);
             frames->validate();
             return frames;
           }),
           py::arg("samples"), py::arg("position_smoothing") = 0.0,
           py::arg("angle_smoothing") = 0.0, py::arg("source") = "inline",
           "Raises InvalidInput for no samples, non-finite values or negative smoothing.")
      .def_readonly("samples", &FrameErrorSamples::samples, "The measured frames (SE2).")
      .def_readonly("position_smoothing", &FrameErrorSamples::position_smoothing,
                    "Isotropic normal blur of the position (per coordinate).")
      .def_readonly("angle_smoothing", &FrameErrorSamples::angle_smoothing,
                    "Wrapped-normal blur of the angle (radians).")
      .def_readonly("source", &FrameErrorSamples::source, "File name, for reports.")
      .def(
          "describe", [](const FrameErrorSamples& f) { return to_python(f.describe()); },
          "The samples' summary as a dict.");
}

void bind_link_factors(py::module_& m) {
  m.def(
      "make_length_error_factor",
      [](double nominal_length, LengthHolder model, double direction) {
        return to_holder(make_length_error_factor(nominal_length, std::move(model), direction));
      },
      py::arg("nominal_length"), py::arg("model"), py::arg("direction") = 0.0,
      "The random translation (L0 + delta)(cos psi, sin psi), delta ~ model. Raises InvalidInput "
      "for a missing model or non-finite values.");
  m.def(
      "make_frame_error_factors",
      [](const FrameErrorSamples& samples) {
        return to_holders(make_frame_error_factors(samples));
      },
      py::arg("samples"),
      "The measured end-frame error as factors: the sample average (with the position blur), "
      "then a rotation R(eta), eta ~ WN(angle_smoothing), if angle_smoothing > 0.");
  m.def(
      "make_weighted_elements_factor",
      [](std::vector<SE2> elements, std::vector<double> weights, double blur,
         std::string description) {
        return to_holder(make_weighted_elements_factor(std::move(elements), std::move(weights),
                                                       blur, std::move(description)));
      },
      py::arg("elements"), py::arg("weights"), py::arg("blur") = 0.0,
      py::arg("description") = "weighted elements",
      "A discrete distribution over SE2 elements with weights summing to 1, blurred by an "
      "isotropic normal translation of standard deviation `blur` applied after each.");
  m.def(
      "make_conjugated_rotation",
      [](const SE2& h, ModelHolder model) {
        return to_holder(make_conjugated_rotation(h, std::move(model)));
      },
      py::arg("h"), py::arg("model"),
      "c(e) = h^-1 R(e) h, e ~ model: the rotation by e about the point h^-1(0).");
  m.def(
      "factorize_tool_frame",
      [](const SE2Chain& chain) {
        const ToolFrameFactors t = factorize_tool_frame(chain);
        return py::make_tuple(t.nominal, to_holders(t.factors));
      },
      py::arg("chain"),
      "The chain's error in the nominal tool frame: (g_nom, [c_1, ..., c_K]) with "
      "g = g_nom c_1 ... c_K exactly, each c_i close to the identity for small errors.");
}

}  // namespace kinerr::python
