// `kinerr run` with this issue's keys: joint ranges, the automatic resolution, the Gaussian
// methods and the thread count; each refused combination names its field; the shipped examples
// parse; a run compares every pair of methods and gives the same numbers for 1 and 2 threads.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinerr/app/config.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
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
  for (const Method method : {Method::fourier, Method::gaussian_first_order,
                              Method::gaussian_second_order, Method::monte_carlo})
    for (const GridName grid : {GridName::cartesian, GridName::orientation}) {
      ASSERT_TRUE(a.densities.contains(method, grid))
          << to_string(method) << " " << to_string(grid);
      EXPECT_EQ(a.densities.at(method, grid).values, b.densities.at(method, grid).values)
          << to_string(method) << " " << to_string(grid);
    }
  // The run's Gaussian is the library's Gaussian of the same chain.
  const SE2Gaussian g = propagate_gaussian(one.chain, GaussianOrder::second);
  const GridDensity direct =
      gaussian_density(g, a.densities.at(Method::gaussian_second_order, GridName::cartesian), 1);
  EXPECT_EQ(direct.values,
            a.densities.at(Method::gaussian_second_order, GridName::cartesian).values);

  const nlohmann::json report = compare_methods(a);
  EXPECT_EQ(report.at("cartesian").at("distances").size(), 6u);  // 4 methods, every pair
  const std::string summary = format_summary(a);
  EXPECT_NE(summary.find("L1(fourier, gaussian_first_order)"), std::string::npos) << summary;
  EXPECT_NE(summary.find("L1(gaussian_first_order, gaussian_second_order)"), std::string::npos)
      << summary;
}

TEST(RunDensities, NamesRoundTripAndIterateInTheFilesOrder) {
  // The names are the files' and the report's; the enumerators must sort like the names, so
  // that a run lists its densities in the order it always has (alphabetical).
  std::vector<std::string> methods, grids;
  for (const Method m :
       {Method::brute_force, Method::exact, Method::fourier, Method::gaussian_first_order,
        Method::gaussian_second_order, Method::monte_carlo}) {
    EXPECT_EQ(parse_method(to_string(m)), m);
    methods.push_back(to_string(m));
  }
  for (const GridName g :
       {GridName::cartesian, GridName::full, GridName::orientation, GridName::polar}) {
    EXPECT_EQ(parse_grid_name(to_string(g)), g);
    grids.push_back(to_string(g));
  }
  EXPECT_TRUE(std::is_sorted(methods.begin(), methods.end()));
  EXPECT_TRUE(std::is_sorted(grids.begin(), grids.end()));
  EXPECT_EQ(parse_method("gaussian"), std::nullopt);
  EXPECT_EQ(parse_grid_name("Cartesian"), std::nullopt);
  EXPECT_THROW(grid_name("plane"), std::logic_error);

  RunDensities d;
  d(Method::monte_carlo, GridName::polar) = make_polar_grid(0.0, 0.1, 2, 4, "m");
  d(Method::brute_force, GridName::orientation) = make_orientation_grid(8);
  d(Method::brute_force, GridName::cartesian) = make_cartesian_grid(-1.0, 1.0, 2, "m");
  std::vector<std::string> order;
  for (const auto& [method, by_grid] : d)
    for (const auto& [grid, density] : by_grid)
      order.push_back(std::string(to_string(method)) + "-" + to_string(grid));
  EXPECT_EQ(order, (std::vector<std::string>{"brute_force-cartesian", "brute_force-orientation",
                                             "monte_carlo-polar"}));
  EXPECT_TRUE(d.contains(Method::monte_carlo, GridName::polar));
  EXPECT_FALSE(d.contains(Method::monte_carlo, GridName::cartesian));
  EXPECT_EQ(d.find(Method::fourier, GridName::polar), nullptr);
  EXPECT_EQ(d.at(Method::brute_force, GridName::orientation).kind, GridKind::orientation);
  EXPECT_THROW(d.at(Method::fourier, GridName::polar), std::out_of_range);
  EXPECT_THROW(d.at(Method::exact), std::out_of_range);
}

}  // namespace
