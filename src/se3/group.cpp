#include "kinerr/se3/group.hpp"

#include <algorithm>
#include <cmath>

namespace kinerr {

namespace {

// Below this angle the closed forms lose digits to cancellation; their Taylor series (to the
// terms shown) are exact to rounding there: the first dropped term is < a^4 / 720 ~ 1e-20.
constexpr double kSmallAngle = 1e-4;

}  // namespace

Eigen::Matrix3d so3_hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Eigen::Vector3d so3_vee(const Eigen::Matrix3d& m) {
  return 0.5 * Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1));
}

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& phi) {
  const double a2 = phi.squaredNorm();
  const double a = std::sqrt(a2);
  const Eigen::Matrix3d k = so3_hat(phi);
  double s, c;  // sin(a) / a, (1 - cos a) / a^2
  if (a < kSmallAngle) {
    s = 1.0 - a2 / 6.0;
    c = 0.5 - a2 / 24.0;
  } else {
    s = std::sin(a) / a;
    c = (1.0 - std::cos(a)) / a2;
  }
  return Eigen::Matrix3d::Identity() + s * k + c * k * k;
}

double so3_angle(const Eigen::Matrix3d& rotation) {
  const double sin_a = so3_vee(rotation).norm();
  const double cos_a = 0.5 * (rotation.trace() - 1.0);
  return std::atan2(sin_a, cos_a);
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& rotation) {
  const Eigen::Vector3d w = so3_vee(rotation);  // sin(a) * axis
  const double sin_a = w.norm();
  const double cos_a = 0.5 * (rotation.trace() - 1.0);
  const double a = std::atan2(sin_a, cos_a);
  if (a < kSmallAngle) return (1.0 + a * a / 6.0) * w;
  if (cos_a > -0.5) return (a / sin_a) * w;
  // Near pi: the symmetric part (R + R^T)/2 = cos a I + (1 - cos a) u u^T gives the axis u; the
  // skew part gives its sign.
  const Eigen::Matrix3d s =
      0.5 * (rotation + rotation.transpose()) - cos_a * Eigen::Matrix3d::Identity();
  int k = 0;
  s.diagonal().maxCoeff(&k);
  Eigen::Vector3d u = s.col(k) / std::sqrt(std::max(s(k, k), 1e-300));
  u.normalize();
  if (u.dot(w) < 0.0) u = -u;
  return a * u;
}

Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& phi) {
  const double a2 = phi.squaredNorm();
  const double a = std::sqrt(a2);
  const Eigen::Matrix3d k = so3_hat(phi);
  double b, c;  // (1 - cos a) / a^2, (a - sin a) / a^3
  if (a < kSmallAngle) {
    b = 0.5 - a2 / 24.0;
    c = 1.0 / 6.0 - a2 / 120.0;
  } else {
    b = (1.0 - std::cos(a)) / a2;
    c = (a - std::sin(a)) / (a2 * a);
  }
  return Eigen::Matrix3d::Identity() + b * k + c * k * k;
}

Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double a2 = phi.squaredNorm();
  const double a = std::sqrt(a2);
  const Eigen::Matrix3d k = so3_hat(phi);
  double c;  // (1 - (a/2) cot(a/2)) / a^2
  if (a < kSmallAngle)
    c = 1.0 / 12.0 + a2 / 720.0;
  else
    c = (1.0 - 0.5 * a * std::cos(0.5 * a) / std::sin(0.5 * a)) / a2;
  return Eigen::Matrix3d::Identity() - 0.5 * k + c * k * k;
}

SE3 SE3::rotation(const Eigen::Vector3d& axis, double angle) {
  return {so3_exp(angle * axis), Eigen::Vector3d::Zero()};
}

SE3 SE3::from_matrix(const Eigen::Matrix4d& m) {
  return {m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>()};
}

Eigen::Matrix4d SE3::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation_;
  m.topRightCorner<3, 1>() = translation_;
  return m;
}

Eigen::Matrix4d se3_hat(const Vector6d& xi) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<3, 3>() = so3_hat(xi.tail<3>());
  m.topRightCorner<3, 1>() = xi.head<3>();
  return m;
}

SE3 se3_exp(const Vector6d& xi) {
  const Eigen::Vector3d phi = xi.tail<3>();
  return {so3_exp(phi), so3_left_jacobian(phi) * xi.head<3>()};
}

Vector6d se3_log(const SE3& pose) {
  const Eigen::Vector3d phi = so3_log(pose.rotation());
  Vector6d xi;
  xi.head<3>() = so3_left_jacobian_inverse(phi) * pose.translation();
  xi.tail<3>() = phi;
  return xi;
}

Matrix6d se3_adjoint(const SE3& pose) {
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = pose.rotation();
  ad.bottomRightCorner<3, 3>() = pose.rotation();
  ad.topRightCorner<3, 3>() = so3_hat(pose.translation()) * pose.rotation();
  return ad;
}

Matrix6d se3_ad(const Vector6d& xi) {
  Matrix6d ad = Matrix6d::Zero();
  const Eigen::Matrix3d phi = so3_hat(xi.tail<3>());
  ad.topLeftCorner<3, 3>() = phi;
  ad.bottomRightCorner<3, 3>() = phi;
  ad.topRightCorner<3, 3>() = so3_hat(xi.head<3>());
  return ad;
}

double max_abs_difference(const SE3& a, const SE3& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff();
}

}  // namespace kinerr
