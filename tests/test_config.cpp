// Configuration files: the shipped examples parse to the paper's configuration, and each kind of
// bad input is refused with a message that names the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "kinerr/app/config.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/link_error.hpp"

namespace {

using kinerr::ConfigError;
using kinerr::parse_run_config;

// Units are required in every file; kBody is a file without them.
const std::string kUnits = "units: {length: m, angle: deg}\n";
const std::string kBody = R"(
name: small
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 5}}
grids:
  orientation: {count: 16}
)";
const std::string kMinimal = kUnits + kBody;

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
  for (const auto& [file, sigma2] :
       {std::pair{"paper-figure2.yaml", 0.1}, std::pair{"paper-figure3.yaml", 0.3}}) {
    const auto config =
        kinerr::load_run_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + file);
    const auto paper = kinerr::paper_run_config(sigma2);
    ASSERT_EQ(config.chain.links.size(), 3u);
    for (const auto& link : config.chain.links) {
      EXPECT_DOUBLE_EQ(link.length, 1.0);
      EXPECT_NEAR(link.nominal_angle, std::numbers::pi / 6, 1e-15);
      const auto coefficient = link.joint_error->fourier_coefficient(3).real();
      EXPECT_NEAR(coefficient, std::exp(-9.0 * sigma2), 1e-15)
          << "eq. 9 convention: c_n = exp(-n^2 sigma2)";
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
  const auto* model =
      dynamic_cast<const kinerr::WrappedNormal*>(deg.chain.links[0].joint_error.get());
  ASSERT_NE(model, nullptr);
  EXPECT_NEAR(model->stddev(), 5 * std::numbers::pi / 180, 1e-15);
  const auto rad = parse_run_config("units: {length: m, angle: rad}\n" + kBody, "t.yaml");
  EXPECT_NEAR(rad.chain.links[0].nominal_angle, 30.0, 1e-15);
}

TEST(Config, RepeatBuildsLongChains) {
  const auto c = parse_run_config(kUnits + R"(
chain:
  repeat: 4
  links: [{length: 0.5, nominal_angle: 10}, {length: 0.25}]
grids: {orientation: {count: 8}}
)",
                                  "t.yaml");
  EXPECT_EQ(c.chain.links.size(), 8u);
  EXPECT_DOUBLE_EQ(c.chain.reach(), 3.0);
  EXPECT_EQ(c.chain.links[0].joint_error, nullptr) << "no joint_error means an exact joint";
}

