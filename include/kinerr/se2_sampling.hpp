#pragma once
// Sampling references for SE(2) chains: seeded Monte Carlo and the paper's brute-force
// enumeration, binned as histograms (cell averages) on the same grids the Fourier method uses.
#include <cstdint>
#include <span>
#include <vector>

#include "kinerr/grid.hpp"
#include "kinerr/se2_chain.hpp"

namespace kinerr {

struct MonteCarloOptions {
  std::uint64_t samples = 1'000'000;
  std::uint64_t seed = 1;
  int threads = 0;  ///< 0: all hardware threads. The result does not depend on it.
};

struct BruteForceOptions {
  /// K values per random factor, all K^R combinations for R random factors. Values are the
  /// equal-probability midpoint quantiles F^{-1}((i + 1/2)/K), i = 0..K-1, each of weight 1/K.
  int samples_per_factor = 60;
  int threads = 0;
};

/// Histograms of the end pose g_1 g_2 ... g_K of `factors` (base first) on each of `grids`
/// (their values are overwritten): value = (weight in cell) / (total weight x cell measure).
/// Draws are made in fixed blocks, block b from Rng::stream(seed, b), and counts are integers, so
/// the result is identical for any thread count.
/// @throws InvalidInput for samples == 0; ResourceLimit past kMaxMonteCarloSamples.
void monte_carlo(std::span<const SE2FactorPtr> factors, std::span<GridDensity> grids,
                 const MonteCarloOptions& options);

/// The paper's brute force (section 4) on each of `grids`.
/// @throws InvalidInput for samples_per_factor < 1; ResourceLimit past kMaxBruteForcePoses.
void brute_force(std::span<const SE2FactorPtr> factors, std::span<GridDensity> grids,
                 const BruteForceOptions& options);

inline constexpr std::uint64_t kMaxMonteCarloSamples = std::uint64_t{1} << 40;
inline constexpr std::uint64_t kMaxBruteForcePoses = std::uint64_t{1} << 36;

}  // namespace kinerr
