#include "kinerr/se3/queries.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Eigenvalues>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

void check(const std::vector<SE3BallQuery>& queries) {
  for (std::size_t k = 0; k < queries.size(); ++k) {
    const std::string f = "queries[" + std::to_string(k) + "]";
    if (!queries[k].centre.allFinite()) throw InvalidInput(f + ".centre", "must be finite");
    if (!std::isfinite(queries[k].radius) || !(queries[k].radius > 0.0))
      throw InvalidInput(f + ".radius", "must be a finite number > 0");
    if (!(queries[k].max_angle > 0.0)) throw InvalidInput(f + ".max_angle", "must be > 0");
  }
}

/// cos(angle(R N^T)) > cos(delta) <=> angle < delta, with tr(R N^T) = sum R .* N.
bool hit(const SE3BallQuery& q, const Eigen::Vector3d& t, double trace_rn) {
  if ((t - q.centre).squaredNorm() >= q.radius * q.radius) return false;
  if (!std::isfinite(q.max_angle) || q.max_angle >= std::numbers::pi) return true;
  return 0.5 * (trace_rn - 1.0) > std::cos(q.max_angle);
}

std::vector<double> counts_of(const SE3SamplingPlan& plan, const SE3& nominal,
                              const std::vector<SE3BallQuery>& queries,
                              const SE3SamplingOptions& options) {
  const std::size_t blocks = SE3SamplingPlan::block_count(options.samples);
  std::vector<std::vector<double>> per_block(blocks, std::vector<double>(queries.size(), 0.0));
  const Eigen::Matrix3d& n = nominal.rotation();
  plan.sample(options, [&](const SE3PoseBlock& b) {
    auto& c = per_block[b.first / kSE3SampleBlock];
    for (std::size_t i = 0; i < b.count; ++i) {
      const Eigen::Vector3d t(b.t[0][i], b.t[1][i], b.t[2][i]);
      double tr = 0.0;
      for (int r = 0; r < 3; ++r)
        for (int col = 0; col < 3; ++col) tr += b.r[3 * r + col][i] * n(r, col);
      for (std::size_t k = 0; k < queries.size(); ++k) c[k] += hit(queries[k], t, tr) ? 1.0 : 0.0;
    }
  });
  std::vector<double> total(queries.size(), 0.0);
  for (const auto& c : per_block)
    for (std::size_t k = 0; k < c.size(); ++k) total[k] += c[k];
  return total;
}

}  // namespace

std::vector<SE3QueryAnswer> ball_probabilities(const SE3Chain& chain,
                                               const std::vector<SE3BallQuery>& queries,
                                               const SE3SamplingOptions& options) {
  check(queries);
  const SE3SamplingPlan plan(chain);
  const SE3 nominal = chain.nominal();
  const double n = static_cast<double>(options.samples);
  std::vector<SE3QueryAnswer> out(queries.size());
  if (options.points == SE3SamplingOptions::Points::pseudo_random) {
    const auto c = counts_of(plan, nominal, queries, options);
    for (std::size_t k = 0; k < c.size(); ++k) {
      const double p = c[k] / n;
      out[k] = {p, std::sqrt(p * (1.0 - p) / n)};
    }
    return out;
  }
  if (options.replicates < 2) throw InvalidInput("replicates", "sobol needs at least 2");
  const auto r = static_cast<double>(options.replicates);
  std::vector<std::vector<double>> reps;
  for (std::size_t j = 0; j < options.replicates; ++j) {
    SE3SamplingOptions o = options;
    o.replicate = j;
    auto c = counts_of(plan, nominal, queries, o);
    for (double& v : c) v /= n;
    reps.push_back(std::move(c));
  }
  for (std::size_t k = 0; k < queries.size(); ++k) {
    double mean = 0.0, var = 0.0;
    for (const auto& c : reps) mean += c[k] / r;
    for (const auto& c : reps) var += (c[k] - mean) * (c[k] - mean) / (r - 1.0);
    out[k] = {mean, std::sqrt(var / r)};
  }
  return out;
}

