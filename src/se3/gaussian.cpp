#include "kinerr/se3/gaussian.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;

const std::vector<double>& rule_nodes() {
  static const auto r = [] {
    std::vector<double> x, w;
    gauss_legendre_rule(16, x, w);
    return std::pair{x, w};
  }();
  return r.first;
}
const std::vector<double>& rule_weights() {
  static const auto r = [] {
    std::vector<double> x, w;
    gauss_legendre_rule(16, x, w);
    return std::pair{x, w};
  }();
  return r.second;
}

/// int_lo^hi f over `panels` equal panels of 16-point Gauss-Legendre.
template <class F>
double integrate(F&& f, double lo, double hi, int panels) {
  const auto& x = rule_nodes();
  const auto& w = rule_weights();
  const double h = (hi - lo) / panels;
  double sum = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = lo + (p + 0.5) * h;
    for (std::size_t i = 0; i < x.size(); ++i) sum += w[i] * f(mid + 0.5 * h * x[i]);
  }
  return 0.5 * h * sum;
}

/// <<M>> = M - tr(M) I (Barfoot & Furgale's double bracket on 3 x 3 blocks).
Eigen::Matrix3d bb(const Eigen::Matrix3d& m) { return m - m.trace() * Eigen::Matrix3d::Identity(); }
/// <<A, B>> = <<A>> <<B>> + <<B A>>.
Eigen::Matrix3d bb(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return bb(a) * bb(b) + bb(b * a);
}
/// <<Sigma>> on 6 x 6 in (rho, phi) blocks: E[ad(xi) ad(xi)] for xi ~ N(0, Sigma).
Matrix6d bb6(const Matrix6d& s) {
  Matrix6d out = Matrix6d::Zero();
  const Eigen::Matrix3d rp = s.topRightCorner<3, 3>();
  out.topLeftCorner<3, 3>() = bb(s.bottomRightCorner<3, 3>());
  out.bottomRightCorner<3, 3>() = out.topLeftCorner<3, 3>();
  out.topRightCorner<3, 3>() = bb(rp + rp.transpose());
  return out;
}

const std::vector<Matrix6d>& basis_ad() {
  static const std::vector<Matrix6d> ads = [] {
    std::vector<Matrix6d> v;
    for (int i = 0; i < 6; ++i) v.push_back(se3_ad(Vector6d::Unit(i)));
    return v;
  }();
  return ads;
}

}  // namespace

const char* to_string(SE3GaussianOrder order) {
  switch (order) {
    case SE3GaussianOrder::first:
      return "first";
    case SE3GaussianOrder::second:
      return "second";
    case SE3GaussianOrder::fourth:
      return "fourth";
  }
  return "?";
}

SE3Gaussian compose(const SE3Gaussian& a, const SE3Gaussian& b, SE3GaussianOrder order) {
  SE3Gaussian out;
  out.mean = a.mean * b.mean;
  const Matrix6d ad = se3_adjoint(a.mean);
  const Matrix6d s1 = a.covariance;
  const Matrix6d s2 = ad * b.covariance * ad.transpose();
  out.covariance = s1 + s2;
  if (order == SE3GaussianOrder::second) {
    const auto& e = basis_ad();
    Matrix6d a2 = Matrix6d::Zero(), b2 = Matrix6d::Zero(), c = Matrix6d::Zero();
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        if (s1(i, j) != 0.0) {
          a2 += s1(i, j) * e[i] * e[j];
          c += s1(i, j) * e[i] * s2 * e[j].transpose();
        }
        if (s2(i, j) != 0.0) b2 += s2(i, j) * e[i] * e[j];
      }
    out.covariance +=
        0.25 * c + (a2 * s2 + s2 * a2.transpose() + b2 * s1 + s1 * b2.transpose()) / 12.0;
  } else if (order == SE3GaussianOrder::fourth) {
    const Matrix6d a1 = bb6(s1), a2 = bb6(s2);
    const Eigen::Matrix3d p_rr = s1.topLeftCorner<3, 3>(), p_rf = s1.topRightCorner<3, 3>(),
                          p_ff = s1.bottomRightCorner<3, 3>();
    const Eigen::Matrix3d q_rr = s2.topLeftCorner<3, 3>(), q_rf = s2.topRightCorner<3, 3>(),
                          q_ff = s2.bottomRightCorner<3, 3>();
    Matrix6d bm;
    bm.topLeftCorner<3, 3>() =
        bb(p_ff, q_rr) + bb(p_rf.transpose(), q_rf) + bb(p_rf, q_rf.transpose()) + bb(p_rr, q_ff);
    bm.topRightCorner<3, 3>() = bb(p_ff, q_rf.transpose()) + bb(p_rf.transpose(), q_ff);
    bm.bottomLeftCorner<3, 3>() = bm.topRightCorner<3, 3>().transpose();
    bm.bottomRightCorner<3, 3>() = bb(p_ff, q_ff);
    out.covariance +=
        0.25 * bm + (a1 * s2 + s2 * a1.transpose() + a2 * s1 + s1 * a2.transpose()) / 12.0;
  }
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  return out;
}

