#pragma once
// Gaussian propagation on SE(3) (docs/conventions.md, "SE(3) Gaussians"): the end pose as
//   T = exp(xi^) T_mean,   xi = (rho, phi) ~ N(0, Sigma)        (left perturbation),
// composed factor by factor. For T = T_a T_b with independent errors,
//   T = exp(xi_a^) exp(xi_b'^) T_a T_b,  xi_b' = Ad(T_a) xi_b,  Sigma_b' = Ad Sigma_b Ad^T,
// and the covariance of xi = BCH(xi_a, xi_b') is
//   first:  Sigma_a + Sigma_b'                                  (adjoint compounding);
//   second: + (1/4) C + (1/12)(A'' Sigma_b' + Sigma_b' A''^T + B'' Sigma_a + Sigma_a B''^T),
//           A'' = sum_ij (Sigma_a)_ij ad(E_i) ad(E_j), C = sum_ij (Sigma_a)_ij ad(E_i) Sigma_b'
//           ad(E_j)^T (Wang & Chirikjian 2008, IJRR 27(11), eq. 32, their sums over the basis);
//   fourth: the same expectation in Barfoot & Furgale's closed form (T-RO 30(3), 2014, eqs.
//           55-58: <<.>> operators on the 3 x 3 blocks), evaluated without basis sums.
// Both "second" (W&C count powers of Sigma) and "fourth" (B&F count powers of xi) keep every term
// of the covariance up to fourth order in the errors; the test checks that they agree to
// rounding, and the Monte Carlo sweep in docs/accuracy.md shows where they and first order break.
#include <span>

#include "kinerr/se3/chain.hpp"

namespace kinerr {

struct SE3Gaussian {
  SE3 mean;
  Matrix6d covariance = Matrix6d::Zero();
};

enum class SE3GaussianOrder { first, second, fourth };
const char* to_string(SE3GaussianOrder order);

/// T_a T_b for independent Gaussians, per the header comment.
SE3Gaussian compose(const SE3Gaussian& a, const SE3Gaussian& b, SE3GaussianOrder order);

/// Mean and variance of a joint error: a WrappedNormal gives (0, s^2) of its underlying normal;
/// other angle models the moments of their density on [-pi, pi). In closed form or by a short
/// quadrature where exact: uniform backlash (0, w^2 / 12); von Mises (0, 2 int_0^cut t^2 f) on
/// panels of one standard deviation (f < 1e-18 f(0) beyond the cut); an offset mu of either, or of
/// a wrapped normal, (mu, var) when no mass lies beyond pi - |mu|. Otherwise
/// error_moments_by_quadrature(). Length models: the moments of their density over support()
/// (panels no wider than smoothness()).
struct ErrorMoments {
  double mean = 0.0;
  double variance = 0.0;
};
ErrorMoments error_moments(const AngleErrorModel& model);
/// Any angle model, from cdf integrals: E e = pi - int F, E e^2 = pi^2 - 2 int e F on [-pi, pi)
/// (4096 panels of 16-point Gauss-Legendre, 65536 cdf values; kinks and jumps cost little).
ErrorMoments error_moments_by_quadrature(const AngleErrorModel& model);
ErrorMoments error_moments(const LengthErrorModel& model);

/// The factors of the chain as Gaussians, base first: base (exact); per joint
/// before exp(S^ (v + mean e)) after with Sigma = var(e) s s^T, s = Ad(before) S; a link error
/// exp(m + delta) as mean exp(m^) with left covariance Sigma_link (exact for m = 0; an O(|m|
/// |delta|) approximation otherwise); tool (exact).
std::vector<SE3Gaussian> gaussian_factors(const SE3Chain& chain);

/// The end pose: gaussian_factors() composed base to tip.
SE3Gaussian propagate_gaussian(const SE3Chain& chain, SE3GaussianOrder order);
/// The same from factors computed once (gaussian_factors(chain)), for several orders.
SE3Gaussian propagate_gaussian(std::span<const SE3Gaussian> factors, SE3GaussianOrder order);

}  // namespace kinerr
