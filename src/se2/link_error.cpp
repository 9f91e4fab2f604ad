#include "kinerr/se2/link_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factors.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

const std::pair<std::vector<double>, std::vector<double>>& rule32() {
  static const auto rule = [] {
    std::pair<std::vector<double>, std::vector<double>> r;
    gauss_legendre_rule(kAngleQuadratureOrder, r.first, r.second);
    return r;
  }();
  return rule;
}

/// Mean Bessel values below this at every node are dropped from the length factor's Toeplitz
/// band: rows are bounded by 1 in modulus, so no entry changes by more than ~1e-18 per order.
constexpr double kNegligibleMeanBessel = 1e-18;

/// Widest 32-point Gauss-Legendre panel for integrands oscillating at up to `frequency` radians
/// per unit: such a rule integrates e^{i w x} to rounding while w * half-width <= 16.
double panel_for_frequency(double frequency) { return 32.0 / std::max(frequency, 1e-300); }

}  // namespace

int negligible_bessel_order(double x_max) {
  if (!(x_max > 0.0)) return 0;
  return static_cast<int>(std::ceil(x_max + 10.0 * std::cbrt(x_max) + 20.0));
}

// ---------------------------------------------------------------------------------------------
// The banded Toeplitz kernel

namespace {

/// Reusable buffers of the kernel.
struct Workspace {
  Eigen::MatrixXd re, im, bessel;  // scaled rows (nodes x D); signed Bessel orders (nodes x (2b+1))
  Eigen::VectorXd sum_re, sum_im;
  std::vector<int> nonzero;
};

/// out(k, n) += weight alpha^{-n} sum_m rows(k, m) beta_m J_{m-n}(k), with
/// alpha = e^{-i (psi + pi/2)}, beta_m = alpha^m e^{i m theta} and J_j(k) = ws.bessel(k, j + b)
/// for |j| <= b: the entries (-i)^(m-n) e^{i [m theta + (n-m) psi]} J_{m-n} of U(g^{-1}, p) for
/// g = (r, psi, theta), with the Bessel values of the caller.
void accumulate_toeplitz(const Eigen::MatrixXcd& rows, int band, int b, double psi, double theta,
                         cd weight, Workspace& ws, Eigen::MatrixXcd& out) {
  const auto nodes = rows.rows();
  const double alpha_arg = -(psi + 0.5 * pi);
  for (int m : ws.nonzero) {
    const cd beta = std::polar(1.0, m * (alpha_arg + theta));
    const auto c = m + band;
    for (Eigen::Index k = 0; k < nodes; ++k) {
      const cd v = rows(k, c) * beta;
      ws.re(k, c) = v.real();
      ws.im(k, c) = v.imag();
    }
  }
  ws.sum_re.resize(nodes);
  ws.sum_im.resize(nodes);
  for (int n = -band; n <= band; ++n) {
    ws.sum_re.setZero();
    ws.sum_im.setZero();
    bool any = false;
    for (int m : ws.nonzero) {
      const int j = m - n;
      if (j < -b || j > b) continue;
      const auto jcol = ws.bessel.col(j + b).array();
      ws.sum_re.array() += ws.re.col(m + band).array() * jcol;
      ws.sum_im.array() += ws.im.col(m + band).array() * jcol;
      any = true;
    }
    if (!any) continue;
    const cd scale = weight * std::polar(1.0, -n * alpha_arg);
    for (Eigen::Index k = 0; k < nodes; ++k)
      out(k, n + band) += scale * cd(ws.sum_re(k), ws.sum_im(k));
  }
}

void find_nonzero_columns(const Eigen::MatrixXcd& rows, int band, Workspace& ws) {
  ws.nonzero.clear();
  for (int m = -band; m <= band; ++m)
    if (!rows.col(m + band).isZero(0.0)) ws.nonzero.push_back(m);
  ws.re.resize(rows.rows(), rows.cols());
  ws.im.resize(rows.rows(), rows.cols());
}

}  // namespace

