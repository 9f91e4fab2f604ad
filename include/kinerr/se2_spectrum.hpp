#pragma once
// SE(2) Fourier spectra on a grid of the radial frequency p (paper section 2.2 and eq. 9).
//
// Conventions (docs/conventions.md): the irreducible unitary representation is
//   u_mn(g(r, phi, theta), p) = i^(n-m) exp(-i [n theta + (m-n) phi]) J_{n-m}(p r)   (eq. 4),
// the transform f^(p) = int f(g) U(g^{-1}, p) dg (eq. 2), truncated to |m|, |n| <= M and stored as
// a (2M+1) x (2M+1) matrix indexed [m + M, n + M]. The transform of a convolution f1 * f2 is
// f2^ f1^ (reversed order), so a chain g_1 ... g_K (base first) has spectrum F_K^ ... F_1^.
#include <complex>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "kinerr/bessel.hpp"
#include "kinerr/se2.hpp"
#include "kinerr/se2_chain.hpp"

namespace kinerr {

/// Band limit: |m|, |n| <= M. The largest accepted value.
inline constexpr int kMaxBandLimit = 512;

/// The IUR matrix U(g, p) of eq. 4 truncated to |m|, |n| <= M.
/// @throws InvalidInput if M < 0, M > kMaxBandLimit or p < 0.
Eigen::MatrixXcd se2_iur(const SE2& g, double p, int band_limit);

/// Nodes p_k >= 0 and weights mu_k of a rule for int_0^pmax h(p) p dp ~ sum_k mu_k h(p_k): the
/// measure p dp is folded into the weights, so a node at p = 0 may carry weight (see trapezoid()).
struct RadialQuadrature {
  std::vector<double> nodes;
  std::vector<double> weights;
  std::string rule;  ///< "paper_uniform", "trapezoid", "gauss_legendre"
  nlohmann::json parameters;

  /// The paper's rule: p_k = k dp (k = 1..count), mu_k = dp p_k. Misses the p = 0 end correction
  /// and so shifts the position density by about -dp^2 / (24 pi) (docs/conventions.md).
  /// @throws InvalidInput if dp <= 0 or count < 1.
  static RadialQuadrature paper_uniform(double dp, int count);
  /// Trapezoid on p_k = k dp (k = 0..count) for the integrand p h(p), with the Euler-Maclaurin
  /// end correction at p = 0, which for that odd integrand is (dp^2/12) h(0): a node at p = 0
  /// with weight dp^2/12. The node at pmax gets the usual half weight.
  static RadialQuadrature trapezoid(double dp, int count);
  /// Gauss-Legendre with `order` nodes on each of `panels` equal panels of [0, pmax].
  static RadialQuadrature gauss_legendre(double pmax, int panels, int order);

  double pmax() const;
  std::size_t size() const { return nodes.size(); }
  void validate() const;
};

/// Plan for spectra: a band limit, a p-grid, and cached Bessel values J_k(p_j r), k = 0..2M, for
/// each distinct translation length r the factors use. Building is cheap; the caches fill on
/// first use and are reused by every later chain with the same lengths (same grids, new error
/// parameters: the design-loop case). Not thread-safe while caches fill.
class SE2SpectrumPlan {
 public:
  /// @throws InvalidInput for band_limit outside [0, kMaxBandLimit] or an invalid quadrature.
  SE2SpectrumPlan(int band_limit, RadialQuadrature quadrature);

  int band_limit() const { return band_limit_; }
  int dimension() const { return 2 * band_limit_ + 1; }
  const RadialQuadrature& quadrature() const { return quadrature_; }
  std::size_t node_count() const { return quadrature_.size(); }
  double node(std::size_t k) const { return quadrature_.nodes[k]; }

  /// J_0..J_{2M}(p_k r) for all nodes k (rows k), cached per r.
  const BesselTable& translation_bessel(double r) const;
  /// The same values as a column-major (nodes x (4M+1)) matrix of signed orders: column j + 2M
  /// holds J_j(p_k r) for j = -2M..2M. Cached per r alongside translation_bessel().
  const Eigen::MatrixXd& translation_bessel_signed(double r) const;

  /// Row m = 0 of the chain's spectrum at every node: a (nodes x (2M+1)) matrix whose row k is
  /// e_0^T F_K^(p_k) ... F_1^(p_k), column n + M. This is all the position marginal needs.
  Eigen::MatrixXcd position_row(std::span<const SE2FactorPtr> factors) const;
  /// The whole truncated spectrum F_K^ ... F_1^ at every node (for the full density).
  std::vector<Eigen::MatrixXcd> full_spectrum(std::span<const SE2FactorPtr> factors) const;
  /// Orientation Fourier coefficients E[exp(i n theta_ee)], n = -N..N (index n + N): the diagonal
  /// of the spectrum at p = 0, exact up to the band limit N (default: the plan's M).
  std::vector<std::complex<double>> orientation_coefficients(std::span<const SE2FactorPtr> factors,
                                                             int band_limit = -1) const;

 private:
  int band_limit_;
  RadialQuadrature quadrature_;
  struct TranslationTables {
    BesselTable by_node;
    Eigen::MatrixXd signed_orders;
  };
  const TranslationTables& translation_tables(double r) const;
  mutable std::map<double, std::unique_ptr<TranslationTables>> translation_cache_;
};

}  // namespace kinerr
