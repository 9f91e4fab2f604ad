// `kinerr run` for spatial arms: Monte Carlo queries with standard errors beside the Gaussian
// orders and the exact SO(3) angle-error law (docs/config.md, "Spatial arms").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <mutex>
#include <numbers>
#include <sstream>

#include "kinerr/app/io.hpp"
#include "kinerr/app/plot.hpp"
#include "kinerr/app/plot_spatial.hpp"
#include "kinerr/app/spatial.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/so3/marginals.hpp"
#include "kinerr/so3/spectrum.hpp"

namespace kinerr {

namespace {

/// Samples kept for the position picture and its projections.
constexpr std::size_t kPictureSamples = 20000;
constexpr std::size_t kProjectionCells = 120;

SE3BallQuery ball(const SpatialQuery& q, const Eigen::Vector3d& nominal_point) {
  SE3BallQuery b;
  b.centre = q.centre.value_or(nominal_point);
  b.radius = q.eps;
  if (q.delta) b.max_angle = *q.delta;
  return b;
}

/// An angle-only query: every position inside the ball.
SE3BallQuery angle_only(double delta) {
  SE3BallQuery b;
  b.radius = std::numeric_limits<double>::max();
  b.max_angle = delta;
  return b;
}

nlohmann::json answer_json(const SE3QueryAnswer& a) {
  return {{"probability", a.probability}, {"standard_error", a.standard_error}};
}

/// The nominal joint origins: base, the frame of each joint's axis, the tool point.
std::vector<Eigen::Vector3d> nominal_points(const SE3Chain& chain) {
  std::vector<Eigen::Vector3d> points{chain.base.translation()};
  SE3 t = chain.base;
  for (const auto& j : chain.joints) {
    points.push_back((t * j.before).translation());
    t = t * j.transform(j.offset + j.q);
  }
  t = t * chain.tool;
  points.push_back(t.translation());
  return points;
}

}  // namespace

SpatialRunResult execute_spatial_run(const SpatialRunConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  SpatialRunResult result;
  result.config = config;
  const SE3Chain& chain = config.chain;
  result.summary = monte_carlo_summary(chain, config.monte_carlo);
  const SE3 nominal = chain.nominal();
  result.nominal_joints = nominal_points(chain);

  const auto& pd = config.position_density;
  {
    // The box: 5 standard deviations of each coordinate about the mean, unless given; an axis
    // without spread gets a width from the others (or 1e-9 of the arm's reach) to stay valid.
    const Eigen::Vector3d sd =
        result.summary.position_covariance.diagonal().cwiseMax(0).cwiseSqrt();
    const double floor = std::max(1e-3 * sd.maxCoeff(), 1e-9 * (nominal.translation().norm() + 1));
    SE3PositionDensityOptions o;
    o.grid = SE3PositionGrid::centred(result.summary.position_mean,
                                      pd.half_width.value_or((5.0 * sd).cwiseMax(floor)), pd.cells);
    o.centre = nominal.translation();
    o.radius_probabilities = pd.radii;
    o.region_probabilities = pd.regions;
    result.position = position_density(chain, o, config.monte_carlo);
  }
  const SE3PositionGrid& grid = result.position.grid;
  // The joints' error moments once for all orders.
  const std::vector<SE3Gaussian> factors =
      config.gaussian_orders.empty() ? std::vector<SE3Gaussian>{} : gaussian_factors(chain);
  for (const auto order : config.gaussian_orders) {
    result.gaussians.push_back(propagate_gaussian(factors, order));
    SE3SamplingOptions g = config.monte_carlo;
    g.samples = std::min<std::size_t>(g.samples, 1'000'000);
    result.gaussian_positions.push_back(
        gaussian_position(result.gaussians.back(), nominal.translation(), pd.radii, g, &grid));
  }

  std::vector<SE3BallQuery> balls, angles;
  for (const auto& q : config.queries) {
    balls.push_back(ball(q, nominal.translation()));
    if (q.delta) angles.push_back(angle_only(*q.delta));
  }
  const auto mc = ball_probabilities(chain, balls, config.monte_carlo);
  const auto mc_angle = ball_probabilities(chain, angles, config.monte_carlo);
  std::vector<std::vector<SE3QueryAnswer>> gauss;
  for (const auto& g : result.gaussians)
    gauss.push_back(ball_probabilities(g, nominal, balls, config.monte_carlo));

  std::optional<SO3HarmonicPlan> plan;
  std::optional<SO3Spectrum> spectrum;
  if (config.so3_band_limit) {
    plan.emplace(*config.so3_band_limit);
    spectrum.emplace(
        relative_error_spectrum(*plan, orientation_factors(chain), config.monte_carlo.threads));
  }
  for (std::size_t k = 0, a = 0; k < config.queries.size(); ++k) {
    SpatialAnswer answer;
    answer.query = config.queries[k];
    answer.monte_carlo = mc[k];
    for (const auto& g : gauss) answer.gaussian.push_back(g[k]);
    if (answer.query.delta) {
      answer.monte_carlo_angle = mc_angle[a++];
      if (spectrum) answer.so3_angle = probability_angle_below(*spectrum, *answer.query.delta);
    }
    result.answers.push_back(answer);
  }

  // Angle-error density on [0, angle_max]: default four RMS angles of the sample (xi's phi part).
  const double rms =
      std::sqrt(std::max(0.0, result.summary.xi_covariance.bottomRightCorner<3, 3>().trace()) +
                result.summary.xi_mean.tail<3>().squaredNorm());
  result.angle_max =
      config.angle_max.value_or(std::min(std::numbers::pi, std::max(4.0 * rms, 1e-6)));
  const std::size_t bins = config.angle_bins;
  const double step = result.angle_max / static_cast<double>(bins);
  std::vector<std::uint64_t> counts(bins, 0);
  const int nl = result.axis_longitude_bins, nz = result.axis_z_bins;
  std::vector<std::uint64_t> axis_counts(static_cast<std::size_t>(nl * nz), 0);
  result.position_samples.resize(std::min(kPictureSamples, config.monte_carlo.samples));
  std::mutex mutex;
  const Eigen::Matrix3d rn = nominal.rotation();
  SE3SamplingOptions pass = config.monte_carlo;
  pass.replicate = 0;
  SE3SamplingPlan sampler(chain);
  sampler.sample(pass, [&](const SE3PoseBlock& b) {
    std::vector<std::uint64_t> local(bins, 0), local_axis(axis_counts.size(), 0);
    for (std::size_t i = 0; i < b.count; ++i) {
      // The axis of E = R_nom^T R (so3_log; an exact identity has no axis and is skipped).
      const Eigen::Vector3d phi = so3_log(rn.transpose() * b.pose(i).rotation());
      if (phi.norm() > 0.0) {
        const Eigen::Vector3d a = phi.normalized();
        const double lon = std::atan2(a.y(), a.x());
        const int ip = std::clamp(
            static_cast<int>((lon + std::numbers::pi) / (2 * std::numbers::pi) * nl), 0, nl - 1);
        const int iz = std::clamp(static_cast<int>((a.z() + 1.0) / 2.0 * nz), 0, nz - 1);
        ++local_axis[static_cast<std::size_t>(iz * nl + ip)];
      }
      double tr = 0.0;  // trace(R R_nom^T)
      for (int e = 0; e < 9; ++e) tr += b.r[e][i] * rn(e / 3, e % 3);
      const double omega = std::acos(std::clamp((tr - 1.0) / 2.0, -1.0, 1.0));
      const auto bin = static_cast<std::size_t>(omega / step);
      if (bin < bins) ++local[bin];
      if (b.first + i < result.position_samples.size())
        result.position_samples[b.first + i] = {b.t[0][i], b.t[1][i], b.t[2][i]};
    }
    const std::lock_guard lock(mutex);  // integer sums: the order does not matter
    for (std::size_t j = 0; j < bins; ++j) counts[j] += local[j];
    for (std::size_t j = 0; j < axis_counts.size(); ++j) axis_counts[j] += local_axis[j];
  });
  for (const auto c : axis_counts)
    result.axis_density_mc.push_back(static_cast<double>(c) / static_cast<double>(pass.samples) *
                                     nl * nz);
  if (spectrum && config.so3_axis_map)
    result.axis_density_so3 =
        axis_density(*plan, *spectrum, EqualAreaMap{nl, nz}, 0, config.monte_carlo.threads).values;
  const auto n = static_cast<double>(pass.samples);
  for (std::size_t j = 0; j < bins; ++j) {
    const double p = static_cast<double>(counts[j]) / n;
    result.angle_density_mc.push_back(p / step);
    result.angle_density_mc_se.push_back(std::sqrt(p * (1.0 - p) / n) / step);
    if (spectrum)
      result.angle_density_so3.push_back(
          (probability_angle_below(*spectrum, static_cast<double>(j + 1) * step) -
           probability_angle_below(*spectrum, static_cast<double>(j) * step)) /
          step);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

nlohmann::json spatial_report(const SpatialRunResult& r) {
  const auto& c = r.config;
  nlohmann::json report;
  report["name"] = c.name;
  report["group"] = "SE(3)";
  report["chain"] = c.description;
  report["joints"] = c.chain.joints.size();
  report["units"] = {{"length", c.length_unit}, {"angle", "rad"}};
  report["monte_carlo"] = {
      {"samples", r.summary.samples},
      {"seed", c.monte_carlo.seed},
      {"points",
       c.monte_carlo.points == SE3SamplingOptions::Points::sobol ? "sobol" : "pseudo_random"}};
  const auto& s = r.summary;
  auto vec = [](const auto& v) {
    std::vector<double> out(v.data(), v.data() + v.size());
    return out;
  };
  report["nominal_position"] = vec(s.nominal.translation());
  report["position_mean"] = vec(s.position_mean);
  report["position_mean_se"] = vec(s.position_mean_se);
  report["position_covariance"] = vec(s.position_covariance);
  report["xi_mean"] = vec(s.xi_mean);
  report["xi_covariance"] = vec(s.xi_covariance);
  report["xi_covariance_se"] = vec(s.xi_covariance_se);
  report["xi_mean_se"] = vec(s.xi_mean_se);
  report["position_covariance_se"] = vec(s.position_covariance_se);
  for (std::size_t g = 0; g < r.gaussians.size(); ++g) {
    const auto& gp = r.gaussian_positions[g];
    nlohmann::json radii = nlohmann::json::array();
    for (std::size_t k = 0; k < gp.radii.size(); ++k)
      radii.push_back({{"probability", gp.radius_probabilities[k]},
                       {"radius", gp.radii[k]},
                       {"standard_error", gp.radii_se[k]}});
    report["gaussian"][to_string(c.gaussian_orders[g])] = {
        {"xi_mean", vec(se3_log(r.gaussians[g].mean * s.nominal.inverse()))},
        {"xi_covariance", vec(r.gaussians[g].covariance)},
        {"position_mean", vec(gp.mean)},
        {"position_covariance", vec(gp.covariance)},
        {"radii", radii}};
  }
  {
    const auto& p = r.position;
    nlohmann::json radii = nlohmann::json::array(), regions = nlohmann::json::array();
    for (const auto& x : p.radii)
      radii.push_back({{"probability", x.probability},
                       {"radius", x.radius},
                       {"standard_error", x.standard_error}});
    for (const auto& x : p.regions)
      regions.push_back({{"probability", x.probability},
                         {"volume", x.volume},
                         {"volume_se", x.volume_se},
                         {"level", x.level},
                         {"level_se", x.level_se},
                         {"level_count", x.level_count}});
    report["position_density"] = {{"lower", vec(p.grid.lower)},
                                  {"step", vec(p.grid.step)},
                                  {"cells", p.grid.cells},
                                  {"samples", p.samples},
                                  {"mass_outside", p.mass_outside},
                                  {"radii_centre", vec(s.nominal.translation())},
                                  {"radii", radii},
                                  {"regions", regions}};
  }
  for (const auto& a : r.answers) {
    nlohmann::json q{{"eps", a.query.eps}, {"monte_carlo", answer_json(a.monte_carlo)}};
    if (a.query.delta) q["delta"] = *a.query.delta;
    if (a.query.centre) q["centre"] = vec(*a.query.centre);
    for (std::size_t g = 0; g < a.gaussian.size(); ++g)
      q["gaussian"][to_string(c.gaussian_orders[g])] = answer_json(a.gaussian[g]);
    if (a.monte_carlo_angle)
      q["angle_below_delta"]["monte_carlo"] = answer_json(*a.monte_carlo_angle);
    if (a.so3_angle) q["angle_below_delta"]["so3"] = *a.so3_angle;
    report["queries"].push_back(q);
  }
  if (c.so3_band_limit) report["so3"] = {{"band_limit", *c.so3_band_limit}};
  report["angle_density"] = {{"max", r.angle_max}, {"bins", c.angle_bins}};
  report["seconds"] = r.seconds;
  return report;
}

std::string format_spatial_summary(const SpatialRunResult& r) {
  std::ostringstream out;
  out << std::setprecision(5);
  out << r.config.name << ": " << r.config.description << ", " << r.config.chain.joints.size()
      << " joints, " << r.summary.samples << " Monte Carlo samples, " << std::fixed
      << std::setprecision(2) << r.seconds << " s\n"
      << std::defaultfloat << std::setprecision(5);
  for (const auto& x : r.position.radii) {
    out << "radius holding " << x.probability << ": MC " << x.radius << " +- " << x.standard_error;
    for (std::size_t g = 0; g < r.gaussian_positions.size(); ++g)
      out << ", gaussian " << to_string(r.config.gaussian_orders[g]) << " "
          << r.gaussian_positions[g].radii[&x - r.position.radii.data()];
    out << " " << r.config.length_unit << "\n";
  }
  for (const auto& x : r.position.regions)
    out << "highest-density region holding " << x.probability << ": volume " << x.volume << " +- "
        << x.volume_se << " " << r.config.length_unit << "^3, level " << x.level << " +- "
        << x.level_se << " (" << std::lround(x.level_count) << " samples per cell at the level)\n";
  for (const auto& a : r.answers) {
    out << "P(|x - x0| < " << a.query.eps << " " << r.config.length_unit;
    if (a.query.delta) out << ", angle < " << *a.query.delta * 180.0 / std::numbers::pi << " deg";
    out << "): MC " << a.monte_carlo.probability << " +- " << a.monte_carlo.standard_error;
    for (std::size_t g = 0; g < a.gaussian.size(); ++g)
      out << ", gaussian " << to_string(r.config.gaussian_orders[g]) << " "
          << a.gaussian[g].probability;
    out << "\n";
    if (a.monte_carlo_angle) {
      out << "  P(angle < " << *a.query.delta * 180.0 / std::numbers::pi << " deg): MC "
          << a.monte_carlo_angle->probability << " +- " << a.monte_carlo_angle->standard_error;
      if (a.so3_angle) out << ", SO(3) " << *a.so3_angle;
      out << "\n";
    }
  }
  return out.str();
}

namespace {

GridDensity angle_grid(const SpatialRunResult& r, const std::vector<double>& values,
                       const std::string& method) {
  GridDensity d;
  d.kind = GridKind::orientation;
  const double step = r.angle_max / static_cast<double>(r.config.angle_bins);
  d.axes = {Axis{"omega", "rad", step / 2, step, r.config.angle_bins}};
  d.values = values;
  d.method = method;
  d.sampling = "cell averages";
  return d;
}

/// Histogram of the kept position samples projected on axes (i, j), over the box of the samples
/// and the nominal arm.
GridDensity projection(const SpatialRunResult& r, int i, int j, const char* ni, const char* nj) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  auto extend = [&](const Eigen::Vector3d& p) {
    lo[0] = std::min(lo[0], p[i]), hi[0] = std::max(hi[0], p[i]);
    lo[1] = std::min(lo[1], p[j]), hi[1] = std::max(hi[1], p[j]);
  };
  for (const auto& p : r.position_samples) extend(p);
  for (const auto& p : r.nominal_joints) extend(p);
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-9}) * 1.05;
  GridDensity d;
  d.kind = GridKind::cartesian_xy;
  const double step = span / kProjectionCells;
  const double c0 = (lo[0] + hi[0]) / 2 - span / 2, c1 = (lo[1] + hi[1]) / 2 - span / 2;
  d.axes = {Axis{ni, r.config.length_unit, c0 + step / 2, step, kProjectionCells},
            Axis{nj, r.config.length_unit, c1 + step / 2, step, kProjectionCells}};
  d.allocate();
  d.method = "monte_carlo";
  d.sampling = "cell averages (histogram)";
  const double w = 1.0 / (static_cast<double>(r.position_samples.size()) * step * step);
  for (const auto& p : r.position_samples) {
    const auto a = static_cast<long>((p[i] - c0) / step), b = static_cast<long>((p[j] - c1) / step);
    if (a >= 0 && b >= 0 && a < static_cast<long>(kProjectionCells) &&
        b < static_cast<long>(kProjectionCells))
      d.values[static_cast<std::size_t>(a) * kProjectionCells + static_cast<std::size_t>(b)] += w;
  }
  return d;
}

/// STEM.npy (cell averages, shape (nx, ny, nz)), STEM-se.npy (their standard errors) and
/// STEM.json, the sidecar of both.
void write_position_grid(const SpatialRunResult& r, const std::filesystem::path& stem) {
  const auto& p = r.position;
  const auto& g = p.grid;
  nlohmann::json j;
  j["kind"] = "cartesian_xyz";
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a)
    j["axes"].push_back({{"name", names[a]},
                         {"unit", r.config.length_unit},
                         {"start", g.centre(a, 0)},
                         {"step", g.step[a]},
                         {"count", g.cells[static_cast<std::size_t>(a)]}});
  j["normalisation"] =
      "tool-point density p(x, y, z) w.r.t. dx dy dz; integrates to 1 - mass_outside over the box";
  j["sampling"] = "cell averages (count / (n * cell volume))";
  j["method"] = "monte_carlo";
  j["standard_error"] = stem.filename().string() + "-se.npy";
  j["parameters"] = {{"samples", p.samples}, {"mass_outside", p.mass_outside}};
  j["shape"] = g.cells;
  j["dtype"] = "float64";
  j["order"] = "C";
  j["index"] = "values[i_x, i_y, i_z]";
  auto path = [&](const char* suffix) {
    std::filesystem::path f = stem;
    f += suffix;
    return f;
  };
  write_file_atomically(path(".npy"), encode_npy(g.cells, p.density));
  write_file_atomically(path("-se.npy"), encode_npy(g.cells, p.standard_error));
  write_file_atomically(path(".json"), j.dump(2) + "\n");
}

}  // namespace

