#pragma once
// The SO(3) Fourier spectrum of a chain's orientation (docs/conventions.md, "SO(3) harmonic
// analysis", S1-S5).
//
// Transform (normalised Haar measure, int dR = 1): fhat^l = int f(R) D^l(R^-1) dR, l = 0..L;
// inverse f(R) = sum_l (2l+1) tr(fhat^l D^l(R)). For R = F_1 F_2 ... F_K with independent
// factors (base first, as in SO3FactorList), E[D^l(R)] = E[D^l(F_1)] ... E[D^l(F_K)] by the
// homomorphism, and fhat^l = E[D^l(R)]^H = fhat_K^l ... fhat_1^l (the product reverses).
#include <vector>

#include <Eigen/Core>

#include "kinerr/so3/factors.hpp"
#include "kinerr/so3/wigner.hpp"

namespace kinerr {

/// What every SO(3) computation at band limit L shares: the Wigner tables Delta^l, l <= L. Built
/// once; immutable and safe to share across threads.
class SO3HarmonicPlan {
 public:
  /// @throws InvalidInput if band_limit is outside [0, 256].
  explicit SO3HarmonicPlan(int band_limit);
  int band_limit() const { return wigner_.max_degree(); }
  const WignerDelta& wigner() const { return wigner_; }

 private:
  WignerDelta wigner_;
};

/// fhat^l, l = 0..L, each (2l+1) x (2l+1) with entry (m + l, n + l).
class SO3Spectrum {
 public:
  /// @throws InvalidInput unless coefficients is non-empty and coefficients[l] is
  /// (2l+1) x (2l+1) with finite entries.
  explicit SO3Spectrum(std::vector<Eigen::MatrixXcd> coefficients);
  /// The isotropic Gaussian IGSO(3) with parameter epsilon: fhat^l = exp(-l(l+1) epsilon / 2) I
  /// (S5). @throws InvalidInput if epsilon is not finite or not > 0.
  static SO3Spectrum isotropic_gaussian(int band_limit, double epsilon);
  int band_limit() const { return static_cast<int>(coefficients_.size()) - 1; }
  const Eigen::MatrixXcd& coefficient(int l) const {
    return coefficients_[static_cast<std::size_t>(l)];
  }

 private:
  std::vector<Eigen::MatrixXcd> coefficients_;
};

/// The spectrum of R_end = F_1 ... F_K at the plan's band limit (S3, S4): joints about z with
/// error e ~ phi contribute diag(exp(-i n theta0) c_{-n}) to E[D^l] (c_n = E[exp(i n e)]), a
/// joint about a unit axis u = A e_z the conjugate D^l(A) diag(...) D^l(A)^H, a fixed rotation F
/// D^l(F). Fixed rotations, exact joints and axis alignments are merged into one 3x3 rotation
/// between error-carrying joints, each applied as Z Delta Z Delta^T Z (two real matrix products
/// per degree); joint factors are column scalings. Degrees run on `threads` threads (0: all),
/// each degree by one thread, so results do not depend on the count.
/// @throws InvalidInput naming factors[i] for a non-rotation, a non-unit axis or a non-finite
/// nominal angle.
SO3Spectrum chain_spectrum(const SO3HarmonicPlan& plan, const SO3FactorList& factors,
                           int threads = 1);

/// The nominal end orientation: the product with every joint at its nominal angle.
Eigen::Matrix3d nominal_orientation(const SO3FactorList& factors);

/// The spectrum of the relative error E = R_nom^-1 R_end (S6): chain_spectrum of the list with the
/// fixed factor R_nom^-1 in front.
SO3Spectrum relative_error_spectrum(const SO3HarmonicPlan& plan, const SO3FactorList& factors,
                                    int threads = 1);

}  // namespace kinerr
