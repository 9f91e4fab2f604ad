// Figures: PNGs are written, read back and checked pixel by pixel against densities whose
// shape and position the test knows (Gaussian bumps, cell patterns, functions linear in r).
#include "kinerr/app/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "scratch_directory.hpp"

namespace kinerr {
namespace {

namespace fs = std::filesystem;

// 8-bit quantisation of a colour channel rounds; one level either way covers it.
constexpr int kQuantisationLevels = 1;
// Darkest end of the positive ramp, (0.157, 0.020, 0.235) in 8 bits: the documented colour of
// the highest value.
constexpr std::uint32_t kPeakColour = 0x28053C;
// Darkest end of the negative ramp, (0.031, 0.188, 0.420) in 8 bits: the lowest value.
constexpr std::uint32_t kMostNegativeColour = 0x08306B;

struct Rgb {
  int r, g, b;
};

Rgb channels(std::uint32_t p) {
  return {static_cast<int>((p >> 16) & 0xFF), static_cast<int>((p >> 8) & 0xFF),
          static_cast<int>(p & 0xFF)};
}

Rgb to_rgb(const Colour& c) {
  return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
          static_cast<int>(std::lround(c.b * 255))};
}

int channel_distance(Rgb a, Rgb b) {
  return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
}

::testing::AssertionResult ColourNear(std::uint32_t actual, Rgb expected, int tolerance) {
  const Rgb a = channels(actual);
  const int d = channel_distance(a, expected);
  if (d <= tolerance) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "pixel (" << a.r << ", " << a.g << ", " << a.b << ") vs expected (" << expected.r
         << ", " << expected.g << ", " << expected.b << "): channel difference " << d << " > "
         << tolerance;
}

// Relative luminance (Rec. 709 weights on gamma-encoded channels): enough to order colours.
double luminance(Rgb c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

// Independent data -> pixel mapping from the layout contract in app/plot.hpp.
struct PixelMap {
  PixelRect rect;
  double x_min, x_max, y_min, y_max;
  int column(double x) const {
    return rect.x + static_cast<int>(std::floor((x - x_min) / (x_max - x_min) * rect.width));
  }
  int row(double y) const {
    return rect.y + static_cast<int>(std::floor((y_max - y) / (y_max - y_min) * rect.height));
  }
  double x_of(int column) const {
    return x_min + (column - rect.x + 0.5) * (x_max - x_min) / rect.width;
  }
  double y_of(int row) const {
    return y_max - (row - rect.y + 0.5) * (y_max - y_min) / rect.height;
  }
};

PixelMap map_of(const DensityFigureLayout& layout, std::size_t panel) {
  return {layout.plots.at(panel), layout.x_min, layout.x_max, layout.y_min, layout.y_max};
}

double gaussian(double x, double y, double x0, double y0, double sigma) {
  const double d2 = (x - x0) * (x - x0) + (y - y0) * (y - y0);
  return std::exp(-d2 / (2 * sigma * sigma)) / (2 * std::numbers::pi * sigma * sigma);
}

GridDensity cartesian_bump(double lo, double hi, std::size_t n, double x0, double y0,
                           double sigma) {
  GridDensity d = make_cartesian_grid(lo, hi, n, "m");
  const std::size_t ny = d.axes[1].count;
  for (std::size_t i = 0; i < d.axes[0].count; ++i)
    for (std::size_t j = 0; j < ny; ++j)
      d.values[i * ny + j] = gaussian(d.axes[0].value(i), d.axes[1].value(j), x0, y0, sigma);
  return d;
}

GridDensity polar_bump(double r_step, std::size_t nr, std::size_t nphi, double x0, double y0,
                       double sigma) {
  GridDensity d = make_polar_grid(0.0, r_step, nr, nphi, "m");
  for (std::size_t j = 0; j < nr; ++j) {
    for (std::size_t l = 0; l < nphi; ++l) {
      const double r = d.axes[0].value(j), phi = d.axes[1].value(l);
      d.values[j * nphi + l] = gaussian(r * std::cos(phi), r * std::sin(phi), x0, y0, sigma);
    }
  }
  return d;
}

double max_value(const GridDensity& d) {
  return *std::max_element(d.values.begin(), d.values.end());
}

class PlotTest : public kinerr::testing::ScratchDirectoryTest {
 protected:
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), {}));
  }
};

