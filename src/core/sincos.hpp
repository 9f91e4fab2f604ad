#pragma once
// Internal: kinerr's one fast sincos, for the samplers' inner loops (SE(2) and SE(3)).
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

namespace kinerr::detail {

/// sin t, cos t for |t| <= 1e5 without a branch or a table, so that loops calling it vectorise
/// (the samplers' blocks; GCC 12 does not vectorise table gathers for generic x86-64 tuning):
/// t = k pi/2 + d with |d| <= pi/4 (Cody-Waite reduction, pi/2 in three parts of 33 significant
/// bits, so k * part is exact for |k| < 2^20), sin d and cos d by their Taylor series to d^17 and
/// d^18 (first omitted terms below 1e-19), then the quarter turn k mod 4. Error <= 4 * 2^-53
/// against std::sin/std::cos (tests/test_core_kernels.cpp measures it on [-pi, pi], at the
/// quadrant boundaries and out to 1e5). Outside that range, and for NaN, both results are NaN:
/// callers whose angles may leave it use sincos_fast().
inline void sincos_in_range(double t, double& sine, double& cosine) {
  constexpr double pi = std::numbers::pi;
  constexpr double kReducedRange = 1e5;
  const bool in_range = std::abs(t) <= kReducedRange;
  const double angle = in_range ? t : 0.0;
  constexpr double kPart1 = 1.5707963267341256e+00;
  constexpr double kPart2 = 6.077100506303966e-11;
  constexpr double kPart3 = 2.0222662487959506e-21;
  const double u = angle * (2.0 / pi);
  const double kd = std::trunc(u + std::copysign(0.5, u));  // nearest, ties away from zero
  const double d = ((angle - kd * kPart1) - kd * kPart2) - kd * kPart3;
  const double d2 = d * d;
  const double sd =
      d + d * d2 *
              (-1.0 / 6 +
               d2 * (1.0 / 120 + d2 * (-1.0 / 5040 +
                                       d2 * (1.0 / 362880 +
                                             d2 * (-1.0 / 39916800 +
                                                   d2 * (1.0 / 6227020800 +
                                                         d2 * (-1.0 / 1307674368000 +
                                                               d2 * (1.0 / 355687428096000))))))));
  const double cd =
      1.0 +
      d2 * (-0.5 +
            d2 * (1.0 / 24 +
                  d2 * (-1.0 / 720 +
                        d2 * (1.0 / 40320 +
                              d2 * (-1.0 / 3628800 + d2 * (1.0 / 479001600 +
                                                           d2 * (-1.0 / 87178291200 +
                                                                 d2 * (1.0 / 20922789888000))))))));
  // Quarter turns: (sin, cos) of d rotated by q pi/2, q = k mod 4 (two's complement for k < 0).
  const int q = static_cast<int>(kd) & 3;
  const double s1 = (q & 1) ? cd : sd, c1 = (q & 1) ? sd : cd;
  const double poison = in_range ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  sine = ((q & 2) ? -s1 : s1) + poison;
  cosine = (((q + 1) & 2) ? -c1 : c1) + poison;
}

/// sin t, cos t for any t: sincos_in_range() where it applies, the C library beyond (and NaN for
/// NaN). The branch keeps loops that call it from vectorising.
inline void sincos_fast(double t, double& sine, double& cosine) {
  if (!(std::abs(t) <= 1e5)) [[unlikely]] {
    sine = std::sin(t);
    cosine = std::cos(t);
    return;
  }
  sincos_in_range(t, sine, cosine);
}

}  // namespace kinerr::detail
