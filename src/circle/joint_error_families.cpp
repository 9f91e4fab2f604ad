#include "kinerr/circle/joint_error_families.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "kinerr/circle/angle.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2.0 * std::numbers::pi;

void require_positive_finite(double value, const std::string& field) {
  if (!std::isfinite(value) || !(value > 0.0))
    throw InvalidInput(field, "must be a finite number > 0, got " + std::to_string(value));
}

void require_unit_interval(double u) {
  if (!(u > 0.0 && u < 1.0)) throw InvalidInput("quantile.u", "must lie in (0, 1)");
}

/// The cdf of `model` extended from [-pi, pi) to the real line: G(t + 2 pi) = G(t) + 1.
double extended_cdf(const AngleErrorModel& model, double t) {
  const double turns = std::floor((t + pi) / two_pi);
  return model.cdf(wrap_angle(t)) + turns;
}

/// The 32-point rule, computed once.
const std::pair<std::vector<double>, std::vector<double>>& default_rule() {
  static const auto rule = [] {
    std::pair<std::vector<double>, std::vector<double>> r;
    gauss_legendre_rule(kAngleQuadratureOrder, r.first, r.second);
    return r;
  }();
  return rule;
}

/// int_a^b f by composite Gauss-Legendre on panels of width <= panel.
double integrate(const std::function<double(double)>& f, double a, double b, double panel) {
  if (!(b > a)) return 0.0;
  const auto& [x, w] = default_rule();
  const auto panels = static_cast<long>(std::ceil((b - a) / panel));
  const double width = (b - a) / static_cast<double>(panels);
  double sum = 0.0;
  for (long k = 0; k < panels; ++k) {
    const double mid = a + (static_cast<double>(k) + 0.5) * width;
    double s = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) s += w[i] * f(mid + 0.5 * width * x[i]);
    sum += 0.5 * width * s;
  }
  return sum;
}

