#include "kinerr/app/fourier_setup.hpp"

#include <algorithm>
#include <cmath>

#include "kinerr/app/resources.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/diagnostics.hpp"
#include "kinerr/se2/tool_frame.hpp"

namespace kinerr {

namespace {

double grid_radius(const RunConfig& config) {
  double r = 0.0;
  auto corners = [&](const CartesianGridSpec& c) {
    for (double x : {c.x_min, c.x_max})
      for (double y : {c.y_min, c.y_max}) r = std::max(r, std::hypot(x, y));
  };
  if (config.cartesian) corners(*config.cartesian);
  if (config.full) corners(config.full->plane);
  if (config.polar) r = std::max(r, config.polar->r_max);
  return r;
}

/// The hybrid p-rule of the accurate modes for every plan-based consumer of the run.
RadialQuadrature consumer_rule(const RunConfig& config, const PoseModel& model,
                               const AccuracyOptions& options) {
  const double support = std::max(model.support_radius, 1e-9);
  const double distance = std::max(consumer_distance(config, model), 2.0 * support);
  return hybrid_quadrature(options.p_max, support, distance - support, options.window);
}

/// The checks of the p-rule and band limit a resolution must pass (those that raising it can
/// fix): the band limits and the p-grid's cut-off and aliasing.
bool raisable(const ResolutionFinding& f) {
  return f.severity != FindingSeverity::note &&
         (f.check == FindingCheck::position_band || f.check == FindingCheck::orientation_band ||
          f.check == FindingCheck::p_max || f.check == FindingCheck::p_grid_aliasing);
}

}  // namespace

const char* to_string(FourierMode mode) {
  switch (mode) {
    case FourierMode::explicit_keys:
      return "explicit";
    case FourierMode::resolution:
      return "resolution";
    case FourierMode::p_max:
      return "p_max";
    case FourierMode::tolerance:
      return "tolerance";
  }
  return "?";
}

SE2SpectrumPlan FourierSetup::plan(int threads) const {
  SE2SpectrumPlan p(band_limit, quadrature);
  p.set_threads(threads);
  return p;
}

Provenance FourierSetup::describe() const {
  Provenance j{{"mode", to_string(mode)},
               {"decided_by", field},
               {"frame", to_string(frame)},
               {"band_limit", band_limit},
               {"p_grid", quadrature.parameters}};
  if (resolution) j["resolution"] = resolution->rationale;
  if (accurate) j["accurate_path"] = accurate->describe();
  return j;
}

double consumer_distance(const RunConfig& config, const PoseModel& model) {
  const double support = model.support_radius;
  double d = support + grid_radius(config);
  if (config.queries) {
    const auto& q = *config.queries;
    const double target = model.frame.inverse().act(q.target.translation()).norm();
    const double eps = q.eps.empty() ? 0.0 : *std::max_element(q.eps.begin(), q.eps.end());
    d = std::max({d, support + target + eps, 2.5 * support});
  }
  return d;
}

FourierSetup resolve_fourier(const RunConfig& config) {
  const FourierSpec& spec = config.fourier_spec;
  const FourierAccuracySpec& acc = spec.accuracy;
  FourierSetup s;
  s.frame = spec.frame;
  const bool tool_frame = s.frame == Frame::tool;
  s.model = tool_frame ? tool_frame_model(config.chain) : base_frame_model(config.chain);
  s.nonnegative = acc.nonnegative;
  s.band_limit = spec.band_limit;
  s.quadrature = spec.quadrature;
  if (acc.tolerance && !tool_frame) {
    s.mode = FourierMode::tolerance;
    s.field = "fourier.tolerance";
    return s;  // apply_error_control() decides
  }
  if (acc.p_max && !tool_frame) {
    s.mode = FourierMode::p_max;
    s.field = "fourier.p_max";
    AccuracyOptions o;
    o.band_limit = spec.band_limit;
    o.p_max = *acc.p_max;
    if (acc.window) o.window = *acc.window;
    o.boundary_correction = o.fold_correction = acc.singular_terms;
    o.clamp_support = acc.clamp_support;
    o.threads = config.threads;
    s.quadrature = consumer_rule(config, s.model, o);
    s.accurate = o;
    return s;
  }
  if (!spec.resolution_tolerance) return s;

  s.mode = FourierMode::resolution;
  s.field = "fourier.resolution";
  s.resolution = choose_resolution(config.chain, *spec.resolution_tolerance);
  s.band_limit = s.resolution->band_limit;
  s.quadrature = s.resolution->quadrature;
  return s;
}

FourierSetup raise_resolution(FourierSetup s, const RunConfig& config,
                              const std::map<std::string, GridDensity>& grids) {
  if (s.mode != FourierMode::resolution) return s;
  // choose_resolution()'s choice, raised until the assessment the run will make passes
  // (docs/config.md): band limit x 1.25 for a band finding, p_max x 1.25 (panels with it) for a
  // cut-off, panels x 1.25 for aliasing, each step within the resource limits.
  Resolution r = *s.resolution;
  const AssessmentOptions options = run_assessment_options(config, s, grids);
  Provenance steps = Provenance::array();
  constexpr int kMaxRaises = 12;
  for (int step = 0;; ++step) {
    s.band_limit = r.band_limit;
    s.quadrature = r.quadrature;
    const auto findings = assess_resolution(s.model, s.plan(config.threads), grids, options);
    std::vector<ResolutionFinding> open;
    for (const auto& f : findings)
      if (raisable(f)) open.push_back(f);
    steps.push_back({{"band_limit", r.band_limit},
                     {"p_grid", r.quadrature.parameters},
                     {"open_findings", open.size()}});
    if (open.empty()) break;
    bool band = false, cutoff = false, alias = false;
    for (const auto& f : open) {
      band |= f.check == FindingCheck::position_band || f.check == FindingCheck::orientation_band;
      cutoff |= f.check == FindingCheck::p_max;
      alias |= f.check == FindingCheck::p_grid_aliasing;
    }
    Resolution next = r;
    const double p_max = r.quadrature.pmax();
    int panels = r.quadrature.parameters.value("panels", 1);
    const int order = r.quadrature.parameters.value("order", kResolutionGaussOrder);
    if (band)
      next.band_limit = std::min(kMaxBandLimit, static_cast<int>(std::ceil(1.25 * r.band_limit)));
    double next_p = p_max;
    if (cutoff) next_p *= 1.25, panels = static_cast<int>(std::ceil(1.25 * panels));
    if (alias) panels = static_cast<int>(std::ceil(1.25 * panels));
    next.quadrature = RadialQuadrature::gauss_legendre(next_p, panels, order);
    // A band finding at kMaxBandLimit cannot be raised further.
    bool affordable = step < kMaxRaises && (!band || next.band_limit > r.band_limit);
    if (affordable) try {
        check_resources(estimate_run(config, &next), config);
      } catch (const ResourceLimit&) {
        affordable = false;
      }
    if (!affordable) {
      for (const auto& f : open)
        s.unreached.push_back(
            {"fourier.resolution", f.check, FindingSeverity::error,
             "fourier.resolution could not be raised far enough within the limits (" +
                 f.to_string() +
                 "); set fourier.band_limit and fourier.p_grid explicitly or "
                 "raise limits",
             f.value, f.limit});
      break;
    }
    r = std::move(next);
  }
  r.rationale["raised"] = steps;
  s.resolution = std::move(r);
  return s;
}

AssessmentOptions run_assessment_options(const RunConfig& config, const FourierSetup& setup,
                                         const std::map<std::string, GridDensity>& grids) {
  AssessmentOptions a;
  const bool accurate = setup.accurate.has_value() || setup.mode == FourierMode::tolerance;
  a.p_grid_checks = !accurate;
  if (setup.mode == FourierMode::tolerance)
    a.p_max = -1.0;  // error control has its estimate
  else if (setup.accurate)
    a.p_max = setup.accurate->p_max;
  if (setup.frame == Frame::base && !accurate && grids.count("cartesian")) {
    const auto& g = grids.at("cartesian");
    double r = 1e-9;
    const Axis &x = g.axes[0], &y = g.axes[1];
    for (double u : {x.value(0), x.value(x.count - 1)})
      for (double v : {y.value(0), y.value(y.count - 1)}) r = std::max(r, std::hypot(u, v));
    a.radial_table_radius = r;
  }
  if (config.queries)  // the HDR grid and the query points use a radial table about the model
    a.radial_table_radius = std::max(a.radial_table_radius, 1.5 * setup.model.support_radius);
  return a;
}

FourierSetup apply_error_control(FourierSetup s, const RunConfig& config) {
  if (s.mode == FourierMode::p_max)
    s.controlled_density = std::make_shared<const SE2AccuratePosition>(config.chain, *s.accurate);
  if (s.mode != FourierMode::tolerance) return s;
  ControlledPosition c = controlled_position(config.chain, *config.fourier_spec.accuracy.tolerance);
  s.control = c.resolution;
  s.controlled_density = std::move(c.density);
  s.controlled_exact = std::move(c.exact);
  AccuracyOptions o = s.control->options;
  o.threads = config.threads;
  s.band_limit = o.band_limit;
  s.quadrature = consumer_rule(config, s.model, o);
  s.accurate = o;
  return s;
}

}  // namespace kinerr
