#include "kinerr/se2_chain.hpp"

#include <cmath>
#include <numbers>

#include "kinerr/errors.hpp"
#include "kinerr/se2_spectrum.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;

bool is_identity(const SE2& g) { return g.x() == 0.0 && g.y() == 0.0 && g.theta() == 0.0; }

/// (-i)^k for any integer k.
cd minus_i_power(int k) {
  switch (((k % 4) + 4) % 4) {
    case 0: return {1.0, 0.0};
    case 1: return {0.0, -1.0};
    case 2: return {-1.0, 0.0};
    default: return {0.0, 1.0};
  }
}

/// R(theta0 + e), e ~ model. F(p) = diag(exp(i n theta0) c_n), independent of p.
class JointRotation final : public SE2Factor {
 public:
  JointRotation(double nominal_angle, AngleErrorModelPtr model)
      : nominal_angle_(nominal_angle), model_(std::move(model)) {}

  SE2 nominal() const override { return SE2::rotation(nominal_angle_); }
  SE2 sample(Rng& rng) const override {
    return SE2::rotation(nominal_angle_ + (model_ ? model_->sample(rng) : 0.0));
  }
  bool deterministic() const override { return !model_; }
  std::vector<WeightedPose> enumerate(int count) const override {
    if (!model_) return {{nominal(), 1.0}};
    std::vector<WeightedPose> values;
    values.reserve(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      const double u = (i + 0.5) / count;
      values.push_back({SE2::rotation(nominal_angle_ + model_->quantile(u)), 1.0 / count});
    }
    return values;
  }
  void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t, Eigen::MatrixXcd& out) const override {
    const int m = plan.band_limit();
    out.setZero(plan.dimension(), plan.dimension());
    for (int n = -m; n <= m; ++n) out(n + m, n + m) = orientation_coefficient(n);
  }
  void apply_right(const SE2SpectrumPlan& plan, std::size_t, Eigen::RowVectorXcd& v) const override {
    const int m = plan.band_limit();
    for (int n = -m; n <= m; ++n) v(n + m) *= orientation_coefficient(n);
  }
  cd orientation_coefficient(int n) const override {
    const cd shift = std::polar(1.0, n * nominal_angle_);
    return model_ ? shift * model_->fourier_coefficient(n) : shift;
  }

 private:
  double nominal_angle_;
  AngleErrorModelPtr model_;
};

/// A fixed element h. F(p) = U(h^{-1}, p) with entries
///   conj(u_nm(h, p)) = (-i)^(m-n) exp(i [m theta_h + (n-m) phi_h]) J_{m-n}(p r_h).
class FixedTransform final : public SE2Factor {
 public:
  explicit FixedTransform(const SE2& h) : h_(h), r_(h.r()), phi_(h.phi()) {}

  SE2 nominal() const override { return h_; }
  SE2 sample(Rng&) const override { return h_; }
  bool deterministic() const override { return true; }
  std::vector<WeightedPose> enumerate(int) const override { return {{h_, 1.0}}; }

  void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t k, Eigen::MatrixXcd& out) const override {
    const int band = plan.band_limit();
    const BesselTable& bessel = plan.translation_bessel(r_);
    out.resize(plan.dimension(), plan.dimension());
    for (int m = -band; m <= band; ++m)
      for (int n = -band; n <= band; ++n)
        out(m + band, n + band) = entry(bessel, k, m, n);
  }

  void apply_right(const SE2SpectrumPlan& plan, std::size_t k, Eigen::RowVectorXcd& v) const override {
    const int band = plan.band_limit();
    const BesselTable& bessel = plan.translation_bessel(r_);
    // Toeplitz part t_{m-n} = (-i)^(m-n) J_{m-n}(p r) e^{-i (m-n) phi}, then the column phase
    // e^{i n theta}: entry = t_{m-n} e^{i m theta} e^{i (n-m) phi} ... folded as below.
    const int d = plan.dimension();
    std::vector<cd> toeplitz(static_cast<std::size_t>(2 * d - 1));
    for (int j = -(d - 1); j <= d - 1; ++j)
      toeplitz[static_cast<std::size_t>(j + d - 1)] =
          minus_i_power(j) * bessel.signed_order(k, j) * std::polar(1.0, -j * phi_);
    // (v F)_n = sum_m v_m e^{i m theta} t_{m-n}
    Eigen::RowVectorXcd phased(d);
    for (int m = -band; m <= band; ++m) phased(m + band) = v(m + band) * std::polar(1.0, m * h_.theta());
    for (int n = -band; n <= band; ++n) {
      cd sum = 0.0;
      for (int m = -band; m <= band; ++m)
        sum += phased(m + band) * toeplitz[static_cast<std::size_t>(m - n + d - 1)];
      v(n + band) = sum;
    }
  }
  cd orientation_coefficient(int n) const override { return std::polar(1.0, n * h_.theta()); }

 private:
  cd entry(const BesselTable& bessel, std::size_t k, int m, int n) const {
    return minus_i_power(m - n) * bessel.signed_order(k, m - n) *
           std::polar(1.0, m * h_.theta() + (n - m) * phi_);
  }
  SE2 h_;
  double r_, phi_;
};

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InvalidInput(field, "must be finite");
}

}  // namespace