// A bump at positive x and y must appear right of and above the plot centre, with the peak colour
// exactly at the cell that holds the maximum, and white (zero) at the mirrored positions.
TEST_F(PlotTest, CartesianBumpLandsUpperRightWithPeakColour) {
  // Cell centres of make_cartesian_grid(-2, 2, 80) are -1.975 + 0.05 k; the bump sits on one.
  constexpr double x0 = 1.025, y0 = 0.625, sigma = 0.25;
  const GridDensity d = cartesian_bump(-2.0, 2.0, 80, x0, y0, sigma);
  DensityFigure fig;
  fig.title = "Gaussian bump";
  fig.panels = {{&d, "left"}, {&d, "right"}};
  fig.circles = {{0.0, 0.0, 1.9, "r = 1.9"}};
  const fs::path path = dir_ / "bump.png";
  write_density_figure(path, fig);
  ASSERT_TRUE(fs::exists(path));

  const DensityFigureLayout layout = density_figure_layout(fig);
  const PngImage png = read_png(path);
  EXPECT_EQ(png.width, layout.width);
  EXPECT_EQ(png.height, layout.height);
  ASSERT_EQ(layout.plots.size(), 2u);
  EXPECT_DOUBLE_EQ(layout.x_min, -2.0);
  EXPECT_DOUBLE_EQ(layout.x_max, 2.0);
  EXPECT_DOUBLE_EQ(layout.y_min, -2.0);
  EXPECT_DOUBLE_EQ(layout.y_max, 2.0);
  EXPECT_DOUBLE_EQ(layout.value_min, 0.0);
  EXPECT_DOUBLE_EQ(layout.value_max, max_value(d));
  // A square window gives square plots: equal scales on x and y.
  EXPECT_EQ(layout.plots[0].width, layout.plots[0].height);
  EXPECT_GE(layout.plots[0].width, 300);  // a readable size
  EXPECT_LE(layout.plots[0].x + layout.plots[0].width, layout.plots[1].x);
  EXPECT_LE(layout.plots[1].x + layout.plots[1].width, layout.colorbar.x);
  EXPECT_LE(layout.colorbar.x + layout.colorbar.width, layout.width);

  for (std::size_t panel = 0; panel < 2; ++panel) {
    SCOPED_TRACE(panel);
    const PixelMap m = map_of(layout, panel);
    EXPECT_TRUE(
        ColourNear(png.at(m.column(x0), m.row(y0)), channels(kPeakColour), kQuantisationLevels));
    // exp(-(2 * 0.625)^2 / (2 sigma^2)) < 4e-6 of the peak: white to 8-bit precision.
    for (const auto& [x, y] : {std::pair{-x0, y0}, {x0, -y0}, {-x0, -y0}})
      EXPECT_TRUE(ColourNear(png.at(m.column(x), m.row(y)), {255, 255, 255}, kQuantisationLevels))
          << "at (" << x << ", " << y << ")";
    // The darkest pixel of the plot area lies within the peak cell (0.05 m square).
    int best_i = 0, best_j = 0;
    double darkest = std::numeric_limits<double>::infinity();
    for (int j = m.rect.y; j < m.rect.y + m.rect.height; ++j) {
      for (int i = m.rect.x; i < m.rect.x + m.rect.width; ++i) {
        const double l = luminance(channels(png.at(i, j)));
        if (l < darkest) {
          darkest = l;
          best_i = i;
          best_j = j;
        }
      }
    }
    constexpr double kHalfCell = 0.025;
    EXPECT_NEAR(m.x_of(best_i), x0, kHalfCell);
    EXPECT_NEAR(m.y_of(best_j), y0, kHalfCell);
    // Lighter further from the peak: the ramp is ordered in lightness.
    const double l0 = luminance(channels(png.at(m.column(x0), m.row(y0))));
    const double l1 = luminance(channels(png.at(m.column(x0), m.row(y0 + sigma))));
    const double l2 = luminance(channels(png.at(m.column(x0), m.row(y0 + 2 * sigma))));
    EXPECT_LT(l0, l1);
    EXPECT_LT(l1, l2);
  }
  // Same density, same shared scale: the two plot areas are identical pixel for pixel.
  const PixelRect a = layout.plots[0], b = layout.plots[1];
  int differing = 0;
  for (int j = 0; j < a.height; ++j)
    for (int i = 0; i < a.width; ++i)
      differing += png.at(a.x + i, a.y + j) != png.at(b.x + i, b.y + j);
  EXPECT_EQ(differing, 0);
  // Colour bar: highest value at the top, zero (white) at the bottom, each row showing the value
  // at its centre.
  const PixelRect bar = layout.colorbar;
  const double half_row = 0.5 * layout.value_max / bar.height;
  EXPECT_TRUE(ColourNear(png.at(bar.x + bar.width / 2, bar.y),
                         to_rgb(density_colour(layout.value_max - half_row, 0.0, layout.value_max)),
                         kQuantisationLevels));
  EXPECT_TRUE(ColourNear(png.at(bar.x + bar.width / 2, bar.y + bar.height - 1),
                         to_rgb(density_colour(half_row, 0.0, layout.value_max)),
                         kQuantisationLevels));
  EXPECT_LT(luminance(channels(png.at(bar.x + bar.width / 2, bar.y))), 30.0);
  EXPECT_GT(luminance(channels(png.at(bar.x + bar.width / 2, bar.y + bar.height - 1))), 250.0);
}

