// Sampling references (Monte Carlo, brute force) against independent references: closed-form
// densities of one- and two-link arms integrated by quadrature here, a direct enumeration written
// in the test, and Monte Carlo vs brute force on the paper's arm. Statistical tolerances are
// derived from the binomial sampling error; each is a named constant with its false-alarm rate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/sampling.hpp"
#include "test_support.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;

// Per-bin limit in standard deviations of the binomial count. P(|Z| > 5) = 5.7e-7, so over the at
// most 64 bins of one histogram (Bonferroni) the false-alarm probability is below 4e-5, and below
// 1e-4 for all per-bin checks of this file together.
constexpr double kSigmas = 5.0;
// Chi-square thresholds with a false-alarm probability of 1e-6 (scipy.stats.chi2.isf(1e-6, df)).
constexpr double kChiSquare63 = 131.37;  // 64 bins
constexpr double kChiSquare47 = 108.18;  // 48 bins
// Normal approximation to the binomial is used only where every expected count is at least this.
constexpr double kMinExpectedCount = 500.0;

/// Wrapped normal density, summed over images here (not the library's WrappedNormal::pdf).
double wrapped_normal_pdf(double e, double stddev) {
  double sum = 0.0;
  for (int k = -8; k <= 8; ++k) {
    const double z = (e + 2 * pi * k) / stddev;
    sum += std::exp(-0.5 * z * z);
  }
  return sum / (stddev * std::sqrt(2 * pi));
}

/// Composite Simpson rule with `panels` (even) panels; the integrands here are analytic, so 400
/// panels over at most 2 pi leave errors far below 1e-10.
double simpson(const std::function<double(double)>& f, double a, double b, int panels = 400) {
  const double h = (b - a) / panels;
  double sum = f(a) + f(b);
  for (int i = 1; i < panels; ++i) sum += f(a + i * h) * (i % 2 == 1 ? 4.0 : 2.0);
  return sum * h / 3.0;
}

AngleErrorModelPtr standard_joint(double stddev) {
  return std::make_shared<WrappedNormal>(WrappedNormal::standard(stddev));
}

SE2Chain chain_of(std::vector<SE2Link> links) {
  SE2Chain chain;
  chain.links = std::move(links);
  return chain;
}

/// The integer count of cell i recovered from a Monte Carlo histogram value.
double count_of(const GridDensity& d, std::size_t i, std::uint64_t samples) {
  return std::round(d.values[i] * static_cast<double>(samples) * d.cell_measure(i));
}

double outside_fraction(const GridDensity& d) {
  return d.parameters.at("outside_fraction").get<double>();
}

/// Per-bin and chi-square comparison of observed counts with expected probabilities.
void expect_counts_match(const std::vector<double>& observed, const std::vector<double>& expected,
                         std::uint64_t samples, double chi_square_limit, const std::string& what) {
  ASSERT_EQ(observed.size(), expected.size());
  const double n = static_cast<double>(samples);
  double chi_square = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const double mean = n * expected[i];
    ASSERT_GE(mean, kMinExpectedCount) << what << " bin " << i << ": test parameters too thin";
    const double sd = std::sqrt(n * expected[i] * (1.0 - expected[i]));
    const double z = (observed[i] - mean) / sd;
    worst = std::max(worst, std::abs(z));
    EXPECT_LE(std::abs(z), kSigmas)
        << what << " bin " << i << ": observed " << observed[i] << ", expected " << mean;
    chi_square += (observed[i] - mean) * (observed[i] - mean) / mean;
  }
  EXPECT_LE(chi_square, chi_square_limit) << what;
  ::testing::Test::RecordProperty(what + "_chi_square", std::to_string(chi_square));
  ::testing::Test::RecordProperty(what + "_worst_z", std::to_string(worst));
}

