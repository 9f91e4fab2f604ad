// `kinerr sweep` throughput (docs/performance.md, "Sweeps"), for the arm and resolution of
// examples/sweep-3r-workspace.yaml (3R, unit links, sigma^2 = 0.05, M = 30, 800 Gauss p-nodes):
//  - BM_Sweep3R: 64 poses, two discs, two radii and the moments per pose, one thread;
//  - BM_Sweep3R10000VersusMonteCarlo: the issue's target side by side in one run. The sweep of
//    10 000 poses (the elbow and the wrist on a 100 x 100 grid over [-150, 150] deg), three
//    queries per pose (P(|x - x0| < 0.25), P(|x - x0| < 0.5), the radius holding 0.99) plus the
//    moments, on all threads; then Monte Carlo of the same queries at 16 of those poses, 2^18 =
//    262 144 draws each (binomial standard error <= 1e-3 for any probability), on all threads.
//    Counters: wall and CPU seconds of the sweep, per pose for both, and the ratios. Argument
//    `resolution`: 0 the example's, 1 the coarser one that meets the target's 1e-3 (below);
//  - BM_Sweep3RJoint: 4 poses, joint (disc x orientation window) queries, one thread.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <string>

#include "kinerr/app/sweep.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace {

/// Resolutions: the example's (M = 30, p_max = 120, 80 x 10 Gauss nodes; answers to ~1e-14)
/// and a coarser one for the target's accuracy (M = 20, p_max = 60, 40 x 10 nodes: over the
/// example's 121 poses its probabilities are within 1.1e-4 of the example resolution's and its
/// 0.99-radii within 2.1e-3 m, docs/performance.md "Sweeps").
constexpr const char* kResolutions[2] = {
    "band_limit: 30\n  p_grid: {rule: gauss_legendre, p_max: 120, panels: 80, order: 10}",
    "band_limit: 20\n  p_grid: {rule: gauss_legendre, p_max: 60, panels: 40, order: 10}"};

kinerr::SweepConfig config(const std::string& threads, const std::string& queries,
                           const std::string& grid, int resolution = 0) {
  return kinerr::parse_sweep_config("name: bench\nthreads: " + threads + R"(
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
fourier:
  )" + kResolutions[resolution] + R"(
methods: {fourier: true}
grids: {orientation: {count: 8}}
queries: )" + queries +
                                        "\nsweep: {grid: " + grid + "}\n",
                                    "bench");
}

// The 64 poses of the former plan block.
void BM_Sweep3R(benchmark::State& state) {
  const kinerr::SweepConfig c = config("1", "{eps: [0.25, 0.5], radii: [0.5, 0.99], hdr: []}",
                                       "[[0, 0, 1], [-150, 150, 8], [-150, 150, 8]]");
  const auto range = kinerr::shard_range(c.sweep.poses.size(), 1, 1);
  for (auto _ : state) benchmark::DoNotOptimize(kinerr::run_sweep(c, range).values.data());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(range.last - range.first));
}
BENCHMARK(BM_Sweep3R)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// Joint (disc x orientation window) queries, the costliest kind: 4 poses, two discs and one
// window (P(|x - x0| < eps, |theta - theta0| < 0.1)), one thread, base frame.
void BM_Sweep3RJoint(benchmark::State& state) {
  const kinerr::SweepConfig c = config("1", "{eps: [0.25, 0.5], delta: [0.1], radii: [], hdr: []}",
                                       "[[0, 0, 1], [-150, 150, 2], [-150, 150, 2]]");
  const auto range = kinerr::shard_range(c.sweep.poses.size(), 1, 1);
  for (auto _ : state) benchmark::DoNotOptimize(kinerr::run_sweep(c, range).values.data());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(range.last - range.first));
}
BENCHMARK(BM_Sweep3RJoint)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

void BM_Sweep3R10000VersusMonteCarlo(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  const kinerr::SweepConfig c =
      config("0", "{eps: [0.25, 0.5], radii: [0.99], hdr: []}",
             "[[0, 0, 1], [-150, 150, 100], [-150, 150, 100]]", static_cast<int>(state.range(0)));
  const std::size_t poses = c.sweep.poses.size();
  constexpr std::size_t kMonteCarloPoses = 16;
  kinerr::MonteCarloOptions mc;
  mc.samples = std::uint64_t{1} << 18;
  for (auto _ : state) {
    const auto wall = Clock::now();
    const double cpu = cpu_seconds();
    const kinerr::SweepTable table = kinerr::run_sweep(c, kinerr::shard_range(poses, 1, 1));
    const double sweep_wall = std::chrono::duration<double>(Clock::now() - wall).count();
    const double sweep_cpu = cpu_seconds() - cpu;
    benchmark::DoNotOptimize(table.values.data());
    // Monte Carlo at poses spread over the grid (the radius check needs the Fourier radius, which
    // is computed outside the timing).
    double mc_wall = 0.0, mc_cpu = 0.0;
    const kinerr::SE2SpectrumPlan plan(c.run.fourier_spec.band_limit,
                                       c.run.fourier_spec.quadrature);
    for (std::size_t i = 0; i < kMonteCarloPoses; ++i) {
      const std::size_t pose = (2 * i + 1) * poses / (2 * kMonteCarloPoses);
      const kinerr::SE2Chain chain = kinerr::chain_at_pose(c.run.chain, c.sweep.poses[pose]);
      kinerr::QuerySpec spec = *c.run.queries;
      spec.target = chain.nominal_end_pose();
      const kinerr::QueryAnswers answers =
          kinerr::answer_queries(plan, kinerr::base_frame_model(chain), spec);
      const auto factors = kinerr::factorize(chain);
      mc.seed = 1 + i;
      const auto mc_start = Clock::now();
      const double mc_cpu_start = cpu_seconds();
      benchmark::DoNotOptimize(kinerr::monte_carlo_queries(factors, spec, answers, mc).disc);
      mc_wall += std::chrono::duration<double>(Clock::now() - mc_start).count();
      mc_cpu += cpu_seconds() - mc_cpu_start;
    }
    const double n = static_cast<double>(poses), m = static_cast<double>(kMonteCarloPoses);
    state.counters["sweep_wall_s"] = sweep_wall;
    state.counters["sweep_cpu_s"] = sweep_cpu;
    state.counters["fourier_ms_per_pose_wall"] = 1e3 * sweep_wall / n;
    state.counters["mc_ms_per_pose_wall"] = 1e3 * mc_wall / m;
    state.counters["speedup_wall"] = (mc_wall / m) / (sweep_wall / n);
    state.counters["speedup_cpu"] = (mc_cpu / m) / (sweep_cpu / n);
  }
}
BENCHMARK(BM_Sweep3R10000VersusMonteCarlo)
    ->ArgName("resolution")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
