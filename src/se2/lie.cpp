#include "kinerr/se2/lie.hpp"

#include <cmath>

namespace kinerr {

double half_sinc(double w) {
  const double h = 0.5 * w;
  return std::abs(h) < 1e-4 ? 1.0 - h * h / 6.0 : std::sin(h) / h;
}

Eigen::Matrix2d rotation_matrix(double a) {
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

Eigen::Matrix2d se2_exp_translation_jacobian(double omega) {
  return half_sinc(omega) * rotation_matrix(0.5 * omega);
}

SE2 se2_exp(const Eigen::Vector3d& xi) {
  const Eigen::Vector2d t = se2_exp_translation_jacobian(xi(2)) * xi.head<2>();
  return {t.x(), t.y(), xi(2)};
}

Eigen::Vector3d se2_log(const SE2& g) {
  const double w = g.theta();
  const Eigen::Vector2d v = rotation_matrix(-0.5 * w) * g.translation() / half_sinc(w);
  return {v.x(), v.y(), w};
}

Eigen::Matrix3d se2_adjoint(const SE2& g) {
  Eigen::Matrix3d ad = Eigen::Matrix3d::Identity();
  ad.block<2, 2>(0, 0) = rotation_matrix(g.theta());
  ad(0, 2) = g.y();
  ad(1, 2) = -g.x();
  return ad;
}

Eigen::Matrix3d se2_ad(const Eigen::Vector3d& xi) {
  Eigen::Matrix3d ad;
  ad << 0.0, -xi(2), xi(1), xi(2), 0.0, -xi(0), 0.0, 0.0, 0.0;
  return ad;
}

}  // namespace kinerr
