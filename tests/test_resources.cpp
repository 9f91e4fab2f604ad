// The cost model and the limits (docs/resources.md, rules R-*), and progress reports.
// No test here asserts on a duration: estimates of time are checked for the field they name and
// the limits they are compared with, memory estimates against the sizes of what a run allocates.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include "kinerr/app/config.hpp"
#include "kinerr/app/resources.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/progress.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "planar_examples.hpp"

namespace kinerr {
namespace {

using ::testing::HasSubstr;

/// The paper's arm with small grids and no outputs: every method cheap.
RunConfig small_config() {
  RunConfig c = paper_run_config(0.1);
  c.outputs = {false, false, false};
  c.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 24, 20};
  c.polar = PolarGridSpec{3.2, 20, 36};
  c.orientation = OrientationGridSpec{36, std::nullopt};
  c.full = FullGridSpec{CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 8, 10}, 12};
  c.brute_force->samples_per_factor = 12;
  c.monte_carlo->samples = 20000;
  c.gaussian_first_order = true;
  c.exact = true;
  return c;
}

std::string refusal(const RunConfig& config) {
  try {
    check_resources(estimate_run(config), config);
  } catch (const ResourceLimit& e) {
    return e.what();
  }
  return "";
}

// ----- estimates against what a run allocates -------------------------------------------------

TEST(ResourceEstimate, ResultDensitiesAreCountedExactly) {
  // The estimate counts one array of doubles per method and grid (the exact reference skips no
  // grid of a 3R chain): equal to the bytes of the densities the run returns.
  const RunConfig config = small_config();
  const RunResult result = execute_run(config);
  double actual = 0.0;
  for (const auto& [method, grids] : result.densities)
    for (const auto& [name, density] : grids)
      actual += static_cast<double>(density.values.size() * sizeof(double));
  EXPECT_EQ(estimate_run(config).result_bytes(), actual);
}

TEST(ResourceEstimate, WholeSpectrumWithinAFactorOfItsSize) {
  // The estimate holds the whole spectrum three times (the product and its temporaries); the
  // spectrum itself is nodes x (2M+1)^2 complex values, so 1 <= estimate / actual <= 4.
  constexpr double kMaxOverestimate = 4.0;
  RunConfig config = small_config();
  config.fourier_spec.band_limit = 12;
  const SE2SpectrumPlan plan(config.fourier_spec.band_limit, config.fourier_spec.quadrature);
  const auto spectrum = plan.full_spectrum(factorize(config.chain));
  double actual = 0.0;
  for (const auto& m : spectrum)
    actual += static_cast<double>(m.size()) * sizeof(std::complex<double>);
  double estimated = 0.0;
  for (const CostTerm& t : estimate_run(config).terms)
    if (t.what.find("whole spectrum") != std::string::npos) estimated += t.bytes;
  EXPECT_GE(estimated, actual);
  EXPECT_LE(estimated, kMaxOverestimate * actual);
}

TEST(ResourceEstimate, MonteCarloCountArraysCounted) {
  // Monte Carlo's own memory: one count array per thread plus the merged weights, 8 bytes per
  // cell: with T threads, (T + 1) x cells x 8 bytes, the grid's result and template retained.
  RunConfig config = small_config();
  config.fourier = config.exact = config.gaussian_first_order = false;
  config.brute_force.reset();
  config.polar.reset();
  config.orientation.reset();
  config.full.reset();
  config.threads = 2;
  config.monte_carlo->samples = 4 * kMonteCarloBlockSize;  // enough blocks for both threads
  const double cells = 24.0 * 20.0;
  const RunEstimate estimate = estimate_run(config);
  double own = 0.0;
  for (const CostTerm& t : estimate.terms)
    if (t.method == "monte_carlo" && !t.retained) own += t.bytes;
  EXPECT_EQ(own, 3.0 * (cells + 1.0) * 8.0);
  EXPECT_EQ(estimate.result_bytes(), cells * 8.0);
}

}  // namespace
}  // namespace kinerr

