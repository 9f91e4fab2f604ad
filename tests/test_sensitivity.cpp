// Spread gradients of the tolerance queries (se2/sensitivity.hpp, circle/spread.hpp): every
// family's dc_n/ds against central differences of its own c_n, the whole query gradient against
// central differences of the query, and the query values against answer_queries() (an
// independent implementation, itself tested against Monte Carlo in test_queries.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/circle/spread.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/sensitivity.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;

// c_n: the five-point central difference with h = 1e-3 s, truncation h^4 |c^(5)| / 30 (c^(5) s^5
// <~ (n s)^5 ~ 1e4 for the n and s used: ~3e-9 of s^-1) and rounding ~1e-16 / h; 1e-8 of
// max|dc/ds| bounds both.
constexpr double kCoefficientStep = 1e-3;
constexpr double kCoefficientTolerance = 1e-8;
// Queries: the three-point central difference with h = 1e-4 s (below).
constexpr double kRelativeStep = 1e-4;

std::vector<AngleErrorModelPtr> families() {
  return {std::make_shared<WrappedNormal>(WrappedNormal::standard(0.3)),
          std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(0.05)),
          std::make_shared<VonMises>(12.0),
          std::make_shared<UniformBacklash>(0.7),
          std::make_shared<WrappedCauchy>(WrappedCauchy::from_scale(0.15)),
          std::make_shared<ShiftedAngleError>(std::make_shared<UniformBacklash>(0.4), 0.2)};
}

TEST(Spread, CoefficientDerivativesMatchCentralDifferences) {
  for (const auto& model : families()) {
    const double s = *angle_spread(*model), h = kCoefficientStep * s;
    const auto up = with_angle_spread(*model, s + h), down = with_angle_spread(*model, s - h);
    const auto up2 = with_angle_spread(*model, s + 2 * h),
               down2 = with_angle_spread(*model, s - 2 * h);
    EXPECT_EQ(model->describe().value("family", ""), up->describe().value("family", ""));
    double scale = 0.0;
    std::vector<std::complex<double>> exact, fd;
    for (int n : {0, 1, 2, 3, 5, 8, -4, 13}) {
      exact.push_back(fourier_coefficient_derivative(*model, n));
      fd.push_back((8.0 * (up->fourier_coefficient(n) - down->fourier_coefficient(n)) -
                    (up2->fourier_coefficient(n) - down2->fourier_coefficient(n))) /
                   (12.0 * h));
      scale = std::max(scale, std::abs(exact.back()));
    }
    ASSERT_GT(scale, 0.0);
    for (std::size_t i = 0; i < exact.size(); ++i)
      EXPECT_LT(std::abs(exact[i] - fd[i]), kCoefficientTolerance * scale)
          << model->describe().value("family", "") << " #" << i << " exact " << exact[i] << " fd "
          << fd[i];
  }
}

TEST(Spread, SpreadRoundTripsAndRefusals) {
  for (const auto& model : families()) {
    const double s = *angle_spread(*model);
    EXPECT_NEAR(*angle_spread(*with_angle_spread(*model, 1.5 * s)), 1.5 * s, 1e-14 * s);
    EXPECT_FALSE(angle_spread_name(*model).empty());
  }
  const MixtureAngleError mixture(
      {{0.5, std::make_shared<UniformBacklash>(0.2)}, {0.5, std::make_shared<VonMises>(5.0)}});
  EXPECT_FALSE(angle_spread(mixture));
  EXPECT_THROW(with_angle_spread(mixture, 0.1), InvalidInput);
  EXPECT_THROW(fourier_coefficient_derivative(mixture, 1), InvalidInput);
  EXPECT_THROW(with_angle_spread(UniformBacklash(0.2), -1.0), InvalidInput);
}

/// Four links with every family allocation varies and both length families.
SE2Chain mixed_chain() {
  SE2Chain c;
  const double lengths[4] = {0.8, 0.7, 0.6, 0.5};
  const double angles[4] = {0.3, 0.6, -0.4, 0.8};
  const AngleErrorModelPtr joints[4] = {
      std::make_shared<WrappedNormal>(WrappedNormal::standard(0.12)),
      std::make_shared<UniformBacklash>(0.3), std::make_shared<VonMises>(60.0),
      std::make_shared<WrappedCauchy>(WrappedCauchy::from_scale(0.05))};
  for (int i = 0; i < 4; ++i)
    c.links.push_back({lengths[i], angles[i], joints[i], nullptr, nullptr});
  c.links[0].length_error = std::make_shared<NormalLengthError>(0.03);
  c.links[3].length_error = std::make_shared<UniformLengthError>(0.08);
  c.base = SE2(0.1, -0.2, 0.05);
  return c;
}

std::vector<SpreadParameter> all_parameters() {
  using K = SpreadParameter::Kind;
  return {{K::joint, 0}, {K::joint, 1},  {K::joint, 2},
          {K::joint, 3}, {K::length, 0}, {K::length, 3}};
}

const SE2SpectrumPlan& plan() {
  static const SE2SpectrumPlan p(30, RadialQuadrature::gauss_legendre(60.0, 24, 10));
  return p;
}

// Query gradients: step h = 1e-4 s again; P is computed to ~1e-15, so rounding adds
// ~1e-15 / (2e-4 s) <= 1e-9 for s >= 0.01, and truncation h^2 |P'''| / 6 <= 1e-8 s^2 |P'''|.
// 1e-6 of the largest |dP/ds| s bounds both with room.
constexpr double kGradientTolerance = 1e-6;

