#pragma once
// One resolved Fourier setup per run: whatever decides the resolution (the explicit keys
// fourier.band_limit / p_grid / window, fourier.resolution, fourier.tolerance, fourier.p_max,
// fourier.frame) is resolved here, once, into a FourierSetup that every consumer reads: the
// densities on every grid, the queries, the resolution assessment, the resource estimate and the
// report. No consumer re-derives a band limit or p-rule or falls back to the configuration's
// defaults (docs/config.md, "How the resolution is decided").
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kinerr/core/provenance.hpp"

#include "kinerr/app/config.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/diagnostics.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/resolution.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

/// Which configuration keys decided the resolution.
enum class FourierMode {
  explicit_keys,  ///< fourier.band_limit and fourier.p_grid (and window), or their defaults
  resolution,     ///< fourier.resolution.tolerance: choose_resolution(), raised until assessed
  p_max,          ///< fourier.p_max: the accurate position path at a fixed p_max
  tolerance       ///< fourier.tolerance: error control chose band limit, p_max and window
};
const char* to_string(FourierMode mode);

struct FourierSetup {
  FourierMode mode = FourierMode::explicit_keys;
  /// The configuration key to change when this resolution is not enough.
  std::string field = "fourier.band_limit";
  Frame frame = Frame::base;
  /// Band limit M and p-rule of the spectrum plan every plan-based consumer uses (polar and
  /// Cartesian densities of the plain path, orientation, full, queries, the assessment). In the
  /// accurate modes the rule is hybrid_quadrature() at the accurate path's p_max and window, for
  /// the largest distance any consumer integrates (support + grid corners, target + eps, HDR grid).
  int band_limit = 0;
  RadialQuadrature quadrature;
  /// The accurate position path's options (modes p_max and tolerance), else empty.
  std::optional<AccuracyOptions> accurate;
  /// tolerance: error control's search and estimate.
  std::optional<ControlledResolution> control;
  /// The accurate path's position density (immutable, shared by every grid and the cell
  /// averages): tolerance: the one error control chose; p_max: built by apply_error_control().
  std::shared_ptr<const SE2AccuratePosition> controlled_density;
  /// tolerance, exact route (control->method == "exact"): the 2R/3R change-of-variables density
  /// error control took instead of a Fourier resolution (controlled_density is then null).
  std::shared_ptr<const SE2ExactDensity> controlled_exact;
  /// resolution: what choose_resolution() chose (band limit and quadrature as above) and why,
  /// including the steps by which the assessment raised it.
  std::optional<Resolution> resolution;
  bool nonnegative = false;
  /// Errors found while resolving: fourier.resolution could not be raised far enough within the
  /// limits (severity error; the run reports them).
  std::vector<ResolutionFinding> unreached;
  /// The base- or tool-frame model of the chain the plan-based consumers transform.
  PoseModel model;

  /// A plan on (band_limit, quadrature) with `threads` threads.
  SE2SpectrumPlan plan(int threads) const;
  /// band_limit, p_grid, mode, field and the mode's rationale (densities' sidecars, the report).
  Provenance describe() const;
};

/// Largest distance from the model's frame origin that a consumer of the run integrates the
/// p-integrand out to: support radius plus the largest grid radius, the query target's distance
/// plus the largest eps, 1.5 support (the HDR grid).
double consumer_distance(const RunConfig& config, const PoseModel& model);

/// The run's Fourier setup from its configuration: explicit keys, fourier.resolution's first
/// choice (choose_resolution()), fourier.p_max. Cheap (probes only). For fourier.tolerance the
/// band limit, window and p_max are provisional until apply_error_control() decides them.
/// @throws InvalidInput as the choices do; ResourceLimit as choose_resolution() does.
FourierSetup resolve_fourier(const RunConfig& config);

/// fourier.resolution: raises the choice until assess_resolution() on `grids` (with the run's
/// options) finds nothing that a higher band limit, p_max or more p panels would fix: band limit
/// x 1.25, p_max x 1.25, panels x 1.25, each step within the resource limits (check_resources());
/// what cannot be reached within them becomes an error finding in `unreached` naming the keys to
/// set. The steps go into resolution->rationale["raised"]. Other modes are returned unchanged.
FourierSetup raise_resolution(FourierSetup setup, const RunConfig& config,
                              const std::map<std::string, GridDensity>& grids);

/// The options of the resolution assessment for this setup on these grids (the run's own).
AssessmentOptions run_assessment_options(const RunConfig& config, const FourierSetup& setup,
                                         const std::map<std::string, GridDensity>& grids);

/// fourier.tolerance: runs the error-control search (controlled_position()) and fixes band limit,
/// window, p_max and the plan's hybrid rule from its result; fourier.p_max: builds the accurate
/// density. Other modes are returned unchanged. Called after the resource check.
FourierSetup apply_error_control(FourierSetup setup, const RunConfig& config);

}  // namespace kinerr
