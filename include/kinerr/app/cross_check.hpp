#pragma once
// The cross-check of a run's Fourier answers against its sampled reference (docs/conventions.md,
// "Cross-checks"; docs/validation.md): every query's z against a family-wise limit, and each
// density's L1 distance to the Monte Carlo histogram against the sampling-noise floor estimated
// from the histogram itself. A disagreement is an error-severity finding of the run.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/app/run_densities.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/diagnostics.hpp"
#include "kinerr/se2/queries.hpp"

namespace kinerr {

/// Overall false-alarm rate of a run's cross-check (all its comparisons together).
inline constexpr double kCrossCheckAlpha = 1e-3;
/// A density agrees with its histogram when their L1 distance is at most this times the noise
/// floor: the L1 distance of an exact density to a histogram concentrates at the floor (its
/// relative spread is ~1/sqrt(cells)), so 1.5 leaves room for a Fourier error of about 1.1 floors
/// added in quadrature.
inline constexpr double kNoiseFloorFactor = 1.5;

/// Expected L1 distance between a histogram of `samples` draws and the density it estimates,
/// from the histogram itself: sum over cells of E|n - lambda| / N with lambda the cell's count n
/// (Poisson mean absolute deviation 2 e^{-l} l^{floor(l)+1} / floor(l)!, ~ sqrt(2 l / pi) for
/// large l). Cells are those of the grid; mass outside the grid does not count.
double histogram_noise_floor(const GridDensity& histogram, std::uint64_t samples);

/// One comparison of the cross-check.
struct Agreement {
  std::string quantity;          ///< "queries: P(|x - x0| < 0.05 m)", "grids.cartesian: L1"
  std::string reference;         ///< "monte_carlo"
  double fourier = 0.0;          ///< Fourier value (L1 checks: the distance)
  double reference_value = 0.0;  ///< reference value (L1 checks: the noise floor)
  double statistic = 0.0;        ///< |z| or L1 / floor
  double limit = 0.0;            ///< family-wise |z| limit, or kNoiseFloorFactor
  bool agrees = true;
  nlohmann::json to_json() const;
};

struct CrossCheck {
  double alpha = kCrossCheckAlpha;
  double z_limit = 0.0;  ///< family_wise_z_limit(number of query comparisons, alpha)
  std::vector<Agreement> checks;
  bool agrees() const;
  /// The disagreements as error-severity findings (check "cross_check"), naming the quantity and
  /// both values.
  std::vector<ResolutionFinding> findings() const;
  nlohmann::json to_json() const;
};

/// Fourier densities (by grid) against Monte Carlo histograms of `samples` draws on the same
/// grids, and the queries' z-scores (null `mc`: none).
CrossCheck cross_check(const std::map<GridName, GridDensity>& fourier,
                       const std::map<GridName, GridDensity>& monte_carlo, std::uint64_t samples,
                       const QuerySpec* spec, const QueryAnswers* answers,
                       const QueryMonteCarlo* mc);

}  // namespace kinerr
