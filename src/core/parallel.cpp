#include "kinerr/core/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include "core/parallel_for.hpp"
#include "kinerr/core/errors.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace kinerr {

bool parallel_enabled() {
#ifdef _OPENMP
  return true;
#else
  return false;
#endif
}

int resolve_threads(int requested) {
  if (requested < 0) throw InvalidInput("threads", "must be >= 0 (0: all cores)");
  if (requested > 0) return requested;
#ifdef _OPENMP
  const int procs = omp_get_num_procs();
#else
  const int procs = static_cast<int>(std::thread::hardware_concurrency());
#endif
  return procs > 0 ? procs : 1;
}

namespace detail {

void parallel_for_erased(std::size_t count, int threads, void (*call)(void*, std::size_t),
                         void* body) {
  std::exception_ptr failure;
  std::mutex failure_mutex;
  std::atomic<bool> failed{false};
  const auto run = [&](std::size_t i) {
    if (failed.load(std::memory_order_relaxed)) return;
    try {
      call(body, i);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  };
#ifdef _OPENMP
  const auto n = static_cast<long long>(count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long long i = 0; i < n; ++i) run(static_cast<std::size_t>(i));
#else
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i; (i = next.fetch_add(1, std::memory_order_relaxed)) < count;) run(i);
  };
  const std::size_t workers = std::min(count, static_cast<std::size_t>(std::max(threads, 1)));
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) {
    try {
      pool.emplace_back(worker);
    } catch (const std::system_error&) {
      break;  // fewer threads than asked: those started (and this one) take all the indices
    }
  }
  worker();
  for (auto& t : pool) t.join();
#endif
  if (failure) std::rethrow_exception(failure);
}

}  // namespace detail
}  // namespace kinerr
