// Long chains (1 to 1000 links) and workspace densities: runs of identical links and their
// matrix powers against plain products, thread-count independence, exact position moments
// against an independent O(N^2) double sum and against sampling, the resolution helper's choice
// against a finer resolution, and long-chain and workspace marginals against Monte Carlo
// (chi-square on cell averages).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/gaussian.hpp"
#include "kinerr/se2/resolution.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"
#include "test_support.hpp"

namespace {

using namespace kinerr;
using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

/// Identical links of length total/n at the same nominal angle, one shared joint model.
SE2Chain uniform_chain(int n, double nominal_angle, AngleErrorModelPtr model, double total = 1.0) {
  SE2Chain chain;
  for (int i = 0; i < n; ++i) chain.links.push_back({total / n, nominal_angle, model});
  return chain;
}

AngleErrorModelPtr normal_joint(double stddev) {
  return std::make_shared<WrappedNormal>(WrappedNormal::standard(stddev));
}

/// Upper 1e-6 quantile of chi-square with k degrees of freedom (Wilson-Hilferty; within 1 % of
/// scipy.stats.chi2.isf(1e-6, k) for k >= 20). z = 4.753 is the standard normal's 1e-6 quantile.
double chi_square_limit(double k) {
  const double z = 4.753, a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3.0);
}

struct ChiSquare {
  double statistic = 0.0;
  double dof = 0.0;
};

/// Pearson chi-square of Monte Carlo counts against expected probabilities per cell: cells with
/// an expected count below 20 are pooled, together with everything outside the grid, into one
/// extra cell.
ChiSquare chi_square(const GridDensity& monte_carlo, const std::vector<double>& probability,
                     std::uint64_t samples) {
  ChiSquare out;
  double pooled_observed = static_cast<double>(samples),
         pooled_expected = static_cast<double>(samples);
  for (std::size_t i = 0; i < probability.size(); ++i) {
    const double observed =
        std::round(monte_carlo.values[i] * monte_carlo.cell_measure(i) * samples);
    const double expected = probability[i] * static_cast<double>(samples);
    if (expected < 20.0) continue;
    pooled_observed -= observed;
    pooled_expected -= expected;
    out.statistic += (observed - expected) * (observed - expected) / expected;
    out.dof += 1.0;
  }
  if (pooled_expected >= 20.0)
    out.statistic +=
        (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) / pooled_expected;
  else
    out.dof -= 1.0;  // the probabilities are then constrained to sum to 1 without a pooled cell
  return out;
}

/// Cell probabilities of a position density (the point values of a Fourier density are not cell
/// averages). Cartesian cells: 4 x 4 Gauss-Legendre points, accurate where the density is smooth
/// within a cell. Polar cells (used where the density falls steeply to an edge at the outer radius,
/// and rings there on the scale 1/p_max): 8 x 8 equal sub-cells, whose midpoints average the
/// ringing instead of sampling it at a few nodes (measured on the ten-link workspace with four
/// seeds: chi-square / dof 0.98-1.13 against 1.29-1.51 with 4 x 4 Gauss-Legendre points).
std::vector<double> cell_probabilities(const SE2PositionDensity& density, const GridDensity& grid) {
  const Axis &a0 = grid.axes[0], &a1 = grid.axes[1];
  std::vector<double> out(grid.size());
  if (grid.kind == GridKind::polar_rphi) {
    constexpr int kSub = 8;
    for (std::size_t i = 0; i < a0.count; ++i)
      for (std::size_t j = 0; j < a1.count; ++j) {
        double sum = 0.0;
        for (int a = 0; a < kSub; ++a)
          for (int b = 0; b < kSub; ++b) {
            const double r = a0.value(i) + a0.step * ((a + 0.5) / kSub - 0.5);
            const double phi = a1.value(j) + a1.step * ((b + 0.5) / kSub - 0.5);
            sum += r * density(r * std::cos(phi), r * std::sin(phi));
          }
        out[i * a1.count + j] = sum * a0.step * a1.step / (kSub * kSub);
      }
    return out;
  }
  const double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                       0.8611363115940526};
  const double w[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                       0.3478548451374538};
  for (std::size_t i = 0; i < a0.count; ++i)
    for (std::size_t j = 0; j < a1.count; ++j) {
      double sum = 0.0;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          sum += w[a] * w[b] *
                 density(a0.value(i) + 0.5 * a0.step * x[a], a1.value(j) + 0.5 * a1.step * x[b]);
      out[i * a1.count + j] = sum * 0.25 * a0.step * a1.step;
    }
  return out;
}

