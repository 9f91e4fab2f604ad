#pragma once
// Shared check of the shipped examples (examples/*.yaml with a `queries:` section): every query
// answered from the Fourier transform against the example's own seeded Monte Carlo run (>= 1e7
// samples), within a tolerance derived from that run's standard errors.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "kinerr/app/config.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/queries.hpp"

namespace kinerr::testing {

/// z such that P(|Z| > z) = alpha for a standard normal Z (bisection on erfc).
inline double two_sided_normal_quantile(double alpha) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Runs the example's Fourier method and queries (no histogram methods), then the query Monte
/// Carlo with the example's own samples and seed, and requires |Fourier - MC| <= z_crit SE for
/// every query. z_crit makes the chance that any of the N comparisons of a correct method fails
/// 1e-3 (Bonferroni: P(|Z| > z_crit) = 1e-3 / N, about 4.4 for N = 30); the seed is fixed, so
/// the outcome is reproducible. Returns the comparisons for further checks.
inline std::vector<QueryComparison> check_example(const std::string& file) {
  RunConfig config = load_run_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + file);
  EXPECT_TRUE(config.queries.has_value()) << file;
  EXPECT_TRUE(config.monte_carlo.has_value()) << file;
  if (!config.queries || !config.monte_carlo) return {};
  EXPECT_GE(config.monte_carlo->samples, 10'000'000u) << "the acceptance runs use >= 1e7 samples";
  const MonteCarloOptions mc_options = *config.monte_carlo;
  config.monte_carlo.reset();  // the histograms are not needed here
  config.brute_force.reset();
  const RunResult result = execute_run(config);
  EXPECT_TRUE(result.queries.has_value());
  if (!result.queries) return {};
  for (const auto& w : result.queries->warnings)
    ADD_FAILURE() << file << ": resolution warning: " << w;
  const QueryMonteCarlo mc =
      monte_carlo_queries(factorize(config.chain), *config.queries, *result.queries, mc_options);
  const auto comparisons = compare_queries(*config.queries, *result.queries, mc);
  const double z_crit = two_sided_normal_quantile(1e-3 / static_cast<double>(comparisons.size()));
  double worst = 0.0;
  for (const auto& c : comparisons) {
    worst = std::max(worst, std::abs(c.z));
    EXPECT_LE(std::abs(c.z), z_crit)
        << file << ": " << c.name << ": Fourier " << c.fourier << ", Monte Carlo " << c.monte_carlo
        << " +- " << c.standard_error;
    EXPECT_GT(c.standard_error, 0.0) << c.name;
  }
  std::cout << file << ": " << comparisons.size() << " queries, largest |z| " << worst << " (limit "
            << z_crit << "), Fourier "
            << result.seconds.at("fourier") + result.seconds.at("fourier_queries")
            << " s, Monte Carlo " << mc.seconds << " s\n";
  return comparisons;
}

}  // namespace kinerr::testing
