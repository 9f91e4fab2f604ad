#include "kinerr/app/run.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "kinerr/app/fourier_setup.hpp"
#include "kinerr/app/io.hpp"
#include "kinerr/app/output_set.hpp"
#include "kinerr/app/plot.hpp"
#include "kinerr/app/provenance_json.hpp"
#include "kinerr/app/resources.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/gaussian.hpp"
#include "kinerr/se2/resolution.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"

namespace kinerr {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

GridDensity cartesian_from_spec(const CartesianGridSpec& spec, const std::string& unit) {
  GridDensity d;
  d.kind = GridKind::cartesian_xy;
  const double dx = (spec.x_max - spec.x_min) / static_cast<double>(spec.x_count);
  const double dy = (spec.y_max - spec.y_min) / static_cast<double>(spec.y_count);
  d.axes = {{"x", unit, spec.x_min + 0.5 * dx, dx, spec.x_count},
            {"y", unit, spec.y_min + 0.5 * dy, dy, spec.y_count}};
  d.allocate();
  return d;
}

const char* method_title(Method method) {
  switch (method) {
    case Method::fourier:
      return "Fourier (SE(2) convolution)";
    case Method::brute_force:
      return "Brute force";
    case Method::monte_carlo:
      return "Monte Carlo";
    case Method::exact:
      return "Exact";
    case Method::gaussian_first_order:
      return "Gaussian, first order";
    case Method::gaussian_second_order:
      return "Gaussian, second order";
  }
  return "?";
}

/// The tolerance mode's error estimate (fourier.tolerance), without its search log; null if none.
Provenance fourier_error_estimate(const RunResult& result) {
  if (!result.densities.contains(Method::fourier)) return nullptr;
  for (const auto& [grid, density] : result.densities.at(Method::fourier))
    if (density.parameters.contains("error_estimate")) {
      Provenance estimate = density.parameters["error_estimate"];
      estimate.erase("rationale");
      return estimate;
    }
  return nullptr;
}

/// Appends findings to the result; throws InvalidInput for an error, and for a warning when
/// fourier.unresolved is error.
void report_findings(RunResult& result, const std::vector<ResolutionFinding>& findings,
                     bool refuse_warnings) {
  for (const auto& f : findings) {
    if (f.check == FindingCheck::radial_table && f.severity == FindingSeverity::error)
      throw ResourceLimit(f.field + ": " + f.message);
    if (f.severity == FindingSeverity::error ||
        (refuse_warnings && f.severity == FindingSeverity::warning))
      throw InvalidInput(
          f.field, f.message + (f.severity == FindingSeverity::warning
                                    ? " (fourier.unresolved: error refuses unresolved results)"
                                    : ""));
    result.findings.push_back(f);
  }
}

/// The accurate path's position densities (modes p_max and tolerance) from the setup's density
/// or options; the tolerance estimate goes into each density's parameters.
Provenance error_estimate_json(const FourierSetup& setup) {
  if (!setup.control) return nullptr;
  const ControlledResolution& res = *setup.control;
  Provenance estimate{
      {"l1", res.error_estimate},
      {"tolerance", res.rationale["tolerance"]},
      {"reached", res.reached},
      {"method", res.method},
      {"meaning", "estimated int |p_fourier - p| dx dy over the plane (before any clipping)"},
      {"rationale", res.rationale}};
  if (!res.reason.empty()) estimate["reason"] = res.reason;
  return estimate;
}

/// What produced the accurate position densities: the Fourier accurate path, or error control's
/// exact route (a 2R/3R chain whose joint densities jump, se2/error_control).
Provenance accurate_route(const FourierSetup& setup) {
  if (setup.controlled_density) return setup.controlled_density->describe();
  return {{"route", "exact"}, {"canonical", setup.controlled_exact->canonical().describe()}};
}

void accurate_densities(const FourierSetup& setup, const std::map<std::string, GridDensity>& grids,
                        std::map<std::string, GridDensity>& out) {
  const std::shared_ptr<const SE2AccuratePosition>& density = setup.controlled_density;
  const Provenance estimate = error_estimate_json(setup);
  for (const char* name : {"cartesian", "polar"}) {
    const auto it = grids.find(name);
    if (it == grids.end()) continue;
    GridDensity d =
        density ? density->on_grid(it->second) : setup.controlled_exact->on_grid(it->second);
    if (!density) {
      d.method = "fourier";  // the Fourier method's output, by error control's exact route
      d.parameters["accuracy"] = accurate_route(setup);
    }
    if (!estimate.is_null()) d.parameters["error_estimate"] = estimate;
    if (setup.nonnegative) d = clip_and_renormalise(d);
    out[name] = std::move(d);
  }
}

Provenance accurate_summary(const FourierSetup& setup) {
  Provenance summary{{"accuracy", accurate_route(setup)}};
  if (setup.control) summary["error_estimate"] = error_estimate_json(setup);
  return summary;
}

}  // namespace

