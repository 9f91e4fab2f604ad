#include "core/sincos.hpp"

namespace kinerr::detail {

SinCosTable::SinCosTable() {
  constexpr double pi = std::numbers::pi;
  for (int k = 0; k < 64; ++k) {
    const int j = k % 16;
    const double s = std::sin(j * (pi / 32)), c = std::cos(j * (pi / 32));
    switch (k / 16) {  // rotate (c, s) by quarter turns
      case 0:
        sine[k] = s, cosine[k] = c;
        break;
      case 1:
        sine[k] = c, cosine[k] = -s;
        break;
      case 2:
        sine[k] = -s, cosine[k] = -c;
        break;
      default:
        sine[k] = -c, cosine[k] = s;
        break;
    }
  }
}

const SinCosTable sincos_table;

}  // namespace kinerr::detail