TEST(Config, FamiliesLinkErrorsAndQueriesParseInTheFileUnits) {
  const auto c = parse_run_config(R"(
units: {length: mm, angle: deg}
chain:
  base: {x: 10, y: -5, theta: 90}
  tool: {x: 30}
  links:
    - {length: 300, nominal_angle: 20, joint_error: {family: von_mises, stddev: 0.1},
       length_error: {family: uniform, width: 0.04}}
    - length: 200
      joint_error: {family: mixture, components: [{weight: 0.7, family: uniform, width: 0.05, offset: 0.01},
                                                  {weight: 0.3, family: wrapped_cauchy, scale: 0.02}]}
      end_frame_error: {samples: [[0.01, -0.02, 0.003], [0.0, 0.01, -0.002]], smoothing: {position: 0.005, angle: 0.001}}
    - {length: 100, joint_error: {family: empirical, samples: [0.01, -0.02, 0.005, 0.0], bandwidth: 0.004}}
fourier: {frame: tool}
grids: {orientation: {count: 16, range: [100, 120]}}
queries: {eps: [0.1, 0.2], delta: 0.05, target: {x: 100}}
)",
                                  "t.yaml");
  constexpr double deg = std::numbers::pi / 180;
  ASSERT_EQ(c.chain.links.size(), 3u);
  EXPECT_EQ(c.chain.length_unit, "mm");
  const auto* vm = dynamic_cast<const kinerr::VonMises*>(c.chain.links[0].joint_error.get());
  ASSERT_NE(vm, nullptr);
  EXPECT_NEAR(vm->kappa(), 1.0 / (0.1 * deg * 0.1 * deg), 1e-6 * vm->kappa())
      << "stddev s in degrees: kappa = 1/s^2";
  const auto* length =
      dynamic_cast<const kinerr::UniformLengthError*>(c.chain.links[0].length_error.get());
  ASSERT_NE(length, nullptr);
  EXPECT_DOUBLE_EQ(length->width(), 0.04) << "lengths are not converted";
  const auto* mixture =
      dynamic_cast<const kinerr::MixtureAngleError*>(c.chain.links[1].joint_error.get());
  ASSERT_NE(mixture, nullptr);
  ASSERT_EQ(mixture->components().size(), 2u);
  EXPECT_NE(dynamic_cast<const kinerr::ShiftedAngleError*>(mixture->components()[0].model.get()),
            nullptr);
  ASSERT_NE(c.chain.links[1].end_frame_error, nullptr);
  EXPECT_NEAR(c.chain.links[1].end_frame_error->samples[0].theta(), 0.003 * deg, 1e-15);
  EXPECT_NEAR(c.chain.links[1].end_frame_error->angle_smoothing, 0.001 * deg, 1e-15);
  const auto* empirical =
      dynamic_cast<const kinerr::EmpiricalAngleError*>(c.chain.links[2].joint_error.get());
  ASSERT_NE(empirical, nullptr);
  EXPECT_NEAR(empirical->bandwidth(), 0.004 * deg, 1e-15);
  EXPECT_EQ(c.fourier_spec.frame, kinerr::Frame::tool);
  ASSERT_TRUE(c.orientation->range.has_value());
  EXPECT_NEAR(c.orientation->range->first, 100 * deg, 1e-15);
  ASSERT_TRUE(c.queries.has_value());
  EXPECT_EQ(c.queries->eps, (std::vector<double>{0.1, 0.2}));
  EXPECT_NEAR(c.queries->delta.at(0), 0.05 * deg, 1e-15);
  // The target defaults to the nominal tool pose, key by key.
  const kinerr::SE2 nominal = c.chain.nominal_end_pose();
  EXPECT_DOUBLE_EQ(c.queries->target.x(), 100.0);
  EXPECT_DOUBLE_EQ(c.queries->target.y(), nominal.y());
  EXPECT_DOUBLE_EQ(c.queries->target.theta(), nominal.theta());
}

TEST(Config, ShippedExamplesParse) {
  for (const char* file : {"paper-arm.yaml", "scara-2r-mm.yaml", "five-link-mixed.yaml",
                           "measured-frame-errors.yaml"}) {
    const auto config =
        kinerr::load_run_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + file);
    EXPECT_TRUE(config.queries.has_value()) << file;
    ASSERT_TRUE(config.monte_carlo.has_value()) << file;
    EXPECT_GE(config.monte_carlo->samples, 10'000'000u)
        << file << ": the acceptance runs use >= 1e7 samples";
  }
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
  return kUnits + "chain:\n  links:\n    - " + link + "\ngrids: {orientation: {count: 8}}\n";
}