std::map<std::string, GridDensity> make_grids(const RunConfig& config) {
  const std::string& unit = config.chain.length_unit;
  std::map<std::string, GridDensity> grids;
  if (config.cartesian) grids["cartesian"] = cartesian_from_spec(*config.cartesian, unit);
  if (config.polar) {
    const auto& p = *config.polar;
    const double dr = p.r_max / static_cast<double>(p.r_count);
    grids["polar"] = make_polar_grid(0.5 * dr, dr, p.r_count, p.phi_count, unit);
  }
  if (config.orientation) {
    grids["orientation"] = make_orientation_grid(config.orientation->count);
    if (const auto& range = config.orientation->range) {  // a window [lo, hi] of the circle
      Axis& a = grids["orientation"].axes[0];
      a.step = (range->second - range->first) / static_cast<double>(a.count);
      a.start = range->first + 0.5 * a.step;
    }
  }
  if (config.full) {
    GridDensity plane = cartesian_from_spec(config.full->plane, unit);
    GridDensity full;
    full.kind = GridKind::cartesian_xytheta;
    const double dt = 2 * std::numbers::pi / static_cast<double>(config.full->theta_count);
    full.axes = {plane.axes[0],
                 plane.axes[1],
                 {"theta", "rad", -std::numbers::pi + 0.5 * dt, dt, config.full->theta_count}};
    full.allocate();
    grids["full"] = std::move(full);
  }
  return grids;
}

RunResult execute_run(const RunConfig& config) { return execute_run(config, ProgressCallback()); }

