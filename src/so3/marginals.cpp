// Marginals of an SO(3) density from its spectrum (docs/conventions.md, "SO(3) harmonic
// analysis", M1-M5).
#include "kinerr/so3/marginals.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "core/i_power.hpp"
#include "core/parallel_for.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/quadrature.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;
using cd = std::complex<double>;

void check_band(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum) {
  if (spectrum.band_limit() > plan.band_limit())
    throw InvalidInput("spectrum",
                       "band limit exceeds the plan's (" + std::to_string(plan.band_limit()) + ")");
}

void check_range(const char* field, double x, double lo, double hi) {
  if (!(x >= lo && x <= hi))
    throw InvalidInput(field,
                       "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void check_count(const char* field, int n, int max) {
  if (n < 1 || n > max) throw InvalidInput(field, "must be in [1, " + std::to_string(max) + "]");
}

// I_k = int_0^pi e^{-i k beta} sin(beta) d beta.
cd sin_moment(int k) {
  if (k == 1) return {0.0, -pi / 2};
  if (k == -1) return {0.0, pi / 2};
  return {(k % 2 == 0) ? 2.0 / (1.0 - double(k) * k) : 0.0, 0.0};
}

// J^l_{mn} = int_0^pi d^l_{mn}(beta) sin(beta) d beta = Re(i^(n-m) sum_k Delta_mk Delta_nk I_k).
double sin_weighted_d(const Eigen::MatrixXd& delta, int l, int m, int n) {
  cd sum = 0.0;
  for (int k = -l; k <= l; ++k) sum += delta(m + l, k + l) * delta(n + l, k + l) * sin_moment(k);
  return (detail::i_power(n - m) * sum).real();
}

// P_0..P_{L+1} at x by the three-term recurrence.
std::vector<double> legendre(int count, double x) {
  std::vector<double> p(static_cast<std::size_t>(count));
  p[0] = 1.0;
  if (count > 1) p[1] = x;
  for (int l = 1; l + 1 < count; ++l)
    p[static_cast<std::size_t>(l + 1)] = ((2.0 * l + 1.0) * x * p[static_cast<std::size_t>(l)] -
                                          l * p[static_cast<std::size_t>(l - 1)]) /
                                         (l + 1.0);
  return p;
}

}  // namespace

// The cosine coefficients of the angle density: E[2 cos(l omega)] = t_l - t_{l-1} (chi_l -
// chi_{l-1} = 2 cos(l omega)), t_l = Re tr fhat^l, t_{-1} = 0.
std::vector<double> angle_cosine_coefficients(const SO3Spectrum& spectrum) {
  std::vector<double> a(static_cast<std::size_t>(spectrum.band_limit() + 1));
  double previous = 0.0;
  for (int l = 0; l <= spectrum.band_limit(); ++l) {
    const double t = spectrum.coefficient(l).trace().real();
    a[static_cast<std::size_t>(l)] = t - previous;
    previous = t;
  }
  return a;
}

double angle_error_density(const SO3Spectrum& spectrum, double omega) {
  check_range("omega", omega, 0.0, pi);
  const std::vector<double> a = angle_cosine_coefficients(spectrum);
  double sum = 0.0;
  for (std::size_t l = 0; l < a.size(); ++l) sum += a[l] * std::cos(double(l) * omega);
  return sum / pi;
}

double probability_angle_below(const SO3Spectrum& spectrum, double delta) {
  check_range("delta", delta, 0.0, pi);
  const std::vector<double> a = angle_cosine_coefficients(spectrum);
  double sum = a[0] * delta;
  for (std::size_t l = 1; l < a.size(); ++l) sum += a[l] * std::sin(double(l) * delta) / double(l);
  return sum / pi;
}

double density_at(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum,
                  const Eigen::Matrix3d& rotation) {
  check_band(plan, spectrum);
  const EulerZYZ e = zyz_from_rotation(rotation);
  double sum = 0.0;
  for (int l = 0; l <= spectrum.band_limit(); ++l)
    sum += (2.0 * l + 1.0) *
           (spectrum.coefficient(l).cwiseProduct(plan.wigner().wigner_D(l, e).transpose()))
               .sum()
               .real();
  return sum;
}

