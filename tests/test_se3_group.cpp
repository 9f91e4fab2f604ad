// SE(3)/SO(3) group axioms and exponential-coordinate identities on seeded random elements
// (parameterised over scales, so small, generic and near-pi rotations are all covered).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include <Eigen/LU>

#include "kinerr/core/random.hpp"
#include "kinerr/se3/group.hpp"

namespace kinerr {
namespace {

// Rounding of a few 3 x 3 products of entries <= ~3: 1e-12 leaves ~100x margin over the ~1e-14
// seen, and is far below any error that would matter (a wrong sign or factor gives O(1)).
constexpr double kTol = 1e-12;

Vector6d random_xi(Rng& rng, double rot_scale, double trans_scale) {
  Vector6d xi;
  for (int i = 0; i < 3; ++i) xi[i] = trans_scale * rng.normal();
  Eigen::Vector3d phi(rng.normal(), rng.normal(), rng.normal());
  xi.tail<3>() = rot_scale * phi.normalized();
  return xi;
}

struct Scale {
  const char* name;
  double rotation;  // angle of the random rotations
  double translation;
};

class SE3Axioms : public ::testing::TestWithParam<Scale> {
 protected:
  Rng rng{20251219};
  Vector6d xi() {
    return random_xi(rng, GetParam().rotation * (0.5 + 0.5 * rng.uniform()),
                     GetParam().translation);
  }
};

TEST_P(SE3Axioms, GroupAxioms) {
  for (int trial = 0; trial < 50; ++trial) {
    const SE3 a = se3_exp(xi()), b = se3_exp(xi()), c = se3_exp(xi());
    EXPECT_LT(max_abs_difference((a * b) * c, a * (b * c)), kTol);
    EXPECT_LT(max_abs_difference(a * SE3::identity(), a), kTol);
    EXPECT_LT(max_abs_difference(a * a.inverse(), SE3::identity()), kTol);
    EXPECT_LT(max_abs_difference(a.inverse() * a, SE3::identity()), kTol);
    EXPECT_LT((a.rotation().transpose() * a.rotation() - Eigen::Matrix3d::Identity())
                  .cwiseAbs()
                  .maxCoeff(),
              kTol);
    EXPECT_NEAR(a.rotation().determinant(), 1.0, kTol);
    // Matrix product agrees with the 4 x 4 representation.
    EXPECT_LT(((a * b).matrix() - a.matrix() * b.matrix()).cwiseAbs().maxCoeff(), kTol);
  }
}

TEST_P(SE3Axioms, ExpLogRoundTrip) {
  for (int trial = 0; trial < 50; ++trial) {
    const Vector6d x = xi();
    const SE3 g = se3_exp(x);
    const Vector6d back = se3_log(g);
    // Near pi the log is well conditioned for the pose, not for xi: compare poses there.
    EXPECT_LT(max_abs_difference(se3_exp(back), g), 1e-11);
    if (x.tail<3>().norm() < 3.0) EXPECT_LT((back - x).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_NEAR(so3_angle(g.rotation()), x.tail<3>().norm(), 1e-10);
  }
}

TEST_P(SE3Axioms, ExpMatchesMatrixSeries) {
  for (int trial = 0; trial < 20; ++trial) {
    const Vector6d x = xi();
    // Independent reference: the power series of the 4 x 4 matrix exponential, scaled and
    // squared (2^-8 brings the norm below 0.05, where 20 terms are exact to rounding).
    const Eigen::Matrix4d m = se3_hat(x) / 256.0;
    Eigen::Matrix4d term = Eigen::Matrix4d::Identity(), sum = Eigen::Matrix4d::Identity();
    for (int k = 1; k < 20; ++k) {
      term = term * m / k;
      sum += term;
    }
    for (int k = 0; k < 8; ++k) sum = sum * sum;
    EXPECT_LT((se3_exp(x).matrix() - sum).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST_P(SE3Axioms, AdjointConjugates) {
  for (int trial = 0; trial < 50; ++trial) {
    const SE3 g = se3_exp(xi());
    const Vector6d x = xi();
    EXPECT_LT(max_abs_difference(g * se3_exp(x) * g.inverse(), se3_exp(se3_adjoint(g) * x)), 1e-11);
    // Ad is a homomorphism.
    const SE3 h = se3_exp(xi());
    EXPECT_LT((se3_adjoint(g * h) - se3_adjoint(g) * se3_adjoint(h)).cwiseAbs().maxCoeff(),
              kTol * 10);
    // ad(x) y is the bracket [x^, y^].
    const Vector6d y = xi();
    const Eigen::Matrix4d bracket = se3_hat(x) * se3_hat(y) - se3_hat(y) * se3_hat(x);
    EXPECT_LT((se3_hat(se3_ad(x) * y) - bracket).cwiseAbs().maxCoeff(), kTol * 10);
  }
}

TEST_P(SE3Axioms, LeftJacobian) {
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3d phi = xi().tail<3>();
    if (phi.norm() > 3.0) continue;  // J^{-1} is singular at 2 pi; stay away from pi too
    const Eigen::Matrix3d j = so3_left_jacobian(phi);
    EXPECT_LT(
        (j * so3_left_jacobian_inverse(phi) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(),
        1e-11);
    // exp(phi + d) = exp(J d) exp(phi) + O(d^2), by central differences.
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = h * Eigen::Vector3d::Unit(k);
      const Eigen::Matrix3d lhs = so3_exp(phi + d) - so3_exp(phi - d);
      const Eigen::Matrix3d rhs = (so3_exp(j * d) - so3_exp(-j * d)) * so3_exp(phi);
      EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-11);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scales, SE3Axioms,
                         ::testing::Values(Scale{"tiny", 1e-7, 1e-3}, Scale{"small", 1e-3, 0.1},
                                           Scale{"generic", 1.5, 1.0},
                                           Scale{"near_pi", std::numbers::pi - 1e-7, 2.0},
                                           Scale{"pi", std::numbers::pi, 2.0}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(SO3Log, ExactlyPi) {
  for (const Eigen::Vector3d axis :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 1).normalized(),
        Eigen::Vector3d(1, -2, 3).normalized()}) {
    const Eigen::Matrix3d r = so3_exp(std::numbers::pi * axis);
    const Eigen::Vector3d phi = so3_log(r);
    EXPECT_NEAR(phi.norm(), std::numbers::pi, 1e-12);
    EXPECT_NEAR(std::abs(phi.normalized().dot(axis)), 1.0, 1e-12);
    EXPECT_LT((so3_exp(phi) - r).cwiseAbs().maxCoeff(), 1e-12);
  }
}

}  // namespace
}  // namespace kinerr