namespace {

using StageTracker = std::unique_ptr<ProgressTracker>;

/// The Fourier densities on `grids` from the setup (point values).
std::map<std::string, GridDensity> fourier_densities(
    const RunConfig& config, const FourierSetup& setup, const SE2SpectrumPlan& plan,
    const std::map<std::string, GridDensity>& grids) {
  std::map<std::string, GridDensity> out;
  const PoseModel& model = setup.model;
  const auto factors = factorize(config.chain);
  if (setup.frame == Frame::tool) model_densities(plan, model, grids, out);
  if (setup.frame == Frame::base && setup.accurate) {
    // fourier.tolerance / p_max: the accurate position path (se2/accuracy.hpp).
    accurate_densities(setup, grids, out);
  } else if (setup.frame == Frame::base && (grids.count("polar") || grids.count("cartesian"))) {
    const Eigen::MatrixXcd row = plan.position_row(factors);
    if (grids.count("polar"))
      out["polar"] = SE2PolarSynthesis(plan, grids.at("polar")).execute(row);
    if (grids.count("cartesian")) {
      const SE2PositionDensity density(plan, row,
                                       std::max(corner_radius(grids.at("cartesian"), false), 1e-9));
      out["cartesian"] = density.on_grid(grids.at("cartesian"));
      out["cartesian"].parameters["radial_interpolation"] = {
          {"order", SE2RadialTable::kInterpolationOrder},
          {"step_times_p_max", SE2RadialTable::kStepTimesPmax}};
    }
  }
  if (setup.frame == Frame::base && grids.count("orientation"))
    out["orientation"] =
        orientation_marginal(plan.orientation_coefficients(factors), grids.at("orientation"));
  if (setup.frame == Frame::base && grids.count("full"))
    out["full"] = full_density(plan, plan.full_spectrum(factors), grids.at("full"));
  if (setup.nonnegative && !setup.accurate)
    for (const char* name : {"cartesian", "polar"})
      if (out.count(name)) out[name] = clip_and_renormalise(out[name]);
  return out;
}

/// Cell averages of a density on `grid` from point values on refined grids: each cell split into
/// s^d sub-cells (s = 2 and 4 per axis), the measure-weighted mean of their midpoint values,
/// Richardson-extrapolated (4 A_4 - A_2) / 3 to cancel the h^2 term of the midpoint rule
/// (docs/conventions.md, "Cell averages").
template <class Evaluate>
GridDensity cell_averages(const GridDensity& grid, Evaluate&& evaluate) {
  auto averaged = [&](std::size_t s) {
    GridDensity fine = grid;
    for (Axis& a : fine.axes) {
      a.start -= 0.5 * a.step * (1.0 - 1.0 / static_cast<double>(s));
      a.step /= static_cast<double>(s);
      a.count *= s;
    }
    fine.allocate();
    const GridDensity values = evaluate(fine);
    GridDensity coarse = grid;
    coarse.allocate();
    std::vector<double> measure(coarse.values.size(), 0.0);
    const std::size_t d = grid.axes.size();
    std::vector<std::size_t> idx(d);
    for (std::size_t i = 0; i < values.values.size(); ++i) {
      std::size_t rest = i, flat = 0;
      for (std::size_t k = d; k-- > 0;) {  // row-major, last axis fastest
        idx[k] = rest % fine.axes[k].count / s;
        rest /= fine.axes[k].count;
      }
      for (std::size_t k = 0; k < d; ++k) flat = flat * grid.axes[k].count + idx[k];
      const double m = values.cell_measure(i);
      coarse.values[flat] += values.values[i] * m;
      measure[flat] += m;
    }
    for (std::size_t i = 0; i < coarse.values.size(); ++i)
      coarse.values[i] = measure[i] > 0.0 ? coarse.values[i] / measure[i] : 0.0;
    return coarse;
  };
  const GridDensity a2 = averaged(2), a4 = averaged(4);
  GridDensity out = a4;
  for (std::size_t i = 0; i < out.values.size(); ++i)
    out.values[i] = (4.0 * a4.values[i] - a2.values[i]) / 3.0;
  out.sampling = "cell averages (Richardson-extrapolated midpoint sub-cells, 2 and 4 per axis)";
  return out;
}

/// Fills the Fourier densities of `result` on every grid and answers the queries, all from `setup`.
void fourier_stage(const RunConfig& config, const FourierSetup& setup,
                   const std::map<std::string, GridDensity>& grids, double resolve_seconds,
                   RunResult& result, const ProgressCallback& progress) {
  const StageTracker stage_progress = std::make_unique<ProgressTracker>(progress, "fourier", 1);
  const auto start = Clock::now() - std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(resolve_seconds));
  const bool refuse = config.fourier_spec.unresolved_error;
  report_findings(result, setup.unreached, refuse);
  const SE2SpectrumPlan plan = setup.plan(config.threads);
  const PoseModel& model = setup.model;
  const auto factors = factorize(config.chain);
  Provenance parameters{{"band_limit", plan.band_limit()},
                        {"p_grid", plan.quadrature().parameters},
                        {"fourier_setup", setup.describe()},
                        {"chain", config.chain.describe()}};
  if (setup.resolution) parameters["resolution"] = setup.resolution->rationale;
  std::map<std::string, GridDensity> out;  // by grid name, as the se2 assessments take them
  // Can this resolution resolve the density on these grids? Decided before computing, so that
  // fourier.unresolved: error refuses early (se2/diagnostics.hpp).
  const AssessmentOptions assessment = run_assessment_options(config, setup, grids);
  report_findings(result, assess_resolution(model, plan, grids, assessment), refuse);
  for (auto& [name, density] : fourier_densities(config, setup, plan, grids))
    out[name] = std::move(density);
  parameters["accuracy_path"] = setup.accurate ? "accurate" : "plain";
  if (setup.accurate) parameters["accuracy"] = accurate_summary(setup);
  // Cell averages: for the grids that ask for them (grids.NAME.values) and for the cross-check
  // against Monte Carlo's histograms, which are cell averages too.
  for (const auto& [name, grid] : grids) {
    if (name == "full" || !out.count(name)) continue;
    const bool wanted = config.cell_average_grids.count(name) > 0;
    if (!wanted && !config.monte_carlo) continue;
    const std::string& averaged_name = name;  // clang 14 cannot capture a structured binding
    GridDensity averaged = cell_averages(grid, [&](const GridDensity& fine) {
      return fourier_densities(config, setup, plan, {{averaged_name, fine}}).at(averaged_name);
    });
    averaged.parameters = out[name].parameters;
    if (wanted) out[name] = averaged;
    result.fourier_cell_averages[grid_name(name)] = std::move(averaged);
  }
  if (setup.control && !setup.control->reached)
    report_findings(result,
                    {{"fourier.tolerance", FindingCheck::error_estimate, FindingSeverity::warning,
                      "the error estimate " + std::to_string(setup.control->error_estimate) +
                          " does not reach the tolerance",
                      setup.control->error_estimate, *config.fourier_spec.accuracy.tolerance}},
                    refuse);
  std::map<std::string, bool> expect_unit_mass;  // grids the assessment found to hold the support
  for (const auto& [name, density] : out) {
    expect_unit_mass[name] = true;
    for (const auto& f : result.findings)
      if (f.field == "grids." + name && f.check == FindingCheck::grid_extent)
        expect_unit_mass[name] = false;
  }
  report_findings(result, assess_densities(out, expect_unit_mass, assessment), refuse);
  if (!result.findings.empty()) {
    parameters["warnings"] = Provenance::array();
    for (const auto& f : result.findings) parameters["warnings"].push_back(f.describe());
  }
  auto& fourier = result.densities.by_method[Method::fourier];
  for (auto& [name, density] : out) {
    density.parameters.update(parameters);
    fourier[grid_name(name)] = std::move(density);
  }
  result.seconds["fourier"] = seconds_since(start);
  stage_progress->finish();
  if (config.queries) {
    const auto queries_start = Clock::now();
    result.queries = answer_queries(plan, model, *config.queries);
    for (const std::string& w : result.queries->warnings)
      report_findings(result,
                      {{"queries", FindingCheck::queries, FindingSeverity::warning, w, 0.0, 0.0}},
                      refuse);
    result.seconds["fourier_queries"] = seconds_since(queries_start);
  }
}

