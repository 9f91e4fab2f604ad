#pragma once
// Thread counts. kinerr's Fourier stages (p-node loops, grid syntheses) run on OpenMP threads when
// built with KINERR_ENABLE_OPENMP (the default); each node or grid point is computed by exactly one
// thread in a fixed order, so results are bit-identical for every thread count.

namespace kinerr {

/// True if this build of kinerr runs its Fourier stages on several threads.
bool parallel_enabled();

/// The thread count kinerr uses when asked for `requested`: requested itself if > 0, all hardware
/// threads for 0; always 1 without OpenMP. @throws InvalidInput if requested < 0.
int resolve_threads(int requested);

}  // namespace kinerr
