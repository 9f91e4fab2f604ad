#pragma once
// `kinerr run` for spatial arms (SE(3)): a YAML whose chain is a DH table (standard or modified),
// a product of exponentials or a URDF file (docs/config.md, "Spatial arms"). The run answers the
// tool-point ball queries by Monte Carlo (with standard errors), side by side with the Gaussian
// orders, and the rotation-angle error by the exact SO(3) harmonic path beside Monte Carlo's.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/line_error.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se3/chain.hpp"
#include "kinerr/se3/gaussian.hpp"
#include "kinerr/se3/position_density.hpp"
#include "kinerr/se3/queries.hpp"
#include "kinerr/se3/sampling.hpp"

namespace YAML {
class Node;
}

namespace kinerr {

/// One query: P(|x - x0| < eps), with angle error < delta when delta is given (x0: the nominal
/// tool point unless `centre` is given).
struct SpatialQuery {
  double eps = 0.0;                       ///< length unit
  std::optional<double> delta;            ///< rad
  std::optional<Eigen::Vector3d> centre;  ///< base frame, length unit
};

/// The tool-point grid (`position_density:`): a box about the Monte Carlo mean position of
/// +- half_width (default: 5 standard deviations of each coordinate), radii about the nominal
/// tool point and highest-density regions.
struct SpatialPositionDensityConfig {
  std::array<std::size_t, 3> cells{40, 40, 40};
  std::optional<Eigen::Vector3d> half_width;  ///< length unit
  std::vector<double> radii{0.5, 0.9, 0.99};
  std::vector<double> regions{0.5, 0.9};
};

struct SpatialRunConfig {
  std::string name = "run";
  std::string source;
  SE3Chain chain;
  std::string angle_unit = "deg";
  std::string length_unit = "m";
  std::string description;  ///< "dh standard", "dh modified", "poe", "urdf FILE"
  SE3SamplingOptions monte_carlo;
  std::vector<SE3GaussianOrder> gaussian_orders;
  std::optional<int> so3_band_limit;  ///< methods.so3_orientation.band_limit
  /// methods.so3_orientation.axis_map: also the SO(3) axis cell averages (seconds at L = 64).
  bool so3_axis_map = false;
  std::size_t angle_bins = 90;      ///< bins of the angle-error density on [0, omega_max]
  std::optional<double> angle_max;  ///< rad; default: from the Monte Carlo sample
  std::vector<SpatialQuery> queries;
  SpatialPositionDensityConfig position_density;
  bool npy = true, png = true, report = true;
};

/// True if the YAML tree's chain is spatial (has a dh, poe or urdf key).
bool is_spatial_config(const YAML::Node& root);
/// True if the file parses as YAML and is spatial; false for anything else (the SE(2) parser
/// then reports).
bool is_spatial_config_file(const std::filesystem::path& path);

/// @throws ConfigError ("SOURCE: FIELD (line N): problem").
SpatialRunConfig parse_spatial_config(const std::string& yaml_text, const std::string& source);
/// The same for a tree built in code (the Python configuration objects build one): the same rules
/// and messages; nodes without a position in a file give messages without "(line N)". Relative
/// URDF paths are read from the folder of `source`.
SpatialRunConfig parse_spatial_config(const YAML::Node& root, const std::string& source);
SpatialRunConfig load_spatial_config(const std::filesystem::path& path);

struct SpatialAnswer {
  SpatialQuery query;
  SE3QueryAnswer monte_carlo;
  std::vector<SE3QueryAnswer> gaussian;  ///< one per config.gaussian_orders
  std::optional<double> so3_angle;       ///< SO(3) P(angle < delta) (delta given, so3 on)
  std::optional<SE3QueryAnswer> monte_carlo_angle;  ///< MC P(angle < delta)
};

struct SpatialRunResult {
  SpatialRunConfig config;
  SE3MonteCarloSummary summary;
  SE3PositionDensity position;         ///< the grid, its projections, radii and regions
  std::vector<SE3Gaussian> gaussians;  ///< one per config.gaussian_orders
  /// Per Gaussian order: its tool-point mean, covariance and radii (sampled, same probabilities).
  std::vector<SE3GaussianPosition> gaussian_positions;
  std::vector<SpatialAnswer> answers;
  double angle_max = 0.0;                   ///< rad: the angle-density range [0, angle_max]
  std::vector<double> angle_density_mc;     ///< per bin, w.r.t. d omega (histogram)
  std::vector<double> angle_density_mc_se;  ///< binomial standard error per bin
  std::vector<double> angle_density_so3;    ///< cell averages from the SO(3) series
  /// Rotation-axis distribution of E = R_nom^T R_end on the equal-area map (so3/marginals.hpp):
  /// the Monte Carlo histogram (w.r.t. the normalised area) and, with so3_axis_map, the SO(3)
  /// cell averages.
  int axis_longitude_bins = 36, axis_z_bins = 18;
  std::vector<double> axis_density_mc, axis_density_so3;
  std::vector<Eigen::Vector3d> position_samples;  ///< first samples, for the picture
  std::vector<Eigen::Vector3d> nominal_joints;    ///< nominal joint origins, base to tool
  double seconds = 0.0;
};

SpatialRunResult execute_spatial_run(const SpatialRunConfig& config);
std::string format_spatial_summary(const SpatialRunResult& result);
nlohmann::json spatial_report(const SpatialRunResult& result);
/// One density file of a spatial run: NAME-STEM.npy with its sidecar (density_sidecar(density,
/// extra)); STEM is "angle-error-monte_carlo", "angle-error-so3" (with so3_orientation),
/// "position-xy", "position-xz", "position-yz" (the picture's arm-scale histograms of the kept
/// samples) and "position-grid-xy", ... with "position-grid-xy-se", ... (the grid's projections
/// and their standard errors). The 3-D grid itself (NAME-position-grid.npy, -se.npy) is written
/// by write_spatial_outputs() only: GridDensity has no 3-D Cartesian kind.
struct SpatialDensity {
  std::string stem;
  GridDensity density;
  nlohmann::json extra;
};
/// The densities write_spatial_outputs() writes, in that order (one place builds them for the
/// files and for Python).
std::vector<SpatialDensity> spatial_densities(const SpatialRunResult& result);
/// NAME-report.json, the densities above as NAME-STEM.npy/.json, NAME-position-grid.npy/-se.npy/
/// .json, and the pictures NAME-position-{xy,xz,yz}.png (arm scale, nominal arm drawn),
/// NAME-position-grid-{xy,xz,yz}.png (Monte Carlo beside each Gaussian order),
/// NAME-angle-error.png.
void write_spatial_outputs(const SpatialRunResult& result, const std::filesystem::path& directory);

}  // namespace kinerr
