#pragma once
// `kinerr run` configuration files (YAML): an arm, its error models, the methods and their
// resolution, the grids and the outputs. The schema is documented in docs/config.md; every key
// is checked, unknown keys are errors, and each error names the file, the field and the problem.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>

#include "kinerr/app/limits.hpp"
#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/line_error.hpp"
#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/tool_frame.hpp"

namespace YAML {
class Node;
}

namespace kinerr {

struct CartesianGridSpec {
  double x_min = -1, x_max = 1, y_min = -1, y_max = 1;
  std::size_t x_count = 100, y_count = 100;
};
struct PolarGridSpec {
  double r_max = 1;
  std::size_t r_count = 200, phi_count = 360;
};
struct OrientationGridSpec {
  std::size_t count = 180;
  /// [lo, hi] in rad (world orientation); empty: the whole circle [-pi, pi).
  std::optional<std::pair<double, double>> range;
};
struct FullGridSpec {
  CartesianGridSpec plane;
  std::size_t theta_count = 36;
};

struct FourierSpec {
  int band_limit = 10;
  RadialQuadrature quadrature = RadialQuadrature::paper_uniform(0.2, 300);
  /// fourier.resolution.tolerance: band limit and p-grid from choose_resolution() (long chains)
  /// instead of band_limit and quadrature.
  std::optional<double> resolution_tolerance;
  /// fourier.frame: the base frame (the paper's product) or the tool frame (the error
  /// g_nom^{-1} g in the nominal tool frame, se2/tool_frame.hpp: for small errors).
  Frame frame = Frame::base;
  /// fourier.tolerance / p_max / window / singular_terms / clamp_support / nonnegative
  /// (se2/accuracy.hpp): the accurate position path, error control and its options.
  FourierAccuracySpec accuracy;
  /// fourier.unresolved: true ("error") refuses a result the resolution assessment warns about
  /// (InvalidInput naming the field); false ("warn", the default) reports it.
  bool unresolved_error = false;
};

struct OutputSpec {
  bool npy = true;     ///< densities as .npy + .json sidecars
  bool png = true;     ///< pictures
  bool report = true;  ///< report.json with the comparison table and timings
};

struct RunConfig {
  std::string name = "run";
  std::string source;  ///< file name used in messages
  SE2Chain chain;
  std::string angle_unit = "deg";
  bool fourier = true;
  bool exact = false;  ///< methods.exact: the 2R/3R exact reference (se2/exact.hpp)
  FourierSpec fourier_spec;
  std::optional<BruteForceOptions> brute_force;
  std::optional<MonteCarloOptions> monte_carlo;
  bool gaussian_first_order = false;   ///< small-error Gaussian, adjoint compounding
  bool gaussian_second_order = false;  ///< small-error Gaussian with the second-order BCH terms
  /// Threads for every method (0: all cores); results do not depend on it.
  int threads = 0;
  std::optional<CartesianGridSpec> cartesian;
  std::optional<PolarGridSpec> polar;
  std::optional<OrientationGridSpec> orientation;
  std::optional<FullGridSpec> full;
  /// grids.NAME.values: cell_average: the Fourier density on these grids (cartesian, polar,
  /// orientation) is written as cell averages instead of point values (docs/config.md).
  std::set<std::string> cell_average_grids;
  OutputSpec outputs;
  /// queries: tolerance questions answered from the Fourier transform (se2/queries.hpp).
  std::optional<QuerySpec> queries;
  /// limits: the memory and time a run may need (docs/resources.md); execute_run() refuses a
  /// configuration whose estimate exceeds them.
  ResourceLimits limits;
};

/// The run name is the stem of every output file: non-empty, at most 200 characters, no path
/// separator ('/', '\\'), no control character, not "." or "..".
/// @throws InvalidInput ("name") otherwise.
void validate_run_name(const std::string& name);

/// Checks a RunConfig built in code (C++ or Python) against the rules parse_run_config()
/// enforces for files (docs/validation.md): finite chain, at least one method and one grid, grid
/// extents and counts, band limit, p-grid, threads, frame and the combinations that exclude each
/// other. execute_run() calls it first, so a bad configuration fails before any computing.
/// @throws InvalidInput naming the member ("cartesian.x_count", "fourier_spec.band_limit", ...).
void validate_run_config(const RunConfig& config);

/// Parses YAML text; `source` names it in messages.
/// @throws ConfigError ("SOURCE: FIELD: problem") for malformed YAML, unknown keys, wrong types,
///         missing required keys and values that break a rule.
RunConfig parse_run_config(const std::string& yaml_text, const std::string& source);
/// The same for a tree built in code (the Python configuration objects build one): the same rules
/// and messages; nodes without a position in a file give messages without "(line N)".
RunConfig parse_run_config(const YAML::Node& root, const std::string& source);
/// The text of a configuration file, for every loader (planar, spatial, sweep): one place that
/// refuses an empty path, a directory and an unreadable file before any YAML parser sees them.
/// @throws ConfigError naming the path.
std::string read_config_file(const std::filesystem::path& path);
/// Reads and parses a file. @throws ConfigError (also if the file cannot be read).
RunConfig load_run_config(const std::filesystem::path& path);

}  // namespace kinerr