// One link of length L after a joint theta0 + e, e ~ wrapped normal: the end point lies on the
// circle r = L at phi = theta, and theta's density is the joint's, shifted by theta0.
TEST(MonteCarlo, OneLinkOrientationAndPositionMatchTheJointDensity) {
  constexpr double kLength = 1.5, kNominal = 0.4, kStddev = 1.0;
  constexpr std::uint64_t kSamples = 2'000'000;
  const auto factors = factorize(chain_of({{kLength, kNominal, standard_joint(kStddev)}}));
  std::vector<GridDensity> grids{make_orientation_grid(64),
                                 // r cells centred at 1.0, 1.1, ...; L = 1.5 is inside cell 5
                                 make_polar_grid(1.0, 0.1, 10, 48, "m")};
  monte_carlo(factors, grids, {kSamples, 2024, 2});
  const auto pdf = [&](double t) { return wrapped_normal_pdf(t - kNominal, kStddev); };

  const GridDensity& theta = grids[0];
  const Axis& ta = theta.axes[0];
  std::vector<double> observed, expected;
  for (std::size_t i = 0; i < ta.count; ++i) {
    observed.push_back(count_of(theta, i, kSamples));
    expected.push_back(simpson(pdf, ta.value(i) - ta.step / 2, ta.value(i) + ta.step / 2));
  }
  expect_counts_match(observed, expected, kSamples, kChiSquare63, "theta");
  EXPECT_EQ(outside_fraction(theta), 0.0);
  EXPECT_TRUE(kinerr::testing::RelativelyNear(total_mass(theta), 1.0, 1e-12));

  // Position: every sample in r cell 5; phi = theta, phi cell l centred at l * dphi.
  const GridDensity& polar = grids[1];
  const Axis& pa = polar.axes[1];
  std::vector<double> phi_observed, phi_expected;
  double elsewhere = 0.0;
  for (std::size_t j = 0; j < polar.axes[0].count; ++j)
    for (std::size_t l = 0; l < pa.count; ++l)
      if (j != 5) elsewhere += count_of(polar, j * pa.count + l, kSamples);
  for (std::size_t l = 0; l < pa.count; ++l) {
    phi_observed.push_back(count_of(polar, 5 * pa.count + l, kSamples));
    phi_expected.push_back(simpson(pdf, pa.value(l) - pa.step / 2, pa.value(l) + pa.step / 2));
  }
  EXPECT_EQ(elsewhere, 0.0);
  expect_counts_match(phi_observed, phi_expected, kSamples, kChiSquare47, "phi");
  EXPECT_EQ(polar.method, "monte_carlo");
  EXPECT_EQ(polar.sampling, "cell averages (histogram)");
  EXPECT_EQ(polar.parameters.at("samples").get<std::uint64_t>(), kSamples);
  EXPECT_EQ(polar.parameters.at("seed").get<std::uint64_t>(), 2024);
}

/// P(|p| < rho) for two links L1, L2 with relative joint angle theta2 = a2 + e2:
/// |p|^2 = L1^2 + L2^2 + 2 L1 L2 cos(theta2), independent of the first joint, so
/// |p| < rho <=> cos(theta2) < kappa = (rho^2 - L1^2 - L2^2) / (2 L1 L2)
///          <=> theta2 mod 2 pi in (arccos kappa, 2 pi - arccos kappa).
double two_link_radius_probability(double l1, double l2, double a2, double stddev2, double rho) {
  const double kappa = (rho * rho - l1 * l1 - l2 * l2) / (2 * l1 * l2);
  if (kappa <= -1.0) return 0.0;
  if (kappa >= 1.0) return 1.0;
  const double c = std::acos(kappa);
  return simpson([&](double t) { return wrapped_normal_pdf(t - a2, stddev2); }, c, 2 * pi - c);
}

