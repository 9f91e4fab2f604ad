// kinerr's shared internal kernels: the one parallel loop (core/parallel_for.hpp), the one fast
// sincos (core/sincos.hpp) and the one corner-radius helper (core/grid.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <numbers>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/parallel_for.hpp"
#include "core/sincos.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/core/parallel.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;

TEST(ParallelFor, UsesExactlyTheThreadsAskedFor) {
  for (int threads : {1, 2, 3, 5}) {
    // The first body on each thread waits until `threads` bodies have started: with fewer
    // threads the wait times out and too few ids are seen; with more, too many.
    std::mutex mutex;
    std::set<std::thread::id> ids;
    std::atomic<int> arrived{0};
    const std::size_t count = 8 * static_cast<std::size_t>(threads);
    detail::parallel_for(count, threads, [&](std::size_t) {
      ++arrived;
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
      while (arrived.load() < threads && std::chrono::steady_clock::now() < deadline)
        std::this_thread::yield();
      const std::lock_guard<std::mutex> lock(mutex);
      ids.insert(std::this_thread::get_id());
    });
    EXPECT_EQ(ids.size(), static_cast<std::size_t>(threads)) << threads << " threads";
    if (threads == 1) EXPECT_EQ(*ids.begin(), std::this_thread::get_id());
  }
}

TEST(ParallelFor, EveryIndexRunsOnceAndResultsDoNotDependOnTheThreadCount) {
  constexpr std::size_t kCount = 1000;
  const auto compute = [&](int threads) {
    std::vector<double> out(kCount);
    std::vector<std::atomic<int>> visits(kCount);
    detail::parallel_for(kCount, threads, [&](std::size_t i) {
      double sum = 0.0;  // a sum whose rounding depends on its order, computed per index
      for (int k = 1; k <= 200; ++k) sum += std::sin(static_cast<double>(i) * k) / k;
      out[i] = sum;
      ++visits[i];
    });
    for (std::size_t i = 0; i < kCount; ++i) EXPECT_EQ(visits[i].load(), 1) << "index " << i;
    return out;
  };
  const std::vector<double> serial = compute(1);
  for (int threads : {2, 3, 8}) EXPECT_EQ(compute(threads), serial) << threads << " threads";
}

TEST(ParallelFor, CarriesAWorkersExceptionToTheCaller) {
  for (int threads : {1, 2, 4}) {
    std::atomic<int> ran{0};
    try {
      detail::parallel_for(200, threads, [&](std::size_t i) {
        ++ran;
        if (i == 7) throw InvalidInput("field", "index 7 fails");
      });
      ADD_FAILURE() << "no exception with " << threads << " threads";
    } catch (const InvalidInput& e) {  // the thrown type itself, not a wrapper
      EXPECT_NE(std::string(e.what()).find("index 7 fails"), std::string::npos);
    }
    EXPECT_GE(ran.load(), 8);
    // Several failing bodies: one of their exceptions arrives, the loop still returns.
    EXPECT_THROW(detail::parallel_for(50, threads,
                                      [](std::size_t i) {
                                        if (i % 3 == 0) throw std::runtime_error("every third");
                                      }),
                 std::runtime_error);
  }
}

TEST(ParallelFor, ResolveThreads) {
  EXPECT_EQ(resolve_threads(3), 3);
  EXPECT_GE(resolve_threads(0), 1);
  EXPECT_THROW(resolve_threads(-1), InvalidInput);
}

TEST(SinCos, WithinFourUnitsOfTheLastPlace) {
  // Absolute error of values of magnitude <= 1 against the 64-bit-mantissa long double sin/cos
  // (an independent reference, 2^11 times finer than a double): the bound in core/sincos.hpp.
  constexpr double kTolerance = 4.0 * 0x1.0p-53;
  double worst = 0.0;
  const auto check = [&](double t) {
    double s, c;
    detail::sincos_fast(t, s, c);
    const long double lt = t;
    worst = std::max({worst, static_cast<double>(std::fabs(s - std::sin(lt))),
                      static_cast<double>(std::fabs(c - std::cos(lt)))});
  };
  for (int i = -200000; i <= 200000; ++i) check(i * (pi / 200000.0));  // [-pi, pi]
  for (int k = -64; k <= 64; ++k)  // table boundaries k pi/64 and their neighbours
    for (double t :
         {k * pi / 64, std::nextafter(k * pi / 64, 10.0), std::nextafter(k * pi / 64, -10.0)})
      check(t);
  for (int i = -20000; i <= 20000; ++i) check(i * 4.99999);  // out to the reduced range, 1e5
  for (double t : {1e-300, -1e-300, 0.0, -0.0, 10.0, -37.5, 1234.5678, 99999.9, -99999.9}) check(t);
  char worst_text[32];
  std::snprintf(worst_text, sizeof worst_text, "%.3g", worst);
  RecordProperty("worst_error", worst_text);
  EXPECT_LE(worst, kTolerance);
  double s, c;
  detail::sincos_fast(1e7, s, c);  // beyond the reduced range: the C library
  EXPECT_EQ(s, std::sin(1e7));
  EXPECT_EQ(c, std::cos(1e7));
  detail::sincos_fast(std::nan(""), s, c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(CornerRadius, RectanglesAndGrids) {
  // Corners (-1, -2), (-1, 1), (3, -2), (3, 1): farthest from the origin is (3, -2).
  EXPECT_DOUBLE_EQ(corner_radius(-1.0, 3.0, -2.0, 1.0), std::sqrt(13.0));
  // From (1, 0): (-1, -2) and (3, -2) at sqrt(8).
  EXPECT_DOUBLE_EQ(corner_radius(-1.0, 3.0, -2.0, 1.0, 1.0, 0.0), std::sqrt(8.0));
  // Four cells per axis on [-1, 1]: centres at +-0.75, cell edges at +-1.
  const GridDensity grid = make_cartesian_grid(-1.0, 1.0, 4, "m");
  EXPECT_DOUBLE_EQ(corner_radius(grid, false), 0.75 * std::numbers::sqrt2);
  EXPECT_DOUBLE_EQ(corner_radius(grid, true), std::numbers::sqrt2);
  EXPECT_DOUBLE_EQ(corner_radius(grid, true, 1.0, 1.0), std::sqrt(8.0));
  EXPECT_THROW(corner_radius(make_orientation_grid(8), false), InvalidInput);
}

}  // namespace
