// kinerr_calibrate_resources: measures the cost model's constants
// (include/kinerr/app/resources.hpp) on this machine. Each case isolates one constant; it runs the
// case on one thread, takes the least of three wall times per method and prints the estimate with
// the current constants, the measured time and their ratio, and the constant that would make the
// estimate exact (current x ratio). docs/resources.md records a measurement; the library's
// constants are the measured ones times a safety factor.
//
//   build/bench/kinerr_calibrate_resources                 the calibration cases
//   build/bench/kinerr_calibrate_resources examples/*.yaml  estimate against a run, per method
#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "kinerr/app/config.hpp"
#include "kinerr/app/resources.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/circle/joint_error.hpp"

namespace {

using namespace kinerr;

SE2Chain chain_of(int links, double stddev_rad, bool distinct_lengths) {
  SE2Chain chain;
  for (int i = 0; i < links; ++i) {
    SE2Link link;
    link.length = distinct_lengths ? 1.0 / links * (1.0 + 0.01 * i) : 1.0;
    link.nominal_angle = 0.5;
    link.joint_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(stddev_rad));
    chain.links.push_back(link);
  }
  return chain;
}

RunConfig base_config(SE2Chain chain) {
  RunConfig c;
  c.name = "calibration";
  c.chain = std::move(chain);
  c.fourier = false;
  c.threads = 1;
  c.outputs = {false, false, false};
  return c;
}

struct Case {
  std::string name, method, constant;
  RunConfig config;
};

void measure(const Case& c) {
  const RunEstimate estimate = estimate_run(c.config);
  double best = 1e300;
  for (int repeat = 0; repeat < 3; ++repeat) {
    const RunResult result = execute_run(c.config);
    best = std::min(best, result.seconds.at(c.method));
  }
  const double predicted = estimate.method_seconds(c.method);
  std::printf("%-34s %-22s estimate %9.4f s  measured %9.4f s  measured/estimate %6.3f  (%s)\n",
              c.name.c_str(), c.method.c_str(), predicted, best, best / predicted,
              c.constant.c_str());
  for (const CostTerm& t : estimate.terms)
    if (t.method == c.method && t.seconds > 0.05 * predicted)
      std::printf("    %-28s %9.4f s  %s\n", t.field.c_str(), t.seconds, t.what.c_str());
}

