#include "kinerr/app/cross_check.hpp"

#include <cmath>
#include <sstream>

namespace kinerr {

namespace {

/// E|X - l| for X ~ Poisson(l): 2 e^{-l} l^{k+1} / k!, k = floor(l) (in logs for large l).
double poisson_mean_absolute_deviation(double l) {
  if (!(l > 0.0)) return 0.0;
  const double k = std::floor(l);
  return 2.0 * std::exp(-l + (k + 1.0) * std::log(l) - std::lgamma(k + 1.0));
}

std::string number(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

}  // namespace

double histogram_noise_floor(const GridDensity& histogram, std::uint64_t samples) {
  if (samples == 0) return 0.0;
  const double n = static_cast<double>(samples);
  double floor = 0.0;
  for (std::size_t i = 0; i < histogram.values.size(); ++i)
    floor += poisson_mean_absolute_deviation(histogram.values[i] * histogram.cell_measure(i) * n);
  return floor / n;
}

nlohmann::json Agreement::to_json() const {
  return {{"quantity", quantity},   {"reference", reference},
          {"fourier", fourier},     {"reference_value", reference_value},
          {"statistic", statistic}, {"limit", limit},
          {"agrees", agrees}};
}

bool CrossCheck::agrees() const {
  for (const auto& c : checks)
    if (!c.agrees) return false;
  return true;
}

std::vector<ResolutionFinding> CrossCheck::findings() const {
  std::vector<ResolutionFinding> out;
  for (const auto& c : checks) {
    if (c.agrees) continue;
    const bool l1 = c.quantity.find(": L1") != std::string::npos;
    const std::string field = c.quantity.substr(0, c.quantity.find(':'));
    const std::string message =
        l1 ? "Fourier disagrees with " + c.reference + ": " + c.quantity.substr(field.size() + 2) +
                 " = " + number(c.fourier) + " against a sampling-noise floor of " +
                 number(c.reference_value) + " (ratio " + number(c.statistic) + " > " +
                 number(c.limit) + ")"
           : "Fourier disagrees with " + c.reference + ": " + c.quantity.substr(field.size() + 2) +
                 " = " + number(c.fourier) + " against " + number(c.reference_value) + " (|z| " +
                 number(c.statistic) + " > " + number(c.limit) + ")";
    out.push_back(
        {field, FindingCheck::cross_check, FindingSeverity::error, message, c.statistic, c.limit});
  }
  return out;
}

nlohmann::json CrossCheck::to_json() const {
  nlohmann::json j{{"alpha", alpha},
                   {"z_limit", z_limit},
                   {"noise_floor_factor", kNoiseFloorFactor},
                   {"agrees", agrees()},
                   {"checks", nlohmann::json::array()}};
  for (const auto& c : checks) j["checks"].push_back(c.to_json());
  return j;
}

CrossCheck cross_check(const std::map<GridName, GridDensity>& fourier,
                       const std::map<GridName, GridDensity>& monte_carlo, std::uint64_t samples,
                       const QuerySpec* spec, const QueryAnswers* answers,
                       const QueryMonteCarlo* mc) {
  CrossCheck out;
  for (const auto& [grid, density] : fourier) {
    const auto it = monte_carlo.find(grid);
    if (it == monte_carlo.end()) continue;
    const double floor = histogram_noise_floor(it->second, samples);
    const double l1 = l1_distance(density, it->second);
    const double ratio = floor > 0.0 ? l1 / floor : 0.0;
    out.checks.push_back({std::string("grids.") + to_string(grid) + ": L1(fourier, monte_carlo)",
                          "monte_carlo", l1, floor, ratio, kNoiseFloorFactor,
                          !(ratio > kNoiseFloorFactor)});
  }
  if (spec && answers && mc) {
    const auto comparisons = compare_queries(*spec, *answers, *mc);
    if (!comparisons.empty()) {
      out.z_limit = family_wise_z_limit(comparisons.size(), out.alpha);
      for (const auto& c : comparisons) {
        if (!(c.standard_error > 0.0)) continue;  // a deterministic quantity: z is undefined
        const double z = std::abs(c.z);
        out.checks.push_back({"queries: " + c.name, "monte_carlo", c.fourier, c.monte_carlo, z,
                              out.z_limit, !(z > out.z_limit)});
      }
    }
  }
  return out;
}

}  // namespace kinerr
