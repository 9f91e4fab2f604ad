// Bessel functions J_n(x) of integer order for all orders at once (see include/kinerr/bessel.hpp).
//
// Regimes for x = |argument| and top order N:
//  - x < 2^-13: three terms of the power series;
//  - x < 25: Miller's backward recurrence from an order M above max(N, x), normalised by
//    J_0 + 2 sum_k J_2k = 1;
//  - x >= 25: J_0 and J_1 from the Hankel expansion, the forward recurrence up to min(N, x), and
//    for N > x Miller's recurrence for the orders above x, matched to the forward values.
// Both recurrences advance two orders per step (J_{n+2} from J_n and J_{n-1} directly), which
// halves the dependency chain without changing the size of the rounding errors. BesselTable
// evaluates arguments of the same regime together in two-lane vectors: Hankel arguments in blocks
// of four pairs, Miller arguments four at a time.
#include "kinerr/bessel.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <type_traits>
#include <vector>

#include "kinerr/errors.hpp"

// The four-lane vector helpers are internal and inlined, so the ABI note GCC gives for passing
// them without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace kinerr {
namespace {

using Index = std::int64_t;

// Where J_0..J_N of one argument go: J_n at p[n * stride] (stride 1 for one argument's orders
// side by side, the argument count for an order-major table).
struct Row {
  double* p = nullptr;
  std::size_t stride = 1;
  double& operator[](Index n) const { return p[static_cast<std::size_t>(n) * stride]; }
};
// Two arguments side by side with GCC/Clang vector extensions: one SSE2 register on baseline
// x86-64 (NEON on AArch64, emulated elsewhere).
using Vec2 = double __attribute__((vector_size(16)));
using Vec2Bits = std::uint64_t __attribute__((vector_size(16)));
// Four arguments side by side: one AVX register in the AVX2 and AVX-512 builds of the table
// kernels (two SSE2 registers in the baseline build).
using Vec4 = double __attribute__((vector_size(32)));
using Vec4Bits = std::uint64_t __attribute__((vector_size(32)));

// Below this argument the power series J_n(x) = (x/2)^n/n! (1 - q/(n+1) + q^2/(2(n+1)(n+2)))
// with q = x^2/4 is exact to rounding (the next term is below q^3/6 < 1e-26), and the backward
// recurrence would need 2k/x close to overflow for tiny x.
constexpr double kSeriesLimit = 0x1p-13;

// At and above this argument J_0 and J_1 come from the Hankel expansion: for x >= 25 its terms
// fall below 2^-56 before the asymptotic series starts to diverge.
constexpr double kHankelThreshold = 25.0;

// Longer order ranges first look for the order above which J_n underflows to zero.
constexpr Index kLongOrderRange = 256;

// Backward-recurrence rescaling: when a value exceeds kBig, the recurrence state is multiplied by
// kSmall; stored values are corrected once at the end.
constexpr int kRescaleExponent = 450;
constexpr double kBig = 0x1p450;
constexpr double kSmall = 0x1p-450;

constexpr double kInvSqrtPi = 0x1.20dd750429b6dp-1;  // 1/sqrt(pi)

template <class V>
struct BitsOf {
  using type = std::uint64_t;
};
template <>
struct BitsOf<Vec2> {
  using type = Vec2Bits;
};
template <>
struct BitsOf<Vec4> {
  using type = Vec4Bits;
};

template <class V>
constexpr int kLanes = static_cast<int>(sizeof(V) / sizeof(double));

// The same coefficients broadcast to every lane, so that the vector code loads them directly.
template <class V, std::size_t K>
constexpr std::array<V, K> splat(const std::array<double, K>& c) {
  std::array<V, K> r{};
  for (std::size_t i = 0; i < K; ++i) r[i] = V{} + c[i];
  return r;
}

// ---------------------------------------------------------------------------------------------
// sin x and cos x for 0 <= x < kSinCosLimit, to about one ulp, for scalars and Vec2.

// x = k pi/2 + r with pi/2 = kPiOver2Hi + kPiOver2Lo; kPiOver2Hi has 33 significant bits, so
// k * kPiOver2Hi is exact for k < 2^20 and x - k * kPiOver2Hi is exact (Sterbenz). The absolute
// error of r is below 2^-60 for x < kSinCosLimit.
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
constexpr double kPiOver2Hi = 0x1.921fb544p+0;
constexpr double kPiOver2Lo = 0x1.0b4611a626331p-34;
constexpr double kSinCosLimit = 0x1p20;
// Adding 1.5 * 2^52 rounds to an integer and leaves it in the low mantissa bits.
constexpr double kRoundShifter = 0x1.8p52;

// Taylor coefficients on |r| <= pi/4 (plus rounding slack): sin r = r + r z S(z), cos r = 1 + z
// C(z) with z = r^2, S and C of degree 7. The first omitted terms, r^19/19! and r^18/18!, are below
// 2e-18 there.
struct TrigCoefficients {
  std::array<double, 8> sin{};
  std::array<double, 8> cos{};
};
constexpr TrigCoefficients trig_coefficients() {
  TrigCoefficients t;
  long double f = 1.0L;  // 1/j!
  for (int j = 1; j <= 17; ++j) {
    f /= j;
    const long double sign = ((j / 2) % 2 == 0) ? 1.0L : -1.0L;
    if (j >= 3 && j % 2 == 1) t.sin[(j - 3) / 2] = static_cast<double>(sign * f);
    if (j >= 2 && j % 2 == 0) t.cos[(j - 2) / 2] = static_cast<double>(sign * f);
  }
  return t;
}
constexpr TrigCoefficients kTrig = trig_coefficients();

// c[0] + c[1] z + ... + c[7] z^7 by Estrin's scheme: the same number of operations as Horner's
// rule, a third of its dependency chain.
template <class V>
inline V polynomial(const std::array<V, 8>& c, const V& z) {
  const V z2 = z * z;
  const V z4 = z2 * z2;
  const V lo = (c[0] + c[1] * z) + z2 * (c[2] + c[3] * z);
  const V hi = (c[4] + c[5] * z) + z2 * (c[6] + c[7] * z);
  return lo + z4 * hi;
}

// ---------------------------------------------------------------------------------------------
// J_0 and J_1 for x >= kHankelThreshold: J_nu = sqrt(2/(pi x)) (P cos chi - Q sin chi) with
// chi = x - (nu/2 + 1/4) pi (DLMF 10.17.3).

constexpr int kHankelMaxTerms = 10;
struct HankelCoefficients {
  std::array<double, kHankelMaxTerms> p{};  // P(nu, x) = sum_m p[m] x^(-2m)
  std::array<double, kHankelMaxTerms> q{};  // Q(nu, x) = sum_m q[m] x^(-2m-1)
};

// a_k(nu) = prod_{j=1..k} (4nu^2 - (2j-1)^2) / (k! 8^k); P takes (-1)^m a_{2m}, Q (-1)^m a_{2m+1}.
constexpr HankelCoefficients hankel_coefficients(int nu) {
  HankelCoefficients c;
  long double a = 1.0L;
  const long double mu = 4.0L * nu * nu;
  for (int k = 0; k < 2 * kHankelMaxTerms; ++k) {
    if (k > 0) a *= (mu - static_cast<long double>((2 * k - 1) * (2 * k - 1))) / (8.0L * k);
    const int m = k / 2;
    const long double sign = (m % 2 == 0) ? 1.0L : -1.0L;
    if (k % 2 == 0) {
      c.p[m] = static_cast<double>(sign * a);
    } else {
      c.q[m] = static_cast<double>(sign * a);
    }
  }
  return c;
}
constexpr HankelCoefficients kHankel0 = hankel_coefficients(0);
constexpr HankelCoefficients kHankel1 = hankel_coefficients(1);
// Every constant of the kernels, broadcast to the lanes of V. The kernels read them through a
// reference the optimiser cannot see through: otherwise GCC rebuilds each broadcast from a scalar
// (two instructions per use on baseline SSE2) instead of using the stored vector as an operand.
template <class V>
struct LaneConstants {
  std::array<V, 8> sin{};
  std::array<V, 8> cos{};
  std::array<V, kHankelMaxTerms> p0{};
  std::array<V, kHankelMaxTerms> q0{};
  std::array<V, kHankelMaxTerms> p1{};
  std::array<V, kHankelMaxTerms> q1{};
  V one{};
  V two{};
  V two_over_pi{};
  V shifter{};
  V pi_over_2_hi{};
  V pi_over_2_lo{};
  V inv_sqrt_pi{};
};
template <class V>
constexpr LaneConstants<V> make_lane_constants() {
  LaneConstants<V> k;
  k.sin = splat<V>(kTrig.sin);
  k.cos = splat<V>(kTrig.cos);
  k.p0 = splat<V>(kHankel0.p);
  k.q0 = splat<V>(kHankel0.q);
  k.p1 = splat<V>(kHankel1.p);
  k.q1 = splat<V>(kHankel1.q);
  k.one = V{} + 1.0;
  k.two = V{} + 2.0;
  k.two_over_pi = V{} + kTwoOverPi;
  k.shifter = V{} + kRoundShifter;
  k.pi_over_2_hi = V{} + kPiOver2Hi;
  k.pi_over_2_lo = V{} + kPiOver2Lo;
  k.inv_sqrt_pi = V{} + kInvSqrtPi;
  return k;
}
template <class V>
alignas(64) constexpr LaneConstants<V> kLaneConstants = make_lane_constants<V>();

template <class V>
inline const LaneConstants<V>& lane_constants() {
  const LaneConstants<V>* p = &kLaneConstants<V>;
  __asm__("" : "+r"(p));  // hides the values, keeps them in memory
  return *p;
}

template <class V>
inline void sincos_reduced(const V& x, V& s, V& c) {
  using Bits = typename BitsOf<V>::type;
  constexpr std::uint64_t kSignBit = 0x8000000000000000ULL;
  const LaneConstants<V>& K = lane_constants<V>();
  const V shifted = x * K.two_over_pi + K.shifter;
  const V kf = shifted - K.shifter;
  const Bits k = std::bit_cast<Bits>(shifted);  // low bits hold round(x 2/pi)
  const V r = (x - kf * K.pi_over_2_hi) - kf * K.pi_over_2_lo;
  const V z = r * r;
  const Bits sr = std::bit_cast<Bits>(r + r * z * polynomial(K.sin, z));
  const Bits cr = std::bit_cast<Bits>(K.one + z * polynomial(K.cos, z));
  // Quadrant k mod 4: odd k swaps sin and cos; bit 1 of k (of k + 1) gives the sign of sin (cos).
  const Bits odd = -(k & 1);  // all ones for odd k
  const Bits sb = (cr & odd) | (sr & ~odd);
  const Bits cb = (sr & odd) | (cr & ~odd);
  s = std::bit_cast<V>(sb ^ ((k << 62) & kSignBit));
  c = std::bit_cast<V>(cb ^ (((k + 1) << 62) & kSignBit));
}

inline void sincos(double x, double& s, double& c) {
  if (x < kSinCosLimit) {
    sincos_reduced(x, s, c);
  } else {
    s = std::sin(x);
    c = std::cos(x);
  }
}

template <int Terms, class V>
inline V horner(const std::array<V, kHankelMaxTerms>& c, const V& y) {
  V s = c[Terms - 1];
  for (int m = Terms - 2; m >= 0; --m) s = s * y + c[m];
  return s;
}

// P and Q with Terms terms each (the terms behave like prod_j (2j-1)^2/(8 j x)).
template <int Terms, class V>
inline void hankel_with(const V& x, const V& s, const V& c, V& j0, V& j1) {
  const LaneConstants<V>& K = lane_constants<V>();
  const V inv = K.one / x;
  const V y = inv * inv;
  const V p0 = horner<Terms>(K.p0, y);
  const V q0 = inv * horner<Terms>(K.q0, y);
  const V p1 = horner<Terms>(K.p1, y);
  const V q1 = inv * horner<Terms>(K.q1, y);
  V root;
  if constexpr (std::is_same_v<V, double>) {
    root = std::sqrt(inv);
  } else {
    for (int l = 0; l < kLanes<V>; ++l) root[l] = std::sqrt(inv[l]);
  }
  // sqrt(2/(pi x)) with the 1/sqrt(2) of cos(pi/4) folded in. cos chi and sin chi are expanded in
  // cos x and sin x so that no rounded multiple of pi is subtracted from a large x:
  // chi_0 = x - pi/4:  sqrt2 cos chi_0 = c + s, sqrt2 sin chi_0 = s - c;
  // chi_1 = x - 3pi/4: sqrt2 cos chi_1 = s - c, sqrt2 sin chi_1 = -(s + c).
  const V amp = K.inv_sqrt_pi * root;
  const V sum = c + s;
  const V diff = s - c;
  j0 = amp * (p0 * sum - q0 * diff);
  j1 = amp * (p1 * diff + q1 * sum);
}

// Terms per series by the smallest argument: t terms in P and in Q leave out a_{2t} x^(-2t) and
// a_{2t+1} x^(-2t-1), which fall below 2^-56 for x above 23.6 (t = 10), 26.2 (9), 30.3 (8),
// 37.1 (7), 49.9 (6), 78.4 (5), 163 (4), 605 (3), 10097 (2); the thresholds round these up.
template <class V>
inline void hankel_j0_j1(const V& x, double x_min, const V& s, const V& c, V& j0, V& j1) {
  if (x_min >= 10500.0) {
    hankel_with<2>(x, s, c, j0, j1);
  } else if (x_min >= 640.0) {
    hankel_with<3>(x, s, c, j0, j1);
  } else if (x_min >= 170.0) {
    hankel_with<4>(x, s, c, j0, j1);
  } else if (x_min >= 80.0) {
    hankel_with<5>(x, s, c, j0, j1);
  } else if (x_min >= 52.0) {
    hankel_with<6>(x, s, c, j0, j1);
  } else if (x_min >= 38.0) {
    hankel_with<7>(x, s, c, j0, j1);
  } else if (x_min >= 31.0) {
    hankel_with<8>(x, s, c, j0, j1);
  } else if (x_min >= 27.0) {
    hankel_with<9>(x, s, c, j0, j1);
  } else {
    hankel_with<10>(x, s, c, j0, j1);
  }
}

inline void hankel_j0_j1(double x, double& j0, double& j1) {
  double s;
  double c;
  sincos(x, s, c);
  hankel_j0_j1(x, x, s, c, j0, j1);
}

// ---------------------------------------------------------------------------------------------
// Forward recurrence J_{n+1} = c_n J_n - J_{n-1}, c_n = 2n/x, stable while n < x. Two orders per
// step: J_{n+2} = (c_{n+1} c_n - 1) J_n - c_{n+1} J_{n-1}. Starts from jm = J_0, jc = J_1, calls
// store(n, J_n) for n = 2..n_to (n_to >= 1), and leaves jm = J_{n_to-1}, jc = J_{n_to}.
template <class V, class Store>
inline void forward(const V& tx, V& jm, V& jc, Index n_to, Store&& store) {
  const LaneConstants<V>& K = lane_constants<V>();
  Index n = 1;
  V nn = K.one;
  for (; n + 2 <= n_to; n += 2, nn += K.two) {
    const V cn = nn * tx;
    const V cn1 = (nn + K.one) * tx;
    const V a = cn1 * cn - K.one;
    const V j1 = cn * jc - jm;
    const V j2 = a * jc - cn1 * jm;
    jm = j1;
    jc = j2;
    store(n + 1, j1);
    store(n + 2, j2);
  }
  if (n < n_to) {
    const V j1 = (nn * tx) * jc - jm;
    jm = jc;
    jc = j1;
    store(n + 1, j1);
  }
}

// ---------------------------------------------------------------------------------------------
// Miller's backward recurrence.

// Extra orders above max(N, x) where the recurrence starts. Fitted (with about one order of
// slack) to the smallest margin that gives an exact-arithmetic truncation error below 2^-56 at
// every requested order, relative to the envelope: about 3 + 10.6 x^(1/3) when the top order is
// at the turning point n ~ x (Airy regime: J_n decays like exp(-(2/3) t^(3/2)) with
// n = x + t (x/2)^(1/3)), and about 22 / acosh(N/x) when N > x (Debye regime, where
// d ln J_n / dn = -acosh(n/x)). The result is even and at least n_top + 3, and it does not
// decrease with x.
Index miller_start(Index n_top, double x) {
  double margin = 4.0 + 10.6 * std::cbrt(x);
  const double nd = static_cast<double>(n_top);
  if (nd > x) margin = std::min(margin, 2.0 + 22.0 / std::acosh(nd / x));
  const Index m = static_cast<Index>(std::max(nd, x) + margin) + 1;
  return m + (m & 1);  // even, so that the sum rule collects f_M, f_{M-2}, ..., f_0
}

// Start orders for one top order N <= kLongOrderRange and x in [0, limit()) (the whole Miller
// range x < 25 and the orders above x for 25 <= x < N), tabulated on cells of width 1/2 at each
// cell's upper end (the start order does not decrease with x). One table per N for the whole
// process, filled on first use: the polar synthesis alone builds one Bessel table per radius.
class MillerStarts {
 public:
  static constexpr double kCellsPerUnit = 2.0;
  static const MillerStarts& shared(Index n_top) {
    static std::array<std::once_flag, kLongOrderRange + 1> once;
    static std::array<MillerStarts, kLongOrderRange + 1> tables;
    const auto i = static_cast<std::size_t>(n_top);
    std::call_once(once[i], [&] { tables[i] = MillerStarts(n_top); });
    return tables[i];
  }
  MillerStarts() = default;
  double limit() const { return limit_; }
  Index operator()(double x) const { return starts_[static_cast<std::size_t>(x * kCellsPerUnit)]; }

