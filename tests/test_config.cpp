// Configuration files: the shipped examples parse to the paper's configuration, and each kind of
// bad input is refused with a message that names the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "kinerr/config.hpp"
#include "kinerr/errors.hpp"
#include "kinerr/run.hpp"

namespace {

using kinerr::ConfigError;
using kinerr::parse_run_config;

const std::string kMinimal = R"(
name: small
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 5}}
grids:
  orientation: {count: 16}
)";

/// Parses `text` and returns the ConfigError message, or "" if it parsed.
std::string error_of(const std::string& text) {
  try {
    parse_run_config(text, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, ShippedPaperExamplesMatchTheBuiltInPaperConfiguration) {
  for (const auto& [file, sigma2] : {std::pair{"paper-figure2.yaml", 0.1}, std::pair{"paper-figure3.yaml", 0.3}}) {
    const auto config = kinerr::load_run_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + file);
    const auto paper = kinerr::paper_run_config(sigma2);
    ASSERT_EQ(config.chain.links.size(), 3u);
    for (const auto& link : config.chain.links) {
      EXPECT_DOUBLE_EQ(link.length, 1.0);
      EXPECT_NEAR(link.nominal_angle, std::numbers::pi / 6, 1e-15);
      const auto coefficient = link.joint_error->fourier_coefficient(3).real();
      EXPECT_NEAR(coefficient, std::exp(-9.0 * sigma2), 1e-15) << "eq. 9 convention: c_n = exp(-n^2 sigma2)";
    }
    EXPECT_EQ(config.fourier_spec.band_limit, paper.fourier_spec.band_limit);
    EXPECT_EQ(config.fourier_spec.quadrature.nodes, paper.fourier_spec.quadrature.nodes);
    EXPECT_EQ(config.fourier_spec.quadrature.weights, paper.fourier_spec.quadrature.weights);
    ASSERT_TRUE(config.brute_force.has_value());
    EXPECT_EQ(config.brute_force->samples_per_factor, 60);
    ASSERT_TRUE(config.cartesian.has_value());
    EXPECT_EQ(config.cartesian->x_count, paper.cartesian->x_count);
  }
}

TEST(Config, UnitsConvertAngles) {
  const auto deg = parse_run_config(kMinimal, "t.yaml");
  EXPECT_NEAR(deg.chain.links[0].nominal_angle, std::numbers::pi / 6, 1e-15);
  const auto* model = dynamic_cast<const kinerr::WrappedNormal*>(deg.chain.links[0].joint_error.get());
  ASSERT_NE(model, nullptr);
  EXPECT_NEAR(model->stddev(), 5 * std::numbers::pi / 180, 1e-15);
  const auto rad = parse_run_config("units: {angle: rad}\n" + kMinimal, "t.yaml");
  EXPECT_NEAR(rad.chain.links[0].nominal_angle, 30.0, 1e-15);
}

TEST(Config, RepeatBuildsLongChains) {
  const auto c = parse_run_config(R"(
chain:
  repeat: 4
  links: [{length: 0.5, nominal_angle: 10}, {length: 0.25}]
grids: {orientation: {count: 8}}
)", "t.yaml");
  EXPECT_EQ(c.chain.links.size(), 8u);
  EXPECT_DOUBLE_EQ(c.chain.reach(), 3.0);
  EXPECT_EQ(c.chain.links[0].joint_error, nullptr) << "no joint_error means an exact joint";
}

struct BadCase {
  const char* name;
  std::string text;
  const char* must_mention;
};

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, IsRefusedNamingTheField) {
  const std::string message = error_of(GetParam().text);
  ASSERT_FALSE(message.empty()) << "accepted: " << GetParam().text;
  EXPECT_NE(message.find("test.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find(GetParam().must_mention), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

std::string with_link(const std::string& link) {
  return "chain:\n  links:\n    - " + link + "\ngrids: {orientation: {count: 8}}\n";
}

INSTANTIATE_TEST_SUITE_P(
    Rules, BadConfig,
    ::testing::Values(
        BadCase{"malformed", "chain: [unclosed\n", "malformed YAML"},
        BadCase{"empty", "", "empty"},
        BadCase{"unknown_top_key", kMinimal + "colour: red\n", "colour"},
        BadCase{"unknown_link_key", with_link("{length: 1, lenght: 2}"), "links[0].lenght"},
        BadCase{"missing_links", "chain: {}\ngrids: {orientation: {count: 8}}\n", "links"},
        BadCase{"empty_links", "chain: {links: []}\ngrids: {orientation: {count: 8}}\n", "links"},
        BadCase{"negative_length", with_link("{length: -1}"), "links[0].length"},
        BadCase{"nan_length", with_link("{length: .nan}"), "links[0].length"},
        BadCase{"text_length", with_link("{length: long}"), "links[0].length"},
        BadCase{"unknown_family", with_link("{length: 1, joint_error: {family: gaussian}}"), "joint_error.family"},
        BadCase{"negative_stddev", with_link("{length: 1, joint_error: {family: wrapped_normal, stddev: -2}}"),
                "joint_error.stddev"},
        BadCase{"zero_sigma2", with_link("{length: 1, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0}}"),
                "joint_error.sigma2"},
        BadCase{"missing_stddev", with_link("{length: 1, joint_error: {family: wrapped_normal}}"), "stddev"},
        BadCase{"stddev_for_paper_family",
                with_link("{length: 1, joint_error: {family: wrapped_normal_paper_eq9, stddev: 2}}"),
                "joint_error.stddev"},
        BadCase{"unknown_unit", "units: {length: furlong}\n" + kMinimal, "units.length"},
        BadCase{"band_limit_negative", kMinimal + "fourier: {band_limit: -1}\n", "fourier.band_limit"},
        BadCase{"band_limit_fraction", kMinimal + "fourier: {band_limit: 2.5}\n", "fourier.band_limit"},
        BadCase{"p_step_zero", kMinimal + "fourier: {p_grid: {rule: paper_uniform, step: 0, count: 3}}\n",
                "fourier.p_grid.step"},
        BadCase{"p_rule_unknown", kMinimal + "fourier: {p_grid: {rule: simpson, step: 1, count: 3}}\n",
                "fourier.p_grid.rule"},
        BadCase{"grid_reversed", "chain: {links: [{length: 1}]}\ngrids: {cartesian: {x: [1, -1], y: [-1, 1], count: 4}}\n",
                "grids.cartesian.x"},
        BadCase{"grid_zero_count", "chain: {links: [{length: 1}]}\ngrids: {polar: {r_max: 1, r_count: 0, phi_count: 4}}\n",
                "grids.polar.r_count"},
        BadCase{"no_grid", "chain: {links: [{length: 1}]}\ngrids: {}\n", "grids"},
        BadCase{"mc_zero_samples", kMinimal + "methods: {monte_carlo: {samples: 0}}\n", "methods.monte_carlo.samples"},
        BadCase{"no_method", kMinimal + "methods: {fourier: false}\n", "methods"},
        BadCase{"not_a_bool", kMinimal + "outputs: {png: maybe}\n", "outputs.png"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Config, MissingFileIsAConfigError) {
  EXPECT_THROW(kinerr::load_run_config("/nonexistent/kinerr.yaml"), ConfigError);
}

}  // namespace
