// The Fourier method at the paper's parameters (M = 10, p_k = 0.2 k, k = 1..300, three unit
// links at 30 deg, eq. 9 wrapped normals), one operation per benchmark. The "cached plan" case is
// the design loop: same grids and lengths, new error parameters every call.
#include <benchmark/benchmark.h>

#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"

namespace {

using namespace kinerr;

constexpr int kPaperBandLimit = 10;
RadialQuadrature paper_p_grid() { return RadialQuadrature::paper_uniform(0.2, 300); }
GridDensity paper_polar_grid() { return make_polar_grid(0.008, 0.016, 200, 360, "m"); }

void BM_LinkTransform(benchmark::State& state) {
  const auto factors = factorize(paper_chain(0.1, 1));
  for (auto _ : state) {
    const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());  // Bessel J_k(p L) included
    benchmark::DoNotOptimize(plan.full_spectrum(factors));
  }
}
BENCHMARK(BM_LinkTransform)->Unit(benchmark::kMicrosecond);

void BM_ThreeLinkProduct_Full(benchmark::State& state) {
  const auto factors = factorize(paper_chain(0.1, 3));
  const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
  plan.full_spectrum(factors);  // fill the Bessel cache
  for (auto _ : state) benchmark::DoNotOptimize(plan.full_spectrum(factors));
}
BENCHMARK(BM_ThreeLinkProduct_Full)->Unit(benchmark::kMicrosecond);

void BM_ThreeLinkProduct_PositionRow(benchmark::State& state) {
  const auto factors = factorize(paper_chain(0.1, 3));
  const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
  plan.position_row(factors);
  for (auto _ : state) benchmark::DoNotOptimize(plan.position_row(factors));
}
BENCHMARK(BM_ThreeLinkProduct_PositionRow)->Unit(benchmark::kMicrosecond);

/// Everything from scratch: plan, Bessel tables, chain product, polar synthesis (200 x 360).
void BM_PaperPolarMarginal_Uncached(benchmark::State& state) {
  const auto factors = factorize(paper_chain(0.1, 3));
  const GridDensity grid = paper_polar_grid();
  for (auto _ : state) {
    const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
    const SE2PolarSynthesis synthesis(plan, grid);
    benchmark::DoNotOptimize(synthesis.execute(plan.position_row(factors)));
  }
}
BENCHMARK(BM_PaperPolarMarginal_Uncached)->Unit(benchmark::kMicrosecond);

/// Design loop: plans reused, a new sigma^2 every iteration.
void BM_PaperPolarMarginal_CachedPlan(benchmark::State& state) {
  const GridDensity grid = paper_polar_grid();
  const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
  const SE2PolarSynthesis synthesis(plan, grid);
  double sigma2 = 0.1;
  plan.position_row(factorize(paper_chain(sigma2, 3)));
  for (auto _ : state) {
    sigma2 = sigma2 < 0.3 ? sigma2 + 1e-3 : 0.1;
    const auto factors = factorize(paper_chain(sigma2, 3));
    benchmark::DoNotOptimize(synthesis.execute(plan.position_row(factors)));
  }
}
BENCHMARK(BM_PaperPolarMarginal_CachedPlan)->Unit(benchmark::kMicrosecond);

/// The design loop writing into one output density (SE2PolarSynthesis::execute(row, out)).
void BM_PaperPolarMarginal_CachedPlanReusedOutput(benchmark::State& state) {
  const GridDensity grid = paper_polar_grid();
  const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
  const SE2PolarSynthesis synthesis(plan, grid);
  double sigma2 = 0.1;
  GridDensity out = synthesis.execute(plan.position_row(factorize(paper_chain(sigma2, 3))));
  for (auto _ : state) {
    sigma2 = sigma2 < 0.3 ? sigma2 + 1e-3 : 0.1;
    const auto factors = factorize(paper_chain(sigma2, 3));
    synthesis.execute(plan.position_row(factors), out);
    benchmark::DoNotOptimize(out.values.data());
  }
}
BENCHMARK(BM_PaperPolarMarginal_CachedPlanReusedOutput)->Unit(benchmark::kMicrosecond);

/// The synthesis alone (the position row fixed), and the row alone: where the cached time goes.
void BM_PaperPolarSynthesisOnly(benchmark::State& state) {
  const GridDensity grid = paper_polar_grid();
  const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
  const SE2PolarSynthesis synthesis(plan, grid);
  const Eigen::MatrixXcd row = plan.position_row(factorize(paper_chain(0.1, 3)));
  for (auto _ : state) benchmark::DoNotOptimize(synthesis.execute(row));
}
BENCHMARK(BM_PaperPolarSynthesisOnly)->Unit(benchmark::kMicrosecond);

/// The polar plan alone: the 660 000-value Bessel table of the synthesis (200 radii x 300 nodes x
/// 11 orders), the part of the uncached call that a cached plan saves.
void BM_PaperPolarSynthesisPlan(benchmark::State& state) {
  const GridDensity grid = paper_polar_grid();
  const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
  for (auto _ : state) {
    const SE2PolarSynthesis synthesis(plan, grid);
    benchmark::DoNotOptimize(&synthesis);
  }
}
BENCHMARK(BM_PaperPolarSynthesisPlan)->Unit(benchmark::kMicrosecond);

/// Cartesian 160 x 160 grid over [-3.2, 3.2]^2 (radial table + interpolation), from scratch.
void BM_PaperCartesianMarginal(benchmark::State& state) {
  const auto factors = factorize(paper_chain(0.1, 3));
  const GridDensity grid = make_cartesian_grid(-3.2, 3.2, 160, "m");
  for (auto _ : state) {
    const SE2SpectrumPlan plan(kPaperBandLimit, paper_p_grid());
    const SE2PositionDensity density(plan, plan.position_row(factors), 4.53);
    benchmark::DoNotOptimize(density.on_grid(grid));
  }
}
BENCHMARK(BM_PaperCartesianMarginal)->Unit(benchmark::kMillisecond);

}  // namespace