GridDensity window_grid(const Resolution& res, std::size_t count, double scale = 1.0) {
  GridDensity grid;
  grid.kind = GridKind::cartesian_xy;
  const double half = res.window_half_width * scale, h = 2.0 * half / static_cast<double>(count);
  grid.axes = {{"x", "m", res.window_centre.x() - half + 0.5 * h, h, count},
               {"y", "m", res.window_centre.y() - half + 0.5 * h, h, count}};
  grid.allocate();
  return grid;
}

/// e_0^T F_K ... F_1 at every node by dense per-node products of fourier_matrix() (no runs, no
/// node blocks, no bands): the reference for position_row().
Eigen::MatrixXcd dense_position_row(const SE2SpectrumPlan& plan,
                                    const std::vector<SE2FactorPtr>& factors) {
  Eigen::MatrixXcd rows(static_cast<Eigen::Index>(plan.node_count()), plan.dimension());
  Eigen::MatrixXcd f;
  for (std::size_t k = 0; k < plan.node_count(); ++k) {
    Eigen::RowVectorXcd v = Eigen::RowVectorXcd::Zero(plan.dimension());
    v(plan.band_limit()) = 1.0;
    for (auto it = factors.rbegin(); it != factors.rend(); ++it) {
      (*it)->fourier_matrix(plan, k, f);
      v = (v * f).eval();
    }
    rows.row(static_cast<Eigen::Index>(k)) = v;
  }
  return rows;
}

// ---------------------------------------------------------------------------------------------
TEST(FactorRuns, IdenticalLinksFormOneRunOfPeriodTwo) {
  const auto factors = factorize(uniform_chain(10, 5 * deg, normal_joint(0.1)));
  const auto runs = find_factor_runs(factors);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].begin, 0u);
  EXPECT_EQ(runs[0].period, 2u);
  EXPECT_EQ(runs[0].repeats, 10u);
}

TEST(FactorRuns, EqualParametersInSeparateModelObjectsStillMatch) {
  SE2Chain chain;
  for (int i = 0; i < 6; ++i)
    chain.links.push_back({0.5, 0.2, normal_joint(0.1)});  // new model each
  chain.base = SE2(1.0, 0.0, 0.3);
  chain.tool = SE2(0.1, 0.0, 0.0);
  const auto runs = find_factor_runs(factorize(chain));
  ASSERT_EQ(runs.size(), 3u);  // base | 6 x (R, T) | tool
  EXPECT_EQ(runs[0].repeats, 1u);
  EXPECT_EQ(runs[1].begin, 1u);
  EXPECT_EQ(runs[1].period, 2u);
  EXPECT_EQ(runs[1].repeats, 6u);
  EXPECT_EQ(runs[2].begin, 13u);
}

TEST(FactorRuns, AlternatingLinksRepeatWithPeriodFour) {
  SE2Chain chain;
  const auto a = normal_joint(0.1), b = normal_joint(0.2);
  for (int i = 0; i < 5; ++i) {
    chain.links.push_back({0.3, 0.1, a});
    chain.links.push_back({0.2, -0.1, b});
  }
  const auto runs = find_factor_runs(factorize(chain));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].period, 4u);
  EXPECT_EQ(runs[0].repeats, 5u);
}

TEST(FactorRuns, ADifferentLinkBreaksTheRunAndEveryFactorIsCoveredOnce) {
  SE2Chain chain = uniform_chain(10, 0.1, normal_joint(0.1));
  chain.links[5].joint_error = normal_joint(0.2);
  const auto factors = factorize(chain);
  const auto runs = find_factor_runs(factors);
  std::size_t next = 0;
  for (const auto& run : runs) {
    EXPECT_EQ(run.begin, next);
    next += run.period * run.repeats;
  }
  EXPECT_EQ(next, factors.size());
  EXPECT_EQ(runs[0].repeats, 5u);  // links 0..4
  EXPECT_EQ(runs[0].period, 2u);
}

