#include "kinerr/se2/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include <Eigen/QR>

#include "kinerr/core/bessel.hpp"
#include "core/i_power.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"
#include "kinerr/se2/factorize.hpp"

namespace kinerr {

namespace {

using detail::i_power;

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

// Gauss-Legendre order of the panels near p = 0 and the largest phase kappa = omega h (h the
// panel half-width) for which 16 nodes integrate e^{i omega p} to ~1e-13.
constexpr int kPanelOrder = 16;
constexpr double kPanelPhase = 10.0;
// Erfc split between the Gauss part and the trapezoid part: chi(p) = erfc((p - 6.2 d)/d)/2 is
// 1 - 1e-18 at p = 0 and 1e-18 at p = 12.4 d; the trapezoid then needs a step 2 pi/(omega +
// 12.2/d) for aliasing below 1e-16.
constexpr double kSplitReach = 6.2;
constexpr double kAliasMargin = 12.2;

}  // namespace

// ---------------------------------------------------------------------------------------------
double RadialWindow::operator()(double q) const {
  switch (kind) {
    case WindowKind::none:
      return q <= 1.0 ? 1.0 : 0.0;
    case WindowKind::hann:
      return q <= 1.0 ? 0.5 * (1.0 + std::cos(pi * q)) : 0.0;
    case WindowKind::exponential:
      return std::exp(-alpha * std::pow(q, order));
    case WindowKind::erfc:
      return 0.5 * std::erfc((q - centre) / width);
  }
  return 0.0;
}

double RadialWindow::support() const {
  switch (kind) {
    case WindowKind::none:
    case WindowKind::hann:
      return 1.0;
    case WindowKind::exponential:
      return std::pow(41.5 / alpha, 1.0 / order);  // e^-41.5 ~ 1e-18
    case WindowKind::erfc:
      return centre + 6.2 * width;  // erfc(6.2)/2 ~ 1e-18
  }
  return 1.0;
}

std::string RadialWindow::name() const {
  switch (kind) {
    case WindowKind::none:
      return "none";
    case WindowKind::hann:
      return "hann";
    case WindowKind::exponential:
      return "exponential";
    case WindowKind::erfc:
      return "erfc";
  }
  return "none";
}

Provenance RadialWindow::describe() const {
  Provenance j{{"kind", name()}};
  if (kind == WindowKind::exponential) {
    j["alpha"] = alpha;
    j["order"] = order;
    j["formula"] = "exp(-alpha q^order), q = p/p_max";
  } else if (kind == WindowKind::erfc) {
    j["centre"] = centre;
    j["width"] = width;
    j["formula"] = "erfc((q - centre)/width)/2, q = p/p_max";
  } else if (kind == WindowKind::hann) {
    j["formula"] = "(1 + cos(pi q))/2, q = p/p_max <= 1";
  }
  return j;
}

void RadialWindow::validate() const {
  if (kind == WindowKind::exponential) {
    if (!(alpha > 0.0 && alpha <= 745.0))
      throw InvalidInput("window.alpha", "must lie in (0, 745]");
    if (!(order >= 1.0 && order <= 64.0)) throw InvalidInput("window.order", "must lie in [1, 64]");
  }
  if (kind == WindowKind::erfc) {
    if (!(centre > 0.0 && centre < 1.0)) throw InvalidInput("window.centre", "must lie in (0, 1)");
    if (!(width > 0.0 && width < 1.0)) throw InvalidInput("window.width", "must lie in (0, 1)");
  }
}

RadialWindow RadialWindow::named(const std::string& name) {
  RadialWindow w;
  if (name == "none")
    w.kind = WindowKind::none;
  else if (name == "hann")
    w.kind = WindowKind::hann;
  else if (name == "exponential")
    w.kind = WindowKind::exponential;
  else if (name == "erfc")
    w.kind = WindowKind::erfc;
  else
    throw InvalidInput("window",
                       "unknown window '" + name + "' (expected none, hann, exponential, erfc)");
  return w;
}

RadialQuadrature apply_window(const RadialQuadrature& quadrature, const RadialWindow& window) {
  window.validate();
  quadrature.validate();
  RadialQuadrature out = quadrature;
  double p_max = quadrature.pmax();
  if (quadrature.parameters.is_object() && quadrature.parameters.contains("p_max"))
    p_max = quadrature.parameters["p_max"].get<double>();
  if (!(p_max > 0.0)) throw InvalidInput("p_grid", "a window needs p_max > 0");
  for (std::size_t k = 0; k < out.size(); ++k) out.weights[k] *= window(out.nodes[k] / p_max);
  out.rule = quadrature.rule + "+" + window.name();
  out.parameters["window"] = window.describe();
  return out;
}

RadialQuadrature hybrid_quadrature(double p_max, double support_radius, double max_radius,
                                   const RadialWindow& window) {
  window.validate();
  if (!std::isfinite(p_max) || !(p_max > 0.0))
    throw InvalidInput("p_max", "must be finite and > 0");
  if (!std::isfinite(support_radius) || !(support_radius > 0.0))
    throw InvalidInput("support_radius", "must be finite and > 0");
  if (!std::isfinite(max_radius) || !(max_radius > 0.0))
    throw InvalidInput("max_radius", "must be finite and > 0");
  const double omega = support_radius + max_radius;  // fastest oscillation of the integrand in p
  const double p_end = p_max * window.support();
  // Split width: balance the Gauss part (12.4 d long, omega/(2 kappa) ... per unit) against the
  // trapezoid's alias margin; d = 2 kappa / omega ... chosen by minimising the node count.
  const double gauss_density = omega / (2.0 * kPanelPhase) * kPanelOrder;  // nodes per unit p
  double best = std::numeric_limits<double>::infinity(), delta = 1.0;
  for (double d = 0.25; d <= 64.0; d *= 1.1892) {
    const double step = 2 * pi / (omega + kAliasMargin / d);
    const double count = 2 * kSplitReach * d * gauss_density + std::max(0.0, p_end - 0.0) / step;
    if (count < best) {
      best = count;
      delta = d;
    }
  }
  RadialQuadrature q;
  q.rule = "hybrid";
  std::vector<double> gx, gw;
  gauss_legendre_rule(kPanelOrder, gx, gw);
  auto add_gauss = [&](double lo, double hi, auto&& weight_of) {
    const int panels =
        std::max(1, static_cast<int>(std::ceil((hi - lo) * omega / (2.0 * kPanelPhase))));
    const double width = (hi - lo) / panels;
    for (int panel = 0; panel < panels; ++panel)
      for (std::size_t i = 0; i < gx.size(); ++i) {
        const double p = lo + (panel + 0.5 + 0.5 * gx[i]) * width;
        const double w = 0.5 * width * gw[i] * p * weight_of(p);
        if (w != 0.0) {
          q.nodes.push_back(p);
          q.weights.push_back(w);
        }
      }
  };
  const double split_end = 2 * kSplitReach * delta;
  double step = 0.0;
  if (p_end <= split_end || window.kind == WindowKind::none) {
    // Short rules, and the hard cut-off (whose jump the trapezoid would not resolve): Gauss
    // panels all the way.
    add_gauss(0.0,
              std::min(p_end, p_max * (window.kind == WindowKind::none ? 1.0 : window.support())),
              [&](double p) { return window(p / p_max); });
  } else {
    const double centre = kSplitReach * delta;
    auto chi = [&](double p) { return 0.5 * std::erfc((p - centre) / delta); };
    add_gauss(0.0, split_end, [&](double p) { return chi(p) * window(p / p_max); });
    step = 2 * pi / (omega + kAliasMargin / delta);
    for (long k = 1;; ++k) {
      const double p = static_cast<double>(k) * step;
      if (p > p_end) break;
      const double w = step * p * (1.0 - chi(p)) * window(p / p_max);
      if (w > 1e-300) {
        q.nodes.push_back(p);
        q.weights.push_back(w);
      }
    }
  }
  q.parameters = {{"rule", "hybrid"},
                  {"p_max", p_max},
                  {"window", window.describe()},
                  {"support_radius", support_radius},
                  {"max_radius", max_radius},
                  {"split_width", delta},
                  {"trapezoid_step", step},
                  {"nodes", q.nodes.size()}};
  q.validate();
  return q;
}

// ---------------------------------------------------------------------------------------------
namespace {

/// Q_{m-1/2}(z) for m = 0..band at z = 1 + zm1 (zm1 > 0 given without cancellation): K and E of
/// parameter k^2 = 2/(z+1) by the arithmetic-geometric mean, Q_{-1/2} = k K, Q_{1/2} = z k K -
/// (2/k) E, then the degree recurrence (m + 1/2) Q_{m+1/2} = 2 m z Q_{m-1/2} - (m - 1/2) Q_{m-3/2}:
/// forward where it loses at most 1e3 (2 band acosh z < 7), else Miller's backward recurrence
/// normalised by Q_{-1/2} (Q is the recessive solution for z > 1).
void toroidal_q(int band, double zm1, double* out) {
  zm1 = std::max(zm1, 1e-300);
  const double z = 1.0 + zm1;
  const double k2 = 2.0 / (z + 1.0), kp = std::sqrt(zm1 / (z + 1.0));
  double a = 1.0, g = kp, c = std::sqrt(k2), power = 0.5, sum = power * c * c;
  for (int i = 0; i < 60 && std::abs(a - g) > 1e-16 * a; ++i) {
    const double an = 0.5 * (a + g);
    c = 0.5 * (a - g);
    g = std::sqrt(a * g);
    a = an;
    power *= 2.0;
    sum += power * c * c;
  }
  const double K = pi / (2.0 * a), E = K * (1.0 - sum);
  const double k = std::sqrt(k2);
  const double q0 = k * K;
  out[0] = q0;
  if (band == 0) return;
  const double acosh_z = std::log1p(zm1 + std::sqrt(zm1 * (z + 1.0)));
  if (2.0 * band * acosh_z < 7.0) {
    out[1] = z * k * K - (2.0 / k) * E;
    for (int m = 1; m < band; ++m)
      out[m + 1] = (2.0 * m * z * out[m] - (m - 0.5) * out[m - 1]) / (m + 0.5);
    return;
  }
  const int start = band + 8 + static_cast<int>(std::ceil(40.0 / acosh_z));
  static const std::vector<double> reciprocal = [] {
    std::vector<double> t(4096);
    for (std::size_t m = 1; m < t.size(); ++m) t[m] = 1.0 / (static_cast<double>(m) - 0.5);
    return t;
  }();
  double above = 0.0, current = 1e-300;  // Q_{start+1/2}, Q_{start-1/2}
  for (int m = start; m >= 1; --m) {
    const double inverse = static_cast<std::size_t>(m) < reciprocal.size()
                               ? reciprocal[static_cast<std::size_t>(m)]
                               : 1.0 / (m - 0.5);
    const double below = (2.0 * m * z * current - (m + 0.5) * above) * inverse;  // Q_{m-3/2}
    above = current;
    current = below;
    if (m - 1 <= band) out[m - 1] = current;
    if (std::abs(current) > 1e250) {
      current *= 1e-250;
      above *= 1e-250;
      for (int j = m - 1; j <= band; ++j) out[j] *= 1e-250;
    }
  }
  const double scale = q0 / out[0];
  for (int m = 0; m <= band; ++m) out[m] *= scale;
}

double row_sign(int n) { return (n >= 0 && n % 2 != 0) ? -1.0 : 1.0; }  // J_{-n} = (-1)^n J_n

double integer_power(double x, int k) {
  double result = 1.0;
  for (; k > 0; --k) result *= x;
  return result;
}

// The fold-term fit samples p in [p_fit, (1 + kFitSpan) p_fit], p_fit = kFitStart p_max at
// least: far enough out that the leading singular transforms dominate (the fitted coefficients
// changed by < 10 % of the remaining error between p_fit = 3 and 20 p_max on the paper's arm).
constexpr double kFitStart = 4.0;
constexpr double kFitSpan = 0.25;

// Largest band limit whose toroidal functions fit the stack buffers below.
constexpr int kMaxToroidalBand = kMaxBandLimit;

}  // namespace

namespace {

/// J_{k+1/2}(x) for k = 0..count-1 (x > 0) from the spherical Bessel functions, J_{k+1/2}(x) =
/// sqrt(2x/pi) j_k(x): the upward recurrence j_{k+1} = (2k+1)/x j_k - j_{k-1} from j_0 = sin x/x,
/// j_1 = sin x/x^2 - cos x/x where it is stable (k < x), Miller's downward recurrence normalised by
/// sum_k (2k+1) j_k^2 = 1 for the orders above x.
void bessel_j_half_orders(int count, double x, double* out) {
  const double scale = std::sqrt(2.0 * x / pi);
  const int upward = std::min(count, static_cast<int>(std::floor(x)) + 1);
  double previous = std::sin(x) / x, current = std::sin(x) / (x * x) - std::cos(x) / x;
  for (int k = 0; k < upward; ++k) {
    if (k == 0)
      out[0] = previous * scale;
    else if (k == 1)
      out[1] = current * scale;
    else {
      const double next = (2.0 * (k - 1) + 1.0) / x * current - previous;
      previous = current;
      current = next;
      out[k] = current * scale;
    }
  }
  if (upward >= count) return;
  const int start =
      count + 20 + static_cast<int>(std::ceil(2.0 * std::sqrt(static_cast<double>(count) + x)));
  std::vector<double> j(static_cast<std::size_t>(start) + 2, 0.0);
  j[static_cast<std::size_t>(start)] = 1.0;
  double norm = 0.0;
  for (int k = start; k >= 1; --k) {
    j[static_cast<std::size_t>(k - 1)] =
        (2.0 * k + 1.0) / x * j[static_cast<std::size_t>(k)] - j[static_cast<std::size_t>(k + 1)];
    if (std::abs(j[static_cast<std::size_t>(k - 1)]) > 1e140)  // squares summed below
      for (int i = k - 1; i <= start; ++i) j[static_cast<std::size_t>(i)] *= 1e-140;
  }
  for (int k = 0; k <= start; ++k)
    norm += (2.0 * k + 1.0) * j[static_cast<std::size_t>(k)] * j[static_cast<std::size_t>(k)];
  const double factor = scale / std::sqrt(norm);
  for (int k = upward; k < count; ++k) out[k] = j[static_cast<std::size_t>(k)] * factor;
}

bool integral(double mu) { return mu == std::floor(mu); }

/// (1 - rho^2)^mu for the Sonine terms: exact integer powers, pow for half-integers.
double sonine_power(double one_minus_rho2, double mu) {
  return integral(mu) ? integer_power(one_minus_rho2, static_cast<int>(mu))
                      : std::pow(one_minus_rho2, mu);
}

/// T_m(p) of `term` for m = 0..band into out[0..band].
void term_transforms(const SingularTerm& term, int band, double p, double* out,
                     std::vector<double>& scratch) {
  if (term.kind == SingularTerm::Kind::logarithmic) {
    if (!(p > 0.0)) {
      for (int m = 0; m <= band; ++m) out[m] = 0.0;
      return;
    }
    scratch.resize(static_cast<std::size_t>(band) + 1);
    bessel_j_orders(band, p * term.radius, scratch);
    for (int m = 0; m <= band; ++m) out[m] = scratch[static_cast<std::size_t>(m)] / p;
    return;
  }
  const double mu = term.exponent;
  const double factor = std::pow(2.0, mu) * std::tgamma(mu + 1.0) * term.radius * term.radius;
  const double x = p * term.radius;
  if (x == 0.0) {
    for (int m = 0; m <= band; ++m)
      out[m] = m == 0 ? factor / (std::pow(2.0, mu + 1.0) * std::tgamma(mu + 2.0)) : 0.0;
    return;
  }
  // J_{m + mu + 1}(x) / x^(mu + 1): integer orders m + mu + 1, or half-integer k + 1/2 with
  // k = m + mu + 1/2.
  const double power =
      integral(mu) ? integer_power(x, static_cast<int>(mu) + 1) : std::pow(x, mu + 1.0);
  if (integral(mu)) {
    const int shift = static_cast<int>(mu) + 1;
    scratch.resize(static_cast<std::size_t>(band + shift) + 1);
    bessel_j_orders(band + shift, x, scratch);
    for (int m = 0; m <= band; ++m)
      out[m] = factor * scratch[static_cast<std::size_t>(m + shift)] / power;
  } else {
    const int shift = static_cast<int>(std::lround(mu + 0.5));  // k = m + shift
    scratch.resize(static_cast<std::size_t>(band + shift) + 1);
    bessel_j_half_orders(band + shift + 1, x, scratch.data());
    for (int m = 0; m <= band; ++m)
      out[m] = factor * scratch[static_cast<std::size_t>(m + shift)] / power;
  }
}

}  // namespace

double SingularTerm::transform(int m, double p) const {
  std::vector<double> out(static_cast<std::size_t>(m) + 1), scratch;
  term_transforms(*this, m, p, out.data(), scratch);
  return out[static_cast<std::size_t>(m)];
}

double SingularTerm::radial(int m, double r) const {
  if (kind == Kind::sonine) {
    if (!(r < radius)) return 0.0;
    const double rho = r / radius;
    return integer_power(rho, m) * sonine_power(1.0 - rho * rho, exponent);
  }
  if (r <= 0.0) return m == 0 ? 1.0 / radius : 0.0;
  if (m > kMaxToroidalBand) throw InvalidInput("band_limit", "too large for the logarithmic term");
  double q[kMaxToroidalBand + 1];
  toroidal_q(m, (r - radius) * (r - radius) / (2.0 * r * radius), q);
  return q[m] / (pi * std::sqrt(r * radius));
}

Provenance SingularTerm::describe() const {
  Provenance j{{"kind", kind == Kind::sonine ? "sonine" : "logarithmic"},
                   {"radius", radius},
                   {"origin", origin}};
  if (kind == Kind::sonine) j["exponent"] = exponent;
  double largest = 0.0;
  for (const auto& c : coefficients) largest = std::max(largest, std::abs(c));
  j["largest_coefficient"] = largest;
  return j;
}

Eigen::MatrixXcd SingularExpansion::transform_row(const RadialQuadrature& quadrature) const {
  const int band = band_limit;
  Eigen::MatrixXcd row =
      Eigen::MatrixXcd::Zero(static_cast<Eigen::Index>(quadrature.size()), 2 * band + 1);
  if (terms.empty()) return row;
  std::vector<double> values(static_cast<std::size_t>(band) + 1), scratch;
  for (const SingularTerm& term : terms)
    for (std::size_t k = 0; k < quadrature.size(); ++k) {
      term_transforms(term, band, quadrature.nodes[k], values.data(), scratch);
      for (int n = -band; n <= band; ++n) {
        const int m = std::abs(n);
        const cd c = n >= 0 ? term.coefficients[static_cast<std::size_t>(n)]
                            : std::conj(term.coefficients[static_cast<std::size_t>(m)]);
        row(static_cast<Eigen::Index>(k), n + band) +=
            i_power(n) * row_sign(n) * c * values[static_cast<std::size_t>(m)];
      }
    }
  return row;
}

void SingularExpansion::add_radial(double r, cd* b) const {
  double q[kMaxToroidalBand + 1];
  for (const SingularTerm& term : terms) {
    if (term.kind == SingularTerm::Kind::sonine) {
      if (!(r < term.radius)) continue;
      const double rho = r / term.radius;
      double power = sonine_power(1.0 - rho * rho, term.exponent);
      for (int n = 0; n <= band_limit; ++n) {
        b[n] += term.coefficients[static_cast<std::size_t>(n)] * power;
        power *= rho;
      }
    } else if (r <= 0.0) {
      b[0] += term.coefficients[0] / term.radius;
    } else {
      toroidal_q(band_limit, (r - term.radius) * (r - term.radius) / (2.0 * r * term.radius), q);
      const double scale = 1.0 / (pi * std::sqrt(r * term.radius));
      for (int n = 0; n <= band_limit; ++n)
        b[n] += term.coefficients[static_cast<std::size_t>(n)] *
                (q[static_cast<std::size_t>(n)] * scale);
    }
  }
}

double SingularExpansion::value(double r, double phi) const {
  std::vector<cd> b(static_cast<std::size_t>(band_limit) + 1, 0.0);
  add_radial(r, b.data());
  double sum = b[0].real();
  cd phase = 1.0;
  const cd step = std::polar(1.0, -phi);
  for (int n = 1; n <= band_limit; ++n) {
    phase *= step;
    sum += 2.0 * (b[static_cast<std::size_t>(n)] * phase).real();
  }
  return sum / (2 * pi);
}

Provenance SingularExpansion::describe() const {
  Provenance j{{"terms", Provenance::array()}};
  for (const auto& t : terms) j["terms"].push_back(t.describe());
  if (!note.empty()) j["note"] = note;
  return j;
}

SingularExpansion boundary_expansion(const CanonicalChain& chain, int band_limit) {
  SingularExpansion expansion;
  expansion.band_limit = band_limit;
  const std::size_t k = chain.position_joints();
  if (k < 2) {
    expansion.note =
        "no boundary term: it needs at least two random joints that move the end point";
    return expansion;
  }
  for (std::size_t j = 0; j < k; ++j)
    if (!(chain.joints[j].length > 0.0)) {
      expansion.note = "no boundary term: a zero canonical length joins two random joints";
      return expansion;
    }
  double radius = 0.0, product = 1.0, stretched = 1.0;
  for (std::size_t j = 0; j < k; ++j) {
    radius += chain.joints[j].length;
    product *= chain.joints[j].length;
    if (j > 0) stretched *= chain.joints[j].model->pdf(-chain.joints[j].nominal);
  }
  const double m = static_cast<double>(k - 1);
  const double mu = 0.5 * (m - 2.0);
  // Near full stretch r = R - alpha^T H alpha with det H = prod l / (R 2^(K-1)) (matrix
  // determinant lemma on diag(l) - l l^T / R), so the density of t = R - r is
  // (m/2) V_m t^(m/2 - 1) / sqrt(det H) times the joint density at the stretched pose.
  const double volume = std::pow(pi, 0.5 * m) / std::tgamma(0.5 * m + 1.0);
  const double det_h = product / (radius * std::pow(2.0, m));
  const double scale =
      stretched * 0.5 * m * volume * std::pow(0.5 * radius, mu) / (radius * std::sqrt(det_h));
  SingularTerm term;
  term.kind = SingularTerm::Kind::sonine;
  term.radius = radius;
  term.exponent = mu;
  term.origin = "workspace boundary, leading term (closed form)";
  const auto& first = chain.joints[0];
  for (int n = 0; n <= band_limit; ++n)
    term.coefficients.push_back(scale * first.model->fourier_coefficient(n) *
                                std::polar(1.0, n * first.nominal));
  expansion.terms.push_back(std::move(term));
  return expansion;
}

std::vector<double> fold_radii(const CanonicalChain& chain) {
  if (chain.position_joints() != 3) return {};
  const double l1 = chain.joints[0].length, l2 = chain.joints[1].length,
               l3 = chain.joints[2].length;
  const double a = std::abs(l1 - l2), b = l1 + l2, reach = l1 + l2 + l3;
  std::vector<double> radii;
  for (double r : {std::abs(b - l3), l3 + a, std::abs(l3 - a)}) {
    if (!(r > 1e-9 * reach && r < reach * (1 - 1e-9))) continue;
    if (std::none_of(radii.begin(), radii.end(),
                     [&](double s) { return std::abs(s - r) < 1e-9 * reach; }))
      radii.push_back(r);
  }
  std::sort(radii.begin(), radii.end());
  return radii;
}

void fit_fold_terms(const CanonicalChain& chain, SingularExpansion& expansion, double p_fit) {
  if (chain.position_joints() != 3 || !(p_fit > 0.0)) return;
  const int band = expansion.band_limit;
  const double reach = chain.reach();
  // Basis: what is added (subtract = true) and one weaker order at each radius (fit only).
  struct Candidate {
    SingularTerm term;
    bool subtract;
  };
  std::vector<Candidate> basis;
  auto candidate = [&](SingularTerm::Kind kind, double radius, double exponent, bool subtract,
                       const char* origin) {
    SingularTerm t;
    t.kind = kind;
    t.radius = radius;
    t.exponent = exponent;
    t.origin = origin;
    t.coefficients.assign(static_cast<std::size_t>(band) + 1, 0.0);
    basis.push_back({t, subtract});
  };
  candidate(SingularTerm::Kind::sonine, reach, 1.0, true,
            "workspace boundary, second order (fitted)");
  candidate(SingularTerm::Kind::sonine, reach, 2.0, false, "");
  for (double rho : fold_radii(chain)) {
    candidate(SingularTerm::Kind::logarithmic, rho, 0.0, true, "fold circle, logarithmic (fitted)");
    candidate(SingularTerm::Kind::sonine, rho, 0.0, true, "fold circle, jump (fitted)");
    candidate(SingularTerm::Kind::sonine, rho, 1.0, false, "");
  }
  // Samples: the row oscillates at most like e^{i p R}; two samples per half period.
  RadialQuadrature samples;
  samples.rule = "fit";
  const double step = pi / (2.0 * reach);
  for (double p = p_fit; p <= (1.0 + kFitSpan) * p_fit; p += step) {
    samples.nodes.push_back(p);
    samples.weights.push_back(1.0);
  }
  SE2Chain local;
  for (const auto& joint : chain.joints) {
    SE2Link link;
    link.length = joint.length;
    link.nominal_angle = joint.nominal;
    link.joint_error = joint.model;
    local.links.push_back(link);
  }
  SE2SpectrumPlan plan(band, samples);
  plan.set_threads(1);
  Eigen::MatrixXcd row = plan.position_row(factorize(local)) - expansion.transform_row(samples);
  const auto count = static_cast<Eigen::Index>(samples.size());
  const auto width = static_cast<Eigen::Index>(basis.size());
  // Basis transforms for every order at once: one Bessel sweep per sample and basis radius.
  std::vector<Eigen::MatrixXd> a(static_cast<std::size_t>(band) + 1, Eigen::MatrixXd(count, width));
  std::vector<double> values(static_cast<std::size_t>(band) + 1), scratch;
  for (Eigen::Index t = 0; t < width; ++t)
    for (Eigen::Index k = 0; k < count; ++k) {
      term_transforms(basis[static_cast<std::size_t>(t)].term, band,
                      samples.nodes[static_cast<std::size_t>(k)], values.data(), scratch);
      for (int n = 0; n <= band; ++n)
        a[static_cast<std::size_t>(n)](k, t) = values[static_cast<std::size_t>(n)];
    }
  for (int n = 0; n <= band; ++n) {
    Eigen::MatrixXd& an = a[static_cast<std::size_t>(n)];
    Eigen::VectorXd norms(width);
    for (Eigen::Index t = 0; t < width; ++t) {
      norms(t) = std::max(an.col(t).norm(), 1e-300);
      an.col(t) /= norms(t);
    }
    const cd unit = i_power(n) * row_sign(n);
    Eigen::MatrixXd y(count, 2);
    for (Eigen::Index k = 0; k < count; ++k) {
      const cd v = row(k, n + band) / unit;
      y(k, 0) = v.real();
      y(k, 1) = v.imag();
    }
    const Eigen::MatrixXd x = an.colPivHouseholderQr().solve(y);
    for (Eigen::Index t = 0; t < width; ++t)
      basis[static_cast<std::size_t>(t)].term.coefficients[static_cast<std::size_t>(n)] =
          cd(x(t, 0), x(t, 1)) / norms(t);
  }
  for (auto& c : basis)
    if (c.subtract) expansion.terms.push_back(std::move(c.term));
}

// ---------------------------------------------------------------------------------------------
void AccuracyOptions::validate() const {
  if (band_limit < 0 || band_limit > kMaxBandLimit)
    throw InvalidInput("band_limit", "must lie in [0, " + std::to_string(kMaxBandLimit) + "]");
  if (!std::isfinite(p_max) || !(p_max > 0.0))
    throw InvalidInput("p_max", "must be finite and > 0");
  if (!(synthesis_tolerance >= 1e-15 && synthesis_tolerance <= 1e-3))
    throw InvalidInput("synthesis_tolerance", "must lie in [1e-15, 1e-3]");
  if (threads < 0) throw InvalidInput("threads", "must be >= 0");
  window.validate();
}

Provenance AccuracyOptions::describe() const {
  return {{"band_limit", band_limit},       {"p_max", p_max},
          {"window", window.describe()},    {"boundary_correction", boundary_correction},
          {"clamp_support", clamp_support}, {"synthesis_tolerance", synthesis_tolerance}};
}

namespace {

constexpr int kChebyshevPoints = 16;  // Lobatto points per radial panel

/// a_c(r), c = 0..columns-1, as piecewise Chebyshev interpolants on Lobatto points.
class ChebyshevTable {
 public:
  struct Panel {
    double lo = 0.0, hi = 0.0;
    std::vector<cd> values;  // [point * columns + c], points x_j = mid + half cos(pi j/(q-1))
  };

