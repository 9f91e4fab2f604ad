// The SE(3) tool-point density, projections, radii, regions and moments against independent
// references: (1) a closed form, one link whose error is a pure translation N(0, s^2 I) in its
// end frame, so that the tool point is exactly N(t_nom, s^2 I) (cell probabilities are products
// of normal CDF differences, radii s sqrt(chi2_3 quantile)); a full 6-D link error, whose
// exponential coordinates about the nominal pose are exactly N(0, Ad Sigma Ad^T); (2) a UR5 with
// large joint errors against a separate Monte Carlo written here (std::mt19937_64, chain.forward).
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se3/position_density.hpp"
#include "kinerr/se3/queries.hpp"
#include "se3_test_arms.hpp"

namespace kinerr {
namespace {

constexpr double pi = std::numbers::pi;
// Cells and projection cells: Bonferroni over <= 1100 comparisons at two-sided 1e-3: z = 4.4,
// taken 4.5; only cells expecting >= 10 samples, where the binomial is close to normal.
constexpr double kZCell = 4.5;
// Moments, mass outside: <= 30 comparisons at two-sided 1e-4: z = 4.6, taken 4.8.
constexpr double kZ = 4.8;
// Group standard errors (16 groups: t with 15 degrees of freedom), <= 6 comparisons at
// two-sided 1e-3: t = 4.6, taken 5.
constexpr double kT = 5.0;

double phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// One exact joint, then a link error N(mean 0, covariance) in the link's end frame.
SE3Chain one_link(const Matrix6d& covariance) {
  std::vector<DHRow> rows(1);
  rows[0].a = 0.3;
  rows[0].alpha = 0.7;
  rows[0].d = 0.2;
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  chain.base = se3_exp((Vector6d() << 0.1, -0.2, 0.3, 0.2, 0.4, -0.3).finished());
  chain.joints[0].q = 0.6;
  chain.joints[0].link_error =
      std::make_shared<SE3LinkError>(SE3LinkError::normal(Vector6d::Zero(), covariance));
  return chain;
}

TEST(SE3PositionDensity, IsotropicTranslationMatchesTheClosedForm) {
  const double s = 0.01;
  Matrix6d cov = Matrix6d::Zero();
  cov.topLeftCorner<3, 3>() = s * s * Eigen::Matrix3d::Identity();
  const SE3Chain chain = one_link(cov);
  const Eigen::Vector3d t0 = chain.nominal().translation();
  SE3PositionDensityOptions o;
  // Different cell counts per axis and an off-centre box: no two cells have the same exact
  // probability, so the regions' boundary is not a tie between symmetric cells.
  o.grid = SE3PositionGrid::centred(t0 + Eigen::Vector3d(0.3, -0.2, 0.1) * s,
                                    Eigen::Vector3d::Constant(3.5 * s), {10, 11, 12});
  o.centre = t0;
  o.radius_probabilities = {0.5, 0.9, 0.99};
  o.region_probabilities = {0.5, 0.9};
  const SE3SamplingOptions mc{1'000'000, 31, 2};
  const SE3PositionDensity d = position_density(chain, o, mc);
  const double n = 1e6;

  // Exact cell probabilities: products of per-axis normal CDF differences.
  auto axis_p = [&](int a, std::size_t c) {
    const double lo = o.grid.lower[a] + static_cast<double>(c) * o.grid.step[a] - t0[a];
    return phi((lo + o.grid.step[a]) / s) - phi(lo / s);
  };
  std::vector<double> exact(o.grid.size());
  double inside = 0.0;
  int checked = 0;
  for (std::size_t i = 0; i < 10; ++i)
    for (std::size_t j = 0; j < 11; ++j)
      for (std::size_t k = 0; k < 12; ++k) {
        const double p = axis_p(0, i) * axis_p(1, j) * axis_p(2, k);
        const std::size_t f = (i * 11 + j) * 12 + k;
        exact[f] = p / o.grid.cell_volume();
        inside += p;
        if (p * n < 10) continue;
        ++checked;
        const double se = std::sqrt(p * (1 - p) / n) / o.grid.cell_volume();
        EXPECT_NEAR(d.density[f], exact[f], kZCell * se) << f;
        // Reported vs exact binomial; from >= 400 samples its relative noise is <= 2.5%.
        if (p * n >= 400) EXPECT_NEAR(d.standard_error[f], se, 0.15 * se) << f;
      }
  EXPECT_GT(checked, 600);
  EXPECT_NEAR(d.mass_outside, 1 - inside, kZ * std::sqrt(inside * (1 - inside) / n));

  // Projection xy (slot 0): the z axis integrated out.
  const auto& xy = d.projections[0];
  ASSERT_EQ(xy.axes[0], 0);
  ASSERT_EQ(xy.axes[1], 1);
  const double area = o.grid.step[0] * o.grid.step[1];
  double pz = 0.0;
  for (std::size_t k = 0; k < 12; ++k) pz += axis_p(2, k);
  for (std::size_t i = 0; i < 10; ++i)
    for (std::size_t j = 0; j < 11; ++j) {
      const double p = axis_p(0, i) * axis_p(1, j) * pz;
      if (p * n < 10) continue;
      EXPECT_NEAR(xy.density[i * 11 + j], p / area, kZCell * std::sqrt(p * (1 - p) / n) / area);
    }

  // Radii: s sqrt(chi2_3 quantile(p)).
  const boost::math::chi_squared chi3(3);
  for (const SE3Radius& r : d.radii) {
    const double expected = s * std::sqrt(boost::math::quantile(chi3, r.probability));
    EXPECT_NEAR(r.radius, expected, kT * r.standard_error) << r.probability;
    EXPECT_GT(r.standard_error, 0.0);
    EXPECT_LT(r.standard_error, 0.01 * expected);
  }

  // Regions of the exact cell averages, by a plain sort here.
  std::vector<double> sorted = exact;
  std::sort(sorted.rbegin(), sorted.rend());
  for (const SE3DensityRegion& r : d.regions) {
    double mass = 0.0;
    std::size_t k = 0;
    while (mass + sorted[k] * o.grid.cell_volume() < r.probability)
      mass += sorted[k++] * o.grid.cell_volume();
    const double volume =
        (static_cast<double>(k) + (r.probability - mass) / (sorted[k] * o.grid.cell_volume())) *
        o.grid.cell_volume();
    EXPECT_NEAR(r.volume, volume, kT * r.volume_se) << r.probability;
    EXPECT_NEAR(r.level, sorted[k], kT * r.level_se) << r.probability;
    EXPECT_GT(r.volume_se, 0.0);
    EXPECT_DOUBLE_EQ(r.level_count, r.level * o.grid.cell_volume() * n);
    EXPECT_GT(r.level_count, 250.0);  // the regime where the ranking bias is below the SE
  }

  // Moments: the summary of the same arm.
  const SE3MonteCarloSummary m = monte_carlo_summary(chain, mc);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(m.position_mean[a], t0[a], kZ * m.position_mean_se[a]);
    for (int b = 0; b < 3; ++b) {
      const double expected = a == b ? s * s : 0.0;
      EXPECT_NEAR(m.position_covariance(a, b), expected, kZ * m.position_covariance_se(a, b));
    }
  }
  // The covariance's standard error: var((x - mu)^2) = 2 s^4 on the diagonal.
  EXPECT_NEAR(m.position_covariance_se(0, 0), std::sqrt(2.0 / n) * s * s,
              0.05 * std::sqrt(2.0 / n) * s * s);
}

TEST(SE3PositionDensity, GaussianPositionMatchesTheClosedForm) {
  // A pure-translation link error: the first-order Gaussian is exact, N(t0, s^2 I).
  const double s = 0.02;
  Matrix6d cov = Matrix6d::Zero();
  cov.topLeftCorner<3, 3>() = s * s * Eigen::Matrix3d::Identity();
  const SE3Chain chain = one_link(cov);
  const Eigen::Vector3d t0 = chain.nominal().translation();
  const SE3Gaussian g = propagate_gaussian(chain, SE3GaussianOrder::first);
  const std::size_t n = 400000;
  const SE3PositionGrid grid =
      SE3PositionGrid::centred(t0, Eigen::Vector3d(3, 2.5, 3.5) * s, {6, 7, 8});
  const SE3GaussianPosition p = gaussian_position(g, t0, {0.5, 0.95}, {n, 11, 1}, &grid);
  const double se_mean = s / std::sqrt(double(n)), se_var = std::sqrt(2.0 / double(n)) * s * s;
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(p.mean[a], t0[a], kZ * se_mean);
    EXPECT_NEAR(p.covariance(a, a), s * s, kZ * se_var);
  }
  const boost::math::chi_squared chi3(3);
  for (std::size_t k = 0; k < p.radii.size(); ++k) {
    const double expected = s * std::sqrt(boost::math::quantile(chi3, p.radius_probabilities[k]));
    EXPECT_NEAR(p.radii[k], expected, kT * p.radii_se[k]);
    EXPECT_GT(p.radii_se[k], 0.0);
  }
  // Projection xz (slot 1): products of the x and z normal CDF differences, y integrated out.
  ASSERT_EQ(p.projections.size(), 3u);
  const auto& xz = p.projections[1];
  ASSERT_EQ(xz.axes[0], 0);
  ASSERT_EQ(xz.axes[1], 2);
  auto axis_p = [&](int a, std::size_t c) {
    const double lo = grid.lower[a] + static_cast<double>(c) * grid.step[a] - t0[a];
    return phi((lo + grid.step[a]) / s) - phi(lo / s);
  };
  const double area = grid.step[0] * grid.step[2];
  for (std::size_t i = 0; i < 6; ++i)
    for (std::size_t k = 0; k < 8; ++k) {
      const double q = axis_p(0, i) * axis_p(2, k);
      if (q * double(n) < 10) continue;
      EXPECT_NEAR(xz.density[i * 8 + k], q / area,
                  kZCell * std::sqrt(q * (1 - q) / double(n)) / area);
    }
  EXPECT_THROW(gaussian_position(g, t0, {1.5}, {n, 11, 1}), InvalidInput);
}

