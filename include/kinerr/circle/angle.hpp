#pragma once
// Angles on the circle: the one wrapping rule every layer above uses.
#include <cmath>
#include <numbers>

namespace kinerr {

/// Wraps an angle to the half-open interval [-pi, pi). std::remainder is exact, so angles that
/// are already in range come back unchanged (no rounding to multiples of ulp(pi)).
inline double wrap_angle(double angle) {
  const double wrapped = std::remainder(angle, 2.0 * std::numbers::pi);
  return wrapped < std::numbers::pi ? wrapped : wrapped - 2.0 * std::numbers::pi;
}

}  // namespace kinerr