  template <class Eval>
  void build(double r_lo, double r_hi, std::size_t columns, double relative_tolerance,
             int initial_panels, double min_width, const Eval& evaluate) {
    columns_ = columns;
    std::vector<Panel> pending;
    for (int i = 0; i < initial_panels; ++i)
      pending.push_back(make_panel(r_lo + (r_hi - r_lo) * i / initial_panels,
                                   r_lo + (r_hi - r_lo) * (i + 1) / initial_panels, evaluate));
    double scale = 0.0;
    for (const auto& p : pending)
      for (const cd& v : p.values) scale = std::max(scale, std::abs(v));
    const double tolerance = relative_tolerance * std::max(scale, 1e-300);
    panels_.clear();
    while (!pending.empty()) {
      Panel p = std::move(pending.back());
      pending.pop_back();
      if (tail(p) <= tolerance || (p.hi - p.lo) <= min_width) {
        panels_.push_back(std::move(p));
        continue;
      }
      const double mid = 0.5 * (p.lo + p.hi);
      pending.push_back(make_panel(mid, p.hi, evaluate));
      pending.push_back(make_panel(p.lo, mid, evaluate));
    }
    std::sort(panels_.begin(), panels_.end(),
              [](const Panel& a, const Panel& b) { return a.lo < b.lo; });
    edges_.clear();
    for (const auto& p : panels_) edges_.push_back(p.lo);
    edges_.push_back(panels_.back().hi);
  }

