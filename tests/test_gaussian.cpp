// The small-error Gaussian methods against closed forms and independent references: exp/log and
// adjoints against a Taylor-series matrix exponential, the first-order covariance against the
// arm's geometric Jacobian, the second-order covariance against the exact covariance of the
// exponential coordinates (Gauss-Hermite quadrature over the joint errors, with the test's own
// logarithm) with its order of accuracy, and the densities on grids against a closed-form planar
// normal, the orientation marginal and Monte Carlo draws of mu exp(xi).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/gaussian.hpp"
#include "kinerr/se2/resolution.hpp"
#include "test_support.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;

Eigen::Matrix3d hat(const Eigen::Vector3d& xi) {
  Eigen::Matrix3d m;
  m << 0.0, -xi(2), xi(0), xi(2), 0.0, xi(1), 0.0, 0.0, 0.0;
  return m;
}

/// exp of a 3 x 3 matrix by scaling and squaring of its Taylor series (independent of se2_exp).
Eigen::Matrix3d matrix_exp(const Eigen::Matrix3d& a) {
  int squarings = 0;
  double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.5) {
    norm *= 0.5;
    ++squarings;
  }
  const Eigen::Matrix3d scaled = a / std::pow(2.0, squarings);
  Eigen::Matrix3d sum = Eigen::Matrix3d::Identity(), term = Eigen::Matrix3d::Identity();
  for (int k = 1; k < 30; ++k) {
    term = term * scaled / k;
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = sum * sum;
  return sum;
}

/// The principal logarithm written from V^{-1} = w / (2 - 2 cos w) [[sin w, 1 - cos w],
/// [-(1 - cos w), sin w]] (not the library's half-angle form).
Eigen::Vector3d log_reference(const SE2& g) {
  const double w = g.theta();
  // w sin w / (2 - 2 cos w) cancels below |w| = 1e-3, where its series 1 - w^2/12 is exact to
  // O(w^4); w (1 - cos w) / (2 - 2 cos w) is w/2 exactly.
  const double ks =
      std::abs(w) < 1e-3 ? 1.0 - w * w / 12.0 : w * std::sin(w) / (2.0 - 2.0 * std::cos(w));
  const double kc = 0.5 * w;
  return {ks * g.x() + kc * g.y(), -kc * g.x() + ks * g.y(), w};
}

SE2 from_matrix(const Eigen::Matrix3d& m) { return SE2::from_matrix(m); }

SE2Chain arm(int links, double length, double angle, double stddev) {
  SE2Chain chain;
  auto model = std::make_shared<WrappedNormal>(WrappedNormal::standard(stddev));
  for (int i = 0; i < links; ++i) chain.links.push_back({length, angle, model});
  return chain;
}

// Analytic identities evaluated in double precision: 1e-12.
constexpr double kIdentityTolerance = 1e-12;

TEST(SE2ExpLog, ExpMatchesTheMatrixExponentialAndLogInvertsIt) {
  for (const Eigen::Vector3d xi :
       {Eigen::Vector3d(0.3, -0.7, 0.0), Eigen::Vector3d(1.2, 0.4, 2.9),
        Eigen::Vector3d(-0.5, 2.0, -1.3), Eigen::Vector3d(0.1, 0.2, 1e-7)}) {
    const SE2 g = se2_exp(xi);
    EXPECT_TRUE(kinerr::testing::MatricesNear(g.matrix(), matrix_exp(hat(xi)), kIdentityTolerance));
    EXPECT_TRUE(kinerr::testing::MatricesNear(se2_log(g), xi, kIdentityTolerance));
    EXPECT_TRUE(kinerr::testing::MatricesNear(se2_log(g), log_reference(g), kIdentityTolerance));
  }
}

