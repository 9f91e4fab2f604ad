#pragma once
// The tool-point density of a spatial arm on a 3-D grid, its three 2-D projections, the spatial
// radii and the highest-density regions, all with standard errors (docs/conventions.md, "SE(3)
// position density"). Estimator: cell averages, density = count / (n * cell volume); per-cell
// standard error sqrt(p (1 - p) / n) / volume for pseudo-random points, the replicates' spread
// / sqrt(R) for Sobol' points. Radii and regions take their standard errors from G independent
// groups of blocks (block b belongs to group b mod G, G = min(groups, blocks); Sobol': one group
// per replicate).
#include <array>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "kinerr/se3/sampling.hpp"

namespace kinerr {

/// A box of cells[0] x cells[1] x cells[2] cells of edge step[a] from `lower` (base frame).
/// Cell (i, j, k) has flat index (i * cells[1] + j) * cells[2] + k (z fastest).
struct SE3PositionGrid {
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  Eigen::Vector3d step = Eigen::Vector3d::Ones();
  std::array<std::size_t, 3> cells{1, 1, 1};

  /// The box centre +- half_width[a], cells[a] cells per axis.
  static SE3PositionGrid centred(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_width,
                                 std::array<std::size_t, 3> cells);
  double cell_volume() const { return step.prod(); }
  std::size_t size() const { return cells[0] * cells[1] * cells[2]; }
  /// Centre of cell index c along axis a.
  double centre(int a, std::size_t c) const {
    return lower[a] + (static_cast<double>(c) + 0.5) * step[a];
  }
  /// @throws InvalidInput ("position_density.cells", ".half_width") unless every count is >= 1,
  /// the cell count is at most 2^20 and every step is finite and > 0.
  void validate() const;
};

struct SE3PositionDensityOptions {
  SE3PositionGrid grid;
  /// Radii: the r with P(|x - centre| < r) = p, for each p in (0, 1).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::vector<double> radius_probabilities;
  /// Highest-density regions of the cell-average density holding probability p (0 < p < 1).
  std::vector<double> region_probabilities;
  std::size_t groups = 16;  ///< pseudo-random points: groups for the standard errors (>= 2)
};

struct SE3Radius {
  double probability = 0.0;
  double radius = 0.0;
  double standard_error = 0.0;
};

/// The smallest set of cells, taken in decreasing density, that holds `probability`: its volume
/// (the last cell counted by the fraction it needs) and level (the density of that last cell).
/// The standard errors cover the sampling spread only: ranking noisy cells biases both when the
/// cells at the level hold few samples (level_count, the expected count of such a cell; the bias
/// falls like 1 / level_count; docs/conventions.md §22).
struct SE3DensityRegion {
  double probability = 0.0;
  double volume = 0.0, volume_se = 0.0;
  double level = 0.0, level_se = 0.0;
  double level_count = 0.0;  ///< level * cell volume * samples
};

/// A 2-D projection: the density integrated over the dropped axis, on the grid's other two axes
/// (row-major, the second axis fastest), with per-cell standard errors.
struct SE3PositionProjection {
  std::array<int, 2> axes{0, 1};
  std::vector<double> density, standard_error;
};

struct SE3PositionDensity {
  SE3PositionGrid grid;
  std::size_t samples = 0;                           ///< in all (replicates x points for Sobol')
  std::vector<double> density, standard_error;       ///< cell averages, per grid.size()
  double mass_outside = 0.0;                         ///< share of the samples outside the box
  std::array<SE3PositionProjection, 3> projections;  ///< xy, xz, yz
  std::vector<SE3Radius> radii;
  std::vector<SE3DensityRegion> regions;
};

/// @throws InvalidInput ("position_density.radii", ".regions", ".groups") for probabilities not
/// in (0, 1) or groups < 2, ("samples") for radii or regions from fewer than 2 blocks, and
/// ("position_density. regions") when the box holds less than a requested region's probability;
/// grid.validate().
SE3PositionDensity position_density(const SE3Chain& chain,
                                    const SE3PositionDensityOptions& density_options,
                                    const SE3SamplingOptions& options);

/// The regions (without standard errors) of any cell-average density on `grid`: the rule
/// position_density() applies to its estimate and to each group. @throws InvalidInput as above.
std::vector<SE3DensityRegion> density_regions(const SE3PositionGrid& grid,
                                              const std::vector<double>& density,
                                              const std::vector<double>& probabilities);

}  // namespace kinerr