// ---------------------------------------------------------------------------------------------
// Both multiplication orders and the dense reference do about 2 K (2M+1)^2 roundings of terms of
// modulus <= 1 per entry; measured differences are below 3e-14 relative. 1e-12 leaves room and
// still fails for any wrong power or order (those differ at order 1).
constexpr double kSameProductTolerance = 1e-12;

TEST(LongChainProduct, RowPowersAndRowProductsMatchTheDenseProduct) {
  const auto factors = factorize(uniform_chain(64, 3 * deg, normal_joint(2 * deg)));
  SE2SpectrumPlan plan(24, RadialQuadrature::gauss_legendre(80.0, 4, 10));
  const Eigen::MatrixXcd reference = dense_position_row(plan, factors);
  plan.set_run_power_policy(RunPowerPolicy::row_products);
  EXPECT_TRUE(
      kinerr::testing::MatricesNear(plan.position_row(factors), reference, kSameProductTolerance));
  plan.set_run_power_policy(RunPowerPolicy::matrix_powers);
  EXPECT_TRUE(
      kinerr::testing::MatricesNear(plan.position_row(factors), reference, kSameProductTolerance));
}

TEST(LongChainProduct, FullSpectrumPowersMatchPlainProducts) {
  SE2Chain chain = uniform_chain(37, -4 * deg, normal_joint(3 * deg));
  chain.base = SE2(0.2, -0.1, 0.4);
  const auto factors = factorize(chain);
  SE2SpectrumPlan plan(12, RadialQuadrature::gauss_legendre(30.0, 2, 8));
  plan.set_run_power_policy(RunPowerPolicy::row_products);  // plain products in full_spectrum
  const auto plain = plan.full_spectrum(factors);
  plan.set_run_power_policy(RunPowerPolicy::automatic);
  const auto powers = plan.full_spectrum(factors);
  ASSERT_EQ(plain.size(), powers.size());
  for (std::size_t k = 0; k < plain.size(); ++k)
    EXPECT_TRUE(kinerr::testing::MatricesNear(powers[k], plain[k], kSameProductTolerance))
        << "node " << k;
  // Row 0 of the full spectrum is the position row.
  const Eigen::MatrixXcd row = plan.position_row(factors);
  for (std::size_t k = 0; k < plain.size(); ++k)
    EXPECT_TRUE(kinerr::testing::MatricesNear(powers[k].row(plan.band_limit()),
                                              row.row(static_cast<Eigen::Index>(k)),
                                              kSameProductTolerance));
}

TEST(LongChainProduct, ResultsDoNotDependOnTheThreadCount) {
  const auto factors = factorize(uniform_chain(40, 4 * deg, normal_joint(3 * deg)));
  SE2SpectrumPlan one(20, RadialQuadrature::gauss_legendre(60.0, 6, 10));
  SE2SpectrumPlan two(20, RadialQuadrature::gauss_legendre(60.0, 6, 10));
  one.set_threads(1);
  two.set_threads(2);
  const Eigen::MatrixXcd row1 = one.position_row(factors), row2 = two.position_row(factors);
  EXPECT_EQ((row1 - row2).cwiseAbs().maxCoeff(), 0.0);
  const auto full1 = one.full_spectrum(factors), full2 = two.full_spectrum(factors);
  for (std::size_t k = 0; k < full1.size(); ++k)
    EXPECT_EQ((full1[k] - full2[k]).cwiseAbs().maxCoeff(), 0.0);

  const GridDensity polar = make_polar_grid(0.005, 0.01, 100, 72, "m");
  EXPECT_EQ(SE2PolarSynthesis(one, polar).execute(row1).values,
            SE2PolarSynthesis(two, polar).execute(row2).values);
  const GridDensity cartesian = make_cartesian_grid(-1.0, 1.0, 40, "m");
  EXPECT_EQ(SE2PositionDensity(one, row1, 1.5).on_grid(cartesian).values,
            SE2PositionDensity(two, row2, 1.5).on_grid(cartesian).values);
  GridDensity full;
  full.kind = GridKind::cartesian_xytheta;
  full.axes = {{"x", "m", -0.9, 0.1, 19},
               {"y", "m", -0.9, 0.1, 19},
               {"theta", "rad", -pi + pi / 12, pi / 6, 12}};
  full.allocate();
  EXPECT_EQ(full_density(one, full1, full).values, full_density(two, full2, full).values);
}