TEST(SE2ExpLog, AdjointConjugatesAndAdIsTheCommutator) {
  const SE2 g(0.7, -1.1, 2.2);
  const Eigen::Vector3d xi(0.4, 0.9, -0.6), eta(-1.3, 0.2, 0.8);
  EXPECT_TRUE(kinerr::testing::MatricesNear((g * se2_exp(xi) * g.inverse()).matrix(),
                                            se2_exp(se2_adjoint(g) * xi).matrix(),
                                            kIdentityTolerance));
  const Eigen::Matrix3d commutator = hat(xi) * hat(eta) - hat(eta) * hat(xi);
  EXPECT_TRUE(kinerr::testing::MatricesNear(hat(se2_ad(xi) * eta), commutator, kIdentityTolerance));
}

TEST(AngleErrorMoments, MatchClosedForms) {
  const auto normal = angle_error_moments(WrappedNormal::standard(0.7));
  EXPECT_DOUBLE_EQ(normal.variance, 0.49);
  const auto paper = angle_error_moments(WrappedNormal::paper_eq9(0.1));
  EXPECT_NEAR(paper.variance, 0.2, 1e-15);
  // Uniform of width w: variance w^2 / 12. A kink of the cdf inside a Gauss-Legendre panel costs
  // O(h^2), h = 2 pi / 4096: measured errors 4e-9 (variance) and 1e-8 (shifted mean).
  constexpr double kKinkTolerance = 5e-8;
  const auto uniform = angle_error_moments(UniformBacklash(0.8));
  EXPECT_NEAR(uniform.mean, 0.0, kKinkTolerance);
  EXPECT_NEAR(uniform.variance, 0.64 / 12.0, kKinkTolerance);
  // A shifted model: the mean moves, the variance does not.
  const auto shifted =
      angle_error_moments(ShiftedAngleError(std::make_shared<UniformBacklash>(0.8), 0.25));
  EXPECT_NEAR(shifted.mean, 0.25, kKinkTolerance);
  EXPECT_NEAR(shifted.variance, 0.64 / 12.0, kKinkTolerance);
}

// ---------------------------------------------------------------------------------------------
TEST(GaussianPropagation, FirstOrderIsTheGeometricJacobian) {
  // Joint i turns the end frame about the joint's position p_i: in the end frame the twist is
  // (R_e^T J (p_e - p_i), 1) with J the quarter turn, so Sigma = sum_i s_i^2 a_i a_i^T.
  SE2Chain chain;
  const std::vector<double> lengths{0.8, 0.5, 0.3}, angles{0.4, -0.9, 1.3}, sds{0.01, 0.03, 0.02};
  for (int i = 0; i < 3; ++i)
    chain.links.push_back(
        {lengths[i], angles[i], std::make_shared<WrappedNormal>(WrappedNormal::standard(sds[i]))});
  chain.base = SE2(0.2, 0.1, 0.3);
  const SE2 end = chain.nominal_end_pose();
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  SE2 joint = chain.base;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector2d d = end.translation() - joint.translation();
    const Eigen::Vector2d world(-d.y(), d.x());
    const Eigen::Vector2d body = Eigen::Rotation2Dd(-end.theta()) * world;
    const Eigen::Vector3d a(body.x(), body.y(), 1.0);
    expected +=
        sds[static_cast<std::size_t>(i)] * sds[static_cast<std::size_t>(i)] * a * a.transpose();
    joint = joint * SE2::rotation(angles[static_cast<std::size_t>(i)]) *
            SE2::translation(lengths[static_cast<std::size_t>(i)], 0.0);
  }
  const SE2Gaussian g = propagate_gaussian(chain, GaussianOrder::first);
  EXPECT_TRUE(kinerr::testing::MatricesNear(g.mean.matrix(), end.matrix(), kIdentityTolerance));
  EXPECT_TRUE(kinerr::testing::MatricesNear(g.covariance, expected, kIdentityTolerance));
}

