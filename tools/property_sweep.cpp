// The property matrix's larger sweep (tests/property_matrix.hpp; docs/accuracy.md "Property
// matrix"): arms of 1 to 6 links (seeds 1..ARMS_PER_COUNT per count, m and mm alternating, link
// errors on every other arm) through every Fourier mode, every output, against Monte Carlo at a
// Bonferroni limit over all checks. Prints one JSON line per case and a summary line.
//   kinerr_property_sweep [arms_per_link_count=2] [samples=100000] [max_links=6]
#include <cstdio>
#include <cstdlib>
#include <string>

#include <nlohmann/json.hpp>

#include "property_matrix.hpp"

int main(int argc, char** argv) {
  using namespace kinerr::property;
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
