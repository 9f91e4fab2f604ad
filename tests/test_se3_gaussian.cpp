// SE(3) Gaussian propagation: the Wang-Chirikjian basis sums and the Barfoot-Furgale closed form
// (two independent transcriptions of the same fourth-order expectation) agree to rounding; a
// single joint is exact at every order; and on the UR5 the covariances are compared with Monte
// Carlo over a sweep of joint error sizes (tolerances from the MC standard errors).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/quadrature.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se3/gaussian.hpp"
#include "kinerr/se3/sampling.hpp"
#include "se3_test_arms.hpp"

namespace kinerr {
namespace {

constexpr double pi = std::numbers::pi;

Matrix6d random_spd(Rng& rng, double scale) {
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a.data()[i] = rng.normal();
  return scale * a * a.transpose();
}

TEST(SE3Gaussian, WangChirikjianEqualsBarfootFurgale) {
  Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    Vector6d x;
    for (int i = 0; i < 6; ++i) x[i] = rng.normal();
    const SE3Gaussian a{se3_exp(x), random_spd(rng, 0.01)};
    const SE3Gaussian b{se3_exp(-0.5 * x), random_spd(rng, 0.01)};
    const Matrix6d wc = compose(a, b, SE3GaussianOrder::second).covariance;
    const Matrix6d bf = compose(a, b, SE3GaussianOrder::fourth).covariance;
    const Matrix6d first = compose(a, b, SE3GaussianOrder::first).covariance;
    EXPECT_LT((wc - bf).norm(), 1e-13 * wc.norm()) << "trial " << trial;
    EXPECT_GT((wc - first).norm(), 1e-4 * wc.norm());  // the correction is not empty
  }
}

TEST(SE3Gaussian, OneJointIsExactAtEveryOrder) {
  std::vector<DHRow> rows(1);
  rows[0].a = 0.4;
  rows[0].alpha = 0.7;
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  chain.base = se3_exp((Vector6d() << 0.1, 0.0, 0.2, 0.3, 0.1, -0.2).finished());
  chain.joints[0].angle_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(0.05));
  // exp(xi) = base exp(e z) base^{-1}: xi = e Ad(base) z exactly.
  const Vector6d s = se3_adjoint(chain.base) * (Vector6d() << 0, 0, 0, 0, 0, 1).finished();
  const Matrix6d expected = 0.0025 * s * s.transpose();
  for (auto order : {SE3GaussianOrder::first, SE3GaussianOrder::second, SE3GaussianOrder::fourth})
    EXPECT_LT((propagate_gaussian(chain, order).covariance - expected).norm(), 1e-15);
}

struct SweepRow {
  double sd;
  double mc_norm;
  double error[3];  // ||Sigma_order - M||_F / ||M||_F, M the MC second moment about nominal
  double noise;     // the same metric's MC noise level, ||SE||_F / ||M||_F
};

SweepRow sweep_row(double sd, std::size_t n) {
  const SE3Chain chain = kinerr::testing::ur5_test_arm(sd);
  const auto mc = monte_carlo_summary(chain, {n, 2024, 2});
  const Matrix6d m = mc.xi_covariance + mc.xi_mean * mc.xi_mean.transpose();
  SweepRow row{sd, m.norm(), {}, mc.xi_covariance_se.norm() / m.norm()};
  int k = 0;
  for (auto order : {SE3GaussianOrder::first, SE3GaussianOrder::second, SE3GaussianOrder::fourth})
    row.error[k++] = (propagate_gaussian(chain, order).covariance - m).norm() / m.norm();
  return row;
}

// The sweep of docs/accuracy.md ("SE(3) Gaussians"), at fewer samples. Small errors: every order
// within 3x the MC noise (a Frobenius norm over 36 entries: its noise is the norm of the SEs);
// large ones: the fourth-order correction is closer to MC than first order.
TEST(SE3Gaussian, SweepAgainstMonteCarlo) {
  std::printf("sd_rad  first  second  fourth  mc_noise\n");
  for (double sd : {0.0003, 0.003, 0.03, 0.1, 0.2, 0.35}) {
    const SweepRow r = sweep_row(sd, 200000);
    std::printf("%.4f  %.2e  %.2e  %.2e  %.2e\n", sd, r.error[0], r.error[1], r.error[2], r.noise);
    if (sd <= 0.003)
      for (double e : r.error) EXPECT_LT(e, 3.0 * r.noise) << "sd " << sd;
    if (sd >= 0.1) EXPECT_LT(r.error[2], r.error[0]) << "sd " << sd;
  }
}

