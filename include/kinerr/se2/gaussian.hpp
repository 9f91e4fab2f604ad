#pragma once
// The small-error methods people use today, for comparison with the exact Fourier answer: the end
// pose as a Gaussian in exponential coordinates of SE(2) around the nominal pose,
//   g = mu exp(xi^),   xi = (v_x, v_y, omega) ~ N(0, Sigma),
// propagated along the chain to first order (adjoint-based compounding) or to second order
// (Wang & Chirikjian 2008, "Nonparametric second-order theory of error propagation on motion
// groups", IJRR 27(11): the covariance of the BCH product to fourth order in the errors), and
// evaluated as densities on the same grids as every other method. Formulas: docs/conventions.md,
// "Gaussians in exponential coordinates".
#include <span>

#include <Eigen/Core>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/lie.hpp"

namespace kinerr {

/// g = mean exp(xi^), xi ~ N(0, covariance).
struct SE2Gaussian {
  SE2 mean;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

enum class GaussianOrder { first, second };
const char* to_string(GaussianOrder order);

/// g_a g_b for independent Gaussians: mean mu_a mu_b, covariance of Z with
/// exp(Z) = exp(A') exp(B'), A' = Ad(mu_b^{-1}) xi_a. First order: Sigma = A + B with
/// A = Ad(mu_b^{-1}) Sigma_a Ad(mu_b^{-1})^T, B = Sigma_b. Second order adds the BCH terms
///   (1/12)(A'' B + B A''^T + B'' A + A B''^T) + (1/4) C,
///   A'' = sum_ij A_ij ad(E_i) ad(E_j),  C = sum_ij A_ij ad(E_i) B ad(E_j)^T.
SE2Gaussian compose(const SE2Gaussian& a, const SE2Gaussian& b, GaussianOrder order);

/// The end pose of `factors` (base first) as one Gaussian: each factor becomes
/// nominal() exp(mean) with the covariance of exp_coordinate_moments(), composed base to tip.
SE2Gaussian propagate_gaussian(std::span<const SE2FactorPtr> factors, GaussianOrder order);
/// propagate_gaussian(factorize(chain), order).
SE2Gaussian propagate_gaussian(const SE2Chain& chain, GaussianOrder order);

/// Most omega nodes gaussian_density() uses per position (see there).
inline constexpr std::size_t kMaxGaussianOmegaNodes = std::size_t{1} << 16;

/// The Gaussian's density on a grid, by kind (point values):
///  - orientation: the wrapped normal of theta = theta_mu + omega;
///  - cartesian_xy, polar_rphi: the position marginal, the change of variables
///      p(t) = int N_3((V(w)^{-1} R_mu^T (t - t_mu), w); 0, Sigma) / det V(w) dw
///    over the real line (the density on SE(2), marginalised over theta), with composite
///    Gauss-Legendre nodes over +-8 sd of omega, panels half the conditional sd of omega;
///  - cartesian_xytheta: sum over the branches omega = theta - theta_mu + 2 pi k of
///    N_3(xi_k) / det V(omega_k).
/// A singular covariance (one or two random joints, a straight arm to first order) puts the
/// density on a curve or a point; so the conditional position covariance given omega is floored
/// at the grid's cell variance (h^2/12 per axis, as a box of the cell's width has), and Sigma_ww
/// at (dtheta)^2/12 for the full grid: a density with more spread is unchanged. The floor is
/// recorded in parameters["variance_floor"]. At most kMaxGaussianOmegaNodes omega nodes are used
/// (wider panels beyond; parameters["omega_nodes"]). Positions are spread over `threads` threads
/// (0: all; the values do not depend on it).
/// @throws InvalidInput for a grid whose axes do not fit its kind or a covariance that is not
/// finite and symmetric positive semi-definite.
GridDensity gaussian_density(const SE2Gaussian& gaussian, const GridDensity& grid, int threads = 0);

}  // namespace kinerr
