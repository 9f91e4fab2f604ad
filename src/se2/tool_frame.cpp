#include "kinerr/se2/tool_frame.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

/// h^{-1} R(e) h for h = (t, alpha): x -> R(e) x + R(-alpha)(R(e) - I) t, written with
/// cos e - 1 = -2 sin^2(e/2) so that small e loses no digits.
SE2 conjugated_rotation(double tx, double ty, double alpha, double e) {
  const double s = std::sin(e), h = std::sin(0.5 * e);
  const double cm1 = -2.0 * h * h;
  const double vx = cm1 * tx - s * ty, vy = s * tx + cm1 * ty;
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  return {ca * vx + sa * vy, -sa * vx + ca * vy, e};
}

class ConjugatedRotation final : public TwistableFactor {
 public:
  ConjugatedRotation(const SE2& h, AngleErrorModelPtr model)
      : tx_(h.x()), ty_(h.y()), alpha_(h.theta()), distance_(h.r()), model_(std::move(model)) {
    // The support bound does not depend on the panel width; the coarse rule serves the
    // orientation's twisted coefficients.
    coarse_ = angle_error_quadrature(*model_, pi / 4.0);
    support_ = coarse_.support_bound;
  }

  SE2 nominal() const override { return SE2::identity(); }
  SE2 sample(Rng& rng) const override { return element(model_->sample(rng)); }
  bool deterministic() const override { return false; }
  std::vector<WeightedPose> enumerate(int count) const override {
    std::vector<WeightedPose> values;
    for (int i = 0; i < count; ++i)
      values.push_back({element(model_->quantile((i + 0.5) / count)), 1.0 / count});
    return values;
  }
  void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t k,
                      Eigen::MatrixXcd& out) const override {
    const auto rule = quadrature(plan);
    out = Eigen::MatrixXcd::Zero(plan.dimension(), plan.dimension());
    for (std::size_t q = 0; q < rule->elements.size(); ++q)
      out += rule->angles.weights[q] *
             se2_iur(rule->elements[q], plan.node(k), plan.band_limit()).adjoint();
  }
  void apply_right_twisted(const SE2SpectrumPlan& plan, std::size_t first_node,
                           Eigen::MatrixXcd& rows, double omega) const override {
    // The panels resolve U(c(e)^{-1}, p) for the plan; the twist e^{i omega e} is integrated
    // exactly against its interpolant (oscillatory_weights), so every omega uses the same nodes.
    const auto rule = quadrature(plan);
    apply_weighted_elements(plan, first_node, rows, rule->elements,
                            oscillatory_weights(rule->angles, omega));
  }
  cd twisted_orientation(double omega) const override {
    // Integer frequencies: the model's own coefficients. Others: the oscillatory rule on panels
    // that resolve the density.
    if (omega == std::round(omega) && std::abs(omega) < 1e9)
      return model_->fourier_coefficient(static_cast<int>(omega));
    cd sum = 0.0;
    for (const cd& w : oscillatory_weights(coarse_, omega)) sum += w;
    return sum;
  }
  double max_abs_angle() const override { return support_; }
  double max_radius() const override {
    return 2.0 * distance_ * std::sin(0.5 * std::min(support_, pi));
  }

 private:
  struct Rule {
    AngleQuadrature angles;
    std::vector<SE2> elements;  // c(e_q)
  };

  SE2 element(double e) const { return conjugated_rotation(tx_, ty_, alpha_, e); }

  /// The quadrature for the plan's resolution, bucketed to powers of 2^(1/4) of the highest
  /// frequency 2M + p_max |t| + 1 of U(c(e)^{-1}, p) in e. Cached; thread-safe.
  std::shared_ptr<const Rule> quadrature(const SE2SpectrumPlan& plan) const {
    const double frequency = 2.0 * plan.band_limit() + plan.quadrature().pmax() * distance_ + 1.0;
    const double bucket = std::exp2(std::ceil(4.0 * std::log2(frequency)) / 4.0);
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = rules_.find(bucket);
    if (it != rules_.end()) return it->second;
    auto rule = std::make_shared<Rule>();
    rule->angles = angle_error_quadrature(*model_, 32.0 / bucket);
    for (double e : rule->angles.nodes) rule->elements.push_back(element(e));
    return rules_.emplace(bucket, std::move(rule)).first->second;
  }

  double tx_, ty_, alpha_, distance_;
  AngleErrorModelPtr model_;
  double support_ = pi;
  AngleQuadrature coarse_;
  mutable std::mutex mutex_;
  mutable std::map<double, std::shared_ptr<const Rule>> rules_;
};

/// One elementary factor of the chain: its nominal part and its error.
struct Item {
  SE2 nominal;
  AngleErrorModelPtr joint;                  // eps = R(e)
  LengthErrorModelPtr length;                // eps = T(delta)
  const FrameErrorSamples* frame = nullptr;  // eps = G_s
  AngleErrorModelPtr frame_angle;            // eps = R(eta), the frame samples' angle blur
};

}  // namespace

SE2FactorPtr make_conjugated_rotation(const SE2& h, AngleErrorModelPtr model) {
  if (!model) throw InvalidInput("joint_error", "needs a model");
  return std::make_shared<ConjugatedRotation>(h, std::move(model));
}

const char* to_string(Frame frame) { return frame == Frame::tool ? "tool" : "base"; }

ToolFrameFactors factorize_tool_frame(const SE2Chain& chain) {
  chain.validate();
  std::vector<Item> items;
  items.push_back({chain.base, nullptr, nullptr, nullptr, nullptr});
  for (const SE2Link& link : chain.links) {
    items.push_back(
        {SE2::rotation(link.nominal_angle), link.joint_error, nullptr, nullptr, nullptr});
    items.push_back(
        {SE2::translation(link.length, 0.0), nullptr, link.length_error, nullptr, nullptr});
    if (link.end_frame_error) {
      link.end_frame_error->validate();
      items.push_back({SE2::identity(), nullptr, nullptr, link.end_frame_error.get(), nullptr});
      if (link.end_frame_error->angle_smoothing > 0.0)
        items.push_back({SE2::identity(), nullptr, nullptr, nullptr,
                         std::make_shared<WrappedNormal>(
                             WrappedNormal::standard(link.end_frame_error->angle_smoothing))});
    }
  }
  items.push_back({chain.tool, nullptr, nullptr, nullptr, nullptr});

  // suffix[i] = gbar_{i+1} ... gbar_K.
  std::vector<SE2> suffix(items.size());
  SE2 h = SE2::identity();
  for (std::size_t i = items.size(); i-- > 0;) {
    suffix[i] = h;
    h = items[i].nominal * h;
  }
  ToolFrameFactors out;
  out.nominal = h;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& item = items[i];
    const SE2& hi = suffix[i];
    if (item.joint) out.factors.push_back(make_conjugated_rotation(hi, item.joint));
    if (item.frame_angle) out.factors.push_back(make_conjugated_rotation(hi, item.frame_angle));
    // h^{-1} T(delta, 0) h = T(R(-alpha) (delta, 0)): direction -alpha.
    if (item.length) out.factors.push_back(make_length_error_factor(0.0, item.length, -hi.theta()));
    if (item.frame) {
      const SE2 inverse = hi.inverse();
      std::vector<SE2> elements;
      for (const SE2& g : item.frame->samples) elements.push_back(inverse * g * hi);
      const auto count = elements.size();
      out.factors.push_back(make_weighted_elements_factor(
          std::move(elements), std::vector<double>(count, 1.0 / static_cast<double>(count)),
          item.frame->position_smoothing, item.frame->source));
    }
  }
  return out;
}

}  // namespace kinerr
