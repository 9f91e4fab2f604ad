#pragma once
// One run: a configuration in, densities of every enabled method on every requested grid out,
// with timings and the comparisons between methods; then files and pictures. This is what
// `kinerr run` and `kinerr paper` execute, and what the Python module exposes.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/app/config.hpp"
#include "kinerr/app/cross_check.hpp"
#include "kinerr/app/run_densities.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/core/progress.hpp"
#include "kinerr/se2/diagnostics.hpp"
#include "kinerr/se2/queries.hpp"

namespace kinerr {

struct RunResult {
  RunConfig config;
  /// One density per (method, grid) the run computed.
  RunDensities densities;
  /// Wall time of each method in seconds (all its grids, plan included).
  std::map<std::string, double> seconds;
  /// The configuration's queries answered from the Fourier transform, and their Monte Carlo
  /// counterparts when Monte Carlo is enabled.
  std::optional<QueryAnswers> queries;
  std::optional<QueryMonteCarlo> query_monte_carlo;
  /// What the resolution assessment (se2/diagnostics.hpp) found about the Fourier results: notes
  /// and warnings (with fourier.unresolved: error a warning is thrown instead).
  std::vector<ResolutionFinding> findings;
  /// Fourier against Monte Carlo (when both ran): every query's z against the family-wise limit,
  /// each density's L1 against the noise floor (app/cross_check.hpp). Its disagreements are also
  /// in `findings` (severity error, check "cross_check"); they do not throw: `kinerr run` writes
  /// the outputs and, with fourier.unresolved: error, exits with kExitDisagreement.
  std::optional<CrossCheck> cross_check;
  /// Cell averages of the Fourier densities (cartesian, polar, orientation) on the grids that ask
  /// for them and, when Monte Carlo runs, on every grid (the cross-check compares them).
  std::map<GridName, GridDensity> fourier_cell_averages;
  /// True when the cross-check found a disagreement and fourier.unresolved is error.
  bool refused() const;
};

/// Exit code of `kinerr run` for a run whose cross-check disagrees under fourier.unresolved:
/// error (2 is bad input, 1 any other failure).
inline constexpr int kExitDisagreement = 3;

/// The grids a configuration asks for, empty (values allocated, zero).
std::map<std::string, GridDensity> make_grids(const RunConfig& config);

/// Runs every enabled method on every grid. The run's estimated memory and time (estimate_run())
/// are checked against config.limits first; the Fourier settings are assessed before and the
/// Fourier densities after the computation (assess_resolution, assess_densities).
/// @throws ResourceLimit for a run beyond the limits (check_resources()); InvalidInput naming
/// the field for a finding of severity error (non-finite values), and for a warning when
/// fourier.unresolved is error.
RunResult execute_run(const RunConfig& config);
/// The same, reporting progress: Monte Carlo per sample, brute force per pose, the other methods
/// as one unit each (tasks named like the methods, "monte_carlo_queries" for the query check).
/// The results are those of execute_run(config).
RunResult execute_run(const RunConfig& config, const ProgressCallback& progress);

/// Per grid: mass and most negative value of each method, L1 and L-infinity between each pair.
nlohmann::json compare_methods(const RunResult& result);

/// The short table `kinerr run` prints.
std::string format_summary(const RunResult& result);

/// Writes the outputs the configuration enables into `directory`: STEM.npy/.json per density
/// (STEM = NAME-METHOD-GRID), NAME-position.png, NAME-orientation.png and NAME-report.json, then
/// NAME-manifest.json, last, which marks the set whole (app/output_set.hpp). Returns the names of
/// the files written, the manifest last. @throws OutputError.
std::vector<std::string> write_run_outputs(const RunResult& result,
                                           const std::filesystem::path& directory);

/// The paper's section-4 example as a configuration: three unit links, theta0 = 30 deg,
/// wrapped-normal joints in the paper's eq. 9 convention with parameter sigma2, M = 10,
/// p_k = 0.2 k (k = 1..300), brute force with 60 quantile samples per joint, Monte Carlo 1e7.
RunConfig paper_run_config(double sigma2);

}  // namespace kinerr
