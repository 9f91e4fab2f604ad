// Accuracy path (include/kinerr/se2/accuracy.hpp) and exact reference (se2/exact.hpp) on the
// paper's cases: the Cartesian target grid (0.02 spacing over [-3.2, 3.2]^2, 320^2 point values)
// from scratch on one thread, the paper's own resolution on the same grid for comparison, the
// tolerance mode, and the exact density per point.
#include <benchmark/benchmark.h>

#include <cmath>

#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"

namespace {

using namespace kinerr;

GridDensity target_grid() { return make_cartesian_grid(-3.2, 3.2, 320, "m"); }

/// sigma2 = arg / 10; band limits whose omitted eq. 9 coefficients are below 1e-11.
void BM_AccurateCartesian(benchmark::State& state) {
  const double sigma2 = static_cast<double>(state.range(0)) / 10.0;
  const SE2Chain chain = paper_chain(sigma2, 3);
  const GridDensity grid = target_grid();
  AccuracyOptions options;
  options.band_limit = sigma2 < 0.2 ? 16 : 10;
  options.p_max = static_cast<double>(state.range(1));
  options.threads = 1;
  for (auto _ : state) {
    const SE2AccuratePosition density(chain, options);
    benchmark::DoNotOptimize(density.on_grid(grid));
  }
}
BENCHMARK(BM_AccurateCartesian)
    ->Args({1, 150})
    ->Args({1, 300})
    ->Args({3, 300})
    ->Unit(benchmark::kMillisecond);

/// The paper's resolution (M = 10, p_k = 0.2 k, k <= 300) on the same 320^2 grid.
void BM_PaperResolutionCartesian(benchmark::State& state) {
  const auto factors = factorize(paper_chain(0.1, 3));
  const GridDensity grid = target_grid();
  for (auto _ : state) {
    SE2SpectrumPlan plan(10, RadialQuadrature::paper_uniform(0.2, 300));
    plan.set_threads(1);
    const SE2PositionDensity density(plan, plan.position_row(factors), 4.53);
    benchmark::DoNotOptimize(density.on_grid(grid));
  }
}
BENCHMARK(BM_PaperResolutionCartesian)->Unit(benchmark::kMillisecond);

/// Error control to an L1 tolerance of 10^-arg (the search, the check runs and the estimate).
void BM_ControlledPosition(benchmark::State& state) {
  const SE2Chain chain = paper_chain(0.1, 3);
  const double tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(controlled_position(chain, tolerance));
}
BENCHMARK(BM_ControlledPosition)->Arg(3)->Arg(5)->Unit(benchmark::kMillisecond);

/// The exact 3R position density at one point inside the workspace (theta-quadrature), and the
/// closed-form full density.
void BM_ExactPositionPoint(benchmark::State& state) {
  const SE2ExactDensity exact(paper_chain(0.1, 3));
  double x = 1.0;
  for (auto _ : state) {
    x = x < 2.0 ? x + 1e-3 : 1.0;
    benchmark::DoNotOptimize(exact.position(x, 1.5));
  }
}
BENCHMARK(BM_ExactPositionPoint)->Unit(benchmark::kMicrosecond);

void BM_ExactFullPoint(benchmark::State& state) {
  const SE2ExactDensity exact(paper_chain(0.1, 3));
  double x = 1.0;
  for (auto _ : state) {
    x = x < 2.0 ? x + 1e-3 : 1.0;
    benchmark::DoNotOptimize(exact.full(x, 1.5, 1.0));
  }
}
BENCHMARK(BM_ExactFullPoint)->Unit(benchmark::kMicrosecond);

}  // namespace
