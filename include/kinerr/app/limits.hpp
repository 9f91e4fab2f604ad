#pragma once
// The memory and time a run may use (configuration keys limits.*, CLI --max-memory-gb and
// --max-seconds), and the machine's memory they default to. resources.hpp checks estimates
// against them.
#include <cstdint>

namespace kinerr {

/// Default time limit of a run: one hour.
inline constexpr double kDefaultMaxSeconds = 3600.0;
/// Default memory limit: this fraction of the machine's physical memory (physical_memory_bytes()).
inline constexpr double kDefaultMemoryFraction = 0.5;

/// Limits a run is checked against before anything runs (config keys limits.max_memory_gb and
/// limits.max_seconds, CLI --max-memory-gb and --max-seconds).
struct ResourceLimits {
  /// Peak memory in bytes; 0: kDefaultMemoryFraction of physical_memory_bytes().
  double max_memory_bytes = 0.0;
  /// Estimated wall time in seconds.
  double max_seconds = kDefaultMaxSeconds;
  /// max_memory_bytes, or the default when it is 0.
  double memory_bytes() const;
};

/// Physical memory of the machine (sysconf), or the cgroup's memory limit if that is smaller.
std::uint64_t physical_memory_bytes();

}  // namespace kinerr
