#include "app/plot_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace kinerr::plot_canvas {

std::uint32_t pack(const Colour& c) {
  auto byte = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  return 0xFF000000u | (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
}

// ---------------------------------------------------------------------------------------------
// Cairo helpers.

SurfacePtr make_surface(int width, int height) {
  SurfacePtr s(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
               &cairo_surface_destroy);
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw OutputError("cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                      " image: " + cairo_status_to_string(cairo_surface_status(s.get())));
  return s;
}

ContextPtr make_context(cairo_surface_t* surface) {
  ContextPtr cr(cairo_create(surface), &cairo_destroy);
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS)
    throw OutputError(std::string("cannot draw: ") +
                      cairo_status_to_string(cairo_status(cr.get())));
  return cr;
}

void set_colour(cairo_t* cr, const Colour& c, double alpha) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s, double size, bool bold) {
  set_font(cr, size, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.c_str(), &te);
  return te.x_advance;
}

// Draws `s` anchored at (x, y); `angle` rotates about the anchor (-pi/2 reads bottom to top).
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double size, HAlign h,
               VAlign v, bool bold, double angle) {
  if (s.empty()) return;
  set_font(cr, size, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.c_str(), &te);
  const double dx = h == HAlign::left     ? 0.0
                    : h == HAlign::centre ? -te.x_advance / 2
                                          : -te.x_advance;
  // Vertical placement from the font's ascent so that labels of one row line up.
  const double cap = 0.72 * size;
  const double dy = v == VAlign::top ? cap : v == VAlign::middle ? cap / 2 : 0.0;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  cairo_move_to(cr, dx, dy);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

std::string superscript(int n) {
  static const char* digits[] = {"\u2070", "\u00B9", "\u00B2", "\u00B3", "\u2074",
                                 "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string out = n < 0 ? "\u207B" : "";
  for (char ch : std::to_string(std::abs(n))) out += digits[ch - '0'];
  return out;
}

std::string with_minus_sign(std::string s) {
  if (!s.empty() && s[0] == '-') s.replace(0, 1, kMinus);
  return s;
}

Ticks make_ticks(double lo, double hi, int target) {
  Ticks ticks;
  double span = hi - lo;
  if (!(span > 0.0)) span = std::max(std::abs(hi), 1.0);
  const double raw = span / std::max(target, 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw * (1.0 - 1e-9)) {
      step = m * mag;
      break;
    }
  }
  const auto k0 = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const auto k1 = static_cast<long long>(std::floor(hi / step + 1e-9));
  double max_abs = 0.0;
  for (long long k = k0; k <= k1; ++k) {
    ticks.values.push_back(static_cast<double>(k) * step);
    max_abs = std::max(max_abs, std::abs(ticks.values.back()));
  }
  int exponent = 0;
  if (max_abs >= 1e5 || (max_abs > 0.0 && max_abs < 1e-2))
    exponent = static_cast<int>(std::floor(std::log10(max_abs)));
  const double scale = std::pow(10.0, exponent);
  const double scaled_step = step / scale;
  int decimals = 0;
  for (; decimals < 9; ++decimals) {
    const double x = scaled_step * std::pow(10.0, decimals);
    if (std::abs(x - std::round(x)) < 1e-6 * std::max(1.0, x)) break;
  }
  for (double v : ticks.values) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(decimals) << v / scale;
    ticks.labels.push_back(with_minus_sign(out.str()));
  }
  if (exponent != 0) ticks.scale_note = "\u00D710" + superscript(exponent);
  return ticks;
}

std::string short_number(double v) {
  std::ostringstream out;
  out << std::setprecision(2) << v;
  std::string s = out.str();
  const auto e = s.find('e');
  if (e != std::string::npos) {  // 1.2e-05 -> 1.2×10⁻⁵
    const int exponent = std::stoi(s.substr(e + 1));
    s = s.substr(0, e) + "\u00D710" + superscript(exponent);
  }
  return with_minus_sign(s);
}

int tick_target(int pixels) { return std::max(6, pixels / 55); }