TEST(MonteCarlo, TwoLinkRadiusProbabilityMatchesQuadrature) {
  constexpr double kL1 = 1.0, kL2 = 0.6, kA2 = 1.0, kStddev2 = 0.8;
  constexpr std::uint64_t kSamples = 2'000'000;
  const auto factors =
      factorize(chain_of({{kL1, 0.3, standard_joint(0.5)}, {kL2, kA2, standard_joint(kStddev2)}}));
  // r cells of 0.05 from 0 to 2: the edge below cell k is at r = 0.05 k.
  std::vector<GridDensity> grids{make_polar_grid(0.025, 0.05, 40, 16, "m")};
  monte_carlo(factors, grids, {kSamples, 99, 2});
  const GridDensity& d = grids[0];
  EXPECT_EQ(outside_fraction(d), 0.0);  // |p| <= 1.6 < 2
  for (std::size_t k : {12u, 20u, 28u}) {
    const double rho = 0.05 * static_cast<double>(k);
    double inside = 0.0;
    for (std::size_t i = 0; i < k * d.axes[1].count; ++i) inside += d.values[i] * d.cell_measure(i);
    const double p = two_link_radius_probability(kL1, kL2, kA2, kStddev2, rho);
    const double sd = std::sqrt(p * (1 - p) / kSamples);
    EXPECT_LE(std::abs(inside - p), kSigmas * sd)
        << "rho " << rho << ": Monte Carlo " << inside << ", quadrature " << p;
  }
}

// A folded two-link arm puts mass at the origin, where make_polar_grid(0, ...) has a cell
// [0, dr/2) of area dphi (dr/2)^2 / 2 (its cell_measure r dr dphi is 0 there).
TEST(MonteCarlo, PolarCellAtTheOriginUsesTheAreaOfItsDisc) {
  constexpr double kStddev2 = 0.3, kDr = 0.1;
  constexpr std::uint64_t kSamples = 1'000'000;
  const auto factors =
      factorize(chain_of({{1.0, 0.2, standard_joint(0.4)}, {1.0, pi, standard_joint(kStddev2)}}));
  std::vector<GridDensity> grids{make_polar_grid(0.0, kDr, 10, 8, "m")};
  monte_carlo(factors, grids, {kSamples, 5, 2});
  const GridDensity& d = grids[0];
  const double dphi = d.axes[1].step;
  double cell0 = 0.0, cell1 = 0.0;
  for (std::size_t l = 0; l < 8; ++l) {
    ASSERT_TRUE(std::isfinite(d.values[l]));
    cell0 += d.values[l] * dphi * (kDr / 2) * (kDr / 2) / 2;  // [0, dr/2)
    cell1 += d.values[8 + l] * dphi * kDr * kDr;              // [dr/2, 3dr/2): r dr dphi, r = dr
  }
  const double p0 = two_link_radius_probability(1, 1, pi, kStddev2, kDr / 2);
  const double p1 = two_link_radius_probability(1, 1, pi, kStddev2, 1.5 * kDr) - p0;
  EXPECT_LE(std::abs(cell0 - p0), kSigmas * std::sqrt(p0 * (1 - p0) / kSamples))
      << cell0 << " " << p0;
  EXPECT_LE(std::abs(cell1 - p1), kSigmas * std::sqrt(p1 * (1 - p1) / kSamples))
      << cell1 << " " << p1;
}

/// Test-side cell lookup: floor((v - (start - step/2)) / step), angles taken modulo 2 pi.
long cell_of(const Axis& a, double v, bool periodic) {
  double u = v - (a.start - a.step / 2);
  if (periodic) u -= 2 * pi * std::floor(u / (2 * pi));
  double t = std::floor(u / a.step);
  // u rounded up to 2 pi on a full circle: the last cell.
  if (periodic && t == static_cast<double>(a.count) &&
      std::abs(a.step * static_cast<double>(a.count) - 2 * pi) < 1e-12)
    t -= 1;
  return t >= 0 && t < static_cast<double>(a.count) ? static_cast<long>(t) : -1;
}

