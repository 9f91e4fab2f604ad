#pragma once
// The property-test matrix (issue 12, item 4; docs/accuracy.md "Property matrix"): seeded random
// arms through every Fourier mode and every output of a run, each result checked against seeded
// Monte Carlo. Shared by tests/test_property_matrix.cpp (an affordable slice) and
// tools/property_sweep.cpp (the larger sweep behind docs/accuracy.md).
//
// An arm is generated as YAML text and run through parse_run_config() / execute_run(), the path a
// user's file takes. The checks, each a z-score against the run's own Monte Carlo:
//  - densities (cartesian, polar, orientation, full): the fine grid's cells are merged into
//    blocks; the Fourier block mass (midpoint rule over the block's cells) against the histogram's
//    block mass, SE = sqrt(p (1 - p) / N) with p = max(Fourier, Monte Carlo, 10 / N) (a block
//    expecting fewer than 10 draws is tested at the 10-draw variance: the normal approximation's
//    floor);
//  - queries: every pair compare_queries() returns (its z).
// The family-wise limit is Bonferroni's: |z| <= Phi^-1(1 - alpha / (2 K)) for K checks in all.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "kinerr/app/config.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/resolution.hpp"

namespace kinerr::property {

/// splitmix64: a fixed, portable generator (the arms must not depend on the standard library).
struct SplitMix {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }
  double normal() {  // Box-Muller
    const double u = uniform(1e-300, 1.0), v = uniform(0.0, 1.0);
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * 3.141592653589793 * v);
  }
};

/// Joint families, cycled through an arm's joints from a seeded start.
inline const std::vector<std::string>& families() {
  static const std::vector<std::string> f = {
      "wrapped_normal", "von_mises", "uniform", "wrapped_cauchy",
      "mixture",        "empirical", "range",   "wrapped_normal_paper_eq9"};
  return f;
}

struct Arm {
  std::uint64_t seed = 0;
  int links = 0;
  bool mm = false;
  std::string chain_yaml;                 ///< the `chain:` block
  std::vector<std::string> joint_family;  ///< per link ("exact" for none)
  bool length_errors = false, frame_errors = false;
};