std::vector<SpatialDensity> spatial_densities(const SpatialRunResult& r) {
  std::vector<SpatialDensity> out;
  out.push_back(
      {"angle-error-monte_carlo",
       angle_grid(r, r.angle_density_mc, "monte_carlo"),
       {{"parameters",
         {{"samples", r.config.monte_carlo.samples}, {"standard_error", r.angle_density_mc_se}}},
        {"quantity", "rotation angle of R_nom^T R_end, density w.r.t. d omega"}}});
  if (!r.angle_density_so3.empty())
    out.push_back({"angle-error-so3",
                   angle_grid(r, r.angle_density_so3, "so3"),
                   {{"parameters", {{"band_limit", *r.config.so3_band_limit}}},
                    {"quantity",
                     "rotation angle of R_nom^T R_end, density w.r.t. d omega (cell averages of "
                     "the closed-form P(angle < delta))"}}});
  const char* names[3] = {"x", "y", "z"};
  const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (const auto& p : pairs) {
    GridDensity d = projection(r, p[0], p[1], names[p[0]], names[p[1]]);
    const std::string stem = "position-" + d.axes[0].name + d.axes[1].name;
    out.push_back(
        {stem,
         std::move(d),
         {{"parameters", {{"samples", r.position_samples.size()}}},
          {"quantity", "tool-point projection, histogram of the first Monte Carlo samples"}}});
  }
  const auto& g = r.position.grid;
  for (const auto& p : r.position.projections) {
    const std::string stem = std::string("position-grid-") + names[p.axes[0]] + names[p.axes[1]];
    GridDensity d;
    d.kind = GridKind::cartesian_xy;
    for (const int a : p.axes)
      d.axes.push_back(Axis{names[a], r.config.length_unit, g.centre(a, 0), g.step[a],
                            g.cells[static_cast<std::size_t>(a)]});
    d.method = "monte_carlo";
    d.sampling = "cell averages";
    const nlohmann::json extra{
        {"parameters", {{"samples", r.position.samples}}},
        {"quantity", "tool-point density projected on the grid's axes (the third integrated out)"}};
    GridDensity se = d;
    d.values = p.density;
    se.values = p.standard_error;
    se.method = "monte_carlo standard error";
    out.push_back({stem, std::move(d), extra});
    out.push_back({stem + "-se", std::move(se), extra});
  }
  return out;
}

