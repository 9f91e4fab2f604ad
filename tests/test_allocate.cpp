// Tolerance allocation (app/allocate.hpp) against independent references on a cheap 2R arm:
// the continuous optimum against a brute-force search along the feasible boundary (bisection on
// one spread for each value of the other, golden-section on the cost), the grade search against
// exhaustive enumeration of every combination, and the certificate's Monte Carlo for a joint
// (position and orientation) requirement and for a link-length variable.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "kinerr/app/allocate.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/sensitivity.hpp"

namespace {

using namespace kinerr;
constexpr double deg = 3.14159265358979323846 / 180.0;

// Spreads >= 15 deg: c_n < 1e-16 beyond n = 33 (M = 36); p_max = 25 resolves position spreads
// >= 0.3; 25 panels of 10 points integrate distances up to ~6 (the arm reaches 1.7).
const char* kArm = R"(name: two-r
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 20, joint_error: {family: wrapped_normal, stddev: 15}, length_error: {family: normal, stddev: 0.05}}
    - {length: 0.7, nominal_angle: 70, joint_error: {family: wrapped_normal, stddev: 15}}
fourier:
  band_limit: 36
  p_grid: {rule: gauss_legendre, p_max: 25, panels: 25, order: 10}
methods:
  fourier: true
)";

AllocateConfig config(const std::string& section) {
  return parse_allocate_config(std::string(kArm) + section, "test.yaml");
}

/// P at the configuration's single pose for spreads (rad) of its variables.
double probability(const AllocateConfig& c, const std::vector<double>& spreads) {
  static const SE2SpectrumPlan plan(36, RadialQuadrature::gauss_legendre(25.0, 25, 10));
  std::vector<SpreadParameter> params;
  for (const auto& v : c.allocate.variables) params.push_back(v.parameter);
  const SE2Chain chain = with_spreads(c.run.chain, params, spreads);
  static LengthFactorCache cache;  // the fixed length error's tables, shared by the calls
  ToleranceQuery q;
  const SE2 nominal = chain.nominal_end_pose();
  q.target = nominal.translation();
  q.theta0 = nominal.theta();
  q.eps = c.allocate.eps;
  q.delta = c.allocate.delta;
  return tolerance_query(plan, chain, q, {}, &cache).value;
}

TEST(Allocate, ContinuousOptimumMatchesABoundarySearch) {
  const AllocateConfig c = config(R"(allocate:
  requirement: {eps: 1.0, probability: 0.95}
  margin: 0
  variables:
    - {joint: 1, bounds: [15, 60], cost: {coefficient: 2, exponent: 1}}
    - {joint: 2, bounds: [15, 60], cost: {coefficient: 1, exponent: 2}}
  certificate: {samples: 100000, seed: 3}
)");
  const AllocationResult r = allocate(c);
  const double target = c.allocate.target();
  EXPECT_GE(r.best.min_probability, target);
  EXPECT_LE(r.best.min_probability, target + 1e-4);
  EXPECT_TRUE(r.certified());
  // Reference: for s1 on the boundary's range, s2(s1) by bisection (P falls with s2), then the
  // cheapest s1 by golden section on the cost along the boundary.
  const auto& v = c.allocate.variables;
  auto boundary = [&](double s1) {
    double lo = v[1].lower, hi = v[1].upper;
    if (probability(c, {s1, lo}) < target) return -1.0;
    if (probability(c, {s1, hi}) >= target) return hi;
    for (int i = 0; i < 24; ++i) {  // s2 to 1e-7 relative
      const double mid = std::sqrt(lo * hi);
      (probability(c, {s1, mid}) >= target ? lo : hi) = mid;
    }
    return lo;
  };
  auto cost = [&](double s1) {
    const double s2 = boundary(s1);
    return s2 < 0 ? 1e300 : v[0].cost(s1) + v[1].cost(s2);
  };
  // The feasible range of s1: up to the largest s1 feasible with s2 at its lower bound.
  double a = std::log(v[0].lower), b = std::log(v[0].upper);
  if (boundary(std::exp(b)) < 0) {
    double lo = a, hi = b;
    for (int i = 0; i < 16; ++i) {
      const double mid = 0.5 * (lo + hi);
      (boundary(std::exp(mid)) >= 0 ? lo : hi) = mid;
    }
    b = lo;
  }
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = cost(std::exp(x1)),
         f2 = cost(std::exp(x2));
  for (int i = 0; i < 18; ++i) {  // the bracket to 2e-4 in log s1: cost within ~1e-7
    if (f1 < f2)
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = cost(std::exp(x1));
    else
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = cost(std::exp(x2));
  }
  const double reference = std::min(f1, f2);
  // The optimiser stops when a step gains < 1e-4 of the cost; the reference is exact to ~1e-6.
  EXPECT_LE(r.best.cost, reference * (1.0 + 2e-3)) << "reference " << reference;
  EXPECT_GE(r.best.cost, reference * (1.0 - 1e-4)) << "cheaper than the boundary allows";
}

