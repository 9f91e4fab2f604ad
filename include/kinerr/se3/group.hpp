#pragma once
// The rotation group SO(3) and the rigid-motion group SE(3), with their exponential coordinates
// (docs/conventions.md, "SE(3)"). Conventions, decided here once:
//   - exponential coordinates xi = (rho, phi) in R^6: translation part first, rotation second
//     (Barfoot & Furgale 2014, T-RO 30(3), sec. II);
//   - xi^ = [[phi^, rho], [0, 0]],  exp(xi^) = [[C, J(phi) rho], [0, 1]], C = exp(phi^);
//   - Ad(T) = [[C, t^ C], [0, C]], so that T exp(xi^) T^{-1} = exp((Ad(T) xi)^);
//   - ad(xi) = [[phi^, rho^], [0, phi^]] (Barfoot's curly hat), [xi^, eta^] = (ad(xi) eta)^;
//   - a random pose with a Gaussian error is perturbed on the LEFT: T = exp(xi^) T_mean.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace kinerr {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// v^: the skew matrix with v^ w = v x w.
Eigen::Matrix3d so3_hat(const Eigen::Vector3d& v);
/// Inverse of so3_hat() on the skew part of m: ((m - m^T) / 2)^vee.
Eigen::Vector3d so3_vee(const Eigen::Matrix3d& m);
/// Rodrigues: exp(phi^) = I + sin(a)/a phi^ + (1 - cos a)/a^2 (phi^)^2, a = |phi|.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi);
/// Principal logarithm, |phi| in [0, pi]; accurate near 0 and near pi (where the axis sign is
/// taken from the skew part; at exactly pi either sign is returned).
Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation);
/// Rotation angle of R in [0, pi], atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2).
double so3_angle(const Eigen::Matrix3d& rotation);
/// Left Jacobian J(phi) = sum_k (phi^)^k / (k + 1)!.
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi);
/// J(phi)^{-1}.
Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& phi);

/// A rigid motion x -> R x + t.
class SE3 {
 public:
  SE3() = default;
  SE3(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation)
      : rotation_(rotation), translation_(translation) {}
  static SE3 identity() { return {}; }
  /// Pure rotation exp(angle axis^) (axis need not be unit: its norm scales the angle).
  static SE3 rotation(const Eigen::Vector3d& axis, double angle);
  static SE3 translation(const Eigen::Vector3d& t) { return {Eigen::Matrix3d::Identity(), t}; }
  /// From a homogeneous 4 x 4 matrix (bottom row ignored).
  static SE3 from_matrix(const Eigen::Matrix4d& m);

  const Eigen::Matrix3d& rotation() const { return rotation_; }
  const Eigen::Vector3d& translation() const { return translation_; }
  Eigen::Matrix4d matrix() const;

  SE3 operator*(const SE3& other) const {
    return {rotation_ * other.rotation_, rotation_ * other.translation_ + translation_};
  }
  Eigen::Vector3d operator*(const Eigen::Vector3d& point) const {
    return rotation_ * point + translation_;
  }
  SE3 inverse() const {
    const Eigen::Matrix3d rt = rotation_.transpose();
    return {rt, -(rt * translation_)};
  }

 private:
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation_ = Eigen::Vector3d::Zero();
};

/// xi^ as a 4 x 4 matrix.
Eigen::Matrix4d se3_hat(const Vector6d& xi);
/// exp(xi^) in closed form.
SE3 se3_exp(const Vector6d& xi);
/// Principal logarithm: phi = so3_log(C), rho = J(phi)^{-1} t.
Vector6d se3_log(const SE3& pose);
/// Ad(T), 6 x 6 on (rho, phi).
Matrix6d se3_adjoint(const SE3& pose);
/// ad(xi), 6 x 6 on (rho, phi).
Matrix6d se3_ad(const Vector6d& xi);
/// Largest absolute entry difference of the two 4 x 4 matrices.
double max_abs_difference(const SE3& a, const SE3& b);

}  // namespace kinerr
