#pragma once
// What a run will cost before it runs: peak memory and wall time of every method, from a cost
// model whose per-operation constants were measured on the project machine (docs/resources.md).
// execute_run() checks the estimate against the configuration's limits first and refuses a run
// that would need more memory or time than allowed, naming the field responsible.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/app/limits.hpp"

namespace kinerr {

struct RunConfig;
struct Resolution;

/// Cost of one operation, in seconds on one core, as measured by bench/calibrate_resources.cpp
/// (docs/resources.md has the measurement) with a safety factor. The estimate of each method is
/// a sum of operation counts times these.
struct CostConstants {
  double bessel_value = 7e-9;         ///< one J_n(x) of a table (recurrence), incl. storing it
  double row_madd = 0.4e-9;           ///< one multiply-add of the spectrum row / full products
  double synthesis_madd = 3.5e-9;     ///< one complex multiply-add of a radial table or synthesis
  double grid_point = 0.2e-6;         ///< fixed cost of one synthesised point (trig, indexing)
  double mc_factor = 45e-9;           ///< Monte Carlo: one random factor of one sample
  double mc_sample = 40e-9;           ///< Monte Carlo: one sample binned on one grid
  double mc_polar = 40e-9;            ///< Monte Carlo: r and phi of one sample for a polar grid
  double mc_general_factor = 100e-9;  ///< Monte Carlo: extra for a factor drawn through sample()
  double mc_query = 20e-9;            ///< Monte Carlo query check: one answer of one sample
  double bf_pose = 12e-9;             ///< brute force: one pose (odometer step, prefix product)
  double bf_bin = 45e-9;              ///< brute force: binning one pose on one grid (sequential)
  double exact_point = 180e-6;        ///< exact reference: one position or orientation point
  double exact_full_point = 2e-6;     ///< exact reference: one (x, y, theta) point
  double gaussian_point = 12e-6;      ///< Gaussian methods: one grid point
  double query_point = 0.3e-6;        ///< queries: one highest-density cell's sort and sums
  double accurate_point = 1e-6;       ///< accurate Fourier path: one grid point
  /// Parallel work on T threads takes 1 / (1 + parallel_efficiency (T - 1)) of its one-core time:
  /// low, because the project machine is shared (two cores, several processes) and estimates should
  /// err high.
  double parallel_efficiency = 0.25;
};

/// One term of a run's cost: a method's use of memory and time because of one field.
struct CostTerm {
  std::string method;  ///< "fourier", "brute_force", "monte_carlo", "exact", "gaussian_*", "run"
  std::string field;   ///< the configuration field that sets its size, e.g. "grids.full"
  std::string what;    ///< e.g. "4000 x 4000 x 720 values x 3 copies"
  double bytes = 0.0;  ///< memory it holds
  bool retained =
      false;             ///< held until the run ends (result densities) or only while `method` runs
  double seconds = 0.0;  ///< wall-time estimate
};

/// The estimate of a whole run.
struct RunEstimate {
  std::vector<CostTerm> terms;
  int threads = 1;          ///< threads the estimate assumes
  double peak_bytes = 0.0;  ///< retained terms + the largest method's own terms
  double seconds = 0.0;     ///< all terms (the methods run one after the other)
  /// The estimated wall time of one method (sum of its terms).
  double method_seconds(const std::string& method) const;
  /// Bytes of the result densities (retained terms of methods other than "run").
  double result_bytes() const;
  nlohmann::json to_json() const;
};

/// Estimates the peak memory and the wall time of execute_run(config) without running anything
/// large (factorize() only). With fourier.resolution the band limit and p-grid are those of
/// `chosen` (choose_resolution()'s answer) or, without it, M = 64 and 400 nodes.
/// @throws InvalidInput as factorize() does.
RunEstimate estimate_run(const RunConfig& config, const Resolution* chosen = nullptr,
                         const CostConstants& constants = {});

/// Refuses an estimate beyond the limits, and any grid, brute-force pose count or sample count
/// beyond kinerr's fixed caps (kMaxGridValues, kMaxBruteForcePoses, kMaxMonteCarloSamples).
/// The message names the field responsible, its share, the run's estimate and the limit, e.g.
/// "grids.full: 400 x 400 x 180 values (2 copies, ~461 MB) make the run need ~691 MB, more than
/// the limit 500 MB; raise it with limits.max_memory_gb or --max-memory-gb".
/// @throws ResourceLimit.
void check_resources(const RunEstimate& estimate, const RunConfig& config);

/// "1.5 GB", "820 MB", "12 kB": decimal units, three significant digits.
std::string format_bytes(double bytes);
/// "0.8 s", "12 min", "3.1 h", "41 days".
std::string format_seconds(double seconds);

}  // namespace kinerr
