#pragma once
// Internal: kinerr's one fast sincos, for the samplers' inner loops (SE(2) and SE(3)).
#include <cmath>
#include <cstddef>
#include <numbers>

namespace kinerr::detail {

/// sin and cos of k pi/32, k = 0..63, built from k pi/32 <= pi/2 by exact symmetries so that
/// every entry is within an ulp or so of the true value.
struct SinCosTable {
  double sine[64], cosine[64];
  SinCosTable();
};
extern const SinCosTable sincos_table;  // core/sincos.cpp; used only at run time

/// sin t, cos t, without branches on the angle for |t| <= 1e5: t = k pi/32 + d with |d| <= pi/64,
/// sin/cos of d by Taylor series (first omitted terms below 1e-19), combined with the tabulated
/// sin/cos of k pi/32. Error <= 4 * 2^-53 against std::sin/std::cos (tests/test_core_loops.cpp
/// measures it on [-pi, pi], at the table boundaries and out to 1e5). Falls back to the C library
/// for |t| > 1e5 and for NaN.
inline void sincos_fast(double t, double& sine, double& cosine) {
  constexpr double pi = std::numbers::pi;
  constexpr double kReducedRange = 1e5;
  if (!(std::abs(t) <= kReducedRange)) [[unlikely]] {
    sine = std::sin(t);
    cosine = std::cos(t);
    return;
  }
  // Cody-Waite reduction with pi/32 split in three parts, the first two with 33 significant bits,
  // so that k * part is exact for |k| < 2^20 (|t| <= 1e5 gives |k| <= 1.02e6 < 2^20).
  constexpr double kPart1 = 1.5707963267341256e+00 / 16;
  constexpr double kPart2 = 6.077100506303966e-11 / 16;
  constexpr double kPart3 = 2.0222662487959506e-21 / 16;
  const double u = t * (32.0 / pi);
  const long k = static_cast<long>(u + (u >= 0.0 ? 0.5 : -0.5));
  const double kd = static_cast<double>(k);
  const double d = ((t - kd * kPart1) - kd * kPart2) - kd * kPart3;
  const double d2 = d * d;
  const double sd =
      d + d * d2 * (-1.0 / 6 + d2 * (1.0 / 120 + d2 * (-1.0 / 5040 + d2 * (1.0 / 362880))));
  const double cd = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24 + d2 * (-1.0 / 720 + d2 * (1.0 / 40320))));
  const std::size_t index = static_cast<std::size_t>(k) & 63;
  const double sk = sincos_table.sine[index], ck = sincos_table.cosine[index];
  sine = sk * cd + ck * sd;
  cosine = ck * cd - sk * sd;
}

}  // namespace kinerr::detail
