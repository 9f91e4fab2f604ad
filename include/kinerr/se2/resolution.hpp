#pragma once
// Resolution for long chains: the band limit M and the p-grid that a chain's position density
// needs, chosen from its exact first and second moments instead of by trial.
//
// For a chain of many links the position density is smooth on the scale of its spread, and its
// spectrum decays like that of a Gaussian with the same covariance Sigma: a p-integral to
//   p_max = kappa / sqrt(lambda_min(Sigma)),   kappa = sqrt(2 ln(1/tolerance)),
// keeps every wave number whose weight exceeds the tolerance. The band limit must hold, for every
// partial chain (the rows of the product run from the tool to the base), the Bessel orders
// J_n(p r) that matter out to its radius r and the angular harmonics its spread allows; see
// docs/conventions.md, "Long chains". Short chains with sharp features (the paper's 3-link arm)
// are not covered by this rule: there the accuracy is limited by the p cut-off (conventions §12).
#include <vector>

#include <Eigen/Core>
#include "kinerr/core/provenance.hpp"

#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

/// Mean and covariance of a planar position (in the chain's length unit).
struct PositionMoments {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  double reach = 0.0;  ///< largest distance the position can have from the frame's origin
};

/// Mean and covariance of the end position of the chain (in the frame its base pose refers to).
/// With z = x + i y, g_j = (t_j, theta_j), the position z_j of g_j ... g_K obeys
/// z_j = t_j + e^{i theta_j} z_{j+1}, so E z, E|z|^2 and E z^2 follow by a backward recursion
/// from each factor's translation_moments() and E e^{i theta}, E e^{2 i theta} (O(K)). Exact for
/// joint rotations (c_1, c_2 of the models) and fixed transforms; other factors contribute their
/// translation_moments() (by default an average over enumerate(1024)).
/// @throws InvalidInput as factorize() does.
PositionMoments position_moments(const SE2Chain& chain);

/// The same for every suffix of a factor list (base first): entry j is the position of
/// g_j ... g_{K-1} in the frame before g_j (entry 0: the whole product, entry K: the identity).
/// These are the partial products the position row passes through (SE2SpectrumPlan).
/// @throws InvalidInput for a null factor.
std::vector<PositionMoments> partial_moments(std::span<const SE2FactorPtr> factors);

struct Resolution {
  int band_limit = 0;
  RadialQuadrature quadrature;
  /// Square window that holds the density: centre +- half_width (kappa standard deviations of
  /// the widest direction, clipped to the reach).
  Eigen::Vector2d window_centre = Eigen::Vector2d::Zero();
  double window_half_width = 0.0;
  /// Radius (from the base frame's origin) beyond which the density is below the tolerance.
  double r_max = 0.0;
  /// The quantities the choice was made from (moments, kappa, p_max, per-rule band limits).
  Provenance rationale;
};

/// Gauss-Legendre order used by choose_resolution().
inline constexpr int kResolutionGaussOrder = 20;

/// Band limit and p-grid for the position density of a long chain to about `tolerance` relative
/// to its peak (see the header comment). The p-grid is gauss_legendre(p_max, panels, 10) with
/// panels enough for the oscillation of J_n(p r) p-integrands out to r_max.
/// @throws InvalidInput if tolerance is not in (0, 0.1) or the position has zero spread in some
/// direction (no joint error, or all error along a line); ResourceLimit if the band limit would
/// exceed kMaxBandLimit.
Resolution choose_resolution(const SE2Chain& chain, double tolerance = 1e-8);

}  // namespace kinerr
