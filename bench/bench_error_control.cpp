// Error control (fourier.tolerance, se2/error_control.cpp) for 3 to 6 links at 1e-3 on one
// thread: the search (controlled_position) plus a 150^2 Cartesian grid, what a run's Fourier
// stage does. Arms: links of 0.5, 0.4, 0.3, ... m at 40, -60, 80, 25, ... deg with a base and a
// tool offset; joints "smooth" (von Mises 6 deg, wrapped normal 5 deg alternating) or "mixed"
// (the issue-12 families: von Mises, uniform backlash 10 deg, wrapped Cauchy 2 deg, wrapped
// normal 3 deg, repeating): 3 links take the exact route, 4 to 6 the measured band.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/se2/accuracy.hpp"

namespace {

using namespace kinerr;
constexpr double deg = std::numbers::pi / 180.0;

SE2Chain arm(int links, bool mixed) {
  SE2Chain chain;
  chain.base = SE2(0.1, -0.2, 15 * deg);
  chain.tool = SE2(0.05, 0.02, 0.0);
  const double angles[] = {40, -60, 80, 25, -35, 50};
  for (int i = 0; i < links; ++i) {
    AngleErrorModelPtr model;
    const int kind = mixed ? i % 4 : i % 2;
    if (kind == 0)
      model = std::make_shared<VonMises>(1.0 / (6 * deg * 6 * deg));
    else if (!mixed)
      model = std::make_shared<WrappedNormal>(WrappedNormal::standard(5 * deg));
    else if (kind == 1)
      model = std::make_shared<UniformBacklash>(10 * deg);
    else if (kind == 2)
      model = std::make_shared<WrappedCauchy>(WrappedCauchy::from_scale(2 * deg));
    else
      model = std::make_shared<WrappedNormal>(WrappedNormal::standard(3 * deg));
    chain.links.push_back({0.5 - 0.07 * i, angles[i] * deg, model});
  }
  return chain;
}

void BM_ToleranceControl(benchmark::State& state) {
  const SE2Chain chain = arm(static_cast<int>(state.range(0)), state.range(1) != 0);
  const double reach = chain.reach() + 0.3;
  const GridDensity grid = make_cartesian_grid(-reach, reach, 150, "m");
  ControlledResolution last;
  for (auto _ : state) {
    const ControlledPosition c = controlled_position(chain, 1e-3);
    benchmark::DoNotOptimize(c.density ? c.density->on_grid(grid) : c.exact->on_grid(grid));
    last = c.resolution;
  }
  state.counters["estimate"] = last.error_estimate;
  state.counters["reached"] = last.reached ? 1 : 0;
  state.counters["band"] = last.options.band_limit;
  state.counters["p_max"] = last.options.p_max;
}
BENCHMARK(BM_ToleranceControl)
    ->ArgsProduct({{3, 4, 5, 6}, {0}})
    ->ArgsProduct({{3, 4, 5, 6}, {1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

}  // namespace