// The documented draw order, replayed here: block b from Rng::stream(seed, b), then sample by
// sample each random joint's sample(), in chain order. Covers a second, partial block.
TEST(MonteCarlo, DrawsFollowTheDocumentedOrder) {
  SE2Chain chain =
      chain_of({{1.0, 0.4, standard_joint(0.3)},
                {0.7, -0.2, nullptr},  // an exact joint draws nothing
                {0.5, 1.1, std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(0.2))}});
  chain.base = SE2(0.2, -0.1, 0.3);
  chain.tool = SE2(0.05, 0.02, 0.1);
  const std::uint64_t samples = kMonteCarloBlockSize + 1000;
  const std::uint64_t seed = 31;
  const auto make_grids = [] {
    return std::vector<GridDensity>{make_cartesian_grid(-2.5, 2.5, 20, "m"),
                                    make_orientation_grid(16)};
  };
  std::vector<double> xy(400, 0.0), theta(16, 0.0);
  const GridDensity reference_xy = make_cartesian_grid(-2.5, 2.5, 20, "m");
  const GridDensity reference_theta = make_orientation_grid(16);
  for (std::uint64_t b = 0; b * kMonteCarloBlockSize < samples; ++b) {
    Rng rng = Rng::stream(seed, b);
    const std::uint64_t n = std::min(kMonteCarloBlockSize, samples - b * kMonteCarloBlockSize);
    for (std::uint64_t i = 0; i < n; ++i) {
      std::vector<double> errors(3, 0.0);
      for (std::size_t k = 0; k < 3; ++k)
        if (chain.links[k].joint_error) errors[k] = chain.links[k].joint_error->sample(rng);
      const SE2 g = chain.end_pose(errors);
      const long ix = cell_of(reference_xy.axes[0], g.x(), false);
      const long iy = cell_of(reference_xy.axes[1], g.y(), false);
      if (ix >= 0 && iy >= 0) xy[ix * 20 + iy] += 1;
      const long it = cell_of(reference_theta.axes[0], g.theta(), true);
      ASSERT_GE(it, 0);
      theta[it] += 1;
    }
  }
  for (int path = 0; path < 2; ++path) {
    std::vector<GridDensity> grids = make_grids();
    if (path == 0)
      monte_carlo(factorize(chain), grids, {samples, seed, 2});
    else
      monte_carlo(chain, grids, {samples, seed, 2});
    for (std::size_t i = 0; i < xy.size(); ++i)
      ASSERT_EQ(count_of(grids[0], i, samples), xy[i]) << "path " << path << " xy cell " << i;
    for (std::size_t i = 0; i < theta.size(); ++i)
      ASSERT_EQ(count_of(grids[1], i, samples), theta[i]) << "path " << path << " theta cell " << i;
  }
}

// Brute force against the definition, summed here: all K^2 combinations of the two random
// joints' midpoint quantiles F^-1((i + 1/2)/K), weight 1/K^2, through SE2Chain::end_pose.
TEST(BruteForce, EqualsADirectEnumeration) {
  constexpr int kValues = 7;
  SE2Chain chain =
      chain_of({{1.0, 0.4, standard_joint(0.6)},
                {0.7, -0.2, nullptr},
                {0.5, 1.1, std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(0.3))}});
  chain.base = SE2(0.2, -0.1, 0.3);
  chain.tool = SE2(0.05, 0.02, 0.1);
  std::vector<GridDensity> grids{make_cartesian_grid(-2.5, 2.5, 10, "m"),
                                 make_polar_grid(0.05, 0.1, 25, 12, "m"), make_orientation_grid(9)};
  brute_force(factorize(chain), grids, {kValues, 2});

  std::vector<std::vector<double>> expected;
  for (const auto& g : grids) expected.emplace_back(g.values.size(), 0.0);
  const auto quantile = [&](std::size_t link, int i) {
    return chain.links[link].joint_error->quantile((i + 0.5) / kValues);
  };
  for (int i = 0; i < kValues; ++i)
    for (int j = 0; j < kValues; ++j) {
      const std::vector<double> errors{quantile(0, i), 0.0, quantile(2, j)};
      const SE2 g = chain.end_pose(errors);
      const double w = 1.0 / (kValues * kValues);
      const long ix = cell_of(grids[0].axes[0], g.x(), false),
                 iy = cell_of(grids[0].axes[1], g.y(), false);
      if (ix >= 0 && iy >= 0) expected[0][ix * 10 + iy] += w / grids[0].cell_measure(0);
      const long ir = cell_of(grids[1].axes[0], g.r(), false),
                 ip = cell_of(grids[1].axes[1], g.phi(), true);
      ASSERT_GE(ip, 0);
      if (ir >= 0) expected[1][ir * 12 + ip] += w / grids[1].cell_measure(ir * 12 + ip);
      const long it = cell_of(grids[2].axes[0], g.theta(), true);
      ASSERT_GE(it, 0);
      expected[2][it] += w / grids[2].cell_measure(it);
    }
  // Same sums in a possibly different order: agreement to rounding.
  constexpr double kRoundingTolerance = 1e-12;
  for (std::size_t k = 0; k < grids.size(); ++k)
    for (std::size_t i = 0; i < expected[k].size(); ++i)
      ASSERT_TRUE(kinerr::testing::RelativelyNear(grids[k].values[i], expected[k][i],
                                                  kRoundingTolerance, 1e-300))
          << "grid " << k << " cell " << i;
  EXPECT_EQ(grids[0].method, "brute_force");
  EXPECT_EQ(grids[0].parameters.at("poses").get<std::uint64_t>(), kValues * kValues);
  EXPECT_EQ(grids[0].parameters.at("random_factors").get<std::uint64_t>(), 2);
}

