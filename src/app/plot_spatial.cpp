#include "kinerr/app/plot_spatial.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "app/plot_canvas.hpp"
#include "app/png_writer.hpp"
#include "kinerr/app/plot.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {

using namespace plot_canvas;

void write_axis_map_figure(const std::filesystem::path& path, const std::string& title,
                           const std::vector<AxisMapPanel>& panels, int n_longitude, int n_z) {
  if (panels.empty() || panels.size() > kMaxDensityPanels)
    throw InvalidInput("panels", "needs 1 to " + std::to_string(kMaxDensityPanels) + " panels");
  if (n_longitude < 1) throw InvalidInput("n_longitude", "must be >= 1");
  if (n_z < 1) throw InvalidInput("n_z", "must be >= 1");
  double vmax = 0.0;
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const std::string field = "panels[" + std::to_string(k) + "].values";
    const auto* v = panels[k].values;
    if (v == nullptr) throw InvalidInput(field, "is null");
    if (v->size() != static_cast<std::size_t>(n_longitude) * static_cast<std::size_t>(n_z))
      throw InvalidInput(field, "holds " + std::to_string(v->size()) + " values, the map needs " +
                                    std::to_string(n_longitude * n_z));
    for (double x : *v)
      if (!std::isfinite(x)) throw InvalidInput(field, "must be finite");
    vmax = std::max(vmax, *std::max_element(v->begin(), v->end()));
  }
  if (!(vmax > 0.0)) vmax = 1.0;
  double vmin = 0.0;
  for (const auto& p : panels)
    vmin = std::min(vmin, *std::min_element(p.values->begin(), p.values->end()));

  // Each panel 2:1 (360 deg of longitude across, z in [-1, 1] up: equal areas look equal).
  constexpr int kPlotW = 520, kPlotH = 260, kLeft = 78, kGap = 70, kTop = 92;
  const int n = static_cast<int>(panels.size());
  DensityFigureLayout layout;
  layout.width = kLeft + n * kPlotW + (n - 1) * kGap + kBarGap + kBarWidth + kBarRight;
  layout.height = kTop + kPlotH + kBottom + 10;
  for (int k = 0; k < n; ++k)
    layout.plots.push_back({kLeft + k * (kPlotW + kGap), kTop, kPlotW, kPlotH});
  layout.colorbar = {kLeft + n * kPlotW + (n - 1) * kGap + kBarGap, kTop, kBarWidth, kPlotH};
  layout.value_min = vmin;
  layout.value_max = vmax;

  SurfacePtr surface = make_surface(layout.width, layout.height);
  ContextPtr context = make_context(surface.get());
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  const Ticks zt = make_ticks(-1.0, 1.0, 5);
  for (int k = 0; k < n; ++k) {
    const PixelRect& r = layout.plots[static_cast<std::size_t>(k)];
    const Mapping m{r, -180.0, 180.0, -1.0, 1.0};
    const auto& v = *panels[static_cast<std::size_t>(k)].values;
    for (int iz = 0; iz < n_z; ++iz)
      for (int ip = 0; ip < n_longitude; ++ip) {
        const double x0 = -180.0 + 360.0 * ip / n_longitude,
                     x1 = -180.0 + 360.0 * (ip + 1) / n_longitude;
        const double z0 = -1.0 + 2.0 * iz / n_z, z1 = -1.0 + 2.0 * (iz + 1) / n_z;
        set_colour(cr,
                   density_colour(v[static_cast<std::size_t>(iz * n_longitude + ip)], vmin, vmax));
        cairo_rectangle(cr, std::floor(m.px(x0)), std::floor(m.py(z1)),
                        std::ceil(m.px(x1)) - std::floor(m.px(x0)),
                        std::ceil(m.py(z0)) - std::floor(m.py(z1)));
        cairo_fill(cr);
      }
    draw_frame(cr, r);
    set_colour(cr, kInk);
    cairo_set_line_width(cr, 1.0);
    for (int deg = -180; deg <= 180; deg += 90) {
      const double x = std::round(m.px(deg)) + 0.5;
      cairo_move_to(cr, x, r.y + r.height + 0.5);
      cairo_line_to(cr, x, r.y + r.height + 5.5);
      cairo_stroke(cr);
      draw_text(cr, with_minus_sign(std::to_string(deg)), x, r.y + r.height + 10.0, kTickLabelSize,
                HAlign::centre, VAlign::top);
    }
    for (std::size_t t = 0; t < zt.values.size(); ++t) {
      const double y = std::round(m.py(zt.values[t])) + 0.5;
      cairo_move_to(cr, r.x - 0.5, y);
      cairo_line_to(cr, r.x - 5.5, y);
      cairo_stroke(cr);
      draw_text(cr, zt.labels[t], r.x - 10.0, y, kTickLabelSize, HAlign::right, VAlign::middle);
    }
    draw_text(cr, "axis longitude [deg]", r.x + r.width / 2.0, r.y + r.height + 34.0,
              kAxisLabelSize, HAlign::centre, VAlign::top);
    draw_text(cr, "axis z = cos(colatitude)", r.x - 52.0, r.y + r.height / 2.0, kAxisLabelSize,
              HAlign::centre, VAlign::baseline, false, -std::numbers::pi / 2);
    draw_text(cr, panels[static_cast<std::size_t>(k)].title, r.x + r.width / 2.0, r.y - 14.0,
              kPanelTitleSize, HAlign::centre, VAlign::baseline);
  }
  draw_colour_bar(cr, layout, "density w.r.t. normalised area", false);
  if (!title.empty())
    draw_text(cr, title, layout.width / 2.0, 30.0, kFigureTitleSize, HAlign::centre, VAlign::middle,
              true);
  check_drawing(cr, path);
  cairo_surface_flush(surface.get());
  write_png_atomically(surface.get(), path);
}

}  // namespace kinerr