TEST(SE3PositionDensity, ExponentialCoordinateMomentsMatchTheAdjointCovariance) {
  Matrix6d a = Matrix6d::Zero();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j <= i; ++j) a(i, j) = 0.01 * std::cos(1.0 + i * 7 + j * 3);
  a.diagonal() << 0.02, 0.015, 0.01, 0.05, 0.08, 0.03;
  const Matrix6d cov = a * a.transpose();
  const SE3Chain chain = one_link(cov);
  const Matrix6d ad = se3_adjoint(chain.nominal());
  const Matrix6d expected = ad * cov * ad.transpose();
  for (const auto points :
       {SE3SamplingOptions::Points::pseudo_random, SE3SamplingOptions::Points::sobol}) {
    SE3SamplingOptions o{points == SE3SamplingOptions::Points::sobol ? 16384u : 400000u, 5, 2};
    o.points = points;
    const SE3MonteCarloSummary m = monte_carlo_summary(chain, o);
    const double z = points == SE3SamplingOptions::Points::sobol ? kT : kZ;
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(m.xi_mean[i], 0.0, z * m.xi_mean_se[i]) << i;
      EXPECT_GT(m.xi_mean_se[i], 0.0);
      for (int j = 0; j <= i; ++j)
        EXPECT_NEAR(m.xi_covariance(i, j), expected(i, j), z * m.xi_covariance_se(i, j) + 1e-15)
            << i << " " << j;
    }
  }
}

