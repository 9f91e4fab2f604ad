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
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "kinerr/core/provenance.hpp"

#include "kinerr/core/bessel.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/group.hpp"

namespace kinerr {

/// Band limit: |m|, |n| <= M. The largest accepted value.
inline constexpr int kMaxBandLimit = 512;
/// Most p-nodes a RadialQuadrature rule builds (the configuration loader refuses more too).
inline constexpr int kMaxRadialNodes = 10000000;

/// Bessel values below this are dropped from translation products: spectrum rows are bounded by
/// 1 in modulus, so the omitted terms change no entry by more than about 2e-18.
inline constexpr double kNegligibleBessel = 1e-18;
/// Row entries (of modulus <= 1) below this are treated as zero by translation products.
inline constexpr double kNegligibleRowEntry = 1e-18;

/// A stretch of a factor list (base first): factors [begin, begin + period) repeated `repeats`
/// times in a row. Its spectrum is B^repeats with B = F_{begin+period-1} ... F_begin.
struct FactorRun {
  std::size_t begin = 0;
  std::size_t period = 1;
  std::size_t repeats = 1;
};

/// Longest block of factors that find_factor_runs() looks for (a link is two factors).
inline constexpr std::size_t kMaxRunPeriod = 16;

/// Splits `factors` into consecutive runs of identical blocks (identity_key(); empty keys match
/// only the same object), greedily from the base, each run covering as many factors as possible.
/// Every factor lies in exactly one run.
std::vector<FactorRun> find_factor_runs(std::span<const SE2FactorPtr> factors);

/// How SE2SpectrumPlan multiplies runs of identical factors. position_row(): by row products
/// (k products per factor, O(k M w) per node with w the translation bandwidth), by repeated
/// squaring of the block's (2M+1)^2 matrix per node (O(M^3 log k)), or whichever an operation
/// count says is cheaper (automatic, the default). full_spectrum() squares for automatic and
/// matrix_powers, and multiplies factor by factor for row_products.
enum class RunPowerPolicy { automatic, row_products, matrix_powers };

/// The IUR matrix U(g, p) of eq. 4 truncated to |m|, |n| <= M.
/// @throws InvalidInput if M < 0, M > kMaxBandLimit or p < 0.
Eigen::MatrixXcd se2_iur(const SE2& g, double p, int band_limit);

/// Nodes p_k >= 0 and weights mu_k of a rule for int_0^pmax h(p) p dp ~ sum_k mu_k h(p_k): the
/// measure p dp is folded into the weights, so a node at p = 0 may carry weight (see trapezoid()).
struct RadialQuadrature {
  std::vector<double> nodes;
  std::vector<double> weights;
  std::string rule;  ///< "paper_uniform", "trapezoid", "gauss_legendre"
  Provenance parameters;

  /// The paper's rule: p_k = k dp (k = 1..count), mu_k = dp p_k. Misses the p = 0 end correction
  /// and so shifts the position density by about -dp^2 / (24 pi) (docs/conventions.md).
  /// @throws InvalidInput if dp <= 0, count < 1 or dp count or dp^2 count is not finite;
  /// ResourceLimit if count > kMaxRadialNodes.
  static RadialQuadrature paper_uniform(double dp, int count);
  /// Trapezoid on p_k = k dp (k = 0..count) for the integrand p h(p), with the Euler-Maclaurin
  /// end correction at p = 0, which for that odd integrand is (dp^2/12) h(0): a node at p = 0
  /// with weight dp^2/12. The node at pmax gets the usual half weight.
  static RadialQuadrature trapezoid(double dp, int count);
  /// Gauss-Legendre with `order` nodes on each of `panels` equal panels of [0, pmax].
  /// @throws InvalidInput for pmax not finite and > 0, panels < 1 or order outside [1, 200];
  /// ResourceLimit if panels x order > kMaxRadialNodes.
  static RadialQuadrature gauss_legendre(double pmax, int panels, int order);

  double pmax() const;
  std::size_t size() const { return nodes.size(); }
  void validate() const;
};

/// Plan for spectra: a band limit, a p-grid, and cached Bessel values J_k(p_j r), k = 0..2M, for
/// each distinct translation length r the factors use. Building is cheap; the caches fill on
/// first use (under a lock, so one plan may be shared by threads) and are reused by every later
/// chain with the same lengths (same grids, new error parameters: the design-loop case). A table
/// is a pure function of its length: what was cached before never changes a result.
class SE2SpectrumPlan {
 public:
  /// @throws InvalidInput for band_limit outside [0, kMaxBandLimit] or an invalid quadrature.
  SE2SpectrumPlan(int band_limit, RadialQuadrature quadrature);

  int band_limit() const { return band_limit_; }
  int dimension() const { return 2 * band_limit_ + 1; }
  const RadialQuadrature& quadrature() const { return quadrature_; }
  std::size_t node_count() const { return quadrature_.size(); }
  double node(std::size_t k) const { return quadrature_.nodes[k]; }

  /// Threads for position_row(), full_spectrum() and the syntheses planned from this plan;
  /// 0 (the default): all hardware threads. Results do not depend on it: every node and grid
  /// point is computed by one thread in a fixed order. @throws InvalidInput if threads < 0.
  void set_threads(int threads);
  /// The thread count in use (>= 1; 1 when kinerr is built without OpenMP).
  int threads() const;
  void set_run_power_policy(RunPowerPolicy policy) { run_power_policy_ = policy; }
  RunPowerPolicy run_power_policy() const { return run_power_policy_; }

  /// J_0..J_{2M}(p_k r) for all nodes k (rows k), cached per r.
  const BesselTable& translation_bessel(double r) const;
  /// Largest order j <= 2M with |J_j(p_k r)| >= kNegligibleBessel at some node (0 if none):
  /// translation products skip orders beyond it. Cached with translation_bessel().
  int translation_bandwidth(double r) const;
  /// The same for the nodes first_node .. first_node + count - 1 only.
  int translation_bandwidth(double r, std::size_t first_node, std::size_t count) const;
  /// The same values as a column-major (nodes x (4M+1)) matrix of signed orders: column j + 2M
  /// holds J_j(p_k r) for j = -2M..2M. Cached per r alongside translation_bessel().
  const Eigen::MatrixXd& translation_bessel_signed(double r) const;

  /// Row m = 0 of the chain's spectrum at every node: a (nodes x (2M+1)) matrix whose row k is
  /// e_0^T F_K^(p_k) ... F_1^(p_k), column n + M. This is all the position marginal needs.
  /// Runs of identical factors (find_factor_runs()) are multiplied as the run power policy says.
  /// Nodes are processed in fixed blocks; the first block runs alone first, so that lazily filled
  /// caches (Bessel tables here, coefficient tables in error models) are complete before threads
  /// share them.
  Eigen::MatrixXcd position_row(std::span<const SE2FactorPtr> factors) const;
  /// The whole truncated spectrum F_K^ ... F_1^ at every node (for the full density). Runs of
  /// identical factors are raised to their power by repeated squaring.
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
    int bandwidth = 0;
    std::vector<int> node_bandwidth;
  };
  int threads_ = 0;
  RunPowerPolicy run_power_policy_ = RunPowerPolicy::automatic;
  const TranslationTables& translation_tables(double r) const;
  struct TranslationCache {
    std::mutex mutex;  // held while a table is looked up or built; entries are never removed
    std::map<double, std::unique_ptr<TranslationTables>> tables;
  };
  std::unique_ptr<TranslationCache> translation_cache_ = std::make_unique<TranslationCache>();
};

}  // namespace kinerr
