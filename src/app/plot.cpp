#include "kinerr/app/plot.hpp"

#include "app/plot_canvas.hpp"
#include "app/png_writer.hpp"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "kinerr/app/io.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {

using namespace plot_canvas;

namespace {

cairo_status_t append_png_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

// Encoded in memory, then written by io's one atomic writer (O_EXCL temporary, fsync, rename):
// readers never see a half-written PNG, and a full disk leaves no temporary behind.
void write_png_atomically(cairo_surface_t* surface, const std::filesystem::path& path) {
  if (path.empty() || !path.has_filename())
    throw OutputError("cannot write PNG '" + path.string() + "': not a file name");
  std::string bytes;
  const cairo_status_t status =
      cairo_surface_write_to_png_stream(surface, append_png_bytes, &bytes);
  if (status != CAIRO_STATUS_SUCCESS)
    throw OutputError("cannot write PNG '" + path.string() +
                      "': " + cairo_status_to_string(status));
  write_file_atomically(path, bytes);
}

// -----------------------------------------------------------------------------------------------

Colour density_colour(double value, double value_min, double value_max) {
  if (value < 0.0 && value_min < 0.0 && -value > kZeroBand * (value_max - value_min))
    return ramp(kNegativeRamp, value / value_min);
  if (value <= 0.0 || !(value_max > 0.0)) return kPositiveRamp[0].c;
  return ramp(kPositiveRamp, value / value_max);
}

DensityFigureLayout density_figure_layout(const DensityFigure& figure) {
  if (figure.panels.empty()) throw InvalidInput("panels", "needs at least one panel");
  if (figure.panels.size() > kMaxDensityPanels)
    throw InvalidInput("panels", "at most " + std::to_string(kMaxDensityPanels) + " panels");
  for (std::size_t i = 0; i < figure.panels.size(); ++i) validate_panel(figure.panels[i], i);
  for (std::size_t k = 0; k < figure.circles.size(); ++k) {
    const CircleOverlay& c = figure.circles[k];
    const std::string field = "circles[" + std::to_string(k) + "]";
    if (!std::isfinite(c.x) || !std::isfinite(c.y))
      throw InvalidInput(field + ".centre", "must be finite");
    if (!std::isfinite(c.radius) || !(c.radius > 0.0))
      throw InvalidInput(field + ".radius", "must be finite and > 0");
  }
  for (double v : {figure.x_min, figure.x_max, figure.y_min, figure.y_max})
    if (!std::isfinite(v)) throw InvalidInput("window", "bounds must be finite");
  for (std::size_t k = 0; k < figure.contours.size(); ++k)
    if (!std::isfinite(figure.contours[k].level))
      throw InvalidInput("contours[" + std::to_string(k) + "].level", "must be finite");
  for (std::size_t k = 0; k < figure.polylines.size(); ++k)
    for (const auto& [x, y] : figure.polylines[k].points)
      if (!std::isfinite(x) || !std::isfinite(y))
        throw InvalidInput("polylines[" + std::to_string(k) + "].points", "must be finite");

  DensityFigureLayout layout;
  const Extent first = grid_extent(*figure.panels[0].density);
  const bool own_x = figure.x_min < figure.x_max;
  const bool own_y = figure.y_min < figure.y_max;
  layout.x_min = own_x ? figure.x_min : first.x_min;
  layout.x_max = own_x ? figure.x_max : first.x_max;
  layout.y_min = own_y ? figure.y_min : first.y_min;
  layout.y_max = own_y ? figure.y_max : first.y_max;

  double lowest = 0.0, highest = 0.0;
  bool seen = false;
  for (const DensityPanel& p : figure.panels) {
    const auto [lo, hi] = std::minmax_element(p.density->values.begin(), p.density->values.end());
    lowest = seen ? std::min(lowest, *lo) : *lo;
    highest = seen ? std::max(highest, *hi) : *hi;
    seen = true;
  }
  layout.value_min = std::min(0.0, lowest);
  layout.value_max = highest;
  if (!(layout.value_max > 0.0))  // nothing positive: keep a usable scale
    layout.value_max = layout.value_min < 0.0 ? -layout.value_min : 1.0;

  // Equal scales on x and y, so circles stay round.
  const double wx = layout.x_max - layout.x_min, wy = layout.y_max - layout.y_min;
  int pw = kPlotMax, ph = kPlotMax;
  if (wx > wy)
    ph = std::max(kPlotMin, static_cast<int>(std::lround(kPlotMax * wy / wx)));
  else if (wy > wx)
    pw = std::max(kPlotMin, static_cast<int>(std::lround(kPlotMax * wx / wy)));

  const int top = (figure.title.empty() ? kNoTitleBand : kTitleBand) + kPanelTitleBand;
  int x = 0;
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    x += kPanelLeft;
    layout.plots.push_back({x, top, pw, ph});
    x += pw + kPanelRight;
  }
  x += kBarGap;
  layout.colorbar = {x, top, kBarWidth, ph};
  layout.width = x + kBarWidth + kBarRight;
  layout.height = top + ph + kBottom;
  return layout;
}

