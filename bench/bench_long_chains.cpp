// Long chains: cost of the Fourier method against the number of links, the band limit, the number
// of p samples and the grid size; threads; matrix powers of identical links; and the references
// (Monte Carlo per sample and link, brute force per pose) that docs/performance.md scales to
// matched accuracy.
//
// The chain family: N identical links of total length 1 m, nominal angle 180/N deg (the arm curls
// into a half circle), joint standard deviation 10/sqrt(N) deg (the end orientation's spread is
// 10 deg whatever N), so the density and the resolution it needs hardly change with N.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/core/errors.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/gaussian.hpp"
#include "kinerr/se2/resolution.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"

namespace {

using namespace kinerr;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTolerance = 1e-6;

SE2Chain curl_chain(int links) {
  SE2Chain chain;
  const auto joint =
      std::make_shared<WrappedNormal>(WrappedNormal::standard(10.0 * kDeg / std::sqrt(links)));
  for (int i = 0; i < links; ++i) chain.links.push_back({1.0 / links, 180.0 * kDeg / links, joint});
  return chain;
}

void set_resolution_counters(benchmark::State& state, const SE2SpectrumPlan& plan) {
  state.counters["M"] = plan.band_limit();
  state.counters["nodes"] = static_cast<double>(plan.node_count());
}

/// Position row of the chain at the resolution choose_resolution() picks for 1e-6, one thread.
void BM_LongChainPositionRow(benchmark::State& state) {
  const SE2Chain chain = curl_chain(static_cast<int>(state.range(0)));
  const Resolution res = choose_resolution(chain, kTolerance);
  const auto factors = factorize(chain);
  SE2SpectrumPlan plan(res.band_limit, res.quadrature);
  plan.set_threads(static_cast<int>(state.range(1)));
  plan.position_row(factors);  // Bessel tables
  for (auto _ : state) benchmark::DoNotOptimize(plan.position_row(factors));
  set_resolution_counters(state, plan);
}
BENCHMARK(BM_LongChainPositionRow)
    ->ArgsProduct({{10, 30, 100, 300, 1000}, {1}})
    ->Args({100, 2})
    ->Args({1000, 2})
    ->ArgNames({"links", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The whole Fourier answer for a 100-link chain: resolution choice, plan, Bessel tables, chain
/// product and a 200 x 360 polar grid over the density's radius.
void BM_LongChainEndToEnd(benchmark::State& state) {
  const SE2Chain chain = curl_chain(static_cast<int>(state.range(0)));
  const auto factors = factorize(chain);
  for (auto _ : state) {
    const Resolution res = choose_resolution(chain, kTolerance);
    SE2SpectrumPlan plan(res.band_limit, res.quadrature);
    plan.set_threads(1);
    const GridDensity grid = make_polar_grid(0.5 * res.r_max / 200, res.r_max / 200, 200, 360, "m");
    const SE2PolarSynthesis synthesis(plan, grid);
    benchmark::DoNotOptimize(synthesis.execute(plan.position_row(factors)));
  }
}
BENCHMARK(BM_LongChainEndToEnd)->Arg(100)->ArgName("links")->Unit(benchmark::kMillisecond);

/// Cost against the band limit M (100 links, the chosen p-grid).
void BM_LongChainBandLimit(benchmark::State& state) {
  const SE2Chain chain = curl_chain(100);
  const Resolution res = choose_resolution(chain, kTolerance);
  const auto factors = factorize(chain);
  SE2SpectrumPlan plan(static_cast<int>(state.range(0)), res.quadrature);
  plan.set_threads(1);
  plan.position_row(factors);
  for (auto _ : state) benchmark::DoNotOptimize(plan.position_row(factors));
  set_resolution_counters(state, plan);
}
BENCHMARK(BM_LongChainBandLimit)
    ->RangeMultiplier(2)
    ->Range(16, 256)
    ->ArgName("M")
    ->Unit(benchmark::kMillisecond);

/// Cost against the number of p samples (100 links, the chosen M and p_max).
void BM_LongChainPSamples(benchmark::State& state) {
  const SE2Chain chain = curl_chain(100);
  const Resolution res = choose_resolution(chain, kTolerance);
  const auto factors = factorize(chain);
  const int panels = static_cast<int>(state.range(0)) / kResolutionGaussOrder;
  SE2SpectrumPlan plan(res.band_limit, RadialQuadrature::gauss_legendre(
                                           res.quadrature.pmax(), panels, kResolutionGaussOrder));
  plan.set_threads(1);
  plan.position_row(factors);
  for (auto _ : state) benchmark::DoNotOptimize(plan.position_row(factors));
  set_resolution_counters(state, plan);
}
BENCHMARK(BM_LongChainPSamples)
    ->RangeMultiplier(2)
    ->Range(80, 1280)
    ->ArgName("nodes")
    ->Unit(benchmark::kMillisecond);

/// Cost against the grid size: count x count Cartesian points over the density's window.
void BM_LongChainGrid(benchmark::State& state) {
  const SE2Chain chain = curl_chain(100);
  const Resolution res = choose_resolution(chain, kTolerance);
  SE2SpectrumPlan plan(res.band_limit, res.quadrature);
  plan.set_threads(1);
  const Eigen::MatrixXcd row = plan.position_row(factorize(chain));
  const auto count = static_cast<std::size_t>(state.range(0));
  GridDensity grid;
  grid.kind = GridKind::cartesian_xy;
  const double half = res.window_half_width, h = 2.0 * half / static_cast<double>(count);
  grid.axes = {{"x", "m", res.window_centre.x() - half + 0.5 * h, h, count},
               {"y", "m", res.window_centre.y() - half + 0.5 * h, h, count}};
  for (auto _ : state) {
    const SE2PositionDensity density(plan, row, 2.0);  // radial table included
    benchmark::DoNotOptimize(density.on_grid(grid));
  }
}
BENCHMARK(BM_LongChainGrid)
    ->RangeMultiplier(2)
    ->Range(50, 400)
    ->ArgName("count")
    ->Unit(benchmark::kMillisecond);

/// Identical links: the whole spectrum by plain products against repeated squaring, and the
/// position row by row products against squaring (calibrates the cost model's product speed).
void BM_RunPowersFullSpectrum(benchmark::State& state) {
  const auto factors = factorize(curl_chain(static_cast<int>(state.range(0))));
  SE2SpectrumPlan plan(20, RadialQuadrature::gauss_legendre(60.0, 4, 10));
  plan.set_threads(1);
  plan.set_run_power_policy(state.range(1) ? RunPowerPolicy::matrix_powers
                                           : RunPowerPolicy::row_products);
  plan.full_spectrum(factors);
  for (auto _ : state) benchmark::DoNotOptimize(plan.full_spectrum(factors));
}
BENCHMARK(BM_RunPowersFullSpectrum)
    ->ArgsProduct({{100, 1000}, {0, 1}})
    ->ArgNames({"links", "powers"})
    ->Unit(benchmark::kMillisecond);

void BM_RunPowersPositionRow(benchmark::State& state) {
  const auto factors = factorize(curl_chain(static_cast<int>(state.range(0))));
  SE2SpectrumPlan plan(static_cast<int>(state.range(1)),
                       RadialQuadrature::gauss_legendre(200.0, 4, 20));
  plan.set_threads(1);
  plan.set_run_power_policy(state.range(2) ? RunPowerPolicy::matrix_powers
                                           : RunPowerPolicy::row_products);
  plan.position_row(factors);
  for (auto _ : state) benchmark::DoNotOptimize(plan.position_row(factors));
}
BENCHMARK(BM_RunPowersPositionRow)
    ->ArgsProduct({{1000}, {8, 32, 63}, {0, 1}})
    ->ArgNames({"links", "M", "powers"})
    ->Unit(benchmark::kMillisecond);

/// References: Monte Carlo (per sample) and brute force (per pose) on the same chain family.
void BM_LongChainMonteCarlo(benchmark::State& state) {
  const SE2Chain chain = curl_chain(static_cast<int>(state.range(0)));
  std::vector<GridDensity> grids{make_cartesian_grid(-1.0, 1.0, 100, "m")};
  MonteCarloOptions options;
  options.samples = 100'000;
  options.threads = 1;
  for (auto _ : state) {
    monte_carlo(chain, grids, options);
    benchmark::DoNotOptimize(grids[0].values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(options.samples));
}
BENCHMARK(BM_LongChainMonteCarlo)
    ->Arg(10)
    ->Arg(100)
    ->Arg(1000)
    ->ArgName("links")
    ->Unit(benchmark::kMillisecond);

void BM_LongChainBruteForce(benchmark::State& state) {
  const auto factors = factorize(curl_chain(static_cast<int>(state.range(0))));
  std::vector<GridDensity> grids{make_cartesian_grid(-1.0, 1.0, 100, "m")};
  BruteForceOptions options;
  options.samples_per_factor = 16;
  options.threads = 1;
  for (auto _ : state) {
    brute_force(factors, grids, options);
    benchmark::DoNotOptimize(grids[0].values.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(std::pow(
                                                   16.0, static_cast<double>(state.range(0)))));
}
BENCHMARK(BM_LongChainBruteForce)
    ->DenseRange(2, 5)
    ->ArgName("links")
    ->Unit(benchmark::kMillisecond);

/// Monte Carlo samples for a given accuracy: on a grid of cells with probabilities q_i, a histogram
/// of N samples has E[L1 error] = sqrt(2 / pi) sum_i sqrt(q_i (1 - q_i) / N) (normal approximation
/// per cell). Counters: the samples that make it 1e-2 and 1e-3 on the 100 x 100 window of the
/// chain, with q_i from the Fourier density (point value x cell area).
void BM_MonteCarloMatchedAccuracy(benchmark::State& state) {
  const SE2Chain chain = curl_chain(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const Resolution res = choose_resolution(chain, kTolerance);
    SE2SpectrumPlan plan(res.band_limit, res.quadrature);
    GridDensity grid;
    grid.kind = GridKind::cartesian_xy;
    const double half = res.window_half_width, h = 2.0 * half / 100.0;
    grid.axes = {{"x", "m", res.window_centre.x() - half + 0.5 * h, h, 100},
                 {"y", "m", res.window_centre.y() - half + 0.5 * h, h, 100}};
    const GridDensity d =
        SE2PositionDensity(plan, plan.position_row(factorize(chain)), 2.0).on_grid(grid);
    double sum = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const double q = std::max(d.values[i], 0.0) * d.cell_measure(i);
      sum += std::sqrt(q * (1.0 - q));
    }
    const double root = std::sqrt(2.0 / std::numbers::pi) * sum;
    state.counters["samples_l1_1e-2"] = root * root / 1e-4;
    state.counters["samples_l1_1e-3"] = root * root / 1e-6;
  }
}
BENCHMARK(BM_MonteCarloMatchedAccuracy)
    ->Arg(100)
    ->Arg(1000)
    ->ArgName("links")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

/// The Gaussian methods on a 100-link chain: propagation and a 100 x 100 position grid.
void BM_LongChainGaussian(benchmark::State& state) {
  const SE2Chain chain = curl_chain(100);
  const auto order = state.range(0) ? GaussianOrder::second : GaussianOrder::first;
  const Resolution res = choose_resolution(chain, kTolerance);
  GridDensity grid;
  grid.kind = GridKind::cartesian_xy;
  const double half = res.window_half_width, h = 2.0 * half / 100.0;
  grid.axes = {{"x", "m", res.window_centre.x() - half + 0.5 * h, h, 100},
               {"y", "m", res.window_centre.y() - half + 0.5 * h, h, 100}};
  for (auto _ : state)
    benchmark::DoNotOptimize(gaussian_density(propagate_gaussian(chain, order), grid, 1));
}
BENCHMARK(BM_LongChainGaussian)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("second_order")
    ->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------------------------------------
/// Where the small-error Gaussian breaks down: L1 distances on the same grid between the Gaussian
/// methods, the Fourier density and Monte Carlo (1e7 samples, cell averages), as the joint
/// errors grow. Arm 0: the paper's three unit links at 30 deg, joint standard deviation `sd`
/// deg. Arm 1: the 100-link family above with end-orientation spread `sd` deg. Counters only
/// (one iteration); docs/performance.md tabulates them.
void BM_GaussianBreakdown(benchmark::State& state) {
  const bool long_chain = state.range(0) == 1;
  const double sd = static_cast<double>(state.range(1)) * kDeg;
  SE2Chain chain;
  if (long_chain) {
    const auto joint = std::make_shared<WrappedNormal>(WrappedNormal::standard(sd / 10.0));
    for (int i = 0; i < 100; ++i) chain.links.push_back({0.01, 1.8 * kDeg, joint});
  } else {
    const auto joint = std::make_shared<WrappedNormal>(WrappedNormal::standard(sd));
    for (int i = 0; i < 3; ++i) chain.links.push_back({1.0, 30.0 * kDeg, joint});
  }
  const auto factors = factorize(chain);
  for (auto _ : state) {
    // The exact answer: the chain's own resolution where its spectrum decays (smooth densities);
    // near the workspace edge (large errors on three links) a fixed M = 64, p_max = 80.
    int band = 64;
    RadialQuadrature quadrature = RadialQuadrature::gauss_legendre(80.0, 24, 20);
    try {
      const Resolution res = choose_resolution(chain, 1e-5);
      band = res.band_limit;
      quadrature = res.quadrature;
    } catch (const ResourceLimit&) {
    }
    const PositionMoments moments = position_moments(chain);
    const double half = std::min(5.0 * std::sqrt(moments.covariance.trace()), 1.05 * chain.reach());
    GridDensity grid;
    grid.kind = GridKind::cartesian_xy;
    const double h = 2.0 * half / 120.0;
    grid.axes = {{"x", "m", moments.mean.x() - half + 0.5 * h, h, 120},
                 {"y", "m", moments.mean.y() - half + 0.5 * h, h, 120}};
    grid.allocate();
    SE2SpectrumPlan plan(band, quadrature);
    const GridDensity fourier =
        SE2PositionDensity(plan, plan.position_row(factors), 3.0 * chain.reach()).on_grid(grid);
    const GridDensity first =
        gaussian_density(propagate_gaussian(factors, GaussianOrder::first), grid, 0);
    const GridDensity second =
        gaussian_density(propagate_gaussian(factors, GaussianOrder::second), grid, 0);
    std::vector<GridDensity> mc{grid};
    MonteCarloOptions options;
    options.samples = 10'000'000;
    options.seed = 5;
    monte_carlo(chain, mc, options);
    state.counters["M"] = band;
    state.counters["l1_first_fourier"] = l1_distance(first, fourier);
    state.counters["l1_second_fourier"] = l1_distance(second, fourier);
    state.counters["l1_first_mc"] = l1_distance(first, mc[0]);
    state.counters["l1_second_mc"] = l1_distance(second, mc[0]);
    state.counters["l1_fourier_mc"] = l1_distance(fourier, mc[0]);
    state.counters["fourier_mass"] = total_mass(fourier);
  }
}
BENCHMARK(BM_GaussianBreakdown)
    ->ArgsProduct({{0}, {2, 5, 10, 20, 30, 45}})
    ->ArgsProduct({{1}, {2, 5, 10, 20, 40, 80}})
    ->ArgNames({"arm", "sd_deg"})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace
