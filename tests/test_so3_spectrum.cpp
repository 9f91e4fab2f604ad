// The SO(3) spectrum of a chain (include/kinerr/so3/spectrum.hpp) against independent references:
// D^l of the product matrix for an exact chain (the homomorphism), the closed form of one joint
// about z, quadrature over the joint error of D^l(exp(e [u]x)) for a tilted axis (fixes the order
// of the conjugation), and a seeded Monte Carlo mean of D^l(R_end) for a 6R arm.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"
#include "kinerr/so3/spectrum.hpp"
#include "so3_test_support.hpp"
#include "test_support.hpp"

namespace {

using kinerr::SO3FactorList;
using kinerr::SO3HarmonicPlan;
using kinerr::testing::joint_factor;
using kinerr::testing::MatricesNear;

constexpr double pi = std::numbers::pi;
// Deterministic comparisons (exact chain, closed forms): ~K products of unitary matrices, each
// adding ~l eps relative rounding (test_so3_wigner's group-law tolerance) for K <= 14 factors.
constexpr double kProductTol = 1e-12;
// Quadrature of E[D^l(R_u(theta0 + e))] over a wrapped normal with s = 0.3 by 200-point
// Gauss-Legendre on [-8s, 8s]: truncation ~ exp(-32) ~ 1e-14, the rule is exact far beyond the
// integrand's bandwidth; rounding ~1e-15.
constexpr double kQuadratureTol = 1e-12;
// Monte Carlo: every real and imaginary part of E[D^l], l <= 3, within z standard errors; 2 x 84
// entries, family-wise level 1e-3 (Bonferroni): z = Phi^-1(1 - 1e-3 / (2 * 168)) = 4.5.
constexpr double kMonteCarloZ = 4.5;

TEST(So3Spectrum, ExactChainIsTheInverseRepresentationOfTheProduct) {
  SO3FactorList arm = kinerr::testing::six_r_arm(0.1);
  for (auto& f : arm) f.error.reset();
  const SO3HarmonicPlan plan(40);
  const kinerr::SO3Spectrum s = kinerr::chain_spectrum(plan, arm);
  const Eigen::Matrix3d r = kinerr::nominal_orientation(arm);
  for (int l : {0, 1, 7, 40})
    EXPECT_TRUE(MatricesNear(s.coefficient(l), plan.wigner().wigner_D(l, r).adjoint(), kProductTol))
        << "l=" << l;
}

TEST(So3Spectrum, OneJointAboutZInClosedForm) {
  // Shifted so that c_n is complex: fhat^l = diag(exp(i n theta0) conj(c_{-n})) (S3).
  auto base = std::make_shared<kinerr::WrappedNormal>(kinerr::WrappedNormal::standard(0.4));
  auto e = std::make_shared<kinerr::ShiftedAngleError>(base, 0.25);
  const double theta0 = 0.9;
  const SO3FactorList one{joint_factor(Eigen::Vector3d::UnitZ(), theta0, e)};
  const SO3HarmonicPlan plan(12);
  const kinerr::SO3Spectrum s = kinerr::chain_spectrum(plan, one);
  for (int l = 0; l <= 12; ++l) {
    Eigen::MatrixXcd expected = Eigen::MatrixXcd::Zero(2 * l + 1, 2 * l + 1);
    for (int n = -l; n <= l; ++n)
      expected(n + l, n + l) = std::polar(1.0, n * theta0) * std::conj(e->fourier_coefficient(-n));
    EXPECT_TRUE(MatricesNear(s.coefficient(l), expected, kProductTol)) << "l=" << l;
  }
}

TEST(So3Spectrum, TiltedJointMatchesQuadratureOverTheError) {
  auto base = std::make_shared<kinerr::WrappedNormal>(kinerr::WrappedNormal::standard(0.3));
  auto e = std::make_shared<kinerr::ShiftedAngleError>(base, -0.2);
  const Eigen::Vector3d u = Eigen::Vector3d(0.4, -0.7, 0.2).normalized();
  const double theta0 = -1.3;
  const SO3FactorList one{joint_factor(u, theta0, e)};
  const int band = 10;
  const SO3HarmonicPlan plan(band);
  const kinerr::SO3Spectrum s = kinerr::chain_spectrum(plan, one);
  std::vector<double> x, w;
  kinerr::gauss_legendre_rule(200, x, w);
  const double half = 8 * 0.3;
  for (int l : {1, 2, 5, 10}) {
    Eigen::MatrixXcd mean = Eigen::MatrixXcd::Zero(2 * l + 1, 2 * l + 1);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double err = -0.2 + half * x[k];  // centred on the shift
      const Eigen::Matrix3d r = Eigen::AngleAxisd(theta0 + err, u).toRotationMatrix();
      mean +=
          (half * w[k] * e->pdf(err)) * plan.wigner().wigner_D(l, Eigen::Matrix3d(r.transpose()));
    }
    EXPECT_TRUE(MatricesNear(s.coefficient(l), mean, kQuadratureTol)) << "l=" << l;
  }
}

