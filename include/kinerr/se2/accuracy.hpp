#pragma once
// Accuracy of the Fourier position density: windows on the p-integral, the workspace-boundary
// correction, an adaptive radial synthesis for large p_max, non-negative output, and error
// control to a requested L1 tolerance with an error estimate (docs/accuracy.md,
// docs/conventions.md "Accuracy").
//
// The band-limited inverse transform of a density with a jump rings and goes negative; its L1
// error falls only like 1/p_max. Three things change that:
//  - a smooth window w(p/p_max) on the p-integral (the quadrature weights are multiplied by it):
//    the reconstruction becomes a convolution with a kernel that decays fast, so the error away
//    from singular circles falls spectrally;
//  - singular-term subtraction (below): functions with closed-form transforms that carry the
//    density's jump at the workspace boundary (and, for three random joints, its logarithmic
//    singularities on the fold circles) are subtracted from the spectrum and added back exactly;
//    in the canonical frame (se2/exact.hpp) of a chain with K random joints and lengths l_j, the
//    position density near the workspace boundary r = R = sum l_j is
//      p(R - t, phi) ~ S(phi) (2 t / R)^mu,   mu = (K - 3)/2,
//    with S known in closed form from the joint densities at the stretched configuration. Outside
//    the disk r <= R the density is zero and is set so;
//  - non-negative output: clip negative values and renormalise to the pre-clip mass.
#include <complex>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "kinerr/core/provenance.hpp"

#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/radial_window.hpp"
#include "kinerr/se2/singular_terms.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

// ----- the accurate position density ----------------------------------------------------------

struct AccuracyOptions {
  int band_limit = 16;
  double p_max = 300.0;
  RadialWindow window = RadialWindow::named("exponential");
  /// Subtract the boundary term (boundary_expansion(), when it exists) and add it back exactly.
  bool boundary_correction = true;
  /// Also fit and subtract the fold circles' terms and the boundary's kink (fit_fold_terms(),
  /// three position joints only) at p_fit = max(10 p_max, 2000 / reach).
  bool fold_correction = true;
  /// Set the density to 0 outside the reachable disk (canonical chains only).
  bool clamp_support = true;
  /// Absolute accuracy of the adaptive radial synthesis, relative to the largest |a_n(r)|.
  double synthesis_tolerance = 1e-11;
  /// Threads for the spectrum row (0: all hardware threads); the synthesis runs on one.
  int threads = 1;
  void validate() const;
  Provenance describe() const;
};

/// The Fourier position density of a chain at high resolution: the spectrum row of its canonical
/// form on hybrid_quadrature(), minus the boundary term, synthesised into the radial functions
/// a_n(r) (n = 0..M) by adaptive piecewise Chebyshev interpolation (16 Lobatto points per
/// panel, panels halved until the last Chebyshev coefficients fall below the tolerance), then
/// p(x, y) = (1/2pi) [Re b_0 + 2 sum_n Re(b_n e^{-i n phi})] with b_n = a_n + the singular terms'
/// harmonics, 0 outside the reach.
/// Chains that have no canonical form (link length or frame errors) are synthesised in the world
/// frame without the boundary term and the clamp.
class SE2AccuratePosition {
 public:
  /// @throws InvalidInput for invalid options or chains (as factorize() does).
  SE2AccuratePosition(const SE2Chain& chain, const AccuracyOptions& options);
  ~SE2AccuratePosition();
  SE2AccuratePosition(SE2AccuratePosition&&) noexcept;
  SE2AccuratePosition& operator=(SE2AccuratePosition&&) noexcept;

  /// Density at a world point (x, y).
  double operator()(double x, double y) const;
  /// Point values on a cartesian_xy or polar_rphi grid; points at equal canonical radius share
  /// one interpolation of the radial table.
  GridDensity on_grid(const GridDensity& grid) const;
  /// int |this - other| dx dy over the plane, for two densities of the same chain: Gauss-Legendre
  /// in r on the union of both tables' panels (refined), 4(M+1) angles (trapezoid).
  double l1_distance(const SE2AccuratePosition& other) const;
  /// int |this - reference| dx dy over the disk of the radial table, or over canonical radii
  /// below radius_limit (beyond the table both are taken as zero when the support is clamped),
  /// reference(x, y) a density in the world frame: the same rule as l1_distance() with
  /// `radial_nodes` Gauss points per radial piece and `angles` angles (0: max(48, 4(M+1))).
  /// Pieces break at the table's panel edges and the singular radii, so a reference singular
  /// there (the exact density's jump and logarithms) is integrated well.
  double l1_distance_to(const std::function<double(double, double)>& reference,
                        int radial_nodes = 12, int angles = 0,
                        double radius_limit = std::numeric_limits<double>::infinity()) const;

