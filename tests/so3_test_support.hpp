#pragma once
// Shared by the tests/test_so3_*.cpp: an independent sampler of an SO3FactorList (products of
// exp(angle [axis]x) by Eigen's AngleAxis, no Wigner-D or spectrum code) and a 6R test arm.
#include <Eigen/Geometry>
#include <memory>
#include <numbers>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/so3/factors.hpp"

namespace kinerr::testing {

inline Eigen::Matrix3d sample_orientation(const SO3FactorList& factors, Rng& rng) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (const SO3Factor& f : factors) {
    if (f.kind == SO3Factor::Kind::fixed) {
      r = r * f.rotation;
    } else {
      const double angle = f.nominal_angle + (f.error ? f.error->sample(rng) : 0.0);
      r = r * Eigen::AngleAxisd(angle, f.axis).toRotationMatrix();
    }
  }
  return r;
}

inline SO3Factor fixed_factor(const Eigen::Matrix3d& rotation) {
  SO3Factor f;
  f.rotation = rotation;
  return f;
}

inline SO3Factor joint_factor(const Eigen::Vector3d& axis, double nominal, AngleErrorModelPtr e) {
  SO3Factor f;
  f.kind = SO3Factor::Kind::joint;
  f.axis = axis.normalized();
  f.nominal_angle = nominal;
  f.error = std::move(e);
  return f;
}

inline Eigen::Matrix3d rot_x(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

/// A UR5-like 6R orientation chain (DH twists pi/2, 0, 0, pi/2, -pi/2, 0) with a base and tool
/// rotation, joints about z with wrapped-normal errors of `stddev` (every third one shifted, so
/// that some coefficients are complex), and one joint about a tilted axis.
inline SO3FactorList six_r_arm(double stddev) {
  const double pi = std::numbers::pi;
  const double twist[6] = {pi / 2, 0.0, 0.0, pi / 2, -pi / 2, 0.0};
  const double q[6] = {0.3, -1.1, 0.8, 2.0, -0.6, 1.4};
  SO3FactorList list;
  list.push_back(fixed_factor(
      Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix()));
  for (int i = 0; i < 6; ++i) {
    AngleErrorModelPtr e = std::make_shared<WrappedNormal>(WrappedNormal::standard(stddev));
    if (i % 3 == 1) e = std::make_shared<ShiftedAngleError>(e, 0.5 * stddev);
    const Eigen::Vector3d axis =
        (i == 4) ? Eigen::Vector3d(0.3, -0.2, 1.0) : Eigen::Vector3d::UnitZ();
    list.push_back(joint_factor(axis, q[i], e));
    list.push_back(fixed_factor(rot_x(twist[i])));
  }
  list.push_back(fixed_factor(
      Eigen::AngleAxisd(-0.4, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix()));
  return list;
}

}  // namespace kinerr::testing
