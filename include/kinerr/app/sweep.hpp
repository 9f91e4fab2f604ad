#pragma once
// Accuracy over the workspace: a run configuration's queries evaluated at many nominal poses
// (`kinerr sweep`), in deterministic shards that can run anywhere and be merged bit-identically
// (`kinerr sweep --shard I/N`, `kinerr merge`). Schema: docs/config.md ("sweep"); scale-out:
// docs/scale-out.md.
//
// Pose order is fixed by the configuration alone: a grid in C order (the first joint varies
// slowest), a list or a CSV in file order. Shard I of N (1-based) holds the poses
// [floor((I-1) P / N), floor(I P / N)). Every pose is computed independently from the same
// immutable plan, so a pose's numbers do not depend on the shard, the thread count or the order.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kinerr/app/config.hpp"
#include "kinerr/core/progress.hpp"
#include "kinerr/se2/chain.hpp"

namespace YAML {
class Node;
}

namespace kinerr {

struct SweepSpec {
  /// The nominal joint angles of every pose (radians, one per link), in pose order.
  std::vector<std::vector<double>> poses;
  /// sweep.kind: "grid", "list" or "csv" (for the sidecar).
  std::string kind;
  /// queries.target given in the file: the world target is fixed for every pose; otherwise each
  /// pose's queries are about its own nominal tool pose.
  bool fixed_target = false;
  /// sweep.picture: colour by P(|x - x0| < eps) for this eps (a member of queries.eps), or by the
  /// radius holding this probability (a member of queries.radii). Exactly one is set.
  std::optional<double> picture_eps, picture_radius;
};

struct SweepConfig {
  RunConfig run;  ///< the configuration without its sweep section (parse_run_config)
  SweepSpec sweep;
  /// FNV-1a 64 of the file text: a shard written for another text is not reused.
  std::uint64_t text_hash = 0;
};

/// Parses a configuration with a `sweep` section; the rest goes to parse_run_config(). Requires
/// `queries` and methods.fourier. @throws ConfigError ("SOURCE: sweep.FIELD: problem").
SweepConfig parse_sweep_config(const std::string& yaml_text, const std::string& source);
/// The same for a tree built in code (the Python configuration objects build one): the same rules
/// and messages; sweep.csv is relative to `directory`. text_hash is 0 (no file text).
SweepConfig parse_sweep_config(const YAML::Node& root, const std::string& source,
                               const std::filesystem::path& directory);
/// Reads and parses a file; sweep.csv is relative to the file's directory. @throws ConfigError.
SweepConfig load_sweep_config(const std::filesystem::path& path);

/// The chain at one pose: every link's nominal angle replaced.
SE2Chain chain_at_pose(const SE2Chain& chain, const std::vector<double>& angles);

struct ShardRange {
  std::size_t index = 1, count = 1;  ///< shard I of N, 1-based
  std::size_t first = 0, last = 0;   ///< poses [first, last)
};
/// @throws InvalidInput ("--shard") unless 1 <= index <= count.
ShardRange shard_range(std::size_t poses, std::size_t index, std::size_t count);
/// Parses "I/N". @throws InvalidInput ("--shard").
std::pair<std::size_t, std::size_t> parse_shard(const std::string& text);

/// Rows of per-pose results, row-major: values[(row) * columns.size() + column].
struct SweepTable {
  std::vector<std::string> columns;
  std::size_t first_pose = 0;
  std::size_t rows = 0;
  std::vector<double> values;
  double at(std::size_t row, std::size_t column) const {
    return values[row * columns.size() + column];
  }
  std::size_t column(const std::string& name) const;  ///< @throws InvalidInput
};

/// The column names of a configuration's table (docs/config.md, "sweep").
std::vector<std::string> sweep_columns(const SweepConfig& config);

/// Computes the poses of `range`: one plan for all of them, poses in parallel. Reports progress
/// as task "sweep" (one unit per pose). @throws as answer_queries().
SweepTable run_sweep(const SweepConfig& config, const ShardRange& range,
                     const ProgressCallback& progress = {});

/// DIR/NAME-shard-I-of-N.csv.
std::filesystem::path shard_path(const std::filesystem::path& directory, const SweepConfig& config,
                                 const ShardRange& range);
/// Writes a shard atomically (temporary file, fsync, rename), ending with a completion line that
/// holds the row count and an FNV-1a 64 hash of everything before it. @throws OutputError.
void write_shard(const std::filesystem::path& path, const SweepConfig& config,
                 const ShardRange& range, const SweepTable& table);
/// The shard's table if the file is complete (completion line present, hash and row count
/// right) and was written for this configuration text and range; nullopt otherwise (missing,
/// half-written, stale).
std::optional<SweepTable> read_finished_shard(const std::filesystem::path& path,
                                              const SweepConfig& config, const ShardRange& range);
/// Joins consecutive shards in order. @throws InvalidInput if they do not tile the poses.
SweepTable merge_tables(const std::vector<SweepTable>& tables, std::size_t poses);

/// NAME-sweep.csv, NAME-sweep.npy + NAME-sweep.json (columns, units, poses) and
/// NAME-sweep.png (the tool points coloured as sweep.picture asks, the worst pose ringed). The
/// files depend only on the table and the configuration. @throws OutputError.
void write_sweep_outputs(const SweepConfig& config, const SweepTable& table,
                         const std::filesystem::path& directory);

/// What NAME-sweep.json holds: columns, shape, units, target, frame, band limit, p-grid, the
/// worst pose and the warnings' total.
nlohmann::json sweep_sidecar(const SweepConfig& config, const SweepTable& table);

/// Index (row) of the worst pose: smallest picture probability, or largest picture radius.
std::size_t worst_pose(const SweepConfig& config, const SweepTable& table);

}  // namespace kinerr