/// A sampling method's densities on every grid.
template <class Fill>
void sampler_stage(Method method, const RunConfig& config,
                   const std::map<std::string, GridDensity>& grids, RunResult& result,
                   Fill&& fill) {
  const auto start = Clock::now();
  std::vector<std::string> names;
  std::vector<GridDensity> targets;
  for (const auto& [name, grid] : grids) {
    names.push_back(name);
    targets.push_back(grid);
  }
  fill(std::span<GridDensity>(targets));
  const Provenance chain_json = config.chain.describe();
  for (std::size_t i = 0; i < names.size(); ++i) {
    targets[i].parameters["chain"] = chain_json;
    result.densities(method, grid_name(names[i])) = std::move(targets[i]);
  }
  result.seconds[to_string(method)] = seconds_since(start);
}

void exact_stage(const RunConfig& config, const std::map<std::string, GridDensity>& grids,
                 RunResult& result, const ProgressCallback& progress) {
  const StageTracker stage_progress = std::make_unique<ProgressTracker>(progress, "exact", 1);
  const auto start = Clock::now();
  ExactOptions options;
  options.threads = config.threads;
  const SE2ExactDensity exact(config.chain, options);
  for (const auto& [name, grid] : grids) {
    if (name == "full" && !exact.has_full_density()) continue;
    GridDensity d = exact.on_grid(grid);
    d.parameters["chain"] = config.chain.describe();
    result.densities(Method::exact, grid_name(name)) = std::move(d);
  }
  result.seconds["exact"] = seconds_since(start);
  stage_progress->finish();
}