 private:
  explicit MillerStarts(Index n_top)
      : starts_(static_cast<std::size_t>(std::max(kHankelThreshold, static_cast<double>(n_top)) *
                                         kCellsPerUnit)) {
    for (std::size_t cell = 0; cell < starts_.size(); ++cell)
      starts_[cell] = miller_start(n_top, static_cast<double>(cell + 1) / kCellsPerUnit);
    limit_ = static_cast<double>(starts_.size()) / kCellsPerUnit;
  }
  std::vector<Index> starts_;
  double limit_ = 0.0;
};

// Collects the backward recurrence into out[0..n_max]. A value stored before r rescalings is
// multiplied by 2^(-450 r) only at the end, after the normalisation, so that no intermediate
// factor underflows. Only the last kKept rescalings are remembered: stored values stay below
// 2^810 and the normalisation factor is at most about 1 (as |J_n| <= 1), so a value older than
// that ends up below 2^-1400 and is zero.
class StoreAll {
 public:
  StoreAll() = default;
  StoreAll(Row out, Index n_max) : out_(out), n_max_(n_max) {}
  Index n_max() const { return n_max_; }
  void put(Index n, double v) { out_[n] = v; }
  // Values at indices above n were stored before this rescaling.
  void rescaled(Index n) {
    if (count_ == kKept) {
      std::copy(events_.begin() + 1, events_.end(), events_.begin());
      dropped_ = true;
      --count_;
    }
    events_[count_++] = n;
  }
  // Multiplies out[lo..n_max] by factor (|factor| <= 1 in normal use) and by 2^-450 for each
  // rescaling after the value was stored.
  void finish(Index lo, double factor) {
    if (count_ == 0) {
      for (Index n = lo; n <= n_max_; ++n) out_[n] *= factor;
      return;
    }
    int pending = count_ - 1;  // events_[count_ - 1] has the smallest index
    int older = 0;
    for (Index n = lo; n <= n_max_; ++n) {
      while (pending >= 0 && n > events_[pending]) {
        ++older;
        --pending;
        if (pending < 0 && dropped_) older = kKept + 1;
      }
      out_[n] =
          older == 0 ? out_[n] * factor : std::ldexp(out_[n] * factor, -kRescaleExponent * older);
    }
  }

