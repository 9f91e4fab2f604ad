// Marginals of an SO(3) spectrum (include/kinerr/so3/marginals.hpp) against closed forms: one
// joint (the circle density on its subgroup), two joints about one axis (the circle convolution,
// a wrapped normal of summed variance), joints about x, y, z (roll, pitch, yaw equal the joint
// error), the isotropic Gaussian IGSO(3) (character series written here and its small-epsilon
// Maxwell limit), and the grid synthesis against the pointwise Wigner-D sum.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"
#include "kinerr/so3/marginals.hpp"
#include "so3_test_support.hpp"
#include "test_support.hpp"

namespace {

using kinerr::SO3FactorList;
using kinerr::SO3HarmonicPlan;
using kinerr::WrappedNormal;
using kinerr::testing::fixed_factor;
using kinerr::testing::joint_factor;

constexpr double pi = std::numbers::pi;
// Closed forms vs series at L = 64 with joint stddev >= 0.3: the truncated terms are below
// exp(-64^2 0.09 / 2) ~ 1e-80; what remains is the rounding of ~65 terms of size <= 2l+1 in
// the traces: ~1e-13 absolute on densities of size O(1).
constexpr double kSeriesTol = 1e-11;
// Roll/pitch/yaw of a ZYX joint triple: the density has a 1/cos(pitch) singularity at the poles
// pitch = +-pi/2 with weight phi_2(pi/2) = 4e-9 (s2 = 0.25), which the band-limited series cannot
// represent; errors of that size remain (measured 8e-10). Tolerance 1e-8.
constexpr double kPoleTol = 1e-8;
// IGSO(3) vs its small-epsilon limit (a normal on so(3), |v| Maxwell-distributed): the density
// ratio is 1 + O(epsilon) for omega = O(sqrt(epsilon)); at epsilon = 4e-3 the measured maximum
// relative deviation of the probability is ~2e-3, so 5 epsilon.
constexpr double kIgsoLimitTol = 5 * 4e-3;
// Grid synthesis (three matrix products of the Euler-angle series) vs the pointwise sum of
// (2l+1) tr(fhat D(R)): both exact in exact arithmetic; rounding ~1e-13 relative to max f.
constexpr double kGridTol = 1e-11;

std::shared_ptr<WrappedNormal> normal(double s) {
  return std::make_shared<WrappedNormal>(WrappedNormal::standard(s));
}

TEST(So3Marginals, OneTiltedJointIsTheCircleDensity) {
  const double s = 0.3;
  const Eigen::Vector3d u = Eigen::Vector3d(1.0, 2.0, -0.5).normalized();
  const SO3FactorList one{fixed_factor(kinerr::testing::rot_x(0.7)),
                          joint_factor(u, 1.2, normal(s)),
                          fixed_factor(kinerr::testing::rot_x(-0.3))};
  const SO3HarmonicPlan plan(64);
  const kinerr::SO3Spectrum e = kinerr::relative_error_spectrum(plan, one);
  const WrappedNormal wn = WrappedNormal::standard(s);
  for (double omega : {0.05, 0.3, 0.9, 2.0, 3.1}) {
    // E is conjugate to R_u(e): angle |e|, density 2 phi(omega) on [0, pi].
    EXPECT_NEAR(kinerr::angle_error_density(e, omega), 2 * wn.pdf(omega), kSeriesTol);
    EXPECT_NEAR(kinerr::probability_angle_below(e, omega), wn.cdf(omega) - wn.cdf(-omega),
                kSeriesTol);
  }
  EXPECT_NEAR(kinerr::probability_angle_below(e, pi), 1.0, kSeriesTol);
}

TEST(So3Marginals, TwoJointsAboutOneAxisConvolveOnTheCircle) {
  const Eigen::Vector3d u = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  const Eigen::Matrix3d about_u = Eigen::AngleAxisd(0.8, u).toRotationMatrix();
  const SO3FactorList two{joint_factor(u, 0.4, normal(0.3)), fixed_factor(about_u),
                          joint_factor(u, -1.0, normal(0.4))};
  const SO3HarmonicPlan plan(64);
  const kinerr::SO3Spectrum e = kinerr::relative_error_spectrum(plan, two);
  const WrappedNormal sum = WrappedNormal::standard(0.5);  // sqrt(0.3^2 + 0.4^2)
  for (double omega : {0.1, 0.5, 1.5, 2.5}) {
    EXPECT_NEAR(kinerr::angle_error_density(e, omega), 2 * sum.pdf(omega), kSeriesTol);
    EXPECT_NEAR(kinerr::probability_angle_below(e, omega), sum.cdf(omega) - sum.cdf(-omega),
                kSeriesTol);
  }
}

TEST(So3Marginals, RollPitchYawOfAZyxJointTriple) {
  // E = R_z(e3) R_y(e2) R_x(e1), independent wrapped normals: yaw e3, pitch e2, roll e1 while
  // |e2| <= pi/2; otherwise (q = P(|e2| > pi/2)) yaw and roll shift by pi and pitch is pi - e2.
  // A smooth density on SO(3), so its spectrum decays and L = 64 is converged.
  const SO3HarmonicPlan plan(64);
  const double s1 = 0.3, s2 = 0.25, s3 = 0.35;
  // Nominal angles 0: with others, R_nom^-1 R_end is not R_z(e3) R_y(e2) R_x(e1).
  const SO3FactorList zyx{joint_factor(Eigen::Vector3d::UnitZ(), 0.0, normal(s3)),
                          joint_factor(Eigen::Vector3d::UnitY(), 0.0, normal(s2)),
                          joint_factor(Eigen::Vector3d::UnitX(), 0.0, normal(s1))};
  const kinerr::RPYMarginals m =
      kinerr::rpy_marginals(plan, kinerr::relative_error_spectrum(plan, zyx));
  const WrappedNormal w1 = WrappedNormal::standard(s1), w2 = WrappedNormal::standard(s2),
                      w3 = WrappedNormal::standard(s3);
  const double q = 1.0 - (w2.cdf(pi / 2) - w2.cdf(-pi / 2));
  // cdf on [-pi, pi) of wrap(e + pi), e ~ w.
  const auto shifted_cdf = [](const WrappedNormal& w, double a) {
    return w.cdf(std::min(pi - 1e-15, a + pi)) - w.cdf(0.0) + w.cdf(a - pi);
  };
  for (double a : {-2.5, -0.4, 0.0, 0.2, 1.0, 3.0}) {
    EXPECT_NEAR(m.yaw.density(a), (1 - q) * w3.pdf(a) + q * w3.pdf(a + pi), kPoleTol) << a;
    EXPECT_NEAR(m.roll.density(a), (1 - q) * w1.pdf(a) + q * w1.pdf(a + pi), kPoleTol) << a;
    EXPECT_NEAR(m.yaw.probability(-pi, a), (1 - q) * w3.cdf(a) + q * shifted_cdf(w3, a), kPoleTol)
        << a;
    EXPECT_NEAR(m.roll.probability(a / 2, a / 2 + 0.1),
                (1 - q) * (w1.cdf(a / 2 + 0.1) - w1.cdf(a / 2)) +
                    q * (shifted_cdf(w1, a / 2 + 0.1) - shifted_cdf(w1, a / 2)),
                kPoleTol)
        << a;
  }
  for (double t : {-1.5, -0.7, 0.0, 0.3, 1.2, 1.55}) {
    EXPECT_NEAR(m.pitch.density(t), w2.pdf(t) + w2.pdf(pi - t), kPoleTol) << t;
    // pitch < t: e2 in [-pi/2, t), or e2 > pi/2 with pi - e2 < t, or e2 < -pi/2 with -pi - e2 < t.
    const double expected = (w2.cdf(t) - w2.cdf(-pi / 2)) +
                            (1.0 - w2.cdf(std::max(pi / 2, pi - t))) +
                            std::max(0.0, w2.cdf(-pi / 2) - w2.cdf(std::max(-pi, -pi - t)));
    EXPECT_NEAR(m.pitch.probability(-pi / 2, t), expected, kPoleTol) << t;
  }
  EXPECT_NEAR(m.pitch.probability(-pi / 2, pi / 2), 1.0, kSeriesTol);
  EXPECT_NEAR(m.yaw.probability(-pi, pi), 1.0, kSeriesTol);
  EXPECT_NEAR(m.roll.probability(-pi, pi), 1.0, kSeriesTol);
  EXPECT_THROW(m.yaw.density(4.0), kinerr::InvalidInput);
  EXPECT_THROW(m.pitch.probability(0.5, 0.2), kinerr::InvalidInput);
}

// IGSO(3) angle density by its character series, with chi_l = sin((2l+1)w/2) / sin(w/2).
double igso3_angle_density(double epsilon, int band, double omega) {
  double f = 0.0;
  for (int l = 0; l <= band; ++l)
    f += (2 * l + 1) * std::exp(-0.5 * l * (l + 1) * epsilon) * std::sin((2 * l + 1) * omega / 2) /
         std::sin(omega / 2);
  return f * (1 - std::cos(omega)) / pi;
}

TEST(So3Marginals, IsotropicGaussianSeriesAndItsSmallEpsilonLimit) {
  const int band = 128;
  const double epsilon = 4e-3;
  const kinerr::SO3Spectrum s = kinerr::SO3Spectrum::isotropic_gaussian(band, epsilon);
  for (double omega : {0.01, 0.05, 0.1, 0.2, 0.4})
    EXPECT_TRUE(kinerr::testing::RelativelyNear(kinerr::angle_error_density(s, omega),
                                                igso3_angle_density(epsilon, band, omega),
                                                kSeriesTol, 1.0));
  // P(omega < delta) vs Gauss-Legendre quadrature of the density, and vs the Maxwell law of |v|,
  // v ~ N(0, epsilon I_3): P = erf(x / sqrt 2) - sqrt(2/pi) x exp(-x^2/2), x = delta/sqrt(eps).
  std::vector<double> nodes, weights;
  kinerr::gauss_legendre_rule(200, nodes, weights);
  for (double delta : {0.05, 0.1, 0.15, 0.25}) {
    double quad = 0.0;
    for (std::size_t k = 0; k < nodes.size(); ++k)
      quad += weights[k] * delta / 2 * kinerr::angle_error_density(s, delta / 2 * (nodes[k] + 1));
    const double p = kinerr::probability_angle_below(s, delta);
    EXPECT_NEAR(p, quad, kSeriesTol);
    const double x = delta / std::sqrt(epsilon);
    const double maxwell =
        std::erf(x / std::sqrt(2.0)) - std::sqrt(2 / pi) * x * std::exp(-x * x / 2);
    EXPECT_NEAR(p, maxwell, kIgsoLimitTol) << delta;
  }
}

TEST(So3Marginals, GridSynthesisMatchesThePointwiseSum) {
  const SO3FactorList arm = kinerr::testing::six_r_arm(0.3);
  const SO3HarmonicPlan plan(16);
  const kinerr::SO3Spectrum e = kinerr::relative_error_spectrum(plan, arm);
  const kinerr::SO3GridDensity g = kinerr::density_on_grid(plan, e, {34, 17, 33});
  double total = 0.0, fmax = 0.0;
  for (int i = 0; i < 34; ++i)
    for (int k = 0; k < 17; ++k)
      for (int j = 0; j < 33; ++j) {
        total += g.weight[k] * g.value(i, k, j);
        fmax = std::max(fmax, std::abs(g.value(i, k, j)));
      }
  EXPECT_NEAR(total, 1.0, kGridTol);  // exact quadrature of the l = 0 term
  for (auto [i, k, j] : {std::array<int, 3>{0, 0, 0}, {3, 8, 30}, {33, 16, 5}, {17, 4, 12}}) {
    const Eigen::Matrix3d r = kinerr::rotation_from_zyz({g.alpha[i], g.beta[k], g.gamma[j]});
    EXPECT_NEAR(g.value(i, k, j), kinerr::density_at(plan, e, r), kGridTol * fmax);
  }
  // Isotropic: the grid value is the class function of the point's rotation angle.
  const kinerr::SO3Spectrum iso = kinerr::SO3Spectrum::isotropic_gaussian(16, 0.2);
  const kinerr::SO3GridDensity gi = kinerr::density_on_grid(plan, iso, {8, 9, 7});
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 9; ++k)
      for (int j = 0; j < 7; ++j) {
        const Eigen::AngleAxisd aa(
            kinerr::rotation_from_zyz({gi.alpha[i], gi.beta[k], gi.gamma[j]}));
        const double w = aa.angle();
        const double expected = igso3_angle_density(0.2, 16, w) * pi / (1 - std::cos(w));
        EXPECT_NEAR(gi.value(i, k, j), expected, kGridTol * expected + 1e-12);
      }
}

