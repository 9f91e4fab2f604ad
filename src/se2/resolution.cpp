#include "kinerr/se2/resolution.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <map>

#include <Eigen/Eigenvalues>

#include "kinerr/core/errors.hpp"
#include "kinerr/se2/factorize.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;

/// Complex moments of z = x + i y: E z, E|z|^2, E z^2, and the largest possible |z|.
struct ComplexMoments {
  cd mean;
  double abs2 = 0.0;
  cd square;
  double reach = 0.0;
};

PositionMoments to_position(const ComplexMoments& z) {
  PositionMoments out;
  out.mean = {z.mean.real(), z.mean.imag()};
  // E|z - mu|^2 = sxx + syy,  E(z - mu)^2 = sxx - syy + 2 i sxy.
  const double total = std::max(z.abs2 - std::norm(z.mean), 0.0);
  const cd d = z.square - z.mean * z.mean;
  out.covariance << 0.5 * (total + d.real()), 0.5 * d.imag(), 0.5 * d.imag(),
      0.5 * (total - d.real());
  out.reach = z.reach;
  return out;
}

/// ln(1/tolerance)^(2/3) x^(1/3) scaled: orders beyond x + this have |J_n(x)| < tolerance
/// (fitted to scipy's jv for x in [0.5, 500], tolerance 1e-6..1e-12, with 20 % margin).
double bessel_tail(double x, double log_inverse_tolerance) {
  return 1.3 * std::cbrt(std::max(x, 1.0)) * std::pow(log_inverse_tolerance, 2.0 / 3.0);
}

}  // namespace

std::vector<PositionMoments> partial_moments(std::span<const SE2FactorPtr> factors) {
  std::vector<PositionMoments> out(factors.size() + 1);
  ComplexMoments z;  // the identity
  out.back() = to_position(z);
  for (std::size_t j = factors.size(); j-- > 0;) {
    if (!factors[j]) throw InvalidInput("factors[" + std::to_string(j) + "]", "is null");
    const TranslationMoments t = factors[j]->translation_moments();
    const cd e1 = factors[j]->orientation_coefficient(1),
             e2 = factors[j]->orientation_coefficient(2);
    ComplexMoments next;
    next.mean = t.mean + e1 * z.mean;
    next.abs2 = t.abs2 + 2.0 * (t.conj_rotated * z.mean).real() + z.abs2;
    next.square = t.square + 2.0 * t.rotated * z.mean + e2 * z.square;
    next.reach = t.max_radius + z.reach;
    z = next;
    out[j] = to_position(z);
  }
  return out;
}

PositionMoments position_moments(const SE2Chain& chain) {
  const auto factors = factorize(chain);
  return partial_moments(factors).front();
}

