#include "kinerr/core/parallel.hpp"

#include <thread>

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
#ifdef _OPENMP
  if (requested > 0) return requested;
  const int procs = omp_get_num_procs();
  return procs > 0 ? procs : 1;
#else
  return 1;
#endif
}

}  // namespace kinerr
