// The spatial examples (UR5 and Panda from their published DH tables, the seven-axis URDF arm;
// realistic and large errors) at 1e5 run samples:
//   - every query answer (ball probability, jointly with the angle where delta is given, the
//     Monte Carlo and SO(3) P(angle < delta)) and every radius against an independent Monte
//     Carlo of 1e6 draws with another seed (tests/spatial_example_check.hpp), |z| from both
//     standard errors below a Bonferroni limit: family-wise rate 1e-3 over the six examples,
//     1e-3 / 6 shared among each example's comparisons (z limit ~4.2 for ~10 comparisons);
//   - the SO(3) angle density (and, on ur5-large, the axis map) against the run's histogram by
//     chi^2 per degree of freedom (cells with >= 25 expected counts; > 30 cells: chi^2/dof < 1.6
//     fails with probability < 1e-4 under the null);
//   - the grid and its projections hold 1 - mass_outside.
// tools/spatial_examples_tool.cpp runs the same comparison with 1e7 samples each
// (docs/validation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kinerr/app/spatial.hpp"
#include "spatial_example_check.hpp"

namespace kinerr {
namespace {

constexpr std::uint64_t kRunSeed = 2024, kReferenceSeed = 99991;
constexpr std::size_t kRunSamples = 100000, kReferenceSamples = 1000000;
constexpr double kFamilyAlpha = 1e-3;
constexpr int kExamples = 6;

class SpatialExample : public ::testing::TestWithParam<const char*> {};

TEST_P(SpatialExample, AgreesWithIndependentMonteCarlo) {
  SpatialRunConfig c =
      load_spatial_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + GetParam() + ".yaml");
  c.monte_carlo.samples = kRunSamples;
  c.monte_carlo.seed = kRunSeed;
  c.gaussian_orders = {SE3GaussianOrder::first};
  // The SO(3) axis map costs seconds at L = 64: checked on one example.
  c.so3_axis_map = std::string(GetParam()) == "ur5-large";
  const SpatialRunResult r = execute_spatial_run(c);

  const auto comparisons =
      testing::compare_with_independent_monte_carlo(r, kReferenceSamples, kReferenceSeed);
  ASSERT_GE(comparisons.size(), c.queries.size() + c.position_density.radii.size());
  const double z_limit = testing::spatial_two_sided_quantile(
      kFamilyAlpha / kExamples / static_cast<double>(comparisons.size()));
  for (const auto& x : comparisons) {
    EXPECT_LT(std::abs(x.z()), z_limit)
        << x.what << ": run " << x.run << " +- " << x.run_se << ", independent " << x.reference
        << " +- " << x.reference_se;
    EXPECT_GT(x.reference, 0.0) << x.what << ": the query must have mass to test anything";
  }

  if (c.so3_band_limit) {
    const double n = static_cast<double>(c.monte_carlo.samples), step = r.angle_max / c.angle_bins;
    double chi2 = 0;
    int dof = 0;
    for (std::size_t j = 0; j < c.angle_bins; ++j) {
      const double expected = r.angle_density_so3[j] * step * n;
      if (expected < 25) continue;
      const double observed = r.angle_density_mc[j] * step * n;
      chi2 += (observed - expected) * (observed - expected) / expected;
      ++dof;
    }
    ASSERT_GT(dof, 30);
    EXPECT_LT(chi2 / dof, 1.6) << "chi2/dof " << chi2 / dof;
  }
  if (c.so3_axis_map) {
    // The rotation axis on the equal-area map, the same way (cells of >= 25 expected counts).
    const double n = static_cast<double>(c.monte_carlo.samples);
    double chi2 = 0;
    int dof = 0;
    const double cells = static_cast<double>(r.axis_density_so3.size());
    ASSERT_EQ(r.axis_density_mc.size(), r.axis_density_so3.size());
    for (std::size_t j = 0; j < r.axis_density_so3.size(); ++j) {
      const double expected = r.axis_density_so3[j] / cells * n;
      if (expected < 25) continue;
      const double observed = r.axis_density_mc[j] / cells * n;
      chi2 += (observed - expected) * (observed - expected) / expected;
      ++dof;
    }
    ASSERT_GT(dof, 30);
    EXPECT_LT(chi2 / dof, 1.6) << "axis chi2/dof " << chi2 / dof;
  }
  ASSERT_EQ(r.position.radii.size(), c.position_density.radii.size());
  for (const auto& x : r.position.radii) EXPECT_GT(x.standard_error, 0.0);
  // The grid and each projection hold the same mass, 1 - mass_outside.
  const auto& g = r.position.grid;
  double mass = 0;
  for (double v : r.position.density) mass += v * g.cell_volume();
  EXPECT_NEAR(mass + r.position.mass_outside, 1.0, 1e-9);
  EXPECT_LT(r.position.mass_outside, 0.01);
  for (const auto& pr : r.position.projections) {
    double m2 = 0;
    for (double v : pr.density) m2 += v * g.step[pr.axes[0]] * g.step[pr.axes[1]];
    EXPECT_NEAR(m2, mass, 1e-9);
  }
  EXPECT_EQ(r.position.regions.size(), c.position_density.regions.size());
}

INSTANTIATE_TEST_SUITE_P(Examples, SpatialExample,
                         ::testing::Values("ur5", "ur5-large", "panda", "panda-realistic",
                                           "arm7-urdf", "arm7-realistic"));

// The comparison itself can fail: a run whose answers are shifted by 10 standard errors is
// caught (the reference is the same independent draw).
TEST(SpatialExampleCheck, CatchesAShiftedAnswer) {
  SpatialRunConfig c =
      load_spatial_config(std::string(KINERR_SOURCE_DIR) + "/examples/ur5-large.yaml");
  c.monte_carlo.samples = 20000;
  c.monte_carlo.seed = kRunSeed;
  c.gaussian_orders = {};
  c.so3_band_limit.reset();
  SpatialRunResult r = execute_spatial_run(c);
  ASSERT_FALSE(r.answers.empty());
  const auto before = testing::compare_with_independent_monte_carlo(r, 200000, kReferenceSeed);
  auto& a = r.answers.front().monte_carlo;
  a.probability += 10 * a.standard_error;
  const auto after = testing::compare_with_independent_monte_carlo(r, 200000, kReferenceSeed);
  EXPECT_LT(std::abs(before.front().z()), 6.0);
  EXPECT_GT(after.front().z(), before.front().z() + 9.0);
}

}  // namespace
}  // namespace kinerr
