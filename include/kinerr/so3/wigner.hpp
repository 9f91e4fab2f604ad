#pragma once
// Wigner D-matrices of SO(3) (docs/conventions.md, "SO(3) harmonic analysis", W1-W4).
//
// D^l(R), l >= 0, is (2l+1) x (2l+1), rows and columns indexed m, n = -l..l at position m + l,
// n + l. With R = R_z(alpha) R_y(beta) R_z(gamma) (ZYZ Euler angles),
//   D^l_{mn}(R) = exp(-i m alpha) d^l_{mn}(beta) exp(-i n gamma),
//   d^l_{mn}(beta) = <l m| exp(-i beta J_y) |l n>   (real),
// so that D^l(R1 R2) = D^l(R1) D^l(R2) and D^l(R^-1) = D^l(R)^H. The small-d comes from
//   d^l(beta) = Z(pi/2) Delta^l Z(beta) Delta^l^T Z(-pi/2),  Z(t) = diag(exp(-i k t)),
// with Delta^l = d^l(pi/2) from a three-term recursion in m (eq. W3), never from the factorial
// sum (which cancels catastrophically past l ~ 20).
#include <vector>

#include <Eigen/Core>

namespace kinerr {

/// ZYZ Euler angles: R = R_z(alpha) R_y(beta) R_z(gamma), beta in [0, pi].
struct EulerZYZ {
  double alpha = 0.0;
  double beta = 0.0;
  double gamma = 0.0;
};

/// R_z(alpha) R_y(beta) R_z(gamma).
Eigen::Matrix3d rotation_from_zyz(const EulerZYZ& angles);
/// ZYZ angles of a rotation matrix (beta = atan2(hypot(R02, R12), R22); at the poles
/// sin(beta) < 1e-15 the split of alpha + gamma (or alpha - gamma) puts all of it into alpha).
EulerZYZ zyz_from_rotation(const Eigen::Matrix3d& rotation);

/// The matrices Delta^l = d^l(pi/2), l = 0..max_degree, computed once (immutable afterwards, safe
/// to share across threads). Memory: sum_l (2l+1)^2 doubles (~ 8 (2L)^3/6 bytes).
class WignerDelta {
 public:
  /// @throws InvalidInput if max_degree is outside [0, 1024].
  explicit WignerDelta(int max_degree);
  int max_degree() const { return static_cast<int>(delta_.size()) - 1; }
  /// Delta^l, entry (m + l, n + l) = d^l_{mn}(pi/2).
  const Eigen::MatrixXd& delta(int l) const { return delta_[static_cast<std::size_t>(l)]; }
  /// d^l(beta) for l <= max_degree (W2), entry (m + l, n + l).
  Eigen::MatrixXd small_d(int l, double beta) const;
  /// D^l(R) for l <= max_degree (W1), entry (m + l, n + l).
  Eigen::MatrixXcd wigner_D(int l, const Eigen::Matrix3d& rotation) const;
  /// The same from Euler angles.
  Eigen::MatrixXcd wigner_D(int l, const EulerZYZ& angles) const;

 private:
  std::vector<Eigen::MatrixXd> delta_;
};

}  // namespace kinerr
