#pragma once
// The spread of a joint-error family as one positive parameter s, and the derivatives of the
// family's Fourier coefficients with respect to it (docs/conventions.md, "Tolerance allocation"):
//
//   wrapped normal   s = stddev        c_n = exp(-n^2 s^2 / 2)     dc_n/ds = -n^2 s c_n
//   von Mises        s = kappa^{-1/2}  c_n = I_n / I_0 (kappa)     dc_n/ds = -2 s^{-3} dc_n/dkappa,
//                                      dc_n/dkappa = (c_{n-1} + c_{n+1}) / 2 - c_1 c_n
//   uniform backlash s = width w       c_n = sinc(n w / 2)         dc_n/ds = (n/2) sinc'(n w / 2)
//   wrapped Cauchy   s = scale gamma   c_n = exp(-|n| gamma)       dc_n/ds = -|n| c_n
//   shifted base     the base's s      c_n = e^{i n mu} c_n(base)  e^{i n mu} dc_n(base)/ds
//
// Mixtures and empirical models have no single spread: allocation refuses them.
#include <complex>
#include <optional>
#include <string>

#include "kinerr/circle/joint_error.hpp"

namespace kinerr {

/// The spread s of a model of a family listed above; nullopt for any other model.
std::optional<double> angle_spread(const AngleErrorModel& model);
/// "stddev", "stddev" (von Mises: kappa^{-1/2}), "width", "scale"; empty for other models.
std::string angle_spread_name(const AngleErrorModel& model);
/// The same family (convention, shift) with spread s. @throws InvalidInput ("spread") if the
/// model has no spread or s is outside the family's range.
AngleErrorModelPtr with_angle_spread(const AngleErrorModel& model, double spread);
/// dc_n/ds. @throws InvalidInput ("spread") if the model has no spread.
std::complex<double> fourier_coefficient_derivative(const AngleErrorModel& model, int n);

}  // namespace kinerr