ErrorMoments error_moments_by_quadrature(const AngleErrorModel& model) {
  // One pass over the nodes: both integrals share each cdf value.
  const auto& x = rule_nodes();
  const auto& w = rule_weights();
  constexpr int panels = 4096;
  const double h = 2.0 * pi / panels;
  double int_f = 0.0, int_ef = 0.0;
  for (int p = 0; p < panels; ++p) {
    const double mid = -pi + (p + 0.5) * h;
    double sf = 0.0, sef = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double e = mid + 0.5 * h * x[i], f = model.cdf(e);
      sf += w[i] * f;
      sef += w[i] * e * f;
    }
    int_f += sf;
    int_ef += sef;
  }
  int_f *= 0.5 * h;
  int_ef *= 0.5 * h;
  const double mean = pi - int_f;
  const double second = pi * pi - 2.0 * int_ef;
  return {mean, std::max(second - mean * mean, 0.0)};
}

namespace {

/// The moments of a model whose density is centred at 0 and vanishes (below 1e-18 of its peak)
/// outside [-h, h], h < pi, with that h; nothing for other models.
struct CentredMoments {
  ErrorMoments moments;
  double half_width = 0.0;
};
std::optional<CentredMoments> centred_moments(const AngleErrorModel& model) {
  if (const auto* u = dynamic_cast<const UniformBacklash*>(&model)) {
    if (!(u->width() < 2.0 * pi)) return std::nullopt;
    return CentredMoments{{0.0, u->width() * u->width() / 12.0}, 0.5 * u->width()};
  }
  if (const auto* wn = dynamic_cast<const WrappedNormal*>(&model)) {
    // exp(-x^2 / 2) < 1e-18 beyond 9.1 s.
    return CentredMoments{{0.0, wn->stddev() * wn->stddev()}, 9.1 * wn->stddev()};
  }
  if (const auto* vm = dynamic_cast<const VonMises*>(&model)) {
    // f(t) / f(0) = exp(-2 kappa sin^2(t/2)) < 1e-18 beyond the cut; E e^2 = 2 int_0^cut t^2 f
    // by 16-point Gauss-Legendre on panels of at most one standard deviation (1 / sqrt(kappa)).
    const double kappa = vm->kappa(), s = std::sqrt(20.7 / kappa);
    if (s >= 1.0) return std::nullopt;
    const double cut = 2.0 * std::asin(s);
    const int panels = std::max(1, static_cast<int>(std::ceil(cut * std::sqrt(kappa))) + 1);
    const double second =
        2.0 * integrate([&](double t) { return t * t * vm->pdf(t); }, 0.0, cut, panels);
    return CentredMoments{{0.0, second}, cut};
  }
  return std::nullopt;
}

}  // namespace

ErrorMoments error_moments(const AngleErrorModel& model) {
  if (const auto* wn = dynamic_cast<const WrappedNormal*>(&model))
    return {0.0, wn->stddev() * wn->stddev()};
  if (const auto* shifted = dynamic_cast<const ShiftedAngleError*>(&model)) {
    // e = wrap(mu + t): with no mass of t beyond pi - |mu| the wrap never acts, so the
    // moments are (mu + E t, var t).
    const auto c = centred_moments(*shifted->base());
    const double mu = shifted->offset();
    if (c && std::abs(mu) + c->half_width < pi) return {mu + c->moments.mean, c->moments.variance};
  } else if (const auto c = centred_moments(model)) {
    return c->moments;
  }
  return error_moments_by_quadrature(model);
}

ErrorMoments error_moments(const LengthErrorModel& model) {
  if (const auto* n = dynamic_cast<const NormalLengthError*>(&model))
    return {0.0, n->stddev() * n->stddev()};
  if (const auto* u = dynamic_cast<const UniformLengthError*>(&model))
    return {0.0, u->width() * u->width() / 12.0};
  const auto [lo, hi] = model.support();
  const int panels =
      std::clamp(static_cast<int>(std::ceil((hi - lo) / model.smoothness())), 1, 4096);
  const double m = integrate([&](double d) { return d * model.pdf(d); }, lo, hi, panels);
  const double s = integrate([&](double d) { return d * d * model.pdf(d); }, lo, hi, panels);
  return {m, std::max(s - m * m, 0.0)};
}

std::vector<SE3Gaussian> gaussian_factors(const SE3Chain& chain) {
  chain.validate();
  std::vector<SE3Gaussian> out;
  out.push_back({chain.base, Matrix6d::Zero()});
  for (const SE3Joint& j : chain.joints) {
    ErrorMoments m;
    if (j.angle_error) m = error_moments(*j.angle_error);
    if (j.length_error) m = error_moments(*j.length_error);
    SE3Gaussian g;
    g.mean = j.transform(j.offset + j.q + m.mean);
    const Vector6d s = se3_adjoint(j.before) * j.screw;
    g.covariance = m.variance * s * s.transpose();
    out.push_back(g);
    if (j.link_error)
      out.push_back({se3_exp(j.link_error->xi_mean()), j.link_error->xi_covariance()});
  }
  out.push_back({chain.tool, Matrix6d::Zero()});
  return out;
}

SE3Gaussian propagate_gaussian(const SE3Chain& chain, SE3GaussianOrder order) {
  return propagate_gaussian(gaussian_factors(chain), order);
}

SE3Gaussian propagate_gaussian(std::span<const SE3Gaussian> factors, SE3GaussianOrder order) {
  if (factors.empty()) throw InvalidInput("factors", "must not be empty");
  SE3Gaussian acc = factors.front();
  for (std::size_t k = 1; k < factors.size(); ++k) acc = compose(acc, factors[k], order);
  return acc;
}

}  // namespace kinerr