TEST(So3Spectrum, SixJointArmMatchesMonteCarlo) {
  const SO3FactorList arm = kinerr::testing::six_r_arm(0.25);
  const int band = 3;
  const SO3HarmonicPlan plan(band);
  const kinerr::SO3Spectrum s = kinerr::chain_spectrum(plan, arm);
  constexpr int kSamples = 20000;
  kinerr::Rng rng(314159);
  std::vector<Eigen::MatrixXcd> sum(band + 1), sumsq(band + 1);
  for (int l = 0; l <= band; ++l) {
    sum[l] = Eigen::MatrixXcd::Zero(2 * l + 1, 2 * l + 1);
    sumsq[l] = sum[l];
  }
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Matrix3d r = kinerr::testing::sample_orientation(arm, rng);
    for (int l = 0; l <= band; ++l) {
      const Eigen::MatrixXcd d = plan.wigner().wigner_D(l, Eigen::Matrix3d(r.transpose()));
      sum[l] += d;
      sumsq[l] += (d.real().cwiseAbs2() + std::complex<double>(0, 1) * d.imag().cwiseAbs2());
    }
  }
  for (int l = 0; l <= band; ++l) {
    for (Eigen::Index i = 0; i < sum[l].size(); ++i) {
      const std::complex<double> mean = sum[l](i) / double(kSamples);
      const double var_re = sumsq[l](i).real() / kSamples - mean.real() * mean.real();
      const double var_im = sumsq[l](i).imag() / kSamples - mean.imag() * mean.imag();
      const double se_re = std::sqrt(std::max(var_re, 0.0) / kSamples) + 1e-15;
      const double se_im = std::sqrt(std::max(var_im, 0.0) / kSamples) + 1e-15;
      const std::complex<double> got = s.coefficient(l)(i);
      EXPECT_LE(std::abs(got.real() - mean.real()), kMonteCarloZ * se_re)
          << "l=" << l << " i=" << i;
      EXPECT_LE(std::abs(got.imag() - mean.imag()), kMonteCarloZ * se_im)
          << "l=" << l << " i=" << i;
    }
  }
}

TEST(So3Spectrum, RelativeErrorOfAnExactChainIsTheIdentity) {
  SO3FactorList arm = kinerr::testing::six_r_arm(0.1);
  for (auto& f : arm) f.error.reset();
  const SO3HarmonicPlan plan(8);
  const kinerr::SO3Spectrum s = kinerr::relative_error_spectrum(plan, arm);
  for (int l = 0; l <= 8; ++l)
    EXPECT_TRUE(MatricesNear(s.coefficient(l), Eigen::MatrixXcd::Identity(2 * l + 1, 2 * l + 1),
                             kProductTol));
}

TEST(So3Spectrum, ThreadCountDoesNotChangeTheResult) {
  const SO3FactorList arm = kinerr::testing::six_r_arm(0.2);
  const SO3HarmonicPlan plan(24);
  const kinerr::SO3Spectrum a = kinerr::chain_spectrum(plan, arm, 1);
  const kinerr::SO3Spectrum b = kinerr::chain_spectrum(plan, arm, 2);
  for (int l = 0; l <= 24; ++l) EXPECT_EQ(a.coefficient(l), b.coefficient(l));
}

TEST(So3Spectrum, RejectsBadInput) {
  EXPECT_THROW(SO3HarmonicPlan(-1), kinerr::InvalidInput);
  EXPECT_THROW(SO3HarmonicPlan(257), kinerr::InvalidInput);
  const SO3HarmonicPlan plan(2);
  SO3FactorList bad{kinerr::testing::fixed_factor(2.0 * Eigen::Matrix3d::Identity())};
  try {
    kinerr::chain_spectrum(plan, bad);
    ADD_FAILURE() << "no throw";
  } catch (const kinerr::InvalidInput& e) {
    EXPECT_EQ(e.field(), "factors[0].rotation");
  }
  SO3FactorList axis{joint_factor(Eigen::Vector3d::UnitZ(), 0.0, nullptr)};
  axis[0].axis = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(kinerr::chain_spectrum(plan, axis), kinerr::InvalidInput);
  axis[0].axis = Eigen::Vector3d::UnitZ();
  axis[0].nominal_angle = std::nan("");
  EXPECT_THROW(kinerr::chain_spectrum(plan, axis), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::SO3Spectrum::isotropic_gaussian(4, -1.0), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::SO3Spectrum({Eigen::MatrixXcd(2, 2)}), kinerr::InvalidInput);
}

}  // namespace
