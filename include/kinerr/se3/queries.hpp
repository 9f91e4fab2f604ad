#pragma once
// Tool-point queries of a spatial arm with standard errors (docs/conventions.md, "SE(3)
// queries"): P(|x - x0| < eps), optionally jointly with the rotation-angle error
// angle(R R_nom^T) < delta, by Monte Carlo or randomised QMC on the chain, and the same
// probabilities under a Gaussian pose model (sampled from the Gaussian), side by side.
#include <limits>
#include <vector>

#include "kinerr/se3/gaussian.hpp"
#include "kinerr/se3/position_density.hpp"
#include "kinerr/se3/sampling.hpp"

namespace kinerr {

struct SE3BallQuery {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< x0, in the base frame
  double radius = 0.0;                               ///< eps > 0 (length unit)
  /// delta: also require angle(R R_nom^T) < delta (rad); infinity: position only.
  double max_angle = std::numeric_limits<double>::infinity();
};

struct SE3QueryAnswer {
  double probability = 0.0;
  double standard_error = 0.0;  ///< binomial sqrt(p(1-p)/n), or the replicates' spread (Sobol')
};

/// The chain's answers. @throws InvalidInput ("queries[k].radius", ".max_angle") unless radius is
/// finite and > 0 and max_angle > 0.
std::vector<SE3QueryAnswer> ball_probabilities(const SE3Chain& chain,
                                               const std::vector<SE3BallQuery>& queries,
                                               const SE3SamplingOptions& options);

/// The same probabilities for T = exp(xi^) mean, xi ~ N(0, covariance), from options.samples
/// draws of xi (pseudo-random, seeded by options.seed).
std::vector<SE3QueryAnswer> ball_probabilities(const SE3Gaussian& gaussian, const SE3& tool_nominal,
                                               const std::vector<SE3BallQuery>& queries,
                                               const SE3SamplingOptions& options);

/// Tool-point moments and radii of the Gaussian pose model T = exp(xi^) mean, from
/// options.samples draws (pseudo-random, seeded): radius r_p with P(|x - centre| < r_p) = p and
/// its standard error from 16 groups (draw i in group i mod 16).
/// With a grid, also the tool point's three projections on it (the estimator and order of
/// position_density(): cell averages, binomial standard errors; xy, xz, yz).
struct SE3GaussianPosition {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::vector<double> radius_probabilities, radii, radii_se;
  std::vector<SE3PositionProjection> projections;  ///< empty without a grid
};
/// @throws InvalidInput ("samples") below 160 draws, ("position_density.radii") for p not in
/// (0, 1); grid->validate().
SE3GaussianPosition gaussian_position(const SE3Gaussian& gaussian, const Eigen::Vector3d& centre,
                                      const std::vector<double>& radius_probabilities,
                                      const SE3SamplingOptions& options,
                                      const SE3PositionGrid* grid = nullptr);

}  // namespace kinerr
