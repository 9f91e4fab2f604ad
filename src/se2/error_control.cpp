// Error control of the position density (include/kinerr/se2/accuracy.hpp, "error control";
// docs/accuracy.md): the band limit from the joints' harmonic tails, p_max doubled until the
// distance to a finer run meets the tolerance, the exact route for 2R/3R chains whose joint
// densities have jumps or heavy tails, and for longer such chains a measured band limit.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "kinerr/core/errors.hpp"
#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/exact.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;

/// The harmonic tails of one joint model: t1[M] = sum_{|n| > M} |c_n| and t2[M] = sum_{|n| > M}
/// |c_n|^2 for M = 0..cap, summed from n = 1 until the terms stay below 1e-20 for 16 orders in a
/// row or kTailOrders orders have been added (the sums are then truncated there).
struct HarmonicTail {
  std::vector<double> t1, t2;
  bool converged = false;  ///< the terms fell below 1e-20 before kTailOrders
};

constexpr int kTailOrders = 1 << 20;

HarmonicTail harmonic_tail(const AngleErrorModel& model, int cap) {
  std::vector<double> terms;
  int small = 0;
  HarmonicTail tail;
  for (int n = 1; n <= kTailOrders; ++n) {
    const double c =
        std::abs(model.fourier_coefficient(n)) + std::abs(model.fourier_coefficient(-n));
    terms.push_back(c);
    small = c < 1e-20 ? small + 1 : 0;
    if (small >= 16) {
      tail.converged = true;
      break;
    }
  }
  tail.t1.assign(static_cast<std::size_t>(cap) + 1, 0.0);
  tail.t2.assign(static_cast<std::size_t>(cap) + 1, 0.0);
  double s1 = 0.0, s2 = 0.0;
  // Suffix sums from the smallest terms up (less rounding); terms[n - 1] is order n.
  for (std::size_t k = terms.size(); k-- > 0;) {
    const std::size_t n = k + 1;
    s1 += terms[k];
    s2 += 0.5 * terms[k] * terms[k];
    if (n - 1 <= static_cast<std::size_t>(cap)) {
      tail.t1[n - 1] = s1;
      tail.t2[n - 1] = s2;
    }
  }
  return tail;
}

/// The L1 distance between a joint density and its series truncated at M: at most
/// sum_{|n|>M} |c_n| (the sup of the remainder times 2 pi) and at most sqrt(sum_{|n|>M} |c_n|^2)
/// (Cauchy-Schwarz on the circle with Parseval), and at most 2 (two densities). The second form
/// is taken over (|c_n| + |c_-n|)^2 >= |c_n|^2 + |c_-n|^2: an upper bound too, at most sqrt(2)
/// above the Parseval sum.
double truncation_bound(const HarmonicTail& tail, int m) {
  const auto i = static_cast<std::size_t>(m);
  return std::min({tail.t1[i], std::sqrt(2.0 * tail.t2[i]), 2.0});
}

struct BandChoice {
  int band = 4;
  double bound = 0.0;
  bool met = false;
  std::size_t worst_link = 0;  ///< the link whose joint contributes most to the bound at the cap
  double worst_bound = 0.0;
};

/// Smallest band limit in [4, cap] with sum_j bound_j(M) <= target (cap if none).
BandChoice band_for(const std::vector<HarmonicTail>& tails, const std::vector<std::size_t>& links,
                    double target, int cap) {
  BandChoice choice;
  for (int m = 4; m <= cap; ++m) {
    double sum = 0.0;
    for (const auto& t : tails) sum += truncation_bound(t, m);
    choice.band = m;
    choice.bound = std::min(sum, 2.0);
    if (sum <= target) {
      choice.met = true;
      return choice;
    }
  }
  for (std::size_t j = 0; j < tails.size(); ++j) {
    const double b = truncation_bound(tails[j], cap);
    if (b > choice.worst_bound) {
      choice.worst_bound = b;
      choice.worst_link = links[j];
    }
  }
  return choice;
}

/// The largest lever arm of a joint whose harmonics the tails cannot truncate: sum of the
/// nominal link lengths from that joint on, plus the tool offset. Harmonic n of a joint with
/// lever arm r enters the spectrum at wavenumber p through J_k(p r), |k| ~ n; so the band a
/// given p_max needs grows like p_max r (docs/accuracy.md, "Error control for any arm").
double slow_lever_arm(const SE2Chain& chain, const std::vector<HarmonicTail>& tails,
                      const std::vector<std::size_t>& links, double limit) {
  double lever = 0.0;
  for (std::size_t j = 0; j < tails.size(); ++j) {
    if (truncation_bound(tails[j], kToleranceMaxBand) <= limit) continue;
    double r = chain.tool.translation().norm();
    for (std::size_t k = links[j]; k < chain.links.size(); ++k) r += chain.links[k].length;
    lever = std::max(lever, r);
  }
  return lever;
}

