#pragma once
// The UR5 test arm the SE(3) suites share: Universal Robots' published DH table (standard
// convention) at a bent pose, optionally with the same wrapped-normal error on every joint.
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/se3/chain.hpp"

namespace kinerr::testing {

inline SE3Chain ur5_test_arm() {
  constexpr double pi = std::numbers::pi;
  const double a[] = {0, -0.425, -0.39225, 0, 0, 0};
  const double d[] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double alpha[] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
  std::vector<DHRow> rows;
  for (int k = 0; k < 6; ++k)
    rows.push_back({a[k], alpha[k], d[k], 0.0, SE3JointType::revolute, ""});
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  chain.set_q(std::vector<double>{0.3, -1.2, 1.4, -0.8, 1.1, 0.4});
  return chain;
}

/// The same arm with a wrapped normal of standard deviation `sd` (rad) on every joint.
inline SE3Chain ur5_test_arm(double sd) {
  SE3Chain chain = ur5_test_arm();
  for (auto& j : chain.joints)
    j.angle_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(sd));
  return chain;
}

}  // namespace kinerr::testing