/// Runs a configuration file once and prints each method's estimate beside its measured time.
void compare_file(const char* path) {
  const RunConfig config = load_run_config(path);
  const RunEstimate estimate = estimate_run(config);
  const RunResult result = execute_run(config);
  std::printf("%s (%d threads): estimated peak %s\n", path, estimate.threads,
              format_bytes(estimate.peak_bytes).c_str());
  for (const auto& [method, seconds] : result.seconds)
    std::printf("  %-22s estimate %9.3f s  measured %9.3f s\n", method.c_str(),
                estimate.method_seconds(method), seconds);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1) {  // kinerr_calibrate_resources CONFIG.yaml...: estimates against one run of each
    for (int i = 1; i < argc; ++i) compare_file(argv[i]);
    return 0;
  }
  std::vector<Case> cases;
  {
    Case c{"paper polar 200x360, M=10, 300 p", "fourier", "bessel_value, synthesis_madd",
           base_config(paper_chain(0.1, 3))};
    c.config.fourier = true;
    c.config.polar = PolarGridSpec{3.2, 200, 360};
    cases.push_back(c);
  }
  {
    Case c{"30 distinct links, M=32, 400 p", "fourier", "row_madd",
           base_config(chain_of(30, 0.05, true))};
    c.config.fourier = true;
    c.config.fourier_spec.band_limit = 32;
    c.config.fourier_spec.quadrature = RadialQuadrature::gauss_legendre(200.0, 40, 10);
    c.config.polar = PolarGridSpec{1.0, 4, 8};
    cases.push_back(c);
  }
  {
    Case c{"paper cartesian 400x400", "fourier", "grid_point, synthesis_madd",
           base_config(paper_chain(0.1, 3))};
    c.config.fourier = true;
    c.config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 400, 400};
    cases.push_back(c);
  }
  {
    Case c{"paper full 40x40x36", "fourier", "row_madd, synthesis_madd",
           base_config(paper_chain(0.1, 3))};
    c.config.fourier = true;
    c.config.full = FullGridSpec{CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 40, 40}, 36};
    cases.push_back(c);
  }
  {
    Case c{"Monte Carlo 3 links, 2e6", "monte_carlo", "mc_factor, mc_sample",
           base_config(paper_chain(0.1, 3))};
    c.config.monte_carlo = MonteCarloOptions{2'000'000, 1, 1, {}};
    c.config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 160, 160};
    cases.push_back(c);
  }
  {
    Case c{"Monte Carlo 30 links, 3e5", "monte_carlo", "mc_factor",
           base_config(chain_of(30, 0.05, true))};
    c.config.monte_carlo = MonteCarloOptions{300'000, 1, 1, {}};
    c.config.cartesian = CartesianGridSpec{-1, 1, -1, 1, 100, 100};
    cases.push_back(c);
  }
  {
    Case c{"brute force 3 links, 100^3", "brute_force", "bf_pose, bf_bin",
           base_config(paper_chain(0.1, 3))};
    c.config.brute_force = BruteForceOptions{100, 1, {}};
    c.config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 160, 160};
    cases.push_back(c);
  }
  {
    Case c{"brute force 3 links, 60^3, 3 grids", "brute_force", "bf_bin",
           base_config(paper_chain(0.1, 3))};
    c.config.brute_force = BruteForceOptions{60, 1, {}};
    c.config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 160, 160};
    c.config.polar = PolarGridSpec{3.2, 200, 360};
    c.config.orientation = OrientationGridSpec{180, std::nullopt};
    cases.push_back(c);
  }
  {
    Case c{"exact 3R cartesian 40x40", "exact", "exact_point", base_config(paper_chain(0.1, 3))};
    c.config.exact = true;
    c.config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 40, 40};
    cases.push_back(c);
  }
  {
    Case c{"exact 3R full 12x12x18", "exact", "exact_full_point", base_config(paper_chain(0.1, 3))};
    c.config.exact = true;
    c.config.full = FullGridSpec{CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 12, 12}, 18};
    cases.push_back(c);
  }
  {
    Case c{"Gaussian 2nd order cartesian 200x200", "gaussian_second_order", "gaussian_point",
           base_config(paper_chain(0.1, 3))};
    c.config.gaussian_second_order = true;
    c.config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 200, 200};
    cases.push_back(c);
  }
  {
    Case c{"queries, hdr grid 301", "fourier_queries", "query_point",
           base_config(paper_chain(0.1, 3))};
    c.config.fourier = true;
    c.config.orientation = OrientationGridSpec{36, std::nullopt};
    QuerySpec q;
    q.target = c.config.chain.nominal_end_pose();
    q.eps = {0.5, 1.0};
    q.hdr_grid_count = 301;
    c.config.queries = q;
    cases.push_back(c);
  }
  {
    Case c{"joint queries, M=30, 800 p", "fourier_queries", "row_madd",
           base_config(paper_chain(0.1, 3))};
    c.config.fourier = true;
    c.config.fourier_spec.band_limit = 30;
    c.config.fourier_spec.quadrature = RadialQuadrature::gauss_legendre(120.0, 80, 10);
    c.config.orientation = OrientationGridSpec{36, std::nullopt};
    QuerySpec q;
    q.target = c.config.chain.nominal_end_pose();
    q.eps = {0.25, 0.5};
    q.delta = {0.1};
    q.radius_probabilities.clear();
    q.hdr_probabilities.clear();
    c.config.queries = q;
    cases.push_back(c);
  }
  {
    Case c{"accurate path p_max 150, 160x160", "fourier", "accurate_point",
           base_config(paper_chain(0.1, 3))};
    c.config.fourier = true;
    c.config.fourier_spec.accuracy.p_max = 150.0;
    c.config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 160, 160};
    cases.push_back(c);
  }
  for (const Case& c : cases) measure(c);
  return 0;
}