std::string axis_label(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

// ---------------------------------------------------------------------------------------------
// Validation.

void rethrow_with_prefix(const InvalidInput& e, const std::string& prefix) {
  const std::string what = e.what();
  const std::string rule =
      what.size() > e.field().size() + 2 ? what.substr(e.field().size() + 2) : what;
  throw InvalidInput(prefix + e.field(), rule);
}

void validate_values(const GridDensity& d, const std::string& field) {
  if (d.values.empty()) throw InvalidInput(field + ".values", "is empty");
  for (std::size_t i = 0; i < d.axes.size(); ++i) {
    try {
      d.axes[i].validate();
    } catch (const InvalidInput& e) {
      rethrow_with_prefix(e, field + ".axes[" + std::to_string(i) + "].");
    }
  }
  if (d.values.size() != d.size())
    throw InvalidInput(field + ".values", "has " + std::to_string(d.values.size()) +
                                              " values but the axes need " +
                                              std::to_string(d.size()));
  for (std::size_t i = 0; i < d.values.size(); ++i)
    if (!std::isfinite(d.values[i]))
      throw InvalidInput(field + ".values",
                         "must be finite (value " + std::to_string(i) + " is not)");
}

void validate_panel(const DensityPanel& panel, std::size_t index) {
  const std::string field = "panels[" + std::to_string(index) + "].density";
  if (panel.density == nullptr) throw InvalidInput(field, "is null");
  const GridDensity& d = *panel.density;
  if (d.kind != GridKind::cartesian_xy && d.kind != GridKind::polar_rphi)
    throw InvalidInput(field + ".kind", std::string("unsupported grid kind '") + to_string(d.kind) +
                                            "' (needs cartesian_xy or polar_rphi)");
  if (d.axes.size() != 2)
    throw InvalidInput(field + ".axes", "needs 2 axes, has " + std::to_string(d.axes.size()));
  validate_values(d, field);
  if (d.kind == GridKind::polar_rphi && d.axes[0].start < 0.0)
    throw InvalidInput(field + ".axes[0].start", "radius must be >= 0");
}

Extent grid_extent(const GridDensity& d) {
  if (d.kind == GridKind::cartesian_xy) {
    const Axis& ax = d.axes[0];
    const Axis& ay = d.axes[1];
    return {ax.start - 0.5 * ax.step, ax.value(ax.count - 1) + 0.5 * ax.step,
            ay.start - 0.5 * ay.step, ay.value(ay.count - 1) + 0.5 * ay.step};
  }
  const Axis& ar = d.axes[0];
  const double r = ar.value(ar.count - 1) + 0.5 * ar.step;
  return {-r, r, -r, r};
}

// ---------------------------------------------------------------------------------------------
// Writing.

void check_drawing(cairo_t* cr, const std::filesystem::path& path) {
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    throw OutputError("cannot draw PNG '" + path.string() +
                      "': " + cairo_status_to_string(cairo_status(cr)));
}

// Fills the plot area pixel by pixel; returns whether any pixel lay outside the grid.
bool draw_heat_map(cairo_t* cr, const GridDensity& density, const Mapping& m, double vmin,
                   double vmax) {
  const PixelRect& r = m.rect;
  SurfacePtr image = make_surface(r.width, r.height);
  cairo_surface_flush(image.get());
  unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());

  const Sampler sampler(density);
  const double pw = (m.x_max - m.x_min) / r.width;
  const double ph = (m.y_max - m.y_min) / r.height;
  // Cells smaller than a pixel are averaged over sub-samples instead of aliased.
  constexpr int kMaxSubsamples = 6;
  const int sub = std::clamp(static_cast<int>(std::ceil(std::max(pw, ph) / sampler.cell_size())), 1,
                             kMaxSubsamples);
  bool any_outside = false;
  for (int j = 0; j < r.height; ++j) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride);
    for (int i = 0; i < r.width; ++i) {
      double sum = 0.0;
      int inside = 0;
      for (int a = 0; a < sub; ++a) {
        for (int b = 0; b < sub; ++b) {
          const double x = m.x_min + (i + (a + 0.5) / sub) * pw;
          const double y = m.y_max - (j + (b + 0.5) / sub) * ph;
          double v = 0.0;
          if (sampler.value(x, y, v)) {
            sum += v;
            ++inside;
          }
        }
      }
      if (inside > 0) {
        row[i] = pack(density_colour(sum / inside, vmin, vmax));
      } else {
        any_outside = true;
        row[i] = pack((i + j) % 8 == 0 ? kNoDataHatch : kNoData);
      }
    }
  }
  cairo_surface_mark_dirty(image.get());
  cairo_save(cr);
  cairo_set_source_surface(cr, image.get(), r.x, r.y);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_rectangle(cr, r.x, r.y, r.width, r.height);
  cairo_fill(cr);
  cairo_restore(cr);
  return any_outside;
}

