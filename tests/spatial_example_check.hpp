#pragma once
// The spatial examples' query answers against an independent Monte Carlo: a second sampler call
// on the same chain with its own seed (se3/sampling.hpp), counted here with its own code (the
// rotation angle from atan2 of the axial vector and the trace, not the run's cosine test).
// Shared by tests/test_spatial_examples.cpp (small samples) and
// tools/spatial_examples_tool.cpp (the 1e7-sample table in docs/validation.md).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinerr/app/spatial.hpp"
#include "kinerr/se3/sampling.hpp"

namespace kinerr::testing {

/// One answer of the run beside the independent estimate; z from both standard errors.
struct SpatialComparison {
  std::string what;
  double run = 0.0, run_se = 0.0;
  double reference = 0.0, reference_se = 0.0;
  double z() const {
    const double se = std::sqrt(run_se * run_se + reference_se * reference_se);
    return se > 0.0 ? (run - reference) / se : (run == reference ? 0.0 : INFINITY);
  }
};

/// z with P(|Z| > z) = alpha for a standard normal Z (bisection on erfc).
inline double spatial_two_sided_quantile(double alpha) {
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// Compares, for every query of r.config: the ball probability (jointly with the angle where
/// delta is given), the Monte Carlo and SO(3) P(angle < delta), and every radius r_p (the
/// independent share within r_p against p; the run's r_p has probability-scale standard error
/// sqrt(p(1-p)/n), the quantile's asymptotic one). `samples` draws, pseudo-random, `seed`.
inline std::vector<SpatialComparison> compare_with_independent_monte_carlo(
    const SpatialRunResult& r, std::size_t samples, std::uint64_t seed) {
  const SpatialRunConfig& c = r.config;
  const SE3 nominal = c.chain.nominal();
  const Eigen::Matrix3d rn = nominal.rotation();
  const Eigen::Vector3d x0 = nominal.translation();
  struct Ball {
    Eigen::Vector3d centre;
    double eps, delta;
  };
  std::vector<Ball> balls;
  std::vector<double> deltas;
  for (const auto& q : c.queries) {
    balls.push_back({q.centre.value_or(x0), q.eps, q.delta.value_or(INFINITY)});
    if (q.delta) deltas.push_back(*q.delta);
  }
  const std::size_t nb = balls.size(), nd = deltas.size(), nr = r.position.radii.size();
  const std::size_t width = nb + nd + nr;
  SE3SamplingOptions o = c.monte_carlo;
  o.points = SE3SamplingOptions::Points::pseudo_random;
  o.samples = samples;
  o.seed = seed;
  std::vector<std::uint64_t> counts(SE3SamplingPlan::block_count(samples) * width, 0);
  const SE3SamplingPlan plan(c.chain);
  plan.sample(o, [&](const SE3PoseBlock& b) {
    std::uint64_t* out = counts.data() + (b.first / kSE3SampleBlock) * width;
    for (std::size_t i = 0; i < b.count; ++i) {
      Eigen::Matrix3d rot;
      for (int k = 0; k < 9; ++k) rot(k / 3, k % 3) = b.r[k][i];
      const Eigen::Vector3d x(b.t[0][i], b.t[1][i], b.t[2][i]);
      const Eigen::Matrix3d d = rot * rn.transpose();
      const Eigen::Vector3d axial(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
      const double angle = std::atan2(0.5 * axial.norm(), 0.5 * (d.trace() - 1.0));
      for (std::size_t k = 0; k < nb; ++k)
        out[k] += (x - balls[k].centre).norm() < balls[k].eps && angle < balls[k].delta;
      for (std::size_t k = 0; k < nd; ++k) out[nb + k] += angle < deltas[k];
      for (std::size_t k = 0; k < nr; ++k)
        out[nb + nd + k] += (x - x0).norm() < r.position.radii[k].radius;
    }
  });
  std::vector<double> p(width, 0.0);
  for (std::size_t b = 0; b < counts.size(); b += width)
    for (std::size_t k = 0; k < width; ++k) p[k] += static_cast<double>(counts[b + k]);
  const double m = static_cast<double>(samples), n = static_cast<double>(c.monte_carlo.samples);
  for (double& v : p) v /= m;
  auto binomial = [](double q, double count) { return std::sqrt(q * (1 - q) / count); };
  std::vector<SpatialComparison> out;
  for (std::size_t k = 0, a = 0; k < nb; ++k) {
    const SpatialAnswer& ans = r.answers[k];
    const std::string name =
        "P(‖x−x0‖ < " + std::to_string(ans.query.eps) +
        (ans.query.delta ? ", angle < " + std::to_string(*ans.query.delta) + ")" : ")");
    out.push_back({name, ans.monte_carlo.probability, ans.monte_carlo.standard_error, p[k],
                   binomial(p[k], m)});
    if (!ans.query.delta) continue;
    const double pa = p[nb + a++];
    const std::string an = "P(angle < " + std::to_string(*ans.query.delta) + ")";
    out.push_back({an + " MC", ans.monte_carlo_angle->probability,
                   ans.monte_carlo_angle->standard_error, pa, binomial(pa, m)});
    if (ans.so3_angle) out.push_back({an + " SO(3)", *ans.so3_angle, 0.0, pa, binomial(pa, m)});
  }
  for (std::size_t k = 0; k < nr; ++k) {
    const double q = r.position.radii[k].probability;
    out.push_back({"radius r_" + std::to_string(q).substr(0, 4), q, binomial(q, n), p[nb + nd + k],
                   binomial(q, m)});
  }
  return out;
}

}  // namespace kinerr::testing
