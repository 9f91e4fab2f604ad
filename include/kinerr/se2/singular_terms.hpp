#pragma once
// Singular-term subtraction for the accurate position density (docs/accuracy.md): functions with
// closed-form transforms that carry the density's jump at the workspace boundary (and, for three
// random joints, its logarithmic singularities on the fold circles) are subtracted from the
// spectrum and added back exactly, in the canonical frame of se2/exact.hpp.
#include <complex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinerr/core/provenance.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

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

}  // namespace kinerr
