#pragma once
// Monte Carlo on SE(3): end poses of an SE3Chain drawn with all its joint and link errors
// (docs/conventions.md, "SE(3) Monte Carlo"). Samples come in blocks of kSE3SampleBlock; block b
// draws from Rng::stream(seed, b), so every sample, and every summary reduced in block order, is
// bit-identical for any thread count.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>

#include <Eigen/Core>

#include "kinerr/se3/chain.hpp"

namespace kinerr {

inline constexpr std::size_t kSE3SampleBlock = 256;

struct SE3SamplingOptions {
  enum class Points {
    pseudo_random,  ///< xoshiro256** streams per block
    sobol           ///< scrambled Sobol' points (core/sobol.hpp), replicate `replicate`
  };
  std::size_t samples = 1'000'000;
  std::uint64_t seed = 1;
  int threads = 0;  ///< resolve_threads(): 0 = all hardware threads
  Points points = Points::pseudo_random;
  /// sobol: which independent scramble; monte_carlo_summary() runs `replicates` of them, each
  /// of `samples` points, and takes the error bars from their spread.
  std::uint64_t replicate = 0;
  std::size_t replicates = 16;
};

/// One block of end poses in structure-of-arrays form: sample i of the block is
/// R = [r[0] r[1] r[2]; r[3] r[4] r[5]; r[6] r[7] r[8]](i), t = (t[0], t[1], t[2])(i).
struct SE3PoseBlock {
  std::size_t first = 0;  ///< index of the block's first sample
  std::size_t count = 0;
  const double* r[9]{};
  const double* t[3]{};
  SE3 pose(std::size_t i) const;
};

/// A chain compiled for sampling: every joint moved into a frame where it turns about (or slides
/// along) z, and the fixed transforms between joints merged. Immutable; share across threads.
class SE3SamplingPlan {
 public:
  /// @throws InvalidInput from chain.validate().
  explicit SE3SamplingPlan(const SE3Chain& chain);
  ~SE3SamplingPlan();
  SE3SamplingPlan(const SE3SamplingPlan&) = delete;
  SE3SamplingPlan& operator=(const SE3SamplingPlan&) = delete;

  /// Calls visit(block) for every block of options.samples draws; blocks run concurrently on
  /// options.threads threads (visit must be safe for that), each exactly once.
  void sample(const SE3SamplingOptions& options,
              const std::function<void(const SE3PoseBlock&)>& visit) const;
  /// Number of random coordinates per sample (Sobol' dimensions): one per random joint, six per
  /// normal link error, one per measured-frame link error.
  int random_dimension() const;
  /// Number of blocks for n samples.
  static std::size_t block_count(std::size_t n) {
    return (n + kSE3SampleBlock - 1) / kSE3SampleBlock;
  }

  struct Impl;

 private:
  std::unique_ptr<const Impl> impl_;
};

/// Sample moments of the end pose, with the standard errors of the means. With Sobol' points the
/// moments are averages over the replicates and the standard errors their spread / sqrt(R).
struct SE3MonteCarloSummary {
  std::size_t samples = 0;  ///< in all (replicates x points for Sobol')
  Eigen::Vector3d position_mean_se = Eigen::Vector3d::Zero();
  SE3 nominal;
  Eigen::Vector3d position_mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();
  /// Standard error of each entry of position_covariance (from the sample fourth moments).
  Eigen::Matrix3d position_covariance_se = Eigen::Matrix3d::Zero();
  /// xi = log(T nominal^{-1}) (left exponential coordinates about the nominal pose).
  Vector6d xi_mean = Vector6d::Zero();
  Matrix6d xi_covariance = Matrix6d::Zero();
  Vector6d xi_mean_se = Vector6d::Zero();
  /// Standard error of each entry of xi_covariance (from the sample fourth moments).
  Matrix6d xi_covariance_se = Matrix6d::Zero();
};

/// Moments of `samples` end poses, reduced per block and combined in block order.
SE3MonteCarloSummary monte_carlo_summary(const SE3Chain& chain, const SE3SamplingOptions& options);

}  // namespace kinerr