  /// Interpolated values into out[0..columns); r must lie in [edges.front(), edges.back()].
  void evaluate(double r, cd* out) const {
    auto it = std::upper_bound(edges_.begin(), edges_.end(), r);
    std::size_t index =
        it == edges_.begin() ? 0 : static_cast<std::size_t>(it - edges_.begin()) - 1;
    index = std::min(index, panels_.size() - 1);
    const Panel& p = panels_[index];
    const double mid = 0.5 * (p.lo + p.hi), half = 0.5 * (p.hi - p.lo);
    const double x = (r - mid) / half;
    double lambda[kChebyshevPoints];
    double total = 0.0;
    for (int j = 0; j < kChebyshevPoints; ++j) {
      const double d = x - node(j);
      if (d == 0.0) {
        std::copy(p.values.begin() + static_cast<long>(j * columns_),
                  p.values.begin() + static_cast<long>((j + 1) * columns_), out);
        return;
      }
      double w = (j % 2 == 0) ? 1.0 : -1.0;
      if (j == 0 || j == kChebyshevPoints - 1) w *= 0.5;
      lambda[j] = w / d;
      total += lambda[j];
    }
    for (std::size_t c = 0; c < columns_; ++c) out[c] = 0.0;
    for (int j = 0; j < kChebyshevPoints; ++j) {
      const double w = lambda[j] / total;
      const cd* row = p.values.data() + static_cast<std::size_t>(j) * columns_;
      for (std::size_t c = 0; c < columns_; ++c) out[c] += w * row[c];
    }
  }