/// Half-width beyond which exp(-2 kappa sin^2(t/2)) < e^{-41.4} ~ 1e-18 (pi if never).
double von_mises_cut(double kappa) {
  const double s = std::sqrt(20.7 / kappa);
  return s >= 1.0 ? pi : 2.0 * std::asin(s);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// von Mises

namespace {
constexpr std::size_t kVonMisesTableCap = std::size_t{1} << 17;
constexpr double kUnderflow = 1e-300;

/// Start order N of the backward recurrence. The error of the start value is damped by
/// prod r_k^2 ~ exp(-(N^2 - n^2) / kappa) by order n (and far faster once k > kappa), and the
/// coefficients beyond N, left out of the normalisation sum, are below c_N ~ exp(-N^2 / 2 kappa)
/// < e^{-45}.
std::size_t recurrence_start(double n, double kappa) {
  return static_cast<std::size_t>(std::ceil(std::sqrt(n * n + 90.0 * kappa))) + 60;
}

/// r_k = I_k / I_{k-1} for k = 1..N (index k - 1).
std::vector<double> bessel_i_ratios(std::size_t start, double kappa) {
  std::vector<double> r(start);
  double ratio = 0.0;
  for (std::size_t k = start; k >= 1; --k) {
    ratio = 1.0 / (2.0 * static_cast<double>(k) / kappa + ratio);
    r[k - 1] = ratio;
  }
  return r;
}
}  // namespace

VonMises::VonMises(double kappa) : kappa_(kappa) {
  require_positive_finite(kappa, "von_mises.kappa");
  if (kappa > kMaxKappa)
    throw InvalidInput("von_mises.kappa",
                       "must be at most 1e10 (a standard deviation of 1e-5 rad)");
  const auto estimate = std::min(
      kVonMisesTableCap, static_cast<std::size_t>(std::ceil(std::sqrt(1500.0 * kappa) + 200.0)));
  const std::vector<double> ratios =
      bessel_i_ratios(recurrence_start(static_cast<double>(estimate), kappa), kappa);
  // c_k = prod_{j <= k} r_j, and I_0 e^{-kappa} = 1 / (1 + 2 sum_k c_k).
  double c = 1.0, sum = 1.0;
  coefficients_.reserve(estimate);
  coefficients_.push_back(1.0);
  for (std::size_t k = 1; k <= ratios.size(); ++k) {
    c *= ratios[k - 1];
    if (c < kUnderflow) {  // ratios are < 1: every later coefficient underflows too
      table_complete_ = k <= estimate;
      break;
    }
    sum += 2.0 * c;
    if (k < estimate) coefficients_.push_back(c);
  }
  log_norm_ = std::log(two_pi / sum);
}

double VonMises::pdf(double e) const {
  const double s = std::sin(0.5 * wrap_angle(e));
  return std::exp(-2.0 * kappa_ * s * s - log_norm_);
}

std::complex<double> VonMises::fourier_coefficient(int n) const {
  const auto k = static_cast<std::size_t>(std::abs(static_cast<long>(n)));
  if (k < coefficients_.size()) return {coefficients_[k], 0.0};
  if (table_complete_) return {0.0, 0.0};
  const std::vector<double> ratios =
      bessel_i_ratios(recurrence_start(static_cast<double>(k), kappa_), kappa_);
  double c = 1.0;
  for (std::size_t j = 1; j <= k; ++j) {
    c *= ratios[j - 1];
    if (c < kUnderflow) return {0.0, 0.0};
  }
  return {c, 0.0};
}

double VonMises::cdf(double e) const {
  // Symmetric about 0: F(e) = 1/2 + sign(e) int_0^|e| f, the integral by Gauss-Legendre on
  // panels of one standard deviation, cut where the density is below 1e-18 of its peak.
  const double w = std::clamp(e, -pi, pi);
  const double panel = std::min(pi / 8.0, 1.0 / std::sqrt(kappa_));
  const double upper = std::min(std::abs(w), von_mises_cut(kappa_));
  const double half = integrate([this](double t) { return pdf(t); }, 0.0, upper, panel);
  return std::clamp(0.5 + (w < 0.0 ? -half : half), 0.0, 1.0);
}

double VonMises::sample(Rng& rng) const {
  // Rejection sampling, exact for every kappa. The target is g(t) = exp(-2 kappa sin^2(t/2)) on
  // (-pi, pi). kappa <= 1: uniform proposal, accept with probability g(t) (rate >= e^{-1} I_0(1)
  // ~ 0.47). kappa > 1: normal proposal of variance pi^2 / (4 kappa); since |sin(t/2)| >= |t|/pi
  // on [-pi, pi] (Jordan), g(t) <= exp(-2 kappa t^2 / pi^2), so accepting with probability
  // g(t) exp(2 kappa t^2 / pi^2) <= 1 is valid; the rate tends to 2/pi for large kappa.
  if (kappa_ <= 1.0) {
    for (;;) {
      const double t = pi * (2.0 * rng.uniform() - 1.0);
      const double s = std::sin(0.5 * t);
      if (rng.uniform() < std::exp(-2.0 * kappa_ * s * s)) return wrap_angle(t);
    }
  }
  const double scale = pi / (2.0 * std::sqrt(kappa_));
  const double a = 2.0 * kappa_ / (pi * pi);
  for (;;) {
    const double t = scale * rng.normal();
    if (!(std::abs(t) < pi)) continue;
    const double s = std::sin(0.5 * t);
    if (rng.uniform() < std::exp(a * t * t - 2.0 * kappa_ * s * s)) return t;
  }
}

Provenance VonMises::describe() const {
  return {{"family", "von_mises"},
          {"kappa", kappa_},
          {"equivalent_stddev_rad", 1.0 / std::sqrt(kappa_)}};
}

// ---------------------------------------------------------------------------------------------
// Uniform backlash

UniformBacklash::UniformBacklash(double width) : width_(width) {
  require_positive_finite(width, "uniform.width");
  if (width > two_pi * (1.0 + 1e-12))
    throw InvalidInput("uniform.width",
                       "must be at most 2 pi (360 deg), got " + std::to_string(width) + " rad");
  width_ = std::min(width, two_pi);
}

double UniformBacklash::pdf(double e) const {
  if (width_ == two_pi) return 1.0 / two_pi;
  const double w = wrap_angle(e);
  return (w >= -0.5 * width_ && w < 0.5 * width_) ? 1.0 / width_ : 0.0;
}

std::complex<double> UniformBacklash::fourier_coefficient(int n) const {
  if (n == 0) return {1.0, 0.0};
  if (width_ == two_pi) return {0.0, 0.0};
  const double x = 0.5 * static_cast<double>(n) * width_;
  return {std::sin(x) / x, 0.0};
}

double UniformBacklash::cdf(double e) const {
  return std::clamp((std::clamp(e, -pi, pi) + 0.5 * width_) / width_, 0.0, 1.0);
}

double UniformBacklash::quantile(double u) const {
  require_unit_interval(u);
  return -0.5 * width_ + u * width_;
}

double UniformBacklash::sample(Rng& rng) const {
  return wrap_angle(-0.5 * width_ + rng.uniform() * width_);
}

Provenance UniformBacklash::describe() const {
  return {{"family", "uniform"}, {"width_rad", width_}};
}

// ---------------------------------------------------------------------------------------------
// Wrapped Cauchy

WrappedCauchy::WrappedCauchy(double gamma)
    : gamma_(gamma), rho_(std::exp(-gamma)), tanh_half_(std::tanh(0.5 * gamma)) {}

WrappedCauchy WrappedCauchy::from_rho(double rho) {
  if (!std::isfinite(rho) || !(rho > 0.0 && rho < 1.0))
    throw InvalidInput("wrapped_cauchy.rho", "must lie in (0, 1), got " + std::to_string(rho));
  return WrappedCauchy(-std::log(rho));
}

WrappedCauchy WrappedCauchy::from_scale(double gamma) {
  require_positive_finite(gamma, "wrapped_cauchy.scale");
  return WrappedCauchy(gamma);
}

double WrappedCauchy::pdf(double e) const {
  // (1 - rho^2) / (1 + rho^2 - 2 rho cos e) with 1 + rho^2 - 2 rho cos e = (1 - rho)^2 +
  // 4 rho sin^2(e/2), free of cancellation for rho near 1.
  const double one_minus = -std::expm1(-gamma_);
  const double s = std::sin(0.5 * wrap_angle(e));
  return one_minus * (1.0 + rho_) / (two_pi * (one_minus * one_minus + 4.0 * rho_ * s * s));
}

std::complex<double> WrappedCauchy::fourier_coefficient(int n) const {
  return {std::exp(-gamma_ * std::abs(static_cast<double>(n))), 0.0};
}

double WrappedCauchy::cdf(double e) const {
  if (e <= -pi) return 0.0;
  if (e >= pi) return 1.0;
  return std::clamp(0.5 + std::atan(std::tan(0.5 * e) / tanh_half_) / pi, 0.0, 1.0);
}

double WrappedCauchy::quantile(double u) const {
  require_unit_interval(u);
  return 2.0 * std::atan(tanh_half_ * std::tan(pi * (u - 0.5)));
}

double WrappedCauchy::sample(Rng& rng) const { return wrap_angle(quantile(rng.uniform())); }

Provenance WrappedCauchy::describe() const {
  return {{"family", "wrapped_cauchy"}, {"scale_rad", gamma_}, {"rho", rho_}};
}

// ---------------------------------------------------------------------------------------------
// Shift

ShiftedAngleError::ShiftedAngleError(AngleErrorModelPtr base, double offset)
    : base_(std::move(base)), offset_(offset) {
  if (!base_) throw InvalidInput("offset", "needs a model to shift");
  if (!std::isfinite(offset)) throw InvalidInput("offset", "must be finite");
}

double ShiftedAngleError::pdf(double e) const { return base_->pdf(wrap_angle(e - offset_)); }

std::complex<double> ShiftedAngleError::fourier_coefficient(int n) const {
  return std::polar(1.0, static_cast<double>(n) * offset_) * base_->fourier_coefficient(n);
}

double ShiftedAngleError::cdf(double e) const {
  // P(-pi <= wrap(e0 + mu) < e) = G(e - mu) - G(-pi - mu), G the base cdf extended periodically.
  const double w = std::clamp(e, -pi, pi);
  return std::clamp(extended_cdf(*base_, w - offset_) - extended_cdf(*base_, -pi - offset_), 0.0,
                    1.0);
}

double ShiftedAngleError::sample(Rng& rng) const {
  return wrap_angle(base_->sample(rng) + offset_);
}

Provenance ShiftedAngleError::describe() const {
  Provenance j = base_->describe();
  j["offset_rad"] = offset_;
  return j;
}

// ---------------------------------------------------------------------------------------------
// Mixture

MixtureAngleError::MixtureAngleError(std::vector<Component> components)
    : components_(std::move(components)) {
  if (components_.empty()) throw InvalidInput("mixture.components", "needs at least one component");
  double sum = 0.0;
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const std::string field = "mixture.components[" + std::to_string(k) + "]";
    if (!components_[k].model) throw InvalidInput(field, "has no model");
    require_positive_finite(components_[k].weight, field + ".weight");
    sum += components_[k].weight;
  }
  if (!(std::abs(sum - 1.0) <= kWeightSumTolerance))
    throw InvalidInput("mixture.components",
                       "weights must sum to 1, they sum to " + std::to_string(sum));
  double running = 0.0;
  for (auto& c : components_) {
    c.weight /= sum;
    running += c.weight;
    cumulative_.push_back(running);
  }
  cumulative_.back() = 1.0;
}

