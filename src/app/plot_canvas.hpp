#pragma once
// Internal to app/plot.cpp and app/plot_canvas.cpp: the drawing pieces of kinerr's figures
// (layout constants, colour ramps, Cairo helpers, ticks, panel checks, sampling a density at a
// point, heat maps, axes, overlays, contours, the colour bar). app/plot.cpp composes them into
// the figures of kinerr/app/plot.hpp.
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "kinerr/app/plot.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"

namespace kinerr::plot_canvas {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr const char* kFont = "DejaVu Sans";
constexpr const char* kMinus = "\u2212";  // typographic minus sign for tick labels

// Layout of the density figure, in pixels.
constexpr int kPlotMax = 440;        // longer side of each panel's plot area
constexpr int kPlotMin = 120;        // shorter side never below this (very elongated windows)
constexpr int kTitleBand = 46;       // figure title
constexpr int kNoTitleBand = 14;     // top margin when there is no figure title
constexpr int kPanelTitleBand = 32;  // panel titles
constexpr int kPanelLeft = 80;       // y tick labels and y axis label
constexpr int kPanelRight = 24;
constexpr int kBottom = 66;  // x tick labels, x axis label, colour bar notes
constexpr int kBarGap = 14;
constexpr int kBarWidth = 22;
constexpr int kBarRight = 132;  // colour bar tick labels, its rotated label, notes

// Font sizes in pixels.
constexpr double kFigureTitleSize = 19.0;
constexpr double kPanelTitleSize = 16.0;
constexpr double kAxisLabelSize = 15.0;
constexpr double kTickLabelSize = 13.0;
constexpr double kNoteSize = 12.0;

inline const Colour kInk{0.13, 0.13, 0.13};
inline const Colour kNoData{0.80, 0.80, 0.80};
inline const Colour kNoDataHatch{0.72, 0.72, 0.72};

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

// ---------------------------------------------------------------------------------------------
// Colour ramps: control points with linear interpolation. The positive ramp's positions are
// chosen so that CIE lightness L* falls linearly from 100 (white, zero) to 8 (value_max).

struct ControlPoint {
  double t;
  Colour c;
};

constexpr std::array<ControlPoint, 7> kPositiveRamp{{{0.000, {1.000, 1.000, 1.000}},
                                                     {0.070, {0.996, 0.929, 0.627}},
                                                     {0.235, {0.992, 0.702, 0.298}},
                                                     {0.435, {0.937, 0.404, 0.184}},
                                                     {0.620, {0.765, 0.133, 0.259}},
                                                     {0.785, {0.490, 0.047, 0.369}},
                                                     {1.000, {0.157, 0.020, 0.235}}}};

// Starts at a clearly visible light blue so that even slight ringing stands out from white.
constexpr std::array<ControlPoint, 3> kNegativeRamp{
    {{0.0, {0.780, 0.871, 0.969}}, {0.5, {0.353, 0.584, 0.851}}, {1.0, {0.031, 0.188, 0.420}}}};

template <std::size_t N>
Colour ramp(const std::array<ControlPoint, N>& points, double t) {
  t = std::clamp(t, 0.0, 1.0);
  for (std::size_t k = 1; k < N; ++k) {
    if (t <= points[k].t) {
      const double w = (t - points[k - 1].t) / (points[k].t - points[k - 1].t);
      const Colour& a = points[k - 1].c;
      const Colour& b = points[k].c;
      return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)};
    }
  }
  return points[N - 1].c;
}
std::uint32_t pack(const Colour& c);
SurfacePtr make_surface(int width, int height);
ContextPtr make_context(cairo_surface_t* surface);
void set_colour(cairo_t* cr, const Colour& c, double alpha = 1.0);

enum class HAlign { left, centre, right };
enum class VAlign { top, middle, baseline };
void set_font(cairo_t* cr, double size, bool bold);
double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false);
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double size, HAlign h,
               VAlign v, bool bold = false, double angle = 0.0);

// ---------------------------------------------------------------------------------------------
// Ticks: 1, 2, 2.5 or 5 times a power of ten; a common power of ten is factored out of labels
// for very small or very large values and reported in `scale_note` ("×10⁻⁴").

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  std::string scale_note;
};
std::string superscript(int n);
std::string with_minus_sign(std::string s);
Ticks make_ticks(double lo, double hi, int target);
std::string short_number(double v);
int tick_target(int pixels);
std::string axis_label(const std::string& name, const std::string& unit);
void rethrow_with_prefix(const InvalidInput& e, const std::string& prefix);
void validate_values(const GridDensity& d, const std::string& field);
void validate_panel(const DensityPanel& panel, std::size_t index);

struct Extent {
  double x_min, x_max, y_min, y_max;
};
Extent grid_extent(const GridDensity& d);

// ---------------------------------------------------------------------------------------------
// Sampling a panel's density at a point of the plane.

class Sampler {
 public:
  explicit Sampler(const GridDensity& d) : d_(d) {
    if (d.kind == GridKind::polar_rphi) {
      const Axis& ap = d.axes[1];
      periodic_ = std::abs(static_cast<double>(ap.count) * ap.step - kTwoPi) <= 1e-6 * kTwoPi;
    }
  }

  /// Value at (x, y); false if the point lies outside the grid.
  bool value(double x, double y, double& out) const {
    return d_.kind == GridKind::cartesian_xy ? cartesian(x, y, out) : polar(x, y, out);
  }

  /// Smallest cell dimension, for choosing how many sub-samples a pixel needs.
  double cell_size() const {
    if (d_.kind == GridKind::cartesian_xy) return std::min(d_.axes[0].step, d_.axes[1].step);
    const Axis& ar = d_.axes[0];
    return std::min(ar.step, std::max(ar.value(ar.count - 1), ar.step) * d_.axes[1].step);
  }