void write_density_figure(const std::filesystem::path& path, const DensityFigure& figure) {
  const DensityFigureLayout layout = density_figure_layout(figure);
  SurfacePtr surface = make_surface(layout.width, layout.height);
  ContextPtr context = make_context(surface.get());
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);

  set_colour(cr, kInk);
  const int panel_top = layout.plots[0].y;
  if (!figure.title.empty())
    draw_text(cr, figure.title, layout.width / 2.0, 28.0, kFigureTitleSize, HAlign::centre,
              VAlign::middle, true);
  bool any_outside = false;
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    const Mapping m{layout.plots[i], layout.x_min, layout.x_max, layout.y_min, layout.y_max};
    any_outside |=
        draw_heat_map(cr, *figure.panels[i].density, m, layout.value_min, layout.value_max);
    const Sampler sampler(*figure.panels[i].density);
    const double scale = layout.value_max - layout.value_min;
    for (const CircleOverlay& c : figure.circles) draw_circle(cr, c, m, sampler, scale);
    draw_contours(cr, *figure.panels[i].density, m, figure.contours);
    draw_polylines(cr, m, figure.polylines);
    draw_axes(cr, m, figure.length_unit);
    set_colour(cr, kInk);
    draw_text(cr, figure.panels[i].title, m.rect.x + m.rect.width / 2.0, panel_top - 12.0,
              kPanelTitleSize, HAlign::centre, VAlign::baseline);
  }
  draw_colour_bar(cr, layout, figure.colorbar_label, any_outside);
  check_drawing(cr, path);
  cairo_surface_flush(surface.get());
  write_png_atomically(surface.get(), path);
}