TEST(BruteForce, WeightsSumToOneAndOneValueGivesTheNominalPose) {
  const SE2Chain chain = paper_chain(0.1);
  const auto factors = factorize(chain);
  constexpr int kValues = 60;
  for (const auto& f : factors) {
    double sum = 0.0;
    for (const auto& wp : f->enumerate(kValues)) sum += wp.weight;
    EXPECT_TRUE(kinerr::testing::RelativelyNear(sum, 1.0, 1e-14));
  }
  std::vector<GridDensity> grids{make_cartesian_grid(-3.2, 3.2, 32, "m")};
  brute_force(factors, grids, {kValues, 2});
  // Each pose weight is (1/60)^3 to within 5 roundings (the 1/K values and two products), and
  // the compensated sum adds about 2 more: |total - 1| <= 8 * 2^-53.
  constexpr double kWeightSumTolerance = 8.0 * 0x1.0p-53;
  const double total_weight = grids[0].parameters.at("total_weight").get<double>();
  EXPECT_LE(std::abs(total_weight - 1.0), kWeightSumTolerance) << total_weight - 1.0;

  // K = 1: every joint at its median error, which is 0 for a wrapped normal: the nominal pose.
  brute_force(factors, grids, {1, 1});
  const SE2 nominal = chain.nominal_end_pose();  // (cos 30 + cos 60, sin 30 + sin 60 + 1)
  ASSERT_TRUE(
      kinerr::testing::RelativelyNear(nominal.x(), std::cos(pi / 6) + std::cos(pi / 3), 1e-14));
  ASSERT_TRUE(
      kinerr::testing::RelativelyNear(nominal.y(), std::sin(pi / 6) + std::sin(pi / 3) + 1, 1e-14));
  const GridDensity& d = grids[0];
  const long ix = cell_of(d.axes[0], nominal.x(), false),
             iy = cell_of(d.axes[1], nominal.y(), false);
  for (std::size_t i = 0; i < d.values.size(); ++i) {
    const double expected =
        i == static_cast<std::size_t>(ix * 32 + iy) ? 1.0 / d.cell_measure(i) : 0.0;
    ASSERT_TRUE(kinerr::testing::RelativelyNear(d.values[i], expected, 1e-14)) << "cell " << i;
  }
  EXPECT_EQ(d.parameters.at("poses").get<std::uint64_t>(), 1);
}

