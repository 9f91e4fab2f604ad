#pragma once
// The shipped examples that `kinerr run` reads as planar configurations: every examples/*.yaml
// except spatial arms (chain.dh, .poe, .urdf: app/spatial.hpp), sweeps (a top-level `sweep`
// section: app/sweep.hpp) and allocations (`allocate`: app/allocate.hpp), which have readers of
// their own.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kinerr/app/spatial.hpp"

namespace kinerr::testing {

inline std::vector<std::filesystem::path> planar_examples(const std::filesystem::path& directory) {
  std::vector<std::filesystem::path> out;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    if (entry.path().extension() != ".yaml" || is_spatial_config_file(entry.path())) continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string body = "\n" + text.str();
    if (body.find("\nsweep:") != std::string::npos || body.find("\nallocate:") != std::string::npos)
      continue;
    out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace kinerr::testing
