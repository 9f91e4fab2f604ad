#pragma once
// Windows on the Fourier p-integral and the hybrid p-rule of the accurate position density
// (docs/accuracy.md, docs/conventions.md "Accuracy"): a smooth window w(p/p_max) multiplies the
// quadrature weights, so the reconstruction becomes a convolution with a kernel that decays fast
// and the error away from singular circles falls spectrally.
#include <string>

#include "kinerr/core/provenance.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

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

}  // namespace kinerr