/// A random arm: `links` links of 0.2-0.6 m (x1000 in mm), nominal angles in [-90, 90] deg, a
/// base and a tool offset, joint errors of 8-16 deg (widths 15-50 deg) from families() (one
/// joint in five exact, keeping two random), with `errors` (always for one link) also a length
/// error and a measured end-frame error on one link. Errors of that size keep the band limit
/// choose_resolution() needs below ~100; small errors far from the base are the tool frame's.
/// `smooth`: only the smooth families (wrapped normal, von Mises, eq. 9), the arms on which the
/// explicit and resolution modes have affordable settings.
inline Arm random_arm(std::uint64_t seed, int links, bool mm, bool errors, bool smooth = false) {
  static const std::vector<std::string> smooth_families = {"wrapped_normal", "von_mises",
                                                           "wrapped_normal_paper_eq9"};
  const std::vector<std::string>& pool = smooth ? smooth_families : families();
  SplitMix rng{seed * 0x2545f4914f6cdd1dULL + 17};
  Arm arm;
  arm.seed = seed;
  arm.links = links;
  arm.mm = mm;
  const double s = mm ? 1000.0 : 1.0;
  std::ostringstream y;
  y.precision(6);
  y << "chain:\n";
  y << "  base: {x: " << rng.uniform(-0.3, 0.3) * s << ", y: " << rng.uniform(-0.3, 0.3) * s
    << ", theta: " << rng.uniform(-30, 30) << "}\n";
  y << "  tool: {x: " << rng.uniform(0.0, 0.1) * s << ", y: " << rng.uniform(-0.05, 0.05) * s
    << ", theta: " << rng.uniform(-20, 20) << "}\n";
  y << "  links:\n";
  const std::size_t start = rng.next() % pool.size();
  const int error_link =
      errors || links == 1 ? static_cast<int>(rng.next() % static_cast<unsigned>(links)) : -1;
  int random_joints = 0;
  for (int i = 0; i < links; ++i) {
    const double length = rng.uniform(0.2, 0.6);
    const double nominal = rng.uniform(-90, 90);
    std::string family = pool[(start + static_cast<std::size_t>(i)) % pool.size()];
    if (rng.uniform(0, 1) < 0.2 && random_joints + (links - i - 1) >= 2) family = "exact";
    y << "    - {length: " << length * s;
    if (family == "range") {
      const double w = rng.uniform(20, 50);
      y << ", range: [" << nominal - 0.5 * w << ", " << nominal + 0.5 * w << "]";
    } else {
      y << ", nominal_angle: " << nominal;
      if (family == "wrapped_normal" || family == "von_mises")
        y << ", joint_error: {family: " << family << ", stddev: " << rng.uniform(8, 16) << "}";
      else if (family == "wrapped_normal_paper_eq9") {
        const double sd = rng.uniform(8, 16) * 3.141592653589793 / 180.0;
        y << ", joint_error: {family: " << family << ", sigma2: " << 0.5 * sd * sd << "}";
      } else if (family == "uniform")
        y << ", joint_error: {family: uniform, width: " << rng.uniform(15, 40) << "}";
      else if (family == "wrapped_cauchy")
        y << ", joint_error: {family: wrapped_cauchy, scale: " << rng.uniform(2, 5) << "}";
      else if (family == "mixture")
        y << ", joint_error: {family: mixture, components: [{weight: 0.7, family: "
             "wrapped_normal, stddev: "
          << rng.uniform(6, 10)
          << "}, {weight: 0.3, family: uniform, width: " << rng.uniform(20, 40)
          << ", offset: " << rng.uniform(-3, 3) << "}]}";
      else if (family == "empirical") {
        y << ", joint_error: {family: empirical, samples: [";
        const double sd = rng.uniform(8, 12);
        for (int k = 0; k < 64; ++k) y << (k ? ", " : "") << sd * rng.normal();
        y << "]}";
      }
    }
    if (i == error_link) {
      arm.length_errors = arm.frame_errors = true;
      y << ", length_error: {family: normal, stddev: " << 0.05 * length * s << "}";
      y << ", end_frame_error: {samples: [";
      for (int k = 0; k < 16; ++k)
        y << (k ? ", " : "") << "[" << 0.03 * s * rng.normal() << ", " << 0.03 * s * rng.normal()
          << ", " << 0.5 * rng.normal() << "]";
      y << "], smoothing: {position: " << 0.02 * s << ", angle: 1}}";
    }
    y << "}\n";
    if (family != "exact") ++random_joints;
    arm.joint_family.push_back(family);
  }
  arm.chain_yaml = y.str();
  return arm;
}

/// The Fourier modes of issue 12, item 4.
inline const std::vector<std::string>& modes() {
  static const std::vector<std::string> m = {"explicit", "resolution", "tolerance",
                                             "p_max",    "tool_frame", "nonnegative"};
  return m;
}

struct CheckOptions {
  std::uint64_t samples = 100000;
  double alpha = 0.01;  ///< family-wise error rate of the whole matrix
  bool queries = true;
  bool full = false;  ///< grids.full (the whole spectrum: the sweep only)
  int threads = 2;
};

/// One z-score: what was compared and both values.
struct Check {
  std::string what;
  double fourier = 0.0, monte_carlo = 0.0, z = 0.0;
};

struct CaseResult {
  std::string arm, mode;
  /// The run refused (kinerr::InvalidInput, ResourceLimit: one line naming the field): the mode
  /// said why it cannot answer; counted as coverage lost, not as a wrong answer.
  std::string refused;
  std::string error;  ///< any other exception: a failure
  std::vector<Check> checks;
  std::vector<std::string> outputs;  ///< grids and "queries" checked
  double seconds = 0.0;              ///< whole case: parse, run (every method), checks
  Provenance estimate;               ///< tolerance modes: the run's error estimate
};

inline std::string yaml_number(double v) {
  std::ostringstream o;
  o.precision(8);
  o << v;
  return o.str();
}