/// Band limit of the measured route at p_max: p_max r / 3 (the knee of the L1 error in M at
/// fixed p_max on issue 12's 4R and 6R arms: M = 120, 160, 240 at p_max 448 gave 4.4e-3,
/// 5.4e-4, 3.5e-4 against a run at M 320, p_max 896), at least 16.
int measured_band(double p_max, double lever) {
  const double m = std::ceil(p_max * lever / 3.0);
  return static_cast<int>(std::clamp(m, 16.0, static_cast<double>(kMaxBandLimit)));
}

/// Geometric-convergence factor of the measured route: the error of the finer of two runs
/// whose L1 distance is d is at most d rho / (1 - rho) when each doubling multiplies the error
/// by rho; rho is the observed ratio of successive distances, clamped to [1/8, 2^-0.4] (no
/// faster than a factor 8 per doubling is trusted, though 1/20 to 1/60 was observed on issue
/// 12's arms; 2^-0.4, the slowest rate kErrorEstimateSafety covers, before a ratio is observed
/// or when it is larger), times a safety of 2.
double measured_factor(double rho) {
  const double r = std::clamp(rho, 0.125, std::pow(2.0, -0.4));
  return 2.0 * r / (1.0 - r);
}

}  // namespace

ControlledResolution choose_resolution_for_tolerance(const SE2Chain& chain, double tolerance,
                                                     double max_p_max) {
  return controlled_position(chain, tolerance, max_p_max).resolution;
}

