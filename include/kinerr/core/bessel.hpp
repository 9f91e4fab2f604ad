#pragma once
// Bessel functions of the first kind J_n(x) of integer order, all orders at once: the hot path of
// both the link transforms (J_k(p L), paper eq. 9) and the synthesis (J_n(p r), eq. 5).
//
// Regimes (see docs/conventions.md, "Bessel tables"), for |x| and top order N:
//  - |x| < 2^-13: the power series;
//  - |x| < 25: Miller's backward recurrence from a start order above both N and |x|, normalised
//    by J_0 + 2 sum_k J_{2k} = 1, with rescaling against overflow;
//  - |x| >= 25: J_0, J_1 from the Hankel asymptotic expansion, the forward recurrence
//    J_{n+1} = (2n/x) J_n - J_{n-1} up to min(N, |x|) (stable while n < |x|), and for N > |x|
//    Miller's recurrence for the orders above |x|, matched to the forward values.
// Negative orders use J_{-n}(x) = (-1)^n J_n(x); negative arguments J_n(-x) = (-1)^n J_n(x).
// Values below the smallest double underflow to subnormals or zero, never to NaN.
//
// Accuracy (tests/test_bessel.cpp, against mpmath): relative error, or error relative to the
// envelope sqrt(2/(pi |x|)) where J_n oscillates (|x| > n), below 1e-15 for |x| >> n, and a few
// 1e-15 up to 1.6e-14 (turning point n ~ |x| ~ 120) for orders up to 120 and |x| up to 1e5. The
// recurrences' rounding errors grow with the number of orders they run over: for orders in the
// thousands expect about 2.5e-17 per order.
#include <cstddef>
#include <memory>
#include <new>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace kinerr {

namespace detail {
/// std::allocator whose value-initialisation leaves a double uninitialised, so that sizing a table
/// that is filled right afterwards does not first write zeros over it.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() noexcept = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>& /*other*/) noexcept {}
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
}  // namespace detail

/// Writes J_n(x) for n = 0..max_order to out[0..max_order].
/// @throws InvalidInput if max_order < 0, x is not finite, or out has fewer than max_order + 1
/// values.
void bessel_j_orders(int max_order, double x, std::span<double> out);

/// J_n(x) for one integer order n (any sign) and finite x.
/// @throws InvalidInput if x is not finite.
double bessel_j(int n, double x);

/// The table of BesselTable in order-major layout, written into the caller's memory:
/// out[n * arguments.size() + i] = J_n(x_i) for n = 0..max_order (the same values as
/// BesselTable(max_order, arguments).at(i, n), bit for bit). For consumers that sum over the
/// arguments order by order (the polar synthesis), without a transposed copy.
/// @throws InvalidInput if max_order < 0, an argument is not finite, or out holds fewer than
/// (max_order + 1) * arguments.size() values.
void bessel_j_order_major(int max_order, std::span<const double> arguments, std::span<double> out);

/// J_n(x_i) for all n = 0..max_order and all arguments x_i, computed once and reused
/// (plan/execute: build the table when the grid is planned, read it on every execution).
/// Storage is argument-major: at(i, n) = data()[i * (max_order + 1) + n]. Arguments in the same
/// regime are evaluated several at a time (the backward recurrence of a group starts at the
/// largest start order of its members), so a value can differ from bessel_j_orders in the last
/// bits; both have the accuracy stated above.
class BesselTable {
 public:
  BesselTable() = default;
  /// @throws InvalidInput if max_order < 0 or any argument is not finite.
  /// @throws ResourceLimit if (max_order + 1) * arguments.size() values cannot be addressed.
  BesselTable(int max_order, std::span<const double> arguments);

  int max_order() const { return max_order_; }
  std::size_t size() const { return count_; }
  /// J_n(x_i) for 0 <= n <= max_order.
  double at(std::size_t i, int n) const {
    return values_[i * stride() + static_cast<std::size_t>(n)];
  }
  /// J_n(x_i) for |n| <= max_order, using J_{-n} = (-1)^n J_n.
  double signed_order(std::size_t i, int n) const {
    return n >= 0 ? at(i, n) : ((-n) % 2 == 0 ? at(i, -n) : -at(i, -n));
  }
  const double* data() const { return values_.data(); }
  std::size_t stride() const { return static_cast<std::size_t>(max_order_) + 1; }

 private:
  int max_order_ = 0;
  std::size_t count_ = 0;
  std::vector<double, detail::DefaultInitAllocator<double>> values_;
};

}  // namespace kinerr