double MixtureAngleError::pdf(double e) const {
  double sum = 0.0;
  for (const auto& c : components_) sum += c.weight * c.model->pdf(e);
  return sum;
}

std::complex<double> MixtureAngleError::fourier_coefficient(int n) const {
  std::complex<double> sum = 0.0;
  for (const auto& c : components_) sum += c.weight * c.model->fourier_coefficient(n);
  return sum;
}

double MixtureAngleError::cdf(double e) const {
  double sum = 0.0;
  for (const auto& c : components_) sum += c.weight * c.model->cdf(e);
  return std::clamp(sum, 0.0, 1.0);
}

double MixtureAngleError::sample(Rng& rng) const {
  const double u = rng.uniform();
  const auto k = static_cast<std::size_t>(
      std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin());
  return components_[std::min(k, components_.size() - 1)].model->sample(rng);
}

Provenance MixtureAngleError::describe() const {
  Provenance j{{"family", "mixture"}};
  for (const auto& c : components_)
    j["components"].push_back({{"weight", c.weight}, {"model", c.model->describe()}});
  return j;
}

// ---------------------------------------------------------------------------------------------
// Empirical

namespace {
struct CircularSummary {
  double mean = 0.0;
  double one_minus_r = 1.0;  // 1 - R, computed without cancellation
};

CircularSummary circular_summary(const std::vector<double>& samples) {
  CircularSummary s;
  double sx = 0.0, sy = 0.0;
  for (double e : samples) {
    sx += std::cos(e);
    sy += std::sin(e);
  }
  s.mean = std::atan2(sy, sx);
  // R = mean cos(e_j - mean) exactly at the mean direction, so 1 - R = mean 2 sin^2((e_j -
  // mean)/2).
  double sum = 0.0;
  for (double e : samples) {
    const double h = std::sin(0.5 * wrap_angle(e - s.mean));
    sum += 2.0 * h * h;
  }
  s.one_minus_r = sum / static_cast<double>(samples.size());
  return s;
}

double stddev_of(const CircularSummary& s) {
  if (s.one_minus_r >= 1.0) return std::numeric_limits<double>::infinity();
  return std::sqrt(-2.0 * std::log1p(-s.one_minus_r));
}

std::vector<double> checked_samples(std::vector<double> samples) {
  if (samples.empty()) throw InvalidInput("empirical.samples", "needs at least one measured value");
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (!std::isfinite(samples[i]))
      throw InvalidInput("empirical.samples", "value " + std::to_string(i) + " is not finite");
    samples[i] = wrap_angle(samples[i]);
  }
  return samples;
}

