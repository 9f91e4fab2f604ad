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
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

// ----- windows ---------------------------------------------------------------------------------

enum class WindowKind {
  none,         ///< w = 1 (plain truncation at p_max)
  hann,         ///< w(q) = (1 + cos pi q) / 2 for q <= 1
  exponential,  ///< w(q) = exp(-alpha q^order): the spectral-method exponential filter
  erfc          ///< w(q) = erfc((q - centre) / width) / 2: a Gaussian-smoothed cut-off
};

/// A taper of the p-integral, w(p / p_max); the Fourier reconstruction becomes the density
/// convolved with the inverse transform of w(|k| / p_max).
struct RadialWindow {
  WindowKind kind = WindowKind::none;
  double alpha = 36.0;        ///< exponential: w(1) = e^{-alpha} (36: below double rounding)
  double order = 8.0;         ///< exponential: w = 1 - alpha q^order + ... near 0
  double centre = 0.5;        ///< erfc
  double width = 1.0 / 12.0;  ///< erfc: w(1) = erfc(6)/2 ~ 1e-17 with the defaults

  /// w(q) for q = p / p_max >= 0 (0 beyond the point where it is negligible).
  double operator()(double q) const;
  /// Smallest q beyond which w(q) < 1e-18 (1 for none and hann).
  double support() const;
  std::string name() const;
  Provenance describe() const;
  /// "none", "hann", "exponential", "erfc" with default parameters.
  /// @throws InvalidInput ("window") for other names or parameters out of range
  /// (alpha in (0, 745], order in [1, 64], centre in (0, 1), width in (0, 1)).
  static RadialWindow named(const std::string& name);
  void validate() const;
};

/// The rule with every weight mu_k multiplied by w(p_k / p_max); p_max is the rule's own
/// (parameters["p_max"], else its largest node). rule becomes "RULE+WINDOW".
RadialQuadrature apply_window(const RadialQuadrature& quadrature, const RadialWindow& window);

/// A p-rule for int_0^inf w(p/p_max) h(p) p dp whose integrand oscillates at most like
/// e^{i p (support_radius + max_radius)} (a density supported within support_radius, evaluated
/// out to max_radius): Gauss-Legendre panels on [0, p_c] for the part chi(p) h near p = 0 (where
/// the trapezoid rule would miss the odd integrand's end corrections) and the trapezoid rule, with
/// step below the aliasing limit, for the part (1 - chi(p)) h, chi(p) = erfc((p - p_c/2)/delta)/2
/// a smooth split. About (support_radius + max_radius)/(2 pi) nodes per unit p plus a fixed
/// number near 0, a quarter of what Gauss-Legendre panels need for the same accuracy (~1e-12).
/// @throws InvalidInput if p_max or the radii are not finite and > 0.
RadialQuadrature hybrid_quadrature(double p_max, double support_radius, double max_radius,
                                   const RadialWindow& window);

// ----- singular terms: the workspace boundary and the fold circles -----------------------------

/// One singular function with a closed-form transform, in the canonical frame: its harmonic n
/// contributes c_n g_|n|(r) e^{-i n phi} / (2 pi) to the density (c_{-n} = conj(c_n)), and
/// i^n s_n c_n T_|n|(p) to the spectrum row (s_n = (-1)^n for n >= 0, 1 for n < 0).
///  - sonine(R, mu), mu an integer or half-integer > -1: g_m(r) = (r/R)^m (1 - r^2/R^2)^mu for
///    r < R, 0 beyond; an inverse square root at R for mu = -1/2, a jump for mu = 0, a square root
///    for 1/2, a kink for 1. T_m(p) = 2^mu Gamma(mu + 1) R^2 J_{m+mu+1}(pR) / (pR)^{mu+1}
///    (Sonine's first finite integral); half-integer orders from spherical Bessel functions.
///  - logarithmic(rho): g_m(r) = int_0^inf J_m(pr) J_m(p rho) dp = Q_{m-1/2}(z) / (pi sqrt(r rho)),
///    z = (r^2 + rho^2) / (2 r rho), which is -log|r - rho| / (pi rho) + smooth near rho (Q the
///    toroidal Legendre function, from complete elliptic integrals and its degree recurrence).
///    T_m(p) = J_m(p rho) / p.
struct SingularTerm {
  enum class Kind { sonine, logarithmic };
  Kind kind = Kind::sonine;
  double radius = 0.0;
  double exponent = 0.0;  ///< mu (sonine only): an integer or a half-integer > -1
  std::vector<std::complex<double>> coefficients;  ///< c_n, n = 0..M
  std::string
      origin;  ///< "workspace boundary (closed form)", "... (fitted)", "fold circle (fitted)"