// Cells are drawn where they belong: x to the right, y up, values[ix * ny + iy]. A 4 x 3 grid
// (not square, so a transposed index could not pass) with a distinct value in every cell.
TEST_F(PlotTest, CartesianCellsFollowIndexOrderAndOrientation) {
  GridDensity d;
  d.kind = GridKind::cartesian_xy;
  d.axes = {{"x", "m", -1.5, 1.0, 4}, {"y", "m", -1.0, 1.0, 3}};
  d.allocate();
  for (std::size_t ix = 0; ix < 4; ++ix)
    for (std::size_t iy = 0; iy < 3; ++iy) d.values[ix * 3 + iy] = 1.0 + ix + 4.0 * iy;
  constexpr double kTop = 12.0;  // value of (ix, iy) = (3, 2)
  DensityFigure fig;
  fig.panels = {{&d, "cells"}};
  const fs::path path = dir_ / "cells.png";
  write_density_figure(path, fig);
  const DensityFigureLayout layout = density_figure_layout(fig);
  EXPECT_DOUBLE_EQ(layout.x_min, -2.0);
  EXPECT_DOUBLE_EQ(layout.x_max, 2.0);
  EXPECT_DOUBLE_EQ(layout.y_min, -1.5);
  EXPECT_DOUBLE_EQ(layout.y_max, 1.5);
  EXPECT_DOUBLE_EQ(layout.value_max, kTop);
  // Equal scales: the 4 x 3 window gives a 4:3 plot area (to a pixel).
  EXPECT_NEAR(layout.plots[0].width * 3.0, layout.plots[0].height * 4.0, 4.0);
  const PngImage png = read_png(path);
  const PixelMap m = map_of(layout, 0);
  for (std::size_t ix = 0; ix < 4; ++ix) {
    for (std::size_t iy = 0; iy < 3; ++iy) {
      const double v = 1.0 + ix + 4.0 * iy;
      EXPECT_TRUE(ColourNear(png.at(m.column(d.axes[0].value(ix)), m.row(d.axes[1].value(iy))),
                             to_rgb(density_colour(v, 0.0, kTop)), kQuantisationLevels))
          << "cell (" << ix << ", " << iy << ")";
    }
  }
  EXPECT_TRUE(
      ColourNear(png.at(m.column(1.5), m.row(1.0)), channels(kPeakColour), kQuantisationLevels));
}