  const std::vector<double>& edges() const { return edges_; }
  std::size_t points() const { return panels_.size() * kChebyshevPoints; }

  static double node(int j) { return std::cos(pi * j / (kChebyshevPoints - 1)); }

 private:
  template <class Eval>
  Panel make_panel(double lo, double hi, const Eval& evaluate) const {
    Panel p;
    p.lo = lo;
    p.hi = hi;
    p.values.resize(kChebyshevPoints * columns_);
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    for (int j = 0; j < kChebyshevPoints; ++j)
      evaluate(mid + half * node(j), p.values.data() + static_cast<std::size_t>(j) * columns_);
    return p;
  }
  /// Largest |c_{q-1}| + |c_{q-2}| over the columns (Chebyshev coefficients by DCT-I).
  double tail(const Panel& p) const {
    const int q = kChebyshevPoints, last = q - 1;
    double worst = 0.0;
    for (std::size_t c = 0; c < columns_; ++c) {
      double t = 0.0;
      for (int k = last - 1; k <= last; ++k) {
        cd sum = 0.0;
        for (int j = 0; j <= last; ++j) {
          const double w = (j == 0 || j == last) ? 0.5 : 1.0;
          sum += w * p.values[static_cast<std::size_t>(j) * columns_ + c] *
                 std::cos(pi * j * k / last);
        }
        sum *= (k == last ? 1.0 : 2.0) / last;
        t += std::abs(sum);
      }
      worst = std::max(worst, t);
    }
    return worst;
  }
  std::size_t columns_ = 0;
  std::vector<Panel> panels_;
  std::vector<double> edges_;
};

}  // namespace

namespace {
/// p_fit for fit_fold_terms(): kFitStart p_max, and far enough that p rho >> M at the smallest
/// singular radius and p R >> 1 (at least 2000 / R).
double fit_start(const CanonicalChain& chain, const AccuracyOptions& options) {
  double smallest = chain.reach();
  for (double rho : fold_radii(chain)) smallest = std::min(smallest, rho);
  return std::max({kFitStart * options.p_max, 2000.0 / chain.reach(),
                   40.0 * (options.band_limit + 4) / smallest});
}
}  // namespace

struct SE2AccuratePosition::Impl {
  AccuracyOptions options;
  bool canonical = false;
  SE2 to_local;  // world -> canonical frame (or identity)
  SingularExpansion singular;
  double support = std::numeric_limits<double>::infinity();  // density is 0 beyond (canonical)
  double table_radius = 0.0;
  RadialQuadrature quadrature;
  Eigen::MatrixXcd weights;  // W(k, n) = mu_k i^-n (-1)^n row(k, n): a_n(r) = sum_k W J_n(p_k r)
  ChebyshevTable table;
  Provenance description;

