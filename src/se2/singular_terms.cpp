#include "kinerr/se2/singular_terms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/QR>

#include "core/i_power.hpp"
#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/factorize.hpp"

namespace kinerr {

namespace {

using detail::i_power;

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

}  // namespace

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

// The fold-term fit samples p in [p_fit, (1 + kFitSpan) p_fit] (p_fit: se2/accuracy.cpp's
// fit_start()).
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

}  // namespace kinerr
