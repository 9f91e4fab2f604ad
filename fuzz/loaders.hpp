#pragma once
// What the fuzz targets do with one input, shared with tests/test_fuzz_regressions.cpp (which
// replays the reproducers of past findings through the same code).
#include <cmath>
#include <complex>
#include <cstdlib>
#include <string>
#include <vector>

#include "kinerr/app/config.hpp"
#include "kinerr/app/csv.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/link_error.hpp"

namespace kinerr::fuzz {

/// Relative data-file paths of a fuzzed configuration are read next to this (absent) file:
/// fuzz/scratch/ holds the CSV files that the dictionary names.
inline std::string config_source(const std::string& source_dir) {
  return source_dir + "/fuzz/scratch/fuzz.yaml";
}

/// A result that breaks an invariant of the loaders' contracts (not a documented refusal).
struct Broken : std::logic_error {
  using std::logic_error::logic_error;
};

/// parse_run_config on `text`. @throws ConfigError, InvalidInput, ResourceLimit (refusals) or
/// Broken.
inline void load_config(const std::string& text, const std::string& source) {
  const RunConfig config = parse_run_config(text, source);
  if (config.chain.links.empty()) throw Broken("a configuration without links was accepted");
}

/// parse_csv on `text`, then the empirical joint-error model from its first column and measured
/// end-frame errors from its first three. @throws InvalidInput, ResourceLimit or Broken.
inline void load_samples(const std::string& text) {
  const CsvTable table = parse_csv(text, "fuzz.csv", "file");
  if (table.rows.empty() || table.lines.size() != table.rows.size())
    throw Broken("records and line numbers disagree");
  for (const auto& row : table.rows)
    if (row.size() != table.columns()) throw Broken("a ragged table was accepted");

  std::vector<double> column;
  for (const auto& row : table.rows) column.push_back(row[0]);
  try {
    const EmpiricalAngleError model(column);
    Rng rng(1);
    const double values[] = {model.pdf(0.0), model.cdf(0.5), std::abs(model.fourier_coefficient(3)),
                             model.sample(rng)};
    for (double v : values)
      if (!std::isfinite(v))
        throw Broken("the empirical model of finite samples gave a non-finite value");
    (void)model.describe();
  } catch (const InvalidInput&) {
    // Refused (e.g. fewer than two distinct values): a documented outcome; go on with the frames.
  }

  if (table.columns() >= 3) {
    FrameErrorSamples frames;
    for (const auto& row : table.rows) frames.samples.emplace_back(row[0], row[1], row[2]);
    frames.source = table.source;
    frames.validate();
    (void)frames.describe();
  }
}

}  // namespace kinerr::fuzz
