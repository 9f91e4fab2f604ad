// `kinerr sweep` throughput (docs/performance.md, "Sweeps"): poses per second for the arm and
// resolution of examples/sweep-3r-workspace.yaml (3R, M = 30, 800 p-nodes, 2 discs, 2 radii and
// the moments per pose), one thread, and the cost of a small shard (its own plans).
#include <benchmark/benchmark.h>

#include "kinerr/app/sweep.hpp"

namespace {

kinerr::SweepConfig config() {
  return kinerr::parse_sweep_config(R"(name: bench
units: {length: m, angle: deg}
threads: 1
chain:
  links:
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
fourier:
  band_limit: 30
  p_grid: {rule: gauss_legendre, p_max: 120, panels: 80, order: 10}
methods: {fourier: true}
grids: {orientation: {count: 8}}
queries: {eps: [0.25, 0.5], radii: [0.5, 0.99], hdr: []}
sweep: {grid: [[0, 0, 1], [-150, 150, 8], [-150, 150, 8]]}
)",
                                    "bench");
}

// The 64 poses of one plan block.
void BM_Sweep3R(benchmark::State& state) {
  const kinerr::SweepConfig c = config();
  const auto range = kinerr::shard_range(c.sweep.poses.size(), 1, 1);
  for (auto _ : state) benchmark::DoNotOptimize(kinerr::run_sweep(c, range).values.data());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(range.last - range.first));
}
BENCHMARK(BM_Sweep3R)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
