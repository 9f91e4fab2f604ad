#include "kinerr/se2/gaussian.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/parallel_for.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/quadrature.hpp"
#include "kinerr/se2/factorize.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;

void require_covariance(const Eigen::Matrix3d& sigma) {
  if (!sigma.allFinite()) throw InvalidInput("covariance", "must be finite");
  const double scale = std::max(sigma.cwiseAbs().maxCoeff(), 1e-300);
  if ((sigma - sigma.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw InvalidInput("covariance", "must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(sigma);
  if (eigen.eigenvalues()(0) < -1e-12 * scale)
    throw InvalidInput("covariance", "must be positive semi-definite");
}

/// xi = (v, w): w ~ N(0, s), v | w ~ N(b w, C), with C floored at `floor_xy` (eigenvalues) and s
/// at `floor_w`.
struct Conditional {
  double s = 0.0;
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d c_inverse = Eigen::Matrix2d::Zero();
  double c_norm = 0.0;  // 1 / (2 pi sqrt(det C))
};

Conditional condition(const Eigen::Matrix3d& sigma, double floor_xy, double floor_w) {
  Conditional out;
  const double s = sigma(2, 2);
  const Eigen::Vector2d cross = sigma.block<2, 1>(0, 2);
  Eigen::Matrix2d c = sigma.block<2, 2>(0, 0);
  if (s > 0.0) {
    out.b = cross / s;
    c -= cross * cross.transpose() / s;
  }
  out.s = std::max(s, floor_w);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(0.5 * (c + c.transpose()));
  Eigen::Vector2d lambda = eigen.eigenvalues().cwiseMax(floor_xy);
  if (!(lambda.minCoeff() > 0.0)) lambda = lambda.cwiseMax(1e-300);
  out.c = eigen.eigenvectors() * lambda.asDiagonal() * eigen.eigenvectors().transpose();
  out.c_inverse =
      eigen.eigenvectors() * lambda.cwiseInverse().asDiagonal() * eigen.eigenvectors().transpose();
  out.c_norm = 1.0 / (2.0 * pi * std::sqrt(lambda(0) * lambda(1)));
  return out;
}

/// Cell variance h^2 / 12 of an axis, averaged over the two position axes.
double position_floor(const GridDensity& grid) {
  if (grid.kind == GridKind::polar_rphi) return grid.axes[0].step * grid.axes[0].step / 12.0;
  return (grid.axes[0].step * grid.axes[0].step + grid.axes[1].step * grid.axes[1].step) / 24.0;
}

/// The position marginal at points t, by the omega integral of gaussian_density().
class PositionIntegral {
 public:
  PositionIntegral(const SE2Gaussian& g, double floor_xy)
      : g_(g), cond_(condition(g.covariance, floor_xy, 0.0)) {
    if (!(g.covariance(2, 2) > 0.0)) return;  // omega = 0: a plain 2-D normal
    // Panels of half the sd of omega given v (for the joint with the floored C).
    Eigen::Matrix3d joint;
    joint.block<2, 2>(0, 0) = cond_.c + cond_.b * cond_.b.transpose() * cond_.s;
    joint.block<2, 1>(0, 2) = cond_.b * cond_.s;
    joint.block<1, 2>(2, 0) = (cond_.b * cond_.s).transpose();
    joint(2, 2) = cond_.s;
    const double posterior = 1.0 / joint.inverse()(2, 2);
    const double sd = std::sqrt(cond_.s);
    const double half_range = 8.0 * sd;
    constexpr int kOrder = 8;
    const double panel = 0.5 * std::sqrt(std::max(posterior, 1e-300));
    const double wanted = std::ceil(2.0 * half_range / panel);
    const auto limit = static_cast<double>(kMaxGaussianOmegaNodes / kOrder);
    const auto panels = static_cast<std::size_t>(std::max(1.0, std::min(wanted, limit)));
    std::vector<double> nodes, weights;
    composite_gauss_legendre(-half_range, half_range, panels, kOrder, nodes, weights);
    const Eigen::Matrix2d rt = rotation_matrix(g.mean.theta()).transpose();
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const double w = nodes[k];
      const double det_v = half_sinc(w) * half_sinc(w);
      if (det_v < 1e-14) continue;  // omega = 2 pi k: V collapses the plane to a point
      const double normal = std::exp(-0.5 * w * w / cond_.s) / std::sqrt(2.0 * pi * cond_.s);
      const double weight = weights[k] * normal / det_v * cond_.c_norm;
      if (!(weight > 1e-300)) continue;
      Node node;
      node.a = rotation_matrix(-0.5 * w) * rt / half_sinc(w);  // V(w)^{-1} R_mu^T
      node.shift = cond_.b * w;
      node.weight = weight;
      nodes_.push_back(node);
    }
    omega_nodes_ = nodes.size();
  }

  double operator()(double x, double y) const {
    const Eigen::Vector2d d(x - g_.mean.x(), y - g_.mean.y());
    if (nodes_.empty()) {
      const Eigen::Vector2d u = rotation_matrix(g_.mean.theta()).transpose() * d;
      return cond_.c_norm * std::exp(-0.5 * u.dot(cond_.c_inverse * u));
    }
    double sum = 0.0;
    for (const Node& node : nodes_) {
      const Eigen::Vector2d u = node.a * d - node.shift;
      const double q = u.dot(cond_.c_inverse * u);
      if (q < 1400.0) sum += node.weight * std::exp(-0.5 * q);
    }
    return sum;
  }
  std::size_t omega_nodes() const { return omega_nodes_; }

 private:
  struct Node {
    Eigen::Matrix2d a;
    Eigen::Vector2d shift;
    double weight;
  };
  SE2Gaussian g_;
  Conditional cond_;
  std::vector<Node> nodes_;
  std::size_t omega_nodes_ = 0;
};

Provenance describe(const SE2Gaussian& g) {
  Provenance cov = Provenance::array();
  for (int i = 0; i < 3; ++i)
    cov.push_back({g.covariance(i, 0), g.covariance(i, 1), g.covariance(i, 2)});
  return {{"mean", {g.mean.x(), g.mean.y(), g.mean.theta()}}, {"covariance", cov}};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
const char* to_string(GaussianOrder order) {
  return order == GaussianOrder::first ? "first_order" : "second_order";
}

SE2Gaussian compose(const SE2Gaussian& a, const SE2Gaussian& b, GaussianOrder order) {
  const Eigen::Matrix3d ad = se2_adjoint(b.mean.inverse());
  const Eigen::Matrix3d big_a = ad * a.covariance * ad.transpose();
  const Eigen::Matrix3d& big_b = b.covariance;
  SE2Gaussian out;
  out.mean = a.mean * b.mean;
  out.covariance = big_a + big_b;
  if (order == GaussianOrder::second) {
    std::array<Eigen::Matrix3d, 3> basis;
    for (int i = 0; i < 3; ++i)
      basis[static_cast<std::size_t>(i)] = se2_ad(Eigen::Vector3d::Unit(i));
    Eigen::Matrix3d a2 = Eigen::Matrix3d::Zero(), b2 = Eigen::Matrix3d::Zero(),
                    c = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < 3; ++j) {
        const auto ii = static_cast<Eigen::Index>(i), jj = static_cast<Eigen::Index>(j);
        a2 += big_a(ii, jj) * basis[i] * basis[j];
        b2 += big_b(ii, jj) * basis[i] * basis[j];
        c += big_a(ii, jj) * basis[i] * big_b * basis[j].transpose();
      }
    out.covariance +=
        (a2 * big_b + big_b * a2.transpose() + b2 * big_a + big_a * b2.transpose()) / 12.0 +
        c / 4.0;
  }
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  return out;
}

SE2Gaussian propagate_gaussian(std::span<const SE2FactorPtr> factors, GaussianOrder order) {
  SE2Gaussian total;
  std::map<std::string, ExpCoordinateMoments> cache;  // identical links: one computation
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const SE2FactorPtr& factor = factors[i];
    if (!factor) throw InvalidInput("factors[" + std::to_string(i) + "]", "is null");
    SE2Gaussian g;
    g.mean = factor->nominal();
    if (!factor->deterministic()) {
      const std::string key = factor->identity_key();
      ExpCoordinateMoments m;
      if (key.empty()) {
        m = factor->exp_coordinate_moments();
      } else {
        auto it = cache.find(key);
        if (it == cache.end()) it = cache.emplace(key, factor->exp_coordinate_moments()).first;
        m = it->second;
      }
      // Recentre on the factor's mean; the covariance is kept (exact for joint rotations, whose
      // exponential coordinates lie on one axis).
      g.mean = g.mean * se2_exp(m.mean);
      g.covariance = m.covariance;
    }
    total = i == 0 ? g : compose(total, g, order);
  }
  return total;
}

SE2Gaussian propagate_gaussian(const SE2Chain& chain, GaussianOrder order) {
  const auto factors = factorize(chain);
  return propagate_gaussian(factors, order);
}

// ---------------------------------------------------------------------------------------------
GridDensity gaussian_density(const SE2Gaussian& gaussian, const GridDensity& grid, int threads) {
  require_covariance(gaussian.covariance);
  for (const Axis& axis : grid.axes) axis.validate();
  const int thread_count = resolve_threads(threads);
  GridDensity out = grid;
  out.allocate();
  Provenance parameters = describe(gaussian);
  const double s = gaussian.covariance(2, 2);

  switch (grid.kind) {
    case GridKind::orientation: {
      if (grid.axes.size() != 1) throw InvalidInput("grid", "an orientation grid has one axis");
      const double floor_w = grid.axes[0].step * grid.axes[0].step / 12.0;
      const double var = std::max(s, floor_w);
      const double sd = std::sqrt(var);
      const int images = 1 + static_cast<int>(std::ceil(9.0 * sd / (2.0 * pi)));
      for (std::size_t l = 0; l < grid.axes[0].count; ++l) {
        const double d = wrap_angle(grid.axes[0].value(l) - gaussian.mean.theta());
        double sum = 0.0;
        for (int k = -images; k <= images; ++k) {
          const double z = d + 2.0 * pi * k;
          sum += std::exp(-0.5 * z * z / var);
        }
        out.values[l] = sum / std::sqrt(2.0 * pi * var);
      }
      parameters["variance_floor"] = {{"omega", s < floor_w ? floor_w : 0.0}};
      break;
    }
    case GridKind::cartesian_xy:
    case GridKind::polar_rphi: {
      if (grid.axes.size() != 2) throw InvalidInput("grid", "a position grid has two axes");
      const bool polar = grid.kind == GridKind::polar_rphi;
      if (polar && grid.axes[0].start < 0.0) throw InvalidInput("grid.r.start", "must be >= 0");
      const double floor_xy = position_floor(grid);
      const PositionIntegral integral(gaussian, floor_xy);
      const Axis &a0 = grid.axes[0], &a1 = grid.axes[1];
      detail::parallel_for(a0.count, thread_count, [&](std::size_t i) {
        for (std::size_t j = 0; j < a1.count; ++j) {
          double x = a0.value(i), y = a1.value(j);
          if (polar) {
            const double r = x, phi = y;
            x = r * std::cos(phi);
            y = r * std::sin(phi);
          }
          out.values[i * a1.count + j] = integral(x, y);
        }
      });
      parameters["variance_floor"] = {{"position", floor_xy}};
      parameters["omega_nodes"] = integral.omega_nodes();
      break;
    }
    case GridKind::cartesian_xytheta: {
      if (grid.axes.size() != 3) throw InvalidInput("grid", "a full grid has three axes");
      const double floor_xy = position_floor(grid);
      const double floor_w = grid.axes[2].step * grid.axes[2].step / 12.0;
      const Conditional cond = condition(gaussian.covariance, floor_xy, floor_w);
      const double sd = std::sqrt(cond.s);
      const Eigen::Matrix2d rt = rotation_matrix(gaussian.mean.theta()).transpose();
      const Axis &ax = grid.axes[0], &ay = grid.axes[1], &at = grid.axes[2];
      detail::parallel_for(ax.count, thread_count, [&](std::size_t i) {
        for (std::size_t j = 0; j < ay.count; ++j) {
          const Eigen::Vector2d t = rt * Eigen::Vector2d(ax.value(i) - gaussian.mean.x(),
                                                         ay.value(j) - gaussian.mean.y());
          for (std::size_t l = 0; l < at.count; ++l) {
            const double base = wrap_angle(at.value(l) - gaussian.mean.theta());
            double sum = 0.0;
            for (int k = -static_cast<int>(std::ceil((8.0 * sd + pi) / (2.0 * pi)));
                 k <= static_cast<int>(std::ceil((8.0 * sd + pi) / (2.0 * pi))); ++k) {
              const double w = base + 2.0 * pi * k;
              const double det_v = half_sinc(w) * half_sinc(w);
              if (det_v < 1e-14) continue;
              const Eigen::Vector2d v = rotation_matrix(-0.5 * w) * t / half_sinc(w) - cond.b * w;
              const double q = v.dot(cond.c_inverse * v) + w * w / cond.s;
              if (q < 1400.0)
                sum += std::exp(-0.5 * q) * cond.c_norm / std::sqrt(2.0 * pi * cond.s) / det_v;
            }
            out.values[(i * ay.count + j) * at.count + l] = sum;
          }
        }
      });
      parameters["variance_floor"] = {{"position", floor_xy},
                                      {"omega", s < floor_w ? floor_w : 0.0}};
      break;
    }
  }
  out.method = "gaussian";
  out.sampling = "point values";
  out.parameters = parameters;
  return out;
}

}  // namespace kinerr