void apply_weighted_elements(const SE2SpectrumPlan& plan, std::size_t first_node,
                             Eigen::MatrixXcd& rows, std::span<const SE2> elements,
                             std::span<const cd> weights) {
  if (elements.size() != weights.size())
    throw InvalidInput("weights", "needs one weight per element");
  const int band = plan.band_limit();
  const auto nodes = rows.rows();
  if (rows.cols() != plan.dimension() ||
      first_node + static_cast<std::size_t>(nodes) > plan.node_count())
    throw InvalidInput("rows", "shape does not match the plan's nodes x (2M+1)");
  // The bandwidth comes from the plan's largest node, not the block's, so that every node gets
  // the same terms whatever the block.
  const double p_max = plan.quadrature().pmax();
  Workspace ws;
  find_nonzero_columns(rows, band, ws);
  Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(nodes, rows.cols());
  std::vector<double> arguments(static_cast<std::size_t>(nodes));
  for (std::size_t q = 0; q < elements.size(); ++q) {
    const SE2& g = elements[q];
    const double r = g.r();
    if (weights[q] == 0.0) continue;
    if (r == 0.0) {  // a rotation: U(g^{-1}) = diag(e^{i n theta})
      for (int n = -band; n <= band; ++n)
        out.col(n + band) += (weights[q] * std::polar(1.0, n * g.theta())) * rows.col(n + band);
      continue;
    }
    const int b = std::min(2 * band, negligible_bessel_order(p_max * r));
    for (Eigen::Index k = 0; k < nodes; ++k)
      arguments[static_cast<std::size_t>(k)] = plan.node(first_node + k) * r;
    const BesselTable table(b, arguments);
    ws.bessel.resize(nodes, 2 * b + 1);
    for (Eigen::Index k = 0; k < nodes; ++k)
      for (int j = -b; j <= b; ++j)
        ws.bessel(k, j + b) = table.signed_order(static_cast<std::size_t>(k), j);
    accumulate_toeplitz(rows, band, b, g.phi(), g.theta(), weights[q], ws, out);
  }
  rows = std::move(out);
}

// ---------------------------------------------------------------------------------------------
// Random translation (link length error)

namespace {

/// E[J_j(p_k (L0 + delta))] for every node k and j = 0..2M, with the quadrature that produced it.
struct MeanBessel {
  int band = -1;
  std::vector<double> nodes;
  Eigen::MatrixXd values;  // nodes x (2M+1)
  int bandwidth = 0;
};

class RandomTranslation final : public TwistableFactor {
 public:
  RandomTranslation(double l0, double psi, LengthErrorModelPtr model)
      : l0_(l0), psi_(psi), model_(std::move(model)) {}

  SE2 nominal() const override { return SE2::from_polar(l0_, psi_, 0.0); }
  SE2 sample(Rng& rng) const override {
    return SE2::from_polar(l0_ + model_->sample(rng), psi_, 0.0);
  }
  bool deterministic() const override { return false; }
  std::vector<WeightedPose> enumerate(int count) const override {
    std::vector<WeightedPose> values;
    for (int i = 0; i < count; ++i)
      values.push_back(
          {SE2::from_polar(l0_ + model_->quantile((i + 0.5) / count), psi_, 0.0), 1.0 / count});
    return values;
  }
  void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t k,
                      Eigen::MatrixXcd& out) const override {
    const auto t = tables(plan);
    const int band = plan.band_limit();
    out.resize(plan.dimension(), plan.dimension());
    for (int m = -band; m <= band; ++m)
      for (int n = -band; n <= band; ++n) {
        const int j = m - n;
        const double v =
            t->values(static_cast<Eigen::Index>(k), std::abs(j)) * (j < 0 && (-j) % 2 ? -1.0 : 1.0);
        // (-i)^(m-n) e^{i (n-m) psi} E[J_{m-n}]
        out(m + band, n + band) = std::polar(1.0, -j * (psi_ + 0.5 * pi)) * v;
      }
  }
  void apply_right_twisted(const SE2SpectrumPlan& plan, std::size_t first_node,
                           Eigen::MatrixXcd& rows, double) const override {
    const auto t = tables(plan);
    const int band = plan.band_limit(), b = t->bandwidth;
    const auto nodes = rows.rows();
    Workspace ws;
    find_nonzero_columns(rows, band, ws);
    ws.bessel.resize(nodes, 2 * b + 1);
    for (Eigen::Index k = 0; k < nodes; ++k)
      for (int j = -b; j <= b; ++j)
        ws.bessel(k, j + b) = t->values(static_cast<Eigen::Index>(first_node) + k, std::abs(j)) *
                              (j < 0 && (-j) % 2 ? -1.0 : 1.0);
    Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(nodes, rows.cols());
    accumulate_toeplitz(rows, band, b, psi_, 0.0, 1.0, ws, out);
    rows = std::move(out);
  }
  cd twisted_orientation(double) const override { return {1.0, 0.0}; }
  double max_abs_angle() const override { return 0.0; }
  double max_radius() const override {
    const auto [lo, hi] = model_->support();
    return std::max(std::abs(l0_ + lo), std::abs(l0_ + hi));
  }

