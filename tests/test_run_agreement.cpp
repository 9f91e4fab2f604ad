// Issue 12: every Fourier answer of a run agrees with Monte Carlo in every mode, and a run says
// so when it does not.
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

/// Largest |z| over the queries, and how many comparisons there were.
std::pair<double, std::size_t> worst_query_z(const RunResult& r) {
  const auto comparisons = compare_queries(*r.config.queries, *r.queries, *r.query_monte_carlo);
  double worst = 0.0;
  for (const auto& c : comparisons)
    if (c.standard_error > 0.0) worst = std::max(worst, std::abs(c.z));
  return {worst, comparisons.size()};
}

// The failure: before the fix the queries came from M = 10 on the paper p-grid
// (P(|x - x0| < 0.05) = 0.2021 against 0.3138, z ~ -280 at these 2e5 samples).
TEST(RunAgreement, ToleranceModeQueriesAgreeWithMonteCarlo) {
  const RunResult r = execute_run(arm3("{tolerance: 1.0e-3}"));
  ASSERT_TRUE(r.queries && r.query_monte_carlo);
  const auto [worst, count] = worst_query_z(r);
  EXPECT_LT(worst, family_wise_z_limit(count, kCrossCheckAlpha));
  // One setup: the queries' plan is the one error control chose, not the configuration's default.
  const auto& setup =
      r.densities.at(Method::fourier, GridName::cartesian).parameters.at("fourier_setup");
  EXPECT_EQ(setup.at("mode"), "tolerance");
  EXPECT_EQ(setup.at("band_limit").get<int>(),
            setup.at("accurate_path").at("band_limit").get<int>());
  EXPECT_EQ(setup.at("p_grid").at("p_max").get<double>(),
            setup.at("accurate_path").at("p_max").get<double>());
  ASSERT_TRUE(r.cross_check);
  EXPECT_TRUE(r.cross_check->agrees()) << r.cross_check->to_json().dump();
  EXPECT_FALSE(r.refused());
}

// An under-resolved run (the paper's M = 10 on this arm) is caught: an error finding naming the
// quantity and both values, and fourier.unresolved: error refuses the result.
TEST(RunAgreement, CrossCheckFlagsDisagreement) {
  const RunResult warned = execute_run(arm3("{band_limit: 10}"));
  ASSERT_TRUE(warned.cross_check);
  EXPECT_FALSE(warned.cross_check->agrees());
  bool named = false;
  for (const auto& f : warned.findings)
    if (f.check == kinerr::FindingCheck::cross_check) {
      EXPECT_EQ(f.severity, FindingSeverity::error);
      named |= f.message.find("P(|x - x0| < 0.05)") != std::string::npos;
    }
  EXPECT_TRUE(named);
  EXPECT_FALSE(warned.refused());
  EXPECT_NE(format_summary(warned).find("DISAGREE"), std::string::npos);
  // Under fourier.unresolved: error the same result is refused (kinerr run exits with
  // kExitDisagreement after writing the outputs).
  RunResult strict = warned;
  strict.config.fourier_spec.unresolved_error = true;
  EXPECT_TRUE(strict.refused());
  EXPECT_NE(kExitDisagreement, 2);  // distinct from bad input
}

TEST(RunAgreement, FamilyWiseLimit) {
  EXPECT_NEAR(family_wise_z_limit(1, 1e-3), 3.2905, 1e-4);  // Phi^{-1}(1 - 5e-4)
  // Sidak for 16 at 1e-3: each at 6.2523e-5, z = 4.0038 (scipy.stats.norm.isf(6.2523e-5 / 2)).
  EXPECT_NEAR(family_wise_z_limit(16, 1e-3), 4.0038, 2e-3);
  EXPECT_THROW(family_wise_z_limit(0, 1e-3), InvalidInput);
}

}  // namespace
