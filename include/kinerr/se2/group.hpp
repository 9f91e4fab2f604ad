#pragma once
// Elements of the planar motion group SE(2) (paper section 2.1, eq. 1).
#include <Eigen/Core>
#include <cmath>
#include <numbers>

#include "kinerr/circle/angle.hpp"

namespace kinerr {

/// g = (x, y, theta): rotation by theta followed by translation (x, y), i.e. the homogeneous
/// matrix [[cos t, -sin t, x], [sin t, cos t, y], [0, 0, 1]] (eq. 1 with x = r cos(phi),
/// y = r sin(phi)). Group law (a, A)(b, B) = (a + A b, A B). theta is kept in [-pi, pi).
class SE2 {
 public:
  SE2() = default;
  SE2(double x, double y, double theta) : x_(x), y_(y), theta_(wrap_angle(theta)) {}

  static SE2 identity() { return {}; }
  /// Translation (r cos phi, r sin phi) with orientation theta (eq. 1's polar parameters).
  static SE2 from_polar(double r, double phi, double theta) {
    return {r * std::cos(phi), r * std::sin(phi), theta};
  }
  static SE2 rotation(double theta) { return {0.0, 0.0, theta}; }
  static SE2 translation(double x, double y) { return {x, y, 0.0}; }
  /// Inverse of matrix(); throws nothing, the bottom row is ignored.
  static SE2 from_matrix(const Eigen::Matrix3d& m) {
    return {m(0, 2), m(1, 2), std::atan2(m(1, 0), m(0, 0))};
  }

  double x() const { return x_; }
  double y() const { return y_; }
  double theta() const { return theta_; }
  /// Polar radius r = |(x, y)| of eq. 1.
  double r() const { return std::hypot(x_, y_); }
  /// Polar angle phi of the translation, in [-pi, pi]; 0 at the origin.
  double phi() const { return std::atan2(y_, x_); }
  Eigen::Vector2d translation() const { return {x_, y_}; }

  /// Group law: (a, A)(b, B) = (a + A b, A B).
  SE2 operator*(const SE2& other) const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    return {x_ + c * other.x_ - s * other.y_, y_ + s * other.x_ + c * other.y_,
            theta_ + other.theta_};
  }
  SE2& operator*=(const SE2& other) { return *this = *this * other; }
  /// g^{-1} = (-A^T a, A^T).
  SE2 inverse() const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    return {-(c * x_ + s * y_), s * x_ - c * y_, -theta_};
  }
  /// Action on a point: A q + a.
  Eigen::Vector2d act(const Eigen::Vector2d& q) const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    return {x_ + c * q.x() - s * q.y(), y_ + s * q.x() + c * q.y()};
  }
  /// Homogeneous 3x3 matrix of eq. 1.
  Eigen::Matrix3d matrix() const {
    const double c = std::cos(theta_), s = std::sin(theta_);
    Eigen::Matrix3d m;
    m << c, -s, x_, s, c, y_, 0.0, 0.0, 1.0;
    return m;
  }

 private:
  double x_ = 0.0;
  double y_ = 0.0;
  double theta_ = 0.0;
};

}  // namespace kinerr