SE2FactorPtr make_joint_rotation(double nominal_angle, AngleErrorModelPtr model) {
  require_finite(nominal_angle, "nominal_angle");
  return std::make_shared<JointRotation>(nominal_angle, std::move(model));
}

SE2FactorPtr make_fixed_transform(const SE2& h) {
  require_finite(h.x(), "transform.x");
  require_finite(h.y(), "transform.y");
  require_finite(h.theta(), "transform.theta");
  return std::make_shared<FixedTransform>(h);
}

void SE2Chain::validate() const {
  if (links.empty()) throw InvalidInput("links", "a chain needs at least one link");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string name = "links[" + std::to_string(i) + "]";
    if (!std::isfinite(links[i].length) || links[i].length < 0.0)
      throw InvalidInput(name + ".length", "must be finite and >= 0");
    require_finite(links[i].nominal_angle, name + ".nominal_angle");
  }
  for (const SE2* g : {&base, &tool}) {
    const char* name = g == &base ? "base" : "tool";
    require_finite(g->x(), std::string(name) + ".x");
    require_finite(g->y(), std::string(name) + ".y");
    require_finite(g->theta(), std::string(name) + ".theta");
  }
}

SE2 SE2Chain::nominal_end_pose() const {
  SE2 g = base;
  for (const auto& link : links) g = g * SE2::rotation(link.nominal_angle) * SE2::translation(link.length, 0.0);
  return g * tool;
}

SE2 SE2Chain::end_pose(std::span<const double> joint_errors) const {
  if (joint_errors.size() != links.size())
    throw InvalidInput("joint_errors", "needs one value per link");
  SE2 g = base;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const double e = links[i].joint_error ? joint_errors[i] : 0.0;
    g = g * SE2::rotation(links[i].nominal_angle + e) * SE2::translation(links[i].length, 0.0);
  }
  return g * tool;
}

double SE2Chain::reach() const {
  double sum = 0.0;
  for (const auto& link : links) sum += link.length;
  return sum;
}

nlohmann::json SE2Chain::describe() const {
  nlohmann::json j;
  j["length_unit"] = length_unit;
  j["base"] = {base.x(), base.y(), base.theta()};
  j["tool"] = {tool.x(), tool.y(), tool.theta()};
  for (const auto& link : links) {
    nlohmann::json l{{"length", link.length}, {"nominal_angle_rad", link.nominal_angle}};
    l["joint_error"] = link.joint_error ? link.joint_error->describe() : nlohmann::json("exact");
    j["links"].push_back(l);
  }
  return j;
}

SE2Chain paper_chain(double sigma2, int link_count) {
  if (link_count < 1) throw InvalidInput("link_count", "must be at least 1");
  SE2Chain chain;
  auto joint = std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(sigma2));
  for (int i = 0; i < link_count; ++i) chain.links.push_back({1.0, std::numbers::pi / 6.0, joint});
  return chain;
}

std::vector<SE2FactorPtr> factorize(const SE2Chain& chain) {
  chain.validate();
  std::vector<SE2FactorPtr> factors;
  if (!is_identity(chain.base)) factors.push_back(make_fixed_transform(chain.base));
  for (const auto& link : chain.links) {
    factors.push_back(make_joint_rotation(link.nominal_angle, link.joint_error));
    if (link.length != 0.0) factors.push_back(make_fixed_transform(SE2::translation(link.length, 0.0)));
  }
  if (!is_identity(chain.tool)) factors.push_back(make_fixed_transform(chain.tool));
  return factors;
}

}  // namespace kinerr
