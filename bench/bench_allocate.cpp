// `kinerr allocate` on examples/allocate-paper-arm.yaml (docs/performance.md, "Tolerance
// allocation"): the paper's arm over 100 poses, three joint spreads, the certificate at the
// binding poses; the target is <= 30 s on 2 cores. Real time and process CPU time.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "kinerr/app/allocate.hpp"

namespace {

void BM_AllocatePaperArm100Poses(benchmark::State& state) {
  const auto path = std::filesystem::path(__FILE__).parent_path().parent_path() / "examples" /
                    "allocate-paper-arm.yaml";
  const kinerr::AllocateConfig config = kinerr::load_allocate_config(path);
  for (auto _ : state) {
    const kinerr::AllocationResult r = kinerr::allocate(config);
    if (!r.certified()) state.SkipWithError("the certificate does not hold");
    state.counters["pose_evaluations"] = static_cast<double>(r.evaluations);
    benchmark::DoNotOptimize(r.best.cost);
  }
}
BENCHMARK(BM_AllocatePaperArm100Poses)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->Repetitions(2)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
