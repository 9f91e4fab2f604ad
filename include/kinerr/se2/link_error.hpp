#pragma once
// Link errors beyond the joint (docs/conventions.md, "Link errors"): a random link length
// L + delta, and a measured error of a link's end frame given as SE(2) samples. Both become
// SE2Factor objects that multiply with the joint factors in the same chain product:
//
//   link i:  R(theta0_i + e_i)  T(L_i + delta_i)  G_i  [R(eta_i)]
//
// with delta_i ~ the length error model, G_i drawn from the measured samples (optionally blurred
// by an isotropic normal translation) and eta_i ~ WN(angle smoothing) when the samples are
// smoothed in angle.
//
// Fourier matrices (eq. 2, F(p) = E[U(g^{-1}, p)]):
//   length:  F_mn(p) = (-i)^(m-n) e^{i (n-m) psi} E[J_{m-n}(p (L0 + delta))]   (psi: direction),
//            E[J] by composite Gauss-Legendre over the length density;
//   samples: F(p) = e^{-p^2 h^2 / 2} (1/S) sum_s U(g_s^{-1}, p)                  (h: blur).
#include <complex>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include "kinerr/core/provenance.hpp"

#include "kinerr/circle/line_error.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/link_error_models.hpp"

namespace kinerr {

/// A factor whose angle is a real number theta (a joint error e in [-pi, pi), a sample's theta),
/// not only a value mod 2 pi. Its twisted transforms
///   F_omega(p) = E[e^{i omega theta} U(g^{-1}, p)]   (any real omega)
/// are representations of the universal cover of SE(2) and multiply along a chain like the
/// ordinary ones (F_0 = F); se2/queries.hpp uses them to integrate the orientation over a window
/// narrower than the circle. All factors of this header and of se2/tool_frame.hpp are twistable.
class TwistableFactor : public SE2Factor {
 public:
  /// rows(k, :) <- rows(k, :) F_omega(p_{first_node + k}).
  virtual void apply_right_twisted(const SE2SpectrumPlan& plan, std::size_t first_node,
                                   Eigen::MatrixXcd& rows, double omega) const = 0;
  /// E[e^{i omega theta}].
  virtual std::complex<double> twisted_orientation(double omega) const = 0;
  /// A bound on |theta| over the factor's distribution.
  virtual double max_abs_angle() const = 0;
  /// A bound on the translation's length |(x, y)| over the factor's distribution.
  virtual double max_radius() const = 0;

  void apply_right(const SE2SpectrumPlan& plan, Eigen::MatrixXcd& rows) const override {
    apply_right_twisted(plan, 0, rows, 0.0);
  }
  /// The block form of apply_right() (SE2Factor's batched hook): the untwisted transform.
  void apply_right_nodes(const SE2SpectrumPlan& plan, std::size_t first_node,
                         Eigen::MatrixXcd& rows) const override {
    apply_right_twisted(plan, first_node, rows, 0.0);
  }
  std::complex<double> orientation_coefficient(int n) const override {
    return twisted_orientation(static_cast<double>(n));
  }
};

/// The random translation (L0 + delta)(cos psi, sin psi), delta ~ model: the link T(L + delta)
/// for psi = 0, L0 = L. @throws InvalidInput for a null model or non-finite L0, psi.
SE2FactorPtr make_length_error_factor(double nominal_length, LengthErrorModelPtr model,
                                      double direction = 0.0);

/// The measured end-frame error as factors: the sample average (with the position blur), then,
/// if angle_smoothing > 0, a rotation R(eta), eta ~ WN(angle_smoothing).
/// @throws InvalidInput as FrameErrorSamples::validate().
std::vector<SE2FactorPtr> make_frame_error_factors(const FrameErrorSamples& samples);

/// A discrete distribution: element g_q with probability weight w_q (sum 1), blurred by an
/// isotropic normal translation of standard deviation `blur` per coordinate applied after it
/// (g_q T(u)). sample() draws q, then u; enumerate(K) resamples K elements deterministically.
/// @throws InvalidInput for mismatched sizes, no elements, negative or non-finite weights,
/// weights not summing to 1 (1e-9), negative blur.
SE2FactorPtr make_weighted_elements_factor(std::vector<SE2> elements, std::vector<double> weights,
                                           double blur, std::string description);

/// rows(k, :) <- sum_q w_q rows(k, :) U(g_q^{-1}, p_{first_node + k}) for the block of nodes in
/// `rows`: a diagonal scaling, a real banded Toeplitz product (orders |m - n| beyond the point
/// where |J_{m-n}(p r_q)| < 1e-18 at every node of the block are skipped) and a second diagonal
/// scaling per element. Complex weights allow twists.
void apply_weighted_elements(const SE2SpectrumPlan& plan, std::size_t first_node,
                             Eigen::MatrixXcd& rows, std::span<const SE2> elements,
                             std::span<const std::complex<double>> weights);

/// Largest Bessel order with |J_j(x)| >= ~1e-18 for some argument 0 <= x <= x_max (a bound
/// from the turning point j ~ x, whose tail decays like exp(-(2/3)(2(j - x))^{3/2} / sqrt(x))).
int negligible_bessel_order(double x_max);

}  // namespace kinerr