/// Widest kernel used: beyond a few radians the estimate is the uniform density anyway.
constexpr double kMaxBandwidth = 10.0;

double resolve_bandwidth(const std::vector<double>& samples, double bandwidth) {
  if (bandwidth > 0.0) {
    require_positive_finite(bandwidth, "empirical.bandwidth");
    return bandwidth;
  }
  if (!std::isfinite(bandwidth)) throw InvalidInput("empirical.bandwidth", "must be finite");
  const double h = EmpiricalAngleError::silverman_bandwidth(samples);
  // Identical values give a resultant length of 1 only up to rounding, so test distinctness
  // directly rather than trusting h > 0.
  const bool all_equal =
      std::all_of(samples.begin(), samples.end(), [&](double s) { return s == samples.front(); });
  if (all_equal || !(h > 0.0))
    throw InvalidInput(
        "empirical.bandwidth",
        "Silverman's rule needs at least two distinct measured values; give a bandwidth");
  return h;
}
}  // namespace

double EmpiricalAngleError::silverman_bandwidth(const std::vector<double>& samples) {
  if (samples.size() < 2) return 0.0;
  const double sigma = stddev_of(circular_summary(samples));
  return std::min(kMaxBandwidth,
                  1.06 * sigma * std::pow(static_cast<double>(samples.size()), -0.2));
}

