// Monte Carlo and brute-force references on the paper's 3-link arm (section 4, sigma^2 = 0.1).
#include <benchmark/benchmark.h>

#include <vector>

#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/sampling.hpp"

namespace {

// 1e6 samples onto a 128 x 128 Cartesian grid over the workspace [-3.2, 3.2]^2; the argument is
// the thread count.
void BM_MonteCarloPaperArm(benchmark::State& state) {
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  std::vector<kinerr::GridDensity> grids{kinerr::make_cartesian_grid(-3.2, 3.2, 128, "m")};
  kinerr::MonteCarloOptions options;
  options.samples = 1'000'000;
  options.seed = 7;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    kinerr::monte_carlo(factors, grids, options);
    benchmark::DoNotOptimize(grids[0].values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(options.samples));
}
BENCHMARK(BM_MonteCarloPaperArm)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The same through monte_carlo(chain, ...): joint errors drawn from the models directly.
void BM_MonteCarloPaperArmChain(benchmark::State& state) {
  const kinerr::SE2Chain chain = kinerr::paper_chain(0.1);
  std::vector<kinerr::GridDensity> grids{kinerr::make_cartesian_grid(-3.2, 3.2, 128, "m")};
  kinerr::MonteCarloOptions options;
  options.samples = 1'000'000;
  options.seed = 7;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    kinerr::monte_carlo(chain, grids, options);
    benchmark::DoNotOptimize(grids[0].values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(options.samples));
}
BENCHMARK(BM_MonteCarloPaperArmChain)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

// The paper's brute force: K = 60 values per joint, 60^3 = 216000 poses, same grid.
void BM_BruteForcePaperArm(benchmark::State& state) {
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  std::vector<kinerr::GridDensity> grids{kinerr::make_cartesian_grid(-3.2, 3.2, 128, "m")};
  kinerr::BruteForceOptions options;
  options.samples_per_factor = 60;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    kinerr::brute_force(factors, grids, options);
    benchmark::DoNotOptimize(grids[0].values.data());
  }
  state.SetItemsProcessed(state.iterations() * 216'000);
}
BENCHMARK(BM_BruteForcePaperArm)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
