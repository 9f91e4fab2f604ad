#pragma once
// Joint error models: probability densities of a joint's angle error on the circle.
//
// A model describes the deviation e = theta - theta0 of a joint from its nominal angle, as a
// density f(e) w.r.t. de on the circle (integrating to 1 over one period). What the SE(2) Fourier
// machinery needs from it is its Fourier coefficients c_n = int f(e) e^{i n e} de (the integral in
// paper eq. 9); sampling and the quantile function serve the Monte Carlo and brute-force
// references. New families derive from AngleErrorModel.
#include <complex>
#include <memory>
#include <string>

#include "kinerr/core/provenance.hpp"

#include "kinerr/core/random.hpp"

namespace kinerr {

class AngleErrorModel {
 public:
  virtual ~AngleErrorModel() = default;
  /// Density w.r.t. de, periodic with period 2 pi.
  virtual double pdf(double e) const = 0;
  /// c_n = int_{-pi}^{pi} f(e) e^{i n e} de, for any integer n (c_0 = 1).
  virtual std::complex<double> fourier_coefficient(int n) const = 0;
  /// Cumulative probability of [-pi, e) for e in [-pi, pi).
  virtual double cdf(double e) const = 0;
  /// Inverse of cdf(): the e in [-pi, pi) with cdf(e) = u, for u in (0, 1). The default inverts
  /// cdf() by bisection to full double precision.
  virtual double quantile(double u) const;
  /// One draw of e, wrapped to [-pi, pi).
  virtual double sample(Rng& rng) const = 0;
  /// Family name and parameters, for reports and JSON sidecars.
  virtual Provenance describe() const = 0;
};

using AngleErrorModelPtr = std::shared_ptr<const AngleErrorModel>;

/// Wrapped normal: e = (z mod 2 pi) with z ~ N(0, s^2); c_n = exp(-n^2 s^2 / 2).
///
/// Conventions (see docs/conventions.md): `standard(s)` takes s, the standard deviation of the
/// joint error, in its usual meaning. `paper_eq9(sigma2)` reproduces the paper's eq. 9, whose
/// coefficients exp(-n^2 sigma2) are those of a wrapped normal with variance 2 sigma2 (the first
/// line of the paper's eq. 8; its second line contradicts it).
class WrappedNormal final : public AngleErrorModel {
 public:
  enum class Convention { standard, paper_eq9 };

  /// @throws InvalidInput if stddev is not finite or not > 0.
  static WrappedNormal standard(double stddev);
  /// @throws InvalidInput if sigma2 is not finite or not > 0.
  static WrappedNormal paper_eq9(double sigma2);

  /// Standard deviation s of the underlying (unwrapped) normal.
  double stddev() const { return stddev_; }
  Convention convention() const { return convention_; }

  double pdf(double e) const override;
  std::complex<double> fourier_coefficient(int n) const override;
  double cdf(double e) const override;
  double sample(Rng& rng) const override;
  Provenance describe() const override;

 private:
  WrappedNormal(double stddev, Convention convention, double parameter)
      : stddev_(stddev), convention_(convention), parameter_(parameter) {}
  double stddev_;
  Convention convention_;
  double parameter_;  // the value the user gave (s or sigma2)
};

/// Mean and variance of a joint error read as a real angle. A WrappedNormal gives (0, s^2) of its
/// underlying normal (what the designer specified); any other model the moments of its density on
/// [-pi, pi), from integrals of its cdf: E e = pi - int F, E e^2 = pi^2 - 2 int e F
/// (4096 Gauss-Legendre panels, so kinks and jumps of the density cost little).
struct AngleErrorMoments {
  double mean = 0.0;
  double variance = 0.0;
};
AngleErrorMoments angle_error_moments(const AngleErrorModel& model);

}  // namespace kinerr