// The paper's arm (sigma^2 = 0.1): brute force with K values per joint against 4e6 Monte Carlo
// samples on a 16 x 16 grid over [-1, 3.2]^2, which leaves about 4.6 % of the mass outside.
//
// Bound: L1(BF, MC) <= L1(BF, exact) + L1(MC, exact).
//  - Monte Carlo: E L1 <= sum_i sqrt(p_i (1 - p_i) / N) (Jensen), with p_i taken from the brute
//    force; one sample moves at most 2/N of L1, so by McDiarmid's inequality L1 exceeds its mean
//    by t with probability at most exp(-N t^2 / 2): t = sqrt(2 ln(1e6) / N) for 1e-6.
//  - Brute force: a product-lattice quadrature, whose histogram error is first order in 1/K
//    (measured against 1.28e8 Monte Carlo samples: 0.66/K at K = 60, 0.59/K at K = 120, and
//    0.76/K to 0.79/K for K = 60..240 on a 16 x 16 grid over [-3.2, 3.2]^2). Allowed: 1.0/K.
constexpr double kLatticeL1PerValue = 1.0;
// The outside fraction differs by 1.7e-3 at K = 60 (0.10/K) in the same measurement; allowed 0.2/K.
constexpr double kLatticeOutsidePerValue = 0.2;

TEST(BruteForce, AgreesWithMonteCarloOnThePaperArm) {
  const SE2Chain chain = paper_chain(0.1);
  const auto factors = factorize(chain);
  constexpr std::uint64_t kSamples = 4'000'000;
  std::vector<GridDensity> mc{make_cartesian_grid(-1.0, 3.2, 16, "m")};
  monte_carlo(factors, mc, {kSamples, 77, 2});
  const double n = static_cast<double>(kSamples);
  EXPECT_TRUE(
      kinerr::testing::RelativelyNear(total_mass(mc[0]), 1.0 - outside_fraction(mc[0]), 1e-12));
  for (int k_values : {60, 120}) {
    std::vector<GridDensity> bf{make_cartesian_grid(-1.0, 3.2, 16, "m")};
    brute_force(factors, bf, {k_values, 2});
    EXPECT_TRUE(
        kinerr::testing::RelativelyNear(total_mass(bf[0]), 1.0 - outside_fraction(bf[0]), 1e-12));
    double noise = 0.0;
    for (std::size_t i = 0; i < bf[0].values.size(); ++i) {
      const double p = bf[0].values[i] * bf[0].cell_measure(i);
      noise += std::sqrt(p * (1 - p) / n);
    }
    const double deviation = std::sqrt(2 * std::log(1e6) / n);
    const double bound = kLatticeL1PerValue / k_values + noise + deviation;
    const double l1 = l1_distance(bf[0], mc[0]);
    EXPECT_LE(l1, bound) << "K = " << k_values;
    RecordProperty("l1_K" + std::to_string(k_values), std::to_string(l1));
    RecordProperty("bound_K" + std::to_string(k_values), std::to_string(bound));

    const double q = outside_fraction(mc[0]);
    EXPECT_LE(std::abs(outside_fraction(bf[0]) - q),
              kLatticeOutsidePerValue / k_values + kSigmas * std::sqrt(q * (1 - q) / n));
  }
}