/// Covariance of log(mu^{-1} g) for normal joint errors (unwrapped), by a tensor Gauss-Hermite
/// rule with 24 nodes per joint (Golub-Welsch): exact for the analytic integrand to ~1e-15 here.
Eigen::Matrix3d exact_log_covariance(const SE2Chain& chain, double stddev) {
  constexpr int kNodes = 24;
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(kNodes, kNodes);
  for (int k = 1; k < kNodes; ++k)
    jacobi(k, k - 1) = jacobi(k - 1, k) = std::sqrt(static_cast<double>(k));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(jacobi);
  const Eigen::VectorXd x = eigen.eigenvalues();
  const Eigen::VectorXd w = eigen.eigenvectors().row(0).array().square();
  const SE2 inverse = chain.nominal_end_pose().inverse();
  const std::size_t n = chain.links.size();
  std::vector<int> index(n, 0);
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  std::vector<double> errors(n);
  while (true) {
    double weight = 1.0;
    for (std::size_t i = 0; i < n; ++i) {
      errors[i] = stddev * x(index[i]);
      weight *= w(index[i]);
    }
    const Eigen::Vector3d z = log_reference(inverse * chain.end_pose(errors));
    first += weight * z;
    second += weight * z * z.transpose();
    std::size_t i = 0;
    while (i < n && ++index[i] == kNodes) index[i++] = 0;
    if (i == n) break;
  }
  return second - first * first.transpose();
}

TEST(GaussianPropagation, SecondOrderIsAccurateToFourthOrderInTheErrors) {
  // Relative covariance errors: first order O(s^2), second order O(s^4). Halving s must divide
  // them by about 4 and 16; measured ratios 3.9 and 15.6 for this arm.
  auto relative_error = [](double s, GaussianOrder order) {
    const SE2Chain chain = arm(3, 1.0, pi / 6, s);
    const Eigen::Matrix3d exact = exact_log_covariance(chain, s);
    return kinerr::testing::relative_l2_error(propagate_gaussian(chain, order).covariance, exact);
  };
  const double first_coarse = relative_error(0.08, GaussianOrder::first);
  const double first_fine = relative_error(0.04, GaussianOrder::first);
  const double second_coarse = relative_error(0.08, GaussianOrder::second);
  const double second_fine = relative_error(0.04, GaussianOrder::second);
  EXPECT_GT(first_coarse / first_fine, 3.2);
  EXPECT_LT(first_coarse / first_fine, 4.8);
  EXPECT_GT(second_coarse / second_fine, 12.0);
  EXPECT_LT(second_coarse / second_fine, 20.0);
  EXPECT_LT(second_fine, 0.05 * first_fine);
  ::testing::Test::RecordProperty(
      "relative_errors", std::to_string(first_coarse) + " " + std::to_string(first_fine) + " " +
                             std::to_string(second_coarse) + " " + std::to_string(second_fine));
}

TEST(GaussianPropagation, DeterministicFactorsMoveTheCovarianceByTheAdjoint) {
  SE2Gaussian a;
  a.mean = SE2(0.5, 0.2, 0.3);
  a.covariance << 0.04, 0.01, 0.005, 0.01, 0.09, -0.01, 0.005, -0.01, 0.02;
  SE2Gaussian b;
  b.mean = SE2(1.0, -0.4, 0.8);
  const Eigen::Matrix3d ad = se2_adjoint(b.mean.inverse());
  for (GaussianOrder order : {GaussianOrder::first, GaussianOrder::second}) {
    const SE2Gaussian c = compose(a, b, order);
    EXPECT_TRUE(kinerr::testing::MatricesNear(c.covariance, ad * a.covariance * ad.transpose(),
                                              kIdentityTolerance));
    EXPECT_TRUE(kinerr::testing::MatricesNear(c.mean.matrix(), (a.mean * b.mean).matrix(),
                                              kIdentityTolerance));
  }
}