std::vector<SE3QueryAnswer> ball_probabilities(const SE3Gaussian& gaussian, const SE3& tool_nominal,
                                               const std::vector<SE3BallQuery>& queries,
                                               const SE3SamplingOptions& options) {
  check(queries);
  if (options.samples == 0) throw InvalidInput("samples", "must be >= 1");
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(gaussian.covariance);
  const Matrix6d root =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  Rng rng(options.seed);
  std::vector<double> c(queries.size(), 0.0);
  for (std::size_t i = 0; i < options.samples; ++i) {
    Vector6d z;
    for (int d = 0; d < 6; ++d) z[d] = rng.normal();
    const SE3 g = se3_exp(root * z) * gaussian.mean;
    const double tr = (g.rotation().cwiseProduct(tool_nominal.rotation())).sum();
    for (std::size_t k = 0; k < queries.size(); ++k)
      c[k] += hit(queries[k], g.translation(), tr) ? 1.0 : 0.0;
  }
  const double n = static_cast<double>(options.samples);
  std::vector<SE3QueryAnswer> out(queries.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    const double p = c[k] / n;
    out[k] = {p, std::sqrt(p * (1.0 - p) / n)};
  }
  return out;
}

SE3GaussianPosition gaussian_position(const SE3Gaussian& gaussian, const Eigen::Vector3d& centre,
                                      const std::vector<double>& radius_probabilities,
                                      const SE3SamplingOptions& options,
                                      const SE3PositionGrid* grid) {
  constexpr std::size_t kGroups = 16;
  if (grid) grid->validate();
  if (options.samples < 10 * kGroups) throw InvalidInput("samples", "must be >= 160");
  for (double p : radius_probabilities)
    if (!(p > 0.0 && p < 1.0))
      throw InvalidInput("position_density.radii", "probabilities must lie in (0, 1)");
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(gaussian.covariance);
  const Matrix6d root =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  Rng rng(options.seed);
  std::vector<std::vector<double>> dist(kGroups);
  std::vector<Eigen::Vector3d> points(options.samples);
  SE3GaussianPosition out;
  for (std::size_t i = 0; i < options.samples; ++i) {
    Vector6d z;
    for (int d = 0; d < 6; ++d) z[d] = rng.normal();
    points[i] = (se3_exp(root * z) * gaussian.mean).translation();
    dist[i % kGroups].push_back((points[i] - centre).norm());
    out.mean += points[i];
  }
  const double n = static_cast<double>(options.samples);
  out.mean /= n;
  for (const auto& x : points) out.covariance += (x - out.mean) * (x - out.mean).transpose() / n;
  if (grid) {
    for (int dropped = 2; dropped >= 0; --dropped) {
      SE3PositionProjection pr;
      pr.axes = {dropped == 0 ? 1 : 0, dropped == 2 ? 1 : 2};
      const auto a = static_cast<std::size_t>(pr.axes[0]), b = static_cast<std::size_t>(pr.axes[1]);
      const std::size_t na = grid->cells[a], nb = grid->cells[b];
      std::vector<double> count(na * nb, 0.0);
      for (const auto& x : points) {
        const double u =
            std::floor((x[pr.axes[0]] - grid->lower[pr.axes[0]]) / grid->step[pr.axes[0]]);
        const double v =
            std::floor((x[pr.axes[1]] - grid->lower[pr.axes[1]]) / grid->step[pr.axes[1]]);
        if (u >= 0 && v >= 0 && u < double(na) && v < double(nb))
          count[static_cast<std::size_t>(u) * nb + static_cast<std::size_t>(v)] += 1.0;
      }
      const double area = grid->step[pr.axes[0]] * grid->step[pr.axes[1]];
      for (double c : count) {
        const double p = c / n;
        pr.density.push_back(p / area);
        pr.standard_error.push_back(std::sqrt(p * (1.0 - p) / n) / area);
      }
      out.projections.push_back(std::move(pr));
    }
  }
  auto quantile = [](std::vector<double>& v, double p) {
    const auto k =
        static_cast<std::size_t>(std::max(0.0, std::ceil(p * static_cast<double>(v.size())) - 1.0));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    return v[k];
  };
  std::vector<double> all;
  for (const auto& d : dist) all.insert(all.end(), d.begin(), d.end());
  for (double p : radius_probabilities) {
    std::vector<double> per;
    for (auto& d : dist) per.push_back(quantile(d, p));
    double mean = 0.0, var = 0.0;
    for (double v : per) mean += v / double(kGroups);
    for (double v : per) var += (v - mean) * (v - mean) / double(kGroups - 1);
    out.radius_probabilities.push_back(p);
    out.radii.push_back(quantile(all, p));
    out.radii_se.push_back(std::sqrt(var / double(kGroups)));
  }
  return out;
}

}  // namespace kinerr
