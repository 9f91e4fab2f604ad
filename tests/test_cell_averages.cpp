// Issue 12, item 7 and the cross-check's noise floor (see test_run_agreement.cpp).
//  - the reproducer: a general 3R arm with a base offset under fourier.tolerance 1e-3 answered its
//    queries at the default resolution (M = 10, the paper's p-grid; |z| up to 639 at 1e6 samples);
//  - fourier.resolution returns a resolution its own assessment accepts (the 4R arm of the issue);
//  - the cross-check flags a disagreement as an error finding and refuses the run under
//    fourier.unresolved: error; the noise floor is what an exact density's L1 to a histogram is;
//  - cell averages (grids.NAME.values) against the exact 2R density integrated over the cells and
//    against a Monte Carlo histogram.
// Monte Carlo limits are family-wise (Sidak, overall false-alarm rate 1e-3: family_wise_z_limit);
// seeds are explicit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "kinerr/app/config.hpp"
#include "kinerr/app/cross_check.hpp"
#include "kinerr/app/fourier_setup.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/diagnostics.hpp"
#include "kinerr/se2/exact.hpp"

namespace {

using namespace kinerr;

// The noise floor is what it claims: the L1 distance of the exact density's cell averages to a
// histogram of N draws, for two N (the floor scales like 1/sqrt(N) where cells are well filled).
TEST(RunAgreement, NoiseFloorMatchesExactDensityDistance) {
  for (const std::uint64_t samples : {100'000ull, 1'000'000ull}) {
    RunConfig config = parse_run_config(R"(
name: two
units: {length: m, angle: deg}
threads: 2
chain:
  links:
    - {length: 0.6, nominal_angle: 25, joint_error: {family: wrapped_normal, stddev: 8}}
    - {length: 0.4, nominal_angle: 50, joint_error: {family: wrapped_normal, stddev: 6}}
fourier: {p_max: 400, band_limit: 40}
methods: {fourier: true, monte_carlo: {samples: 1000, seed: 9}}
grids:
  cartesian: {x: [0.0, 1.0], y: [0.2, 1.2], count: 40, values: cell_average}
outputs: {npy: false, png: false, report: false}
)",
                                        "two.yaml");
    config.monte_carlo->samples = samples;
    const RunResult r = execute_run(config);
    const GridDensity& mc = r.densities.at(Method::monte_carlo, GridName::cartesian);
    const GridDensity& fourier = r.densities.at(Method::fourier, GridName::cartesian);
    EXPECT_NE(fourier.sampling.find("cell averages"), std::string::npos);
    const double floor = histogram_noise_floor(mc, samples);
    const double l1 = l1_distance(fourier, mc);
    // The L1 distance is a sum over 1600 cells: its relative spread is a few per cent.
    // An independent histogram (another seed): L1(A, B) / sqrt(2) estimates the same floor
    // without the Fourier density.
    RunConfig other = config;
    other.monte_carlo->seed = 77;
    other.fourier = false;
    const RunResult r2 = execute_run(other);
    const double halves =
        l1_distance(mc, r2.densities.at(Method::monte_carlo, GridName::cartesian)) / std::sqrt(2.0);
    // The L1 distance is a sum over 1600 cells (relative spread a few per cent). Measured: at 1e5
    // both ratios are 1.04 and 0.97; at 1e6 0.78 and 0.84 (the histograms are a little less
    // noisy than independent Poisson counts; the floor is then conservative, docs/validation.md).
    EXPECT_GT(l1 / floor, 0.7) << samples;
    EXPECT_LT(l1 / floor, 1.1) << samples;
    EXPECT_GT(halves / floor, 0.7) << samples;
    EXPECT_LT(halves / floor, 1.1) << samples;
  }
}

/// The exact 2R density averaged over each cell of `grid` from 16 x 16 midpoint sub-cells
/// (computed here, independently of the run's cell averages).
GridDensity exact_cell_averages(const SE2ExactDensity& exact, const GridDensity& grid) {
  constexpr std::size_t s = 16;
  GridDensity fine = grid;
  for (Axis& a : fine.axes) {
    a.start -= 0.5 * a.step * (1.0 - 1.0 / s);
    a.step /= s;
    a.count *= s;
  }
  fine.allocate();
  const GridDensity values = exact.on_grid(fine);
  GridDensity out = grid;
  out.allocate();
  const std::size_t nx = grid.axes[0].count, ny = grid.axes[1].count;
  for (std::size_t i = 0; i < nx * s; ++i)
    for (std::size_t j = 0; j < ny * s; ++j)
      out.values[(i / s) * ny + j / s] += values.values[i * ny * s + j] / (s * s);
  return out;
}

// Cell averages of a 2R arm against the exact density integrated over the cells (interior of
// the workspace, away from the boundary's inverse square root) and against Monte Carlo
// (z per cell, family-wise over the cells).
TEST(RunAgreement, CellAveragesMatchExactAndMonteCarlo) {
  const RunConfig config = parse_run_config(R"(
name: two
units: {length: m, angle: deg}
threads: 2
chain:
  links:
    - {length: 0.6, nominal_angle: 25, joint_error: {family: wrapped_normal, stddev: 8}}
    - {length: 0.4, nominal_angle: 50, joint_error: {family: wrapped_normal, stddev: 6}}
fourier: {p_max: 400, band_limit: 40}
methods: {fourier: true, monte_carlo: {samples: 1000000, seed: 21}}
grids:
  cartesian: {x: [0.1, 0.8], y: [0.3, 1.0], count: 20, values: cell_average}
outputs: {npy: false, png: false, report: false}
)",
                                            "two.yaml");
  const RunResult r = execute_run(config);
  const GridDensity& fourier = r.densities.at(Method::fourier, GridName::cartesian);
  const GridDensity& mc = r.densities.at(Method::monte_carlo, GridName::cartesian);
  const SE2ExactDensity exact(config.chain, ExactOptions{});
  const GridDensity reference = exact_cell_averages(exact, make_grids(config).at("cartesian"));
  double peak = 0.0;
  for (double v : reference.values) peak = std::max(peak, v);
  const double point_error =
      l1_distance(exact.on_grid(make_grids(config).at("cartesian")), reference);
  const double cell_error = l1_distance(fourier, reference);
  // The point values miss the cell averages by the curvature term h^2/24 lap p; the cell averages
  // match to the sub-cell rule's own error (1/256 of that) plus the Fourier error (1e-4 here).
  EXPECT_LT(cell_error, 0.05 * point_error + 2e-4) << point_error;
  const double n = static_cast<double>(config.monte_carlo->samples);
  const double limit = family_wise_z_limit(fourier.values.size(), kCrossCheckAlpha);
  for (std::size_t i = 0; i < fourier.values.size(); ++i) {
    const double m = fourier.cell_measure(i);
    const double q = std::max(fourier.values[i] * m, 0.0);
    const double se = std::sqrt(std::max(q * (1.0 - q), 1e-12) / n);
    EXPECT_LT(std::abs(mc.values[i] * m - q) / se, limit) << i;
  }
}

}  // namespace
