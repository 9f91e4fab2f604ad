// The spatial examples against an independent Monte Carlo at full size (tests/
// spatial_example_check.hpp; docs/validation.md "Spatial examples"): each example run with its own
// seed and `samples` draws, every query answer and radius beside a second sampler call of
// `samples` draws with another seed (reference_seed + example index), |z| from both standard errors
// against the Bonferroni limit (family-wise 1e-3 over all comparisons). Prints a Markdown table and
// a summary line; exit 1 when a comparison exceeds the limit.
//   kinerr_spatial_examples_tool [samples=10000000] [reference_seed=99991]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "spatial_example_check.hpp"

int main(int argc, char** argv) {
  using namespace kinerr;
  const std::size_t samples = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 10'000'000;
  const std::uint64_t reference_seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 99991;
  const char* examples[] = {"ur5",       "ur5-large",     "panda", "panda-realistic",
                            "arm7-urdf", "arm7-realistic"};
  struct Row {
    std::string example;
    testing::SpatialComparison c;
  };
  std::vector<Row> rows;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < std::size(examples); ++k) {
    const char* name = examples[k];
    SpatialRunConfig c =
        load_spatial_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + name + ".yaml");
    c.monte_carlo.samples = samples;
    c.gaussian_orders = {};
    c.so3_axis_map = false;
    // Each example's reference has its own seed (reference_seed + k), never the run's.
    const std::uint64_t seed = reference_seed + k;
    if (c.monte_carlo.seed == seed) c.monte_carlo.seed += 1000;
    const SpatialRunResult r = execute_spatial_run(c);
    for (const auto& x : testing::compare_with_independent_monte_carlo(r, samples, seed))
      rows.push_back({name, x});
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double limit = testing::spatial_two_sided_quantile(1e-3 / static_cast<double>(rows.size()));
  std::printf("| example | answer | run | independent | z |\n|---|---|---|---|---|\n");
  double worst = 0.0;
  for (const auto& row : rows) {
    const auto& x = row.c;
    worst = std::max(worst, std::abs(x.z()));
    std::printf("| %s | %s | %.6f +- %.6f | %.6f +- %.6f | %+.2f |\n", row.example.c_str(),
                x.what.c_str(), x.run, x.run_se, x.reference, x.reference_se, x.z());
  }
  std::printf(
      "\n%zu comparisons, %zu samples each side, max |z| %.2f, Bonferroni limit %.2f, "
      "%.0f s\n",
      rows.size(), samples, worst, limit, seconds);
  return worst < limit ? 0 : 1;
}