// One run, several grids: the (x, y, theta) histogram's marginals are the (x, y) and theta
// histograms of the same samples.
TEST(MonteCarlo, GridsOfOneRunShareTheirSamples) {
  const auto factors = factorize(paper_chain(0.3));
  GridDensity full;
  full.kind = GridKind::cartesian_xytheta;
  const GridDensity xy_template = make_cartesian_grid(-3.2, 3.2, 12, "m");  // holds the workspace
  const GridDensity theta_template = make_orientation_grid(10);
  full.axes = {xy_template.axes[0], xy_template.axes[1], theta_template.axes[0]};
  std::vector<GridDensity> grids{xy_template, theta_template, full};
  monte_carlo(factors, grids, {300'000, 3, 2});
  const GridDensity &xy = grids[0], &theta = grids[1], &xyz = grids[2];
  std::vector<double> xy_sum(144, 0.0), theta_sum(10, 0.0);
  for (std::size_t i = 0; i < 144; ++i)
    for (std::size_t t = 0; t < 10; ++t) {
      const double v = xyz.values[i * 10 + t];
      xy_sum[i] += v * theta.axes[0].step;
      theta_sum[t] += v * xy.cell_measure(0);
    }
  for (std::size_t i = 0; i < 144; ++i)
    ASSERT_TRUE(kinerr::testing::RelativelyNear(xy_sum[i], xy.values[i], 1e-12, 1e-300)) << i;
  for (std::size_t t = 0; t < 10; ++t)
    ASSERT_TRUE(kinerr::testing::RelativelyNear(theta_sum[t], theta.values[t], 1e-12)) << t;
  EXPECT_EQ(outside_fraction(xyz), 0.0);
  EXPECT_EQ(outside_fraction(xy), 0.0);
}

TEST(MonteCarlo, OutsideSamplesCountInTheTotalButInNoCell) {
  constexpr double kStddev = 0.5;
  constexpr std::uint64_t kSamples = 1'000'000;
  const auto factors = factorize(chain_of({{1.0, 0.0, standard_joint(kStddev)}}));
  // x in [0, 2): the end point (cos e, sin e) is outside when |e| > pi/2.
  GridDensity half = make_cartesian_grid(0.0, 2.0, 10, "m");
  half.axes[1] = make_cartesian_grid(-2.0, 2.0, 10, "m").axes[1];
  half.allocate();
  std::vector<GridDensity> grids{half, make_polar_grid(2.0, 0.1, 5, 8, "m")};  // r >= 1.95
  monte_carlo(factors, grids, {kSamples, 8, 2});
  const double q =
      1.0 - simpson([&](double e) { return wrapped_normal_pdf(e, kStddev); }, -pi / 2, pi / 2);
  EXPECT_LE(std::abs(outside_fraction(grids[0]) - q), kSigmas * std::sqrt(q * (1 - q) / kSamples))
      << outside_fraction(grids[0]) << " vs " << q;
  EXPECT_TRUE(kinerr::testing::RelativelyNear(total_mass(grids[0]),
                                              1.0 - outside_fraction(grids[0]), 1e-12));
  EXPECT_EQ(outside_fraction(grids[1]), 1.0);
  for (double v : grids[1].values) EXPECT_EQ(v, 0.0);
}

TEST(MonteCarlo, ResultDoesNotDependOnTheThreadCount) {
  const SE2Chain chain = paper_chain(0.1);
  const auto factors = factorize(chain);
  const std::uint64_t samples = 3 * kMonteCarloBlockSize + 12345;  // a partial last block
  const auto run = [&](int threads, bool through_chain) {
    std::vector<GridDensity> grids{make_cartesian_grid(-3.2, 3.2, 40, "m"),
                                   make_polar_grid(0.05, 0.1, 32, 24, "m"),
                                   make_orientation_grid(20)};
    if (through_chain)
      monte_carlo(chain, grids, {samples, 12, threads});
    else
      monte_carlo(factors, grids, {samples, 12, threads});
    return grids;
  };
  for (bool through_chain : {false, true}) {
    const auto one = run(1, through_chain);
    for (int threads : {2, 3, 0}) {
      const auto other = run(threads, through_chain);
      for (std::size_t k = 0; k < one.size(); ++k) {
        EXPECT_EQ(one[k].values, other[k].values) << threads << " threads, grid " << k;
        EXPECT_EQ(one[k].parameters, other[k].parameters);
      }
    }
  }
}

TEST(BruteForce, ResultDoesNotDependOnTheThreadCount) {
  const auto factors = factorize(paper_chain(0.3));
  const auto run = [&](int threads) {
    // 50^3 = 125000 poses: several chunks per thread.
    std::vector<GridDensity> grids{make_cartesian_grid(-3.2, 3.2, 40, "m"),
                                   make_orientation_grid(20)};
    brute_force(factors, grids, {50, threads});
    return grids;
  };
  const auto one = run(1);
  for (int threads : {2, 3, 0}) {
    const auto other = run(threads);
    for (std::size_t k = 0; k < one.size(); ++k)
      EXPECT_EQ(one[k].values, other[k].values) << threads;
  }
}

TEST(MonteCarlo, SeedChangesTheSamplesButNotTheDistribution) {
  const auto factors = factorize(paper_chain(0.1));
  constexpr std::uint64_t kSamples = 1'000'000;
  std::vector<GridDensity> a{make_cartesian_grid(-3.2, 3.2, 16, "m")}, b = a;
  monte_carlo(factors, a, {kSamples, 1, 2});
  monte_carlo(factors, b, {kSamples, 2, 2});
  EXPECT_NE(a[0].values, b[0].values);
  // Two independent estimates: E L1 <= 2 sum sqrt(p (1 - p) / N) plus a McDiarmid deviation
  // sqrt(2 ln(1e6) / N) for each run (false alarm 2e-6).
  double noise = 0.0;
  for (std::size_t i = 0; i < a[0].values.size(); ++i) {
    const double p = a[0].values[i] * a[0].cell_measure(i);
    noise += 2 * std::sqrt(p * (1 - p) / kSamples);
  }
  EXPECT_LE(l1_distance(a[0], b[0]), noise + 2 * std::sqrt(2 * std::log(1e6) / kSamples));
}

TEST(Sampling, BadInputThrows) {
  const auto factors = factorize(paper_chain(0.1));
  std::vector<GridDensity> grids{make_cartesian_grid(-3.2, 3.2, 8, "m")};
  EXPECT_THROW(monte_carlo(factors, grids, {0, 1, 1}), InvalidInput);
  EXPECT_THROW(monte_carlo(factors, grids, {100, 1, -1}), InvalidInput);
  try {
    monte_carlo(factors, grids, {kMaxMonteCarloSamples + 1, 1, 1});
    ADD_FAILURE() << "expected ResourceLimit";
  } catch (const ResourceLimit& e) {
    EXPECT_NE(std::string(e.what()).find(std::to_string(kMaxMonteCarloSamples + 1)),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(brute_force(factors, grids, {0, 1}), InvalidInput);
  EXPECT_THROW(brute_force(factors, grids, {-3, 1}), InvalidInput);
  try {
    brute_force(factors, grids, {10000, 1});  // 10^12 poses
    ADD_FAILURE() << "expected ResourceLimit";
  } catch (const ResourceLimit& e) {
    EXPECT_NE(std::string(e.what()).find("10000^3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(brute_force(factorize(chain_of({{1.0, 0.0, standard_joint(0.1)}})), grids,
                           {static_cast<int>(kMaxBruteForceSamplesPerFactor) + 1, 1}),
               ResourceLimit);

  std::vector<SE2FactorPtr> with_null = factors;
  with_null.push_back(nullptr);
  EXPECT_THROW(monte_carlo(with_null, grids, {100, 1, 1}), InvalidInput);
  EXPECT_THROW(brute_force(with_null, grids, {3, 1}), InvalidInput);

  std::vector<GridDensity> none;
  EXPECT_THROW(monte_carlo(factors, none, {100, 1, 1}), InvalidInput);
  std::vector<GridDensity> wrong_axes{make_cartesian_grid(-1, 1, 4, "m")};
  wrong_axes[0].axes.pop_back();
  EXPECT_THROW(monte_carlo(factors, wrong_axes, {100, 1, 1}), InvalidInput);
  std::vector<GridDensity> bad_step{make_cartesian_grid(-1, 1, 4, "m")};
  bad_step[0].axes[0].step = -0.5;
  EXPECT_THROW(brute_force(factors, bad_step, {3, 1}), InvalidInput);
  std::vector<GridDensity> too_much_phi{make_polar_grid(0.0, 0.1, 4, 8, "m")};
  too_much_phi[0].axes[1].count = 9;  // 9 cells of 2 pi / 8
  EXPECT_THROW(monte_carlo(factors, too_much_phi, {100, 1, 1}), InvalidInput);
  std::vector<GridDensity> negative_r{make_polar_grid(0.0, 0.1, 4, 8, "m")};
  negative_r[0].axes[0].start = -0.1;
  EXPECT_THROW(monte_carlo(factors, negative_r, {100, 1, 1}), InvalidInput);

  SE2Chain broken = paper_chain(0.1);
  broken.links[1].length = -1.0;
  EXPECT_THROW(monte_carlo(broken, grids, {100, 1, 1}), InvalidInput);
}

}  // namespace