// ---------------------------------------------------------------------------------------------
GridDensity square_grid(double cx, double cy, double half, std::size_t count) {
  GridDensity grid;
  grid.kind = GridKind::cartesian_xy;
  const double h = 2 * half / static_cast<double>(count);
  grid.axes = {{"x", "m", cx - half + 0.5 * h, h, count},
               {"y", "m", cy - half + 0.5 * h, h, count}};
  grid.allocate();
  return grid;
}

TEST(GaussianDensity, NoOrientationSpreadGivesThePlanarNormal) {
  SE2Gaussian g;
  g.mean = SE2(0.3, -0.2, 0.7);
  g.covariance << 0.04, 0.01, 0.0, 0.01, 0.09, 0.0, 0.0, 0.0, 0.0;
  const GridDensity d = gaussian_density(g, square_grid(0.3, -0.2, 1.2, 50), 1);
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(0.7).toRotationMatrix();
  const Eigen::Matrix2d cov = r * g.covariance.block<2, 2>(0, 0) * r.transpose();
  const Eigen::Matrix2d inverse = cov.inverse();
  const double norm = 1.0 / (2 * pi * std::sqrt(cov.determinant()));
  for (std::size_t i = 0; i < 50; ++i)
    for (std::size_t j = 0; j < 50; ++j) {
      const Eigen::Vector2d t(d.axes[0].value(i) - 0.3, d.axes[1].value(j) + 0.2);
      EXPECT_TRUE(kinerr::testing::RelativelyNear(d.values[i * 50 + j],
                                                  norm * std::exp(-0.5 * t.dot(inverse * t)),
                                                  kIdentityTolerance, 1e-300));
    }
}

TEST(GaussianDensity, SmallErrorsApproachTheLinearisedPlanarNormal) {
  // For a small covariance the exponential map is nearly linear: the position density tends to
  // N(t_mu, R Sigma_vv R^T); the L1 gap is first order in the spread (curvature), so it halves
  // with it (measured ratio 2.0).
  auto gap = [](double s) {
    const SE2Gaussian g = propagate_gaussian(arm(3, 1.0, pi / 6, s), GaussianOrder::first);
    const Eigen::Matrix2d r = Eigen::Rotation2Dd(g.mean.theta()).toRotationMatrix();
    const Eigen::Matrix2d cov = r * g.covariance.block<2, 2>(0, 0) * r.transpose();
    const double half = 6.0 * std::sqrt(cov.trace());
    GridDensity planar = square_grid(g.mean.x(), g.mean.y(), half, 80);
    const GridDensity d = gaussian_density(g, planar, 0);
    const Eigen::Matrix2d inverse = cov.inverse();
    const double norm = 1.0 / (2 * pi * std::sqrt(cov.determinant()));
    for (std::size_t i = 0; i < 80; ++i)
      for (std::size_t j = 0; j < 80; ++j) {
        const Eigen::Vector2d t(planar.axes[0].value(i) - g.mean.x(),
                                planar.axes[1].value(j) - g.mean.y());
        planar.values[i * 80 + j] = norm * std::exp(-0.5 * t.dot(inverse * t));
      }
    EXPECT_NEAR(total_mass(d), 1.0, 1e-6);
    return l1_distance(d, planar);
  };
  const double coarse = gap(0.02), fine = gap(0.01);
  EXPECT_LT(fine, 0.05);
  EXPECT_GT(coarse / fine, 1.7);
  EXPECT_LT(coarse / fine, 2.3);
}

