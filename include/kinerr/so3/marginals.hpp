#pragma once
// What people read from an SO(3) spectrum (docs/conventions.md, "SO(3) harmonic analysis",
// M1-M6): the rotation-angle density and P(angle < delta) in closed form, the density at a
// rotation and on a ZYZ Euler grid with Gauss-Legendre weights in cos(beta), the axis
// distribution on an equal-area map, and the roll/pitch/yaw marginals in closed form. Pass the
// spectrum of the relative error E = R_nom^-1 R_end (relative_error_spectrum) for error marginals.
#include <vector>

#include <Eigen/Core>

#include "kinerr/so3/spectrum.hpp"

namespace kinerr {

/// Density of the rotation angle omega in [0, pi] w.r.t. d omega (M1), as its cosine series
///   p(omega) = (1/pi) sum_{l=0}^{L} (t_l - t_{l-1}) cos(l omega),  t_l = Re tr fhat^l, t_{-1} = 0,
/// which equals f_bar(omega) (1 - cos omega) / pi with f_bar = sum_l t_l chi_l as L -> infinity
/// (summation by parts) but uses only the coefficients up to L (no boundary term t_L
/// cos((L+1) omega)), so it also converges for densities on a subgroup (one joint).
/// @throws InvalidInput if omega is not in [0, pi].
double angle_error_density(const SO3Spectrum& spectrum, double omega);
/// P(omega < delta) = (1/pi) (t_0 delta + sum_{l=1}^{L} (t_l - t_{l-1}) sin(l delta) / l) (M2).
/// @throws InvalidInput if delta is not in [0, pi].
double probability_angle_below(const SO3Spectrum& spectrum, double delta);

/// f(R) = sum_l (2l+1) Re tr(fhat^l D^l(R)) (S1), by the Wigner matrices of R: O(L^4) per point,
/// for checks and a few points; density_on_grid for many.
double density_at(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum,
                  const Eigen::Matrix3d& rotation);

/// A ZYZ Euler-angle grid (M3): alpha_i = 2 pi i / n_alpha, gamma_j = 2 pi j / n_gamma,
/// beta_k = arccos(x_k) with x_k the n_beta Gauss-Legendre nodes in decreasing order (beta
/// increasing). Cell (i, k, j) has Haar weight w_k / (2 n_alpha n_gamma) (w_k the Gauss-Legendre
/// weight; the weights sum to 1). The rule integrates band-limited functions of degree <= B
/// exactly when n_alpha, n_gamma >= 2B + 1 and n_beta >= B + 1.
struct SO3EulerGrid {
  int n_alpha = 0;
  int n_beta = 0;
  int n_gamma = 0;
};

/// Density values on an SO3EulerGrid, w.r.t. the normalised Haar measure; value (i, k, j) at
/// index (i * n_beta + k) * n_gamma + j.
struct SO3GridDensity {
  SO3EulerGrid grid;
  std::vector<double> alpha, beta, gamma;
  std::vector<double> weight;  ///< Haar weight of one cell in row k of beta (alpha, gamma any)
  std::vector<double> values;
  double value(int i, int k, int j) const {
    return values[static_cast<std::size_t>((i * grid.n_beta + k) * grid.n_gamma + j)];
  }
};

/// f on the grid from the Euler-angle Fourier series f = Re sum T_{mkn} e^{-i(m alpha + k beta +
/// n gamma)} (M3), by three matrix products. Memory ~16 (2L+1)^3 bytes for T.
/// @throws InvalidInput naming grid.n_* if a count is outside [1, 1024] (n_beta <= 256).
SO3GridDensity density_on_grid(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum,
                               const SO3EulerGrid& grid);

/// The cylindrical equal-area (Lambert) map of the sphere: longitude phi in [-pi, pi) in
/// n_longitude equal bins, z = cos(colatitude) in [-1, 1] in n_z equal bins; every cell has area
/// 4 pi / (n_longitude n_z).
struct EqualAreaMap {
  int n_longitude = 0;
  int n_z = 0;
};

/// The rotation axis distribution (M4): cell averages of the axis density w.r.t. the normalised
/// area measure of the sphere (the uniform distribution gives 1 everywhere), value (iz, iphi) at
/// index iz * n_longitude + iphi; the axis n of R = exp(omega [n]x), omega in [0, pi].
struct AxisDensity {
  EqualAreaMap map;
  std::vector<double> values;
};

/// Axis cell averages (M4): with R = exp(w [n]x), n = (sin t cos p, sin t sin p, cos t),
/// D(R) = Z(p) d(t) Z(w) d(t)^T Z(-p), so the axis density w.r.t. the normalised area is
///   a(t, p) = (1/pi) int_0^pi f (1 - cos w) dw = sum_q g_q(t) e^{i q p},
///   g_q = (1/pi) sum_l (2l+1) sum_{j-j'=q} fhat_{jj'} [d(t) diag(h) d(t)^T]_{jj'},
///   h_k = int_0^pi e^{-ikw} (1 - cos w) dw,
/// integrated over each cell exactly in longitude and by z_nodes_per_cell-point Gauss-Legendre in
/// the colatitude t (dz = sin t dt; smooth in t up to the poles, unlike in z). The integrand is a
/// trigonometric polynomial of degree <= 2L + 1 in t; z_nodes_per_cell = 0 (the default) takes
/// ceil((2L+1) h / 4) + 4 nodes in a band of width h in t; docs/accuracy.md has the measured
/// convergence. Cost ~4 (total nodes) sum_l (2l+1)^3 flops; nodes run on `threads` threads (0:
/// all), results independent of the count.
/// @throws InvalidInput naming map.n_* (outside [1, 4096]) or z_nodes_per_cell ([0, 256]).
AxisDensity axis_density(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum,
                         const EqualAreaMap& map, int z_nodes_per_cell = 0, int threads = 1);

/// One roll, pitch or yaw marginal: a density on [lower, upper] w.r.t. the angle and the
/// probability of an interval, both in closed form from the coefficients (M5).
class RPYMarginal {
 public:
  enum class Kind { periodic, pitch };
  RPYMarginal(Kind kind, std::vector<std::complex<double>> coefficients);
  double lower() const;
  double upper() const;
  /// @throws InvalidInput if x is outside [lower, upper].
  double density(double x) const;
  /// P(lo <= angle < hi). @throws InvalidInput unless lower <= lo <= hi <= upper.
  double probability(double lo, double hi) const;

 private:
  Kind kind_;
  // periodic: p(x) = Re sum_m a_m e^{-i m x}, a_m at index m + L; pitch: g_l, l = 0..L.
  std::vector<std::complex<double>> coefficients_;
};

/// Roll phi, pitch theta, yaw psi of R = R_z(psi) R_y(theta) R_x(phi), psi, phi in [-pi, pi),
/// theta in [-pi/2, pi/2] (M5).
struct RPYMarginals {
  RPYMarginal roll, pitch, yaw;
};

RPYMarginals rpy_marginals(const SO3HarmonicPlan& plan, const SO3Spectrum& spectrum);

}  // namespace kinerr
