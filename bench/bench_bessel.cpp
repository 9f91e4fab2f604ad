// Bessel tables: the library's hot path (J_n(p r) for the synthesis grid, J_k(p L) per link).
#include <benchmark/benchmark.h>

#include <cstddef>
#include <vector>

#include "kinerr/core/bessel.hpp"

namespace {

// n arguments evenly spread over (0, x_max]: the p_k r_j products of a synthesis grid cover the
// range about this evenly.
std::vector<double> spread(std::size_t n, double x_max) {
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = x_max * static_cast<double>(i + 1) / static_cast<double>(n);
  return x;
}

// state.range(0) = max_order, range(1) = number of arguments, range(2) = largest argument.
void BM_BesselTable(benchmark::State& state) {
  const int max_order = static_cast<int>(state.range(0));
  const auto args =
      spread(static_cast<std::size_t>(state.range(1)), static_cast<double>(state.range(2)));
  for (auto _ : state) {
    kinerr::BesselTable table(max_order, args);
    benchmark::DoNotOptimize(table.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(1));
}
// 300 p values x 200 radii, orders up to 10 (the paper's band limit).
BENCHMARK(BM_BesselTable)->Args({10, 60000, 192})->Unit(benchmark::kMicrosecond);
// One link: x = p L for 300 p values up to 60, orders up to 2M = 20.
BENCHMARK(BM_BesselTable)->Args({20, 300, 60})->Unit(benchmark::kMicrosecond);
// A wider angular band on the synthesis grid.
BENCHMARK(BM_BesselTable)->Args({40, 60000, 192})->Unit(benchmark::kMicrosecond);

// One argument, many orders: the transition and decaying regimes dominate.
void BM_BesselOrdersHighOrder(benchmark::State& state) {
  const int max_order = static_cast<int>(state.range(0));
  const double x = static_cast<double>(state.range(1));
  std::vector<double> out(static_cast<std::size_t>(max_order) + 1);
  for (auto _ : state) {
    kinerr::bessel_j_orders(max_order, x, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_BesselOrdersHighOrder)->Args({120, 100})->Args({1000, 50})->Args({120, 100000});

}  // namespace
