#include "kinerr/circle/line_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;

void require_positive_finite(double value, const std::string& field) {
  if (!std::isfinite(value) || !(value > 0.0))
    throw InvalidInput(field, "must be a finite number > 0, got " + std::to_string(value));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Length error models

NormalLengthError::NormalLengthError(double stddev) : stddev_(stddev) {
  require_positive_finite(stddev, "length_error.stddev");
}

double NormalLengthError::pdf(double delta) const {
  const double z = delta / stddev_;
  return std::exp(-0.5 * z * z) / (std::sqrt(2.0 * pi) * stddev_);
}

double NormalLengthError::cdf(double delta) const {
  return 0.5 * std::erfc(-delta / (std::numbers::sqrt2 * stddev_));
}

double NormalLengthError::quantile(double u) const {
  if (!(u > 0.0 && u < 1.0)) throw InvalidInput("quantile.u", "must lie in (0, 1)");
  // Bisection on the cdf in units of the standard deviation, to 1e-15.
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::numbers::sqrt2) < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) * stddev_;
}

double NormalLengthError::sample(Rng& rng) const { return stddev_ * rng.normal(); }

Provenance NormalLengthError::describe() const {
  return {{"family", "normal"}, {"stddev", stddev_}};
}

UniformLengthError::UniformLengthError(double width) : width_(width) {
  require_positive_finite(width, "length_error.width");
}

double UniformLengthError::pdf(double delta) const {
  return (delta >= -0.5 * width_ && delta < 0.5 * width_) ? 1.0 / width_ : 0.0;
}

double UniformLengthError::cdf(double delta) const {
  return std::clamp((delta + 0.5 * width_) / width_, 0.0, 1.0);
}

double UniformLengthError::quantile(double u) const {
  if (!(u > 0.0 && u < 1.0)) throw InvalidInput("quantile.u", "must lie in (0, 1)");
  return (u - 0.5) * width_;
}

double UniformLengthError::sample(Rng& rng) const { return (rng.uniform() - 0.5) * width_; }

double UniformLengthError::smoothness() const { return std::numeric_limits<double>::infinity(); }

Provenance UniformLengthError::describe() const {
  return {{"family", "uniform"}, {"width", width_}};
}

}  // namespace kinerr