/// The run's YAML for an arm and a mode: grids about the nominal end point sized from the
/// position moments, queries at the spread's scale, Monte Carlo with the arm's seed.
inline std::string run_yaml(const Arm& arm, const std::string& mode, const CheckOptions& opt) {
  const std::string units =
      std::string("units: {length: ") + (arm.mm ? "mm" : "m") + ", angle: deg}\n";
  // The chain alone, to size grids and the explicit resolution.
  const std::string probe_text = "name: probe\n" + units + arm.chain_yaml +
                                 "methods: {fourier: false, monte_carlo: {samples: 1}}\n"
                                 "grids: {orientation: {count: 8}}\n";
  const RunConfig probe = parse_run_config(probe_text, "probe");
  const PositionMoments m = position_moments(probe.chain);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(m.covariance);
  const double sd = std::sqrt(std::max(eig.eigenvalues()(1), 1e-30));
  const double half = 5.0 * sd;
  const double cx = m.mean.x(), cy = m.mean.y();
  std::ostringstream y;
  y << "name: "
    << "arm" << arm.seed << "\n"
    << units << arm.chain_yaml;
  y << "fourier:\n";
  const bool tool = mode == "tool_frame";
  if (mode == "explicit" || mode == "p_max") {
    const Resolution r = choose_resolution(probe.chain, 1e-7);
    const int band = r.band_limit + 8;
    const double pmax = r.quadrature.pmax();
    const int panels = static_cast<int>(r.quadrature.size() / kResolutionGaussOrder);
    if (mode == "explicit")
      y << "  band_limit: " << band
        << "\n  p_grid: {rule: gauss_legendre, p_max: " << yaml_number(1.5 * pmax)
        << ", panels: " << (3 * panels + 1) / 2 << ", order: " << kResolutionGaussOrder << "}\n";
    else
      y << "  band_limit: " << band << "\n  p_max: " << yaml_number(2.0 * pmax) << "\n";
  } else if (mode == "resolution" || tool) {
    y << "  resolution: {tolerance: 1e-6}\n";
    if (tool) y << "  frame: tool\n";
  } else {
    y << "  tolerance: 1e-3\n";
    if (mode == "nonnegative") y << "  nonnegative: true\n";
  }
  y << "methods:\n  fourier: true\n  monte_carlo: {samples: " << opt.samples
    << ", seed: " << arm.seed + 1 << "}\n";
  y << "threads: " << opt.threads << "\n";
  y << "limits: {max_seconds: 1e6}\n";
  y << "outputs: {npy: false, png: false, report: false}\n";
  y << "grids:\n";
  y << "  cartesian: {x: [" << yaml_number(cx - half) << ", " << yaml_number(cx + half) << "], y: ["
    << yaml_number(cy - half) << ", " << yaml_number(cy + half) << "], count: 96}\n";
  const double rc = std::hypot(cx, cy);
  y << "  polar: {r_max: " << yaml_number(rc + half) << ", r_count: 64, phi_count: 360}\n";
  y << "  orientation: {count: 360}\n";
  if (opt.full && !tool)
    y << "  full: {x: [" << yaml_number(cx - half) << ", " << yaml_number(cx + half) << "], y: ["
      << yaml_number(cy - half) << ", " << yaml_number(cy + half)
      << "], count: 32, theta_count: 72}\n";
  if (opt.queries)
    y << "queries: {eps: [" << yaml_number(sd) << ", " << yaml_number(2 * sd)
      << "], delta: [5], radii: [0.5, 0.9], hdr: [0.5, 0.9], hdr_grid: 101}\n";
  return y.str();
}

