#pragma once
// Bessel functions of the first kind J_n(x) of integer order, all orders at once: the hot path of
// both the link transforms (J_k(p L), paper eq. 9) and the synthesis (J_n(p r), eq. 5).
//
// Regimes (see docs/conventions.md, "Bessel tables"):
//  - x >= max(order, threshold): J_0, J_1 from the Hankel asymptotic expansion, then the forward
//    recurrence J_{n+1} = (2n/x) J_n - J_{n-1}, which is stable while n < x;
//  - otherwise Miller's backward recurrence from a start order above both n and x, normalised by
//    J_0 + 2 sum_k J_{2k} = 1, with rescaling against overflow.
// Negative orders use J_{-n}(x) = (-1)^n J_n(x); negative arguments J_n(-x) = (-1)^n J_n(x).
#include <cstddef>
#include <span>
#include <vector>

namespace kinerr {

/// Writes J_n(x) for n = 0..max_order to out[0..max_order].
/// @throws InvalidInput if max_order < 0 or x is not finite.
void bessel_j_orders(int max_order, double x, std::span<double> out);

/// J_n(x) for one integer order n (any sign) and finite x.
/// @throws InvalidInput if x is not finite.
double bessel_j(int n, double x);

/// J_n(x_i) for all n = 0..max_order and all arguments x_i, computed once and reused
/// (plan/execute: build the table when the grid is planned, read it on every execution).
/// Storage is argument-major: at(i, n) = data()[i * (max_order + 1) + n].
class BesselTable {
 public:
  BesselTable() = default;
  /// @throws InvalidInput if max_order < 0 or any argument is not finite.
  BesselTable(int max_order, std::span<const double> arguments);

  int max_order() const { return max_order_; }
  std::size_t size() const { return count_; }
  /// J_n(x_i) for 0 <= n <= max_order.
  double at(std::size_t i, int n) const { return values_[i * stride() + static_cast<std::size_t>(n)]; }
  /// J_n(x_i) for |n| <= max_order, using J_{-n} = (-1)^n J_n.
  double signed_order(std::size_t i, int n) const {
    return n >= 0 ? at(i, n) : ((-n) % 2 == 0 ? at(i, -n) : -at(i, -n));
  }
  const double* data() const { return values_.data(); }
  std::size_t stride() const { return static_cast<std::size_t>(max_order_) + 1; }

 private:
  int max_order_ = 0;
  std::size_t count_ = 0;
  std::vector<double> values_;
};

}  // namespace kinerr
