// SE(3) Monte Carlo throughput on the UR5 (Universal Robots' DH table, wrapped-normal joint
// errors): kinerr's block sampler against a straightforward per-sample Eigen loop (4 x 4 products,
// std::sin/cos, the same Rng). The numpy peer is bench/peers/se3_numpy.py (docs/performance.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/se3/chain.hpp"
#include "kinerr/se3/sampling.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;

SE3Chain ur5() {
  const double a[] = {0, -0.425, -0.39225, 0, 0, 0};
  const double d[] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double alpha[] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
  std::vector<DHRow> rows;
  for (int k = 0; k < 6; ++k)
    rows.push_back({a[k], alpha[k], d[k], 0.0, SE3JointType::revolute, ""});
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  chain.set_q(std::vector<double>{0.3, -1.2, 1.4, -0.8, 1.1, 0.4});
  for (auto& j : chain.joints)
    j.angle_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(0.01));
  return chain;
}

// Args: samples, threads.
void BM_SE3SampleUR5(benchmark::State& state) {
  const SE3SamplingPlan plan(ur5());
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  std::vector<double> sums(SE3SamplingPlan::block_count(n));
  for (auto _ : state) {
    plan.sample({n, 42, threads}, [&](const SE3PoseBlock& b) {
      double s = 0.0;
      for (std::size_t i = 0; i < b.count; ++i) s += b.t[0][i];
      sums[b.first / kSE3SampleBlock] = s;
    });
    benchmark::DoNotOptimize(sums.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SE3SampleUR5)
    ->Args({10'000'000, 1})
    ->Args({10'000'000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The loop everyone writes first: per sample, multiply 4 x 4 DH matrices with std::sin/cos.
void BM_SE3NaiveEigenLoopUR5(benchmark::State& state) {
  const SE3Chain chain = ur5();
  const auto n = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    Rng rng(42);
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
      for (const SE3Joint& j : chain.joints) {
        const double theta = j.offset + j.q + 0.01 * rng.normal();
        Eigen::Matrix4d rz = Eigen::Matrix4d::Identity();
        rz(0, 0) = std::cos(theta), rz(0, 1) = -std::sin(theta);
        rz(1, 0) = std::sin(theta), rz(1, 1) = std::cos(theta);
        t = t * j.before.matrix() * rz * j.after.matrix();
      }
      s += t(0, 3);
    }
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SE3NaiveEigenLoopUR5)->Arg(1'000'000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