 private:
  // Cells [value(i) - step/2, value(i) + step/2) with nearest-cell lookup.
  bool cartesian(double x, double y, double& out) const {
    const Axis& ax = d_.axes[0];
    const Axis& ay = d_.axes[1];
    const double fx = (x - ax.start) / ax.step + 0.5;
    const double fy = (y - ay.start) / ay.step + 0.5;
    if (!(fx >= 0.0 && fx < static_cast<double>(ax.count) && fy >= 0.0 &&
          fy < static_cast<double>(ay.count)))
      return false;
    const auto ix = std::min(static_cast<std::size_t>(fx), ax.count - 1);
    const auto iy = std::min(static_cast<std::size_t>(fy), ay.count - 1);
    out = d_.values[ix * ay.count + iy];
    return true;
  }

  // Bilinear in r, periodic (or clamped, for a partial circle) linear in phi.
  bool polar(double x, double y, double& out) const {
    const Axis& ar = d_.axes[0];
    const Axis& ap = d_.axes[1];
    const auto nr = static_cast<double>(ar.count);
    const auto np = static_cast<double>(ap.count);
    double t = (std::hypot(x, y) - ar.start) / ar.step;
    if (!(t >= -0.5 && t <= nr - 0.5)) return false;
    t = std::clamp(t, 0.0, nr - 1.0);
    const auto j0 = std::min(static_cast<std::size_t>(t), ar.count - 1);
    const std::size_t j1 = std::min(j0 + 1, ar.count - 1);
    const double f = t - static_cast<double>(j0);

    const double phi = std::atan2(y, x);
    std::size_t l0 = 0, l1 = 0;
    double g = 0.0;
    if (periodic_) {
      double u = std::fmod((phi - ap.start) / ap.step, np);
      if (u < 0.0) u += np;
      const double fl = std::floor(u);
      l0 = std::min(static_cast<std::size_t>(fl), ap.count - 1);
      l1 = (l0 + 1) % ap.count;
      g = u - fl;
    } else {
      bool found = false;
      double u = 0.0;
      for (double shift : {0.0, kTwoPi, -kTwoPi}) {
        u = (phi + shift - ap.start) / ap.step;
        if (u >= -0.5 && u <= np - 0.5) {
          found = true;
          break;
        }
      }
      if (!found) return false;
      u = std::clamp(u, 0.0, np - 1.0);
      l0 = std::min(static_cast<std::size_t>(u), ap.count - 1);
      l1 = std::min(l0 + 1, ap.count - 1);
      g = u - static_cast<double>(l0);
    }
    const std::size_t n = ap.count;
    const double* v = d_.values.data();
    const double inner = (1.0 - g) * v[j0 * n + l0] + g * v[j0 * n + l1];
    const double outer = (1.0 - g) * v[j1 * n + l0] + g * v[j1 * n + l1];
    out = (1.0 - f) * inner + f * outer;
    return true;
  }

  const GridDensity& d_;
  bool periodic_ = false;
};
void check_drawing(cairo_t* cr, const std::filesystem::path& path);

// ---------------------------------------------------------------------------------------------
// Drawing pieces of the density figure.

struct Mapping {  // data -> pixel for one plot rectangle
  PixelRect rect;
  double x_min, x_max, y_min, y_max;
  double px(double x) const { return rect.x + (x - x_min) / (x_max - x_min) * rect.width; }
  double py(double y) const { return rect.y + (y_max - y) / (y_max - y_min) * rect.height; }
  double sx() const { return rect.width / (x_max - x_min); }
  double sy() const { return rect.height / (y_max - y_min); }
};
bool draw_heat_map(cairo_t* cr, const GridDensity& density, const Mapping& m, double vmin,
                   double vmax);
void draw_frame(cairo_t* cr, const PixelRect& r);
void draw_axes(cairo_t* cr, const Mapping& m, const std::string& unit);
void draw_label_box(cairo_t* cr, const std::string& text, double bx, double by, double bw,
                    double bh);
double data_under(const Sampler& sampler, const Mapping& m, double bx, double by, double bw,
                  double bh, double scale);
void draw_circle(cairo_t* cr, const CircleOverlay& c, const Mapping& m, const Sampler& sampler,
                 double scale);
/// Density at (x, y) interpolated bilinearly between cartesian cell centres (the heat map shows
/// cells; contours need a continuous function), or the polar sampler's bilinear value.
bool smooth_value(const GridDensity& d, const Sampler& sampler, double x, double y, double& out);
/// Marching squares on a lattice of kContourStep pixels over the plot; strokes every segment and
/// labels the level at its rightmost point.
void draw_contours(cairo_t* cr, const GridDensity& d, const Mapping& m,
                   const std::vector<ContourOverlay>& contours);
void draw_polylines(cairo_t* cr, const Mapping& m, const std::vector<PolylineOverlay>& lines);
void draw_colour_bar(cairo_t* cr, const DensityFigureLayout& layout, const std::string& label,
                     bool any_outside);

inline const std::array<Colour, 7> kCurveColours{{{0.000, 0.447, 0.698},
                                                  {0.835, 0.369, 0.000},
                                                  {0.000, 0.620, 0.451},
                                                  {0.800, 0.475, 0.655},
                                                  {0.337, 0.706, 0.914},
                                                  {0.902, 0.624, 0.000},
                                                  {0.000, 0.000, 0.000}}};
void set_curve_dash(cairo_t* cr, std::size_t index);

}  // namespace kinerr::plot_canvas
