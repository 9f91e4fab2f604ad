#pragma once
// The error models of a link beyond its joint (docs/conventions.md, "Link errors"): the
// distribution of a length error delta = L_actual - L, and measured errors of a link's end frame
// as SE(2) samples. An SE2Link holds them; se2/link_error.hpp turns them into factors.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/core/random.hpp"
#include "kinerr/se2/group.hpp"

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
  virtual nlohmann::json describe() const = 0;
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
  nlohmann::json describe() const override;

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
  nlohmann::json describe() const override;

 private:
  double width_;
};

/// Measured errors of a link's end frame: samples g_s = (x, y, theta) of the actual end frame in
/// the nominal end frame (lengths in the chain's unit, theta in rad), each of weight 1/S.
struct FrameErrorSamples {
  std::vector<SE2> samples;
  /// Isotropic normal blur of the position (standard deviation per coordinate), >= 0.
  double position_smoothing = 0.0;
  /// Wrapped-normal blur of the angle (rad), >= 0; becomes its own factor R(eta).
  double angle_smoothing = 0.0;
  std::string source = "inline";  ///< file name, for reports

  /// @throws InvalidInput ("end_frame_error.samples", ".position_smoothing", ".angle_smoothing")
  /// for no samples, non-finite values or negative smoothing.
  void validate() const;
  nlohmann::json describe() const;
};

using FrameErrorSamplesPtr = std::shared_ptr<const FrameErrorSamples>;

}  // namespace kinerr