Resolution choose_resolution(const SE2Chain& chain, double tolerance) {
  if (!std::isfinite(tolerance) || !(tolerance > 0.0 && tolerance < 0.1))
    throw InvalidInput("tolerance", "must lie in (0, 0.1)");
  const auto factors = factorize(chain);
  const auto partial = partial_moments(factors);
  const PositionMoments& full = partial.front();
  const double log_inverse = std::log(1.0 / tolerance);
  const double kappa = std::sqrt(2.0 * log_inverse);

  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(full.covariance);
  const double lambda_min = eigen.eigenvalues()(0), lambda_max = eigen.eigenvalues()(1);
  if (!(lambda_min > 1e-30 * std::max(1.0, full.reach * full.reach)))
    throw InvalidInput("chain",
                       "the end position has no spread in some direction (no joint error, "
                       "or all of it along a line): no Fourier resolution resolves it");
  const double p_gauss = kappa / std::sqrt(lambda_min);

  // Band limit. The row after the factors j..K-1 (partial product j) holds the angular
  // harmonics n of that partial product's position; an entry matters only if (a) J_n(p r) is
  // not negligible at its radius, (b) the partial product's angular spread leaves harmonic n,
  // and (c) the factors still to come (0..j-1) do not damp index n away: they multiply it by
  // their orientation coefficients, |prod_i E e^{i n theta_i}| < tolerance. The band limit is
  // the largest order that passes all three for some partial product. (b) is estimated from
  // the angular spread as for a normal, and never below the harmonics the probes below find in
  // the whole chain's row (densities with sharp edges have more than a normal). (b), (c) do not
  // depend on p_max.
  const int scan = kMaxBandLimit + 1;
  std::vector<double> log_prefix(static_cast<std::size_t>(scan) + 1, 0.0);  // factors < j
  std::map<std::string, std::vector<double>> log_coefficients;              // by identity_key
  std::vector<double> radius(partial.size()), damping_limit(partial.size()),
      spread_limit(partial.size());
  for (std::size_t j = 0; j < partial.size(); ++j) {
    double limit = std::numeric_limits<double>::infinity();
    if (j > 0) {
      const SE2Factor& factor = *factors[j - 1];
      if (!factor.deterministic()) {
        std::vector<double> own;
        const std::string key = factor.identity_key();
        auto it = key.empty() ? log_coefficients.end() : log_coefficients.find(key);
        if (it == log_coefficients.end()) {
          own.resize(static_cast<std::size_t>(scan) + 1);
          for (int n = 0; n <= scan; ++n)
            own[static_cast<std::size_t>(n)] =
                std::log(std::max(std::abs(factor.orientation_coefficient(n)), 1e-300));
          if (!key.empty()) it = log_coefficients.emplace(key, own).first;
        }
        const std::vector<double>& logs = it == log_coefficients.end() ? own : it->second;
        for (int n = 0; n <= scan; ++n)
          log_prefix[static_cast<std::size_t>(n)] += logs[static_cast<std::size_t>(n)];
      }
      int largest = 0;
      for (int n = scan; n >= 1; --n)
        if (log_prefix[static_cast<std::size_t>(n)] >= -log_inverse) {
          largest = n;
          break;
        }
      limit = largest + 1.0;
    }
    damping_limit[j] = limit;
    spread_limit[j] = std::numeric_limits<double>::infinity();
    const PositionMoments& m = partial[j];
    const double mean_norm = m.mean.norm();
    if (mean_norm > 0.0) {
      const Eigen::Vector2d across(-m.mean.y() / mean_norm, m.mean.x() / mean_norm);
      const double spread = std::sqrt(std::max(across.dot(m.covariance * across), 0.0));
      // Harmonics of an angular spread delta = spread / |mean| decay like exp(-n^2 delta^2 / 2).
      if (spread > 0.0) spread_limit[j] = kappa * (mean_norm / spread + 1.0);
    }
    radius[j] = std::min(m.reach, mean_norm + kappa * std::sqrt(m.covariance.trace()));
  }
  // harmonics < 0: rules (a) and (c) only (for the probes); otherwise (b) is at least it.
  auto band_for = [&](double p_max, double harmonics) {
    double band = 0.0;
    for (std::size_t j = 0; j < partial.size(); ++j) {
      const double x = p_max * radius[j];
      double limit = std::min(x + bessel_tail(x, log_inverse), damping_limit[j]);
      if (harmonics >= 0.0) limit = std::min(limit, std::max(spread_limit[j], harmonics));
      band = std::max(band, limit);
    }
    return static_cast<int>(std::ceil(band));
  };

  // p_max: the Gaussian estimate p_gauss is right for densities that look Gaussian on the scale of
  // their spread; near the reach (stretched, stiff chains) the density has a sharper edge and a
  // slower-decaying spectrum. So probe the spectrum itself: grow p by 25 % until the row of the
  // chain's spectrum is below the tolerance at two consecutive probes. Each probe also records
  // the largest |n| whose entry exceeds the tolerance: the harmonics of the whole chain.
  int harmonics = 0;
  auto row_magnitude = [&](double p) {
    RadialQuadrature probe;
    probe.rule = "probe";
    probe.nodes = {p};
    probe.weights = {1.0};
    const SE2SpectrumPlan plan(std::min(band_for(p, -1.0), kMaxBandLimit), probe);
    const Eigen::MatrixXcd row = plan.position_row(factors);
    for (int c = 0; c < row.cols(); ++c)
      if (std::abs(row(0, c)) >= tolerance)
        harmonics = std::max(harmonics, std::abs(c - plan.band_limit()) + 1);
    return row.cwiseAbs().maxCoeff();
  };
  constexpr double kProbeGrowth = 1.25;
  constexpr int kMaxProbes = 25;  // p_max up to 265 p_gauss
  double p_max = p_gauss;
  Provenance probes = Provenance::array();
  double magnitude = row_magnitude(p_max);
  probes.push_back({p_max, magnitude});
  for (int probe = 0;; ++probe) {
    if (probe == kMaxProbes)
      throw ResourceLimit("choose_resolution: the spectrum is still above the tolerance at p = " +
                          std::to_string(p_max));
    const double next = row_magnitude(p_max * kProbeGrowth);
    probes.push_back({p_max * kProbeGrowth, next});
    if (magnitude < tolerance && next < tolerance) break;
    p_max *= kProbeGrowth;
    magnitude = next;
  }

  const int band_limit = band_for(p_max, harmonics);
  if (band_limit > kMaxBandLimit)
    throw ResourceLimit("choose_resolution: the chain needs band limit " +
                        std::to_string(band_limit) + " > " + std::to_string(kMaxBandLimit));

  // Window and radius: kappa standard deviations of the widest direction, within the reach.
  const double half_width = std::min(kappa * std::sqrt(lambda_max), full.reach);
  const double r_max = std::min(full.mean.norm() + half_width, full.reach);
  // p-integrands oscillate like J_n(p r_density) J_n(p r): phase up to 2 r_max p. A q-point
  // Gauss-Legendre panel integrates e^{i w p} over a phase t with error about
  // (t/2)^(2q) / (2q)!, which is the tolerance at t = 2 (tolerance (2q)!)^(1/(2q)).
  const double q = kResolutionGaussOrder;
  const double panel_phase =
      2.0 * std::exp((std::log(tolerance) + std::lgamma(2.0 * q + 1.0)) / (2.0 * q));
  const int panels = std::max(1, static_cast<int>(std::ceil(p_max * 2.0 * r_max / panel_phase)));

  Resolution out;
  out.band_limit = band_limit;
  out.quadrature = RadialQuadrature::gauss_legendre(p_max, panels, kResolutionGaussOrder);
  out.window_centre = full.mean;
  out.window_half_width = half_width;
  out.r_max = r_max;
  out.rationale = {{"tolerance", tolerance},
                   {"kappa", kappa},
                   {"mean", {full.mean.x(), full.mean.y()}},
                   {"covariance_eigenvalues", {lambda_min, lambda_max}},
                   {"p_gauss", p_gauss},
                   {"probes", probes},
                   {"probed_harmonics", harmonics},
                   {"p_max", p_max},
                   {"band_limit", band_limit},
                   {"panels", panels},
                   {"order", kResolutionGaussOrder},
                   {"r_max", r_max}};
  return out;
}

}  // namespace kinerr
