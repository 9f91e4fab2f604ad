#pragma once
// `kinerr allocate`: the cheapest joint and link tolerances of a planar arm that meet a
// probability requirement at one pose or over a sweep's poses, with a Monte Carlo certificate and
// the worst-case and RSS stack-up allocations for comparison (docs/allocation.md; math:
// docs/conventions.md, "Tolerance allocation"; schema: docs/config.md, "allocate").
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/app/config.hpp"
#include "kinerr/se2/sensitivity.hpp"

namespace kinerr {

/// One decision variable: a spread (rad for joints, length unit for links) with either a power
/// cost coefficient / s^exponent on [lower, upper], or a grade table (spread, price).
struct AllocationVariable {
  SpreadParameter parameter;
  std::string name;  ///< "joint_1", "link_2"
  double lower = 0.0, upper = 0.0;
  double coefficient = 1.0, exponent = 1.0;
  std::vector<std::pair<double, double>> grades;  ///< (spread, price), empty: continuous
  double cost(double spread) const;
};

struct AllocateSpec {
  double eps = 0.0;             ///< length unit
  std::optional<double> delta;  ///< rad
  double probability = 0.9973;  ///< p
  double margin = 5e-4;         ///< the design target is p + margin
  std::vector<AllocationVariable> variables;
  std::uint64_t certificate_samples = 400000, certificate_seed = 1;
  std::size_t max_certified_poses = 8;
  double target() const { return probability + margin; }
  bool graded() const { return !variables.empty() && !variables.front().grades.empty(); }
};

struct AllocateConfig {
  RunConfig run;                           ///< the arm, its error families, the Fourier resolution
  std::vector<std::vector<double>> poses;  ///< nominal joint angles (rad)
  std::string pose_source;                 ///< "nominal" or the sweep's kind
  AllocateSpec allocate;
};

/// Parses a configuration with an `allocate` section (and optionally a `sweep` section for the
/// poses). @throws ConfigError ("SOURCE: allocate.FIELD: problem").
AllocateConfig parse_allocate_config(const std::string& yaml_text, const std::string& source,
                                     const std::filesystem::path& directory = ".");
AllocateConfig load_allocate_config(const std::filesystem::path& path);

/// One allocation (kinerr's, worst case, RSS): spreads, cost and the achieved Fourier P.
struct Allocation {
  std::string method;           ///< "kinerr", "worst_case", "rss"
  std::vector<double> spreads;  ///< per variable
  double cost = 0.0;
  double min_probability = 0.0;  ///< min over poses of the Fourier P
  std::size_t worst_pose = 0;
  bool feasible = false;  ///< min_probability >= the target (kinerr) / p (stack-ups)
  /// Monte Carlo P at worst_pose (the certificate's samples and seed: common random numbers).
  double monte_carlo = 0.0, standard_error = 0.0;
};

struct CertificatePose {
  std::size_t pose = 0;
  double fourier = 0.0, monte_carlo = 0.0, standard_error = 0.0;
  bool holds = false;  ///< monte_carlo >= p - 3 standard_error
};

struct AllocationResult {
  Allocation best;
  std::vector<Allocation> stack_ups;       ///< worst_case, rss
  std::vector<double> probabilities;       ///< the best allocation's Fourier P per pose
  std::vector<std::size_t> binding_poses;  ///< within (1 - p)/10 of the worst P, lowest first
  std::vector<CertificatePose> certificate;
  std::uint64_t samples = 0, seed = 0;
  int iterations = 0;
  std::size_t evaluations = 0;  ///< pose evaluations of the Fourier P
  double seconds = 0.0;
  bool certified() const;
};

/// Runs the allocation. @throws InvalidInput (no feasible allocation within the bounds).
AllocationResult allocate(const AllocateConfig& config);

/// The report NAME-allocation.json holds (docs/config.md, "allocate").
nlohmann::json allocation_report(const AllocateConfig& config, const AllocationResult& result);
/// NAME-allocation.json (report), NAME-allocation.csv (one row per method and variable) and
/// NAME-manifest.json (app/output_set.hpp). @throws OutputError.
void write_allocation_outputs(const AllocateConfig& config, const AllocationResult& result,
                              const std::filesystem::path& directory);
/// A short text table of the result.
std::string format_allocation(const AllocateConfig& config, const AllocationResult& result);

}  // namespace kinerr