TEST(So3Marginals, UniformAxisDensityAndBadInput) {
  // The uniform density (fhat^0 = 1, nothing else) and IGSO(3): isotropic, so every equal-area
  // cell gets exactly 1 (up to rounding).
  const SO3HarmonicPlan plan(12);
  std::vector<Eigen::MatrixXcd> c{Eigen::MatrixXcd::Ones(1, 1)};
  const kinerr::SO3Spectrum uniform(c);
  for (const auto& s : {uniform, kinerr::SO3Spectrum::isotropic_gaussian(12, 0.3)}) {
    const kinerr::AxisDensity a = kinerr::axis_density(plan, s, {12, 6});
    for (double v : a.values) EXPECT_NEAR(v, 1.0, kGridTol);
  }
  EXPECT_THROW(kinerr::density_on_grid(plan, uniform, {0, 4, 4}), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::axis_density(plan, uniform, {12, 0}), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::angle_error_density(uniform, -0.1), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::probability_angle_below(uniform, 4.0), kinerr::InvalidInput);
  const kinerr::SO3Spectrum big = kinerr::SO3Spectrum::isotropic_gaussian(13, 0.1);
  EXPECT_THROW(kinerr::density_at(plan, big, Eigen::Matrix3d::Identity()), kinerr::InvalidInput);
}

}  // namespace
