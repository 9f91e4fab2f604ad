#include "kinerr/circle/joint_error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinerr/circle/angle.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"

namespace kinerr {

namespace {
constexpr double pi = std::numbers::pi;

void require_positive_finite(double value, const char* field) {
  if (!std::isfinite(value) || !(value > 0.0))
    throw InvalidInput(field, "must be a finite number > 0, got " + std::to_string(value));
}

// Number of 2 pi images needed so that the omitted normal mass is below 1e-17 of the total.
int wrap_images(double stddev) { return 2 + static_cast<int>(std::ceil(9.0 * stddev / (2 * pi))); }
}  // namespace

double AngleErrorModel::quantile(double u) const {
  if (!(u > 0.0 && u < 1.0)) throw InvalidInput("quantile.u", "must lie in (0, 1)");
  double lo = -pi, hi = pi;
  for (int iteration = 0; iteration < 200 && hi - lo > 1e-15; ++iteration) {
    const double mid = 0.5 * (lo + hi);
    (cdf(mid) < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

WrappedNormal WrappedNormal::standard(double stddev) {
  require_positive_finite(stddev, "wrapped_normal.stddev");
  return {stddev, Convention::standard, stddev};
}

WrappedNormal WrappedNormal::paper_eq9(double sigma2) {
  require_positive_finite(sigma2, "wrapped_normal.sigma2");
  return {std::sqrt(2.0 * sigma2), Convention::paper_eq9, sigma2};
}

double WrappedNormal::pdf(double e) const {
  const double w = wrap_angle(e);
  if (stddev_ > 2.5) {
    // Wide: the Fourier series converges faster than the sum of images.
    double sum = 0.5;
    for (int n = 1; n < 64; ++n) {
      const double c = std::exp(-0.5 * n * n * stddev_ * stddev_);
      if (c < 1e-18) break;
      sum += c * std::cos(n * w);
    }
    return sum / pi;
  }
  const int images = wrap_images(stddev_);
  double sum = 0.0;
  for (int k = -images; k <= images; ++k) {
    const double z = (w + 2 * pi * k) / stddev_;
    sum += std::exp(-0.5 * z * z);
  }
  return sum / (std::sqrt(2 * pi) * stddev_);
}

std::complex<double> WrappedNormal::fourier_coefficient(int n) const {
  const double nn = static_cast<double>(n);
  return {std::exp(-0.5 * nn * nn * stddev_ * stddev_), 0.0};
}

double WrappedNormal::cdf(double e) const {
  // P(-pi <= wrap(z) < e) = sum_k [Phi((e + 2 pi k)/s) - Phi((-pi + 2 pi k)/s)].
  const double w = std::clamp(e, -pi, pi);
  const int images = wrap_images(stddev_) + 1;
  const double scale = 1.0 / (std::numbers::sqrt2 * stddev_);
  double sum = 0.0;
  for (int k = -images; k <= images; ++k)
    sum += 0.5 * (std::erf((w + 2 * pi * k) * scale) - std::erf((-pi + 2 * pi * k) * scale));
  return std::clamp(sum, 0.0, 1.0);
}

double WrappedNormal::sample(Rng& rng) const { return wrap_angle(stddev_ * rng.normal()); }

Provenance WrappedNormal::describe() const {
  Provenance j{{"family", "wrapped_normal"}, {"stddev_rad", stddev_}};
  if (convention_ == Convention::paper_eq9) {
    j["convention"] = "paper_eq9";
    j["sigma2"] = parameter_;
  } else {
    j["convention"] = "standard";
  }
  return j;
}

AngleErrorMoments angle_error_moments(const AngleErrorModel& model) {
  if (const auto* normal = dynamic_cast<const WrappedNormal*>(&model))
    return {0.0, normal->stddev() * normal->stddev()};
  // E e = pi - int F,  E e^2 = pi^2 - 2 int e F  (integration by parts on [-pi, pi)).
  std::vector<double> nodes, weights;
  composite_gauss_legendre(-pi, pi, 4096, 4, nodes, weights);
  double int_f = 0.0, int_ef = 0.0;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    const double f = model.cdf(nodes[k]);
    int_f += weights[k] * f;
    int_ef += weights[k] * nodes[k] * f;
  }
  const double mean = pi - int_f;
  const double second = pi * pi - 2.0 * int_ef;
  return {mean, std::max(second - mean * mean, 0.0)};
}

}  // namespace kinerr
