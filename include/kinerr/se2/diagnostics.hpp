#pragma once
// Resolution assessment: can a Fourier result at a given band limit, p-grid and output grid be
// trusted? Decided from the chain's own scales (docs/robustness.md):
//  - the orientation spread against the band limit (the truncated tail of E e^{i n theta});
//  - the position row at a few probe nodes with the run's band limit and a larger one (what the
//    band limit drops) and at p_max (what the p cut-off drops: features finer than 2 pi / p_max);
//  - the p-grid's aliasing period 2 pi / dp (uniform rules) or its panel phase (Gauss-Legendre)
//    against the support radius plus the grid radius;
//  - each grid's extent against the support (mass outside, from the exact position moments) and
//    its cells against the density's finest scale (the spectrum at the cells' wave number, which
//    is the mass error of point values);
//  - Bessel arguments beyond the range the tables are verified on;
// and, after the computation, the returned densities themselves: non-finite values (always an
// error), mass away from 1 on grids that hold the support, negative lobes.
#include <map>
#include <string>
#include <vector>

#include "kinerr/core/provenance.hpp"

#include "kinerr/core/grid.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

enum class FindingSeverity {
  note,     ///< worth knowing, the result is still trusted
  warning,  ///< the result is not resolved (fourier.unresolved: error refuses it)
  error     ///< the result cannot be returned (non-finite values): always refused
};
const char* to_string(FindingSeverity severity);

/// What a finding checked; its name (to_string) is the "check" of reports and of Python's findings.
enum class FindingCheck {
  orientation_band,  ///< the band limit against the orientation spread
  position_band,     ///< the band limit against the position spectrum
  p_max,             ///< the p-grid's cut-off against the position spectrum
  p_grid_aliasing,   ///< the p-grid's spacing against the grid's extent
  radial_table,      ///< the radial table's size (kMaxRadialTableWork)
  bessel_range,      ///< Bessel arguments beyond the tables' accurate range
  grid_extent,       ///< mass outside a grid
  grid_cells,        ///< cells too coarse for point values
  mass,              ///< a density's total mass
  negative_values,   ///< a density's negative lobes
  non_finite,        ///< NaN or infinity in a density
  error_estimate,    ///< fourier.tolerance not reached
  queries,           ///< a query answered from an unresolved density
  cross_check        ///< Fourier against the run's sampled reference (app/cross_check)
};
const char* to_string(FindingCheck check);

/// One thing the assessment found.
struct ResolutionFinding {
  std::string field;  ///< configuration field it concerns: "fourier.band_limit", "grids.cartesian"
  FindingCheck check = FindingCheck::mass;
  FindingSeverity severity = FindingSeverity::warning;
  std::string message;  ///< one line, with the numbers it was decided from
  double value = 0.0;   ///< the measured quantity
  double limit = 0.0;   ///< the threshold it was compared with
  Provenance describe() const;
  /// "FIELD: message"
  std::string to_string() const;
};

/// Largest (table points x p nodes x (M + 1)) of a radial table kinerr builds: about 10 s of
/// Bessel evaluations (measured 5 ns per unit). Beyond it the synthesis would run for minutes to
/// hours and hold gigabytes (a density 1e-11 wide on a 1e-3 grid asks for 2e7 points), so it is
/// refused.
inline constexpr double kMaxRadialTableWork = 2e9;

struct AssessmentOptions {
  /// Spectrum magnitude (entries of the position row, 1 at p = 0) below which a wave number is
  /// negligible: the p cut-off, the band limit and the cells are judged by it.
  double spectrum_tolerance = 1e-3;
  /// Mass (or L1 bound) that counts: mass outside a grid, mass error of its cells, the orientation
  /// truncation's L1 bound.
  double mass_tolerance = 1e-2;
  /// Most negative value relative to the largest value above which negative lobes are reported.
  double negative_tolerance = 2e-2;
  /// Spectral checks of the p-grid (cut-off and aliasing): off for the accurate path, whose
  /// window, singular terms and own hybrid rule handle them (error control reports an estimate).
  bool p_grid_checks = true;
  /// p_max of the reconstruction when it is not the plan's quadrature's (the accurate path's
  /// fourier.p_max); 0: the plan's. Negative: unknown (error control), no band-limit probe.
  double p_max = 0.0;
  /// Radius out to which an interpolated radial table (SE2RadialTable: the Cartesian synthesis
  /// and the queries) will be built, 0: none. Its cost, 2 r p_max / 0.5 points times the nodes
  /// times M + 1, is checked against kMaxRadialTableWork (finding "radial_table", severity error).
  double radial_table_radius = 0.0;
  /// Largest Bessel argument p r the tables are verified on (core/bessel.hpp).
  double bessel_argument_limit = 1e5;
};

/// The predictive checks, before any density is computed: the band limit and quadrature of
/// `plan` for `model` (base or tool frame) on `grids` (names as in RunResult: cartesian, polar,
/// orientation, full). Costs two position rows at two nodes and a few more for the cells.
/// @throws InvalidInput for a model with null factors.
std::vector<ResolutionFinding> assess_resolution(const PoseModel& model,
                                                 const SE2SpectrumPlan& plan,
                                                 const std::map<std::string, GridDensity>& grids,
                                                 const AssessmentOptions& options = {});

/// Checks on computed densities (by grid name): non-finite values (severity error), mass off 1
/// where `expect_unit_mass` says the grid holds the whole support, negative lobes.
std::vector<ResolutionFinding> assess_densities(const std::map<std::string, GridDensity>& densities,
                                                const std::map<std::string, bool>& expect_unit_mass,
                                                const AssessmentOptions& options = {});

/// Probability that a position with this mean and covariance lies in the box [x0, x1] x [y0, y1]
/// (normal approximation; exact for the moments of a normal), and outside the disk |x| <= r.
double normal_box_probability(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                              double x0, double x1, double y0, double y1);
double normal_disk_probability(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                               double radius);

}  // namespace kinerr