 private:
  std::shared_ptr<const MeanBessel> tables(const SE2SpectrumPlan& plan) const {
    std::lock_guard<std::mutex> lock(mutex_);
    // Two entries: a run alternates between its main plan and the small plan of the moments.
    for (const auto& c : cache_)
      if (c && c->band == plan.band_limit() && c->nodes == plan.quadrature().nodes) return c;
    auto t = std::make_shared<MeanBessel>();
    t->band = plan.band_limit();
    t->nodes = plan.quadrature().nodes;
    const int orders = 2 * t->band;
    const auto count = static_cast<Eigen::Index>(t->nodes.size());
    t->values = Eigen::MatrixXd::Zero(count, orders + 1);
    // Gauss-Legendre over the length density, panels narrow enough for J_j(p (L0 + delta)) to
    // oscillate at most 16 radians per half panel at the largest node.
    const auto [lo, hi] = model_->support();
    const double panel =
        std::min(model_->smoothness(), panel_for_frequency(plan.quadrature().pmax()));
    const double panels = std::ceil((hi - lo) / panel);
    if (panels > 65536.0)
      throw ResourceLimit(
          "length error: " + std::to_string(panels) +
          " quadrature panels needed; the length error is too wide for this p range");
    const auto& [x, w] = rule32();
    const double width = (hi - lo) / panels;
    std::vector<double> deltas, weights;
    double total = 0.0;
    for (long pnl = 0; pnl < static_cast<long>(panels); ++pnl) {
      const double mid = lo + (static_cast<double>(pnl) + 0.5) * width;
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double d = mid + 0.5 * width * x[i];
        const double v = 0.5 * width * w[i] * model_->pdf(d);
        if (!(v > 0.0)) continue;
        deltas.push_back(d);
        weights.push_back(v);
        total += v;
      }
    }
    std::vector<double> j(static_cast<std::size_t>(orders) + 1);
    for (std::size_t q = 0; q < deltas.size(); ++q) {
      const double length = l0_ + deltas[q], wq = weights[q] / total;
      for (Eigen::Index k = 0; k < count; ++k) {
        bessel_j_orders(orders, t->nodes[static_cast<std::size_t>(k)] * length, j);
        for (int o = 0; o <= orders; ++o) t->values(k, o) += wq * j[static_cast<std::size_t>(o)];
      }
    }
    t->bandwidth = 0;
    for (int o = 0; o <= orders; ++o)
      if (t->values.col(o).cwiseAbs().maxCoeff() >= kNegligibleMeanBessel) t->bandwidth = o;
    cache_[1] = cache_[0];
    cache_[0] = t;
    return t;
  }

  double l0_, psi_;
  LengthErrorModelPtr model_;
  mutable std::mutex mutex_;
  mutable std::shared_ptr<const MeanBessel> cache_[2];
};

// ---------------------------------------------------------------------------------------------
// Discrete distribution of elements (measured frames)

class WeightedElements final : public TwistableFactor {
 public:
  WeightedElements(std::vector<SE2> elements, std::vector<double> weights, double blur,
                   std::string description)
      : elements_(std::move(elements)),
        weights_(std::move(weights)),
        blur_(blur),
        description_(std::move(description)) {
    double running = 0.0;
    for (double w : weights_) cumulative_.push_back(running += w);
    cumulative_.back() = 1.0;
  }

