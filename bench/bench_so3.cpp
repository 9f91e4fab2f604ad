// SO(3) harmonic analysis of a spatial arm's orientation (include/kinerr/so3/): the chain spectrum
// of a 6R arm (UR5 DH twists, wrapped-normal joint errors of 10 deg) against the band limit and
// the thread count, the plan (Wigner Delta tables), and the marginals. The target of issue 14:
// L = 64 for a 6R arm in under 0.5 s (docs/performance.md).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <memory>
#include <numbers>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/so3/marginals.hpp"

namespace {

using namespace kinerr;
constexpr double kPi = std::numbers::pi;

SO3FactorList ur5_orientation_chain() {
  const double twist[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
  const double q[6] = {0.3, -1.1, 0.8, 2.0, -0.6, 1.4};
  const auto error = std::make_shared<WrappedNormal>(WrappedNormal::standard(10.0 * kPi / 180));
  SO3FactorList list;
  for (int i = 0; i < 6; ++i) {
    SO3Factor joint;
    joint.kind = SO3Factor::Kind::joint;
    joint.nominal_angle = q[i];
    joint.error = error;
    list.push_back(joint);
    SO3Factor link;
    link.rotation = Eigen::AngleAxisd(twist[i], Eigen::Vector3d::UnitX()).toRotationMatrix();
    list.push_back(link);
  }
  return list;
}

void BM_So3Plan(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(SO3HarmonicPlan(static_cast<int>(state.range(0))));
  state.counters["L"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_So3Plan)->Arg(64)->Unit(benchmark::kMillisecond);

// args: band limit, threads.
void BM_So3ChainSpectrum6R(benchmark::State& state) {
  const SO3HarmonicPlan plan(static_cast<int>(state.range(0)));
  const SO3FactorList arm = ur5_orientation_chain();
  for (auto _ : state)
    benchmark::DoNotOptimize(relative_error_spectrum(plan, arm, static_cast<int>(state.range(1))));
  state.counters["L"] = static_cast<double>(state.range(0));
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_So3ChainSpectrum6R)
    ->Args({16, 1})
    ->Args({32, 1})
    ->Args({64, 1})
    ->Args({64, 2})
    ->Args({128, 1})
    ->Unit(benchmark::kMillisecond);

// Plan + spectrum + every marginal at L = 64: what a run of the SO(3) path costs.
void BM_So3EndToEnd6R(benchmark::State& state) {
  const SO3FactorList arm = ur5_orientation_chain();
  for (auto _ : state) {
    const SO3HarmonicPlan plan(64);
    const SO3Spectrum e = relative_error_spectrum(plan, arm, 1);
    double sink = probability_angle_below(e, 0.2);
    for (int i = 0; i <= 180; ++i) sink += angle_error_density(e, kPi * i / 180);
    const RPYMarginals m = rpy_marginals(plan, e);
    sink += m.yaw.density(0.0) + m.pitch.density(0.0) + m.roll.density(0.0);
    benchmark::DoNotOptimize(sink);
  }
}
BENCHMARK(BM_So3EndToEnd6R)->Unit(benchmark::kMillisecond);

// args: band limit. Axis map 36 x 18 with the default colatitude nodes.
void BM_So3AxisDensity(benchmark::State& state) {
  const SO3HarmonicPlan plan(static_cast<int>(state.range(0)));
  const SO3Spectrum e = relative_error_spectrum(plan, ur5_orientation_chain());
  for (auto _ : state) benchmark::DoNotOptimize(axis_density(plan, e, {36, 18}));
  state.counters["L"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_So3AxisDensity)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// args: band limit; grid (2L+2) x (L+1) x (2L+2).
void BM_So3DensityOnGrid(benchmark::State& state) {
  const int band = static_cast<int>(state.range(0));
  const SO3HarmonicPlan plan(band);
  const SO3Spectrum e = relative_error_spectrum(plan, ur5_orientation_chain());
  const SO3EulerGrid grid{2 * band + 2, band + 1, 2 * band + 2};
  for (auto _ : state) benchmark::DoNotOptimize(density_on_grid(plan, e, grid));
  state.counters["L"] = band;
}
BENCHMARK(BM_So3DensityOnGrid)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
