#include "kinerr/app/plot.hpp"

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

namespace {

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

const Colour kInk{0.13, 0.13, 0.13};
const Colour kNoData{0.80, 0.80, 0.80};
const Colour kNoDataHatch{0.72, 0.72, 0.72};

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

void set_colour(cairo_t* cr, const Colour& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

enum class HAlign { left, centre, right };
enum class VAlign { top, middle, baseline };

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& s, double size, bool bold = false) {
  set_font(cr, size, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.c_str(), &te);
  return te.x_advance;
}

// Draws `s` anchored at (x, y); `angle` rotates about the anchor (-pi/2 reads bottom to top).
void draw_text(cairo_t* cr, const std::string& s, double x, double y, double size, HAlign h,
               VAlign v, bool bold = false, double angle = 0.0) {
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

// ---------------------------------------------------------------------------------------------
// Ticks: 1, 2, 2.5 or 5 times a power of ten; a common power of ten is factored out of labels
// for very small or very large values and reported in `scale_note` ("×10⁻⁴").

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
  std::string scale_note;
};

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

struct Extent {
  double x_min, x_max, y_min, y_max;
};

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

// ---------------------------------------------------------------------------------------------
// Writing.

void check_drawing(cairo_t* cr, const std::filesystem::path& path) {
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    throw OutputError("cannot draw PNG '" + path.string() +
                      "': " + cairo_status_to_string(cairo_status(cr)));
}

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
        const std::size_t k[4] = {static_cast<std::size_t>(j * nx + i), static_cast<std::size_t>(j * nx + i + 1),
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
          segments.push_back({r.x + (i + hits[h].first) * kContourStep, r.y + (j + hits[h].second) * kContourStep,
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
      const double a = (30.0 + 50.0 * static_cast<double>(&c - contours.data())) * std::numbers::pi / 180.0;
      const double ux = std::cos(a), uy = -std::sin(a);
      const auto far = std::max_element(segments.begin(), segments.end(), [&](const auto& p, const auto& q) {
        return p[0] * ux + p[1] * uy < q[0] * ux + q[1] * uy;
      });
      const double bw = text_width(cr, c.label, kNoteSize) + 8.0, bh = kNoteSize + 6.0;
      const double bx = std::clamp((*far)[0] + ux * (0.5 * bw + 3.0) - 0.5 * bw, r.x + 2.0, r.x + r.width - bw - 2.0);
      const double by = std::clamp((*far)[1] + uy * (0.5 * bh + 3.0) - 0.5 * bh, r.y + 2.0, r.y + r.height - bh - 2.0);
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

const std::array<Colour, 7> kCurveColours{{{0.000, 0.447, 0.698},
                                           {0.835, 0.369, 0.000},
                                           {0.000, 0.620, 0.451},
                                           {0.800, 0.475, 0.655},
                                           {0.337, 0.706, 0.914},
                                           {0.902, 0.624, 0.000},
                                           {0.000, 0.000, 0.000}}};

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

}  // namespace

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
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, append_png_bytes, &bytes);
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