void write_orientation_figure(const std::filesystem::path& path, const std::string& title,
                              const std::vector<OrientationCurve>& curves) {
  if (curves.empty()) throw InvalidInput("curves", "needs at least one curve");
  double theta_lo = 0.0, theta_hi = 0.0, v_lo = 0.0, v_hi = 0.0;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const std::string field = "curves[" + std::to_string(i) + "].density";
    const GridDensity* d = curves[i].density;
    if (d == nullptr) throw InvalidInput(field, "is null");
    if (d->kind != GridKind::orientation)
      throw InvalidInput(field + ".kind", std::string("unsupported grid kind '") +
                                              to_string(d->kind) + "' (needs orientation)");
    if (d->axes.size() != 1)
      throw InvalidInput(field + ".axes", "needs 1 axis, has " + std::to_string(d->axes.size()));
    validate_values(*d, field);
    const Axis& a = d->axes[0];
    const double lo = a.start, hi = a.value(a.count - 1);
    const auto [vl, vh] = std::minmax_element(d->values.begin(), d->values.end());
    theta_lo = i == 0 ? lo : std::min(theta_lo, lo);
    theta_hi = i == 0 ? hi : std::max(theta_hi, hi);
    v_lo = i == 0 ? *vl : std::min(v_lo, *vl);
    v_hi = i == 0 ? *vh : std::max(v_hi, *vh);
  }

  constexpr int kWidth = kOrientationFigureWidth, kHeight = kOrientationFigureHeight;
  const int top = title.empty() ? 24 : 60;
  const PixelRect r{92, top, kWidth - 92 - 32, kHeight - top - 72};
  // Degrees on the axis; the whole circle when every grid lies in [-180, 180].
  constexpr double kDeg = 180.0 / std::numbers::pi;
  constexpr double kSlack = 1e-9;
  // A window of the circle (an orientation grid with a range) gets its own axis.
  const bool whole_circle = theta_lo >= -std::numbers::pi - kSlack &&
                            theta_hi <= std::numbers::pi + kSlack &&
                            theta_hi - theta_lo > 1.9 * std::numbers::pi;
  const double x_min = whole_circle ? -180.0 : theta_lo * kDeg;
  double x_max = whole_circle ? 180.0 : theta_hi * kDeg;
  if (!(x_max > x_min)) x_max = x_min + 1.0;
  // From zero (or a little below the lowest value) to a little above the highest.
  const double y_max = v_hi > 0.0 ? 1.06 * v_hi : 1.0;
  const double y_min = v_lo < 0.0 ? v_lo - 0.04 * (y_max - v_lo) : 0.0;
  const Mapping m{r, x_min, x_max, y_min, y_max};

  SurfacePtr surface = make_surface(kWidth, kHeight);
  ContextPtr context = make_context(surface.get());
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);

  const Ticks xt = whole_circle ? Ticks{} : make_ticks(x_min, x_max, tick_target(r.width));
  Ticks xticks = xt;
  if (whole_circle) {
    for (int deg = -180; deg <= 180; deg += 45) {
      xticks.values.push_back(deg);
      xticks.labels.push_back(with_minus_sign(std::to_string(deg)));
    }
  }
  const Ticks yt = make_ticks(m.y_min, m.y_max, tick_target(r.height));

  // Light grid, then the zero line, then curves, then frame and labels on top.
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.90, 0.90, 0.90);
  for (double v : xticks.values) {
    const double x = std::round(m.px(v)) + 0.5;
    cairo_move_to(cr, x, r.y);
    cairo_line_to(cr, x, r.y + r.height);
  }
  for (double v : yt.values) {
    const double y = std::round(m.py(v)) + 0.5;
    cairo_move_to(cr, r.x, y);
    cairo_line_to(cr, r.x + r.width, y);
  }
  cairo_stroke(cr);
  if (m.y_min < 0.0) {
    cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
    cairo_move_to(cr, r.x, std::round(m.py(0.0)) + 0.5);
    cairo_line_to(cr, r.x + r.width, std::round(m.py(0.0)) + 0.5);
    cairo_stroke(cr);
  }

  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.width, r.height);
  cairo_clip(cr);
  cairo_set_line_width(cr, 2.2);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  std::vector<std::pair<double, double>> drawn;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const GridDensity& d = *curves[i].density;
    const Axis& a = d.axes[0];
    std::vector<std::pair<double, double>> pts;
    for (std::size_t l = 0; l < a.count; ++l) pts.emplace_back(a.value(l) * kDeg, d.values[l]);
    // A grid over the whole circle wraps: close the curve at +-180 degrees by interpolating
    // between its last and first samples.
    const bool periodic =
        std::abs(static_cast<double>(a.count) * a.step - kTwoPi) <= 1e-6 * kTwoPi && whole_circle;
    if (periodic && a.count > 1) {
      const double first = a.start, last = a.value(a.count - 1);
      const double gap = first + kTwoPi - last;
      const double w = (std::numbers::pi - last) / gap;
      const double edge = (1.0 - w) * d.values.back() + w * d.values.front();
      if (first > -std::numbers::pi + kSlack) pts.insert(pts.begin(), {-180.0, edge});
      if (last < std::numbers::pi - kSlack) pts.emplace_back(180.0, edge);
    }
    set_colour(cr, kCurveColours[i % kCurveColours.size()]);
    set_curve_dash(cr, i);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const double x = m.px(pts[k].first), y = m.py(pts[k].second);
      if (k == 0) {
        cairo_move_to(cr, x, y);
      } else {
        cairo_line_to(cr, x, y);
        // Points every few pixels along the curve, for placing the legend off the curves.
        const double x0 = m.px(pts[k - 1].first), y0 = m.py(pts[k - 1].second);
        const int steps = std::max(1, static_cast<int>(std::hypot(x - x0, y - y0) / 3.0));
        for (int q = 1; q <= steps; ++q)
          drawn.emplace_back(x0 + (x - x0) * q / steps, y0 + (y - y0) * q / steps);
      }
    }
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_restore(cr);

  draw_frame(cr, r);
  cairo_set_line_width(cr, 1.0);
  for (std::size_t k = 0; k < xticks.values.size(); ++k) {
    const double x = std::round(m.px(xticks.values[k])) + 0.5;
    cairo_move_to(cr, x, r.y + r.height + 0.5);
    cairo_line_to(cr, x, r.y + r.height + 5.5);
    cairo_stroke(cr);
    draw_text(cr, xticks.labels[k], x, r.y + r.height + 10.0, kTickLabelSize, HAlign::centre,
              VAlign::top);
  }
  for (std::size_t k = 0; k < yt.values.size(); ++k) {
    const double y = std::round(m.py(yt.values[k])) + 0.5;
    cairo_move_to(cr, r.x - 0.5, y);
    cairo_line_to(cr, r.x - 5.5, y);
    cairo_stroke(cr);
    draw_text(cr, yt.labels[k], r.x - 10.0, y, kTickLabelSize, HAlign::right, VAlign::middle);
  }
  draw_text(cr, "\u03B8 [deg]", r.x + r.width / 2.0, r.y + r.height + 38.0, kAxisLabelSize,
            HAlign::centre, VAlign::top);
  std::string yl = "p(\u03B8) [1/rad]";
  if (!yt.scale_note.empty()) yl += " (" + yt.scale_note + ")";
  draw_text(cr, yl, r.x - 66.0, r.y + r.height / 2.0, kAxisLabelSize, HAlign::centre,
            VAlign::baseline, false, -std::numbers::pi / 2);
  if (!title.empty())
    draw_text(cr, title, kWidth / 2.0, 30.0, kFigureTitleSize, HAlign::centre, VAlign::middle,
              true);

  // Legend for the curves that have a label, in the corner (upper right first) that hides the
  // fewest curve points.
  std::vector<std::size_t> labelled;
  double widest = 0.0;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (curves[i].label.empty()) continue;
    labelled.push_back(i);
    widest = std::max(widest, text_width(cr, curves[i].label, kTickLabelSize));
  }
  if (!labelled.empty()) {
    constexpr double kRow = 22.0, kSample = 30.0, kPad = 10.0;
    const double bw = kPad + kSample + 8.0 + widest + kPad;
    const double bh = kPad + kRow * static_cast<double>(labelled.size()) - 4.0 + kPad;
    constexpr double kInset = 10.0;
    const double left = r.x + kInset, right = r.x + r.width - bw - kInset;
    const double upper = r.y + kInset, lower = r.y + r.height - bh - kInset;
    const std::array<std::pair<double, double>, 5> spots{{{right, upper},
                                                          {left, upper},
                                                          {(left + right) / 2.0, upper},
                                                          {right, lower},
                                                          {left, lower}}};
    double bx = right, by = upper;
    std::size_t fewest = std::numeric_limits<std::size_t>::max();
    for (const auto& [sx, sy] : spots) {
      std::size_t hidden = 0;
      for (const auto& [px, py] : drawn)
        hidden += px >= sx - 3 && px <= sx + bw + 3 && py >= sy - 3 && py <= sy + bh + 3;
      if (hidden < fewest) {
        fewest = hidden;
        bx = sx;
        by = sy;
      }
    }
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.92);
    cairo_rectangle(cr, bx, by, bw, bh);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.7, 0.7, 0.7);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    for (std::size_t k = 0; k < labelled.size(); ++k) {
      const std::size_t i = labelled[k];
      const double y = by + kPad + 9.0 + kRow * static_cast<double>(k);
      set_colour(cr, kCurveColours[i % kCurveColours.size()]);
      set_curve_dash(cr, i);
      cairo_set_line_width(cr, 2.2);
      cairo_move_to(cr, bx + kPad, y);
      cairo_line_to(cr, bx + kPad + kSample, y);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
      set_colour(cr, kInk);
      draw_text(cr, curves[i].label, bx + kPad + kSample + 8.0, y, kTickLabelSize, HAlign::left,
                VAlign::middle);
    }
  }
  check_drawing(cr, path);
  cairo_surface_flush(surface.get());
  write_png_atomically(surface.get(), path);
}

