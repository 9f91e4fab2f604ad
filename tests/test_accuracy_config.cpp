// The accuracy keys of `kinerr run` configurations (fourier.tolerance, p_max, window,
// singular_terms, clamp_support, nonnegative; methods.exact): parsing, the messages for misuse,
// and what a run then computes.
#include <gtest/gtest.h>

#include <string>

#include "kinerr/app/config.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/exact.hpp"

namespace {

const std::string kHead = R"(
name: t
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
  repeat: 3
grids:
  cartesian: {x: [-3.2, 3.2], y: [-3.2, 3.2], count: 40}
)";

kinerr::RunConfig parse(const std::string& extra) {
  return kinerr::parse_run_config(kHead + extra, "t.yaml");
}

std::string message_of(const std::string& extra) {
  try {
    parse(extra);
  } catch (const kinerr::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(AccuracyConfig, ParsesTheKeys) {
  const kinerr::RunConfig a = parse("fourier: {tolerance: 1e-4, nonnegative: true}\n");
  ASSERT_TRUE(a.fourier_spec.accuracy.tolerance.has_value());
  EXPECT_EQ(*a.fourier_spec.accuracy.tolerance, 1e-4);
  EXPECT_TRUE(a.fourier_spec.accuracy.nonnegative);
  const kinerr::RunConfig b = parse(
      "fourier: {band_limit: 14, p_max: 250, window: {kind: erfc, centre: 0.6, width: 0.05}, "
      "singular_terms: false, clamp_support: false}\nmethods: {fourier: true, exact: true}\n");
  EXPECT_EQ(*b.fourier_spec.accuracy.p_max, 250.0);
  EXPECT_EQ(b.fourier_spec.accuracy.window->kind, kinerr::WindowKind::erfc);
  EXPECT_EQ(b.fourier_spec.accuracy.window->centre, 0.6);
  EXPECT_FALSE(b.fourier_spec.accuracy.singular_terms);
  EXPECT_FALSE(b.fourier_spec.accuracy.clamp_support);
  EXPECT_TRUE(b.exact);
  // A window on an explicit p_grid tapers its weights.
  const kinerr::RunConfig c =
      parse("fourier: {p_grid: {rule: gauss_legendre, p_max: 40, panels: 4}, window: hann}\n");
  const auto& q = c.fourier_spec.quadrature;
  EXPECT_EQ(q.rule, "gauss_legendre+hann");
  const auto plain = kinerr::RadialQuadrature::gauss_legendre(40, 4, 10);
  for (std::size_t k = 0; k < q.size(); ++k)
    EXPECT_DOUBLE_EQ(q.weights[k],
                     plain.weights[k] * kinerr::RadialWindow::named("hann")(q.nodes[k] / 40.0));
  // exact alone is a method.
  EXPECT_NO_THROW(parse("methods: {fourier: false, exact: true}\n"));
}

TEST(AccuracyConfig, NamesTheFieldOfEveryMisuse) {
  EXPECT_NE(message_of("fourier: {tolerance: 1e-3, band_limit: 10}\n").find("fourier.tolerance"),
            std::string::npos);
  EXPECT_NE(message_of("fourier: {tolerance: 0.9}\n").find("must lie in [1e-10, 0.5]"),
            std::string::npos);
  EXPECT_NE(message_of("fourier: {p_max: 100, p_grid: {rule: trapezoid, step: 0.2, count: 9}}\n")
                .find("fourier.p_max"),
            std::string::npos);
  EXPECT_NE(message_of("fourier: {window: kaiser}\n").find("fourier.window"), std::string::npos);
  EXPECT_NE(message_of("fourier: {window: {kind: exponential, order: 0}}\n").find("window.order"),
            std::string::npos);
  EXPECT_NE(message_of("fourier: {singular_terms: false}\n").find("fourier.singular_terms"),
            std::string::npos);
  EXPECT_NE(message_of("fourier: {p_max: -5}\n").find("fourier.p_max"), std::string::npos);
  EXPECT_NE(message_of("methods: {exact: maybe}\n").find("methods.exact"), std::string::npos);
}

TEST(AccuracyConfig, RunReportsTheEstimateAndTheExactDensity) {
  const kinerr::RunConfig config = parse(
      "fourier: {tolerance: 1e-3, nonnegative: true}\nmethods: {fourier: true, exact: true}\n");
  const kinerr::RunResult result = kinerr::execute_run(config);
  const auto& fourier = result.densities.at(kinerr::Method::fourier, kinerr::GridName::cartesian);
  const auto& exact = result.densities.at(kinerr::Method::exact, kinerr::GridName::cartesian);
  ASSERT_TRUE(fourier.parameters.contains("error_estimate"));
  const double estimate = fourier.parameters["error_estimate"]["l1"].get<double>();
  EXPECT_LE(estimate, 1e-3);
  EXPECT_TRUE(fourier.parameters.contains("nonnegative"));
  EXPECT_EQ(kinerr::most_negative(fourier), 0.0);
  EXPECT_EQ(exact.method, "exact");
  // Point values on a 40 x 40 grid sample the plane's L1 error coarsely; it is of the estimate's
  // order (the estimate bounds the integral over the plane, measured in test_error_control).
  EXPECT_LT(kinerr::l1_distance(fourier, exact), 10.0 * estimate);
  EXPECT_NE(kinerr::format_summary(result).find("error estimate"), std::string::npos);

  kinerr::RunConfig four = config;
  four.chain = kinerr::paper_chain(0.1, 4);
  EXPECT_THROW(kinerr::execute_run(four), kinerr::InvalidInput);
}

}  // namespace
