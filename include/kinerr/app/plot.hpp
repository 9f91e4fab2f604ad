#pragma once
// Pictures (PNG through Cairo): density heat maps side by side with a shared colour bar, axes
// with units, titles and overlays (workspace circle), and line plots of orientation marginals.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "kinerr/core/grid.hpp"

namespace kinerr {

struct CircleOverlay {
  double x = 0.0, y = 0.0, radius = 1.0;
  std::string label;
};

/// A polyline drawn on every panel (the nominal arm: base, joints and tool point), with a dot at
/// every vertex if `dots` (joints) and a square at the last one (the tool point).
struct PolylineOverlay {
  std::vector<std::pair<double, double>> points;
  bool dots = true;
  std::string label;
};

/// A contour line of each panel's density at `level` (e.g. a highest-density region's level),
/// labelled at its furthest point in a direction that differs from contour to contour.
struct ContourOverlay {
  double level = 0.0;
  std::string label;
};

struct DensityPanel {
  const GridDensity* density = nullptr;  ///< cartesian_xy or polar_rphi
  std::string title;
};

struct DensityFigure {
  std::string title;
  std::vector<DensityPanel> panels;        ///< drawn left to right
  std::vector<CircleOverlay> circles;      ///< drawn on every panel
  std::vector<ContourOverlay> contours;    ///< drawn on every panel (marching squares)
  std::vector<PolylineOverlay> polylines;  ///< drawn on every panel, over the contours
  std::string length_unit = "m";
  std::string colorbar_label = "density";
  /// Plot window [x_min, x_max] x [y_min, y_max]; empty (min >= max) means the first panel's
  /// extent.
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;
};

/// Largest number of panels in one density figure (keeps the PNG within Cairo's size limit).
inline constexpr std::size_t kMaxDensityPanels = 12;

/// Writes the figure as a PNG. All panels share one linear colour scale from min(0, lowest value)
/// to the highest value; negative values get their own colour so ringing is visible.
/// Cartesian grids are drawn cell by cell (x to the right, y up); polar grids are resampled per
/// pixel, bilinearly in r and periodically in phi. Pixels outside a panel's grid are grey.
/// The file is written to a temporary name in the same directory and renamed into place.
/// @throws InvalidInput for an empty or unsupported panel, non-finite values or a bad window;
///         OutputError (naming the path) if the file can't be written.
void write_density_figure(const std::filesystem::path& path, const DensityFigure& figure);

struct OrientationCurve {
  const GridDensity* density = nullptr;  ///< orientation grid
  std::string label;
};

/// Size in pixels of the PNG that write_orientation_figure writes.
inline constexpr int kOrientationFigureWidth = 860;
inline constexpr int kOrientationFigureHeight = 540;

/// Line plot of orientation marginals p(theta) (degrees on the axis), one curve per entry.
/// @throws InvalidInput for no curves, a null/empty/non-orientation density or non-finite values;
///         OutputError (naming the path) if the file can't be written.
void write_orientation_figure(const std::filesystem::path& path, const std::string& title,
                              const std::vector<OrientationCurve>& curves);

/// A rectangle in image pixels: columns [x, x + width), rows [y, y + height), row 0 at the top.
struct PixelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

/// Where write_density_figure puts things. Plot pixel column i of a panel covers
/// x in [x_min + i w, x_min + (i + 1) w) with w = (x_max - x_min) / width; row j (from the top)
/// covers y in (y_max - (j + 1) h, y_max - j h]. The colour bar runs from value_min (bottom row)
/// to value_max (top row) linearly.
struct DensityFigureLayout {
  int width = 0, height = 0;     ///< whole image
  std::vector<PixelRect> plots;  ///< one per panel, left to right
  PixelRect colorbar;
  double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  ///< plot window (data units)
  double value_min = 0.0, value_max = 1.0;                    ///< shared colour scale
};

/// The layout write_density_figure uses for `figure` (validating it the same way).
/// @throws InvalidInput as write_density_figure does.
DensityFigureLayout density_figure_layout(const DensityFigure& figure);

/// Colour channels in [0, 1].
struct Colour {
  double r = 0.0, g = 0.0, b = 0.0;
};

/// Colour of `value` on the scale [value_min, value_max] (value_min <= 0 < value_max): zero is
/// white, positive values run through yellow, orange and red to dark purple at value_max (lightness
/// decreasing monotonically), negative values are blue, from light blue just below zero to dark
/// blue at value_min. Negative values within kZeroBand * (value_max - value_min) of zero, below
/// what the 8-bit scale resolves, are drawn as zero, so that round-off does not tint the picture.
/// Values beyond the scale are clamped.
Colour density_colour(double value, double value_min, double value_max);

/// Fraction of the colour scale's range around zero inside which negative values count as zero.
inline constexpr double kZeroBand = 1.0 / 512.0;

/// A PNG read back into memory (for tests and checks): pixels row-major, 0xAARRGGBB.
struct PngImage {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;
  /// Pixel at column x, row y (row 0 at the top). @throws InvalidInput outside the image.
  std::uint32_t at(int x, int y) const;
};

/// Reads a PNG file through Cairo. @throws InvalidInput naming the path if it cannot be read.
PngImage read_png(const std::filesystem::path& path);

}  // namespace kinerr
