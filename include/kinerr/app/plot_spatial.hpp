#pragma once
// Pictures of spatial arms that the planar figures do not draw: the rotation-axis distribution on
// the cylindrical equal-area (Lambert) map, longitude across, z = cos(colatitude) up, panels side
// by side on one colour scale (docs/config.md, "Spatial arms").
#include <filesystem>
#include <string>
#include <vector>

namespace kinerr {

/// One panel: cell averages w.r.t. the normalised area (the uniform axis gives 1), value
/// (iz, ilongitude) at iz * n_longitude + ilongitude (so3/marginals.hpp, EqualAreaMap).
struct AxisMapPanel {
  const std::vector<double>* values = nullptr;
  std::string title;
};

/// @throws InvalidInput ("panels", "panels[k].values", "n_longitude", "n_z") for no panels, a
/// null panel, a size other than n_longitude * n_z or non-finite values; OutputError if the file
/// cannot be written.
void write_axis_map_figure(const std::filesystem::path& path, const std::string& title,
                           const std::vector<AxisMapPanel>& panels, int n_longitude, int n_z);

}  // namespace kinerr