// Polar grids are resampled onto pixels: the bump appears where it is in the plane, corners
// outside the grid's disk are grey, and p = r (exact under interpolation linear in r) gives each
// pixel the colour of its own radius.
TEST_F(PlotTest, PolarBumpAndLinearRadialProfile) {
  constexpr double x0 = 1.0, y0 = 0.6, sigma = 0.2;
  const GridDensity d = polar_bump(0.02, 101, 180, x0, y0, sigma);  // r in [0, 2]
  DensityFigure fig;
  fig.title = "polar";
  fig.panels = {{&d, "bump"}};
  const fs::path path = dir_ / "polar.png";
  write_density_figure(path, fig);
  const DensityFigureLayout layout = density_figure_layout(fig);
  // Default window: the grid's disk, r_max + dr/2.
  EXPECT_NEAR(layout.x_max, 2.01, 1e-12);
  EXPECT_NEAR(layout.y_min, -2.01, 1e-12);
  const PngImage png = read_png(path);
  const PixelMap m = map_of(layout, 0);
  int best_i = 0, best_j = 0;
  double darkest = std::numeric_limits<double>::infinity();
  for (int j = m.rect.y; j < m.rect.y + m.rect.height; ++j) {
    for (int i = m.rect.x; i < m.rect.x + m.rect.width; ++i) {
      const double l = luminance(channels(png.at(i, j)));
      if (l < darkest) {
        darkest = l;
        best_i = i;
        best_j = j;
      }
    }
  }
  // Interpolation moves the maximum by less than one polar cell (dr = 0.02, r dphi = 0.041).
  constexpr double kPolarCell = 0.045;
  EXPECT_NEAR(m.x_of(best_i), x0, kPolarCell);
  EXPECT_NEAR(m.y_of(best_j), y0, kPolarCell);
  EXPECT_TRUE(ColourNear(png.at(m.column(-x0), m.row(-y0)), {255, 255, 255}, kQuantisationLevels));
  // Corner (r = 2.8 > 2.01) is outside the grid: grey (plain or hatch), not white.
  const Rgb corner = channels(png.at(m.rect.x + 1, m.rect.y + 3));
  EXPECT_EQ(corner.r, corner.g);
  EXPECT_EQ(corner.g, corner.b);
  EXPECT_LT(corner.r, 230);
  EXPECT_GT(corner.r, 150);

  // p(r, phi) = r on a coarse grid (dr = 0.25).
  GridDensity ramp = make_polar_grid(0.0, 0.25, 9, 24, "m");
  for (std::size_t j = 0; j < 9; ++j)
    for (std::size_t l = 0; l < 24; ++l) ramp.values[j * 24 + l] = ramp.axes[0].value(j);
  DensityFigure rf;
  rf.panels = {{&ramp, "p = r"}};
  rf.x_min = rf.y_min = -2.0;
  rf.x_max = rf.y_max = 2.0;
  const fs::path rpath = dir_ / "ramp.png";
  write_density_figure(rpath, rf);
  const DensityFigureLayout rl = density_figure_layout(rf);
  EXPECT_DOUBLE_EQ(rl.value_max, 2.0);
  const PngImage rpng = read_png(rpath);
  const PixelMap rm = map_of(rl, 0);
  // Radii between rings, at several angles, including both sides of the phi = 0 seam.
  for (double r : {0.1, 0.6, 1.13, 1.87}) {
    for (double deg : {-3.0, 3.0, 37.0, 181.0, 275.0}) {
      const double a = deg * std::numbers::pi / 180.0;
      const int i = rm.column(r * std::cos(a)), j = rm.row(r * std::sin(a));
      const double rc = std::hypot(rm.x_of(i), rm.y_of(j));  // the pixel centre's radius
      EXPECT_TRUE(
          ColourNear(rpng.at(i, j), to_rgb(density_colour(rc, 0.0, 2.0)), kQuantisationLevels))
          << "r = " << r << ", phi = " << deg << " deg";
    }
  }
}

// A bump centred on the phi = 0 seam, on a phi grid symmetric about 0, renders mirror-symmetric
// about the x axis; an interpolation that is not periodic across 2 pi breaks this near phi = 0.
TEST_F(PlotTest, PolarInterpolationIsPeriodicAcrossSeam) {
  const GridDensity d = polar_bump(0.05, 41, 36, 1.2, 0.0, 0.3);
  DensityFigure fig;
  fig.panels = {{&d, "seam"}};
  const fs::path path = dir_ / "seam.png";
  write_density_figure(path, fig);
  const DensityFigureLayout layout = density_figure_layout(fig);
  const PngImage png = read_png(path);
  const PixelRect r = layout.plots[0];
  const PixelMap m = map_of(layout, 0);
  int worst = 0, compared = 0;
  for (int j = 0; j < r.height; ++j) {
    for (int i = 0; i < r.width; ++i) {
      // Inside the grid's disk only: the grey hatch outside it is diagonal, not symmetric.
      if (std::hypot(m.x_of(r.x + i), m.y_of(r.y + j)) > 2.0) continue;
      ++compared;
      worst = std::max(worst, channel_distance(channels(png.at(r.x + i, r.y + j)),
                                               channels(png.at(r.x + i, r.y + r.height - 1 - j))));
    }
  }
  EXPECT_GT(compared, r.width * r.height / 2);
  EXPECT_LE(worst, kQuantisationLevels);
  // And the seam is not drawn empty: the bump's centre is dark.
  EXPECT_LT(luminance(channels(png.at(m.column(1.2), m.row(0.0)))), 100.0);
}

