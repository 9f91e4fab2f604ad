// Spreads of the joint-error families and dc_n/ds (include/kinerr/circle/spread.hpp).
#include "kinerr/circle/spread.hpp"

#include <cmath>
#include <cstdlib>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {
namespace {

/// sinc'(x) = (x cos x - sin x) / x^2; its series -x/3 + x^3/30 near 0, where the closed form
/// cancels (relative error below 1e-16 for |x| < 1e-3).
double sinc_derivative(double x) {
  if (std::abs(x) < 1e-3) return -x / 3.0 + x * x * x / 30.0;
  return (x * std::cos(x) - std::sin(x)) / (x * x);
}

}  // namespace

std::optional<double> angle_spread(const AngleErrorModel& model) {
  if (const auto* w = dynamic_cast<const WrappedNormal*>(&model)) return w->stddev();
  if (const auto* v = dynamic_cast<const VonMises*>(&model)) return 1.0 / std::sqrt(v->kappa());
  if (const auto* b = dynamic_cast<const UniformBacklash*>(&model)) return b->width();
  if (const auto* c = dynamic_cast<const WrappedCauchy*>(&model)) return c->scale();
  if (const auto* s = dynamic_cast<const ShiftedAngleError*>(&model))
    return angle_spread(*s->base());
  return std::nullopt;
}

std::string angle_spread_name(const AngleErrorModel& model) {
  if (dynamic_cast<const WrappedNormal*>(&model) || dynamic_cast<const VonMises*>(&model))
    return "stddev";
  if (dynamic_cast<const UniformBacklash*>(&model)) return "width";
  if (dynamic_cast<const WrappedCauchy*>(&model)) return "scale";
  if (const auto* s = dynamic_cast<const ShiftedAngleError*>(&model))
    return angle_spread_name(*s->base());
  return {};
}

AngleErrorModelPtr with_angle_spread(const AngleErrorModel& model, double spread) {
  if (!std::isfinite(spread) || !(spread > 0.0))
    throw InvalidInput("spread", "must be finite and > 0");
  if (const auto* w = dynamic_cast<const WrappedNormal*>(&model))
    return std::make_shared<WrappedNormal>(w->convention() == WrappedNormal::Convention::paper_eq9
                                               ? WrappedNormal::paper_eq9(0.5 * spread * spread)
                                               : WrappedNormal::standard(spread));
  if (dynamic_cast<const VonMises*>(&model))
    return std::make_shared<VonMises>(1.0 / (spread * spread));
  if (dynamic_cast<const UniformBacklash*>(&model))
    return std::make_shared<UniformBacklash>(spread);
  if (dynamic_cast<const WrappedCauchy*>(&model))
    return std::make_shared<WrappedCauchy>(WrappedCauchy::from_scale(spread));
  if (const auto* s = dynamic_cast<const ShiftedAngleError*>(&model))
    return std::make_shared<ShiftedAngleError>(with_angle_spread(*s->base(), spread), s->offset());
  throw InvalidInput("spread",
                     "the family has no single spread (wrapped normal, von Mises, uniform "
                     "backlash, wrapped Cauchy or a shift of one)");
}

std::complex<double> fourier_coefficient_derivative(const AngleErrorModel& model, int n) {
  const double dn = n;
  if (const auto* w = dynamic_cast<const WrappedNormal*>(&model)) {
    const double s = w->stddev();
    return -dn * dn * s * std::exp(-0.5 * dn * dn * s * s);
  }
  if (const auto* v = dynamic_cast<const VonMises*>(&model)) {
    const double kappa = v->kappa();
    const double c1 = v->fourier_coefficient(1).real();
    const double d_kappa =
        0.5 * (v->fourier_coefficient(n - 1).real() + v->fourier_coefficient(n + 1).real()) -
        c1 * v->fourier_coefficient(n).real();
    return -2.0 * kappa * std::sqrt(kappa) * d_kappa;  // dkappa/ds = -2 s^{-3} = -2 kappa^{3/2}
  }
  if (const auto* b = dynamic_cast<const UniformBacklash*>(&model))
    return 0.5 * dn * sinc_derivative(0.5 * dn * b->width());
  if (const auto* c = dynamic_cast<const WrappedCauchy*>(&model)) {
    const double a = std::abs(dn);
    return -a * std::exp(-a * c->scale());
  }
  if (const auto* s = dynamic_cast<const ShiftedAngleError*>(&model))
    return std::polar(1.0, dn * s->offset()) * fourier_coefficient_derivative(*s->base(), n);
  throw InvalidInput("spread", "the family has no single spread");
}

}  // namespace kinerr