EmpiricalAngleError::EmpiricalAngleError(std::vector<double> samples, double bandwidth)
    : samples_(checked_samples(std::move(samples))),
      bandwidth_(resolve_bandwidth(samples_, bandwidth)),
      from_rule_(!(bandwidth > 0.0)),
      kernel_(WrappedNormal::standard(bandwidth_)) {
  const CircularSummary s = circular_summary(samples_);
  mean_ = s.mean;
  circular_stddev_ = stddev_of(s);
}

double EmpiricalAngleError::pdf(double e) const {
  double sum = 0.0;
  for (double s : samples_) sum += kernel_.pdf(e - s);
  return sum / static_cast<double>(samples_.size());
}

std::complex<double> EmpiricalAngleError::fourier_coefficient(int n) const {
  const double nn = static_cast<double>(n);
  double re = 0.0, im = 0.0;
  for (double s : samples_) {
    re += std::cos(nn * s);
    im += std::sin(nn * s);
  }
  const double scale =
      std::exp(-0.5 * nn * nn * bandwidth_ * bandwidth_) / static_cast<double>(samples_.size());
  return {re * scale, im * scale};
}

double EmpiricalAngleError::cdf(double e) const {
  const double w = std::clamp(e, -pi, pi);
  double sum = 0.0;
  for (double s : samples_) sum += extended_cdf(kernel_, w - s) - extended_cdf(kernel_, -pi - s);
  return std::clamp(sum / static_cast<double>(samples_.size()), 0.0, 1.0);
}

double EmpiricalAngleError::sample(Rng& rng) const {
  const auto n = samples_.size();
  const auto j = std::min(n - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)));
  return wrap_angle(samples_[j] + bandwidth_ * rng.normal());
}

Provenance EmpiricalAngleError::describe() const {
  double sum = 0.0, sum2 = 0.0;
  for (double s : samples_) {
    sum += s;
    sum2 += s * s;
  }
  return {{"family", "empirical"},
          {"samples", samples_.size()},
          {"bandwidth_rad", bandwidth_},
          {"bandwidth_rule", from_rule_ ? "silverman_circular: 1.06 sigma_c N^(-1/5)" : "given"},
          {"kernel", "wrapped_normal"},
          {"circular_mean_rad", mean_},
          {"circular_stddev_rad", circular_stddev_},
          {"sample_sum_rad", sum},
          {"sample_sum_of_squares_rad2", sum2}};
}