// Panels share one scale; negative values show in blue and set the bottom of the colour bar.
TEST_F(PlotTest, SharedScaleAndNegativeValues) {
  constexpr double x0 = 0.525, y0 = -0.475, sigma = 0.3;  // cell centres of the 40 x 40 grid
  const GridDensity full = cartesian_bump(-2.0, 2.0, 40, x0, y0, sigma);
  GridDensity half = full;
  for (double& v : half.values) v *= 0.5;
  // Ringing-like negative patch in the upper left quadrant: -5 % of the peak.
  const double peak = max_value(full);
  const double negative = -0.05 * peak;
  for (std::size_t i = 0; i < 40; ++i)
    for (std::size_t j = 0; j < 40; ++j)
      if (half.axes[0].value(i) < -1.0 && half.axes[1].value(j) > 1.0)
        half.values[i * 40 + j] = negative;
  DensityFigure fig;
  fig.title = "shared scale";
  fig.panels = {{&full, "full"}, {&half, "half, with negative patch"}};
  const fs::path path = dir_ / "shared.png";
  write_density_figure(path, fig);
  const DensityFigureLayout layout = density_figure_layout(fig);
  EXPECT_DOUBLE_EQ(layout.value_min, negative);
  EXPECT_DOUBLE_EQ(layout.value_max, peak);
  const PngImage png = read_png(path);
  const PixelMap left = map_of(layout, 0), right = map_of(layout, 1);
  EXPECT_TRUE(ColourNear(png.at(left.column(x0), left.row(y0)), channels(kPeakColour),
                         kQuantisationLevels));
  // Not re-normalised per panel: the right peak has the colour of half the shared maximum.
  EXPECT_TRUE(ColourNear(png.at(right.column(x0), right.row(y0)),
                         to_rgb(density_colour(0.5 * peak, negative, peak)), kQuantisationLevels));
  EXPECT_GT(luminance(channels(png.at(right.column(x0), right.row(y0)))),
            luminance(channels(kPeakColour)) + 50.0);
  // The negative patch is blue (and, as the most negative value, the darkest blue).
  const Rgb patch = channels(png.at(right.column(-1.5), right.row(1.5)));
  EXPECT_TRUE(ColourNear(png.at(right.column(-1.5), right.row(1.5)), channels(kMostNegativeColour),
                         kQuantisationLevels));
  EXPECT_GT(patch.b, patch.r + 60);
  // The left panel has no negative values there: white.
  EXPECT_TRUE(
      ColourNear(png.at(left.column(-1.5), left.row(1.5)), {255, 255, 255}, kQuantisationLevels));
  // Colour bar: the bottom row shows the value at its centre, half a row above the most negative.
  const PixelRect bar = layout.colorbar;
  const double bottom_value = negative + 0.5 * (peak - negative) / bar.height;
  EXPECT_TRUE(ColourNear(png.at(bar.x + bar.width / 2, bar.y + bar.height - 1),
                         to_rgb(density_colour(bottom_value, negative, peak)),
                         kQuantisationLevels));
  EXPECT_LT(luminance(channels(png.at(bar.x + bar.width / 2, bar.y + bar.height - 1))), 70.0);
}

