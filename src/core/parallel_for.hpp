#pragma once
// Internal: a parallel loop over independent indices. Each index is handled by exactly one thread
// and nothing is reduced across indices, so the results do not depend on the thread count. The
// first exception thrown by a body is rethrown after the loop.
#include <cstddef>
#include <exception>
#include <mutex>

namespace kinerr::detail {

template <class Body>
void parallel_for(std::size_t count, int threads, Body&& body) {
#ifdef _OPENMP
  if (threads > 1 && count > 1) {
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto n = static_cast<long long>(count);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long long i = 0; i < n; ++i) {
      try {
        body(static_cast<std::size_t>(i));
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
    if (failure) std::rethrow_exception(failure);
    return;
  }
#else
  (void)threads;
#endif
  for (std::size_t i = 0; i < count; ++i) body(i);
}

}  // namespace kinerr::detail