SO3GridDensity density_on_grid(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum,
                               const SO3EulerGrid& grid) {
  check_band(plan, spectrum);
  check_count("grid.n_alpha", grid.n_alpha, 1024);
  check_count("grid.n_beta", grid.n_beta, 256);
  check_count("grid.n_gamma", grid.n_gamma, 1024);
  const int band = spectrum.band_limit(), size = 2 * band + 1;
  SO3GridDensity out;
  out.grid = grid;
  std::vector<double> x, w;
  gauss_legendre_rule(grid.n_beta, x, w);
  for (int i = 0; i < grid.n_alpha; ++i) out.alpha.push_back(2 * pi * i / grid.n_alpha);
  for (int j = 0; j < grid.n_gamma; ++j) out.gamma.push_back(2 * pi * j / grid.n_gamma);
  for (int k = 0; k < grid.n_beta; ++k) {  // x decreasing -> beta increasing
    const auto src = static_cast<std::size_t>(x[0] < x.back() ? grid.n_beta - 1 - k : k);
    out.beta.push_back(std::acos(x[src]));
    out.weight.push_back(w[src] / (2.0 * grid.n_alpha * grid.n_gamma));
  }
  // T_{mkn} = sum_l (2l+1) fhat^l_{nm} i^(n-m) Delta_mk Delta_nk, row (m+L) + size (n+L), col k+L.
  Eigen::MatrixXcd t = Eigen::MatrixXcd::Zero(size * size, size);
  for (int l = 0; l <= band; ++l) {
    const Eigen::MatrixXd& d = plan.wigner().delta(l);
    const Eigen::MatrixXcd& f = spectrum.coefficient(l);
    for (int n = -l; n <= l; ++n)
      for (int m = -l; m <= l; ++m) {
        const cd c = (2.0 * l + 1.0) * f(n + l, m + l) * detail::i_power(n - m);
        const Eigen::Index row = (m + band) + size * (n + band);
        for (int k = -l; k <= l; ++k) t(row, k + band) += c * (d(m + l, k + l) * d(n + l, k + l));
      }
  }
  const auto phases = [&](const std::vector<double>& angles, bool rows) {
    Eigen::MatrixXcd p(rows ? angles.size() : size, rows ? size : angles.size());
    for (std::size_t a = 0; a < angles.size(); ++a)
      for (int q = -band; q <= band; ++q) {
        const cd v = std::polar(1.0, -q * angles[a]);
        if (rows)
          p(static_cast<Eigen::Index>(a), q + band) = v;
        else
          p(q + band, static_cast<Eigen::Index>(a)) = v;
      }
    return p;
  };
  const Eigen::MatrixXcd s = t * phases(out.beta, false);  // (m, n) x beta
  const Eigen::MatrixXcd pa = phases(out.alpha, true), pg = phases(out.gamma, false);
  out.values.assign(static_cast<std::size_t>(grid.n_alpha) * grid.n_beta * grid.n_gamma, 0.0);
  Eigen::MatrixXcd tmp, fk;
  for (int k = 0; k < grid.n_beta; ++k) {
    const Eigen::Map<const Eigen::MatrixXcd> sk(s.col(k).data(), size, size);
    tmp.noalias() = pa * sk;
    fk.noalias() = tmp * pg;
    for (int i = 0; i < grid.n_alpha; ++i)
      for (int j = 0; j < grid.n_gamma; ++j)
        out.values[static_cast<std::size_t>((i * grid.n_beta + k) * grid.n_gamma + j)] =
            fk(i, j).real();
  }
  return out;
}