TEST(GaussianDensity, FullDensityIntegratesToTheOrientationMarginal) {
  SE2Gaussian g;
  g.mean = SE2(0.1, 0.2, -0.4);
  g.covariance << 0.02, 0.004, 0.006, 0.004, 0.03, -0.008, 0.006, -0.008, 0.09;
  GridDensity full;
  full.kind = GridKind::cartesian_xytheta;
  full.axes = {{"x", "m", -0.9 + 0.0125, 0.025, 80},
               {"y", "m", -0.8 + 0.0125, 0.025, 80},
               {"theta", "rad", -pi + pi / 48, pi / 24, 48}};
  const GridDensity d = gaussian_density(g, full, 0);
  const GridDensity o = gaussian_density(g, make_orientation_grid(48), 0);
  for (std::size_t l = 0; l < 48; ++l) {
    double sum = 0.0;
    for (std::size_t ij = 0; ij < 80 * 80; ++ij) sum += d.values[ij * 48 + l] * 0.025 * 0.025;
    // Midpoint rule over +-5 sd in x and y: error below 1e-5 of the peak.
    EXPECT_NEAR(sum, o.values[l], 1e-5 * 1.3);
  }
  EXPECT_NEAR(total_mass(d), 1.0, 1e-5);
}

TEST(GaussianDensity, PositionMarginalMatchesDrawsOfMuExpXi) {
  // Large enough errors for the exponential map to bend the density (omega sd 0.5 rad).
  SE2Gaussian g;
  g.mean = SE2(1.0, 0.5, 0.6);
  g.covariance << 0.05, 0.02, 0.03, 0.02, 0.08, 0.06, 0.03, 0.06, 0.25;
  constexpr std::size_t kCells = 30, kSub = 4;
  const double half = 1.4;
  GridDensity fine = square_grid(1.0, 0.5, half, kCells * kSub);
  fine = gaussian_density(g, fine, 0);
  std::vector<double> probability(kCells * kCells, 0.0);
  const double sub_area = fine.axes[0].step * fine.axes[1].step;
  for (std::size_t i = 0; i < kCells * kSub; ++i)
    for (std::size_t j = 0; j < kCells * kSub; ++j)
      probability[(i / kSub) * kCells + j / kSub] += fine.values[i * kCells * kSub + j] * sub_area;

  constexpr std::uint64_t kSamples = 1'000'000;
  const Eigen::Matrix3d root = g.covariance.llt().matrixL();
  GridDensity counts = square_grid(1.0, 0.5, half, kCells);
  Rng rng(77);
  std::uint64_t outside = 0;
  for (std::uint64_t s = 0; s < kSamples; ++s) {
    const Eigen::Vector3d xi = root * Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
    const SE2 pose = g.mean * from_matrix(matrix_exp(hat(xi)));
    const double fx = (pose.x() - (1.0 - half)) / counts.axes[0].step,
                 fy = (pose.y() - (0.5 - half)) / counts.axes[1].step;
    if (fx < 0 || fy < 0 || fx >= kCells || fy >= kCells) {
      ++outside;
      continue;
    }
    counts.values[static_cast<std::size_t>(fx) * kCells + static_cast<std::size_t>(fy)] += 1.0;
  }
  double chi = 0.0, dof = 0.0, pooled_expected = kSamples, pooled_observed = kSamples;
  for (std::size_t c = 0; c < probability.size(); ++c) {
    const double expected = probability[c] * kSamples;
    if (expected < 20.0) continue;
    pooled_expected -= expected;
    pooled_observed -= counts.values[c];
    chi += (counts.values[c] - expected) * (counts.values[c] - expected) / expected;
    dof += 1.0;
  }
  chi +=
      (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) / pooled_expected;
  // Upper 1e-6 quantile of chi-square (Wilson-Hilferty, z = 4.753).
  const double a = 2.0 / (9.0 * dof);
  EXPECT_LT(chi, dof * std::pow(1.0 - a + 4.753 * std::sqrt(a), 3.0)) << "dof " << dof;
  EXPECT_GT(dof, 300.0);
}

TEST(GaussianDensity, RejectsInvalidCovariance) {
  SE2Gaussian g;
  g.covariance << 1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0;
  EXPECT_THROW(gaussian_density(g, make_orientation_grid(8), 1), InvalidInput);
  g.covariance(1, 1) = std::nan("");
  EXPECT_THROW(gaussian_density(g, make_orientation_grid(8), 1), InvalidInput);
}

}  // namespace