  double transform(int m, double p) const;  ///< T_m(p), m >= 0
  double radial(int m, double r) const;     ///< g_m(r), m >= 0
  Provenance describe() const;
};

/// The singular terms subtracted from the spectrum and added back exactly.
struct SingularExpansion {
  int band_limit = 0;
  std::vector<SingularTerm> terms;
  std::string note;  ///< why terms are missing, if they are

  bool empty() const { return terms.empty(); }
  /// Sum of the terms' transforms on the rule's nodes, laid out like SE2SpectrumPlan::
  /// position_row (nodes x (2M+1), column n + M).
  Eigen::MatrixXcd transform_row(const RadialQuadrature& quadrature) const;
  /// b[n] += sum_terms c_n g_n(r), n = 0..M.
  void add_radial(double r, std::complex<double>* b) const;
  /// The density of the terms at canonical polar coordinates (r, phi).
  double value(double r, double phi) const;
  Provenance describe() const;
};

/// The leading workspace-boundary term of a canonical chain for band limit M (see the header
/// comment): sonine(R, mu) with mu = (K - 3)/2 and
///   c_n = prod_{j>=2} f_j(-nu_j) (m/2) V_m (R/2)^mu / (R sqrt(det H)) c_n^(1) e^{i n nu_1},
/// m = K - 1, V_m the volume of the unit m-ball, det H = prod l_j / (R 2^m). Returned for K >= 2
/// random joints that move the end point, all with nonzero lengths (mu = -1/2 for K = 2: the 2R
/// boundary's inverse square root); otherwise the expansion is empty and note says why.
SingularExpansion boundary_expansion(const CanonicalChain& chain, int band_limit);

/// Radii (canonical frame, strictly between 0 and the reach) where the position density of a
/// canonical chain with three position joints is singular besides the boundary: the wrist can
/// reach distance l1 + l2 or |l1 - l2| from the base with link 3 along the radius, i.e.
/// |l1 + l2 - l3|, l3 + |l1 - l2|, |l3 - |l1 - l2||. Empty for other chains.
std::vector<double> fold_radii(const CanonicalChain& chain);

/// Adds to `expansion` the fold circles' logarithmic and jump terms and the boundary's second
/// order (kink) term, their coefficients fitted by least squares to the chain's spectrum row
/// (minus the terms already in the expansion) at high p, p in [p_fit, 1.5 p_fit], where the
/// transforms of the leading singular terms dominate. Further terms one order weaker at each
/// radius are fitted with them (to absorb what they would leave) but not added. Chains with
/// other than three position joints are returned unchanged.
void fit_fold_terms(const CanonicalChain& chain, SingularExpansion& expansion, double p_fit);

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
  /// distance to the run at twice p_max, plus the angular truncation bound when the band limit
  /// is capped; exact: the exact density's quadrature accuracy (kExactEstimate).
  double error_estimate = 0.0;
  /// sum over joints of min(sum_{|n| > M} |c_n|, sqrt(sum_{|n| > M} |c_n|^2)), at most 2: a bound
  /// on the L1 distance between each joint density and its band-limited series.
  double angular_bound = 0.0;
  bool reached = false;  ///< error_estimate <= tolerance
  std::string reason;    ///< why the tolerance was not reached (empty if it was)
  Provenance rationale;       ///< every step of the search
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
/// stops after one step and says why (reason).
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
