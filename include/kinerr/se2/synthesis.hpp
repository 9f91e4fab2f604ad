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
#include <atomic>
#include <complex>
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "kinerr/core/grid.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

/// Plan for the position marginal on a polar grid (r_j, phi_l): the table J_n(p_k r_j) and the
/// angular synthesis matrix are built once; execute() is, per radius, M + 1 sums over the nodes
/// of the table times mu_k f^_0n(p_k) and one combination of the angular rows. The table is laid
/// out [j][n][k] (nodes innermost, then orders) so that each radius streams one contiguous block.
/// Radii are spread over plan.threads() threads (each radius by one thread: the values do not
/// depend on the count).
class SE2PolarSynthesis {
 public:
  /// @throws InvalidInput if the template is not a polar_rphi grid or has r < 0;
  /// ResourceLimit if the table (M + 1) x radii x nodes cannot be addressed.
  SE2PolarSynthesis(const SE2SpectrumPlan& plan, const GridDensity& polar_grid);
  /// p(r_j, phi_l) from the position row (SE2SpectrumPlan::position_row).
  /// @throws InvalidInput if the row does not match the plan's shape.
  GridDensity execute(const Eigen::MatrixXcd& position_row) const;
  /// The same into `out`, a density on this plan's grid from an earlier execute(): a design loop
  /// reuses its values instead of allocating them every call.
  /// @throws InvalidInput if the row does not match the plan or `out` is not on its grid.
  void execute(const Eigen::MatrixXcd& position_row, GridDensity& out) const;

 private:
  void plan_angular_symmetry(const Axis& phi_axis);

  GridDensity template_;
  int band_limit_;
  std::size_t node_count_;
  std::size_t radius_count_;
  int threads_ = 1;
  // execute() calls so far: the table's traversal order. A copy starts its own count.
  struct CallCounter {
    std::atomic<unsigned> value{0};
    CallCounter() = default;
    CallCounter(const CallCounter& /*other*/) {}
    CallCounter& operator=(const CallCounter& /*other*/) { return *this; }
  };
  mutable CallCounter calls_;
  // J_n(p_k r_j) at (j * (M + 1) + n) * nodes + k; every entry is written by the constructor.
  std::vector<double, detail::DefaultInitAllocator<double>> bessel_;
  std::vector<double> weights_;  // mu_k of the plan's radial rule
  // The angular rows [1; 2 cos n phi; 2 sin n phi]/2pi at representative angles only: a full
  // circle of 4Q equispaced angles from 0 (or half a step) is symmetric under phi -> -phi and
  // phi -> phi + pi, which fix cos n phi and sin n phi up to the signs -1 and (-1)^n, so a
  // quarter of the angles is synthesised from four partial sums (cos/sin, even/odd n) and the
  // other three quarters follow with signs.
  bool symmetric_ = false;
  std::size_t symmetry_offset_ = 0;  // q: the mirror image of angle i is -q - i (mod L)
  std::size_t representative_count_ = 0;
  std::size_t angular_stride_ = 0;  // representative_count_ rounded up to a multiple of 4
  std::vector<double> angular_;     // basis row b at representative i: angular_[b * count + i]
  std::vector<std::size_t> cos_row_, sin_row_;  // basis row of cos n phi and sin n phi, by n
  std::size_t group_begin_[5] = {};  // rows of the groups cos-even, cos-odd, sin-even, sin-odd
};

/// Complex radial functions a_c(r) = sum_k mu_k C(k, c) J_{o_c}(p_k r), one per column c of a
/// (nodes x columns) coefficient matrix C with Bessel order o_c, tabulated on a uniform r grid and
/// interpolated by a local Lagrange polynomial of kInterpolationOrder points. Each a_c is
/// band-limited in r by pmax (J_o(p r) oscillates with frequency p in r), so with step
/// h = kStepTimesPmax / pmax the interpolation error is about
/// max_t |prod_i (t - i)| (h pmax)^q / q! ~ 5e-11 relative to sum_k |mu_k C(k, c)|.
/// The table extends to negative r through the parity J_o(-x) = (-1)^o J_o(x), so r = 0 needs no
/// special stencil.
class SE2RadialTable {
 public:
  static constexpr double kStepTimesPmax = 0.5;
  static constexpr int kInterpolationOrder = 16;

  /// The table is filled on `threads` threads (each grid radius by one thread).
  /// @throws InvalidInput if r_max is not finite and > 0 or shapes do not match; ResourceLimit if
  /// the table would need more than ~2e9 Bessel values (r_max p_max / 0.5 points x nodes x orders).
  SE2RadialTable(const RadialQuadrature& quadrature, const Eigen::MatrixXcd& coefficients,
                 std::vector<int> orders, double r_max, int threads = 1);
  std::size_t columns() const { return orders_.size(); }
  double r_max() const { return r_max_; }
  /// a_c(r) for all c into out[0..columns), r in [0, r_max] by interpolation, beyond by direct().
  void evaluate(double r, std::complex<double>* out) const;
  /// a_c(r) by the p-sum itself (reference path, no interpolation).
  void direct(double r, std::complex<double>* out) const;

 private:
  std::vector<double> nodes_, weights_;
  Eigen::MatrixXcd coefficients_;
  std::vector<int> orders_;
  int max_order_ = 0;
  double r_max_ = 0.0, step_ = 0.0;
  std::size_t margin_ = 0, count_ = 0;
  std::vector<std::complex<double>> table_;  // [j * columns + c] at r_j = (j - margin) step
};

/// The position density p(x, y) (w.r.t. dx dy, in the chain's base frame) as a function, from the
/// radial coefficient functions a_n(r) = i^(-n) int f^_0n(p) J_{-n}(p r) p dp, n = 0..M:
///   p(r, phi) = (1/2pi) [Re a_0(r) + 2 sum_{n>=1} Re(a_n(r) e^{-i n phi})].
class SE2PositionDensity {
 public:
  /// @throws InvalidInput if r_max is not finite and > 0 or the row does not match the plan.
  SE2PositionDensity(const SE2SpectrumPlan& plan, const Eigen::MatrixXcd& position_row,
                     double r_max);
  /// Density at (x, y), by interpolation of the radial table.
  double operator()(double x, double y) const;
  /// The same without interpolation (reference path; slow).
  double direct(double x, double y) const;
  /// Point values on a cartesian_xy grid (rows of x spread over the plan's threads).
  GridDensity on_grid(const GridDensity& cartesian_grid) const;

 private:
  double synthesize(const std::complex<double>* a, double phi) const;
  int band_limit_;
  int threads_;
  SE2RadialTable table_;
};

/// p(theta) on an orientation grid from coefficients E[e^{i n theta}], n = -N..N.
GridDensity orientation_marginal(std::span<const std::complex<double>> coefficients,
                                 const GridDensity& orientation_grid);

/// rho(x, y, theta) on a cartesian_xytheta grid from the full spectrum (one matrix per node),
/// rows of x spread over the plan's threads.
/// @throws InvalidInput if the grid or the spectrum does not match the plan.
GridDensity full_density(const SE2SpectrumPlan& plan, std::span<const Eigen::MatrixXcd> spectrum,
                         const GridDensity& xytheta_grid);

}  // namespace kinerr