void write_spatial_outputs(const SpatialRunResult& r, const std::filesystem::path& dir) {
  const std::string& name = r.config.name;
  if (r.config.report)
    write_file_atomically(dir / (name + "-report.json"), spatial_report(r).dump(2) + "\n");
  const std::vector<SpatialDensity> densities = spatial_densities(r);
  if (r.config.npy) {
    for (const SpatialDensity& d : densities)
      write_density(dir / (name + "-" + d.stem), d.density, d.extra);
    write_position_grid(r, dir / (name + "-position-grid"));
  }
  if (r.config.png) {
    const GridDensity* mc = &densities[0].density;
    const GridDensity* so3 =
        densities[1].stem == "angle-error-so3" ? &densities[1].density : nullptr;
    const int pairs[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    // The nominal arm's joints projected onto plane k (xy, xz, yz), drawn into every projection.
    auto nominal_arm = [&](std::size_t k) {
      PolylineOverlay arm;
      for (const auto& p : r.nominal_joints)
        arm.points.emplace_back(p[pairs[k][0]], p[pairs[k][1]]);
      arm.label = "nominal arm";
      return arm;
    };
    for (std::size_t k = 0; k < 3; ++k) {
      const GridDensity& projection = densities[densities.size() - 9 + k].density;
      DensityFigure fig;
      fig.title = name + ": tool point, " + projection.axes[0].name + "-" +
                  projection.axes[1].name + " projection (Monte Carlo), nominal arm";
      fig.panels = {{&projection, "monte_carlo"}};
      fig.length_unit = r.config.length_unit;
      fig.polylines.push_back(nominal_arm(k));
      write_density_figure(
          dir / (name + "-position-" + projection.axes[0].name + projection.axes[1].name + ".png"),
          fig);
    }
    // The grid's projections, Monte Carlo beside each Gaussian order on one colour scale.
    for (std::size_t k = 0; k < 3; ++k) {
      const GridDensity& m = densities[densities.size() - 6 + 2 * k].density;
      std::vector<GridDensity> gauss;
      for (const auto& gp : r.gaussian_positions) {
        GridDensity d = m;
        d.values = gp.projections[k].density;
        d.method = "gaussian";
        gauss.push_back(std::move(d));
      }
      DensityFigure fig;
      const std::string plane = m.axes[0].name + m.axes[1].name;
      fig.title = name + ": tool point, " + m.axes[0].name + "-" + m.axes[1].name +
                  " projection of the grid, Monte Carlo and Gaussians";
      fig.panels = {{&m, "Monte Carlo"}};
      for (std::size_t g = 0; g < gauss.size(); ++g)
        fig.panels.push_back(
            {&gauss[g], std::string("Gaussian ") + to_string(r.config.gaussian_orders[g])});
      fig.length_unit = r.config.length_unit;
      fig.polylines.push_back(nominal_arm(k));
      write_density_figure(dir / (name + "-position-grid-" + plane + ".png"), fig);
    }
    std::vector<AxisMapPanel> axis{{&r.axis_density_mc, "Monte Carlo"}};
    if (!r.axis_density_so3.empty())
      axis.push_back({&r.axis_density_so3, "SO(3) harmonic analysis"});
    write_axis_map_figure(dir / (name + "-axis.png"),
                          name + ": rotation axis of R_nom^T R, equal-area map", axis,
                          r.axis_longitude_bins, r.axis_z_bins);
    std::vector<OrientationCurve> curves{{mc, "Monte Carlo"}};
    if (so3) curves.push_back({so3, "SO(3) harmonic analysis"});
    write_orientation_figure(dir / (name + "-angle-error.png"),
                             name + ": rotation-angle error density", curves);
  }
}

}  // namespace kinerr
