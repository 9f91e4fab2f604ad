#pragma once
// Sampling references for SE(2) chains: seeded Monte Carlo and the paper's brute-force
// enumeration, binned as histograms (cell averages) on the same grids the Fourier method uses.
#include <cstdint>
#include <span>
#include <vector>

#include "kinerr/core/grid.hpp"
#include "kinerr/core/progress.hpp"
#include "kinerr/se2/chain.hpp"

namespace kinerr {

struct MonteCarloOptions {
  std::uint64_t samples = 1'000'000;
  std::uint64_t seed = 1;
  /// 0: all hardware threads. The result does not depend on it. At most 256 threads are used,
  /// no more than there are blocks, and fewer if the per-thread count arrays (8 bytes per cell of
  /// all grids) would exceed 1 GiB together.
  int threads = 0;
  /// Reports finished samples (task "monte_carlo", one report per finished block at most);
  /// empty: none. Does not change the result.
  ProgressCallback progress = {};  // "= {}": {samples, seed, threads} stays warning-free
};

struct BruteForceOptions {
  /// K values per random factor, all K^R combinations for R random factors. Values are the
  /// equal-probability midpoint quantiles F^{-1}((i + 1/2)/K), i = 0..K-1, each of weight 1/K.
  int samples_per_factor = 60;
  int threads = 0;  ///< 0: all hardware threads. The result does not depend on it.
  /// Reports finished poses (task "brute_force"); empty: none. Does not change the result.
  ProgressCallback progress = {};  // "= {}": {samples_per_factor, threads} stays warning-free
};

/// Histograms of the end pose g_1 g_2 ... g_K of `factors` (base first) on each of `grids`
/// (their values are overwritten): value = (weight in cell) / (total weight x cell measure).
/// Draws are made in fixed blocks, block b from Rng::stream(seed, b), and counts are integers, so
/// the result is identical for any thread count.
///
/// Binning, by grid kind: cartesian_xy (x, y); polar_rphi (r = |(x, y)|, phi = atan2(y, x));
/// orientation (theta); cartesian_xytheta (x, y, theta). Axis values are cell centres, cell i
/// being [value(i) - step/2, value(i) + step/2); phi and theta axes are periodic (an angle is
/// taken modulo 2 pi into the axis's cells, so phi cell 0 of make_polar_grid covers
/// [-dphi/2, dphi/2)). Poses outside a grid count in the total weight but in no cell; their
/// share is parameters["outside_fraction"]. The cell measure is GridDensity::cell_measure, the
/// cell's exact area, except for a polar cell reaching below r = 0, whose r >= 0 part
/// (area dphi r_hi^2 / 2) is used. Sets method, sampling ("cell averages (histogram)") and
/// parameters (samples, seed, block_size, blocks, generator, random_factors, outside_fraction).
/// Within a block, draws are made sample by sample, each factor's sample() in chain order.
/// @throws InvalidInput for samples == 0, threads < 0, a null factor, no grids, or a grid whose
/// axes do not fit its kind (count, validate(), angular axes spanning more than 2 pi, negative
/// radii); ResourceLimit past kMaxMonteCarloSamples or kMaxGridValues.
void monte_carlo(std::span<const SE2FactorPtr> factors, std::span<GridDensity> grids,
                 const MonteCarloOptions& options);

/// monte_carlo(factorize(chain), grids, options), faster where the chain's only random elements
/// are its joints: each joint's error is then drawn from its model directly instead of through
/// SE2Factor::sample() (fewer virtual calls and angle wraps per draw; a WrappedNormal joint's
/// draw is its sample() without the final wrap to [-pi, pi), which changes no cos or sin). The
/// draws are the same (one AngleErrorModel::sample() per random joint, in chain order), so the
/// histograms agree up to poses within rounding of a cell edge. When factorize() yields other
/// random or extra fixed factors (e.g. link length or frame errors), the factor path is used.
/// @throws as monte_carlo() and factorize() do.
void monte_carlo(const SE2Chain& chain, std::span<GridDensity> grids,
                 const MonteCarloOptions& options);

/// The paper's brute force (section 4) on each of `grids`: every combination of the values that
/// each random factor's enumerate(K) returns, weighted by the product of their weights, binned as
/// monte_carlo() does. Deterministic factors are held at their nominal value. The sums are those
/// of one sequential pass in odometer order (the last random factor turning fastest), so the
/// result does not depend on the thread count. parameters: samples_per_factor, random_factors,
/// poses, values, combinations, total_weight, outside_fraction.
/// @throws InvalidInput for samples_per_factor < 1 and as monte_carlo() does; ResourceLimit past
/// kMaxBruteForcePoses or kMaxBruteForceSamplesPerFactor.
void brute_force(std::span<const SE2FactorPtr> factors, std::span<GridDensity> grids,
                 const BruteForceOptions& options);

inline constexpr std::uint64_t kMaxMonteCarloSamples = std::uint64_t{1} << 40;
inline constexpr std::uint64_t kMaxBruteForcePoses = std::uint64_t{1} << 36;
/// Largest K: each value of a joint costs a quantile inversion and is stored per factor.
inline constexpr std::uint64_t kMaxBruteForceSamplesPerFactor = std::uint64_t{1} << 20;
/// Monte Carlo samples per block (one random stream per block).
inline constexpr std::uint64_t kMonteCarloBlockSize = std::uint64_t{1} << 16;

}  // namespace kinerr
