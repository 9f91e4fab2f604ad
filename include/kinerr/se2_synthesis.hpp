#pragma once
// Inverse SE(2) Fourier transforms evaluated on grids: densities people can look at and query.
//
// Normalisations (docs/conventions.md), with dg = dx dy dtheta:
//   full density   rho(g)   = (1/4pi^2) sum_{m,n} int f^_mn(p) u_nm(g, p) p dp
//   position       p(r,phi) = int rho dtheta
//                           = (1/2pi) sum_n i^(-n) e^{-i n phi} int f^_0n(p) J_{-n}(p r) p dp,
//                  a density w.r.t. dx dy that integrates to 1 (the paper's section-4 formula
//                  with its constant restored);
//   orientation    p(theta) = (1/2pi) sum_n E[e^{i n theta_ee}] e^{-i n theta}, w.r.t. dtheta.
// Real densities have conj(f^_0n) = (-1)^n f^_{0,-n}, so only n >= 0 is summed and the result is
// real by construction.
#include <complex>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "kinerr/grid.hpp"
#include "kinerr/se2_spectrum.hpp"

namespace kinerr {

/// Plan for the position marginal on a polar grid (r_j, phi_l): the table mu_k J_n(p_k r_j) and
/// the angular synthesis matrix are built once; execute() is two dense matrix products.
class SE2PolarSynthesis {
 public:
  /// @throws InvalidInput if the template is not a polar_rphi grid or has r < 0.
  SE2PolarSynthesis(const SE2SpectrumPlan& plan, const GridDensity& polar_grid);
  /// p(r_j, phi_l) from the position row (SE2SpectrumPlan::position_row).
  /// @throws InvalidInput if the row does not match the plan's shape.
  GridDensity execute(const Eigen::MatrixXcd& position_row) const;

 private:
  GridDensity template_;
  int band_limit_;
  std::size_t node_count_;
  std::vector<Eigen::MatrixXd> radial_;  // per n = 0..M: (r_count x nodes), mu_k J_n(p_k r_j)
  Eigen::MatrixXd angular_;              // (2M+1) x phi_count: [1; 2 cos n phi; 2 sin n phi]/2pi
};

/// The position density as a function of (x, y): the radial coefficient functions
/// a_n(r) = i^(-n) int f^_0n(p) J_{-n}(p r) p dp, n = 0..M, tabulated on a uniform r grid fine
/// enough for the band limit in p and interpolated by a local Lagrange polynomial.
/// Interpolation error: with step h and order q, about (h pmax)^q / q! relative to the largest
/// coefficient; the default h = kRadialStepPerPmax / pmax, q = kRadialInterpolationOrder keeps it
/// below 1e-10, far under the method's own truncation error.
class SE2PositionDensity {
 public:
  static constexpr double kRadialStepPerPmax = 0.5;
  static constexpr int kRadialInterpolationOrder = 12;

  /// Tabulates a_n on [0, r_max] (plus the stencil margin).
  /// @throws InvalidInput if r_max is not finite and > 0 or the row does not match the plan.
  SE2PositionDensity(const SE2SpectrumPlan& plan, const Eigen::MatrixXcd& position_row,
                     double r_max);
  /// Density w.r.t. dx dy at (x, y) relative to the chain's base frame, by interpolation.
  /// Points beyond r_max return the direct sum (slow but exact).
  double operator()(double x, double y) const;
  /// The same density without interpolation: the p-sum evaluated at this r (reference path).
  double direct(double x, double y) const;
  /// Point values on a cartesian_xy grid (parallel over rows).
  GridDensity on_grid(const GridDensity& cartesian_grid) const;
  double r_max() const { return r_max_; }

 private:
  std::complex<double> coefficient_direct(int n, double r) const;
  double synthesize(const std::complex<double>* a, double phi) const;
  int band_limit_;
  double r_max_ = 0.0;
  double step_ = 0.0;
  std::size_t table_count_ = 0;
  std::vector<std::complex<double>> table_;  // [j * (M+1) + n], r_j = (j - margin) * step
  std::vector<double> nodes_, weights_;
  Eigen::MatrixXcd row_;
};

/// p(theta) on an orientation grid from coefficients E[e^{i n theta}], n = -N..N.
GridDensity orientation_marginal(std::span<const std::complex<double>> coefficients,
                                 const GridDensity& orientation_grid);

/// rho(x, y, theta) on a cartesian_xytheta grid from the full spectrum (one matrix per node).
/// @throws InvalidInput if the grid or the spectrum does not match the plan.
GridDensity full_density(const SE2SpectrumPlan& plan, std::span<const Eigen::MatrixXcd> spectrum,
                         const GridDensity& xytheta_grid);

}  // namespace kinerr
