// SE(3) ball queries against closed forms: one joint turning a point at radius r moves it by
// 2 r |sin(e/2)| and rotates it by |e|, so P(|x - x0| < eps [, angle < delta]) =
// P(|e| < min(2 asin(eps / 2r), delta)) = erf(min(...) / (s sqrt 2)) for e ~ N(0, s^2) (the wrap
// changes nothing at s = 0.2). Pseudo-random, Sobol' and the Gaussian model must all agree.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se3/queries.hpp"

namespace kinerr {
namespace {

// Family-wise over the 3 x 3 x 2 comparisons below: two-sided 1e-4 / 18, z = 4.5 (normal),
// 5.6 for the Sobol' replicates (t with 15 degrees of freedom).
constexpr double kZ = 4.5, kT = 5.6;

TEST(SE3Queries, BallProbabilitiesMatchTheOneJointClosedForm) {
  const double r = 0.5, s = 0.2;
  std::vector<DHRow> rows(1);
  rows[0].a = r;
  rows[0].alpha = 0.4;
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  chain.base = se3_exp((Vector6d() << 0.1, 0.2, 0.3, 0.2, -0.1, 0.3).finished());
  chain.joints[0].q = 0.8;
  chain.joints[0].angle_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(s));
  const SE3 nominal = chain.nominal();
  std::vector<SE3BallQuery> queries;
  std::vector<double> expected;
  for (double eps : {0.02, 0.05, 0.1}) {
    for (double delta : {std::numeric_limits<double>::infinity(), 0.06}) {
      queries.push_back({nominal.translation(), eps, delta});
      const double limit = std::min(2.0 * std::asin(eps / (2.0 * r)), delta);
      expected.push_back(std::erf(limit / (s * std::sqrt(2.0))));
    }
  }
  const auto mc = ball_probabilities(chain, queries, {400000, 17, 2});
  SE3SamplingOptions qmc{16384, 17, 2};
  qmc.points = SE3SamplingOptions::Points::sobol;
  const auto rq = ball_probabilities(chain, queries, qmc);
  const SE3Gaussian g = propagate_gaussian(chain, SE3GaussianOrder::first);
  const auto ga = ball_probabilities(g, nominal, queries, {400000, 23, 1});
  for (std::size_t k = 0; k < queries.size(); ++k) {
    EXPECT_NEAR(mc[k].probability, expected[k], kZ * mc[k].standard_error) << k;
    EXPECT_NEAR(rq[k].probability, expected[k], kT * rq[k].standard_error + 1e-12) << k;
    EXPECT_NEAR(ga[k].probability, expected[k], kZ * ga[k].standard_error) << k;
    EXPECT_GT(mc[k].standard_error, 0.0);
  }
}

TEST(SE3Queries, BadQueriesNameTheField) {
  SE3Chain chain = dh_chain(std::vector<DHRow>(1), DHConvention::standard);
  try {
    ball_probabilities(chain, {{Eigen::Vector3d::Zero(), -1.0}}, {100, 1, 1});
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "queries[0].radius");
  }
}

}  // namespace
}  // namespace kinerr
