#pragma once
// Tolerance queries of a planar chain and their gradients with respect to the spreads of its
// joint and link-length errors, through the Fourier pipeline (docs/conventions.md, "Tolerance
// allocation"). Base frame, with the target shift T(-x0) in front of the factors f_0 ... f_K:
//
//   Psi_j = sum_k mu_k [e_j^T F_K(p_k) ... F_0(p_k)]_j eps J_1(p_k eps) / p_k,
//   P(|x - x0| < eps)                         = Re Psi_0,
//   P(|x - x0| < eps, |theta - theta0| < delta) = (delta/pi) Re Psi_0
//                                    + sum_{j=1}^{J} 2 Re[e^{-i j theta0} sin(j delta)/(pi j)
//                                    Psi_j].
//
// The product is multilinear in the factors, so dP/ds for a spread s of factor q is the same sum
// with F_q replaced by dF_q/ds (the product rule, one term per factor that s enters):
//   joint:          dF/ds = diag(e^{i n theta0} dc_n/ds)             (circle/spread.hpp);
//   normal length:  dE[J_j(p(L+d))]/ds = s p^2 E[J_j''(p(L+d))] (the heat equation
//                   d phi/ds = s phi''), J'' = (J_{j-2} - 2 J_j + J_{j+2}) / 4, so
//                   (r dF)_n = -(s p^2/4) [(r F)_{n+2} + 2 (r F)_n + (r F)_{n-2}];
//   uniform length: dE[J]/dw = (1/w) ([J(p(L+w/2)) + J(p(L-w/2))]/2 - E[J]).
// The suffix rows e_j^T F_K ... F_{q+1} are computed once and shared by every parameter.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {

/// A spread allocation varies: joint `link`'s error model (circle/spread.hpp), or link `link`'s
/// length error (normal: stddev, uniform: width). `link` is 0-based.
struct SpreadParameter {
  enum class Kind { joint, length };
  Kind kind = Kind::joint;
  std::size_t link = 0;
};

/// The parameter's current spread. @throws InvalidInput ("links[i].joint_error",
/// "links[i].length_error") if the link has no such error or its family has no spread.
double spread_value(const SE2Chain& chain, const SpreadParameter& parameter);
/// "stddev", "width", "scale".
std::string spread_name(const SE2Chain& chain, const SpreadParameter& parameter);
/// The chain with the parameters' spreads replaced (same families). @throws InvalidInput.
SE2Chain with_spreads(const SE2Chain& chain, std::span<const SpreadParameter> parameters,
                      std::span<const double> spreads);

/// P(|x - x0| < eps) in the world frame, optionally jointly with |theta - theta0| < delta.
struct ToleranceQuery {
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  ///< x0
  double theta0 = 0.0;                               ///< world orientation (rad)
  double eps = 0.0;                                  ///< > 0
  std::optional<double> delta;                       ///< (rad), > 0
  /// The frequency sum stops after 8 consecutive terms below this (as se2/queries.hpp), at the
  /// band limit at the latest.
  double joint_tolerance = 1e-9;
};

struct QueryGradient {
  double value = 0.0;
  std::vector<double> gradient;  ///< dP/ds per parameter (empty for value-only calls)
  int frequencies = 1;           ///< j = 0 .. frequencies - 1 used
};

/// Length-error factors kept across calls, keyed by (model object, length): a factor tabulates
/// E[J_j(p (L + delta))] on first use, and a design loop asks again and again about chains that
/// share most of their models. Holds the models it is keyed by (no reuse of a freed address).
/// Not thread-safe: one cache per caller thread.
class LengthFactorCache {
 public:
  /// Entries kept (least recently used dropped first): a table is (nodes x (2M+1)) doubles,
  /// ~1 MB at M = 100 and 600 nodes.
  static constexpr std::size_t kCapacity = 32;
  SE2FactorPtr get(double length, const LengthErrorModelPtr& model);

 private:
  struct Entry {
    double length;
    LengthErrorModelPtr model;
    SE2FactorPtr factor;
  };
  std::vector<Entry> entries_;  // most recent last, at most kCapacity
};

/// The query and (for non-empty `parameters`) its gradient on `plan`, base frame. Node blocks
/// run in parallel on plan.threads(); results do not depend on the count.
/// @throws InvalidInput for eps or delta not finite and > 0, or a parameter the chain lacks.
QueryGradient tolerance_query(const SE2SpectrumPlan& plan, const SE2Chain& chain,
                              const ToleranceQuery& query,
                              std::span<const SpreadParameter> parameters = {},
                              LengthFactorCache* cache = nullptr);

}  // namespace kinerr
