// SE(3) Monte Carlo: exact poses without errors, thread-count invariance, and sample moments
// against closed forms (E e^{i e} = c_1 of each joint family, the uniform length variance w^2/12,
// a link error's own covariance), with tolerances from the standard error.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/se3/chain.hpp"
#include "kinerr/se3/sampling.hpp"
#include "se3_test_arms.hpp"

namespace kinerr {
namespace {

// Family-wise bound for the handful of moment checks per test (Bonferroni over <= 40
// comparisons at two-sided 1e-4: z = 4.4; we take 4.5).
constexpr double kZ = 4.5;

TEST(SE3Sampling, WithoutErrorsEverySampleIsTheNominalPose) {
  SE3Chain chain = kinerr::testing::ur5_test_arm();
  chain.base = se3_exp((Vector6d() << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6).finished());
  chain.tool = SE3::translation(Eigen::Vector3d(0, 0, 0.15));
  // A prismatic joint and an off-origin PoE-style screw exercise the frame changes.
  SE3Joint extra;
  extra.type = SE3JointType::prismatic;
  extra.screw << 0.6, 0.0, 0.8, 0, 0, 0;
  extra.q = 0.2;
  chain.joints.push_back(extra);
  SE3Joint offset_axis;
  offset_axis.screw << Eigen::Vector3d(0.1, 0.2, 0.0).cross(Eigen::Vector3d(0, 0.6, 0.8)), 0, 0.6,
      0.8;
  offset_axis.q = 0.7;
  chain.joints.push_back(offset_axis);
  const SE3 nominal = chain.nominal();
  const SE3SamplingPlan plan(chain);
  double worst = 0.0;
  plan.sample({5000, 7, 1}, [&](const SE3PoseBlock& b) {
    for (std::size_t i = 0; i < b.count; ++i)
      worst = std::max(worst, max_abs_difference(b.pose(i), nominal));
  });
  EXPECT_LT(worst, 1e-13);  // the polynomial sin/cos: < 1e-15 per joint
}

TEST(SE3Sampling, BitIdenticalForAnyThreadCount) {
  SE3Chain chain = kinerr::testing::ur5_test_arm();
  for (auto& j : chain.joints) j.angle_error = std::make_shared<VonMises>(400.0);
  const SE3SamplingPlan plan(chain);
  const std::size_t n = 20000;
  auto run = [&](int threads) {
    std::vector<double> out(12 * n);
    plan.sample({n, 99, threads}, [&](const SE3PoseBlock& b) {
      for (std::size_t i = 0; i < b.count; ++i) {
        for (int k = 0; k < 9; ++k) out[12 * (b.first + i) + k] = b.r[k][i];
        for (int k = 0; k < 3; ++k) out[12 * (b.first + i) + 9 + k] = b.t[k][i];
      }
    });
    return out;
  };
  const auto one = run(1);
  EXPECT_EQ(one, run(2));
  EXPECT_EQ(one, run(3));
  const auto s1 = monte_carlo_summary(chain, {n, 99, 1});
  const auto s2 = monte_carlo_summary(chain, {n, 99, 2});
  EXPECT_EQ(s1.xi_covariance, s2.xi_covariance);
  EXPECT_EQ(s1.position_mean, s2.position_mean);
}

TEST(SE3Sampling, OneJointMeanIsTheFirstFourierCoefficient) {
  // A point at radius r on a joint turning about z: E x + i E y = r e^{i q} c_1.
  const double r = 0.5, q = 0.4;
  const std::vector<AngleErrorModelPtr> models = {
      std::make_shared<WrappedNormal>(WrappedNormal::standard(0.6)),
      std::make_shared<VonMises>(3.0), std::make_shared<UniformBacklash>(1.0),
      std::make_shared<WrappedCauchy>(WrappedCauchy::from_rho(0.7)),
      std::make_shared<ShiftedAngleError>(std::make_shared<VonMises>(10.0), 0.3)};
  for (const auto& model : models) {
    std::vector<DHRow> rows(1);
    rows[0].a = r;
    SE3Chain chain = dh_chain(rows, DHConvention::standard);
    chain.joints[0].q = q;
    chain.joints[0].angle_error = model;
    const std::size_t n = 200000;
    const auto s = monte_carlo_summary(chain, {n, 5, 2});
    const std::complex<double> expected = r * std::polar(1.0, q) * model->fourier_coefficient(1);
    const double se_x = std::sqrt(s.position_covariance(0, 0) / n);
    const double se_y = std::sqrt(s.position_covariance(1, 1) / n);
    EXPECT_NEAR(s.position_mean.x(), expected.real(), kZ * se_x) << model->describe().dump();
    EXPECT_NEAR(s.position_mean.y(), expected.imag(), kZ * se_y) << model->describe().dump();
    EXPECT_NEAR(s.position_mean.z(), 0.0, 1e-15);
  }
}

TEST(SE3Sampling, SobolReplicatesAgreeWithTheClosedFormAndBeatMonteCarlo) {
  // The one-joint mean of the test above, by randomised QMC: 16 scrambles of 8192 points.
  const double r = 0.5, q = 0.4;
  for (const AngleErrorModelPtr& model :
       {AngleErrorModelPtr(std::make_shared<WrappedNormal>(WrappedNormal::standard(0.6))),
        AngleErrorModelPtr(std::make_shared<UniformBacklash>(1.0))}) {
    std::vector<DHRow> rows(2);
    rows[0].a = r;
    rows[1].a = 0.2;
    SE3Chain chain = dh_chain(rows, DHConvention::standard);
    chain.joints[0].q = q;
    chain.joints[0].angle_error = model;
    SE3SamplingOptions o{8192, 3, 2};
    o.points = SE3SamplingOptions::Points::sobol;
    o.replicates = 16;
    const auto s = monte_carlo_summary(chain, o);
    const std::complex<double> c1 = std::polar(1.0, q) * model->fourier_coefficient(1);
    // The second link is exact: its tip adds 0.2 e^{i (q + e)} to the first's r e^{i (q + e)}.
    const std::complex<double> expected = (r + 0.2) * c1;
    // t_15 at family-wise 1e-4 over these 4 comparisons: 5.2.
    EXPECT_NEAR(s.position_mean.x(), expected.real(), 5.2 * s.position_mean_se.x());
    EXPECT_NEAR(s.position_mean.y(), expected.imag(), 5.2 * s.position_mean_se.y());
    // Plain Monte Carlo at the same 131072 samples: SE = sd / sqrt(n); RQMC is far below.
    const double mc_se = std::sqrt(s.position_covariance(0, 0) / 131072.0);
    EXPECT_LT(s.position_mean_se.x(), 0.05 * mc_se);
    // Thread-count invariance holds for Sobol' points too.
    o.threads = 1;
    EXPECT_EQ(monte_carlo_summary(chain, o).position_mean, s.position_mean);
  }
}

TEST(SE3Sampling, PrismaticUniformVarianceAndLinkCovariance) {
  std::vector<DHRow> rows(1);
  rows[0].type = SE3JointType::prismatic;
  rows[0].d = 0.3;
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  const double w = 0.01;
  chain.joints[0].length_error = std::make_shared<UniformLengthError>(w);
  Matrix6d cov = Matrix6d::Zero();
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Random();
  cov = 1e-4 * a * a.transpose();
  cov.topLeftCorner<3, 3>().setZero();  // rotation-only link error, so z variance stays w^2/12
  cov.topRightCorner<3, 3>().setZero();
  cov.bottomLeftCorner<3, 3>().setZero();
  chain.joints[0].link_error =
      std::make_shared<SE3LinkError>(SE3LinkError::normal(Vector6d::Zero(), cov));
  const std::size_t n = 200000;
  const auto s = monte_carlo_summary(chain, {n, 11, 2});
  // z = 0.3 + delta: var w^2/12, se of a variance sqrt((m4 - s^4)/n), m4 = w^4/80.
  const double var = w * w / 12.0;
  EXPECT_NEAR(s.position_covariance(2, 2), var,
              kZ * std::sqrt((std::pow(w, 4) / 80.0 - var * var) / n));
  EXPECT_NEAR(s.position_mean.z(), 0.3, kZ * std::sqrt(var / n));
  // The rotation block of xi is the link error's phi (the joint only translates).
  for (int i = 3; i < 6; ++i)
    for (int j = 3; j < 6; ++j)
      EXPECT_NEAR(s.xi_covariance(i, j), cov(i, j), kZ * s.xi_covariance_se(i, j) + 1e-12)
          << i << "," << j;
}

}  // namespace
}  // namespace kinerr