// ---------------------------------------------------------------------------------------------
// Quadrature over an error model

double AngleQuadrature::max_abs() const {
  double m = 0.0;
  for (double e : nodes) m = std::max(m, std::abs(e));
  return m;
}

namespace {

struct Piece {
  double a, b, scale;  // interval in the model's own coordinate, largest smooth panel width
};

void add_pieces(const std::vector<Piece>& pieces, const std::function<double(double)>& pdf,
                double shift, double weight, double max_panel, AngleQuadrature& out) {
  const auto& [x, w] = default_rule();
  std::vector<double> nodes, weights;
  std::vector<int> panel_of, local_of;
  double total = 0.0;
  for (const Piece& piece : pieces) {
    if (!(piece.b > piece.a)) continue;
    const double lo = piece.a + shift, hi = piece.b + shift;
    out.support_bound = std::max(out.support_bound,
                                 lo >= -pi && hi <= pi ? std::max(std::abs(lo), std::abs(hi)) : pi);
    const double panel = std::min(max_panel, piece.scale);
    const double count = std::ceil((piece.b - piece.a) / panel);
    if (count * static_cast<double>(x.size()) +
            static_cast<double>(out.nodes.size() + nodes.size()) >
        static_cast<double>(kMaxAngleQuadratureNodes))
      throw ResourceLimit("angle error quadrature: more than 2^20 nodes (panel width " +
                          std::to_string(panel) +
                          " rad); lower p_max or the band limit, or use fourier.frame: base");
    const auto panels = static_cast<long>(count);
    const double width = (piece.b - piece.a) / count;
    for (long k = 0; k < panels; ++k) {
      const double mid = piece.a + (static_cast<double>(k) + 0.5) * width;
      const double centre = wrap_angle(mid + shift);
      const int index = static_cast<int>(out.panel_centre.size());
      out.panel_centre.push_back(centre);
      out.panel_half_width.push_back(0.5 * width);
      out.straddles.push_back(std::abs(centre) + 0.5 * width > pi);
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double t = mid + 0.5 * width * x[i];
        const double v = 0.5 * width * w[i] * pdf(t);
        if (!(v > 0.0)) continue;
        nodes.push_back(wrap_angle(t + shift));
        weights.push_back(v);
        panel_of.push_back(index);
        local_of.push_back(static_cast<int>(i));
        total += v;
      }
    }
  }
  if (!(total > 0.0))
    throw InvalidInput("angle error quadrature", "the density has no mass on its support");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    out.nodes.push_back(nodes[i]);
    out.weights.push_back(weight * weights[i] / total);
    out.panel.push_back(panel_of[i]);
    out.local.push_back(local_of[i]);
    const double half = out.panel_half_width[static_cast<std::size_t>(panel_of[i])];
    out.density.push_back(weight * weights[i] / total /
                          (half * w[static_cast<std::size_t>(local_of[i])]));
  }
}

std::vector<Piece> gaussian_pieces(double stddev, double cut) {
  const double scale = std::min(3.0 * stddev, pi / 4.0);
  if (cut >= pi) return {{-pi, pi, scale}};
  return {{-cut, cut, scale}};
}