 private:
  static constexpr int kKept = 4;
  Row out_;
  Index n_max_ = 0;
  std::array<Index, kKept> events_{};
  int count_ = 0;
  bool dropped_ = false;
};

// Keeps the single value f_n of the backward recurrence, rescaled along with it (the value never
// underflows early: the normalisation that follows does not increase it).
class StoreOne {
 public:
  explicit StoreOne(Index n) : n_(n) {}
  Index n_max() const { return n_; }
  void put(Index n, double v) {
    if (n == n_) value_ = v;
  }
  void rescaled(Index /*n*/) { value_ *= kSmall; }
  void finish(Index /*lo*/, double factor) { value_ *= factor; }
  double value() const { return value_; }

 private:
  Index n_;
  double value_ = 0.0;
};

struct BackwardResult {
  double f_lo;   // f at index lo
  double f_lo1;  // f at index lo + 1
  double sum;    // f_0 + 2 sum_k f_2k + f_0, meaningful when M is even and lo == 0
};

inline double abs_max(double a, double b) { return std::max(std::abs(a), std::abs(b)); }

// f_{k-1} = c_k f_k - f_{k+1} from f_{M+1} = 0, f_M = 1 down to f_lo (M - lo >= 2). Values with
// store_lo <= n <= sink.n_max() go to the sink.
template <class Sink>
BackwardResult backward(double x, Index m, Index lo, Index store_lo, Sink& sink) {
  const double tx = 2.0 / x;
  double fp = 0.0;  // f_{k+1}
  double fc = 1.0;  // f_k
  double sum = 2.0;
  Index k = m;
  double kk = static_cast<double>(m);
  if ((m - lo) % 2 != 0) {  // one single step so that pairs of steps end at lo
    const double f = kk * tx;
    fp = fc;
    fc = f;
    --k;
    kk -= 1.0;
  }
  const Index hi = sink.n_max();
  // Two steps: f_{k-1} = c_k f_k - f_{k+1}, f_{k-2} = (c_{k-1} c_k - 1) f_k - c_{k-1} f_{k+1}.
  auto two_steps = [&]() {
    const double ck = kk * tx;
    const double ck1 = (kk - 1.0) * tx;
    const double a = ck1 * ck - 1.0;
    const double f1 = ck * fc - fp;
    const double f2 = a * fc - ck1 * fp;
    fp = f1;
    fc = f2;
    sum += 2.0 * f2;
    k -= 2;
    kk -= 2.0;
    if (abs_max(f1, f2) > kBig) {
      fp *= kSmall;
      fc *= kSmall;
      sum *= kSmall;
      sink.rescaled(k + 1);
    }
  };
  while (k - lo >= 2 && k - 2 > hi) two_steps();
  while (k - lo >= 2) {
    two_steps();
    if (k + 1 <= hi && k + 1 >= store_lo) sink.put(k + 1, fp);
    if (k >= store_lo) sink.put(k, fc);
  }
  return {fc, fp, sum};
}

// The first order above x/2 from which |J_n(x)| <= (x/2)^n / n! (DLMF 10.14.4) is below half the
// smallest subnormal, so that J_n(x) rounds to zero; n_max + 1 if there is none up to n_max.
Index first_zero_order(Index n_max, double x) {
  constexpr double kLogHalfMinSubnormal = -745.2;  // log(2^-1075) = -745.13...
  const double log_half_x = std::log(0.5 * x);
  auto zero = [&](Index n) {
    const double nd = static_cast<double>(n);
    return nd * log_half_x - std::lgamma(nd + 1.0) < kLogHalfMinSubnormal;
  };
  Index lo = static_cast<Index>(0.5 * x) + 1;
  if (lo > n_max || !zero(n_max)) return n_max + 1;
  Index hi = n_max;  // zero(hi) holds; the bound decreases in n above x/2
  while (lo < hi) {
    const Index mid = lo + (hi - lo) / 2;
    if (zero(mid)) {
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  return hi;
}

inline double series_term(Index n, double t, double q) {
  const double a = static_cast<double>(n + 1);
  return t * (1.0 - q / a * (1.0 - 0.5 * q / (a + 1.0)));
}

// Orders 0..top at x >= kHankelThreshold from jm = J_0 and jc = J_1: the forward recurrence up to
// min(top, x), and for top > x the backward recurrence for the orders above x, matched to the
// forward values at n_fwd - 1 and n_fwd by least squares (two consecutive orders cannot both be
// near a zero).
template <class Start>
void from_j0_j1(Index top, double x, double jm, double jc, Row out, Start&& start) {
  out[0] = jm;
  if (top == 0) return;
  out[1] = jc;
  const Index n_fwd = static_cast<double>(top) < x ? top : static_cast<Index>(x);
  forward(2.0 / x, jm, jc, n_fwd, [out](Index n, double v) { out[n] = v; });
  if (top == n_fwd) return;
  StoreAll sink(out, top);
  const BackwardResult r = backward(x, start(top, x), n_fwd - 1, n_fwd + 1, sink);
  sink.finish(n_fwd + 1, (jm * r.f_lo + jc * r.f_lo1) / (r.f_lo * r.f_lo + r.f_lo1 * r.f_lo1));
}

// ---------------------------------------------------------------------------------------------
// One argument, all orders 0..n_max into out (x >= 0 finite). start(n_top, x) gives Miller's start
// order.
template <class Start>
void all_orders(Index n_max, double x, Row out, Start&& start) {
  if (x < kSeriesLimit) {
    const double q = 0.25 * x * x;
    const double half_x = 0.5 * x;
    double t = 1.0;  // (x/2)^n / n!
    for (Index n = 0; n <= n_max; ++n) {
      if (n > 0) t *= half_x / static_cast<double>(n);
      out[n] = series_term(n, t, q);
    }
    return;
  }
  Index top = n_max;
  if (n_max > kLongOrderRange && static_cast<double>(n_max) > x) {
    const Index z = first_zero_order(n_max, x);
    for (Index n = z; n <= n_max; ++n) out[n] = 0.0;
    top = z - 1;
  }
  if (x < kHankelThreshold) {
    StoreAll sink(out, top);
    const BackwardResult r = backward(x, start(top, x), 0, 0, sink);
    // The sum counted f_0 twice; J_0 + 2 sum J_2k = 1 fixes the normalisation.
    sink.finish(0, 1.0 / (r.sum - r.f_lo));
    return;
  }
  double j0;
  double j1;
  hankel_j0_j1(x, j0, j1);
  from_j0_j1(top, x, j0, j1, out, start);
}

inline void all_orders(Index n_max, double x, Row out) {
  all_orders(n_max, x, out, [](Index n_top, double v) { return miller_start(n_top, v); });
}

// J_n(x) for one order n >= 0 and x >= 0 finite, without storing the other orders.
double one_order(Index n, double x) {
  if (x < kSeriesLimit) {
    const double half_x = 0.5 * x;
    double t = 1.0;
    for (Index k = 1; k <= n && t != 0.0; ++k) t *= half_x / static_cast<double>(k);
    return series_term(n, t, 0.25 * x * x);
  }
  if (n > kLongOrderRange && static_cast<double>(n) > x && first_zero_order(n, x) <= n) return 0.0;
  if (x < kHankelThreshold) {
    StoreOne sink(n);
    const BackwardResult r = backward(x, miller_start(n, x), 0, 0, sink);
    sink.finish(0, 1.0 / (r.sum - r.f_lo));
    return sink.value();
  }
  double jm;
  double jc;
  hankel_j0_j1(x, jm, jc);
  if (n == 0) return jm;
  const Index n_fwd = static_cast<double>(n) < x ? n : static_cast<Index>(x);
  forward(2.0 / x, jm, jc, n_fwd, [](Index, double) {});
  if (n == n_fwd) return jc;
  StoreOne sink(n);
  const BackwardResult r = backward(x, miller_start(n, x), n_fwd - 1, n_fwd + 1, sink);
  sink.finish(0, (jm * r.f_lo + jc * r.f_lo1) / (r.f_lo * r.f_lo + r.f_lo1 * r.f_lo1));
  return sink.value();
}

// ---------------------------------------------------------------------------------------------
// Several arguments at once (BesselTable), in vectors V of kLanes<V> arguments.

// Hankel arguments are processed in blocks of kHankelChunks vectors: first J_0, J_1 for the whole
// block, then the recurrences. Each stage is a loop of independent iterations, so that the
// processor overlaps the long dependency chains of several vectors.
constexpr int kHankelChunks = 4;

template <class V>
using Chunks = std::array<V, kHankelChunks>;

// J_0 and J_1 for chunks <= kHankelChunks vectors of x in [kHankelThreshold, kSinCosLimit).
template <class V>
inline void hankel_block(const Chunks<V>& x, int chunks, Chunks<V>& jm, Chunks<V>& jc) {
  for (int c = 0; c < chunks; ++c) {
    V sn;
    V cs;
    sincos_reduced(x[c], sn, cs);
    double x_min = x[c][0];
    for (int l = 1; l < kLanes<V>; ++l) x_min = std::min(x_min, x[c][l]);
    hankel_j0_j1(x[c], x_min, sn, cs, jm[c], jc[c]);
  }
}

// Orders 0..n_max <= min x from hankel_block's J_0, J_1 into rows out[kLanes c + l].
// One vector's lanes into their rows at order n: a single vector store when the rows are
// neighbours in an order-major table (consecutive arguments, the usual case), else lane by lane.
template <class V>
inline bool packed_rows(const Row* rows) {
  bool packed = true;
  for (int l = 1; l < kLanes<V>; ++l)
    packed = packed && rows[l].p == rows[0].p + l && rows[l].stride == rows[0].stride;
  return packed;
}
template <class V>
inline void store_lanes(const Row* rows, bool packed, Index n, const V& v) {
  if (packed) {
    std::memcpy(&rows[0][n], &v, sizeof v);
  } else {
    for (int l = 0; l < kLanes<V>; ++l) rows[l][n] = v[l];
  }
}

template <class V>
inline void forward_block(Index n_max, const Chunks<V>& x, int chunks, Chunks<V>& jm, Chunks<V>& jc,
                          const Row* out) {
  constexpr int L = kLanes<V>;
  for (int c = 0; c < chunks; ++c) {
    const Row* rows = out + L * c;
    const bool packed = packed_rows<V>(rows);
    store_lanes(rows, packed, 0, jm[c]);
    if (n_max == 0) continue;
    store_lanes(rows, packed, 1, jc[c]);
    forward(lane_constants<V>().two / x[c], jm[c], jc[c], n_max,
            [rows, packed](Index n, const V& v) { store_lanes(rows, packed, n, v); });
  }
}

// 2 kLanes<V> arguments x in [kSeriesLimit, kHankelThreshold), n_max <= kLongOrderRange, one even
// start order m valid for all: the recurrence of backward() in two chains of vectors (which hides
// the latency of each), each lane rescaled on its own. The values of orders <= n_max stay in
// vectors until the normalisation, which is one vector product per order unless a lane was
// rescaled (tiny x), when the per-lane bookkeeping of StoreAll takes over.
template <class V>
inline void miller_group(Index n_max, const double* x, Index m, const Row* out) {
  constexpr int L = kLanes<V>;
  constexpr int kChains = 2;
  const LaneConstants<V>& K = lane_constants<V>();
  V tx[kChains];
  V fp[kChains];
  V fc[kChains];
  V even[kChains];  // f_M + f_{M-2} + ... + f_k
  V peak[kChains];
  for (int c = 0; c < kChains; ++c) {
    V xs;
    for (int l = 0; l < L; ++l) xs[l] = x[L * c + l];
    tx[c] = K.two / xs;
    fp[c] = V{};
    fc[c] = K.one;
    even[c] = K.one;
    peak[c] = V{};
  }
  std::array<std::array<V, kLongOrderRange + 2>, kChains> kept;  // f_n for n <= n_max
  std::unique_ptr<std::array<StoreAll, kChains * L>> sinks;      // made at the first rescaling
  // Overflow is checked every kCheckEvery double steps on the running sum of f^2 (which may reach
  // +inf): growth per double step is at most (2M/x)^2 < 2^45, so |f| stays below
  // kBig 2^(45 kCheckEvery) = 2^810.
  constexpr int kCheckEvery = 8;
  const V limit = K.one * (kBig * kBig);
  int since_check = 0;
  V kk = K.one * static_cast<double>(m);
  for (Index k = m; k >= 2;) {
    const V kk1 = kk - K.one;
    for (int c = 0; c < kChains; ++c) {
      const V ck = kk * tx[c];
      const V ck1 = kk1 * tx[c];
      const V a = ck1 * ck - K.one;
      const V f1 = ck * fc[c] - fp[c];
      const V f2 = a * fc[c] - ck1 * fp[c];
      fp[c] = f1;
      fc[c] = f2;
      even[c] += f2;
      peak[c] += f1 * f1 + f2 * f2;
    }
    kk -= K.two;
    k -= 2;
    if (++since_check == kCheckEvery) {
      since_check = 0;
      for (int c = 0; c < kChains; ++c) {
        const auto over = peak[c] > limit;  // all ones in lanes past the limit
        bool any = false;
        for (int l = 0; l < L; ++l) any = any || over[l] != 0;
        peak[c] = V{};
        if (!any) continue;
        if (!sinks) {
          sinks = std::make_unique<std::array<StoreAll, kChains * L>>();
          for (int l = 0; l < kChains * L; ++l) (*sinks)[l] = StoreAll(out[l], n_max);
        }
        const V scale = over ? K.one * kSmall : K.one;
        fp[c] *= scale;
        fc[c] *= scale;
        even[c] *= scale;
        for (int l = 0; l < L; ++l)
          if (over[l] != 0) (*sinks)[L * c + l].rescaled(k + 1);
      }
    }
    if (k + 1 <= n_max)
      for (int c = 0; c < kChains; ++c) kept[c][k + 1] = fp[c];
    if (k <= n_max)
      for (int c = 0; c < kChains; ++c) kept[c][k] = fc[c];
  }
  // J_0 + 2 sum J_2k = 1 with fc = f_0 counted once.
  for (int c = 0; c < kChains; ++c) {
    const V norm = K.one / (K.two * even[c] - fc[c]);
    const Row* rows = out + L * c;
    if (!sinks) {
      const bool packed = packed_rows<V>(rows);
      for (Index n = 0; n <= n_max; ++n) store_lanes(rows, packed, n, V(kept[c][n] * norm));
      continue;
    }
    for (Index n = 0; n <= n_max; ++n)
      for (int l = 0; l < L; ++l) rows[l][n] = kept[c][n][l];
    for (int l = 0; l < L; ++l) (*sinks)[L * c + l].finish(0, norm[l]);
  }
}

// Indices of arguments of one regime, gathered until there is one per lane. The lanes are loaded
// from the arguments only when the group is full (loading a vector that was just written lane by
// lane would stall on store forwarding).
template <int kCapacity>
struct Group {
  std::array<std::size_t, kCapacity> index{};
  int size = 0;
  // Adds an argument; true when the group is full.
  bool add(std::size_t i) {
    index[size++] = i;
    return size == kCapacity;
  }
};

// The table's rows J_0..J_n_max(|x_i|) at base + i stride, regime by regime: arguments wait in a
// group of their regime until it is full (Hankel arguments with all orders below x; Hankel
// arguments with orders above x, vector J_0, J_1, then one by one; Miller arguments).
template <class V>
inline void fill_rows(Index n_max, const double* arguments, std::size_t count, double* base,
                      std::size_t argument_stride, std::size_t order_stride,
                      const MillerStarts& starts) {
  constexpr int L = kLanes<V>;
  auto row = [=](std::size_t i) { return Row{base + i * argument_stride, order_stride}; };
  const bool group_miller = n_max <= kLongOrderRange;
  auto start = [&starts, group_miller, n_max](Index n_top, double x) {
    return group_miller && n_top == n_max && x < starts.limit() ? starts(x)
                                                                : miller_start(n_top, x);
  };
  Group<L * kHankelChunks> hankel;
  Group<L * kHankelChunks> hankel_tail;
  Group<2 * L> miller;
  auto run_hankel = [&](Group<L * kHankelChunks>& group, bool tail, int chunks) {
    Chunks<V> v;
    std::array<Row, L * kHankelChunks> out;
    for (int c = 0; c < chunks; ++c)
      for (int l = 0; l < L; ++l) {
        const std::size_t i = group.index[L * c + l];
        v[c][l] = std::abs(arguments[i]);
        out[L * c + l] = row(i);
      }
    Chunks<V> jm;
    Chunks<V> jc;
    hankel_block(v, chunks, jm, jc);
    if (!tail) {
      forward_block(n_max, v, chunks, jm, jc, out.data());
      return;
    }
    for (int c = 0; c < chunks; ++c)
      for (int l = 0; l < L; ++l)
        from_j0_j1(n_max, v[c][l], jm[c][l], jc[c][l], out[L * c + l], start);
  };
  auto flush_hankel = [&](Group<L * kHankelChunks>& group, bool tail) {
    if (group.size >= L) run_hankel(group, tail, group.size / L);
    for (int g = group.size - group.size % L; g < group.size; ++g) {
      const std::size_t i = group.index[g];
      all_orders(n_max, std::abs(arguments[i]), row(i), start);
    }
    group.size = 0;
  };
  for (std::size_t i = 0; i < count; ++i) {
    const double x = std::abs(arguments[i]);
    if (x >= kHankelThreshold && x < kSinCosLimit && static_cast<double>(n_max) <= x) {
      if (hankel.add(i)) flush_hankel(hankel, false);
    } else if (x >= kHankelThreshold && x < kSinCosLimit && group_miller) {
      if (hankel_tail.add(i)) flush_hankel(hankel_tail, true);
    } else if (group_miller && x >= kSeriesLimit && x < kHankelThreshold) {
      if (miller.add(i)) {
        std::array<double, 2 * L> v;
        std::array<Row, 2 * L> out;
        double x_max = 0.0;
        for (int l = 0; l < 2 * L; ++l) {
          v[l] = std::abs(arguments[miller.index[l]]);
          out[l] = row(miller.index[l]);
          x_max = std::max(x_max, v[l]);
        }
        miller_group<V>(n_max, v.data(), starts(x_max), out.data());
        miller.size = 0;
      }
    } else {
      all_orders(n_max, x, row(i), start);
    }
  }
  flush_hankel(hankel, false);
  flush_hankel(hankel_tail, true);
  for (int l = 0; l < miller.size; ++l) {
    const std::size_t i = miller.index[l];
    all_orders(n_max, std::abs(arguments[i]), row(i), start);
  }
}

}  // namespace

// The table kernels are built for several instruction sets (AVX-512, AVX2+FMA, baseline x86-64)
// in four-lane vectors, the loader picking one (GNU ifunc, GCC only: clang rejects the four-lane
// helpers' calling convention in a baseline build, so it gets two-lane vectors). `flatten`
// inlines every helper into each version, so that none runs as a baseline out-of-line copy.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(KINERR_NO_MULTIVERSIONING)
namespace detail {
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"), flatten,
               optimize("no-tree-loop-vectorize"))) void
fill_bessel_rows(Index n_max, const double* arguments, std::size_t count, double* base,
                 std::size_t argument_stride, std::size_t order_stride,
                 const MillerStarts& starts) {
  fill_rows<Vec4>(n_max, arguments, count, base, argument_stride, order_stride, starts);
}
}  // namespace detail
#else
namespace detail {
void fill_bessel_rows(Index n_max, const double* arguments, std::size_t count, double* base,
                      std::size_t argument_stride, std::size_t order_stride,
                      const MillerStarts& starts) {
  fill_rows<Vec2>(n_max, arguments, count, base, argument_stride, order_stride, starts);
}
}  // namespace detail
#endif

