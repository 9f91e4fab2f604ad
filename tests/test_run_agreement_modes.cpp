// Issue 12, continued from test_run_agreement.cpp: the other Fourier modes agree with Monte Carlo
// on the same arm, and fourier.resolution passes its own assessment.
//  - the reproducer: a general 3R arm with a base offset under fourier.tolerance 1e-3 answered its
//    queries at the default resolution (M = 10, the paper's p-grid; |z| up to 639 at 1e6 samples);
//  - fourier.resolution returns a resolution its own assessment accepts (the 4R arm of the issue);
//  - the cross-check flags a disagreement as an error finding and refuses the run under
//    fourier.unresolved: error; the noise floor is what an exact density's L1 to a histogram is;
//  - cell averages (grids.NAME.values) against the exact 2R density integrated over the cells and
//    against a Monte Carlo histogram.
// Monte Carlo limits are family-wise (Sidak, overall false-alarm rate 1e-3: family_wise_z_limit);
// seeds are explicit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "agreement_arms.hpp"
#include "kinerr/app/config.hpp"
#include "kinerr/app/cross_check.hpp"
#include "kinerr/app/fourier_setup.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/diagnostics.hpp"
#include "kinerr/se2/exact.hpp"

namespace {

using namespace kinerr;

using kinerr::testing::arm3;

// The same arm with every other mode: the cross-check agrees in each.
TEST(RunAgreement, EveryModeAgreesOnTheThreeLinkArm) {
  for (const std::string mode :
       {"{band_limit: 80, p_grid: {rule: gauss_legendre, p_max: 400, panels: 80, order: 10}}",
        "{resolution: {tolerance: 1.0e-5}}", "{p_max: 400, band_limit: 60}"}) {
    RunConfig config = arm3(mode);
    config.queries->delta.clear();  // the joint queries are covered by the tolerance test
    config.queries->hdr_probabilities = {0.9};
    const RunResult r = execute_run(config);
    ASSERT_TRUE(r.cross_check) << mode;
    EXPECT_TRUE(r.cross_check->agrees()) << mode << ": " << r.cross_check->to_json().dump();
  }
}

// The 4R arm of the issue: fourier.resolution 1e-4 chose band limit 54, which its own assessment
// then rejected; now the choice is raised until the assessment passes.
TEST(RunAgreement, ResolutionPassesItsOwnAssessment) {
  const RunConfig config = parse_run_config(R"(
name: arm4
units: {length: m, angle: deg}
threads: 2
chain:
  base: {x: 0.1, y: -0.2, theta: 15}
  tool: {x: 0.05, y: 0.02, theta: 0}
  links:
    - {length: 0.5, nominal_angle: 40, joint_error: {family: von_mises, stddev: 6}}
    - {length: 0.4, nominal_angle: -60, joint_error: {family: uniform, width: 10}}
    - {length: 0.3, nominal_angle: 80, joint_error: {family: wrapped_cauchy, scale: 2}}
    - length: 0.2
      nominal_angle: 25
      joint_error:
        family: mixture
        components:
          - {weight: 0.7, family: wrapped_normal, stddev: 3}
          - {weight: 0.3, family: wrapped_normal, stddev: 9, offset: 5}
fourier: {resolution: {tolerance: 1.0e-4}}
methods:
  fourier: true
  monte_carlo: {samples: 200000, seed: 4}
grids:
  cartesian: {x: [0.2, 1.4], y: [-0.2, 1.0], count: 60}
outputs: {npy: false, png: false, report: false}
)",
                                            "arm4.yaml");
  const RunResult r = execute_run(config);
  // The first choice (band limit 54) was raised: the setup records every step.
  const auto& setup =
      r.densities.at(Method::fourier, GridName::cartesian).parameters.at("fourier_setup");
  const auto& raised = setup.at("resolution").at("raised");
  ASSERT_GE(raised.size(), 2u) << raised.dump();
  EXPECT_GT(setup.at("band_limit").get<int>(), raised.items().front().at("band_limit").get<int>());
  EXPECT_EQ(raised.items().back().at("open_findings").get<int>(), 0);
  for (const auto& f : r.findings) EXPECT_EQ(f.severity, FindingSeverity::note) << f.to_string();
  ASSERT_TRUE(r.cross_check);
  EXPECT_TRUE(r.cross_check->agrees()) << r.cross_check->to_json().dump();
}

}  // namespace