TEST(SE3PositionDensity, UR5LargeErrorsMatchASeparateMonteCarlo) {
  const double s = 10.0 * pi / 180.0;
  const SE3Chain chain = kinerr::testing::ur5_test_arm(s);
  const std::size_t n = 200000;
  // The reference: normal joint angles through chain.forward (the wrap does not move a pose).
  std::mt19937_64 gen(20261220);
  std::normal_distribution<double> e(0.0, s);
  const std::vector<double> q0 = chain.nominal_q();
  std::vector<Eigen::Vector3d> ref(n);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (auto& x : ref) {
    std::vector<double> q = q0;
    for (double& v : q) v += e(gen);
    x = chain.forward(q).translation();
    mean += x / static_cast<double>(n);
  }
  SE3PositionDensityOptions o;
  o.grid = SE3PositionGrid::centred(mean, Eigen::Vector3d::Constant(0.3), {8, 8, 8});
  o.centre = chain.nominal().translation();
  o.radius_probabilities = {0.5, 0.9};
  const SE3PositionDensity d = position_density(chain, o, {n, 7, 2});

  std::vector<double> counts(o.grid.size(), 0.0);
  std::vector<std::vector<float>> group_dist(16);
  for (std::size_t i = 0; i < n; ++i) {
    group_dist[i % 16].push_back(static_cast<float>((ref[i] - o.centre).norm()));
    int f = 0;
    bool in = true;
    for (int a = 0; a < 3; ++a) {
      const double u = std::floor((ref[i][a] - o.grid.lower[a]) / o.grid.step[a]);
      in = in && u >= 0 && u < 8;
      f = f * 8 + static_cast<int>(u);
    }
    if (in) counts[static_cast<std::size_t>(f)] += 1.0;
  }
  int checked = 0;
  const double vol = o.grid.cell_volume();
  for (std::size_t f = 0; f < counts.size(); ++f) {
    if (counts[f] < 10) continue;
    ++checked;
    const double p = counts[f] / static_cast<double>(n);
    const double se_ref = std::sqrt(p * (1 - p) / static_cast<double>(n)) / vol;
    EXPECT_NEAR(d.density[f], p / vol, kZCell * std::hypot(se_ref, d.standard_error[f])) << f;
  }
  EXPECT_GT(checked, 50);
  for (const SE3Radius& r : d.radii) {
    std::vector<double> per;
    std::vector<float> all;
    for (auto& g : group_dist) {
      all.insert(all.end(), g.begin(), g.end());
      const auto k = static_cast<std::size_t>(std::ceil(r.probability * g.size()) - 1);
      std::nth_element(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(k), g.end());
      per.push_back(g[k]);
    }
    double mu = 0.0, var = 0.0;
    for (double v : per) mu += v / 16.0;
    for (double v : per) var += (v - mu) * (v - mu) / 15.0;
    const auto k = static_cast<std::size_t>(std::ceil(r.probability * all.size()) - 1);
    std::nth_element(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(k), all.end());
    EXPECT_NEAR(r.radius, all[k], kT * std::hypot(r.standard_error, std::sqrt(var / 16.0)))
        << r.probability;
  }
}

