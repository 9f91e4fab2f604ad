#include "kinerr/app/limits.hpp"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

namespace kinerr {

namespace {

std::uint64_t read_cgroup_limit() {
  for (const char* path :
       {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
    std::ifstream in(path);
    std::string text;
    if (in >> text && !text.empty() && text != "max") {
      try {
        return std::stoull(text);
      } catch (...) {
      }
    }
  }
  return 0;
}

}  // namespace

double ResourceLimits::memory_bytes() const {
  return max_memory_bytes > 0.0
             ? max_memory_bytes
             : kDefaultMemoryFraction * static_cast<double>(physical_memory_bytes());
}

std::uint64_t physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  std::uint64_t bytes = pages > 0 && page > 0
                            ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page)
                            : std::uint64_t{4} << 30;  // unknown: assume 4 GiB
  if (const std::uint64_t cgroup = read_cgroup_limit(); cgroup > 0) bytes = std::min(bytes, cgroup);
  return bytes;
}

}  // namespace kinerr