AxisDensity axis_density(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum,
                         const EqualAreaMap& map, int z_nodes_per_cell, int threads) {
  check_band(plan, spectrum);
  check_count("map.n_longitude", map.n_longitude, 4096);
  check_count("map.n_z", map.n_z, 4096);
  if (z_nodes_per_cell < 0 || z_nodes_per_cell > 256)
    throw InvalidInput("z_nodes_per_cell", "must be in [0, 256]");
  const int band = spectrum.band_limit();
  const double dz = 2.0 / map.n_z, dphi = 2 * pi / map.n_longitude;
  // h_k = int_0^pi e^{-i k w} (1 - cos w) dw from E(k) = int_0^pi e^{-i k w} dw.
  const auto e_int = [](int k) -> cd {
    if (k == 0) return {pi, 0.0};
    return (k % 2 == 0) ? cd(0.0) : cd(0.0, -2.0 / k);  // (1 - (-1)^k) / (i k)
  };
  std::vector<cd> h(std::size_t(2 * band + 1));
  for (int k = -band; k <= band; ++k)
    h[std::size_t(k + band)] = e_int(k) - 0.5 * (e_int(k - 1) + e_int(k + 1));
  // Colatitude nodes: per band [t_lo, t_hi], Gauss-Legendre in t (dz = sin t dt): the integrand
  // is a trigonometric polynomial in t, smooth up to the poles, unlike its sqrt(1 - z^2) in z.
  struct Node {
    int band_index;
    double theta, weight;  // weight: share of the band's z-average
  };
  std::vector<Node> nodes;
  for (int iz = 0; iz < map.n_z; ++iz) {
    const double t_hi = std::acos(std::max(-1.0, -1.0 + dz * iz));
    const double t_lo = std::acos(std::min(1.0, -1.0 + dz * (iz + 1)));
    const int count = z_nodes_per_cell > 0
                          ? z_nodes_per_cell
                          : std::min(256, int(std::ceil((2 * band + 1) * (t_hi - t_lo) / 4)) + 4);
    std::vector<double> x, w;
    gauss_legendre_rule(count, x, w);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double theta = t_lo + 0.5 * (t_hi - t_lo) * (x[k] + 1.0);
      nodes.push_back({iz, theta, 0.5 * (t_hi - t_lo) * w[k] * std::sin(theta) / dz});
    }
  }
  // g_q(t) = (1/pi) sum_l (2l+1) sum_{j - j' = q} fhat_{jj'} W_{jj'}, W = d(t) diag(h) d(t)^T.
  std::vector<std::vector<cd>> g(nodes.size());
  detail::parallel_for(nodes.size(), resolve_threads(threads), [&](std::size_t i) {
    std::vector<cd>& gi = g[i];
    gi.assign(std::size_t(4 * band + 1), cd(0.0));
    for (int l = 0; l <= band; ++l) {
      const Eigen::MatrixXd d = plan.wigner().small_d(l, nodes[i].theta);
      Eigen::VectorXd hr(2 * l + 1), hi(2 * l + 1);
      for (int k = -l; k <= l; ++k) {
        hr(k + l) = h[std::size_t(k + band)].real();
        hi(k + l) = h[std::size_t(k + band)].imag();
      }
      const Eigen::MatrixXd wr = d * hr.asDiagonal() * d.transpose();
      const Eigen::MatrixXd wi = d * hi.asDiagonal() * d.transpose();
      const Eigen::MatrixXcd& f = spectrum.coefficient(l);
      for (int j = -l; j <= l; ++j)
        for (int jp = -l; jp <= l; ++jp)
          gi[std::size_t(j - jp + 2 * band)] +=
              (2.0 * l + 1.0) / pi * f(j + l, jp + l) * cd(wr(j + l, jp + l), wi(j + l, jp + l));
    }
  });
  AxisDensity out;
  out.map = map;
  out.values.assign(std::size_t(map.n_longitude) * map.n_z, 0.0);
  // Cell average over [phi0, phi1]: sum_q g_q int e^{i q phi} dphi / dphi (in node order, so the
  // sum does not depend on the thread count).
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (int ip = 0; ip < map.n_longitude; ++ip) {
      const double phi0 = -pi + dphi * ip, phi1 = phi0 + dphi;
      cd sum = g[i][std::size_t(2 * band)] * dphi;
      for (int q = -2 * band; q <= 2 * band; ++q)
        if (q != 0)
          sum += g[i][std::size_t(q + 2 * band)] *
                 (std::polar(1.0, q * phi1) - std::polar(1.0, q * phi0)) / cd(0.0, double(q));
      out.values[std::size_t(nodes[i].band_index * map.n_longitude + ip)] +=
          nodes[i].weight * sum.real() / dphi;
    }
  return out;
}

