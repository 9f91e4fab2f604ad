// Error control of the Fourier position density (include/kinerr/se2/accuracy.hpp,
// controlled_position()): on every case the true L1 error, against the exact reference or a run
// at 8 x p_max with a larger band limit, lies below the reported estimate and not more than 10x
// below it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/link_error.hpp"

namespace {

using kinerr::AccuracyOptions;
using kinerr::SE2;
using kinerr::SE2AccuratePosition;
using kinerr::SE2Chain;
using kinerr::SE2ExactDensity;

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

kinerr::AngleErrorModelPtr wn(double stddev_deg) {
  return std::make_shared<kinerr::WrappedNormal>(kinerr::WrappedNormal::standard(stddev_deg * deg));
}

SE2Chain general_arm() {
  SE2Chain chain;
  chain.base = SE2(0.3, -0.2, 20 * deg);
  chain.tool = SE2(0.1, 0.05, 15 * deg);
  chain.links = {{0.8, 25 * deg, wn(30)},
                 {0.5, -40 * deg, nullptr},
                 {0.6, 60 * deg, std::make_shared<kinerr::VonMises>(4.0)},
                 {0.45, 10 * deg, wn(35)}};
  return chain;
}

SE2Chain four_link_arm() {
  SE2Chain chain;
  for (int i = 0; i < 4; ++i) chain.links.push_back({0.6, 15 * deg, wn(15)});
  return chain;
}

SE2Chain five_link_arm() {
  SE2Chain chain;
  for (int i = 0; i < 5; ++i) chain.links.push_back({0.5, 20 * deg, wn(20)});
  return chain;
}

// ----- error control ---------------------------------------------------------------------------
struct ControlCase {
  const char* name;
  SE2Chain chain;
  double tolerance;
  bool exact_truth;  // else a run at 8 p_max with a larger band limit
  double max_p_max = 20000.0;
};

TEST(ErrorControl, EstimateHoldsAndIsWithinTenTimesTheTrueError) {
  SE2Chain length_error = kinerr::paper_chain(0.1, 3);
  length_error.links[1].length_error = std::make_shared<kinerr::NormalLengthError>(0.02);
  SE2Chain hard_two;  // stretched nominal pose: inverse-square-root boundary, slow convergence
  hard_two.links = {{0.7, 20 * deg, wn(25)}, {0.4, 10 * deg, wn(15)}};
  SE2Chain folded_two = hard_two;  // nearly folded: the inner circle r = 0.3 (not subtracted)
  folded_two.links[1].nominal_angle = 170 * deg;
  const std::vector<ControlCase> cases = {
      {"paper sigma2 0.1", kinerr::paper_chain(0.1, 3), 1e-3, true},
      {"paper sigma2 0.3", kinerr::paper_chain(0.3, 3), 1e-5, true},
      {"general 3R", general_arm(), 1e-4, true},
      {"2R, stretched", hard_two, 1e-2, true, 1500.0},
      {"2R, folded", folded_two, 1e-2, true, 4000.0},
      {"4R", four_link_arm(), 1e-2, false},
      {"5R", five_link_arm(), 1e-4, false},
      {"link length error", length_error, 1e-3, false},
  };
  for (const ControlCase& c : cases) {
    const kinerr::ControlledPosition result =
        kinerr::controlled_position(c.chain, c.tolerance, c.max_p_max);
    const auto& res = result.resolution;
    double truth;
    if (c.exact_truth) {
      const SE2ExactDensity exact(c.chain, kinerr::ExactOptions{1e-9, 0});
      truth = result.density->l1_distance_to(
          [&](double x, double y) { return exact.position(x, y); }, 8, 48);
    } else {
      AccuracyOptions finer = res.options;
      finer.p_max *= 8.0;
      finer.band_limit += 8;
      truth = result.density->l1_distance(SE2AccuratePosition(c.chain, finer));
    }
    std::printf(
        "  %-18s tol %.0e: M %d, p_max %.0f, estimate %.3e, true %.3e, true/estimate %.2f%s\n",
        c.name, c.tolerance, res.options.band_limit, res.options.p_max, res.error_estimate, truth,
        truth / res.error_estimate, res.reached ? "" : " (tolerance not reached)");
    EXPECT_LE(truth, res.error_estimate) << c.name;
    EXPECT_GE(truth, 0.1 * res.error_estimate) << c.name;
    EXPECT_EQ(res.reached, res.error_estimate <= c.tolerance) << c.name;
  }
}

TEST(ErrorControl, RefusesToleranceOutOfRange) {
  EXPECT_THROW(kinerr::controlled_position(kinerr::paper_chain(0.1, 3), 0.0), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::controlled_position(kinerr::paper_chain(0.1, 3), 0.9), kinerr::InvalidInput);
  AccuracyOptions bad;
  bad.p_max = -1.0;
  EXPECT_THROW(SE2AccuratePosition(kinerr::paper_chain(0.1, 3), bad), kinerr::InvalidInput);
}

// ----- joint densities with jumps and heavy tails ---------------------------------------------
// Issue 12's arms: the harmonics of a uniform backlash fall like 1/n, so no band limit truncates
// them to 1e-3; before, the p_max search ran for minutes and missed the tolerance by 10x.

SE2Chain backlash_2r() {  // 0.6 m at 25 deg, von Mises 4 deg; 0.4 m at 50 deg, backlash 6 deg
  SE2Chain chain;
  chain.links = {{0.6, 25 * deg, std::make_shared<kinerr::VonMises>(1.0 / (4 * deg * 4 * deg))},
                 {0.4, 50 * deg, std::make_shared<kinerr::UniformBacklash>(6 * deg)}};
  return chain;
}

TEST(ErrorControl, JumpsInTwoAndThreeJointChainsTakeTheExactRoute) {
  SE2Chain workspace;  // uniform 120 deg, uniform 90 deg at 45 deg, wrapped normal 10 deg
  workspace.links = {{0.5, 0.0, std::make_shared<kinerr::UniformBacklash>(120 * deg)},
                     {0.4, 45 * deg, std::make_shared<kinerr::UniformBacklash>(90 * deg)},
                     {0.2, 0.0, wn(10)}};
  for (const SE2Chain& chain : {backlash_2r(), workspace}) {
    const kinerr::ControlledPosition result = kinerr::controlled_position(chain, 1e-3);
    const auto& res = result.resolution;
    EXPECT_EQ(res.method, "exact");
    ASSERT_NE(result.exact, nullptr);
    EXPECT_EQ(result.density, nullptr);
    EXPECT_TRUE(res.reached);
    EXPECT_DOUBLE_EQ(res.error_estimate, kinerr::kExactEstimate);
    EXPECT_GT(res.angular_bound, 1e-4);  // why the Fourier route was not taken
    // The route's density is the exact reference (se2/exact.hpp, tested against Monte Carlo in
    // test_exact): the same values as a reference built here.
    const SE2ExactDensity reference(chain);
    for (double x : {0.3, 0.55, 0.8})
      EXPECT_DOUBLE_EQ(result.exact->position(x, 0.5 * x), reference.position(x, 0.5 * x));
  }
}

SE2Chain issue_4r() {  // issue 12's 4R arm: a backlash, a wrapped Cauchy, no exact density
  SE2Chain chain;
  chain.base = SE2(0.1, -0.2, 15 * deg);
  chain.tool = SE2(0.05, 0.02, 0.0);
  chain.links = {
      {0.5, 40 * deg, std::make_shared<kinerr::VonMises>(1.0 / (6 * deg * 6 * deg))},
      {0.4, -60 * deg, std::make_shared<kinerr::UniformBacklash>(10 * deg)},
      {0.3, 80 * deg,
       std::make_shared<kinerr::WrappedCauchy>(kinerr::WrappedCauchy::from_scale(2 * deg))},
      {0.2, 25 * deg, wn(3)}};
  return chain;
}

// Four or more joints with a jump: no band limit <= 160 truncates the backlash's 1/n harmonics
// provably, so the band is measured with p_max (both doubled per step). The estimate must bound
// the true error, here the distance to the run at twice the chosen p_max and band limit, whose
// own error is ~5x smaller (docs/accuracy.md: 2.6e-5 to a run at 4x against 1.2e-4 at 1e-3).
TEST(ErrorControl, JumpsBeyondThreeJointsAreMeasured) {
  SE2Chain chain;
  chain.base = SE2(0.1, -0.2, 15 * deg);
  chain.tool = SE2(0.05, 0.02, 0.0);
  chain.links = {{0.4, 30 * deg, wn(12)},
                 {0.3, -50 * deg, std::make_shared<kinerr::UniformBacklash>(20 * deg)},
                 {0.3, 60 * deg, wn(10)},
                 {0.2, 20 * deg, wn(12)}};
  const kinerr::ControlledPosition result = kinerr::controlled_position(chain, 1e-2);
  const auto& res = result.resolution;
  EXPECT_EQ(res.method, "fourier");
  ASSERT_NE(result.density, nullptr);
  EXPECT_TRUE(res.reached) << res.reason;
  EXPECT_GE(res.rationale["steps"].size(), 2u);
  EXPECT_GT(res.angular_bound, 1e-2);  // what the tails alone could prove
  AccuracyOptions finer = res.options;
  finer.p_max *= 2.0;
  finer.band_limit = std::min(2 * finer.band_limit, kinerr::kMaxBandLimit);
  const double truth = result.density->l1_distance(SE2AccuratePosition(chain, finer));
  std::printf("  4R backlash tol 1e-2: M %d, p_max %.0f, estimate %.3e, true %.3e, ratio %.2f\n",
              res.options.band_limit, res.options.p_max, res.error_estimate, truth,
              truth / res.error_estimate);
  EXPECT_LE(truth, res.error_estimate);
  EXPECT_LE(res.error_estimate, 1e-2);
}

TEST(ErrorControl, MeasuredBandSaysWhyAtItsCeiling) {
  // p_max capped below what the 4R arm's backlash needs: not reached, and the reason names the
  // ceiling and the joint.
  const kinerr::ControlledPosition result = kinerr::controlled_position(issue_4r(), 1e-3, 300.0);
  const auto& res = result.resolution;
  EXPECT_EQ(res.method, "fourier");
  ASSERT_NE(result.density, nullptr);
  EXPECT_FALSE(res.reached);
  EXPECT_GT(res.error_estimate, 1e-3);
  EXPECT_NE(res.reason.find("p_max reached its ceiling"), std::string::npos) << res.reason;
  EXPECT_NE(res.reason.find("links[1].joint_error"), std::string::npos) << res.reason;
  EXPECT_LE(res.options.p_max, 300.0);
}

}  // namespace