void expect_gradient_matches(const ToleranceQuery& query) {
  const SE2Chain chain = mixed_chain();
  const auto params = all_parameters();
  const QueryGradient g = tolerance_query(plan(), chain, query, params);
  ASSERT_EQ(g.gradient.size(), params.size());
  EXPECT_GT(g.value, 0.05);
  EXPECT_LT(g.value, 0.99);
  std::vector<double> spreads;
  for (const auto& p : params) spreads.push_back(spread_value(chain, p));
  double scale = 0.0;
  std::vector<double> fd(params.size());
  for (std::size_t a = 0; a < params.size(); ++a) {
    const double h = kRelativeStep * spreads[a];
    auto at = [&](double s) {
      std::vector<double> v = spreads;
      v[a] = s;
      return tolerance_query(plan(), with_spreads(chain, params, v), query).value;
    };
    fd[a] = (at(spreads[a] + h) - at(spreads[a] - h)) / (2.0 * h);
    scale = std::max(scale, std::abs(g.gradient[a]) * spreads[a]);
  }
  for (std::size_t a = 0; a < params.size(); ++a) {
    EXPECT_LT(std::abs(g.gradient[a] - fd[a]) * spreads[a], kGradientTolerance * scale)
        << "parameter " << a << ": gradient " << g.gradient[a] << ", central difference " << fd[a];
    EXPECT_LT(g.gradient[a], 0.0) << "a wider spread must lower P, parameter " << a;
  }
}

TEST(Sensitivity, DiscGradientMatchesCentralDifferences) {
  const SE2Chain chain = mixed_chain();
  ToleranceQuery q;
  q.target = chain.nominal_end_pose().translation();
  q.eps = 0.12;
  expect_gradient_matches(q);
}

TEST(Sensitivity, JointGradientMatchesCentralDifferences) {
  const SE2Chain chain = mixed_chain();
  ToleranceQuery q;
  const SE2 nominal = chain.nominal_end_pose();
  q.target = nominal.translation() + Eigen::Vector2d(0.02, -0.01);
  q.theta0 = nominal.theta() + 0.05;
  q.eps = 0.15;
  q.delta = 0.2;
  expect_gradient_matches(q);
}

// The values against answer_queries(): the same sums computed by another code path (row
// products through position_row and propagate); they agree to rounding, 1e-12.
TEST(Sensitivity, ValuesEqualTheQueryAnswers) {
  const SE2Chain chain = mixed_chain();
  const SE2 nominal = chain.nominal_end_pose();
  QuerySpec spec;
  spec.target = SE2(nominal.x() + 0.02, nominal.y() - 0.01, nominal.theta() + 0.05);
  spec.eps = {0.15};
  spec.delta = {0.2};
  spec.radius_probabilities = {};
  spec.hdr_probabilities = {};
  spec.moments = false;
  spec.joint_tolerance = 1e-12;
  const QueryAnswers a = answer_queries(plan(), base_frame_model(chain), spec);
  ToleranceQuery q;
  q.target = spec.target.translation();
  q.theta0 = spec.target.theta();
  q.eps = 0.15;
  q.joint_tolerance = 1e-12;
  EXPECT_NEAR(tolerance_query(plan(), chain, q).value, a.disc[0].probability, 1e-12);
  q.delta = 0.2;
  EXPECT_NEAR(tolerance_query(plan(), chain, q).value, a.joint[0].probability, 1e-12);
}

// A cached length factor is the same object with its tables filled: bit-identical answers, and
// a second call reuses it.
TEST(Sensitivity, CachedLengthFactorsGiveTheSameAnswers) {
  const SE2Chain chain = mixed_chain();
  ToleranceQuery q;
  q.target = chain.nominal_end_pose().translation();
  q.eps = 0.12;
  const auto params = all_parameters();
  LengthFactorCache cache;
  const QueryGradient plain = tolerance_query(plan(), chain, q, params);
  const QueryGradient first = tolerance_query(plan(), chain, q, params, &cache);
  const QueryGradient second = tolerance_query(plan(), chain, q, params, &cache);
  EXPECT_EQ(plain.value, first.value);
  EXPECT_EQ(first.value, second.value);
  EXPECT_EQ(plain.gradient, second.gradient);
  EXPECT_EQ(cache.get(chain.links[0].length, chain.links[0].length_error),
            cache.get(chain.links[0].length, chain.links[0].length_error));
}

TEST(Sensitivity, RefusesParametersTheChainLacks) {
  SE2Chain chain = mixed_chain();
  ToleranceQuery q;
  q.eps = 0.1;
  using K = SpreadParameter::Kind;
  const std::vector<SpreadParameter> length1{{K::length, 1}}, link9{{K::joint, 9}};
  EXPECT_THROW(tolerance_query(plan(), chain, q, length1), InvalidInput);
  EXPECT_THROW(tolerance_query(plan(), chain, q, link9), InvalidInput);
  chain.links[1].joint_error = nullptr;
  const std::vector<SpreadParameter> joint1{{K::joint, 1}};
  EXPECT_THROW(tolerance_query(plan(), chain, q, joint1), InvalidInput);
  q.eps = -1.0;
  EXPECT_THROW(tolerance_query(plan(), chain, q), InvalidInput);
}

}  // namespace