  SE2 nominal() const override { return deterministic() ? elements_.front() : SE2::identity(); }
  SE2 sample(Rng& rng) const override {
    const auto q = pick(rng.uniform());
    if (blur_ == 0.0) return elements_[q];
    const double ux = blur_ * rng.normal(), uy = blur_ * rng.normal();
    return elements_[q] * SE2::translation(ux, uy);
  }
  bool deterministic() const override { return elements_.size() == 1 && blur_ == 0.0; }
  std::vector<WeightedPose> enumerate(int count) const override {
    // Deterministic resampling: value i is the element at cumulative probability (i + 1/2)/K;
    // with K equal to the number of equally weighted elements that is each element once. The
    // blur is left out.
    std::vector<WeightedPose> values;
    for (int i = 0; i < count; ++i)
      values.push_back({elements_[pick((i + 0.5) / count)], 1.0 / count});
    return values;
  }
  void fourier_matrix(const SE2SpectrumPlan& plan, std::size_t k,
                      Eigen::MatrixXcd& out) const override {
    out = Eigen::MatrixXcd::Zero(plan.dimension(), plan.dimension());
    for (std::size_t q = 0; q < elements_.size(); ++q)
      out += weights_[q] * se2_iur(elements_[q], plan.node(k), plan.band_limit()).adjoint();
    out *= blur_factor(plan.node(k));
  }
  void apply_right_twisted(const SE2SpectrumPlan& plan, std::size_t first_node,
                           Eigen::MatrixXcd& rows, double omega) const override {
    std::vector<cd> w(elements_.size());
    for (std::size_t q = 0; q < elements_.size(); ++q)
      w[q] = weights_[q] * std::polar(1.0, omega * elements_[q].theta());
    apply_weighted_elements(plan, first_node, rows, elements_, w);
    if (blur_ > 0.0)
      for (Eigen::Index k = 0; k < rows.rows(); ++k)
        rows.row(k) *= blur_factor(plan.node(first_node + k));
  }
  cd twisted_orientation(double omega) const override {
    cd sum = 0.0;
    for (std::size_t q = 0; q < elements_.size(); ++q)
      sum += weights_[q] * std::polar(1.0, omega * elements_[q].theta());
    return sum;
  }
  double max_abs_angle() const override {
    double m = 0.0;
    for (const SE2& g : elements_) m = std::max(m, std::abs(g.theta()));
    return m;
  }
  double max_radius() const override {
    double m = 0.0;
    for (const SE2& g : elements_) m = std::max(m, g.r());
    // A normal blur in the plane: |u| > 9 sqrt(2) h has probability e^{-81} ~ 1e-35.
    return m + 9.0 * std::numbers::sqrt2 * blur_;
  }

 private:
  /// E[U(T(u)^{-1})] for u ~ N(0, h^2 I): e^{-p^2 h^2 / 2} times the identity.
  double blur_factor(double p) const { return std::exp(-0.5 * p * p * blur_ * blur_); }
  std::size_t pick(double u) const {
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), u);
    return std::min(static_cast<std::size_t>(it - cumulative_.begin()), elements_.size() - 1);
  }

  std::vector<SE2> elements_;
  std::vector<double> weights_, cumulative_;
  double blur_;
  std::string description_;
};

}  // namespace

SE2FactorPtr make_length_error_factor(double nominal_length, LengthErrorModelPtr model,
                                      double direction) {
  if (!model) throw InvalidInput("length_error", "needs a model");
  if (!std::isfinite(nominal_length)) throw InvalidInput("length", "must be finite");
  if (!std::isfinite(direction)) throw InvalidInput("length_error.direction", "must be finite");
  return std::make_shared<RandomTranslation>(nominal_length, direction, std::move(model));
}

SE2FactorPtr make_weighted_elements_factor(std::vector<SE2> elements, std::vector<double> weights,
                                           double blur, std::string description) {
  if (elements.empty() || elements.size() != weights.size())
    throw InvalidInput("elements", "needs at least one element and one weight per element");
  double sum = 0.0;
  for (double w : weights) {
    if (!std::isfinite(w) || w < 0.0) throw InvalidInput("weights", "must be finite and >= 0");
    sum += w;
  }
  if (!(std::abs(sum - 1.0) <= 1e-9)) throw InvalidInput("weights", "must sum to 1");
  if (!std::isfinite(blur) || blur < 0.0) throw InvalidInput("blur", "must be finite and >= 0");
  return std::make_shared<WeightedElements>(std::move(elements), std::move(weights), blur,
                                            std::move(description));
}

std::vector<SE2FactorPtr> make_frame_error_factors(const FrameErrorSamples& samples) {
  samples.validate();
  const auto count = samples.samples.size();
  std::vector<SE2FactorPtr> factors{make_weighted_elements_factor(
      samples.samples, std::vector<double>(count, 1.0 / static_cast<double>(count)),
      samples.position_smoothing, samples.source)};
  if (samples.angle_smoothing > 0.0)
    factors.push_back(make_joint_rotation(
        0.0, std::make_shared<WrappedNormal>(WrappedNormal::standard(samples.angle_smoothing))));
  return factors;
}

}  // namespace kinerr