  void direct(double r, cd* out) const {
    const int band = options.band_limit;
    const auto nodes = static_cast<std::size_t>(weights.rows());
    std::vector<double> arguments(nodes);
    for (std::size_t k = 0; k < nodes; ++k) arguments[k] = quadrature.nodes[k] * r;
    const BesselTable bessel(band, arguments);
    for (int n = 0; n <= band; ++n) out[n] = 0.0;
    for (std::size_t k = 0; k < nodes; ++k) {
      const double* j = bessel.data() + k * bessel.stride();
      for (int n = 0; n <= band; ++n) out[n] += j[n] * weights(static_cast<Eigen::Index>(k), n);
    }
  }

  /// Harmonic coefficients b_n(r) = a_n(r) + singular terms, n = 0..M (canonical radius r).
  void coefficients(double r, cd* out) const {
    if (r > support) {
      for (int n = 0; n <= options.band_limit; ++n) out[n] = 0.0;
      return;
    }
    if (r <= table_radius)
      table.evaluate(r, out);
    else
      direct(r, out);
    singular.add_radial(r, out);
  }

  double synthesize(const cd* b, double phi) const {
    // Re sum_n b_n e^{-i n phi} with the phase advanced by real arithmetic (std::complex's
    // multiplication checks for infinities on every step).
    const double cs = std::cos(phi), sn = -std::sin(phi);
    double pr = 1.0, pi_ = 0.0, sum = 0.0;
    for (int n = 1; n <= options.band_limit; ++n) {
      const double nr = pr * cs - pi_ * sn;
      pi_ = pr * sn + pi_ * cs;
      pr = nr;
      if (n % 64 == 0) {
        pr = std::cos(n * phi);
        pi_ = -std::sin(n * phi);
      }
      sum += b[n].real() * pr - b[n].imag() * pi_;
    }
    return (b[0].real() + 2.0 * sum) / (2 * pi);
  }
};

SE2AccuratePosition::SE2AccuratePosition(const SE2Chain& chain, const AccuracyOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  Impl& s = *impl_;
  s.options = options;
  const int band = options.band_limit;
  std::vector<SE2FactorPtr> factors;
  double support_radius = 0.0;
  try {
    const CanonicalChain canonical = canonical_chain(chain);
    SE2Chain local;
    local.length_unit = chain.length_unit;
    for (const auto& joint : canonical.joints) {
      SE2Link link;
      link.length = joint.length;
      link.nominal_angle = joint.nominal;
      link.joint_error = joint.model;
      local.links.push_back(link);
    }
    factors = factorize(local);
    s.canonical = true;
    s.to_local = canonical.base.inverse();
    support_radius = std::max(canonical.reach(), 1e-12);
    if (options.clamp_support) s.support = support_radius;
    s.singular.band_limit = band;
    if (options.boundary_correction) {
      s.singular = boundary_expansion(canonical, band);
      if (options.fold_correction && canonical.position_joints() == 3)
        fit_fold_terms(canonical, s.singular, fit_start(canonical, options));
    } else {
      s.singular.note = "switched off";
    }
  } catch (const InvalidInput&) {
    // Link errors: no canonical form. World frame, no boundary term, no clamp; the support
    // radius for the quadrature is the nominal reach around the world origin plus a margin.
    factors = factorize(chain);
    s.singular.band_limit = band;
    s.singular.note = "the chain has no canonical form (link errors)";
    support_radius = 1.25 * (std::hypot(chain.base.x(), chain.base.y()) + chain.reach() +
                             std::hypot(chain.tool.x(), chain.tool.y()));
  }
  s.table_radius = s.canonical && options.clamp_support ? support_radius : 1.5 * support_radius;
  s.quadrature = hybrid_quadrature(options.p_max, support_radius, s.table_radius, options.window);
  SE2SpectrumPlan plan(band, s.quadrature);
  plan.set_threads(options.threads == 0 ? 0 : options.threads);
  Eigen::MatrixXcd row = plan.position_row(factors);
  if (!s.singular.empty()) row -= s.singular.transform_row(s.quadrature);
  s.weights.resize(row.rows(), band + 1);
  for (int n = 0; n <= band; ++n)
    s.weights.col(n) = row.col(n + band) * (i_power(-n) * ((n % 2) ? -1.0 : 1.0));
  for (Eigen::Index k = 0; k < row.rows(); ++k)
    s.weights.row(k) *= s.quadrature.weights[static_cast<std::size_t>(k)];

  const int initial = std::max(4, static_cast<int>(std::ceil(s.table_radius / 0.25)));
  const double min_width = 1e-3 / options.p_max;
  s.table.build(0.0, s.table_radius, static_cast<std::size_t>(band) + 1,
                options.synthesis_tolerance, initial, min_width,
                [&](double r, cd* out) { s.direct(r, out); });
  s.description = options.describe();
  s.description["p_grid"] = s.quadrature.parameters;
  s.description["frame"] =
      s.canonical ? "canonical (exact joints, base and tool folded in)" : "world";
  s.description["singular_terms"] = s.singular.describe();
  s.description["support_radius"] =
      std::isfinite(s.support) ? Provenance(s.support) : Provenance("none");
  s.description["radial_table"] = {{"panels", s.table.edges().size() - 1},
                                   {"points", s.table.points()},
                                   {"chebyshev_points_per_panel", kChebyshevPoints}};
}

SE2AccuratePosition::~SE2AccuratePosition() = default;
SE2AccuratePosition::SE2AccuratePosition(SE2AccuratePosition&&) noexcept = default;
SE2AccuratePosition& SE2AccuratePosition::operator=(SE2AccuratePosition&&) noexcept = default;

double SE2AccuratePosition::operator()(double x, double y) const {
  const Impl& s = *impl_;
  const SE2 local = s.to_local * SE2(x, y, 0.0);
  std::vector<cd> b(static_cast<std::size_t>(s.options.band_limit) + 1);
  s.coefficients(local.r(), b.data());
  return s.synthesize(b.data(), local.phi());
}

GridDensity SE2AccuratePosition::on_grid(const GridDensity& grid) const {
  const Impl& s = *impl_;
  if ((grid.kind != GridKind::cartesian_xy && grid.kind != GridKind::polar_rphi) ||
      grid.axes.size() != 2)
    throw InvalidInput("grid", "the position density needs a cartesian_xy or polar_rphi grid");
  GridDensity out = grid;
  out.allocate();
  const Axis &a0 = out.axes[0], &a1 = out.axes[1];
  const std::size_t width = static_cast<std::size_t>(s.options.band_limit) + 1;
  // local = R(-theta) (world - t): the canonical frame's rotation and origin, computed once.
  const double c = std::cos(s.to_local.theta()), sn = std::sin(s.to_local.theta());
  const double tx = s.to_local.x(), ty = s.to_local.y();
  // Points sorted by canonical radius: each distinct radius is interpolated once and its
  // coefficients stay in cache while its points are synthesised.
  struct Point {
    double r, phi;
    std::size_t index;
  };
  std::vector<Point> points;
  points.reserve(out.size());
  for (std::size_t i = 0; i < a0.count; ++i)
    for (std::size_t j = 0; j < a1.count; ++j) {
      double x, y;
      if (grid.kind == GridKind::cartesian_xy) {
        x = a0.value(i);
        y = a1.value(j);
      } else {
        x = a0.value(i) * std::cos(a1.value(j));
        y = a0.value(i) * std::sin(a1.value(j));
      }
      const double lx = tx + c * x - sn * y, ly = ty + sn * x + c * y;
      const double r = std::sqrt(lx * lx + ly * ly);
      const std::size_t f = i * a1.count + j;
      if (r > s.support) {
        out.values[f] = 0.0;
        continue;
      }
      points.push_back({r, std::atan2(ly, lx), f});
    }
  std::sort(points.begin(), points.end(), [](const Point& u, const Point& v) { return u.r < v.r; });
  std::vector<cd> b(width);
  double current = -1.0;
  for (const Point& point : points) {
    if (point.r != current) {
      current = point.r;
      s.coefficients(current, b.data());
    }
    out.values[point.index] = s.synthesize(b.data(), point.phi);
  }
  out.method = "fourier";
  out.sampling = "point values";
  out.parameters["accuracy"] = s.description;
  return out;
}

double SE2AccuratePosition::l1_distance(const SE2AccuratePosition& other) const {
  const Impl &a = *impl_, &b = *other.impl_;
  const int band = std::max(a.options.band_limit, b.options.band_limit);
  // Radial breaks: both tables' panel edges (they resolve both functions) and the supports.
  std::vector<double> breaks = a.table.edges();
  breaks.insert(breaks.end(), b.table.edges().begin(), b.table.edges().end());
  for (double r : {a.support, b.support})
    if (std::isfinite(r) && r > 0.0) breaks.push_back(r);
  for (const auto* e : {&a.singular, &b.singular})
    for (const auto& t : e->terms) breaks.push_back(t.radius);
  const double r_end = std::max(a.table_radius, b.table_radius);
  breaks.push_back(r_end);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  while (!breaks.empty() && breaks.back() > r_end) breaks.pop_back();
  std::vector<double> gx, gw;
  gauss_legendre_rule(24, gx, gw);
  const int angles = std::max(64, 8 * (band + 1));
  std::vector<cd> ca(static_cast<std::size_t>(a.options.band_limit) + 1),
      cb(static_cast<std::size_t>(b.options.band_limit) + 1);
  // Both in the same canonical frame (the same chain): a's frame.
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = breaks[k], hi = breaks[k + 1];
    if (!(hi > lo)) continue;
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double r = lo + (0.5 + 0.5 * gx[i]) * (hi - lo);
      a.coefficients(r, ca.data());
      b.coefficients(r, cb.data());
      double ring = 0.0;
      for (int l = 0; l < angles; ++l) {
        const double phi = 2 * pi * l / angles;
        ring += std::abs(a.synthesize(ca.data(), phi) - b.synthesize(cb.data(), phi));
      }
      total += 0.5 * (hi - lo) * gw[i] * r * ring * (2 * pi / angles);
    }
  }
  return total;
}

