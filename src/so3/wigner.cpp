// Wigner D-matrices (docs/conventions.md, "SO(3) harmonic analysis").
#include "kinerr/so3/wigner.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "core/i_power.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

constexpr int kMaxDegree = 1024;

// Delta^l = d^l(pi/2) (W3). Row m = l in closed form,
//   Delta_{l,n} = (-1)^(l-n) 2^-l sqrt(C(2l, l+n)),
// as a product (no factorials), then rows m = l-1..0 from
//   2 n Delta_{m,n} = sqrt((l-m+1)(l+m)) Delta_{m-1,n} + sqrt((l+m+1)(l-m)) Delta_{m+1,n},
// the matrix element of Delta J_z = J_x Delta (R_y(pi/2) takes z to x). Going down from m = l the
// recursion runs towards growing |Delta| for |n| near l and is neutral elsewhere; the rows m < 0
// follow from Delta_{-m,n} = (-1)^(l+n) Delta_{m,n} instead of recurring into decay.
Eigen::MatrixXd make_delta(int l) {
  const int size = 2 * l + 1;
  Eigen::MatrixXd d(size, size);
  // r_n = 2^-l sqrt(C(2l, l+n)): r_0^2 = prod_{k=1}^{l} (2k-1)/(2k), r_{n+1} = r_n
  // sqrt((l-n)/(l+n+1)).
  double r0sq = 1.0;
  for (int k = 1; k <= l; ++k) r0sq *= (2.0 * k - 1.0) / (2.0 * k);
  std::vector<double> r(static_cast<std::size_t>(l + 1));
  r[0] = std::sqrt(r0sq);
  for (int n = 0; n < l; ++n)
    r[static_cast<std::size_t>(n + 1)] =
        r[static_cast<std::size_t>(n)] * std::sqrt(static_cast<double>(l - n) / (l + n + 1));
  for (int n = -l; n <= l; ++n) {
    const double magnitude = r[static_cast<std::size_t>(std::abs(n))];
    d(2 * l, n + l) = ((l - n) % 2 != 0) ? -magnitude : magnitude;
  }
  for (int n = -l; n <= l; ++n) {
    const int c = n + l;
    for (int m = l; m >= 1; --m) {
      const double above = (m < l) ? d(m + 1 + l, c) : 0.0;
      const double a = std::sqrt(static_cast<double>(l + m + 1) * (l - m));
      const double b = std::sqrt(static_cast<double>(l - m + 1) * (l + m));
      d(m - 1 + l, c) = (2.0 * n * d(m + l, c) - a * above) / b;
    }
    for (int m = 1; m <= l; ++m) d(-m + l, c) = ((l + n) % 2 != 0) ? -d(m + l, c) : d(m + l, c);
  }
  return d;
}

}  // namespace

Eigen::Matrix3d rotation_from_zyz(const EulerZYZ& e) {
  const auto rz = [](double t) {
    Eigen::Matrix3d r;
    r << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
    return r;
  };
  Eigen::Matrix3d ry;
  ry << std::cos(e.beta), 0, std::sin(e.beta), 0, 1, 0, -std::sin(e.beta), 0, std::cos(e.beta);
  return rz(e.alpha) * ry * rz(e.gamma);
}

EulerZYZ zyz_from_rotation(const Eigen::Matrix3d& r) {
  EulerZYZ e;
  const double s = std::hypot(r(0, 2), r(1, 2));
  e.beta = std::atan2(s, r(2, 2));
  if (s > 1e-15) {
    e.alpha = std::atan2(r(1, 2), r(0, 2));
    e.gamma = std::atan2(r(2, 1), -r(2, 0));
  } else if (r(2, 2) > 0) {  // R = R_z(alpha + gamma)
    e.alpha = std::atan2(r(1, 0), r(0, 0));
  } else {  // R = R_z(alpha - gamma) R_y(pi)
    e.alpha = std::atan2(-r(0, 1), -r(0, 0));
  }
  return e;
}

WignerDelta::WignerDelta(int max_degree) {
  if (max_degree < 0 || max_degree > kMaxDegree)
    throw InvalidInput("max_degree", "must be in [0, " + std::to_string(kMaxDegree) + "]");
  delta_.reserve(static_cast<std::size_t>(max_degree + 1));
  for (int l = 0; l <= max_degree; ++l) delta_.push_back(make_delta(l));
}

Eigen::MatrixXd WignerDelta::small_d(int l, double beta) const {
  if (l < 0 || l > max_degree()) throw InvalidInput("l", "must be in [0, max_degree]");
  const Eigen::MatrixXd& dl = delta(l);
  const int size = 2 * l + 1;
  // d_{mn} = Re(i^(n-m) sum_k Delta_{mk} Delta_{nk} e^{-ik beta}); by parity only the cosine
  // (m - n even) or the sine (m - n odd) part survives.
  Eigen::VectorXd cosines(size), sines(size);
  for (int k = -l; k <= l; ++k) {
    cosines(k + l) = std::cos(k * beta);
    sines(k + l) = std::sin(k * beta);
  }
  const Eigen::MatrixXd pc = dl * cosines.asDiagonal() * dl.transpose();
  const Eigen::MatrixXd ps = dl * sines.asDiagonal() * dl.transpose();
  Eigen::MatrixXd d(size, size);
  for (int m = -l; m <= l; ++m)
    for (int n = -l; n <= l; ++n) {
      const std::complex<double> z(pc(m + l, n + l), -ps(m + l, n + l));
      d(m + l, n + l) = (detail::i_power(n - m) * z).real();
    }
  return d;
}

Eigen::MatrixXcd WignerDelta::wigner_D(int l, const EulerZYZ& e) const {
  const Eigen::MatrixXd d = small_d(l, e.beta);
  Eigen::MatrixXcd out(d.rows(), d.cols());
  for (int m = -l; m <= l; ++m)
    for (int n = -l; n <= l; ++n)
      out(m + l, n + l) = std::polar(1.0, -(m * e.alpha + n * e.gamma)) * d(m + l, n + l);
  return out;
}

Eigen::MatrixXcd WignerDelta::wigner_D(int l, const Eigen::Matrix3d& rotation) const {
  return wigner_D(l, zyz_from_rotation(rotation));
}

}  // namespace kinerr
