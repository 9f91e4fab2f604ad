// The SO(3) marginals of a 6R arm's orientation error (include/kinerr/so3/marginals.hpp) against
// a seeded Monte Carlo of the same SO3FactorList drawn by tests/so3_test_support.hpp's sampler
// (products of exp(angle [axis]x), no harmonic analysis): binned rotation angle, axis cells on the
// equal-area map, and roll/pitch/yaw, each by a chi-square test; the density on the Euler grid by
// moments of the matrix entries.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "kinerr/so3/marginals.hpp"
#include "so3_test_support.hpp"

namespace {

constexpr double pi = std::numbers::pi;
constexpr int kSamples = 200000;
constexpr std::uint64_t kSeed = 20261219;
// chi^2 / dof of a correct model has mean 1 and standard deviation sqrt(2 / dof). Five tests at
// family-wise level ~1e-4 (Bonferroni): each within 4.5 standard deviations, two-sided.
constexpr double kChiSquareZ = 4.5;
// Grid moments vs Monte Carlo: 3 two-sided comparisons at family-wise level 1e-3 need
// z = Phi^-1(1 - 1e-3 / 6) = 3.6; 4 keeps the whole test's level near 1e-4.
constexpr double kMomentZ = 4.0;
// Bins with fewer expected counts than this are pooled into one (the chi-square approximation).
constexpr double kMinExpected = 5.0;

struct ChiSquare {
  double statistic = 0.0;
  int dof = -1;
};

ChiSquare chi_square(const std::vector<double>& probability, const std::vector<int>& counts) {
  ChiSquare out;
  double pooled_p = 0.0;
  int pooled_n = 0;
  const auto add = [&](double p, int n) {
    const double expected = p * kSamples;
    out.statistic += (n - expected) * (n - expected) / expected;
    ++out.dof;
  };
  for (std::size_t i = 0; i < counts.size(); ++i) {
    if (probability[i] * kSamples < kMinExpected) {
      pooled_p += probability[i];
      pooled_n += counts[i];
    } else {
      add(probability[i], counts[i]);
    }
  }
  if (pooled_p * kSamples >= kMinExpected) add(pooled_p, pooled_n);
  return out;
}

void expect_consistent(const char* what, const ChiSquare& c) {
  const double per_dof = c.statistic / c.dof;
  std::cout << what << ": chi^2/dof = " << per_dof << " (dof " << c.dof << ")\n";
  EXPECT_GT(c.dof, 5) << what;
  EXPECT_LE(std::abs(per_dof - 1.0), kChiSquareZ * std::sqrt(2.0 / c.dof)) << what;
}

int bin_of(double x, double lo, double hi, int n) {
  return std::clamp(int(std::floor((x - lo) / (hi - lo) * n)), 0, n - 1);
}

TEST(So3MonteCarlo, SixJointArmMarginalsWithinSamplingNoise) {
  // Large errors (s = 0.25 rad = 14 deg per joint), the regime the harmonic path is for.
  const kinerr::SO3FactorList arm = kinerr::testing::six_r_arm(0.25);
  const kinerr::SO3HarmonicPlan plan(32);  // c_l of each joint below exp(-32) at l = 32
  const kinerr::SO3Spectrum e = kinerr::relative_error_spectrum(plan, arm);
  const Eigen::Matrix3d nominal_inverse = kinerr::nominal_orientation(arm).transpose();

  constexpr int kAngleBins = 30, kRpyBins = 30;
  const kinerr::EqualAreaMap map{12, 6};
  std::vector<int> angle(kAngleBins), yaw(kRpyBins), pitch(kRpyBins), roll(kRpyBins),
      axis(std::size_t(map.n_longitude * map.n_z));
  // Moments E[g(E)] for polynomials g of degree 2 in the matrix entries (band limit 2): the grid
  // rule below integrates g f (band limit <= 34) exactly.
  const auto moments = [](const Eigen::Matrix3d& r) {
    return Eigen::Vector3d(r(0, 0) * r(0, 0), r(0, 1) * r(1, 2), r(2, 2) + r(1, 1) * r(0, 2));
  };
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sumsq = Eigen::Vector3d::Zero();
  kinerr::Rng rng(kSeed);
  for (int i = 0; i < kSamples; ++i) {
    const Eigen::Matrix3d err = nominal_inverse * kinerr::testing::sample_orientation(arm, rng);
    const Eigen::Vector3d g = moments(err);
    sum += g;
    sumsq += g.cwiseAbs2();
    const Eigen::AngleAxisd aa(err);
    ++angle[std::size_t(bin_of(aa.angle(), 0.0, pi, kAngleBins))];
    const Eigen::Vector3d n = aa.axis();
    ++axis[std::size_t(bin_of(n.z(), -1.0, 1.0, map.n_z) * map.n_longitude +
                       bin_of(std::atan2(n.y(), n.x()), -pi, pi, map.n_longitude))];
    // R = R_z(yaw) R_y(pitch) R_x(roll).
    const double p = std::asin(std::clamp(-err(2, 0), -1.0, 1.0));
    ++pitch[std::size_t(bin_of(p, -pi / 2, pi / 2, kRpyBins))];
    ++yaw[std::size_t(bin_of(std::atan2(err(1, 0), err(0, 0)), -pi, pi, kRpyBins))];
    ++roll[std::size_t(bin_of(std::atan2(err(2, 1), err(2, 2)), -pi, pi, kRpyBins))];
  }

  // The density on the Euler grid against the Monte Carlo moments, within kMomentZ standard
  // errors.
  const kinerr::SO3GridDensity grid = kinerr::density_on_grid(plan, e, {70, 35, 70});
  Eigen::Vector3d quadrature = Eigen::Vector3d::Zero();
  for (int i = 0; i < 70; ++i)
    for (int k = 0; k < 35; ++k)
      for (int j = 0; j < 70; ++j)
        quadrature += grid.weight[std::size_t(k)] * grid.value(i, k, j) *
                      moments(kinerr::rotation_from_zyz({grid.alpha[std::size_t(i)],
                                                         grid.beta[std::size_t(k)],
                                                         grid.gamma[std::size_t(j)]}));
  for (int c = 0; c < 3; ++c) {
    const double mean = sum(c) / kSamples;
    const double se = std::sqrt((sumsq(c) / kSamples - mean * mean) / kSamples);
    std::cout << "moment " << c << ": grid " << quadrature(c) << ", Monte Carlo " << mean << " +- "
              << se << "\n";
    EXPECT_LE(std::abs(quadrature(c) - mean), kMomentZ * se) << "moment " << c;
  }

  std::vector<double> p_angle(kAngleBins);
  for (int b = 0; b < kAngleBins; ++b)
    p_angle[std::size_t(b)] = kinerr::probability_angle_below(e, pi * (b + 1) / kAngleBins) -
                              kinerr::probability_angle_below(e, pi * b / kAngleBins);
  expect_consistent("rotation angle", chi_square(p_angle, angle));

  const kinerr::AxisDensity a = kinerr::axis_density(plan, e, map);
  EXPECT_EQ(a.values, kinerr::axis_density(plan, e, map, 0, 2).values);  // thread-count invariant
  std::vector<double> p_axis(a.values.size());
  for (std::size_t c = 0; c < a.values.size(); ++c)
    p_axis[c] = a.values[c] / double(map.n_longitude * map.n_z);
  expect_consistent("axis", chi_square(p_axis, axis));

  const kinerr::RPYMarginals m = kinerr::rpy_marginals(plan, e);
  const auto bins = [&](const kinerr::RPYMarginal& marginal) {
    std::vector<double> p(kRpyBins);
    const double lo = marginal.lower(), width = (marginal.upper() - lo) / kRpyBins;
    for (int b = 0; b < kRpyBins; ++b)
      p[std::size_t(b)] =
          marginal.probability(lo + b * width, std::min(marginal.upper(), lo + (b + 1) * width));
    return p;
  };
  expect_consistent("yaw", chi_square(bins(m.yaw), yaw));
  expect_consistent("pitch", chi_square(bins(m.pitch), pitch));
  expect_consistent("roll", chi_square(bins(m.roll), roll));
}

}  // namespace
