#pragma once
// Grids and densities sampled on them: what synthesis, Monte Carlo and brute force produce and
// what comparisons, files and pictures consume.
#include <cstddef>
#include <string>
#include <vector>

#include "kinerr/core/provenance.hpp"

namespace kinerr {

/// Uniformly spaced axis: value(i) = start + i * step, i = 0..count-1. For histograms the points
/// are cell centres and the cells are [value(i) - step/2, value(i) + step/2).
struct Axis {
  std::string name;  ///< "x", "y", "r", "phi", "theta"
  std::string unit;  ///< "m", "rad", ... (the unit of lengths is the chain's length unit)
  double start = 0.0;
  double step = 1.0;
  std::size_t count = 0;

  double value(std::size_t i) const { return start + static_cast<double>(i) * step; }
  /// @throws InvalidInput (naming `name`) if count == 0, step <= 0 or values are not finite.
  void validate() const;
  Provenance describe() const;
  bool operator==(const Axis&) const = default;
};

/// What a grid's values are densities with respect to; fixes the cell measure used by
/// total_mass() and l1_distance().
enum class GridKind {
  cartesian_xy,      ///< axes (x, y); density w.r.t. dx dy
  polar_rphi,        ///< axes (r, phi); density w.r.t. dx dy = r dr dphi
  orientation,       ///< axis (theta); density w.r.t. dtheta
  cartesian_xytheta  ///< axes (x, y, theta); density w.r.t. dx dy dtheta
};

const char* to_string(GridKind kind);

/// A density sampled on a tensor grid; values in C order (last axis fastest), so that
/// values[i * ny + j] = p(x_i, y_j) for cartesian_xy.
struct GridDensity {
  GridKind kind = GridKind::cartesian_xy;
  std::vector<Axis> axes;
  std::vector<double> values;
  std::string method;     ///< "fourier", "brute_force", "monte_carlo", "exact"
  std::string sampling;   ///< "point values" or "cell averages (histogram)"
  Provenance parameters;  ///< every parameter the method used

  std::size_t size() const;
  /// Allocates values (zeros) for the axes; @throws ResourceLimit past kMaxGridValues.
  void allocate();
  /// Cell measure of grid point `flat_index` (dx dy, r dr dphi, dtheta, dx dy dtheta).
  double cell_measure(std::size_t flat_index) const;
  /// Human-readable normalisation statement written to sidecars.
  std::string normalisation() const;
};

/// Largest number of grid values kinerr allocates (8 GiB of doubles would be 2^30).
inline constexpr std::size_t kMaxGridValues = std::size_t{1} << 28;

/// Cartesian grid of cell centres covering [lo, hi]^2 with `count` points per axis.
GridDensity make_cartesian_grid(double lo, double hi, std::size_t count, const std::string& unit);
/// Polar grid: r_j = r_start + j dr (j < r_count), phi_l = 2 pi l / phi_count.
GridDensity make_polar_grid(double r_start, double r_step, std::size_t r_count,
                            std::size_t phi_count, const std::string& unit);
/// Orientation grid theta_l = -pi + (l + 1/2) 2 pi / count (cell centres of [-pi, pi)).
GridDensity make_orientation_grid(std::size_t count);

/// Largest distance from (cx, cy) to a corner of the rectangle [x_lo, x_hi] x [y_lo, y_hi]: the
/// radius a position density must reach to cover a cartesian grid.
double corner_radius(double x_lo, double x_hi, double y_lo, double y_hi, double cx = 0.0,
                     double cy = 0.0);
/// corner_radius() of a planar grid's first two axes (x, y): of its outermost points, or with
/// `cell_edges` of the outer edges of its cells (value(0) - step/2, value(count-1) + step/2).
double corner_radius(const GridDensity& grid, bool cell_edges, double cx = 0.0, double cy = 0.0);

/// Sum of value * cell measure: the integral by the midpoint rule.
double total_mass(const GridDensity& d);
/// Most negative value (0 if none is negative).
double most_negative(const GridDensity& d);
/// int |a - b| (midpoint rule); both must be on the same grid. @throws InvalidInput otherwise.
double l1_distance(const GridDensity& a, const GridDensity& b);
/// max |a - b| over grid points.
double linf_distance(const GridDensity& a, const GridDensity& b);

}  // namespace kinerr
