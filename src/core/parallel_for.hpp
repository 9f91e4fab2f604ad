#pragma once
// Internal: kinerr's one parallel loop. Each index is handled by exactly one thread and nothing
// is reduced across indices, so the results do not depend on the thread count. The loop uses at
// most `threads` threads (the caller's among them): OpenMP's pool in an OpenMP build, std::thread
// otherwise. The first exception a body throws is rethrown to the caller after the loop; indices
// not yet started when it was thrown are skipped.
#include <cstddef>
#include <memory>
#include <type_traits>

namespace kinerr::detail {

/// The loop behind parallel_for(): calls call(body, i) for each i in [0, count).
void parallel_for_erased(std::size_t count, int threads, void (*call)(void*, std::size_t),
                         void* body);

/// Runs body(i) for each i in [0, count) on up to `threads` threads (a resolved count, e.g. from
/// resolve_threads(); <= 1 runs the loop here, in order).
template <class Body>
void parallel_for(std::size_t count, int threads, Body&& body) {
  if (threads <= 1 || count <= 1) {
    for (std::size_t i = 0; i < count; ++i) body(i);
    return;
  }
  using Stored = std::remove_reference_t<Body>;
  parallel_for_erased(
      count, threads, [](void* b, std::size_t i) { (*static_cast<Stored*>(b))(i); },
      const_cast<void*>(static_cast<const void*>(std::addressof(body))));
}

}  // namespace kinerr::detail