/// Block masses of a grid: cells merged `factor` at a time along every axis (a last partial
/// block is merged too). Values x cell measure: the midpoint rule for point values, the exact
/// histogram mass for cell averages.
inline std::vector<double> block_masses(const GridDensity& g, std::size_t factor) {
  std::vector<std::size_t> counts, blocks;
  for (const Axis& a : g.axes) {
    counts.push_back(a.count);
    blocks.push_back((a.count + factor - 1) / factor);
  }
  std::size_t total = 1;
  for (std::size_t b : blocks) total *= b;
  std::vector<double> out(total, 0.0);
  std::vector<std::size_t> index(counts.size(), 0);
  for (std::size_t f = 0; f < g.values.size(); ++f) {
    std::size_t rem = f;
    for (std::size_t d = counts.size(); d-- > 0;) {
      index[d] = rem % counts[d];
      rem /= counts[d];
    }
    std::size_t b = 0;
    for (std::size_t d = 0; d < counts.size(); ++d) b = b * blocks[d] + index[d] / factor;
    out[b] += g.values[f] * g.cell_measure(f);
  }
  return out;
}

/// Runs one arm in one mode and returns its z-scores (or the error it threw).
inline CaseResult run_case(const Arm& arm, const std::string& mode, const CheckOptions& opt) {
  CaseResult res;
  res.arm = "arm " + std::to_string(arm.seed) + " (" + std::to_string(arm.links) + " links, " +
            (arm.mm ? "mm" : "m") + (arm.length_errors ? ", link errors" : "") + ")";
  res.mode = mode;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const RunConfig config = parse_run_config(run_yaml(arm, mode, opt), res.arm);
    const RunResult run = execute_run(config);
    const auto& fourier = run.densities.at(Method::fourier);
    const auto& mc = run.densities.at(Method::monte_carlo);
    const double n = static_cast<double>(opt.samples);
    for (const auto& [grid_key, f] : fourier) {
      if (!mc.count(grid_key)) continue;
      const std::string grid = to_string(grid_key);
      if (f.parameters.contains("error_estimate")) res.estimate = f.parameters["error_estimate"];
      const std::size_t factor = grid == "full" ? 4 : (grid == "orientation" ? 4 : 8);
      const auto fb = block_masses(f, factor), mb = block_masses(mc.at(grid_key), factor);
      // A position density whose run says it missed its tolerance: the claim checked is that
      // the estimate bounds the distance, L1_blocks <= estimate + E|noise|, as a z-score with
      // the noise's sd bounded by sum_b SE_b (and E|noise| by sqrt(2/pi) sum_b SE_b).
      const bool unreached = f.parameters.contains("error_estimate") &&
                             !f.parameters["error_estimate"].value("reached", true);
      double l1 = 0.0, se_sum = 0.0;
      for (std::size_t b = 0; b < fb.size(); ++b) {
        const double p = std::clamp(std::max({fb[b], mb[b], 10.0 / n}), 0.0, 1.0);
        const double se = std::sqrt(p * (1.0 - p) / n);
        l1 += std::abs(fb[b] - mb[b]);
        se_sum += se;
        if (!unreached)
          res.checks.push_back({grid + " block " + std::to_string(b), fb[b], mb[b],
                                se > 0.0 ? (fb[b] - mb[b]) / se : 0.0});
      }
      if (unreached) {
        const double estimate = f.parameters["error_estimate"].value("l1", 0.0);
        res.checks.push_back(
            {grid + " L1 (estimate not reached)", l1, estimate,
             std::max(0.0,
                      (l1 - estimate - std::sqrt(2.0 / 3.141592653589793) * se_sum) / se_sum)});
      }
      res.outputs.push_back(grid);
    }
    if (opt.queries && run.queries && run.query_monte_carlo) {
      for (const QueryComparison& q :
           compare_queries(*config.queries, *run.queries, *run.query_monte_carlo))
        res.checks.push_back({"query " + q.name, q.fourier, q.monte_carlo, q.z});
      res.outputs.push_back("queries");
    }
  } catch (const InvalidInput& e) {
    res.refused = e.what();
  } catch (const ResourceLimit& e) {
    res.refused = e.what();
  } catch (const std::exception& e) {
    res.error = e.what();
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

/// Phi^-1(1 - alpha / (2 k)): the two-sided Bonferroni limit for k z-scores (bisection on erfc).
inline double bonferroni_limit(double alpha, std::size_t k) {
  const double target = alpha / static_cast<double>(std::max<std::size_t>(k, 1));
  double lo = 0.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erfc(mid / std::sqrt(2.0)) > target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace kinerr::property
