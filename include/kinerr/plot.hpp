#pragma once
// Pictures (PNG through Cairo): density heat maps side by side with a shared colour bar, axes
// with units, titles and overlays (workspace circle), and line plots of orientation marginals.
#include <filesystem>
#include <string>
#include <vector>

#include "kinerr/grid.hpp"

namespace kinerr {

struct CircleOverlay {
  double x = 0.0, y = 0.0, radius = 1.0;
  std::string label;
};

struct DensityPanel {
  const GridDensity* density = nullptr;  ///< cartesian_xy or polar_rphi
  std::string title;
};

struct DensityFigure {
  std::string title;
  std::vector<DensityPanel> panels;    ///< drawn left to right
  std::vector<CircleOverlay> circles;  ///< drawn on every panel
  std::string length_unit = "m";
  std::string colorbar_label = "density";
  /// Plot window [x_min, x_max] x [y_min, y_max]; empty (min >= max) means the first panel's extent.
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

/// Writes the figure as a PNG. All panels share one linear colour scale from min(0, lowest value)
/// to the highest value; negative values get their own colour so ringing is visible.
/// @throws InvalidInput for an empty or unsupported panel; OutputError if the file can't be written.
void write_density_figure(const std::filesystem::path& path, const DensityFigure& figure);

struct OrientationCurve {
  const GridDensity* density = nullptr;  ///< orientation grid
  std::string label;
};

/// Line plot of orientation marginals p(theta) (degrees on the axis), one curve per entry.
void write_orientation_figure(const std::filesystem::path& path, const std::string& title,
                              const std::vector<OrientationCurve>& curves);

}  // namespace kinerr
