#pragma once
// i^k for any integer k, exactly (no pow/polar rounding); internal to the library's sources.
#include <complex>

namespace kinerr::detail {

inline std::complex<double> i_power(int k) {
  switch (((k % 4) + 4) % 4) {
    case 0:
      return {1.0, 0.0};
    case 1:
      return {0.0, 1.0};
    case 2:
      return {-1.0, 0.0};
    default:
      return {0.0, -1.0};
  }
}

}  // namespace kinerr::detail