// Live and peak bytes allocated through the global operator new (every std::vector, hence every
// grid, count array and running sum), with a 16-byte header holding the size. Unlike the
// resident set this is the program's own memory, the same with and without sanitizers.
namespace {
std::atomic<long long> g_live_bytes{0}, g_peak_bytes{0};
constexpr std::size_t kHeader = 16;

void* counted_allocate(std::size_t size) noexcept {
  auto* block = static_cast<unsigned char*>(std::malloc(size + kHeader));
  if (!block) return nullptr;
  *reinterpret_cast<std::size_t*>(block) = size;
  const long long live = g_live_bytes += static_cast<long long>(size);
  long long peak = g_peak_bytes.load();
  while (live > peak && !g_peak_bytes.compare_exchange_weak(peak, live)) {
  }
  return block + kHeader;
}
void counted_free(void* p) noexcept {
  if (!p) return;
  auto* block = static_cast<unsigned char*>(p) - kHeader;
  g_live_bytes -= static_cast<long long>(*reinterpret_cast<std::size_t*>(block));
  std::free(block);
}
void* counted_allocate_or_throw(std::size_t size) {
  if (void* p = counted_allocate(size)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) { return counted_allocate_or_throw(size); }
void* operator new[](std::size_t size) { return counted_allocate_or_throw(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return counted_allocate(size);
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counted_allocate(size);
}
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_free(p); }

namespace kinerr {
namespace {

TEST(ResourceEstimate, PeakMemoryOfALargeGridBracketsTheMeasuredPeak) {
  // A 1500 x 1500 grid (18 MB per array) for Monte Carlo and brute force on one thread: the peak
  // of the bytes live through operator new during the run, above those live before it, must not
  // exceed the estimate, and the estimate (which also counts the .npy buffer the CLI would format)
  // must not exceed it by more than kMaxOverestimate. kAllocatorSlack: small allocations the
  // model does not count.
  constexpr double kMaxOverestimate = 2.5;
  constexpr double kAllocatorSlack = 1.2;
  RunConfig config = small_config();
  config.fourier = config.exact = config.gaussian_first_order = false;
  config.polar.reset();
  config.orientation.reset();
  config.full.reset();
  config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 1500, 1500};
  config.threads = 1;
  config.monte_carlo->threads = config.brute_force->threads = 1;
  const double estimated = estimate_run(config).peak_bytes;
  const long long baseline = g_live_bytes.load();
  g_peak_bytes = baseline;
  const RunResult result = execute_run(config);
  const double growth = static_cast<double>(g_peak_bytes.load() - baseline);
  std::printf("peak memory: measured growth %.4g bytes, estimate %.4g bytes\n", growth, estimated);
  EXPECT_LE(growth, kAllocatorSlack * estimated) << "measured " << growth << " bytes";
  EXPECT_GE(growth * kMaxOverestimate, estimated) << "measured " << growth << " bytes";
}

// ----- refusals ---------------------------------------------------------------------------------

TEST(ResourceLimits, GridBeyondTheFixedCap) {  // R-grid-values
  RunConfig config = small_config();
  config.full = FullGridSpec{CartesianGridSpec{-2, 2, -2, 2, 4000, 4000}, 720};
  const std::string message = refusal(config);
  EXPECT_THAT(message, HasSubstr("grids.full: 4000 x 4000 x 720"));
  EXPECT_THAT(message, HasSubstr("2^28"));
  EXPECT_THROW(execute_run(config), ResourceLimit);
}

TEST(ResourceLimits, MemoryBeyondTheLimitNamesTheGrid) {  // R-memory
  RunConfig config = small_config();
  config.exact = false;
  config.full = FullGridSpec{CartesianGridSpec{-2, 2, -2, 2, 400, 400}, 180};  // 230 MB per array
  config.limits.max_memory_bytes = 500e6;
  const RunEstimate estimate = estimate_run(config);
  ASSERT_GT(estimate.peak_bytes, 500e6);
  const std::string message = refusal(config);
  EXPECT_THAT(message, HasSubstr("grids.full: 400 x 400 x 180 values"));
  EXPECT_THAT(message, HasSubstr("make the run need ~" + format_bytes(estimate.peak_bytes)));
  EXPECT_THAT(message, HasSubstr("more than the limit 500 MB"));
  EXPECT_THAT(message, HasSubstr("limits.max_memory_gb"));
  EXPECT_THROW(execute_run(config), ResourceLimit);
  config.limits.max_memory_bytes = 2.0 * estimate.peak_bytes;  // raised: accepted
  EXPECT_NO_THROW(check_resources(estimate, config));
}

TEST(ResourceLimits, MemoryOfTheWholeSpectrumNamesTheBandLimit) {  // R-memory
  RunConfig config = small_config();
  config.exact = false;
  config.brute_force.reset();
  config.monte_carlo.reset();
  config.fourier_spec.band_limit = 512;  // 1025^2 x 300 complex values: 5 GB
  config.limits.max_memory_bytes = 1e9;
  const std::string message = refusal(config);
  EXPECT_THAT(message, HasSubstr("fourier.band_limit: the whole spectrum for grids.full"));
  EXPECT_THAT(message, HasSubstr("more than the limit 1 GB"));
}

TEST(ResourceLimits, DefaultMemoryLimitIsHalfThePhysicalMemory) {  // R-memory
  EXPECT_GT(physical_memory_bytes(), 0u);
  EXPECT_EQ(ResourceLimits{}.memory_bytes(),
            kDefaultMemoryFraction * static_cast<double>(physical_memory_bytes()));
  EXPECT_EQ(ResourceLimits{}.max_seconds, kDefaultMaxSeconds);
}

TEST(ResourceLimits, MonteCarloTimeBeyondTheLimit) {  // R-time
  RunConfig config = small_config();
  config.monte_carlo->samples = std::uint64_t{1} << 39;
  const RunEstimate estimate = estimate_run(config);
  ASSERT_GT(estimate.seconds, kDefaultMaxSeconds);
  const std::string message = refusal(config);
  EXPECT_THAT(message,
              HasSubstr("methods.monte_carlo.samples: 5.5e+11 samples x 3 random factors take ~" +
                        format_seconds(estimate.method_seconds("monte_carlo"))));
  EXPECT_THAT(message, HasSubstr("more than the limit 1 h"));
  EXPECT_THAT(message, HasSubstr("limits.max_seconds"));
  config.limits.max_seconds = 2.0 * estimate.seconds;
  EXPECT_NO_THROW(check_resources(estimate, config));
}

TEST(ResourceLimits, BruteForceTimeBeyondTheLimit) {  // R-time
  RunConfig config = small_config();
  config.brute_force->samples_per_factor = 2000;  // 8e9 poses
  config.limits.max_seconds = 60;
  EXPECT_THAT(refusal(config),
              HasSubstr("methods.brute_force.samples_per_joint: 2000^3 = 8e+09 poses take ~"));
  EXPECT_THROW(execute_run(config), ResourceLimit);
}

TEST(ResourceLimits, FourierTimeBeyondTheLimit) {  // R-time
  RunConfig config = small_config();
  config.exact = false;
  config.brute_force.reset();
  config.monte_carlo.reset();
  config.full.reset();
  config.chain = paper_chain(0.1, 200);  // 200 links
  config.fourier_spec.band_limit = 400;
  config.fourier_spec.quadrature = RadialQuadrature::gauss_legendre(400.0, 400, 10);
  config.limits.max_seconds = 10;
  EXPECT_THAT(
      refusal(config),
      HasSubstr("fourier.band_limit: the spectrum row (M = 400, 4000 p nodes, 200 links) take ~"));
}

TEST(ResourceLimits, MonteCarloSamplesBeyondTheFixedCap) {  // R-mc-samples
  RunConfig config = small_config();
  config.monte_carlo->samples = (std::uint64_t{1} << 40) + 1;
  config.limits.max_seconds = 1e30;
  EXPECT_THAT(
      refusal(config),
      HasSubstr(
          "methods.monte_carlo.samples: 1099511627777 samples exceed kinerr's limit of 2^40"));
}

TEST(ResourceLimits, BruteForcePosesBeyondTheFixedCap) {  // R-bf-poses
  RunConfig config = small_config();
  config.brute_force->samples_per_factor = 5000;  // 1.25e11 > 2^36
  config.limits.max_seconds = 1e30;
  EXPECT_THAT(refusal(config), HasSubstr("methods.brute_force.samples_per_joint: 5000^3 = 1.25e+11 "
                                         "poses exceed kinerr's limit of 2^36"));
}

constexpr const char* kYaml = R"(units: {length: m, angle: deg}
chain:
  links:
    - {length: 1, joint_error: {family: wrapped_normal, stddev: 5}}
grids:
  orientation: {count: 8}
)";

TEST(ResourceLimits, ConfigKeysSetTheLimits) {  // R-limits-config
  const RunConfig config = parse_run_config(
      std::string(kYaml) + "limits: {max_memory_gb: 2.5, max_seconds: 20}\n", "limits.yaml");
  EXPECT_EQ(config.limits.max_memory_bytes, 2.5e9);
  EXPECT_EQ(config.limits.max_seconds, 20.0);
  EXPECT_EQ(parse_run_config(kYaml, "defaults.yaml").limits.max_memory_bytes,
            0.0);  // 0: the default
}

TEST(ResourceLimits, ConfigKeysAreChecked) {  // R-limits-config
  for (const auto& [text, needle] : std::vector<std::pair<std::string, std::string>>{
           {"limits: {max_memory_gb: -1}\n", "limits.max_memory_gb"},
           {"limits: {max_seconds: 0}\n", "limits.max_seconds"},
           {"limits: {max_threads: 3}\n", "limits.max_threads"}}) {
    try {
      parse_run_config(std::string(kYaml) + text, "bad.yaml");
      ADD_FAILURE() << "accepted " << text;
    } catch (const ConfigError& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr(needle));
    }
  }
}

// ----- progress
// -----------------------------------------------------------------------------------

struct Recorder {
  std::mutex mutex;
  std::vector<ProgressUpdate> updates;
  std::vector<std::string> tasks;
  std::atomic<int> concurrent{0};
  bool overlapped = false;
  ProgressCallback callback() {
    return [this](const ProgressUpdate& u) {
      if (concurrent.fetch_add(1) != 0) overlapped = true;
      {
        std::lock_guard lock(mutex);
        updates.push_back(u);
        tasks.emplace_back(u.task);
      }
      concurrent.fetch_sub(1);
    };
  }
  /// Every task's reports: start at 0, never decrease, end at total.
  void expect_well_formed() const {
    EXPECT_FALSE(overlapped);
    ASSERT_FALSE(updates.empty());
    for (std::size_t i = 0; i < updates.size(); ++i) {
      const bool first = i == 0 || tasks[i] != tasks[i - 1];
      const bool last = i + 1 == updates.size() || tasks[i + 1] != tasks[i];
      if (first) EXPECT_EQ(updates[i].done, 0u) << tasks[i];
      if (!first) EXPECT_GE(updates[i].done, updates[i - 1].done) << tasks[i];
      if (last) EXPECT_EQ(updates[i].done, updates[i].total) << tasks[i];
      EXPECT_LE(updates[i].done, updates[i].total);
    }
  }
};

TEST(Progress, TrackerIsMonotoneFromManyThreads) {
  Recorder recorder;
  constexpr std::uint64_t kPerThread = 20000;
  constexpr int kThreads = 4;
  {
    ProgressTracker tracker(recorder.callback(), "work", kPerThread * kThreads);
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
      threads.emplace_back([&] {
        for (std::uint64_t i = 0; i < kPerThread; ++i) tracker.advance(1);
      });
    for (auto& t : threads) t.join();
    tracker.finish();
    tracker.finish();  // a second finish reports nothing
  }
  recorder.expect_well_formed();
  EXPECT_LE(recorder.updates.size(), 1002u);  // at most one report per 1/1000 plus first and last
  EXPECT_EQ(recorder.updates.back().total, kPerThread * kThreads);
}

TEST(Progress, ThrowingCallbackEndsItsReportsOnly) {
  int calls = 0;
  ProgressTracker tracker([&](const ProgressUpdate&) { ++calls, throw std::runtime_error("no"); },
                          "work", 10);
  tracker.advance(10);
  tracker.finish();
  EXPECT_EQ(calls, 1);  // the first report threw; nothing after it
}

TEST(Progress, MonteCarloReportsEverySampleAndKeepsItsResult) {
  const SE2Chain chain = paper_chain(0.1, 3);
  const auto run = [&](int threads, ProgressCallback progress) {
    std::vector<GridDensity> grids{make_cartesian_grid(-3.2, 3.2, 40, "m"),
                                   make_orientation_grid(36)};
    MonteCarloOptions options{300'000, 7, threads, std::move(progress)};
    monte_carlo(chain, grids, options);
    return grids;
  };
  Recorder recorder;
  const auto plain = run(1, {});
  const auto reported = run(2, recorder.callback());
  recorder.expect_well_formed();
  EXPECT_EQ(recorder.updates.back().total, 300'000u);
  EXPECT_EQ(recorder.tasks.front(), "monte_carlo");
  for (std::size_t k = 0; k < plain.size(); ++k) EXPECT_EQ(plain[k].values, reported[k].values);
}

TEST(Progress, BruteForceReportsEveryPoseAndKeepsItsResult) {
  const auto factors = factorize(paper_chain(0.1, 3));
  const auto run = [&](int threads, ProgressCallback progress) {
    std::vector<GridDensity> grids{make_cartesian_grid(-3.2, 3.2, 40, "m")};
    BruteForceOptions options{40, threads, std::move(progress)};
    brute_force(factors, grids, options);
    return grids;
  };
  Recorder recorder;
  const auto plain = run(1, {});
  const auto reported = run(2, recorder.callback());
  recorder.expect_well_formed();
  EXPECT_EQ(recorder.updates.back().total, 64'000u);
  EXPECT_EQ(plain[0].values, reported[0].values);
}

TEST(Progress, RunReportsEachMethodAndKeepsItsResult) {
  const RunConfig config = small_config();
  Recorder recorder;
  const RunResult plain = execute_run(config);
  const RunResult reported = execute_run(config, recorder.callback());
  recorder.expect_well_formed();
  for (const char* task :
       {"fourier", "exact", "brute_force", "monte_carlo", "gaussian_first_order"})
    EXPECT_NE(std::find(recorder.tasks.begin(), recorder.tasks.end(), task), recorder.tasks.end())
        << task;
  for (const auto& [method, grids] : plain.densities)
    for (const auto& [name, density] : grids)
      EXPECT_EQ(density.values, reported.densities.at(method, name).values)
          << to_string(method) << " " << to_string(name);
}

}  // namespace
}  // namespace kinerr

namespace kinerr {
namespace {

TEST(ResourceEstimate, ExamplesAndThePaperAreAccepted) {
  // What kinerr ships must run under the default limits; print the estimates for the docs.
  std::vector<std::pair<std::string, RunConfig>> configs{{"paper 0.1", paper_run_config(0.1)},
                                                         {"paper 0.3", paper_run_config(0.3)}};
  for (const auto& example :
       kinerr::testing::planar_examples(std::filesystem::path(KINERR_SOURCE_DIR) / "examples"))
    configs.emplace_back(example.filename().string(), load_run_config(example));
  ASSERT_GT(configs.size(), 2u);
  for (const auto& [name, config] : configs) {
    const RunEstimate estimate = estimate_run(config);
    std::printf("%-28s peak %-10s time %s\n", name.c_str(),
                format_bytes(estimate.peak_bytes).c_str(),
                format_seconds(estimate.seconds).c_str());
    EXPECT_NO_THROW(check_resources(estimate, config)) << name;
  }
}

}  // namespace
}  // namespace kinerr
