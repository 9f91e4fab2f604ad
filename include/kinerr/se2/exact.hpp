#pragma once
// Exact references for planar chains with two or three random joints: the end-pose density by a
// change of variables through the closed-form inverse kinematics, a method next to the Fourier
// propagation, brute force and Monte Carlo (docs/conventions.md, "Exact references").
//
// A chain base R(th_1 + e_1) T(L_1) ... R(th_N + e_N) T(L_N) tool with independent joint errors
// e_i ~ f_i is first brought into canonical form (canonical_chain()): exact joints, the base and
// the tool are folded into fixed poses, so that
//   g = B  R(nu_1 + e_1) T(l_1)  ...  R(nu_K + e_K) T(l_K)  R(omega)
// with K random joints. For K = 3 the map (q_1, q_2, q_3) -> (x, y, theta) of the canonical arm
// has Jacobian determinant l_1 l_2 sin q_2 and two inverse-kinematics branches (the elbow up and
// down), so the density w.r.t. dx dy dtheta is
//   rho(x, y, theta) = sum_branches prod_i f_i(q_i - nu_i) / (l_1 l_2 |sin q_2|).
// The position marginal is the theta-integral of it; its integrand has inverse-square-root
// singularities where the wrist is at distance l_1 + l_2 or |l_1 - l_2| from the base. They are
// removed exactly by the substitution described in position(), which integrates to about 1e-11
// relative accuracy. For K = 2 the position density is the closed form with K = 3's Jacobian.
#include <complex>
#include <memory>
#include <utility>
#include <vector>

#include "kinerr/core/provenance.hpp"

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/group.hpp"

namespace kinerr {

/// One random joint of a canonical chain: R(nominal + e) T(length), e ~ model.
struct CanonicalJoint {
  double nominal = 0.0;  ///< nu_j, radians
  double length = 0.0;   ///< l_j >= 0: the distance from this joint's axis to the next one's
  AngleErrorModelPtr model;
  std::size_t link_index = 0;  ///< the link of the original chain whose joint this is
};

/// g = base * prod_j [R(nu_j + e_j) T(l_j)] * R(final_rotation): every fixed part of a chain
/// (base, exact joints, link translations, tool) folded into the random joints' frames.
struct CanonicalChain {
  SE2 base;
  std::vector<CanonicalJoint> joints;
  double final_rotation = 0.0;

  /// Sum of the canonical lengths: the end position lies in the disk of this radius around
  /// base's origin (the position density's support).
  double reach() const;
  /// Random joints that move the end position: trailing joints whose link has zero length only
  /// turn the tool and are not counted.
  std::size_t position_joints() const;
  Provenance describe() const;
};

/// The canonical form of `chain` (see the header comment). A fixed translation (h_x, h_y) after
/// a random joint becomes R(a) T(|h|) R(-a) with a = atan2(h_y, h_x); the rotations join the
/// neighbouring joints' nominal angles.
/// @throws InvalidInput ("links[i].length_error", "links[i].end_frame_error") for link errors,
/// which have no closed-form inverse kinematics, and as SE2Chain::validate() does.
CanonicalChain canonical_chain(const SE2Chain& chain);

struct ExactOptions {
  /// Relative accuracy asked of the theta-quadrature of the position marginal (adaptive
  /// Gauss-Kronrod 7/15 in the substituted variable; the achieved accuracy is usually better).
  double relative_tolerance = 1e-11;
  /// Threads for on_grid(); 0: all hardware threads. The values do not depend on it.
  int threads = 0;
};

/// The exact end-pose densities of a chain with two or three random joints.
class SE2ExactDensity {
 public:
  /// @throws InvalidInput ("exact") if the chain has no exact position density here: fewer than
  /// two or more than three random joints that move the end position, a zero canonical length
  /// l_1 or l_2, link length or frame errors; or for options out of range (tolerance not in
  /// [1e-15, 1e-2], threads < 0).
  explicit SE2ExactDensity(const SE2Chain& chain, ExactOptions options = {});

  const CanonicalChain& canonical() const { return canonical_; }
  /// True when the full density rho(x, y, theta) exists: exactly three random joints (with two
  /// the pose lies on a surface in SE(2) and has no density w.r.t. dx dy dtheta).
  bool has_full_density() const { return full_available_; }

  /// Position density p(x, y) w.r.t. dx dy in the world frame (chain.base's frame). It is
  /// infinite on measure-zero circles (the boundary of a 2R workspace; logarithmically on the
  /// fold circles of a 3R arm); there the value returned is finite but large.
  double position(double x, double y) const;
  /// rho(x, y, theta) w.r.t. dx dy dtheta in the world frame.
  /// @throws InvalidInput ("exact.full") if has_full_density() is false.
  double full(double x, double y, double theta) const;
  /// Orientation density p(theta) w.r.t. dtheta: the circular convolution of the joint densities,
  /// summed as a Fourier series until the product of the coefficients is below 1e-17 (at most
  /// kMaxOrientationTerms terms; models with slowly decaying c_n, such as uniform backlash, are
  /// then accurate to about the size of the omitted tail).
  double orientation(double theta) const;

  /// Point values on any grid kind: cartesian_xy and polar_rphi (position), orientation, and
  /// cartesian_xytheta (full density; @throws InvalidInput if has_full_density() is false).
  /// Sets method "exact", sampling "point values" and parameters.
  GridDensity on_grid(const GridDensity& grid) const;
  /// Cell averages of the position density on a cartesian_xy grid, the quantity that brute force
  /// and Monte Carlo histograms estimate (docs/conventions.md §15, "Cell averages"): the tensor
  /// Gauss-Legendre rule with `points_per_axis` nodes per axis where the density is smooth; in
  /// cells that a singular circle crosses (the jumps at the support's edges, the fold circles) an
  /// iterated kSingularCellNodes-point rule whose ranges are clipped to the support annulus. Sets
  /// method "exact" and sampling "cell averages ...".
  /// @throws InvalidInput ("grid") for another grid kind, ("points_per_axis") outside [1, 16].
  GridDensity cell_averages(const GridDensity& grid, int points_per_axis) const;

  /// Canonical-frame position density (no base transform): the boundary value analysis and the
  /// Fourier boundary correction use it.
  double canonical_position(double x, double y) const;

  static constexpr int kMaxOrientationTerms = 1 << 16;
  static constexpr int kSingularCellNodes = 8;

 private:
  double position_2r(double x, double y) const;
  double position_3r(double x, double y) const;
  /// Radii (about the base's origin) of the circles where the position density jumps or is
  /// infinite: the reach and the fold circles (3R), the two boundary circles (2R).
  std::vector<double> singular_radii() const;
  /// The annulus inner <= |x - base origin| <= outer that holds the position density's support.
  std::pair<double, double> support_radii() const;
  class JointPdf;
  CanonicalChain canonical_;
  std::vector<std::shared_ptr<const JointPdf>> pdfs_;
  ExactOptions options_;
  bool full_available_ = false;
  std::size_t position_joints_ = 0;
  std::vector<double> widths_;  // angular width of each joint density (panel placement)
  std::vector<std::complex<double>> orientation_coefficients_;  // n = 0..N of the end angle
};

}  // namespace kinerr
