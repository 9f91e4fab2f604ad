// The property matrix's larger sweep (tests/property_matrix.hpp; docs/accuracy.md "Property
// matrix"): arms of 1 to 6 links (seeds 1..ARMS_PER_COUNT per count, m and mm alternating, link
// errors on every other arm) through every Fourier mode, every output, against Monte Carlo at a
// Bonferroni limit over all checks. Prints one JSON line per case and a summary line.
//   kinerr_property_sweep [arms_per_link_count=2] [samples=100000] [max_links=6]
// With --estimates first: error control's estimate against the true L1 error on the same arms
// (docs/accuracy.md "Error control for any arm"): fourier.tolerance 1e-3 (controlled_position),
// the truth the exact density's distance where one exists (2R/3R, no link errors), else the
// distance to the run at 4x p_max and band limit (capped 512), whose own convergence is its
// distance to the run at 2x. One JSON line per arm.
//   kinerr_property_sweep --estimates [arms_per_link_count=1] [max_links=6] [tolerance=1e-3]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/exact.hpp"

#include <nlohmann/json.hpp>

#include "property_matrix.hpp"

namespace {

int estimates(int arms, int max_links, double tolerance) {
  using namespace kinerr;
  using namespace kinerr::property;
  double worst = 0.0;
  for (int links = 1; links <= max_links; ++links)
    for (int a = 0; a < arms; ++a) {
      const std::uint64_t seed = static_cast<std::uint64_t>(100 * links + a);
      const Arm arm = random_arm(seed, links, a % 2 == 1, a % 3 == 2);
      nlohmann::json line = {{"arm", seed},
                             {"links", links},
                             {"mm", arm.mm},
                             {"link_errors", arm.length_errors},
                             {"families", arm.joint_family}};
      try {
        const RunConfig config = parse_run_config(
            "name: e\nunits: {length: " + std::string(arm.mm ? "mm" : "m") + ", angle: deg}\n" +
                arm.chain_yaml + "methods: {fourier: true}\ngrids: {orientation: {count: 8}}\n",
            "estimates");
        const auto t0 = std::chrono::steady_clock::now();
        const ControlledPosition c = controlled_position(config.chain, tolerance);
        line["seconds"] =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const ControlledResolution& res = c.resolution;
        line["route"] = res.method;
        line["estimate"] = res.error_estimate;
        line["reached"] = res.reached;
        if (!c.density) {  // the exact route: the reference itself
          std::printf("%s\n", line.dump().c_str());
          std::fflush(stdout);
          continue;
        }
        line["band_limit"] = res.options.band_limit;
        line["p_max"] = res.options.p_max;
        double truth = -1.0;
        try {
          const SE2ExactDensity exact(config.chain, ExactOptions{1e-9, 0});
          truth = c.density->l1_distance_to(
              [&](double x, double y) { return exact.position(x, y); }, 8, 48);
          line["reference"] = "exact";
        } catch (const InvalidInput&) {
          // The reference's cost grows like (p_max R)^2 M: arms beyond ~3e10 (minutes) are
          // reported without a truth.
          const double radius = std::isfinite(c.density->support_radius())
                                    ? c.density->support_radius()
                                    : config.chain.reach();
          const double pr = 4.0 * res.options.p_max * radius;
          if (!(pr * pr * (4.0 * res.options.band_limit + 16.0) <= 3e10)) {
            line["reference"] = "skipped: a run at 4x p_max costs too much";
            std::printf("%s\n", line.dump().c_str());
            std::fflush(stdout);
            continue;
          }
          AccuracyOptions twice = res.options, four = res.options;
          twice.p_max *= 2.0;
          twice.band_limit = std::min(2 * twice.band_limit + 8, kMaxBandLimit);
          four.p_max *= 4.0;
          four.band_limit = std::min(4 * four.band_limit + 16, kMaxBandLimit);
          const SE2AccuratePosition r2(config.chain, twice), r4(config.chain, four);
          truth = c.density->l1_distance(r4);
          line["reference"] = "fourier at 4x p_max";
          line["reference_convergence"] = r2.l1_distance(r4);
        }
        line["true"] = truth;
        line["true_over_estimate"] = truth / res.error_estimate;
        worst = std::max(worst, truth / res.error_estimate);
      } catch (const std::exception& e) {
        line["refused"] = e.what();
      }
      std::printf("%s\n", line.dump().c_str());
      std::fflush(stdout);
    }
  std::printf("%s\n", nlohmann::json{{"worst_true_over_estimate", worst}}.dump().c_str());
  return worst <= 1.0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace kinerr::property;
  if (argc > 1 && std::strcmp(argv[1], "--estimates") == 0)
    return estimates(argc > 2 ? std::atoi(argv[2]) : 1, argc > 3 ? std::atoi(argv[3]) : 6,
                     argc > 4 ? std::atof(argv[4]) : 1e-3);
  const int arms = argc > 1 ? std::atoi(argv[1]) : 2;
  CheckOptions opt;
  if (argc > 2) opt.samples = std::strtoull(argv[2], nullptr, 10);
  const int max_links = argc > 3 ? std::atoi(argv[3]) : 6;
  std::vector<CaseResult> results;
  for (int links = 1; links <= max_links; ++links)
    for (int a = 0; a < arms; ++a) {
      const std::uint64_t seed = static_cast<std::uint64_t>(100 * links + a);
      const Arm arm = random_arm(seed, links, a % 2 == 1, a % 2 == 0);
      for (const std::string& mode : modes()) {
        results.push_back(run_case(arm, mode, opt));
        const CaseResult& r = results.back();
        double worst = 0.0;
        std::string what;
        for (const Check& c : r.checks)
          if (std::abs(c.z) > worst) {
            worst = std::abs(c.z);
            what = c.what;
          }
        nlohmann::json line = {{"arm", r.arm},         {"mode", r.mode},
                               {"seconds", r.seconds}, {"checks", r.checks.size()},
                               {"worst_abs_z", worst}, {"worst", what},
                               {"outputs", r.outputs}, {"families", arm.joint_family}};
        if (!r.error.empty()) line["error"] = r.error;
        if (!r.refused.empty()) line["refused"] = r.refused;
        if (!r.estimate.is_null()) {
          line["estimate"] = r.estimate.value("l1", -1.0);
          line["reached"] = r.estimate.value("reached", false);
          line["route"] = r.estimate.value("method", "");
        }
        std::printf("%s\n", line.dump().c_str());
        std::fflush(stdout);
      }
    }
  std::size_t k = 0, failed = 0, refused = 0, errors = 0;
  for (const auto& r : results) k += r.checks.size();
  const double limit = bonferroni_limit(opt.alpha, k);
  for (const auto& r : results) {
    refused += !r.refused.empty();
    errors += !r.error.empty();
    for (const Check& c : r.checks) failed += std::abs(c.z) > limit;
  }
  std::printf("%s\n", nlohmann::json{{"cases", results.size()},
                                     {"checks", k},
                                     {"limit", limit},
                                     {"beyond_limit", failed},
                                     {"refused", refused},
                                     {"errors", errors}}
                          .dump()
                          .c_str());
  return failed == 0 && errors == 0 ? 0 : 1;
}
