#pragma once
// Thread counts. kinerr's parallel stages (p-node loops, grid syntheses, samplers, exact densities,
// queries) share one loop (src/core/parallel_for.hpp): on OpenMP threads when built with
// KINERR_ENABLE_OPENMP (the default), on std::threads otherwise. Each node, grid point or block is
// computed by exactly one thread, so results are bit-identical for every thread count.

namespace kinerr {

/// True if this build of kinerr runs its parallel stages on OpenMP's thread pool.
bool parallel_enabled();

/// The thread count kinerr uses when asked for `requested`: requested itself if > 0, all hardware
/// threads for 0. @throws InvalidInput if requested < 0.
int resolve_threads(int requested);

}  // namespace kinerr
