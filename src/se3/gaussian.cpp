#include "kinerr/se3/gaussian.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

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

ErrorMoments error_moments(const AngleErrorModel& model) {
  if (const auto* wn = dynamic_cast<const WrappedNormal*>(&model))
    return {0.0, wn->stddev() * wn->stddev()};
  const double int_f = integrate([&](double e) { return model.cdf(e); }, -pi, pi, 4096);
  const double int_ef = integrate([&](double e) { return e * model.cdf(e); }, -pi, pi, 4096);
  const double mean = pi - int_f;
  const double second = pi * pi - 2.0 * int_ef;
  return {mean, std::max(second - mean * mean, 0.0)};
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
  const std::vector<SE3Gaussian> factors = gaussian_factors(chain);
  SE3Gaussian acc = factors.front();
  for (std::size_t k = 1; k < factors.size(); ++k) acc = compose(acc, factors[k], order);
  return acc;
}

}  // namespace kinerr
