// Density-figure overlays (app/plot.hpp): contour lines at given density levels and polylines (the
// nominal arm with its joints), read back from the PNG and checked at the pixels where they must
// be and must not be.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "kinerr/app/plot.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"

namespace {

using namespace kinerr;

/// exp(-r^2 / 2) on [-3, 3]^2: the contour at level e^{-1/2} is the unit circle.
GridDensity gaussian_grid() {
  GridDensity d = make_cartesian_grid(-3.0, 3.0, 240, "m");
  d.allocate();
  for (std::size_t i = 0; i < 240; ++i)
    for (std::size_t j = 0; j < 240; ++j) {
      const double x = d.axes[0].value(i), y = d.axes[1].value(j);
      d.values[i * 240 + j] = std::exp(-0.5 * (x * x + y * y));
    }
  return d;
}

double darkness(std::uint32_t argb) {
  const double r = (argb >> 16) & 0xFF, g = (argb >> 8) & 0xFF, b = argb & 0xFF;
  return 1.0 - (r + g + b) / (3.0 * 255.0);
}

TEST(PlotOverlays, ContourAndPolylineLandWhereTheyBelong) {
  const GridDensity d = gaussian_grid();
  DensityFigure figure;
  figure.panels.push_back({&d, "gaussian"});
  figure.contours.push_back({std::exp(-0.5), "r = 1"});
  figure.polylines.push_back({{{-2.5, -2.5}, {-2.5, 2.5}}, true, "arm"});
  const auto path = std::filesystem::temp_directory_path() / "kinerr-test-overlays.png";
  write_density_figure(path, figure);
  const PngImage image = read_png(path);
  const DensityFigureLayout layout = density_figure_layout(figure);
  const PixelRect& r = layout.plots[0];
  auto pixel = [&](double x, double y) {
    const int px =
        r.x + static_cast<int>((x - layout.x_min) / (layout.x_max - layout.x_min) * r.width);
    const int py =
        r.y + static_cast<int>((layout.y_max - y) / (layout.y_max - layout.y_min) * r.height);
    return image.at(px, py);
  };
  // On the unit circle (away from the label, which sits towards 30 degrees) the ink line: the
  // darkest pixel within 2 px of each point is near black. Between the circle and the peak the
  // colour map is lighter than the ink.
  for (double deg : {100.0, 180.0, 250.0, 300.0}) {
    const double a = deg * std::numbers::pi / 180.0;
    double darkest = 0.0;
    for (int dx = -2; dx <= 2; ++dx)
      for (int dy = -2; dy <= 2; ++dy) {
        const double step = 6.0 / r.width;
        darkest =
            std::max(darkest, darkness(pixel(std::cos(a) + dx * step, std::sin(a) + dy * step)));
      }
    EXPECT_GT(darkest, 0.75) << "no contour ink near angle " << deg;
  }
  // The polyline x = -2.5 is drawn in its blue; far from it and from the contour the heat map
  // shows (nearly white in the tail).
  const std::uint32_t line = pixel(-2.5, 0.0);
  EXPECT_LT((line & 0xFF0000) >> 16, 0x60) << std::hex << line;
  EXPECT_GT(line & 0xFF, 0x70) << std::hex << line;
  EXPECT_LT(darkness(pixel(2.6, -2.6)), 0.05);
  std::filesystem::remove(path);
}

TEST(PlotOverlays, NonFiniteOverlaysAreRefusedNamingTheField) {
  const GridDensity d = gaussian_grid();
  DensityFigure figure;
  figure.panels.push_back({&d, ""});
  figure.contours.push_back({std::nan(""), ""});
  try {
    density_figure_layout(figure);
    ADD_FAILURE() << "a NaN level was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "contours[0].level");
  }
  figure.contours.clear();
  figure.polylines.push_back({{{0.0, std::nan("")}}, true, ""});
  try {
    density_figure_layout(figure);
    ADD_FAILURE() << "a NaN point was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "polylines[0].points");
  }
}

}  // namespace
