#pragma once
// Length-valued joint and link errors: the distribution of a displacement error along a line (a
// prismatic joint's travel, a link's length), in the arm's length unit. Used by se2/ (link
// lengths) and se3/ (prismatic joints).
#include <memory>
#include <utility>

#include "kinerr/core/provenance.hpp"

#include "kinerr/core/random.hpp"

namespace kinerr {

/// Distribution of a link's length error delta = L_actual - L, in the chain's length unit.
class LengthErrorModel {
 public:
  virtual ~LengthErrorModel() = default;
  virtual double pdf(double delta) const = 0;
  virtual double cdf(double delta) const = 0;
  /// Inverse of cdf() for u in (0, 1). @throws InvalidInput otherwise.
  virtual double quantile(double u) const = 0;
  virtual double sample(Rng& rng) const = 0;
  /// [lo, hi] holding all but < 1e-18 of the probability (the support of bounded models).
  virtual std::pair<double, double> support() const = 0;
  /// Widest Gauss-Legendre panel (32 nodes) on which the density is resolved; infinity for a
  /// constant density.
  virtual double smoothness() const = 0;
  virtual Provenance describe() const = 0;
};

using LengthErrorModelPtr = std::shared_ptr<const LengthErrorModel>;

/// delta ~ N(0, s^2).
class NormalLengthError final : public LengthErrorModel {
 public:
  /// @throws InvalidInput ("length_error.stddev") unless stddev is finite and > 0.
  explicit NormalLengthError(double stddev);
  double stddev() const { return stddev_; }
  double pdf(double delta) const override;
  double cdf(double delta) const override;
  double quantile(double u) const override;
  double sample(Rng& rng) const override;
  std::pair<double, double> support() const override { return {-9.0 * stddev_, 9.0 * stddev_}; }
  double smoothness() const override { return 3.0 * stddev_; }
  Provenance describe() const override;

 private:
  double stddev_;
};

/// delta uniform on [-w/2, w/2] (a tolerance of +-w/2).
class UniformLengthError final : public LengthErrorModel {
 public:
  /// @throws InvalidInput ("length_error.width") unless width is finite and > 0.
  explicit UniformLengthError(double width);
  double width() const { return width_; }
  double pdf(double delta) const override;
  double cdf(double delta) const override;
  double quantile(double u) const override;
  double sample(Rng& rng) const override;
  std::pair<double, double> support() const override { return {-0.5 * width_, 0.5 * width_}; }
  double smoothness() const override;
  Provenance describe() const override;

 private:
  double width_;
};

}  // namespace kinerr