void draw_frame(cairo_t* cr, const PixelRect& r) {
  set_colour(cr, kInk);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, r.x - 0.5, r.y - 0.5, r.width + 1.0, r.height + 1.0);
  cairo_stroke(cr);
}

void draw_axes(cairo_t* cr, const Mapping& m, const std::string& unit) {
  const PixelRect& r = m.rect;
  draw_frame(cr, r);
  constexpr double kTick = 5.0;
  cairo_set_line_width(cr, 1.0);
  const Ticks xt = make_ticks(m.x_min, m.x_max, tick_target(r.width));
  for (std::size_t k = 0; k < xt.values.size(); ++k) {
    const double x = std::round(m.px(xt.values[k])) + 0.5;
    cairo_move_to(cr, x, r.y + r.height + 0.5);
    cairo_line_to(cr, x, r.y + r.height + 0.5 + kTick);
    cairo_stroke(cr);
    draw_text(cr, xt.labels[k], x, r.y + r.height + kTick + 5.0, kTickLabelSize, HAlign::centre,
              VAlign::top);
  }
  const Ticks yt = make_ticks(m.y_min, m.y_max, tick_target(r.height));
  for (std::size_t k = 0; k < yt.values.size(); ++k) {
    const double y = std::round(m.py(yt.values[k])) + 0.5;
    cairo_move_to(cr, r.x - 0.5, y);
    cairo_line_to(cr, r.x - 0.5 - kTick, y);
    cairo_stroke(cr);
    draw_text(cr, yt.labels[k], r.x - kTick - 5.0, y, kTickLabelSize, HAlign::right,
              VAlign::middle);
  }
  std::string xl = axis_label("x", unit), yl = axis_label("y", unit);
  if (!xt.scale_note.empty()) xl += " " + xt.scale_note;
  if (!yt.scale_note.empty()) yl += " " + yt.scale_note;
  draw_text(cr, xl, r.x + r.width / 2.0, r.y + r.height + 38.0, kAxisLabelSize, HAlign::centre,
            VAlign::top);
  draw_text(cr, yl, r.x - 58.0, r.y + r.height / 2.0, kAxisLabelSize, HAlign::centre,
            VAlign::baseline, false, -std::numbers::pi / 2);
}

void draw_label_box(cairo_t* cr, const std::string& text, double bx, double by, double bw,
                    double bh) {
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
  cairo_rectangle(cr, bx, by, bw, bh);
  cairo_fill(cr);
  set_colour(cr, kInk);
  draw_text(cr, text, bx + bw / 2.0, by + bh / 2.0, kNoteSize, HAlign::centre, VAlign::middle);
}

// Mean |value| / scale under a pixel box: how much data a label placed there would hide.
double data_under(const Sampler& sampler, const Mapping& m, double bx, double by, double bw,
                  double bh, double scale) {
  constexpr int kNx = 6, kNy = 3;
  double sum = 0.0;
  for (int a = 0; a < kNx; ++a) {
    for (int b = 0; b < kNy; ++b) {
      const double px = bx + (a + 0.5) * bw / kNx, py = by + (b + 0.5) * bh / kNy;
      const double x = m.x_min + (px - m.rect.x) / m.sx();
      const double y = m.y_max - (py - m.rect.y) / m.sy();
      double v = 0.0;
      if (sampler.value(x, y, v)) sum += std::abs(v);
    }
  }
  return sum / (kNx * kNy * scale);
}