ControlledPosition controlled_position(const SE2Chain& chain, double tolerance, double max_p_max) {
  if (!(tolerance >= 1e-10 && tolerance <= 0.5))
    throw InvalidInput("fourier.tolerance", "must lie in [1e-10, 0.5]");
  if (!std::isfinite(max_p_max) || !(max_p_max > 0.0))
    throw InvalidInput("max_p_max", "must be finite and > 0");
  chain.validate();
  std::vector<HarmonicTail> tails;
  std::vector<std::size_t> links;
  for (std::size_t i = 0; i < chain.links.size(); ++i)
    if (chain.links[i].joint_error) {
      tails.push_back(harmonic_tail(*chain.links[i].joint_error, kToleranceMaxBand));
      links.push_back(i);
    }
  ControlledPosition result;
  ControlledResolution& res = result.resolution;
  // Band limits: the run's from 1e-1 of the tolerance, the check run's from 1e-3 of it, so that
  // the distance between the two also measures the angular truncation.
  BandChoice run_band, check_band;
  if (!tails.empty()) {
    run_band = band_for(tails, links, 0.1 * tolerance, kToleranceMaxBand);
    check_band = band_for(tails, links, 1e-3 * tolerance, kToleranceMaxBand);
  }
  const int band = run_band.band;
  res.angular_bound = run_band.bound;
  res.rationale["band_limit"] = {{"run", band},
                                 {"check", check_band.band},
                                 {"rule",
                                  "smallest M with sum_joints min(sum_{|n|>M} |c_n|, "
                                  "sqrt(sum_{|n|>M} |c_n|^2)) <= 0.1 tol (run) and <= 1e-3 tol "
                                  "(check), M <= " +
                                      std::to_string(kToleranceMaxBand)},
                                 {"tail_bound", run_band.bound}};
  res.rationale["tolerance"] = tolerance;
  // The harmonics of a joint density with a jump fall like 1/n (heavy tails: slowly
  // geometrically), so no band limit truncates them within the tolerance. A chain with an exact
  // density then takes it (its edges are where the joint densities jump: nothing to resolve).
  const bool band_capped = !run_band.met;
  std::string capped_reason;
  if (band_capped) {
    capped_reason = "the harmonics of links[" + std::to_string(run_band.worst_link) +
                    "].joint_error decay too slowly (a jump or a heavy tail): truncating the joint "
                    "densities at band limit " +
                    std::to_string(kToleranceMaxBand) + " leaves an L1 bound of " +
                    std::to_string(run_band.bound) + " > tolerance";
    try {
      result.exact = std::make_shared<SE2ExactDensity>(chain);
    } catch (const InvalidInput&) {
      result.exact.reset();
    }
    if (result.exact) {
      res.method = "exact";
      // The plan-based consumers (orientation, queries) still need a resolution: the band the
      // tails allow, capped (kToleranceMaxBand), at the default p_max.
      res.options.band_limit = std::max(band, res.options.band_limit);
      res.error_estimate = kExactEstimate;
      res.reached = res.error_estimate <= tolerance;
      if (!res.reached)
        res.reason = "the exact density's quadrature accuracy (" + std::to_string(kExactEstimate) +
                     ") is above the tolerance";
      res.rationale["route"] = "exact (change of variables, se2/exact.hpp): " + capped_reason;
      res.rationale["estimate_rule"] =
          "1000 x the exact position marginal's relative quadrature tolerance (1e-11)";
      return result;
    }
  }
  // Starting p_max: resolve the smallest positional spread l_j w_j of a joint (w its circular
  // width) and the support; then double.
  double spread = std::numeric_limits<double>::infinity(), support = 0.0;
  try {
    const CanonicalChain c = canonical_chain(chain);
    support = c.reach();
    for (const auto& j : c.joints)
      if (j.length > 0.0) {
        const double c1 = std::abs(j.model->fourier_coefficient(1));
        const double w = c1 > 0.0 && c1 < 1.0 ? std::sqrt(-2.0 * std::log(c1)) : pi;
        spread = std::min(spread, j.length * w);
      }
  } catch (const InvalidInput&) {
    support = chain.reach();
  }
  support = std::max(support, 1e-9);
  double p = std::max(16.0 / support, std::isfinite(spread) ? 4.0 / spread : 0.0);
  p = std::min(p, max_p_max);

  if (band_capped) {
    // No exact density: the band is measured as p_max is. Each step doubles both (the band
    // tied to p_max, measured_band()); the finer run is the result and its estimate is the
    // distance to the coarser times measured_factor().
    const double lever =
        slow_lever_arm(chain, tails, links, 0.1 * tolerance / static_cast<double>(tails.size()));
    AccuracyOptions options;
    options.window = RadialWindow::named("exponential");
    options.p_max = 0.5 * p;
    options.band_limit = measured_band(options.p_max, lever);
    auto coarse = std::make_shared<SE2AccuratePosition>(chain, options);
    res.rationale["steps"] = Provenance::array();
    double previous = std::numeric_limits<double>::quiet_NaN();
    std::string stop;
    while (true) {
      AccuracyOptions fine = options;
      fine.p_max = 2.0 * options.p_max;
      fine.band_limit = measured_band(fine.p_max, lever);
      auto current = std::make_shared<SE2AccuratePosition>(chain, fine);
      const double distance = coarse->l1_distance(*current);
      const double rho = std::isfinite(previous) && previous > 0.0 ? distance / previous : 1.0;
      res.error_estimate = std::min(measured_factor(rho) * distance, 2.0);
      res.options = fine;
      res.rationale["steps"].push_back(
          {{"p_max", fine.p_max},
           {"band_limit", fine.band_limit},
           {"coarser", {{"p_max", options.p_max}, {"band_limit", options.band_limit}}},
           {"nodes", current->node_count()},
           {"table_points", current->table_points()},
           {"l1_to_coarser_run", distance},
           {"ratio_to_previous_distance", rho},
           {"estimate", res.error_estimate}});
      result.density = current;
      if (res.error_estimate <= tolerance) break;
      if (2.0 * fine.p_max > max_p_max) {
        stop = "p_max reached its ceiling " + std::to_string(max_p_max);
        break;
      }
      if (fine.band_limit >= kMaxBandLimit) {
        stop = "the band limit reached its ceiling " + std::to_string(kMaxBandLimit);
        break;
      }
      previous = distance;
      options = fine;
      coarse = std::move(current);
    }
    res.reached = res.error_estimate <= tolerance;
    if (!res.reached)
      res.reason = stop + " before the estimate met the tolerance (" + capped_reason +
                   "; no exact density: " + std::to_string(tails.size()) +
                   " random joints or link errors; raise the tolerance)";
    res.rationale["route"] = "fourier, measured band: " + capped_reason;
    res.rationale["band_limit"] = {
        {"run", res.options.band_limit},
        {"rule", "ceil(p_max r / 3), r = " + std::to_string(lever) +
                     ": the largest lever arm of a joint whose tail bound exceeds 0.1 tol / "
                     "joints"},
        {"tail_bound_at_" + std::to_string(kToleranceMaxBand), run_band.bound}};
    res.rationale["estimate_rule"] =
        "2 rho / (1 - rho) x L1(run at p_max, M; the one at p_max / 2, M(p_max / 2)), rho the "
        "ratio of the last two distances clamped to [1/8, 2^-0.4] (2^-0.4 on the first step)";
    return result;
  }
  AccuracyOptions options;
  options.window = RadialWindow::named("exponential");
  options.band_limit = band;
  options.p_max = p;
  auto current = std::make_shared<SE2AccuratePosition>(chain, options);
  res.rationale["steps"] = Provenance::array();
  int check_limit = check_band.band;
  double previous = std::numeric_limits<double>::infinity();
  std::string stop;
  while (true) {
    AccuracyOptions check = options;
    check.p_max = 2.0 * options.p_max;
    check.band_limit = check_limit;
    const SE2AccuratePosition finer(chain, check);
    const double distance = current->l1_distance(finer);
    res.error_estimate = kErrorEstimateSafety * distance;
    res.rationale["steps"].push_back({{"p_max", options.p_max},
                                      {"band_limit", options.band_limit},
                                      {"check_band_limit", check_limit},
                                      {"nodes", current->node_count()},
                                      {"table_points", current->table_points()},
                                      {"l1_to_check_run", distance},
                                      {"estimate", res.error_estimate}});
    if (res.error_estimate <= tolerance) break;
    // A distance that no longer falls with p_max (above 0.9 x the previous one; the slowest
    // convergence the estimate covers, p_max^-0.4, gives 0.76) is the band limits' difference:
    // what the joint tails do not see (link and frame errors' angular spread). Raise both.
    if (distance > 0.9 * previous) {
      if (check_limit >= kMaxBandLimit) {
        stop = "the band limit reached its ceiling " + std::to_string(kMaxBandLimit);
        break;
      }
      options.band_limit = check_limit;
      check_limit = std::min(2 * check_limit, kMaxBandLimit);
      previous = std::numeric_limits<double>::infinity();
    } else {
      if (check.p_max > max_p_max) {
        stop = "p_max reached its ceiling " + std::to_string(max_p_max);
        break;
      }
      options.p_max = check.p_max;
      previous = distance;
    }
    current = std::make_shared<SE2AccuratePosition>(chain, options);
  }
  res.options = options;
  res.reached = res.error_estimate <= tolerance;
  if (!res.reached) res.reason = stop + " before the estimate met the tolerance";
  res.rationale["route"] = "fourier";
  res.rationale["estimate_rule"] =
      "5 x L1(run at p_max, check run at 2 p_max with the larger band limit): the error of a "
      "method converging like p_max^-a is the distance / (1 - 2^-a); both band limits raised "
      "(run to check, check doubled) when a distance is above 0.9 x the previous one";
  result.density = std::move(current);
  return result;
}

