// `kinerr run` with this issue's keys: joint ranges, the automatic resolution, the Gaussian
// methods and the thread count; each refused combination names its field; the shipped examples
// parse; a run compares every pair of methods and gives the same numbers for 1 and 2 threads.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "kinerr/app/config.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/se2/gaussian.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;

std::string error_of(const std::string& text) {
  try {
    parse_run_config(text, "test.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kRangeArm = R"(
name: ranges
units: {length: m, angle: deg}
chain:
  links:
    - {length: 0.5, range: [-20, 40]}
    - {length: 0.5, nominal_angle: 10, joint_error: {family: wrapped_normal, stddev: 3}}
  repeat: 3
threads: 2
fourier:
  resolution: {tolerance: 1.0e-4}
methods:
  fourier: true
  gaussian_first_order: true
  gaussian_second_order: true
  monte_carlo: {samples: 20000, seed: 4}
grids:
  cartesian: {x: [-1, 3], y: [-1, 3], count: 24}
  orientation: {count: 36}
)";

TEST(RunConfigKeys, RangeIsAUniformJointAroundTheMidpoint) {
  const RunConfig config = parse_run_config(kRangeArm, "t.yaml");
  ASSERT_EQ(config.chain.links.size(), 6u);
  const SE2Link& link = config.chain.links[0];
  EXPECT_NEAR(link.nominal_angle, 10.0 * pi / 180, 1e-15);
  const auto* uniform = dynamic_cast<const UniformBacklash*>(link.joint_error.get());
  ASSERT_NE(uniform, nullptr);
  EXPECT_NEAR(uniform->width(), 60.0 * pi / 180, 1e-15);
  EXPECT_EQ(config.threads, 2);
  ASSERT_TRUE(config.monte_carlo.has_value());
  EXPECT_EQ(config.monte_carlo->threads, 2);
  ASSERT_TRUE(config.fourier_spec.resolution_tolerance.has_value());
  EXPECT_DOUBLE_EQ(*config.fourier_spec.resolution_tolerance, 1e-4);
  EXPECT_TRUE(config.gaussian_first_order);
  EXPECT_TRUE(config.gaussian_second_order);
}

TEST(RunConfigKeys, RefusedCombinationsNameTheirField) {
  const std::string head = "units: {length: m, angle: deg}\nchain:\n  links:\n";
  const std::string grid = "grids:\n  orientation: {count: 8}\n";
  EXPECT_NE(error_of(head + "    - {length: 1, range: [0, 10], nominal_angle: 5}\n" + grid)
                .find("links[0].range"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    - {length: 1, range: [10, 0]}\n" + grid).find("needs lo < hi"),
            std::string::npos);
  EXPECT_NE(error_of(head + "    - {length: 1, range: [-200, 200]}\n" + grid).find("full turn"),
            std::string::npos);
  const std::string link = "    - {length: 1, joint_error: {family: wrapped_normal, stddev: 5}}\n";
  EXPECT_NE(
      error_of(head + link + "fourier: {band_limit: 8, resolution: {tolerance: 1.0e-6}}\n" + grid)
          .find("fourier.resolution"),
      std::string::npos);
  EXPECT_NE(
      error_of(head + link + "fourier: {resolution: {tolerance: 0.5}}\n" + grid).find("tolerance"),
      std::string::npos);
  EXPECT_NE(error_of(head + link + "threads: -1\n" + grid).find("threads"), std::string::npos);
  EXPECT_NE(error_of(head + link + "methods: {gaussian_first_order: maybe}\n" + grid)
                .find("gaussian_first_order"),
            std::string::npos);
  EXPECT_EQ(
      error_of(head + link + "methods: {fourier: false, gaussian_second_order: true}\n" + grid),
      "");
}

TEST(RunConfigKeys, ShippedLongChainExamplesParse) {
  for (const char* file :
       {"workspace-10-links.yaml", "workspace-100-links.yaml", "gaussian-vs-fourier.yaml"}) {
    const RunConfig config = load_run_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + file);
    EXPECT_FALSE(config.chain.links.empty()) << file;
  }
  EXPECT_EQ(load_run_config(std::string(KINERR_SOURCE_DIR) + "/examples/workspace-100-links.yaml")
                .chain.links.size(),
            100u);
}

TEST(RunMethods, EveryPairIsComparedAndTheThreadCountChangesNothing) {
  RunConfig one = parse_run_config(kRangeArm, "t.yaml");
  one.threads = 1;
  one.monte_carlo->threads = 1;
  const RunConfig two = parse_run_config(kRangeArm, "t.yaml");
  const RunResult a = execute_run(one), b = execute_run(two);
  for (const char* method :
       {"fourier", "gaussian_first_order", "gaussian_second_order", "monte_carlo"})
    for (const char* grid : {"cartesian", "orientation"}) {
      ASSERT_TRUE(a.densities.count(method) && a.densities.at(method).count(grid))
          << method << " " << grid;
      EXPECT_EQ(a.densities.at(method).at(grid).values, b.densities.at(method).at(grid).values)
          << method << " " << grid;
    }
  // The run's Gaussian is the library's Gaussian of the same chain.
  const SE2Gaussian g = propagate_gaussian(one.chain, GaussianOrder::second);
  const GridDensity direct =
      gaussian_density(g, a.densities.at("gaussian_second_order").at("cartesian"), 1);
  EXPECT_EQ(direct.values, a.densities.at("gaussian_second_order").at("cartesian").values);

  const nlohmann::json report = compare_methods(a);
  EXPECT_EQ(report.at("cartesian").at("distances").size(), 6u);  // 4 methods, every pair
  const std::string summary = format_summary(a);
  EXPECT_NE(summary.find("L1(fourier, gaussian_first_order)"), std::string::npos) << summary;
  EXPECT_NE(summary.find("L1(gaussian_first_order, gaussian_second_order)"), std::string::npos)
      << summary;
}

}  // namespace