void draw_circle(cairo_t* cr, const CircleOverlay& c, const Mapping& m, const Sampler& sampler,
                 double scale) {
  const PixelRect& r = m.rect;
  const double cx = m.px(c.x), cy = m.py(c.y);
  const double rx = c.radius * m.sx(), ry = c.radius * m.sy();
  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.width, r.height);
  cairo_clip(cr);
  cairo_new_path(cr);
  cairo_save(cr);
  cairo_translate(cr, cx, cy);
  cairo_scale(cr, rx, ry);
  cairo_arc(cr, 0.0, 0.0, 1.0, 0.0, kTwoPi);
  cairo_restore(cr);
  // White under dark dashes: visible on white (zero) and on dark (peak) colours alike.
  cairo_set_line_width(cr, 1.6);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.9);
  cairo_stroke_preserve(cr);
  const double dashes[] = {6.0, 4.0};
  cairo_set_dash(cr, dashes, 2, 0.0);
  set_colour(cr, kInk);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);

  if (!c.label.empty()) {
    const double bw = text_width(cr, c.label, kNoteSize) + 8.0;
    const double bh = kNoteSize + 6.0;
    constexpr double kOffset = 5.0;
    // Among the spots next to the circle where the whole label fits, the one hiding the least
    // data; outside the circle preferred, and the listed order breaks near-ties.
    constexpr double kInsidePenalty = 0.01, kOrderPenalty = 1e-4;
    double best = std::numeric_limits<double>::infinity(), best_x = 0.0, best_y = 0.0;
    int order = 0;
    for (double side : {1.0, -1.0}) {
      for (double deg :
           {45.0, 135.0, -45.0, -135.0, 60.0, 120.0, 30.0, 150.0, 90.0, -90.0, 0.0, 180.0}) {
        const double a = deg * std::numbers::pi / 180.0;
        const double ux = std::cos(a), uy = -std::sin(a);
        const double ax = cx + rx * ux + side * kOffset * ux;
        const double ay = cy + ry * uy + side * kOffset * uy;
        const double bx = ax - bw / 2.0 + side * ux * bw / 2.0;
        const double by = ay - bh / 2.0 + side * uy * bh / 2.0;
        const double penalty = kOrderPenalty * order++ + (side < 0.0 ? kInsidePenalty : 0.0);
        if (bx >= r.x + 2 && by >= r.y + 2 && bx + bw <= r.x + r.width - 2 &&
            by + bh <= r.y + r.height - 2) {
          const double score = data_under(sampler, m, bx, by, bw, bh, scale) + penalty;
          if (score < best) {
            best = score;
            best_x = bx;
            best_y = by;
          }
        }
      }
    }
    if (std::isfinite(best)) draw_label_box(cr, c.label, best_x, best_y, bw, bh);
  }
  cairo_restore(cr);
}

// ---------------------------------------------------------------------------------------------
// Contours and polylines.

/// Density at (x, y) interpolated bilinearly between cartesian cell centres (the heat map shows
/// cells; contours need a continuous function), or the polar sampler's bilinear value.
bool smooth_value(const GridDensity& d, const Sampler& sampler, double x, double y, double& out) {
  if (d.kind != GridKind::cartesian_xy) return sampler.value(x, y, out);
  const Axis& ax = d.axes[0];
  const Axis& ay = d.axes[1];
  const double fx = (x - ax.start) / ax.step, fy = (y - ay.start) / ay.step;
  if (!(fx >= -0.5 && fy >= -0.5 && fx <= static_cast<double>(ax.count) - 0.5 &&
        fy <= static_cast<double>(ay.count) - 0.5))
    return false;
  const double cx = std::clamp(fx, 0.0, static_cast<double>(ax.count - 1));
  const double cy = std::clamp(fy, 0.0, static_cast<double>(ay.count - 1));
  const auto i0 = std::min(static_cast<std::size_t>(cx), ax.count - 1);
  const auto j0 = std::min(static_cast<std::size_t>(cy), ay.count - 1);
  const std::size_t i1 = std::min(i0 + 1, ax.count - 1), j1 = std::min(j0 + 1, ay.count - 1);
  const double u = cx - static_cast<double>(i0), v = cy - static_cast<double>(j0);
  const double* p = d.values.data();
  const std::size_t n = ay.count;
  out = (1 - u) * ((1 - v) * p[i0 * n + j0] + v * p[i0 * n + j1]) +
        u * ((1 - v) * p[i1 * n + j0] + v * p[i1 * n + j1]);
  return true;
}

