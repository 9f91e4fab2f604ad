#pragma once
// Joint error families beyond the wrapped normal: von Mises, uniform backlash, wrapped Cauchy,
// finite mixtures, a shift of any model, and an empirical model (kernel density estimate) from
// measured angle errors. Each is a density f(e) on the circle w.r.t. de with its Fourier
// coefficients c_n = int f(e) e^{i n e} de (docs/conventions.md, "Joint error families").
//
// angle_error_quadrature() turns any of them into nodes and weights for E[h(e)], which the
// tool-frame factors (se2/tool_frame.hpp) use to average over a joint's error.
#include <complex>
#include <memory>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/quadrature.hpp"

namespace kinerr {

/// von Mises: f(e) = exp(kappa cos e) / (2 pi I_0(kappa)), c_n = I_n(kappa) / I_0(kappa).
/// The ratios come from the backward recurrence r_n = I_n / I_{n-1} = 1 / (2n/kappa + r_{n+1})
/// (stable for the minimal solution I_n), and I_0(kappa) e^{-kappa} from the normalisation
/// I_0 + 2 sum_{n>=1} I_n = e^kappa. For large kappa, f is close to a normal of variance 1/kappa.
class VonMises final : public AngleErrorModel {
 public:
  /// Largest concentration accepted (a standard deviation of 1e-5 rad, 2 arc-seconds): the
  /// recurrence needs about 7 sqrt(kappa) steps.
  static constexpr double kMaxKappa = 1e10;
  /// @throws InvalidInput if kappa is not finite, not > 0 or above kMaxKappa.
  explicit VonMises(double kappa);

  double kappa() const { return kappa_; }
  double pdf(double e) const override;
  std::complex<double> fourier_coefficient(int n) const override;
  double cdf(double e) const override;
  double sample(Rng& rng) const override;
  Provenance describe() const override;

 private:
  double kappa_;
  double log_norm_;                   // log(2 pi I_0(kappa) e^{-kappa})
  std::vector<double> coefficients_;  // c_n, n = 0..size-1; beyond: 0 (underflow) or recomputed
  bool table_complete_ = false;       // true if c_n underflows within the table
};

/// Uniform backlash (play) of total width w, centred: f = 1/w on [-w/2, w/2), 0 elsewhere;
/// c_n = sin(n w / 2) / (n w / 2). Any 0 < w <= 2 pi (w = 2 pi: the uniform density on the circle,
/// c_n = 0 for n != 0), so that it also serves as a joint range.
class UniformBacklash final : public AngleErrorModel {
 public:
  /// @throws InvalidInput if width is not finite, not > 0 or above 2 pi (1e-12 relative slack,
  /// for 2 pi written in degrees).
  explicit UniformBacklash(double width);

  double width() const { return width_; }
  double pdf(double e) const override;
  std::complex<double> fourier_coefficient(int n) const override;
  double cdf(double e) const override;
  double quantile(double u) const override;
  double sample(Rng& rng) const override;
  Provenance describe() const override;

 private:
  double width_;
};

/// Wrapped Cauchy: f(e) = (1 - rho^2) / (2 pi (1 + rho^2 - 2 rho cos e)), c_n = rho^|n|, with
/// rho = exp(-gamma) for the Cauchy scale gamma (half width at half maximum of the unwrapped
/// density). Closed-form cdf and quantile: F(e) = 1/2 + atan(tan(e/2) / tanh(gamma/2)) / pi.
class WrappedCauchy final : public AngleErrorModel {
 public:
  /// @throws InvalidInput if rho is not in (0, 1).
  static WrappedCauchy from_rho(double rho);
  /// @throws InvalidInput if gamma is not finite or not > 0.
  static WrappedCauchy from_scale(double gamma);

  double rho() const { return rho_; }
  double scale() const { return gamma_; }
  double pdf(double e) const override;
  std::complex<double> fourier_coefficient(int n) const override;
  double cdf(double e) const override;
  double quantile(double u) const override;
  double sample(Rng& rng) const override;
  Provenance describe() const override;

 private:
  explicit WrappedCauchy(double gamma);
  double gamma_, rho_, tanh_half_;  // tanh(gamma/2) = (1 - rho) / (1 + rho)
};

/// A model shifted by a fixed offset mu: e = wrap(e0 + mu), e0 ~ base; c_n = e^{i n mu} c_n(base).
class ShiftedAngleError final : public AngleErrorModel {
 public:
  /// @throws InvalidInput if base is null or offset is not finite.
  ShiftedAngleError(AngleErrorModelPtr base, double offset);

  const AngleErrorModelPtr& base() const { return base_; }
  double offset() const { return offset_; }
  double pdf(double e) const override;
  std::complex<double> fourier_coefficient(int n) const override;
  double cdf(double e) const override;
  double sample(Rng& rng) const override;
  Provenance describe() const override;

 private:
  AngleErrorModelPtr base_;
  double offset_;
};

/// Finite mixture sum_k w_k f_k: pdf, cdf and c_n are the weighted sums; a draw picks component k
/// with probability w_k (one uniform), then draws from it.
class MixtureAngleError final : public AngleErrorModel {
 public:
  struct Component {
    double weight;
    AngleErrorModelPtr model;
  };
  /// Tolerance on |sum w_k - 1| (the weights are then divided by their sum).
  static constexpr double kWeightSumTolerance = 1e-9;
  /// @throws InvalidInput ("mixture.components", "mixture.components[k].weight") for no
  /// components, a null model, a weight that is not finite and > 0, or weights whose sum differs
  /// from 1 by more than kWeightSumTolerance.
  explicit MixtureAngleError(std::vector<Component> components);