void gaussian_stage(GaussianOrder order, const RunConfig& config,
                    const std::map<std::string, GridDensity>& grids, RunResult& result,
                    const ProgressCallback& progress) {
  const Method kind =
      order == GaussianOrder::first ? Method::gaussian_first_order : Method::gaussian_second_order;
  const std::string method = to_string(kind);
  const StageTracker stage_progress = std::make_unique<ProgressTracker>(progress, method, 1);
  const auto start = Clock::now();
  const SE2Gaussian gaussian = propagate_gaussian(factorize(config.chain), order);
  for (const auto& [name, grid] : grids) {
    GridDensity d = gaussian_density(gaussian, grid, config.threads);
    d.method = method;
    d.parameters["order"] = to_string(order);
    d.parameters["chain"] = config.chain.describe();
    result.densities(kind, grid_name(name)) = std::move(d);
  }
  result.seconds[method] = seconds_since(start);
  stage_progress->finish();
}

/// Fourier against Monte Carlo: the disagreements become error-severity findings.
void cross_check_stage(const RunConfig& config, RunResult& result) {
  const auto& mc = result.densities.by_method[Method::monte_carlo];
  const bool queries = result.queries && result.query_monte_carlo;
  result.cross_check =
      cross_check(result.fourier_cell_averages, mc, config.monte_carlo->samples,
                  queries ? &*config.queries : nullptr, queries ? &*result.queries : nullptr,
                  queries ? &*result.query_monte_carlo : nullptr);
  for (const auto& f : result.cross_check->findings()) result.findings.push_back(f);
}

}  // namespace

bool RunResult::refused() const {
  return cross_check && !cross_check->agrees() && config.fourier_spec.unresolved_error;
}

RunResult execute_run(const RunConfig& config, const ProgressCallback& progress) {
  validate_run_config(config);  // configurations built in code meet the file's rules too
  RunResult result;
  result.config = config;
  // The Fourier resolution is decided once (app/fourier_setup.hpp); the estimate reads it, and
  // the run is refused before anything large is allocated (docs/resources.md).
  const auto resolve_start = Clock::now();
  std::optional<FourierSetup> setup;
  if (config.fourier) setup = resolve_fourier(config);
  check_resources(estimate_run(config, setup && setup->resolution ? &*setup->resolution : nullptr),
                  config);
  const auto grids = make_grids(config);
  if (setup) setup = raise_resolution(std::move(*setup), config, grids);
  if (setup) setup = apply_error_control(std::move(*setup), config);
  const double resolve_seconds = seconds_since(resolve_start);

  if (setup) fourier_stage(config, *setup, grids, resolve_seconds, result, progress);
  if (config.exact) exact_stage(config, grids, result, progress);
  if (config.brute_force) {
    BruteForceOptions options = *config.brute_force;
    options.progress = progress;
    const auto factors = factorize(config.chain);
    sampler_stage(Method::brute_force, config, grids, result,
                  [&](std::span<GridDensity> g) { brute_force(factors, g, options); });
  }
  if (config.monte_carlo) {
    MonteCarloOptions options = *config.monte_carlo;
    options.progress = progress;
    sampler_stage(Method::monte_carlo, config, grids, result,
                  [&](std::span<GridDensity> g) { monte_carlo(config.chain, g, options); });
  }
  if (result.queries && config.monte_carlo) {
    const StageTracker stage_progress =
        std::make_unique<ProgressTracker>(progress, "monte_carlo_queries", 1);
    const auto start = Clock::now();
    result.query_monte_carlo = monte_carlo_queries(factorize(config.chain), *config.queries,
                                                   *result.queries, *config.monte_carlo);
    result.seconds["monte_carlo_queries"] = seconds_since(start);
    stage_progress->finish();
  }
  if (config.gaussian_first_order)
    gaussian_stage(GaussianOrder::first, config, grids, result, progress);
  if (config.gaussian_second_order)
    gaussian_stage(GaussianOrder::second, config, grids, result, progress);
  if (setup && config.monte_carlo) cross_check_stage(config, result);
  return result;
}