  const AccuracyOptions& options() const;
  const SingularExpansion& singular_terms() const;
  std::size_t node_count() const;
  std::size_t table_points() const;
  /// Radius (canonical frame) beyond which the density is zero, or +inf.
  double support_radius() const;
  Provenance describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Clips negative values to 0 and rescales so that the grid's total mass (total_mass()) equals
/// its mass before clipping: a non-negative output that keeps the mass. parameters gain
/// "nonnegative": {"clipped_mass": ..., "scale": ...}.
GridDensity clip_and_renormalise(const GridDensity& density);

// ----- error control --------------------------------------------------------------------------

/// What a tolerance-driven run chose and how large it estimates its L1 error to be.
struct ControlledResolution {
  AccuracyOptions options;
  /// "fourier" (SE2AccuratePosition with `options`) or "exact" (SE2ExactDensity: the chain has
  /// two or three position joints and joint models whose harmonics decay too slowly for the
  /// Fourier band limit, i.e. densities with jumps or heavy tails; docs/accuracy.md).
  std::string method = "fourier";
  /// Estimated int |p_result - p| dx dy over the plane: fourier: kErrorEstimateSafety x the L1
  /// distance to the run at twice p_max; with a measured band (joint tails that no band limit
  /// <= kToleranceMaxBand truncates, no exact density) 2 rho / (1 - rho) x the distance to the
  /// run at half p_max and half the band limit, rho the observed ratio of successive distances
  /// clamped to [1/8, 2^-0.4]; exact: the exact density's quadrature accuracy (kExactEstimate).
  double error_estimate = 0.0;
  /// sum over joints of min(sum_{|n| > M} |c_n|, sqrt(sum_{|n| > M} |c_n|^2)), at most 2: a bound
  /// on the L1 distance between each joint density and its band-limited series.
  double angular_bound = 0.0;
  bool reached = false;  ///< error_estimate <= tolerance
  std::string reason;    ///< why the tolerance was not reached (empty if it was)
  Provenance rationale;  ///< every step of the search
};

/// Factor between the L1 distance of runs at p_max and 2 p_max and the error estimate of the
/// first: the true error of a method converging like p_max^-a is distance / (1 - 2^-a); 5 covers
/// a >= 0.4 (an inverse-square-root boundary) and overestimates spectrally converging cases
/// by at most 5x.
inline constexpr double kErrorEstimateSafety = 5.0;
/// Error estimate of the exact route: 1000 x its quadrature's relative tolerance (1e-11).
inline constexpr double kExactEstimate = 1e-8;

/// Chooses the band limit (from the decay of the joints' coefficients), the window (exponential)
/// and p_max (from the boundary term's type, then doubled until the estimate meets the tolerance
/// or max_p_max is reached) for an L1 tolerance on the position density. When the joints'
/// harmonics cannot be truncated within the tolerance at the largest band limit
/// (kToleranceMaxBand), a chain with an exact density takes the exact route; any other chain
/// measures the band: band limit ceil(p_max r / 3) (r the lever arm of the slowly decaying
/// joints), both doubled per step until the estimate meets the tolerance or p_max or the band
/// limit reaches its ceiling (then reason says which, and which joint).
/// @throws InvalidInput if tolerance is not in [1e-10, 0.5] or max_p_max is not > 0.
ControlledResolution choose_resolution_for_tolerance(const SE2Chain& chain, double tolerance,
                                                     double max_p_max = 20000.0);

/// Largest band limit the tolerance mode uses (rows of (2M+1) entries per p-node).
inline constexpr int kToleranceMaxBand = 160;

/// The density chosen by choose_resolution_for_tolerance() together with its estimate: `density`
/// for method "fourier", `exact` for method "exact" (the other one is null).
struct ControlledPosition {
  ControlledResolution resolution;
  std::shared_ptr<const SE2AccuratePosition> density;
  std::shared_ptr<const SE2ExactDensity> exact;
};
ControlledPosition controlled_position(const SE2Chain& chain, double tolerance,
                                       double max_p_max = 20000.0);

// ----- runs --------------------------------------------------------------------------------

/// The accuracy keys of a run's fourier section (docs/config.md): tolerance (error control) or
/// p_max (a fixed resolution) select the accurate position path; window also tapers a given
/// p_grid; nonnegative clips and renormalises the position densities of either path.
struct FourierAccuracySpec {
  std::optional<double> tolerance;
  std::optional<double> p_max;
  std::optional<RadialWindow> window;
  bool singular_terms = true;
  bool clamp_support = true;
  bool nonnegative = false;
  bool accurate() const { return tolerance.has_value() || p_max.has_value(); }
};

/// Fills out["cartesian"] and out["polar"] for those of `grids` that exist, by the accurate path
/// (SE2AccuratePosition with the spec's p_max, or controlled_position() for a tolerance; band
/// limit `band_limit` unless the tolerance chooses it), and the non-negative projection if asked.
/// Each density's parameters get "accuracy" (options, singular terms) and, in tolerance mode,
/// "error_estimate" {l1, tolerance, reached, ...}. Returns a summary for reports.
/// @throws InvalidInput as the accurate path does.
Provenance accurate_position_densities(const SE2Chain& chain, int band_limit,
                                       const FourierAccuracySpec& spec,
                                       const std::map<std::string, GridDensity>& grids,
                                       std::map<std::string, GridDensity>& out);

}  // namespace kinerr