/// Marching squares on a lattice of kContourStep pixels over the plot; strokes every segment and
/// labels the level at its rightmost point.
void draw_contours(cairo_t* cr, const GridDensity& d, const Mapping& m,
                   const std::vector<ContourOverlay>& contours) {
  if (contours.empty()) return;
  constexpr double kContourStep = 2.0;
  const PixelRect& r = m.rect;
  const int nx = static_cast<int>(r.width / kContourStep) + 1;
  const int ny = static_cast<int>(r.height / kContourStep) + 1;
  const Sampler sampler(d);
  std::vector<double> value(static_cast<std::size_t>(nx * ny));
  std::vector<char> inside(value.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double px = r.x + i * kContourStep, py = r.y + j * kContourStep;
      const double x = m.x_min + (px - r.x) / m.sx(), y = m.y_max - (py - r.y) / m.sy();
      double v = 0.0;
      inside[static_cast<std::size_t>(j * nx + i)] = smooth_value(d, sampler, x, y, v);
      value[static_cast<std::size_t>(j * nx + i)] = v;
    }
  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.width, r.height);
  cairo_clip(cr);
  for (const ContourOverlay& c : contours) {
    std::vector<std::array<double, 4>> segments;
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        const std::size_t k[4] = {static_cast<std::size_t>(j * nx + i),
                                  static_cast<std::size_t>(j * nx + i + 1),
                                  static_cast<std::size_t>((j + 1) * nx + i + 1),
                                  static_cast<std::size_t>((j + 1) * nx + i)};
        if (!(inside[k[0]] && inside[k[1]] && inside[k[2]] && inside[k[3]])) continue;
        const double corner_x[4] = {0, 1, 1, 0}, corner_y[4] = {0, 0, 1, 1};
        // Crossing points on the four edges, in cell order.
        std::vector<std::pair<double, double>> hits;
        for (int e = 0; e < 4; ++e) {
          const double a = value[k[e]] - c.level, b = value[k[(e + 1) % 4]] - c.level;
          if ((a < 0.0) == (b < 0.0)) continue;
          const double t = a / (a - b);
          hits.emplace_back(corner_x[e] + t * (corner_x[(e + 1) % 4] - corner_x[e]),
                            corner_y[e] + t * (corner_y[(e + 1) % 4] - corner_y[e]));
        }
        for (std::size_t h = 0; h + 1 < hits.size(); h += 2)
          segments.push_back({r.x + (i + hits[h].first) * kContourStep,
                              r.y + (j + hits[h].second) * kContourStep,
                              r.x + (i + hits[h + 1].first) * kContourStep,
                              r.y + (j + hits[h + 1].second) * kContourStep});
      }
    if (segments.empty()) continue;
    for (int pass = 0; pass < 2; ++pass) {  // white halo, then ink
      cairo_set_line_width(cr, pass == 0 ? 3.2 : 1.4);
      if (pass == 0)
        cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
      else
        set_colour(cr, kInk);
      for (const auto& s : segments) {
        cairo_move_to(cr, s[0], s[1]);
        cairo_line_to(cr, s[2], s[3]);
      }
      cairo_stroke(cr);
    }
    if (!c.label.empty()) {
      // Nested contours get their labels in different directions (the k-th towards
      // 30 + 50 k degrees, counter-clockwise from the right), at the contour's furthest point.
      const double a =
          (30.0 + 50.0 * static_cast<double>(&c - contours.data())) * std::numbers::pi / 180.0;
      const double ux = std::cos(a), uy = -std::sin(a);
      const auto far =
          std::max_element(segments.begin(), segments.end(), [&](const auto& p, const auto& q) {
            return p[0] * ux + p[1] * uy < q[0] * ux + q[1] * uy;
          });
      const double bw = text_width(cr, c.label, kNoteSize) + 8.0, bh = kNoteSize + 6.0;
      const double bx = std::clamp((*far)[0] + ux * (0.5 * bw + 3.0) - 0.5 * bw, r.x + 2.0,
                                   r.x + r.width - bw - 2.0);
      const double by = std::clamp((*far)[1] + uy * (0.5 * bh + 3.0) - 0.5 * bh, r.y + 2.0,
                                   r.y + r.height - bh - 2.0);
      draw_label_box(cr, c.label, bx, by, bw, bh);
    }
  }
  cairo_restore(cr);
}