// ---------------------------------------------------------------------------------------------
// The recursion and the double sum add the same terms in different orders: 1e-12 relative.
constexpr double kMomentTolerance = 1e-12;

TEST(PositionMoments, MatchAnIndependentDoubleSum) {
  // Mixed lengths, angles and models (a von Mises and a uniform backlash among normals).
  SE2Chain chain;
  std::vector<AngleErrorModelPtr> models{normal_joint(0.1), std::make_shared<VonMises>(30.0),
                                         std::make_shared<UniformBacklash>(0.6), normal_joint(0.4)};
  for (int i = 0; i < 23; ++i)
    chain.links.push_back({0.1 + 0.03 * (i % 5), 0.2 * std::sin(i),
                           models[static_cast<std::size_t>(i) % models.size()]});
  // z = sum_i L_i e^{i Theta_i}, Theta_i = alpha_1 + ... + alpha_i, alpha_k = theta0_k + e_k.
  const std::size_t n = chain.links.size();
  std::vector<cd> a1(n), a2(n);
  for (std::size_t k = 0; k < n; ++k) {
    a1[k] = std::polar(1.0, chain.links[k].nominal_angle) *
            chain.links[k].joint_error->fourier_coefficient(1);
    a2[k] = std::polar(1.0, 2 * chain.links[k].nominal_angle) *
            chain.links[k].joint_error->fourier_coefficient(2);
  }
  cd mean = 0.0, square = 0.0;
  double abs2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    cd prefix = 1.0;
    for (std::size_t k = 0; k <= i; ++k) prefix *= a1[k];
    mean += chain.links[i].length * prefix;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t lo = std::min(i, j), hi = std::max(i, j);
      cd between = 1.0;  // E e^{i (Theta_hi - Theta_lo)}
      for (std::size_t k = lo + 1; k <= hi; ++k) between *= a1[k];
      cd shared = 1.0;  // E e^{2 i Theta_lo}
      for (std::size_t k = 0; k <= lo; ++k) shared *= a2[k];
      const double ll = chain.links[i].length * chain.links[j].length;
      abs2 += ll * (i == j ? 1.0 : (i < j ? between : std::conj(between)).real());
      square += ll * shared * between;
    }
  }
  const PositionMoments m = position_moments(chain);
  EXPECT_TRUE(kinerr::testing::RelativelyNear(m.mean.x(), mean.real(), kMomentTolerance, 1.0));
  EXPECT_TRUE(kinerr::testing::RelativelyNear(m.mean.y(), mean.imag(), kMomentTolerance, 1.0));
  const double total = abs2 - std::norm(mean);
  const cd d = square - mean * mean;
  EXPECT_TRUE(kinerr::testing::RelativelyNear(m.covariance(0, 0), 0.5 * (total + d.real()),
                                              kMomentTolerance, total));
  EXPECT_TRUE(kinerr::testing::RelativelyNear(m.covariance(1, 1), 0.5 * (total - d.real()),
                                              kMomentTolerance, total));
  EXPECT_TRUE(
      kinerr::testing::RelativelyNear(m.covariance(0, 1), 0.5 * d.imag(), kMomentTolerance, total));
}

TEST(PositionMoments, MatchSampleMomentsWithBaseAndTool) {
  SE2Chain chain = uniform_chain(50, 3 * deg, normal_joint(4 * deg));
  chain.base = SE2(0.3, -0.2, 0.5);
  chain.tool = SE2(0.05, 0.02, 0.1);
  const PositionMoments m = position_moments(chain);
  constexpr int kSamples = 200000;
  Rng rng(12345);
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
  std::vector<double> errors(chain.links.size());
  for (int s = 0; s < kSamples; ++s) {
    for (auto& e : errors) e = 4 * deg * rng.normal();
    const Eigen::Vector2d t = chain.end_pose(errors).translation();
    sum += t;
    outer += t * t.transpose();
  }
  const Eigen::Vector2d mean = sum / kSamples;
  const Eigen::Matrix2d cov = outer / kSamples - mean * mean.transpose();
  // Sampling error of the mean: sqrt(var / N); 6 standard errors (false alarm < 1e-8).
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(m.mean(i), mean(i), 6.0 * std::sqrt(m.covariance(i, i) / kSamples));
  // Of a (co)variance: about sqrt(2 / N) relative for near-normal data; 6 of them.
  const double scale = m.covariance.trace();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(m.covariance(i, j), cov(i, j), 6.0 * std::sqrt(2.0 / kSamples) * scale);
}

