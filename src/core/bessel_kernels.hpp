#pragma once
// Internal to core/bessel.cpp, which alone includes it: the vector lanes, the Hankel form of
// J_0 and J_1 (fitted amplitudes below 25, asymptotic series above) and the forward recurrence.
// In an anonymous namespace, as when it was part of bessel.cpp, so that the compiler treats
// (inlines, vectorises) the kernels exactly as before.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "core/bessel_fit.hpp"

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

// At and above this argument P and Q come from the asymptotic series of the Hankel expansion: for
// x >= 25 its terms fall below 2^-56 before the series starts to diverge. Below, down to
// kForwardThreshold, they come from the fits of bessel_fit.hpp.
constexpr double kHankelThreshold = bessel_fit::kHi;

// At and above this argument J_0 and J_1 are computed directly and the recurrence runs forward
// (up to min(N, x)); below it Miller's backward recurrence gives every order. (Below 8 the
// forward range 0..x is short and a Miller run is short too, so no fit is made there.)
constexpr double kForwardThreshold = bessel_fit::kLo;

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
  std::array<V, bessel_fit::kFitP0.size()> fit_p0{};
  std::array<V, bessel_fit::kFitQ0.size()> fit_q0{};
  std::array<V, bessel_fit::kFitP1.size()> fit_p1{};
  std::array<V, bessel_fit::kFitQ1.size()> fit_q1{};
  V fit_scale{};  // u = fit_scale / x - fit_shift
  V fit_shift{};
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
  k.fit_p0 = splat<V>(bessel_fit::kFitP0);
  k.fit_q0 = splat<V>(bessel_fit::kFitQ0);
  k.fit_p1 = splat<V>(bessel_fit::kFitP1);
  k.fit_q1 = splat<V>(bessel_fit::kFitQ1);
  constexpr double t_lo = 1.0 / bessel_fit::kHi, t_hi = 1.0 / bessel_fit::kLo;
  k.fit_scale = V{} + 2.0 / (t_hi - t_lo);
  k.fit_shift = V{} + (t_hi + t_lo) / (t_hi - t_lo);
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

// J_0 = sqrt(2/(pi x)) (P_0 cos chi_0 - Q_0 sin chi_0), J_1 likewise, from the amplitudes and
// s = sin x, c = cos x (inv = 1/x).
template <class V>
inline void from_amplitudes(const V& inv, const V& p0, const V& q0, const V& p1, const V& q1,
                            const V& s, const V& c, V& j0, V& j1) {
  const LaneConstants<V>& K = lane_constants<V>();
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
  from_amplitudes(inv, p0, q0, p1, q1, s, c, j0, j1);
}

// The same with P and Q from the fits, for kForwardThreshold <= x <= kHankelThreshold (Horner's
// rule in u, the form the generator checked to 4e-16).
template <class V, std::size_t K>
inline void fit_horner(const std::array<V, K>& c, const V& u, V& out) {
  out = c[K - 1];
  for (std::size_t m = K - 1; m-- > 0;) out = out * u + c[m];
}
template <class V>
inline void fitted_j0_j1(const V& x, const V& s, const V& c, V& j0, V& j1) {
  const LaneConstants<V>& K = lane_constants<V>();
  const V inv = K.one / x;
  const V u = K.fit_scale * inv - K.fit_shift;
  V p0, q0, p1, q1;
  fit_horner(K.fit_p0, u, p0);
  fit_horner(K.fit_q0, u, q0);
  fit_horner(K.fit_p1, u, p1);
  fit_horner(K.fit_q1, u, q1);
  from_amplitudes(inv, p0, q0, p1, q1, s, c, j0, j1);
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
  if (x < kHankelThreshold) {
    fitted_j0_j1(x, s, c, j0, j1);
    return;
  }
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

}  // namespace
}  // namespace kinerr