std::uint32_t PngImage::at(int x, int y) const {
  if (x < 0 || y < 0 || x >= width || y >= height)
    throw InvalidInput("pixel", "(" + std::to_string(x) + ", " + std::to_string(y) +
                                    ") lies outside the " + std::to_string(width) + "x" +
                                    std::to_string(height) + " image");
  return pixels[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(x)];
}

PngImage read_png(const std::filesystem::path& path) {
  SurfacePtr png(cairo_image_surface_create_from_png(path.c_str()), &cairo_surface_destroy);
  const cairo_status_t status = cairo_surface_status(png.get());
  if (status != CAIRO_STATUS_SUCCESS)
    throw InvalidInput(path.string(),
                       std::string("is not a readable PNG: ") + cairo_status_to_string(status));
  PngImage image;
  image.width = cairo_image_surface_get_width(png.get());
  image.height = cairo_image_surface_get_height(png.get());
  // Repaint into ARGB32 so that every PNG flavour reads the same way.
  SurfacePtr argb(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width, image.height),
                  &cairo_surface_destroy);
  {
    ContextPtr cr = make_context(argb.get());
    cairo_set_operator(cr.get(), CAIRO_OPERATOR_SOURCE);
    cairo_set_source_surface(cr.get(), png.get(), 0.0, 0.0);
    cairo_paint(cr.get());
  }
  cairo_surface_flush(argb.get());
  const unsigned char* data = cairo_image_surface_get_data(argb.get());
  const int stride = cairo_image_surface_get_stride(argb.get());
  image.pixels.resize(static_cast<std::size_t>(image.width) *
                      static_cast<std::size_t>(image.height));
  for (int j = 0; j < image.height; ++j) {
    const auto* row =
        reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride);
    std::copy(row, row + image.width,
              image.pixels.begin() + static_cast<std::ptrdiff_t>(j) * image.width);
  }
  return image;
}

}  // namespace kinerr