// ---------------------------------------------------------------------------------------------
TEST(Resolution, ChoiceIsConvergedAgainstAFinerResolution) {
  const SE2Chain chain = uniform_chain(100, 2 * deg, normal_joint(2 * deg));
  constexpr double kTolerance = 1e-6;
  const Resolution res = choose_resolution(chain, kTolerance);
  const auto factors = factorize(chain);
  const GridDensity grid = window_grid(res, 60);
  const SE2SpectrumPlan plan(res.band_limit, res.quadrature);
  const GridDensity chosen =
      SE2PositionDensity(plan, plan.position_row(factors), 2.0).on_grid(grid);
  const double p_max = res.quadrature.pmax();
  const SE2SpectrumPlan fine(
      res.band_limit * 3 / 2 + 8,
      RadialQuadrature::gauss_legendre(1.4 * p_max,
                                       2 * static_cast<int>(res.quadrature.size() / 20) + 2, 20));
  const GridDensity finer = SE2PositionDensity(fine, fine.position_row(factors), 2.0).on_grid(grid);
  // Measured: L1 = 1.5e-6 at tolerance 1e-6. 2e-5 still fails for a band limit 10 too small
  // (2.5e-3) or a p-range 20 % short (8e-5).
  constexpr double kConvergedL1 = 2e-5;
  EXPECT_LT(l1_distance(chosen, finer), kConvergedL1);
  EXPECT_NEAR(total_mass(chosen), 1.0, kConvergedL1);
}

TEST(Resolution, RejectsBadToleranceAndChainsWithoutSpread) {
  EXPECT_THROW(choose_resolution(uniform_chain(3, 0.1, normal_joint(0.1)), 0.0), InvalidInput);
  EXPECT_THROW(choose_resolution(uniform_chain(3, 0.1, normal_joint(0.1)), 0.5), InvalidInput);
  EXPECT_THROW(choose_resolution(uniform_chain(3, 0.1, nullptr), 1e-6), InvalidInput);
}

// ---------------------------------------------------------------------------------------------
/// Long chain against Monte Carlo: Fourier cell probabilities against histogram counts, on the
/// resolution's window (40 x 40 cells) or, for a density with an edge at the reach, on 20 x 36
/// polar cells out to the reach (no cell straddles the edge).
void expect_long_chain_matches_monte_carlo(const SE2Chain& chain, std::uint64_t samples,
                                           std::uint64_t seed, bool polar = false) {
  const Resolution res = choose_resolution(chain, 1e-6);
  const auto factors = factorize(chain);
  const SE2SpectrumPlan plan(res.band_limit, res.quadrature);
  const SE2PositionDensity density(plan, plan.position_row(factors), 3.0 * chain.reach());
  const double dr = chain.reach() / 20.0;
  std::vector<GridDensity> grids{polar ? make_polar_grid(0.5 * dr, dr, 20, 36, "m")
                                       : window_grid(res, 40)};
  const std::vector<double> probability = cell_probabilities(density, grids[0]);
  MonteCarloOptions options;
  options.samples = samples;
  options.seed = seed;
  monte_carlo(chain, grids, options);
  const ChiSquare chi = chi_square(grids[0], probability, samples);
  EXPECT_GT(chi.dof, 150.0);
  EXPECT_LT(chi.statistic, chi_square_limit(chi.dof)) << "dof " << chi.dof;
  ::testing::Test::RecordProperty(
      "chi_square", std::to_string(chi.statistic) + " / dof " + std::to_string(chi.dof));
}

TEST(LongChainMarginal, HundredLinksMatchMonteCarlo) {
  expect_long_chain_matches_monte_carlo(uniform_chain(100, 2 * deg, normal_joint(2 * deg)),
                                        1'000'000, 101);
}

