#pragma once
// A spatial serial arm (docs/conventions.md, "SE(3) arms"). Every description (DH standard,
// modified DH, product of exponentials, URDF) becomes the same chain of joints,
//
//   T_end = base * prod_k [ before_k * exp(S_k^ (offset_k + q_k + e_k)) * after_k * G_k ] * tool,
//
// with S_k = (rho, phi) the joint's unit screw in before_k's frame (revolute: |phi| = 1, rho =
// p x phi for a point p on the axis; prismatic: phi = 0, |rho| = 1), e_k the joint error (an angle
// for revolute joints, a length for prismatic ones) and G_k the link error, a right
// perturbation in the link's end frame (G = exp(xi^), xi ~ N(mean, covariance), or measured
// frames of the actual end frame in the nominal one).
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "kinerr/core/provenance.hpp"

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/line_error.hpp"
#include "kinerr/se3/group.hpp"
#include "kinerr/so3/factors.hpp"

namespace kinerr {

enum class SE3JointType { revolute, prismatic };
const char* to_string(SE3JointType type);

/// 6-D link error G of the link's end frame (right perturbation, T_actual = T_nominal G).
class SE3LinkError {
 public:
  /// G = exp(xi^), xi ~ N(mean, covariance) in (rho, phi) order. @throws InvalidInput
  /// ("link_error.covariance", "link_error.mean") unless finite, symmetric and positive
  /// semidefinite.
  static SE3LinkError normal(const Vector6d& mean, const Matrix6d& covariance);
  /// G drawn uniformly from measured frames. @throws InvalidInput ("link_error.samples") if empty
  /// or not finite.
  static SE3LinkError samples(std::vector<SE3> frames, std::string source);

  bool is_normal() const { return frames_.empty(); }
  const Vector6d& mean() const { return mean_; }
  const Matrix6d& covariance() const { return covariance_; }
  /// Lower-triangular L with L L^T = covariance (zero columns where it is singular).
  const Matrix6d& factor() const { return factor_; }
  const std::vector<SE3>& frames() const { return frames_; }
  /// True if the rotation part of G is the identity with probability 1.
  bool rotation_exact() const;
  /// One draw of G.
  SE3 sample(Rng& rng) const;
  /// Mean and covariance of xi = log(G) (the given ones for a normal; the frames' sample moments).
  Vector6d xi_mean() const;
  Matrix6d xi_covariance() const;
  Provenance describe() const;

 private:
  Vector6d mean_ = Vector6d::Zero();
  Matrix6d covariance_ = Matrix6d::Zero();
  Matrix6d factor_ = Matrix6d::Zero();
  std::vector<SE3> frames_;
  std::string source_;
};

struct SE3Joint {
  std::string name;
  SE3JointType type = SE3JointType::revolute;
  SE3 before;
  Vector6d screw = (Vector6d() << 0, 0, 0, 0, 0, 1).finished();
  SE3 after;
  double offset = 0.0;                                      ///< added to q (rad or length unit)
  double q = 0.0;                                           ///< nominal joint position
  double lower = -std::numeric_limits<double>::infinity();  ///< joint limits (read, reported)
  double upper = std::numeric_limits<double>::infinity();
  AngleErrorModelPtr angle_error;                  ///< revolute only; null: exact
  LengthErrorModelPtr length_error;                ///< prismatic only; null: exact
  std::shared_ptr<const SE3LinkError> link_error;  ///< null: exact link

  /// before * exp(S^ value) * after (no link error).
  SE3 transform(double value) const;
};

struct SE3Chain {
  SE3 base;
  std::vector<SE3Joint> joints;
  SE3 tool;
  std::string length_unit = "m";

  /// @throws InvalidInput naming the joint field for non-finite values, a screw that is not
  /// unit, an error model of the wrong kind for the joint type, or q outside the joint limits.
  void validate() const;
  /// End pose at joint positions q (one per joint), without errors. @throws InvalidInput ("q")
  /// for the wrong length.
  SE3 forward(std::span<const double> q) const;
  /// End pose at the nominal q.
  SE3 nominal() const;
  std::vector<double> nominal_q() const;
  /// Sets the nominal q. @throws InvalidInput ("q") for the wrong length or non-finite values.
  void set_q(std::span<const double> q);
  Provenance describe() const;
};

/// One DH row. Standard (Denavit-Hartenberg, as in Spong): A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha);
/// modified (Craig 1989): A_i = Rx(alpha) Tx(a) Rz(theta) Tz(d), with (a, alpha) those of the
/// previous link (Craig's a_{i-1}, alpha_{i-1}). The joint variable adds to theta (revolute) or d
/// (prismatic); theta and d of the row are the offsets.
struct DHRow {
  double a = 0.0;
  double alpha = 0.0;
  double d = 0.0;
  double theta = 0.0;
  SE3JointType type = SE3JointType::revolute;
  std::string name;
};

enum class DHConvention { standard, modified };
const char* to_string(DHConvention convention);

/// The chain of a DH table (q = 0, no errors, identity base and tool).
SE3Chain dh_chain(std::span<const DHRow> rows, DHConvention convention);

/// Product of exponentials (Lynch & Park, space form): T = exp(S_1^ q_1) ... exp(S_n^ q_n) M with
/// space-frame unit screws S_k in (rho, phi) order. @throws InvalidInput ("poe.screws[k]") for a
/// screw that is neither a unit rotation (|phi| = 1) nor a unit translation (phi = 0, |rho| = 1).
SE3Chain poe_chain(std::span<const Vector6d> screws, const SE3& home,
                   std::span<const std::string> names = {});

/// The orientation of the chain as a product of fixed and joint rotations (so3/factors.hpp):
/// base, then per joint before (fixed), exp(phi^ (offset + q + e)) (revolute), after (fixed), tool;
/// consecutive fixed rotations merged. @throws InvalidInput ("joints[k].link_error") if a link
/// error moves the orientation: its rotation is not a joint rotation, so the product would not be
/// the orientation's law.
SO3FactorList orientation_factors(const SE3Chain& chain);

}  // namespace kinerr