namespace {

// ---------------------------------------------------------------------------------------------

void check_argument(double x, const char* field) {
  if (!std::isfinite(x)) throw InvalidInput(field, "must be finite");
}

void check_order(int max_order) {
  if (max_order < 0) throw InvalidInput("max_order", "must be >= 0");
}

// J_n(-x) = (-1)^n J_n(x).
void flip_odd(Index n_max, Row out) {
  for (Index n = 1; n <= n_max; n += 2) out[n] = -out[n];
}

// Throws unless every argument is finite; true if any has its sign bit set. One branch-free
// pass, as the table's arguments are checked on every plan.
bool check_arguments(std::span<const double> arguments) {
  bool finite = true;
  bool negative = false;
  for (const double x : arguments) {
    finite &= std::isfinite(x);
    negative |= std::signbit(x);
  }
  if (!finite) throw InvalidInput("arguments", "must be finite");
  return negative;
}

// J_n(x_i) for n <= max_order into base[i argument_stride + n order_stride].
void fill_table(Index max_order, std::span<const double> arguments, bool any_negative, double* base,
                std::size_t argument_stride, std::size_t order_stride) {
  static const MillerStarts kNoStarts;  // long order ranges compute each start on its own
  detail::fill_bessel_rows(
      max_order, arguments.data(), arguments.size(), base, argument_stride, order_stride,
      max_order <= kLongOrderRange ? MillerStarts::shared(max_order) : kNoStarts);
  if (!any_negative) return;
  for (std::size_t i = 0; i < arguments.size(); ++i)
    if (std::signbit(arguments[i]))
      flip_odd(max_order, Row{base + i * argument_stride, order_stride});
}

}  // namespace