TEST(SE3PositionDensity, BitIdenticalForAnyThreadCountAndSobolAgrees) {
  const SE3Chain chain = kinerr::testing::ur5_test_arm(2.0 * pi / 180.0);
  SE3PositionDensityOptions o;
  o.grid = SE3PositionGrid::centred(chain.nominal().translation(), Eigen::Vector3d::Constant(0.08),
                                    {12, 12, 12});
  o.centre = chain.nominal().translation();
  o.radius_probabilities = {0.5};
  o.region_probabilities = {0.5};
  const auto one = position_density(chain, o, {60000, 3, 1});
  const auto two = position_density(chain, o, {60000, 3, 2});
  EXPECT_EQ(one.density, two.density);
  EXPECT_EQ(one.radii[0].radius, two.radii[0].radius);
  EXPECT_EQ(one.radii[0].standard_error, two.radii[0].standard_error);
  EXPECT_EQ(one.regions[0].volume, two.regions[0].volume);
  SE3SamplingOptions qmc{8192, 3, 2};
  qmc.points = SE3SamplingOptions::Points::sobol;
  const auto rq = position_density(chain, o, qmc);
  EXPECT_NEAR(rq.radii[0].radius, one.radii[0].radius,
              kT * std::hypot(rq.radii[0].standard_error, one.radii[0].standard_error));
  EXPECT_EQ(rq.samples, 8192u * 16u);
}

TEST(SE3PositionDensity, BadOptionsNameTheField) {
  const SE3Chain chain = kinerr::testing::ur5_test_arm(0.01);
  auto field_of = [&](const SE3PositionDensityOptions& o, std::size_t samples) {
    try {
      position_density(chain, o, {samples, 1, 1});
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SE3PositionDensityOptions o;
  o.grid.cells = {0, 1, 1};
  EXPECT_NE(field_of(o, 10000).find("position_density.cells"), std::string::npos);
  o.grid.cells = {2, 2, 2};
  o.grid.step = Eigen::Vector3d(0.1, -1.0, 0.1);
  EXPECT_NE(field_of(o, 10000).find("position_density.half_width"), std::string::npos);
  o.grid.step = Eigen::Vector3d::Constant(1e-6);
  o.radius_probabilities = {1.0};
  EXPECT_NE(field_of(o, 10000).find("position_density.radii"), std::string::npos);
  o.radius_probabilities = {};
  o.region_probabilities = {0.5};  // a box of a few micrometres holds nothing
  EXPECT_NE(field_of(o, 10000).find("position_density.regions"), std::string::npos);
  o.region_probabilities = {};
  o.radius_probabilities = {0.5};  // one block: no groups for the standard error
  EXPECT_NE(field_of(o, 100).find("samples"), std::string::npos);
  o.radius_probabilities = {};
  EXPECT_EQ(field_of(o, 100), "no error");
}

}  // namespace
}  // namespace kinerr