  const std::vector<Component>& components() const { return components_; }
  double pdf(double e) const override;
  std::complex<double> fourier_coefficient(int n) const override;
  double cdf(double e) const override;
  double sample(Rng& rng) const override;
  Provenance describe() const override;

 private:
  std::vector<Component> components_;
  std::vector<double> cumulative_;
};

/// Empirical model from measured angle errors e_1..e_N: a kernel density estimate with a
/// wrapped-normal kernel of bandwidth h,
///   f(e) = (1/N) sum_j WN_h(e - e_j),   c_n = [(1/N) sum_j e^{i n e_j}] e^{-n^2 h^2 / 2},
/// i.e. the empirical characteristic function times the kernel's coefficients. Without a given
/// bandwidth, h follows Silverman's normal-reference rule on the circle,
///   h = 1.06 sigma_c N^{-1/5},  sigma_c = sqrt(-2 ln R),  R = |(1/N) sum_j e^{i e_j}|,
/// the circular standard deviation taking the place of the sample standard deviation (the two
/// agree for concentrated data). A draw picks a measured value uniformly and adds kernel noise.
class EmpiricalAngleError final : public AngleErrorModel {
 public:
  /// @throws InvalidInput ("empirical.samples") for no samples or a non-finite sample.
  /// `bandwidth` <= 0 means Silverman's rule; then InvalidInput ("empirical.bandwidth") if the
  /// rule gives no positive bandwidth (fewer than two distinct values). A given bandwidth must be
  /// finite.
  EmpiricalAngleError(std::vector<double> samples, double bandwidth = 0.0);

  /// Silverman's rule on the circle (above); 0 if the samples do not determine a spread.
  static double silverman_bandwidth(const std::vector<double>& samples);

  const std::vector<double>& samples() const { return samples_; }
  double bandwidth() const { return bandwidth_; }
  bool bandwidth_from_rule() const { return from_rule_; }
  /// Circular mean direction and standard deviation sqrt(-2 ln R) of the samples (rad).
  double circular_mean() const { return mean_; }
  double circular_stddev() const { return circular_stddev_; }
  double pdf(double e) const override;
  std::complex<double> fourier_coefficient(int n) const override;
  double cdf(double e) const override;
  double sample(Rng& rng) const override;
  Provenance describe() const override;

 private:
  std::vector<double> samples_;  // wrapped to [-pi, pi)
  double bandwidth_;
  bool from_rule_;
  double mean_ = 0.0, circular_stddev_ = 0.0;
  WrappedNormal kernel_;
};

/// Nodes e_q in [-pi, pi) and weights w_q > 0 summing to 1 with sum_q w_q h(e_q) ~ E[h(e)].
struct AngleQuadrature {
  std::vector<double> nodes;
  std::vector<double> weights;
  /// Panel structure, for oscillatory (Filon-type) weights: node q is Gauss point local[q] of
  /// panel panel[q]; the panel spans centre +- half_width in the same angle as the nodes (no wrap
  /// inside a panel unless straddles[panel]). weights[q] = density[q] * half_width * GL weight.
  std::vector<int> panel, local;
  std::vector<double> density;
  std::vector<double> panel_centre, panel_half_width;
  std::vector<bool> straddles;
  /// A bound on |e| over the support the rule covers (not just its nodes): pi if the support
  /// wraps around +-pi.
  double support_bound = 0.0;
  /// max_q |e_q|: every node lies in [-max_abs, max_abs].
  double max_abs() const;
};

/// Composite Gauss-Legendre quadrature of the model's density (kAngleQuadratureOrder nodes per
/// panel, panel width at most `max_panel`, which the caller picks from how fast h varies) laid
/// over the model's effective support: [-9 s, 9 s] for wrapped normals and von Mises of
/// standard deviation s (mass outside below 1e-18), [-w/2, w/2] for uniform backlash (its edges
/// are panel edges), panels graded geometrically away from the peak for the wrapped Cauchy,
/// the union of the components' rules for mixtures, the hull of the samples +- 9 h for
/// empirical models; the whole circle otherwise. The density's own smoothness caps the panel
/// width too (3 s for a Gaussian-like peak). Weights are w = GL weight x pdf(node), normalised to
/// sum to 1. @throws InvalidInput if max_panel is not finite and > 0; ResourceLimit past
/// kMaxAngleQuadratureNodes.
AngleQuadrature angle_error_quadrature(const AngleErrorModel& model, double max_panel);

inline constexpr int kAngleQuadratureOrder = 32;

/// Weights of the rule for E[e^{i omega e} h(e)] with h smooth on the panels (Filon-type: h is
/// interpolated at the panel's Gauss points and e^{i omega e} integrated exactly against the
/// interpolant), so that a large omega needs no finer panels: w_q(omega) = density[q] *
/// half_width * e^{i omega centre} I_{local[q]}(omega * half_width), I_k(kappa) =
/// int_{-1}^{1} e^{i kappa t} l_k(t) dt. Panels that straddle +-pi use e^{i omega e_q} times the
/// plain weight. For omega = 0 these are `weights`.
std::vector<std::complex<double>> oscillatory_weights(const AngleQuadrature& rule, double omega);
inline constexpr std::size_t kMaxAngleQuadratureNodes = std::size_t{1} << 20;

}  // namespace kinerr