INSTANTIATE_TEST_SUITE_P(
    Rules, BadConfig,
    ::testing::Values(
        BadCase{"malformed", "chain: [unclosed\n", "malformed YAML"}, BadCase{"empty", "", "empty"},
        BadCase{"unknown_top_key", kMinimal + "colour: red\n", "colour"},
        BadCase{"unknown_link_key", with_link("{length: 1, lenght: 2}"), "links[0].lenght"},
        BadCase{"missing_links", kUnits + "chain: {}\ngrids: {orientation: {count: 8}}\n", "links"},
        BadCase{"empty_links", kUnits + "chain: {links: []}\ngrids: {orientation: {count: 8}}\n",
                "links"},
        BadCase{"negative_length", with_link("{length: -1}"), "links[0].length"},
        BadCase{"nan_length", with_link("{length: .nan}"), "links[0].length"},
        BadCase{"text_length", with_link("{length: long}"), "links[0].length"},
        BadCase{"unknown_family", with_link("{length: 1, joint_error: {family: gaussian}}"),
                "joint_error.family"},
        BadCase{"negative_stddev",
                with_link("{length: 1, joint_error: {family: wrapped_normal, stddev: -2}}"),
                "joint_error.stddev"},
        BadCase{
            "zero_sigma2",
            with_link("{length: 1, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0}}"),
            "joint_error.sigma2"},
        BadCase{"missing_stddev", with_link("{length: 1, joint_error: {family: wrapped_normal}}"),
                "stddev"},
        BadCase{
            "stddev_for_paper_family",
            with_link("{length: 1, joint_error: {family: wrapped_normal_paper_eq9, stddev: 2}}"),
            "joint_error.stddev"},
        BadCase{"unknown_unit", "units: {length: furlong, angle: deg}\n" + kBody, "units.length"},
        BadCase{"band_limit_negative", kMinimal + "fourier: {band_limit: -1}\n",
                "fourier.band_limit"},
        BadCase{"band_limit_fraction", kMinimal + "fourier: {band_limit: 2.5}\n",
                "fourier.band_limit"},
        BadCase{"p_step_zero",
                kMinimal + "fourier: {p_grid: {rule: paper_uniform, step: 0, count: 3}}\n",
                "fourier.p_grid.step"},
        BadCase{"p_rule_unknown",
                kMinimal + "fourier: {p_grid: {rule: simpson, step: 1, count: 3}}\n",
                "fourier.p_grid.rule"},
        BadCase{"grid_reversed",
                kUnits + "chain: {links: [{length: 1}]}\ngrids: {cartesian: {x: [1, -1], y: [-1, "
                         "1], count: 4}}\n",
                "grids.cartesian.x"},
        BadCase{"grid_zero_count",
                kUnits + "chain: {links: [{length: 1}]}\ngrids: {polar: {r_max: 1, r_count: 0, "
                         "phi_count: 4}}\n",
                "grids.polar.r_count"},
        BadCase{"no_grid", kUnits + "chain: {links: [{length: 1}]}\ngrids: {}\n", "grids"},
        BadCase{"mc_zero_samples", kMinimal + "methods: {monte_carlo: {samples: 0}}\n",
                "methods.monte_carlo.samples"},
        BadCase{"no_method", kMinimal + "methods: {fourier: false}\n", "methods"},
        BadCase{"not_a_bool", kMinimal + "outputs: {png: maybe}\n", "outputs.png"},
        // Units, error families, link errors and queries (issue 3).
        BadCase{"units_missing", kBody, "units"},
        BadCase{"units_angle_missing", "units: {length: mm}\n" + kBody, "units"},
        BadCase{"units_angle_unknown", "units: {length: mm, angle: grad}\n" + kBody, "units.angle"},
        BadCase{"uniform_negative_width",
                with_link("{length: 1, joint_error: {family: uniform, width: -2}}"),
                "joint_error.width"},
        BadCase{"uniform_wider_than_circle",
                with_link("{length: 1, joint_error: {family: uniform, width: 400}}"),
                "joint_error.width"},
        BadCase{"von_mises_negative_kappa",
                with_link("{length: 1, joint_error: {family: von_mises, kappa: -3}}"),
                "joint_error.kappa"},
        BadCase{"von_mises_two_parameters",
                with_link("{length: 1, joint_error: {family: von_mises, kappa: 3, stddev: 2}}"),
                "joint_error"},
        BadCase{"cauchy_rho_one",
                with_link("{length: 1, joint_error: {family: wrapped_cauchy, rho: 1}}"),
                "joint_error.rho"},
        BadCase{"mixture_weights",
                with_link("{length: 1, joint_error: {family: mixture, components: ["
                          "{weight: 0.5, family: uniform, width: 1}, "
                          "{weight: 0.4, family: wrapped_normal, stddev: 1}]}}"),
                "joint_error.components"},
        BadCase{"mixture_negative_weight",
                with_link("{length: 1, joint_error: {family: mixture, components: ["
                          "{weight: -0.5, family: uniform, width: 1}]}}"),
                "components[0].weight"},
        BadCase{"mixture_component_family",
                with_link("{length: 1, joint_error: {family: mixture, components: ["
                          "{weight: 1, family: triangle}]}}"),
                "components[0].family"},
        BadCase{"empirical_empty_list",
                with_link("{length: 1, joint_error: {family: empirical, samples: []}}"),
                "joint_error.samples"},
        BadCase{"empirical_empty_file",
                with_link("{length: 1, joint_error: {family: empirical, file: " +
                          std::string(KINERR_SOURCE_DIR) + "/tests/data/empty-samples.csv}}"),
                "joint_error.file"},
        BadCase{"empirical_missing_file",
                with_link(
                    "{length: 1, joint_error: {family: empirical, file: /nonexistent/angles.csv}}"),
                "joint_error.file"},
        BadCase{"empirical_identical",
                with_link("{length: 1, joint_error: {family: empirical, samples: [1, 1, 1]}}"),
                "joint_error"},
        BadCase{"offset_on_exact",
                with_link("{length: 1, joint_error: {family: exact, offset: 2}}"),
                "joint_error.offset"},
        BadCase{"length_error_negative",
                with_link("{length: 1, length_error: {family: normal, stddev: -0.1}}"),
                "length_error.stddev"},
        BadCase{"length_error_family",
                with_link("{length: 1, length_error: {family: gamma, stddev: 0.1}}"),
                "length_error.family"},
        BadCase{"frame_error_empty", with_link("{length: 1, end_frame_error: {samples: []}}"),
                "end_frame_error.samples"},
        BadCase{"frame_error_short_sample",
                with_link("{length: 1, end_frame_error: {samples: [[0.1, 0.2]]}}"),
                "end_frame_error.samples[0]"},
        BadCase{
            "frame_error_negative_smoothing",
            with_link(
                "{length: 1, end_frame_error: {samples: [[0, 0, 0]], smoothing: {position: -1}}}"),
            "end_frame_error.smoothing.position"},
        BadCase{"queries_eps_zero", kMinimal + "queries: {eps: 0}\n", "queries.eps"},
        BadCase{"queries_eps_negative", kMinimal + "queries: {eps: [0.1, -0.2]}\n", "queries.eps"},
        BadCase{"queries_eps_missing", kMinimal + "queries: {delta: 1}\n", "queries"},
        BadCase{"queries_delta_zero", kMinimal + "queries: {eps: 0.1, delta: 0}\n",
                "queries.delta"},
        BadCase{"queries_probability", kMinimal + "queries: {eps: 0.1, radii: [0.5, 1.5]}\n",
                "queries.radii"},
        BadCase{"queries_without_fourier",
                kMinimal + "methods: {fourier: false, monte_carlo: {samples: 10}}\n"
                           "queries: {eps: 0.1}\n",
                "queries"},
        BadCase{"tool_frame_full_grid",
                kUnits + "chain: {links: [{length: 1}]}\nfourier: {frame: tool}\n"
                         "grids: {full: {x: [0, 1], y: [0, 1], count: 2, theta_count: 4}}\n",
                "grids.full"},
        BadCase{"frame_unknown", kMinimal + "fourier: {frame: world}\n", "fourier.frame"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Config, MissingFileIsAConfigError) {
  EXPECT_THROW(kinerr::load_run_config("/nonexistent/kinerr.yaml"), ConfigError);
}

}  // namespace