TEST(LongChainMarginal, ThousandLinksMatchMonteCarlo) {
  expect_long_chain_matches_monte_carlo(uniform_chain(1000, 0.3 * deg, normal_joint(0.8 * deg)),
                                        100'000, 1001);
}

TEST(WorkspaceDensity, TenLinkArmWithJointRangesMatchesMonteCarlo) {
  // Joint ranges [-30, 30] deg: uniform backlash of width 60 deg around the midpoint 0.
  // Stretched out, the arm reaches r = 1 only with every joint near 0: the density falls steeply
  // to an edge there, so the cells are polar, with the edge on a cell boundary.
  expect_long_chain_matches_monte_carlo(
      uniform_chain(10, 0.0, std::make_shared<UniformBacklash>(60 * deg)), 1'000'000, 10, true);
}

TEST(WorkspaceDensity, ThreeLinkArmWithFullRangeJointsMatchesMonteCarlo) {
  // Full-range joints (uniform backlash of width 2 pi): the workspace density of three unit links
  // is radially symmetric (Pearson's three-step walk), with a logarithmic singularity at r = 1
  // and an edge at r = 3, so point values ring near both. Compare probabilities of annuli
  // [a, b] instead, integrated exactly in r:
  //   P = int rho_00(p) [b J_1(p b) - a J_1(p a)] dp,
  // with rho_00 from the chain product and J_1 from std::cyl_bessel_j. The integrand decays like
  // p^-2 and oscillates unless b is a resonance (1 or 3, where J_0(p)^3 and J_1(p b) share a
  // frequency and the tail is ~1/p_max): annuli [0.05 + 0.1 j, 0.15 + 0.1 j] avoid them, and
  // p_max = 2000 leaves about 1e-7 per annulus.
  const SE2Chain chain = uniform_chain(3, 0.0, std::make_shared<UniformBacklash>(2 * pi), 3.0);
  const auto factors = factorize(chain);
  const SE2SpectrumPlan plan(4, RadialQuadrature::gauss_legendre(2000.0, 400, 40));
  const Eigen::MatrixXcd row = plan.position_row(factors);
  // Only n = 0 survives full-range joints: c_n = sin(n pi) / (n pi) = 0.
  EXPECT_LT(row.col(plan.band_limit() + 1).cwiseAbs().maxCoeff(), 1e-15);
  constexpr std::size_t kRings = 30;
  constexpr double kWidth = 0.1, kInner = 0.05;
  std::vector<double> probability(kRings, 0.0);
  double core = 0.0;  // [0, kInner): outside the grid
  for (std::size_t k = 0; k < plan.node_count(); ++k) {
    const double p = plan.node(k), w = plan.quadrature().weights[k] / p;  // weights hold p dp
    const double rho = row(static_cast<Eigen::Index>(k), plan.band_limit()).real();
    double previous = kInner * std::cyl_bessel_j(1.0, p * kInner);
    core += w * rho * previous;
    for (std::size_t j = 0; j < kRings; ++j) {
      const double b = kInner + kWidth * static_cast<double>(j + 1);
      const double primitive = b * std::cyl_bessel_j(1.0, p * b);
      probability[j] += w * rho * (primitive - previous);
      previous = primitive;
    }
  }
  std::vector<GridDensity> grids{make_polar_grid(kInner + 0.5 * kWidth, kWidth, kRings, 1, "m")};
  constexpr std::uint64_t kSamples = 1'000'000;
  MonteCarloOptions options;
  options.samples = kSamples;
  options.seed = 3;
  monte_carlo(factors, grids, options);
  const ChiSquare chi = chi_square(grids[0], probability, kSamples);
  EXPECT_GE(chi.dof, 28.0);
  EXPECT_LT(chi.statistic, chi_square_limit(chi.dof)) << "dof " << chi.dof;
  ::testing::Test::RecordProperty(
      "chi_square", std::to_string(chi.statistic) + " / dof " + std::to_string(chi.dof));
  double mass = core;
  for (double q : probability) mass += q;
  EXPECT_NEAR(mass, 1.0, 1e-6);
}

}  // namespace