void draw_polylines(cairo_t* cr, const Mapping& m, const std::vector<PolylineOverlay>& lines) {
  const PixelRect& r = m.rect;
  cairo_save(cr);
  cairo_rectangle(cr, r.x, r.y, r.width, r.height);
  cairo_clip(cr);
  for (const PolylineOverlay& line : lines) {
    if (line.points.empty()) continue;
    for (int pass = 0; pass < 2; ++pass) {
      cairo_set_line_width(cr, pass == 0 ? 4.5 : 2.2);
      if (pass == 0)
        cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.8);
      else
        cairo_set_source_rgb(cr, 0.15, 0.30, 0.55);
      for (std::size_t k = 0; k < line.points.size(); ++k) {
        const double x = m.px(line.points[k].first), y = m.py(line.points[k].second);
        if (k == 0)
          cairo_move_to(cr, x, y);
        else
          cairo_line_to(cr, x, y);
      }
      cairo_stroke(cr);
    }
    if (!line.dots) continue;
    for (std::size_t k = 0; k < line.points.size(); ++k) {
      const double x = m.px(line.points[k].first), y = m.py(line.points[k].second);
      const bool tool = k + 1 == line.points.size();
      if (tool)
        cairo_rectangle(cr, x - 4.0, y - 4.0, 8.0, 8.0);
      else
        cairo_arc(cr, x, y, 4.0, 0.0, kTwoPi);
      cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
      cairo_fill_preserve(cr);
      cairo_set_source_rgb(cr, 0.15, 0.30, 0.55);
      cairo_set_line_width(cr, 1.6);
      cairo_stroke(cr);
    }
  }
  cairo_restore(cr);
}

void draw_colour_bar(cairo_t* cr, const DensityFigureLayout& layout, const std::string& label,
                     bool any_outside) {
  const PixelRect& r = layout.colorbar;
  const double vmin = layout.value_min, vmax = layout.value_max;
  SurfacePtr image = make_surface(r.width, r.height);
  cairo_surface_flush(image.get());
  unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());
  for (int j = 0; j < r.height; ++j) {
    const double v = vmax - (j + 0.5) / r.height * (vmax - vmin);
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(j) * stride);
    std::fill(row, row + r.width, pack(density_colour(v, vmin, vmax)));
  }
  cairo_surface_mark_dirty(image.get());
  cairo_set_source_surface(cr, image.get(), r.x, r.y);
  cairo_rectangle(cr, r.x, r.y, r.width, r.height);
  cairo_fill(cr);
  draw_frame(cr, r);

  const Ticks ticks = make_ticks(vmin, vmax, tick_target(r.height));
  double widest = 0.0;
  for (std::size_t k = 0; k < ticks.values.size(); ++k) {
    const double y = std::round(r.y + (vmax - ticks.values[k]) / (vmax - vmin) * r.height) + 0.5;
    cairo_move_to(cr, r.x + r.width + 0.5, y);
    cairo_line_to(cr, r.x + r.width + 5.5, y);
    cairo_stroke(cr);
    draw_text(cr, ticks.labels[k], r.x + r.width + 9.0, y, kTickLabelSize, HAlign::left,
              VAlign::middle);
    widest = std::max(widest, text_width(cr, ticks.labels[k], kTickLabelSize));
  }
  std::string text = label;
  if (!ticks.scale_note.empty()) text += " (" + ticks.scale_note + ")";
  draw_text(cr, text, r.x + r.width + 18.0 + widest, r.y + r.height / 2.0, kAxisLabelSize,
            HAlign::centre, VAlign::top, false, -std::numbers::pi / 2);

  // Notes below the bar: how negative values and missing data look.
  double y = r.y + r.height + 14.0;
  auto note = [&](const Colour& swatch, const std::string& s) {
    set_colour(cr, swatch);
    cairo_rectangle(cr, r.x, y, 12.0, 12.0);
    cairo_fill(cr);
    set_colour(cr, kInk);
    draw_text(cr, s, r.x + 18.0, y + 6.0, kNoteSize, HAlign::left, VAlign::middle);
    y += 18.0;
  };
  if (vmin < 0.0) note(density_colour(vmin / 2.0, vmin, vmax), "< 0, min " + short_number(vmin));
  if (any_outside) note(kNoData, "outside grid");
}

void set_curve_dash(cairo_t* cr, std::size_t index) {
  static const double dashed[] = {9.0, 4.0};
  static const double dotted[] = {2.0, 3.0};
  static const double dash_dot[] = {9.0, 3.0, 2.0, 3.0};
  switch ((index / kCurveColours.size() + index) % 4) {
    case 0:
      cairo_set_dash(cr, nullptr, 0, 0.0);
      break;
    case 1:
      cairo_set_dash(cr, dashed, 2, 0.0);
      break;
    case 2:
      cairo_set_dash(cr, dash_dot, 4, 0.0);
      break;
    default:
      cairo_set_dash(cr, dotted, 2, 0.0);
      break;
  }
}

}  // namespace kinerr::plot_canvas