double SE2AccuratePosition::l1_distance_to(const std::function<double(double, double)>& reference,
                                           int radial_nodes, int angles,
                                           double radius_limit) const {
  const Impl& a = *impl_;
  if (radial_nodes < 1 || angles < 0)
    throw InvalidInput("l1_distance_to", "needs radial_nodes >= 1, angles >= 0");
  std::vector<double> breaks = a.table.edges();
  if (std::isfinite(a.support)) breaks.push_back(a.support);
  for (const auto& t : a.singular.terms) breaks.push_back(t.radius);
  const double end = std::min(a.table_radius, radius_limit);
  breaks.push_back(end);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  while (!breaks.empty() && breaks.back() > end) breaks.pop_back();
  std::vector<double> gx, gw;
  gauss_legendre_rule(radial_nodes, gx, gw);
  const int count = angles > 0 ? angles : std::max(48, 4 * (a.options.band_limit + 1));
  std::vector<cd> b(static_cast<std::size_t>(a.options.band_limit) + 1);
  const SE2 to_world = a.to_local.inverse();
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = breaks[k], hi = breaks[k + 1];
    if (!(hi > lo)) continue;
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double r = lo + (0.5 + 0.5 * gx[i]) * (hi - lo);
      a.coefficients(r, b.data());
      double ring = 0.0;
      for (int l = 0; l < count; ++l) {
        const double phi = 2 * pi * (l + 0.5) / count;
        const SE2 world = to_world * SE2(r * std::cos(phi), r * std::sin(phi), 0.0);
        ring += std::abs(a.synthesize(b.data(), phi) - reference(world.x(), world.y()));
      }
      total += 0.5 * (hi - lo) * gw[i] * r * ring * (2 * pi / count);
    }
  }
  return total;
}

const AccuracyOptions& SE2AccuratePosition::options() const { return impl_->options; }
const SingularExpansion& SE2AccuratePosition::singular_terms() const { return impl_->singular; }
std::size_t SE2AccuratePosition::node_count() const { return impl_->quadrature.size(); }
std::size_t SE2AccuratePosition::table_points() const { return impl_->table.points(); }
double SE2AccuratePosition::support_radius() const { return impl_->support; }
Provenance SE2AccuratePosition::describe() const { return impl_->description; }

GridDensity clip_and_renormalise(const GridDensity& density) {
  GridDensity out = density;
  const double before = total_mass(density);
  for (double& v : out.values) v = std::max(v, 0.0);
  const double after = total_mass(out);
  const double scale = after > 0.0 ? before / after : 1.0;
  for (double& v : out.values) v *= scale;
  out.parameters["nonnegative"] = {
      {"rule", "clip negative values, rescale to the mass before clipping"},
      {"mass_before", before},
      {"clipped_mass", after - before},
      {"scale", scale}};
  return out;
}

}  // namespace kinerr
