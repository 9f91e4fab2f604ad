#include "kinerr/core/grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {
constexpr double two_pi = 2.0 * std::numbers::pi;

void require_same_grid(const GridDensity& a, const GridDensity& b) {
  bool same =
      a.kind == b.kind && a.axes.size() == b.axes.size() && a.values.size() == b.values.size();
  for (std::size_t i = 0; same && i < a.axes.size(); ++i) {
    const Axis &u = a.axes[i], &v = b.axes[i];
    same = u.count == v.count && std::abs(u.start - v.start) <= 1e-12 * (1 + std::abs(u.start)) &&
           std::abs(u.step - v.step) <= 1e-12 * std::abs(u.step);
  }
  if (!same) throw InvalidInput("grid", "the two densities are not on the same grid");
}
}  // namespace

void Axis::validate() const {
  if (count == 0) throw InvalidInput(name + ".count", "must be at least 1");
  if (!std::isfinite(start)) throw InvalidInput(name + ".start", "must be finite");
  if (!std::isfinite(step) || !(step > 0.0))
    throw InvalidInput(name + ".step", "must be finite and > 0");
}

Provenance Axis::describe() const {
  return {{"name", name}, {"unit", unit}, {"start", start}, {"step", step}, {"count", count}};
}

const char* to_string(GridKind kind) {
  switch (kind) {
    case GridKind::cartesian_xy:
      return "cartesian_xy";
    case GridKind::polar_rphi:
      return "polar_rphi";
    case GridKind::orientation:
      return "orientation";
    case GridKind::cartesian_xytheta:
      return "cartesian_xytheta";
  }
  return "unknown";
}

std::size_t GridDensity::size() const {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= a.count;
  return n;
}

void GridDensity::allocate() {
  std::size_t n = 1;
  for (const auto& a : axes) {
    a.validate();
    if (a.count > kMaxGridValues / n)
      throw ResourceLimit("grid: " + std::to_string(n) + " x " + std::to_string(a.count) +
                          " values exceed the limit of " + std::to_string(kMaxGridValues));
    n *= a.count;
  }
  values.assign(n, 0.0);
}

double GridDensity::cell_measure(std::size_t flat_index) const {
  switch (kind) {
    case GridKind::cartesian_xy:
      return axes[0].step * axes[1].step;
    case GridKind::polar_rphi: {
      const double r = axes[0].value(flat_index / axes[1].count);
      return r * axes[0].step * axes[1].step;
    }
    case GridKind::orientation:
      return axes[0].step;
    case GridKind::cartesian_xytheta:
      return axes[0].step * axes[1].step * axes[2].step;
  }
  return 0.0;
}

std::string GridDensity::normalisation() const {
  switch (kind) {
    case GridKind::cartesian_xy:
      return "position density p(x, y) w.r.t. dx dy; integrates to 1 over the plane";
    case GridKind::polar_rphi:
      return "position density p(r, phi) w.r.t. dx dy = r dr dphi; integrates to 1 over the plane";
    case GridKind::orientation:
      return "orientation density p(theta) w.r.t. dtheta; integrates to 1 over [-pi, pi)";
    case GridKind::cartesian_xytheta:
      return "full density rho(x, y, theta) w.r.t. dx dy dtheta; integrates to 1 over SE(2)";
  }
  return "";
}

GridDensity make_cartesian_grid(double lo, double hi, std::size_t count, const std::string& unit) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi))
    throw InvalidInput("grid.extent", "needs finite lo < hi");
  if (count < 1) throw InvalidInput("grid.count", "must be at least 1");
  GridDensity d;
  d.kind = GridKind::cartesian_xy;
  const double step = (hi - lo) / static_cast<double>(count);
  d.axes = {{"x", unit, lo + 0.5 * step, step, count}, {"y", unit, lo + 0.5 * step, step, count}};
  d.allocate();
  return d;
}

GridDensity make_polar_grid(double r_start, double r_step, std::size_t r_count,
                            std::size_t phi_count, const std::string& unit) {
  if (!(r_start >= 0.0)) throw InvalidInput("grid.r_start", "must be >= 0");
  GridDensity d;
  d.kind = GridKind::polar_rphi;
  if (phi_count < 1) throw InvalidInput("grid.phi_count", "must be at least 1");
  d.axes = {{"r", unit, r_start, r_step, r_count},
            {"phi", "rad", 0.0, two_pi / static_cast<double>(phi_count), phi_count}};
  d.allocate();
  return d;
}

GridDensity make_orientation_grid(std::size_t count) {
  if (count < 1) throw InvalidInput("grid.theta_count", "must be at least 1");
  GridDensity d;
  d.kind = GridKind::orientation;
  const double step = two_pi / static_cast<double>(count);
  d.axes = {{"theta", "rad", -std::numbers::pi + 0.5 * step, step, count}};
  d.allocate();
  return d;
}

double corner_radius(double x_lo, double x_hi, double y_lo, double y_hi, double cx, double cy) {
  double r = 0.0;
  for (double u : {x_lo, x_hi})
    for (double v : {y_lo, y_hi}) r = std::max(r, std::hypot(u - cx, v - cy));
  return r;
}

double corner_radius(const GridDensity& grid, bool cell_edges, double cx, double cy) {
  if (grid.axes.size() < 2) throw InvalidInput("grid", "corner_radius needs axes (x, y)");
  const Axis &x = grid.axes[0], &y = grid.axes[1];
  const double hx = cell_edges ? 0.5 * x.step : 0.0, hy = cell_edges ? 0.5 * y.step : 0.0;
  return corner_radius(x.value(0) - hx, x.value(x.count - 1) + hx, y.value(0) - hy,
                       y.value(y.count - 1) + hy, cx, cy);
}

double total_mass(const GridDensity& d) {
  double sum = 0.0;
  for (std::size_t i = 0; i < d.values.size(); ++i) sum += d.values[i] * d.cell_measure(i);
  return sum;
}

double most_negative(const GridDensity& d) {
  double lowest = 0.0;
  for (double v : d.values) lowest = std::min(lowest, v);
  return lowest;
}

double l1_distance(const GridDensity& a, const GridDensity& b) {
  require_same_grid(a, b);
  double sum = 0.0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    sum += std::abs(a.values[i] - b.values[i]) * a.cell_measure(i);
  return sum;
}

double linf_distance(const GridDensity& a, const GridDensity& b) {
  require_same_grid(a, b);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    worst = std::max(worst, std::abs(a.values[i] - b.values[i]));
  return worst;
}

}  // namespace kinerr