void add_model(const AngleErrorModel& model, double shift, double weight, double max_panel,
               AngleQuadrature& out) {
  if (const auto* mixture = dynamic_cast<const MixtureAngleError*>(&model)) {
    for (const auto& c : mixture->components())
      add_model(*c.model, shift, weight * c.weight, max_panel, out);
    return;
  }
  if (const auto* shifted = dynamic_cast<const ShiftedAngleError*>(&model)) {
    add_model(*shifted->base(), shift + shifted->offset(), weight, max_panel, out);
    return;
  }
  const auto pdf = [&model](double t) { return model.pdf(t); };
  if (const auto* normal = dynamic_cast<const WrappedNormal*>(&model)) {
    add_pieces(gaussian_pieces(normal->stddev(), 9.0 * normal->stddev()), pdf, shift, weight,
               max_panel, out);
  } else if (const auto* vm = dynamic_cast<const VonMises*>(&model)) {
    add_pieces(gaussian_pieces(1.0 / std::sqrt(vm->kappa()), von_mises_cut(vm->kappa())), pdf,
               shift, weight, max_panel, out);
  } else if (const auto* uniform = dynamic_cast<const UniformBacklash*>(&model)) {
    const double h = 0.5 * uniform->width();
    add_pieces({{-h, h, uniform->width()}}, pdf, shift, weight, max_panel, out);
  } else if (const auto* cauchy = dynamic_cast<const WrappedCauchy*>(&model)) {
    // Panels [x_k, 2 x_k] from x_0 = gamma / 4: on each the density varies by a bounded factor.
    std::vector<Piece> pieces;
    double lo = 0.0, hi = std::min(pi, 0.25 * cauchy->scale());
    while (lo < pi) {
      pieces.push_back({lo, hi, hi - lo});
      pieces.push_back({-hi, -lo, hi - lo});
      lo = hi;
      hi = std::min(pi, 2.0 * hi);
    }
    add_pieces(pieces, pdf, shift, weight, max_panel, out);
  } else if (const auto* empirical = dynamic_cast<const EmpiricalAngleError*>(&model)) {
    const double centre = empirical->circular_mean(), h = empirical->bandwidth();
    double lo = 0.0, hi = 0.0;
    for (double s : empirical->samples()) {
      const double d = wrap_angle(s - centre);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    lo -= 9.0 * h;
    hi += 9.0 * h;
    const double scale = std::min(3.0 * h, pi / 4.0);
    const auto shifted_pdf = [&model, centre](double t) { return model.pdf(t + centre); };
    if (hi - lo >= two_pi)
      add_pieces({{-pi, pi, scale}}, pdf, shift, weight, max_panel, out);
    else
      add_pieces({{lo, hi, scale}}, shifted_pdf, shift + centre, weight, max_panel, out);
  } else {
    add_pieces({{-pi, pi, pi / 8.0}}, pdf, shift, weight, max_panel, out);
  }
}

}  // namespace