TEST(DensityColour, RampEndsOrderAndNegativeFamily) {
  EXPECT_TRUE(ColourNear(0xFFFFFF, to_rgb(density_colour(0.0, -1.0, 2.0)), 0));
  EXPECT_TRUE(ColourNear(kPeakColour, to_rgb(density_colour(2.0, -1.0, 2.0)), 0));
  EXPECT_TRUE(ColourNear(kMostNegativeColour, to_rgb(density_colour(-1.0, -1.0, 2.0)), 0));
  // Clamped beyond the scale.
  EXPECT_TRUE(ColourNear(kPeakColour, to_rgb(density_colour(5.0, -1.0, 2.0)), 0));
  EXPECT_TRUE(ColourNear(kMostNegativeColour, to_rgb(density_colour(-7.0, -1.0, 2.0)), 0));
  // Lightness falls strictly with the value over the positive range (100 steps).
  double previous = luminance({255, 255, 255}) + 1.0;
  for (int k = 0; k <= 100; ++k) {
    const Colour c = density_colour(2.0 * k / 100.0, -1.0, 2.0);
    const double l = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_LT(l * 255.0, previous) << "step " << k;
    previous = l * 255.0;
  }
  // Every negative value (beyond the zero band) is blue.
  for (int k = 1; k <= 100; ++k) {
    const Rgb c = to_rgb(density_colour(-k / 100.0, -1.0, 2.0));
    EXPECT_GT(c.b, c.r + 20) << "step " << k;
    EXPECT_GT(c.b, c.g) << "step " << k;
  }
  // Just beyond the zero band (3 * 3 / 512 of the range) a negative value is far from white;
  // within it (round-off) it is drawn as zero.
  EXPECT_GT(
      channel_distance(to_rgb(density_colour(-2.0 * 3.0 * kZeroBand, -1.0, 2.0)), {255, 255, 255}),
      30);
  EXPECT_TRUE(ColourNear(0xFFFFFF, to_rgb(density_colour(-0.5 * 3.0 * kZeroBand, -1.0, 2.0)), 0));
}

// Wrapped Gaussian over a uniform floor, so the curve stays off the axes at +-180 degrees.
GridDensity orientation_density(double centre, double sigma) {
  GridDensity d = make_orientation_grid(360);
  for (std::size_t l = 0; l < 360; ++l) {
    double sum = 0.0;
    for (int k = -3; k <= 3; ++k) {
      const double t = d.axes[0].value(l) - centre + 2 * std::numbers::pi * k;
      sum += std::exp(-t * t / (2 * sigma * sigma));
    }
    d.values[l] = 0.25 / std::numbers::pi + 0.5 * sum / (std::sqrt(2 * std::numbers::pi) * sigma);
  }
  return d;
}

// The peak of p(theta) at 30 degrees is drawn at 30 degrees on the axis (degrees, not radians:
// 0.52 "degrees" would be far off), between the curve's ends at -180 and 180 degrees.
TEST_F(PlotTest, OrientationCurvePeakAtItsAngle) {
  constexpr double kCentreDeg = 30.0;
  const GridDensity a = orientation_density(kCentreDeg * std::numbers::pi / 180.0, 0.3);
  const GridDensity b = orientation_density(-90.0 * std::numbers::pi / 180.0, 0.6);
  const fs::path path = dir_ / "theta.png";
  // No labels, so no legend line can be mistaken for the curve.
  write_orientation_figure(path, "orientation", {{&a, ""}, {&b, ""}});
  const PngImage png = read_png(path);
  EXPECT_EQ(png.width, kOrientationFigureWidth);
  EXPECT_EQ(png.height, kOrientationFigureHeight);
  // The first curve's colour (0, 114, 178); antialiased edge pixels are paler and excluded.
  constexpr int kCurveColourTolerance = 24;
  const Rgb blue{0, 114, 178};
  int left = png.width, right = -1, top_row = png.height, top_col = -1;
  for (int j = 0; j < png.height; ++j) {
    for (int i = 0; i < png.width; ++i) {
      if (channel_distance(channels(png.at(i, j)), blue) > kCurveColourTolerance) continue;
      left = std::min(left, i);
      right = std::max(right, i);
      if (j < top_row) {
        top_row = j;
        top_col = i;
      }
    }
  }
  ASSERT_GT(right, left + 400) << "curve not found or too short";
  const double peak_deg = -180.0 + 360.0 * (top_col - left) / (right - left);
  // Resolution: one pixel is 0.5 degrees, the flat top spans a few pixels.
  constexpr double kPeakToleranceDeg = 3.0;
  EXPECT_NEAR(peak_deg, kCentreDeg, kPeakToleranceDeg);

  // With labels: a legend in the upper right carries both colours.
  const fs::path legend = dir_ / "theta_legend.png";
  write_orientation_figure(legend, "", {{&a, "sigma 0.3"}, {&b, "sigma 0.6"}});
  const PngImage lp = read_png(legend);
  int orange_upper_right = 0;
  for (int j = 0; j < lp.height / 3; ++j)
    for (int i = 2 * lp.width / 3; i < lp.width; ++i)
      orange_upper_right += channel_distance(channels(lp.at(i, j)), {213, 94, 0}) <= 24;
  EXPECT_GT(orange_upper_right, 10);
}