nlohmann::json compare_methods(const RunResult& result) {
  nlohmann::json report = nlohmann::json::object();
  std::map<std::string, std::map<std::string, const GridDensity*>> by_grid;
  for (const auto& [method, grids] : result.densities)
    for (const auto& [grid, density] : grids)
      by_grid[to_string(grid)][to_string(method)] = &density;
  for (const auto& [grid, methods] : by_grid) {
    nlohmann::json entry;
    for (const auto& [method, density] : methods)
      entry["methods"][method] = {{"total_mass", total_mass(*density)},
                                  {"most_negative", most_negative(*density)}};
    for (auto a = methods.begin(); a != methods.end(); ++a)
      for (auto b = std::next(a); b != methods.end(); ++b)
        entry["distances"].push_back({{"a", a->first},
                                      {"b", b->first},
                                      {"l1", l1_distance(*a->second, *b->second)},
                                      {"linf", linf_distance(*a->second, *b->second)}});
    report[grid] = entry;
  }
  return report;
}

std::string format_summary(const RunResult& result) {
  const nlohmann::json cmp = compare_methods(result);
  std::ostringstream out;
  out << std::setprecision(4);
  out << "run '" << result.config.name << "': " << result.config.chain.links.size() << " links\n";
  for (const auto& [method, seconds] : result.seconds)
    out << "  " << std::left << std::setw(22) << method << " time " << std::fixed
        << std::setprecision(1) << seconds * 1e3 << " ms\n"
        << std::defaultfloat << std::setprecision(4);
  if (const Provenance estimate = fourier_error_estimate(result); !estimate.is_null())
    out << "  fourier L1 error estimate (plane) " << estimate["l1"].get<double>()
        << " for tolerance " << estimate["tolerance"].get<double>()
        << (estimate["reached"].get<bool>() ? "" : " (NOT reached)") << "\n";
  for (const auto& f : result.findings)
    out << "  " << to_string(f.severity) << ": " << f.to_string() << "\n";
  for (const auto& [grid, entry] : cmp.items()) {
    out << "  grid " << grid << ":\n";
    for (const auto& [method, stats] : entry["methods"].items())
      out << "    " << std::left << std::setw(22) << method << " mass "
          << stats["total_mass"].get<double>() << "  most negative "
          << stats["most_negative"].get<double>() << "\n";
    if (entry.contains("distances"))
      for (const auto& d : entry["distances"])
        out << "    L1(" << d["a"].get<std::string>() << ", " << d["b"].get<std::string>()
            << ") = " << d["l1"].get<double>() << "\n";
  }
  if (result.cross_check) {
    std::size_t disagreeing = 0;
    for (const auto& c : result.cross_check->checks) disagreeing += c.agrees ? 0 : 1;
    out << "  cross-check against Monte Carlo: " << result.cross_check->checks.size()
        << " comparisons (|z| limit " << result.cross_check->z_limit << ", L1 limit "
        << kNoiseFloorFactor << " x noise floor), "
        << (disagreeing ? std::to_string(disagreeing) + " DISAGREE" : std::string("all agree"))
        << "\n";
  }
  if (result.queries)
    out << format_queries(*result.config.queries, *result.queries,
                          result.query_monte_carlo ? &*result.query_monte_carlo : nullptr,
                          {result.config.chain.length_unit, result.config.angle_unit});
  return out.str();
}