Provenance accurate_position_densities(const SE2Chain& chain, int band_limit,
                                       const FourierAccuracySpec& spec,
                                       const std::map<std::string, GridDensity>& grids,
                                       std::map<std::string, GridDensity>& out) {
  Provenance summary;
  std::shared_ptr<const SE2AccuratePosition> density;
  std::shared_ptr<const SE2ExactDensity> exact;
  Provenance estimate;
  if (spec.tolerance) {
    ControlledPosition controlled = controlled_position(chain, *spec.tolerance);
    density = controlled.density;
    exact = controlled.exact;
    const auto& res = controlled.resolution;
    estimate = {
        {"l1", res.error_estimate},
        {"tolerance", *spec.tolerance},
        {"reached", res.reached},
        {"method", res.method},
        {"meaning", "estimated int |p_fourier - p| dx dy over the plane (before any clipping)"},
        {"rationale", res.rationale}};
    if (!res.reason.empty()) estimate["reason"] = res.reason;
    summary["error_estimate"] = estimate;
  } else {
    AccuracyOptions options;
    options.band_limit = band_limit;
    options.p_max = *spec.p_max;
    if (spec.window) options.window = *spec.window;
    options.boundary_correction = spec.singular_terms;
    options.fold_correction = spec.singular_terms;
    options.clamp_support = spec.clamp_support;
    density = std::make_shared<SE2AccuratePosition>(chain, options);
  }
  summary["accuracy"] =
      density ? density->describe()
              : Provenance{{"route", "exact"}, {"canonical", exact->canonical().describe()}};
  for (const char* name : {"cartesian", "polar"}) {
    const auto it = grids.find(name);
    if (it == grids.end()) continue;
    GridDensity d = density ? density->on_grid(it->second) : exact->on_grid(it->second);
    if (exact) {
      d.method = "fourier";  // the Fourier method's output, by its exact route
      d.parameters["accuracy"] = summary["accuracy"];
    }
    if (!estimate.is_null()) d.parameters["error_estimate"] = estimate;
    if (spec.nonnegative) d = clip_and_renormalise(d);
    out[name] = std::move(d);
  }
  return summary;
}

}  // namespace kinerr