TEST_F(PlotTest, BadInputThrowsInvalidInput) {
  const fs::path path = dir_ / "bad.png";
  const GridDensity good = cartesian_bump(-1.0, 1.0, 10, 0.0, 0.0, 0.3);
  DensityFigure fig;
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);  // no panels
  fig.panels = {{nullptr, "null"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  GridDensity empty;
  fig.panels = {{&empty, "empty"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  GridDensity no_values = good;
  no_values.values.clear();
  fig.panels = {{&no_values, "no values"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  GridDensity short_values = good;
  short_values.values.pop_back();
  fig.panels = {{&short_values, "short"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  GridDensity nan = good;
  nan.values[17] = std::numeric_limits<double>::quiet_NaN();
  fig.panels = {{&good, "good"}, {&nan, "nan"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  const GridDensity theta = make_orientation_grid(16);
  fig.panels = {{&theta, "orientation"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  GridDensity xyt;
  xyt.kind = GridKind::cartesian_xytheta;
  xyt.axes = {{"x", "m", 0, 1, 2}, {"y", "m", 0, 1, 2}, {"theta", "rad", 0, 1, 2}};
  xyt.allocate();
  fig.panels = {{&xyt, "xytheta"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  GridDensity bad_axis = good;
  bad_axis.axes[1].step = -1.0;
  fig.panels = {{&bad_axis, "bad axis"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  fig.panels = {{&good, "good"}};
  fig.circles = {{0.0, 0.0, -1.0, "negative radius"}};
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  fig.circles.clear();
  fig.x_max = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);
  fig.x_max = 0.0;
  fig.panels.assign(kMaxDensityPanels + 1, {&good, "many"});
  EXPECT_THROW(write_density_figure(path, fig), InvalidInput);

  EXPECT_THROW(write_orientation_figure(path, "t", {}), InvalidInput);
  EXPECT_THROW(write_orientation_figure(path, "t", {{nullptr, "null"}}), InvalidInput);
  EXPECT_THROW(write_orientation_figure(path, "t", {{&good, "xy"}}), InvalidInput);
  GridDensity theta_nan = theta;
  theta_nan.values[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_orientation_figure(path, "t", {{&theta_nan, "inf"}}), InvalidInput);

  try {
    fig.panels = {{nullptr, "null"}};
    write_density_figure(path, fig);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "panels[0].density");
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(files_in_dir(), 0u);

  const fs::path not_png = dir_ / "not.png";
  { std::ofstream(not_png) << "not a PNG"; }
  EXPECT_THROW(read_png(not_png), InvalidInput);
  EXPECT_THROW(read_png(dir_ / "missing.png"), InvalidInput);
}

TEST_F(PlotTest, UnwritablePathThrowsOutputErrorNamingItAndLeavesNoTemporaryFile) {
  const GridDensity d = cartesian_bump(-1.0, 1.0, 10, 0.0, 0.0, 0.3);
  DensityFigure fig;
  fig.panels = {{&d, "d"}};
  // Under a regular file: the one atomic writer (app/io.hpp) cannot create the directory.
  std::ofstream(dir_ / "plain-file") << "x";
  const fs::path missing_dir = dir_ / "plain-file" / "fig.png";
  try {
    write_density_figure(missing_dir, fig);
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing_dir.string()), std::string::npos) << e.what();
  }
  const GridDensity theta = orientation_density(0.0, 0.5);
  EXPECT_THROW(write_orientation_figure(missing_dir, "t", {{&theta, "a"}}), OutputError);
  // A directory where the file should go: the rename fails, the temporary file is removed.
  const fs::path occupied = dir_ / "occupied.png";
  fs::create_directory(occupied);
  fs::create_directory(occupied / "keep");  // a non-empty directory cannot be renamed over
  EXPECT_THROW(write_density_figure(occupied, fig), OutputError);
  EXPECT_EQ(files_in_dir(), 2u);  // only the directory itself and the plain file

  // Overwriting an existing file replaces it and leaves nothing else behind.
  const fs::path target = dir_ / "again.png";
  write_density_figure(target, fig);
  write_orientation_figure(target, "", {{&theta, "a"}});
  EXPECT_EQ(read_png(target).width, kOrientationFigureWidth);
  EXPECT_EQ(files_in_dir(), 3u);
}

}  // namespace
}  // namespace kinerr