namespace {
/// Spherical Bessel functions j_0..j_{n_max}(x), x >= 0: upward recurrence from sin x / x where it
/// is stable (n < x), Miller's downward recurrence normalised by j_0 elsewhere.
void spherical_bessel(int n_max, double x, std::vector<double>& j) {
  j.assign(static_cast<std::size_t>(n_max) + 1, 0.0);
  if (x < 1e-8) {
    j[0] = 1.0 - x * x / 6.0;
    if (n_max >= 1) j[1] = x / 3.0;
    return;
  }
  const double j0 = std::sin(x) / x;
  if (x > n_max) {
    j[0] = j0;
    if (n_max >= 1) j[1] = std::sin(x) / (x * x) - std::cos(x) / x;
    for (int n = 1; n < n_max; ++n) j[n + 1] = (2.0 * n + 1.0) / x * j[n] - j[n - 1];
    return;
  }
  const int start = n_max + 30 + static_cast<int>(x);
  double next = 0.0, current = 1e-300;
  for (int n = start; n >= 1; --n) {
    const double previous = (2.0 * n + 1.0) / x * current - next;
    next = current;
    current = previous;
    if (n - 1 <= n_max) j[n - 1] = current;
    if (std::abs(current) > 1e250) {  // rescale to avoid overflow
      next *= 1e-250;
      current *= 1e-250;
      for (double& v : j) v *= 1e-250;
    }
  }
  // Normalise with j_0 (or, where sin x ~ 0, with j_1).
  const double scale =
      std::abs(j0) > 1e-3 ? j0 / j[0] : (std::sin(x) / (x * x) - std::cos(x) / x) / j[1];
  for (double& v : j) v *= scale;
}

/// I_k(kappa) = int_{-1}^{1} e^{i kappa t} l_k(t) dt for the Lagrange basis l_k of the Gauss
/// points, exactly: l_k = w_k sum_{n<N} (n + 1/2) P_n(t_k) P_n (the Gauss rule is exact for
/// l_k P_n), and int e^{i kappa t} P_n = 2 i^n j_n(kappa), so
/// I_k = w_k sum_n (2n + 1) i^n j_n(kappa) P_n(t_k).
std::vector<std::complex<double>> filon_moments(double kappa) {
  const auto& [t, w] = default_rule();
  const int n = static_cast<int>(t.size());
  std::vector<double> j;
  spherical_bessel(n - 1, std::abs(kappa), j);
  std::vector<std::complex<double>> terms(static_cast<std::size_t>(n));
  for (int m = 0; m < n; ++m) {
    // i^m, with j_m(-x) = (-1)^m j_m(x) for negative kappa.
    const double sign = kappa < 0.0 && m % 2 ? -1.0 : 1.0;
    const std::complex<double> im = m % 4 == 0   ? 1.0
                                    : m % 4 == 1 ? std::complex<double>(0, 1)
                                    : m % 4 == 2 ? -1.0
                                                 : std::complex<double>(0, -1);
    terms[static_cast<std::size_t>(m)] =
        (2.0 * m + 1.0) * im * (sign * j[static_cast<std::size_t>(m)]);
  }
  std::vector<std::complex<double>> moments(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double x = t[static_cast<std::size_t>(k)];
    double p0 = 1.0, p1 = x;
    std::complex<double> sum = terms[0] * p0;
    if (n > 1) sum += terms[1] * p1;
    for (int m = 2; m < n; ++m) {
      const double p2 = ((2.0 * m - 1.0) * x * p1 - (m - 1.0) * p0) / m;
      sum += terms[static_cast<std::size_t>(m)] * p2;
      p0 = p1;
      p1 = p2;
    }
    moments[static_cast<std::size_t>(k)] = w[static_cast<std::size_t>(k)] * sum;
  }
  return moments;
}
}  // namespace

std::vector<std::complex<double>> oscillatory_weights(const AngleQuadrature& rule, double omega) {
  std::vector<std::complex<double>> out(rule.nodes.size());
  if (omega == 0.0) {
    for (std::size_t q = 0; q < out.size(); ++q) out[q] = rule.weights[q];
    return out;
  }
  if (rule.panel.size() != rule.nodes.size()) {  // no panel structure: plain phases
    for (std::size_t q = 0; q < out.size(); ++q)
      out[q] = rule.weights[q] * std::polar(1.0, omega * rule.nodes[q]);
    return out;
  }
  // Panels of one width share their moments.
  std::vector<std::pair<double, std::vector<std::complex<double>>>> cache;
  auto moments_for = [&](double half) -> const std::vector<std::complex<double>>& {
    for (const auto& [h, m] : cache)
      if (h == half) return m;
    cache.emplace_back(half, filon_moments(omega * half));
    return cache.back().second;
  };
  for (std::size_t q = 0; q < out.size(); ++q) {
    const auto p = static_cast<std::size_t>(rule.panel[q]);
    const double half = rule.panel_half_width[p];
    const auto k = static_cast<std::size_t>(rule.local[q]);
    // Panels that straddle +-pi (the wrapped angle jumps inside) keep the plain phases.
    if (rule.straddles[p]) {
      out[q] = rule.weights[q] * std::polar(1.0, omega * rule.nodes[q]);
      continue;
    }
    out[q] = rule.density[q] * half * std::polar(1.0, omega * rule.panel_centre[p]) *
             moments_for(half)[k];
  }
  return out;
}

AngleQuadrature angle_error_quadrature(const AngleErrorModel& model, double max_panel) {
  if (!std::isfinite(max_panel) || !(max_panel > 0.0))
    throw InvalidInput("angle error quadrature", "max_panel must be finite and > 0");
  AngleQuadrature q;
  add_model(model, 0.0, 1.0, max_panel, q);
  return q;
}

}  // namespace kinerr