void bessel_j_orders(int max_order, double x, std::span<double> out) {
  check_order(max_order);
  check_argument(x, "x");
  if (out.size() < static_cast<std::size_t>(max_order) + 1)
    throw InvalidInput("out", "must hold max_order + 1 values");
  all_orders(max_order, std::abs(x), Row{out.data(), 1});
  if (std::signbit(x)) flip_odd(max_order, Row{out.data(), 1});
}

double bessel_j(int n, double x) {
  check_argument(x, "x");
  const Index order = n < 0 ? -static_cast<Index>(n) : static_cast<Index>(n);
  const double v = one_order(order, std::abs(x));
  // J_{-n} = (-1)^n J_n and J_n(-x) = (-1)^n J_n(x): each flips odd orders once.
  const bool negate = (order % 2 == 1) && ((n < 0) != std::signbit(x));
  return negate ? -v : v;
}

BesselTable::BesselTable(int max_order, std::span<const double> arguments) {
  check_order(max_order);
  const bool any_negative = check_arguments(arguments);
  const std::size_t stride = static_cast<std::size_t>(max_order) + 1;
  if (!arguments.empty() && stride > values_.max_size() / arguments.size())
    throw ResourceLimit("BesselTable: (max_order + 1) * number of arguments is too large");
  max_order_ = max_order;
  count_ = arguments.size();
  values_.resize(count_ * stride);

  fill_table(max_order, arguments, any_negative, values_.data(), stride, 1);
}

void bessel_j_order_major(int max_order, std::span<const double> arguments, std::span<double> out) {
  check_order(max_order);
  const bool any_negative = check_arguments(arguments);
  const std::size_t count = arguments.size();
  const std::size_t orders = static_cast<std::size_t>(max_order) + 1;
  if (count != 0 && orders > out.size() / count)
    throw InvalidInput("out", "must hold (max_order + 1) * arguments.size() values");
  fill_table(max_order, arguments, any_negative, out.data(), 1, count);
}

}  // namespace kinerr