TEST(Allocate, GradeSearchMatchesExhaustiveEnumeration) {
  const AllocateConfig c = config(R"(allocate:
  requirement: {eps: 0.8, probability: 0.9}
  margin: 0.001
  variables:
    - {joint: 1, grades: [[15, 30], [20, 18], [25, 11], [35, 6]]}
    - {joint: 2, grades: [[15, 20], [20, 12], [25, 8], [35, 3]]}
    - {link: 1, grades: [[0.02, 9], [0.05, 5], [0.1, 2]]}
  certificate: {samples: 100000, seed: 5}
)");
  const AllocationResult r = allocate(c);
  const auto& v = c.allocate.variables;
  double best = 1e300;
  for (const auto& g0 : v[0].grades)
    for (const auto& g1 : v[1].grades)
      for (const auto& g2 : v[2].grades) {
        const double price = g0.second + g1.second + g2.second;
        if (price < best && probability(c, {g0.first, g1.first, g2.first}) >= c.allocate.target())
          best = price;
      }
  EXPECT_EQ(r.best.cost, best);
  EXPECT_GE(r.best.min_probability, c.allocate.target());
  EXPECT_TRUE(r.certified());
}

/// The certificate's own rule, and agreement within 4.4 SE (the family-wise limit for the
/// handful of comparisons in this file at alpha = 1e-4).
void expect_certified(const AllocationResult& r) {
  ASSERT_FALSE(r.certificate.empty());
  for (const auto& cert : r.certificate) {
    EXPECT_TRUE(cert.holds);
    EXPECT_LT(std::abs(cert.fourier - cert.monte_carlo), 4.4 * cert.standard_error)
        << "pose " << cert.pose << ": Fourier " << cert.fourier << ", MC " << cert.monte_carlo;
  }
}

TEST(Allocate, JointRequirementIsCertified) {
  const AllocateConfig c = config(R"(allocate:
  requirement: {eps: 1.0, probability: 0.9, delta: 40}
  variables:
    - {joint: 1, bounds: [15, 60]}
    - {joint: 2, bounds: [15, 60]}
  certificate: {samples: 200000, seed: 9}
)");
  const AllocationResult r = allocate(c);
  EXPECT_GE(r.best.min_probability, c.allocate.target());
  expect_certified(r);
  ASSERT_EQ(r.stack_ups.size(), 2u);
  EXPECT_EQ(r.stack_ups[0].method, "worst_case");
  EXPECT_EQ(r.stack_ups[1].method, "rss");
}

TEST(Allocate, LengthVariableIsCertified) {
  const AllocateConfig c = config(R"(allocate:
  requirement: {eps: 1.0, probability: 0.9}
  variables:
    - {joint: 1, bounds: [15, 60]}
    - {link: 1, bounds: [0.01, 0.5], cost: {coefficient: 0.05, exponent: 1}}
  certificate: {samples: 200000, seed: 13}
)");
  const AllocationResult r = allocate(c);
  EXPECT_GE(r.best.min_probability, c.allocate.target());
  EXPECT_GT(r.best.spreads[1], 0.01);  // the length tolerance is a real trade, not at a bound
  EXPECT_LT(r.best.spreads[1], 0.5);
  expect_certified(r);
}

TEST(Allocate, RefusesAnUnreachableRequirement) {
  const AllocateConfig c = config(R"(allocate:
  requirement: {eps: 0.01, probability: 0.99}
  variables: [{joint: 1, bounds: [10, 20]}]
)");
  EXPECT_THROW(allocate(c), InvalidInput);
}

}  // namespace