// error_moments() against independent references. The 65536-point cdf quadrature
// (error_moments_by_quadrature(), the only path before) is accurate for smooth densities its
// panels (2 pi / 4096 = 0.088 deg) resolve: von Mises and wrapped normal at 2-10 deg, with
// offsets, equal within 1e-12 absolute (rad, rad^2; measured <= 1e-14: E e^2 = pi^2 - 2 int e F
// loses the digits of pi^2 / var). It misses narrower densities (0.005-0.01 deg: up to 6e-8
// relative, measured) and every backlash (jumps inside panels: 1e-9 relative), so there the
// references are the exact w^2 / 12 and mu, and for von Mises 2 int_0^cut t^2 f on 40 times
// finer panels (within 1e-12 relative).
TEST(SE3Gaussian, ClosedFormMomentsEqualTheQuadrature) {
  const double deg = pi / 180;
  auto shifted = [](const std::vector<AngleErrorModelPtr>& bases, std::vector<double> offsets) {
    std::vector<AngleErrorModelPtr> out = bases;
    for (const auto& b : bases)
      for (double mu : offsets) out.push_back(std::make_shared<ShiftedAngleError>(b, mu));
    return out;
  };
  const auto large = shifted({std::make_shared<VonMises>(1.0 / std::pow(2 * deg, 2)),
                              std::make_shared<VonMises>(1.0 / std::pow(10 * deg, 2)),
                              std::make_shared<WrappedNormal>(WrappedNormal::standard(5 * deg))},
                             {10 * deg});
  for (const auto& m : large) {
    const ErrorMoments fast = error_moments(*m), slow = error_moments_by_quadrature(*m);
    EXPECT_NEAR(fast.mean, slow.mean, 1e-12) << m->describe().dump();
    EXPECT_NEAR(fast.variance, slow.variance, 1e-12) << m->describe().dump();
  }
  for (double sd : {0.005, 0.01}) {
    const double kappa = 1.0 / std::pow(sd * deg, 2), cut = 2 * std::asin(std::sqrt(20.7 / kappa));
    const auto vm = std::make_shared<VonMises>(kappa);
    std::vector<double> x, w;
    composite_gauss_legendre(0.0, cut, 40 * static_cast<int>(std::ceil(cut * std::sqrt(kappa))), 16,
                             x, w);
    double second = 0;
    for (std::size_t k = 0; k < x.size(); ++k) second += 2 * w[k] * x[k] * x[k] * vm->pdf(x[k]);
    for (const auto& m : shifted({vm}, {0.01 * deg, -0.1 * deg})) {
      const ErrorMoments fast = error_moments(*m);
      const double mu = m == vm ? 0.0 : static_cast<const ShiftedAngleError&>(*m).offset();
      EXPECT_NEAR(fast.mean, mu, 1e-12 * sd * deg) << m->describe().dump();
      EXPECT_NEAR(fast.variance, second, 1e-12 * second) << m->describe().dump();
    }
  }
  for (double width : {1.0 / 60, 0.0167, 5.0, 40.0}) {
    const auto u = std::make_shared<UniformBacklash>(width * deg);
    for (const auto& m : shifted({u}, {0.02 * deg, -0.1 * deg, 10 * deg})) {
      const ErrorMoments fast = error_moments(*m);
      const double mu = m == u ? 0.0 : static_cast<const ShiftedAngleError&>(*m).offset();
      EXPECT_NEAR(fast.mean, mu, 1e-12 * width * deg);
      EXPECT_NEAR(fast.variance, std::pow(width * deg, 2) / 12, 1e-15 * std::pow(width * deg, 2));
    }
  }
  // Factors computed once give the same end pose as the chain.
  const SE3Chain chain = kinerr::testing::ur5_test_arm(0.01);
  const auto factors = gaussian_factors(chain);
  for (auto order : {SE3GaussianOrder::first, SE3GaussianOrder::fourth})
    EXPECT_EQ(propagate_gaussian(factors, order).covariance,
              propagate_gaussian(chain, order).covariance);
}

}  // namespace
}  // namespace kinerr