std::vector<std::string> write_run_outputs(const RunResult& result,
                                           const std::filesystem::path& directory) {
  const RunConfig& config = result.config;
  const std::string stem = config.name;
  OutputSet set(directory, stem);  // app/output_set.hpp: the manifest, written last, marks it whole
  if (config.outputs.npy)
    for (const auto& [method, grids] : result.densities)
      for (const auto& [grid, density] : grids) {
        const std::string file = stem + "-" + to_string(method) + "-" + to_string(grid);
        write_density(directory / file, density,
                      {{"run", config.name}, {"grid_name", to_string(grid)}});
        set.add(file + ".npy");
        set.add(file + ".json");
      }
  if (config.outputs.png) {
    DensityFigure figure;
    figure.title = config.name + ": end-effector position density";
    figure.length_unit = config.chain.length_unit;
    figure.colorbar_label = "p(x, y) [1/" + config.chain.length_unit + "^2]";
    const SE2 base = config.chain.base;
    figure.circles.push_back(
        {base.x(), base.y(), config.chain.reach(),
         "workspace r = " + std::to_string(config.chain.reach()).substr(0, 5)});
    for (const Method method :
         {Method::exact, Method::fourier, Method::brute_force, Method::monte_carlo,
          Method::gaussian_first_order, Method::gaussian_second_order})
      if (const GridDensity* d = result.densities.find(
              method, config.cartesian ? GridName::cartesian : GridName::polar))
        figure.panels.push_back({d, method_title(method)});
    if (result.queries)  // the highest-density regions' contours and the nominal arm
      for (const auto& h : result.queries->hdr) {
        std::ostringstream label;
        label << h.probability * 100 << " %";
        figure.contours.push_back({h.level, label.str()});
      }
    figure.polylines.push_back({nominal_arm(config.chain), true, "nominal arm"});
    if (!figure.panels.empty()) {
      write_density_figure(directory / (stem + "-position.png"), figure);
      set.add(stem + "-position.png");
    }
    std::vector<OrientationCurve> curves;
    for (const auto& [method, grids] : result.densities)
      if (auto g = grids.find(GridName::orientation); g != grids.end())
        curves.push_back({&g->second, method_title(method)});
    if (!curves.empty()) {
      write_orientation_figure(directory / (stem + "-orientation.png"),
                               config.name + ": orientation density", curves);
      set.add(stem + "-orientation.png");
    }
  }
  if (config.outputs.report) {
    nlohmann::json report{{"run", config.name},
                          {"chain", provenance_to_json(config.chain.describe())},
                          {"seconds", result.seconds},
                          {"comparison", compare_methods(result)}};
    if (const Provenance estimate = fourier_error_estimate(result); !estimate.is_null())
      report["fourier_error_estimate"] = provenance_to_json(estimate);
    if (result.cross_check) report["cross_check"] = result.cross_check->to_json();
    report["warnings"] = nlohmann::json::array();
    for (const auto& f : result.findings)
      report["warnings"].push_back(provenance_to_json(f.describe()));
    if (result.queries)
      report["queries"] = provenance_to_json(
          describe_queries(*config.queries, *result.queries,
                           result.query_monte_carlo ? &*result.query_monte_carlo : nullptr,
                           {config.chain.length_unit, config.angle_unit}));
    write_file_atomically(directory / (stem + "-report.json"), report.dump(2) + "\n");
    set.add(stem + "-report.json");
  }
  std::vector<std::string> files = set.files();
  files.push_back(set.publish());
  return files;
}

RunConfig paper_run_config(double sigma2) {
  RunConfig config;
  std::ostringstream name;
  name << "paper-sigma2-" << sigma2;
  config.name = name.str();
  config.source = "built-in paper configuration";
  config.chain = paper_chain(sigma2, 3);
  config.fourier_spec.band_limit = 10;
  config.fourier_spec.quadrature = RadialQuadrature::paper_uniform(0.2, 300);
  config.brute_force = BruteForceOptions{};
  config.brute_force->samples_per_factor = 60;
  MonteCarloOptions mc;
  mc.samples = 10'000'000;
  mc.seed = 1;
  config.monte_carlo = mc;
  config.cartesian = CartesianGridSpec{-3.2, 3.2, -3.2, 3.2, 160, 160};
  config.polar = PolarGridSpec{3.2, 200, 360};
  config.orientation = OrientationGridSpec{180, std::nullopt};
  return config;
}

}  // namespace kinerr