RPYMarginal::RPYMarginal(Kind kind, std::vector<std::complex<double>> coefficients)
    : kind_(kind), coefficients_(std::move(coefficients)) {
  if (coefficients_.empty() || (kind_ == Kind::periodic && coefficients_.size() % 2 == 0))
    throw InvalidInput("coefficients", "periodic: 2L+1 values; pitch: L+1 values");
}

double RPYMarginal::lower() const { return kind_ == Kind::pitch ? -pi / 2 : -pi; }
double RPYMarginal::upper() const { return kind_ == Kind::pitch ? pi / 2 : pi; }

double RPYMarginal::density(double x) const {
  check_range("x", x, lower(), upper());
  if (kind_ == Kind::pitch) {  // p(theta) = cos(theta) sum_l g_l P_l(-sin theta)
    const auto p = legendre(int(coefficients_.size()), -std::sin(x));
    double sum = 0.0;
    for (std::size_t l = 0; l < p.size(); ++l) sum += coefficients_[l].real() * p[l];
    return std::cos(x) * sum;
  }
  const int band = int(coefficients_.size()) / 2;
  cd sum = 0.0;
  for (int m = -band; m <= band; ++m)
    sum += coefficients_[std::size_t(m + band)] * std::polar(1.0, -m * x);
  return sum.real();
}

double RPYMarginal::probability(double lo, double hi) const {
  check_range("lo", lo, lower(), upper());
  check_range("hi", hi, lo, upper());
  if (kind_ == Kind::pitch) {
    // int cos(t) P_l(-sin t) dt over [lo, hi] = Q_l(-sin lo) - Q_l(-sin hi), Q_l' = P_l.
    const int count = int(coefficients_.size());
    const auto q = [&](double u) {
      const auto p = legendre(count + 1, u);
      double sum = coefficients_[0].real() * (u - 1.0);
      for (int l = 1; l < count; ++l)
        sum += coefficients_[std::size_t(l)].real() *
               (p[std::size_t(l + 1)] - p[std::size_t(l - 1)]) / (2.0 * l + 1.0);
      return sum;
    };
    return q(-std::sin(lo)) - q(-std::sin(hi));
  }
  const int band = int(coefficients_.size()) / 2;
  cd sum = coefficients_[std::size_t(band)] * (hi - lo);
  for (int m = -band; m <= band; ++m)
    if (m != 0)
      sum += coefficients_[std::size_t(m + band)] *
             (std::polar(1.0, -m * hi) - std::polar(1.0, -m * lo)) / cd(0.0, -double(m));
  return sum.real();
}

RPYMarginals rpy_marginals(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum) {
  check_band(plan, spectrum);
  // R = R_z(psi) R_y(theta) R_x(phi) = R' R_y(-pi/2), R' = R_z(psi) R_y(theta + pi/2) R_z(phi):
  // R' has spectrum fhat' = Delta^T fhat and ZYZ angles (psi, theta + pi/2, phi) (M5).
  const int band = spectrum.band_limit();
  std::vector<cd> yaw(std::size_t(2 * band + 1), 0.0), roll(yaw.size(), 0.0);
  std::vector<cd> pitch(std::size_t(band + 1), 0.0);
  for (int l = 0; l <= band; ++l) {
    const Eigen::MatrixXd& d = plan.wigner().delta(l);
    const Eigen::MatrixXcd f = d.transpose() * spectrum.coefficient(l);
    const double scale = (2.0 * l + 1.0) / (4 * pi);
    for (int m = -l; m <= l; ++m) {
      yaw[std::size_t(m + band)] += scale * f(l, m + l) * sin_weighted_d(d, l, m, 0);
      roll[std::size_t(m + band)] += scale * f(m + l, l) * sin_weighted_d(d, l, 0, m);
    }
    pitch[std::size_t(l)] = (2.0 * l + 1.0) / 2.0 * f(l, l).real();
  }
  return {RPYMarginal(RPYMarginal::Kind::periodic, std::move(roll)),
          RPYMarginal(RPYMarginal::Kind::pitch, std::move(pitch)),
          RPYMarginal(RPYMarginal::Kind::periodic, std::move(yaw))};
}

}  // namespace kinerr
