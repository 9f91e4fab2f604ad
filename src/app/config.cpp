// `kinerr run` configurations (docs/config.md): the top level, fourier, methods, grids, queries,
// outputs and limits; the chain section is config_chain.cpp, the YAML accessor yaml_field.cpp.
#include "kinerr/app/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>

#include "app/config_chain.hpp"
#include "app/yaml_field.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/exact.hpp"

namespace kinerr {

using config_detail::check_structure;
using config_detail::checked;
using config_detail::Field;
using config_detail::numbers;
using config_detail::Units;

namespace {

RadialQuadrature parse_p_grid(const Field& f) {
  const std::string rule =
      f.required("rule").choice({"paper_uniform", "trapezoid", "gauss_legendre"});
  if (rule == "gauss_legendre") {
    f.expect_map({"rule", "p_max", "panels", "order"});
    const double p_max = f.required("p_max").positive();
    const long long panels = f.required("panels").integer(1, 1000000);
    const long long order = f.child("order").present() ? f.child("order").integer(1, 200) : 10;
    // As many nodes as the other rules allow (their count <= 1e7): the rule is built here, and
    // 1e6 panels of 200 nodes would take 3 GB (a fuzzing finding, tests/data/fuzz_regressions/).
    if (panels * order > 10000000)
      f.child("panels").fail("panels x order = " + std::to_string(panels * order) +
                             " nodes: at most 10000000");
    return RadialQuadrature::gauss_legendre(p_max, static_cast<int>(panels),
                                            static_cast<int>(order));
  }
  f.expect_map({"rule", "step", "count"});
  const double step = f.required("step").positive();
  const int count = static_cast<int>(f.required("count").integer(1, 10000000));
  return rule == "paper_uniform" ? RadialQuadrature::paper_uniform(step, count)
                                 : RadialQuadrature::trapezoid(step, count);
}

/// fourier.tolerance, p_max, window, singular_terms, clamp_support, nonnegative (docs/config.md,
/// se2/accuracy.hpp); after band_limit and p_grid, whose rule a window tapers.
void parse_fourier_accuracy(const Field& f, FourierSpec& spec) {
  FourierAccuracySpec& a = spec.accuracy;
  if (const Field t = f.child("tolerance"); t.present()) {
    for (const char* other : {"band_limit", "p_grid", "p_max", "resolution", "window"})
      if (f.child(other).present())
        t.fail(std::string("chooses the resolution itself; give no ") + other + " with it");
    const double tolerance = t.positive();
    if (!(tolerance >= 1e-10 && tolerance <= 0.5)) t.fail("must lie in [1e-10, 0.5]");
    a.tolerance = tolerance;
  }
  if (const Field p = f.child("p_max"); p.present()) {
    for (const char* other : {"p_grid", "resolution"})
      if (f.child(other).present())
        p.fail(std::string("selects the accurate path, which builds its own p-rule; give no ") +
               other + " with it");
    a.p_max = p.positive();
  }
  if (const Field w = f.child("window"); w.present()) {
    const std::initializer_list<const char*> kinds = {"none", "hann", "exponential", "erfc"};
    RadialWindow window;
    try {
      if (w.is_map()) {
        w.expect_map({"kind", "alpha", "order", "centre", "width"});
        window = RadialWindow::named(w.required("kind").choice(kinds));
        window.alpha = w.child("alpha").number_or(window.alpha);
        window.order = w.child("order").number_or(window.order);
        window.centre = w.child("centre").number_or(window.centre);
        window.width = w.child("width").number_or(window.width);
      } else {
        window = RadialWindow::named(w.choice(kinds));
      }
      window.validate();
      if (!a.accurate()) spec.quadrature = apply_window(spec.quadrature, window);
    } catch (const InvalidInput& e) {
      w.fail(e.what());
    }
    a.window = window;
  }
  for (const char* key : {"singular_terms", "clamp_support"})
    if (f.child(key).present() && !a.accurate())
      f.child(key).fail("applies to the accurate path: give p_max or tolerance");
  if (f.child("singular_terms").present()) a.singular_terms = f.child("singular_terms").boolean();
  if (f.child("clamp_support").present()) a.clamp_support = f.child("clamp_support").boolean();
  if (f.child("nonnegative").present()) a.nonnegative = f.child("nonnegative").boolean();
}

/// The plane part of a grid; the caller has checked the keys.
CartesianGridSpec parse_plane(const Field& f) {
  CartesianGridSpec g;
  std::tie(g.x_min, g.x_max) = f.required("x").interval();
  std::tie(g.y_min, g.y_max) = f.required("y").interval();
  const bool per_axis = f.child("x_count").present() || f.child("y_count").present();
  if (per_axis && f.child("count").present())
    f.child("count").fail("give either count or x_count and y_count, not both");
  if (per_axis) {
    g.x_count = static_cast<std::size_t>(f.required("x_count").integer(1, 100000));
    g.y_count = static_cast<std::size_t>(f.required("y_count").integer(1, 100000));
  } else {
    g.x_count = g.y_count = static_cast<std::size_t>(f.required("count").integer(1, 100000));
  }
  return g;
}

}  // namespace

void validate_run_name(const std::string& name) {
  if (name.empty())
    throw InvalidInput("name", "must not be empty (it is the stem of every output file)");
  if (name.size() > 200) throw InvalidInput("name", "must be at most 200 characters");
  if (name == "." || name == "..") throw InvalidInput("name", "must not be '.' or '..'");
  for (const char c : name) {
    if (c == '/' || c == '\\')
      throw InvalidInput(
          "name",
          "must be a file stem without '/' or '\\' (outputs go into --out), got '" + name + "'");
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw InvalidInput("name", "must not hold control characters");
  }
}

void validate_run_config(const RunConfig& c) {
  const auto finite = [](double v, const std::string& field) {
    if (!std::isfinite(v)) throw InvalidInput(field, "must be finite");
  };
  const auto count = [](std::size_t v, std::size_t hi, const std::string& field) {
    if (v < 1 || v > hi)
      throw InvalidInput(field,
                         "must lie in [1, " + std::to_string(hi) + "], got " + std::to_string(v));
  };
  const auto plane = [&](const CartesianGridSpec& g, const std::string& name) {
    for (const auto& [v, key] :
         {std::pair{g.x_min, "x_min"}, {g.x_max, "x_max"}, {g.y_min, "y_min"}, {g.y_max, "y_max"}})
      finite(v, name + "." + key);
    if (!(g.x_min < g.x_max)) throw InvalidInput(name + ".x_max", "needs x_min < x_max");
    if (!(g.y_min < g.y_max)) throw InvalidInput(name + ".y_max", "needs y_min < y_max");
    count(g.x_count, 100000, name + ".x_count");
    count(g.y_count, 100000, name + ".y_count");
  };
  validate_run_name(c.name);
  if (c.angle_unit != "deg" && c.angle_unit != "rad")
    throw InvalidInput("angle_unit", "must be 'deg' or 'rad'");
  c.chain.validate();
  if (!c.fourier && !c.brute_force && !c.monte_carlo && !c.gaussian_first_order &&
      !c.gaussian_second_order && !c.exact)
    throw InvalidInput("methods", "enables no method");
  if (c.threads < 0 || c.threads > 4096) throw InvalidInput("threads", "must lie in [0, 4096]");
  if (c.brute_force && c.brute_force->samples_per_factor < 1)
    throw InvalidInput("brute_force.samples_per_factor", "must be at least 1");
  if (c.monte_carlo && c.monte_carlo->samples < 1)
    throw InvalidInput("monte_carlo.samples", "must be at least 1");
  if (!c.cartesian && !c.polar && !c.orientation && !c.full)
    throw InvalidInput("grids", "names no grid (cartesian, polar, orientation, full)");
  if (c.cartesian) plane(*c.cartesian, "cartesian");
  if (c.polar) {
    if (!(std::isfinite(c.polar->r_max) && c.polar->r_max > 0))
      throw InvalidInput("polar.r_max", "must be finite and > 0");
    count(c.polar->r_count, 100000, "polar.r_count");
    count(c.polar->phi_count, 100000, "polar.phi_count");
  }
  if (c.orientation) {
    count(c.orientation->count, 1000000, "orientation.count");
    if (const auto& r = c.orientation->range) {
      finite(r->first, "orientation.range");
      finite(r->second, "orientation.range");
      if (!(r->first < r->second)) throw InvalidInput("orientation.range", "needs lo < hi");
      if (r->second - r->first > 2 * std::numbers::pi * (1.0 + 1e-12))
        throw InvalidInput("orientation.range", "spans more than a full turn");
    }
  }
  if (c.full) {
    plane(c.full->plane, "full.plane");
    count(c.full->theta_count, 100000, "full.theta_count");
  }
  const FourierSpec& f = c.fourier_spec;
  if (f.band_limit < 0 || f.band_limit > kMaxBandLimit)
    throw InvalidInput("fourier_spec.band_limit",
                       "must lie in [0, " + std::to_string(kMaxBandLimit) + "]");
  f.quadrature.validate();
  if (f.resolution_tolerance && !(*f.resolution_tolerance > 0.0 && *f.resolution_tolerance < 0.1))
    throw InvalidInput("fourier_spec.resolution_tolerance", "must lie in (0, 0.1)");
  if (f.frame == Frame::tool && c.full)
    throw InvalidInput("full", "the full density is not available with fourier.frame: tool");
  if (f.frame == Frame::tool && f.accuracy.accurate())
    throw InvalidInput("fourier_spec.accuracy",
                       "tolerance and p_max work in the base frame: not with frame 'tool'");
  if (f.accuracy.tolerance && !(*f.accuracy.tolerance >= 1e-10 && *f.accuracy.tolerance <= 0.5))
    throw InvalidInput("fourier_spec.accuracy.tolerance", "must lie in [1e-10, 0.5]");
  if (f.accuracy.p_max && !(std::isfinite(*f.accuracy.p_max) && *f.accuracy.p_max > 0.0))
    throw InvalidInput("fourier_spec.accuracy.p_max", "must be finite and > 0");
  if (f.accuracy.window) f.accuracy.window->validate();
  if (c.queries) {
    if (!c.fourier)
      throw InvalidInput("queries", "answers come from the Fourier transform: enable fourier");
    c.queries->validate();
  }
  if (c.exact)
    SE2ExactDensity probe(c.chain);  // throws InvalidInput ("exact") for chains it cannot do
}

RunConfig parse_run_config(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "",
                      "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return parse_run_config(root, source);
}

RunConfig parse_run_config(const YAML::Node& root, const std::string& source) {
  RunConfig config;
  config.source = source;
  const Field top(root, "", &config.source);
  if (!top.present()) throw ConfigError(source, "", "the file is empty");
  check_structure(root, "", config.source);
  top.expect_map({"name", "units", "chain", "fourier", "methods", "grids", "outputs", "threads",
                  "queries", "limits"});
  if (const Field n = top.child("name"); n.present()) {
    config.name = n.text();
    checked(n, [&] {
      validate_run_name(config.name);
      return 0;
    });
  }

  const Units units = config_detail::parse_units(top, source);
  config.angle_unit = units.angle;
  config.chain = config_detail::parse_chain(top.required("chain"), units);

  if (const Field f = top.child("fourier"); f.present()) {
    f.expect_map({"band_limit", "p_grid", "resolution", "frame", "tolerance", "p_max", "window",
                  "singular_terms", "clamp_support", "nonnegative", "unresolved"});
    if (f.child("unresolved").present())
      config.fourier_spec.unresolved_error =
          f.child("unresolved").choice({"warn", "error"}) == "error";
    if (f.child("frame").present())
      config.fourier_spec.frame =
          f.child("frame").choice({"base", "tool"}) == "tool" ? Frame::tool : Frame::base;
    if (const Field r = f.child("resolution"); r.present()) {
      if (f.child("band_limit").present() || f.child("p_grid").present())
        r.fail("chooses band_limit and p_grid itself; give neither with it");
      r.expect_map({"tolerance"});
      const double tolerance = r.required("tolerance").positive();
      if (!(tolerance < 0.1)) r.child("tolerance").fail("must be < 0.1");
      config.fourier_spec.resolution_tolerance = tolerance;
    }
    if (f.child("band_limit").present())
      config.fourier_spec.band_limit =
          static_cast<int>(f.child("band_limit").integer(0, kMaxBandLimit));
    if (f.child("p_grid").present()) {
      try {
        config.fourier_spec.quadrature = parse_p_grid(f.child("p_grid"));
      } catch (const InvalidInput& e) {
        f.child("p_grid").fail(e.what());
      }
    }
    parse_fourier_accuracy(f, config.fourier_spec);
    // The accurate path (tolerance, p_max) computes in the base frame; the tool frame would drop
    // it.
    if (config.fourier_spec.frame == Frame::tool)
      for (const char* key : {"tolerance", "p_max"})
        if (f.child(key).present())
          f.child(key).fail("works in the base frame: not with fourier.frame: tool");
  }

  if (const Field m = top.child("methods"); m.present()) {
    m.expect_map({"fourier", "brute_force", "monte_carlo", "gaussian_first_order",
                  "gaussian_second_order", "exact"});
    if (m.child("fourier").present()) config.fourier = m.child("fourier").boolean();
    if (m.child("exact").present()) config.exact = m.child("exact").boolean();
    if (config.exact)  // fail now, not after the other methods have run
      checked(m.child("exact"), [&] {
        SE2ExactDensity probe(config.chain);
        return 0;
      });
    if (m.child("gaussian_first_order").present())
      config.gaussian_first_order = m.child("gaussian_first_order").boolean();
    if (m.child("gaussian_second_order").present())
      config.gaussian_second_order = m.child("gaussian_second_order").boolean();
    if (const Field b = m.child("brute_force"); b.present()) {
      b.expect_map({"samples_per_joint"});
      BruteForceOptions options;
      options.samples_per_factor =
          static_cast<int>(b.required("samples_per_joint").integer(1, 100000));
      config.brute_force = options;
    }
    if (const Field mc = m.child("monte_carlo"); mc.present()) {
      mc.expect_map({"samples", "seed"});
      MonteCarloOptions options;
      options.samples = static_cast<std::uint64_t>(mc.required("samples").integer(1, 1LL << 40));
      options.seed = static_cast<std::uint64_t>(
          mc.child("seed").present() ? mc.child("seed").integer(0, 1LL << 53) : 1);
      config.monte_carlo = options;
    }
  }
  if (!config.fourier && !config.brute_force && !config.monte_carlo &&
      !config.gaussian_first_order && !config.gaussian_second_order && !config.exact)
    top.child("methods").fail("enables no method");
  if (top.child("threads").present()) {
    config.threads = static_cast<int>(top.child("threads").integer(0, 4096));
    if (config.monte_carlo) config.monte_carlo->threads = config.threads;
    if (config.brute_force) config.brute_force->threads = config.threads;
  }

  const Field grids = top.required("grids");
  grids.expect_map({"cartesian", "polar", "orientation", "full"});
  if (const Field c = grids.child("cartesian"); c.present()) {
    c.expect_map({"x", "y", "count", "x_count", "y_count", "values"});
    config.cartesian = parse_plane(c);
  }
  if (const Field p = grids.child("polar"); p.present()) {
    p.expect_map({"r_max", "r_count", "phi_count", "values"});
    PolarGridSpec spec;
    spec.r_max = p.required("r_max").positive();
    spec.r_count = static_cast<std::size_t>(p.required("r_count").integer(1, 100000));
    spec.phi_count = static_cast<std::size_t>(p.required("phi_count").integer(1, 100000));
    config.polar = spec;
  }
  if (const Field o = grids.child("orientation"); o.present()) {
    o.expect_map({"count", "range", "values"});
    config.orientation = OrientationGridSpec{
        static_cast<std::size_t>(o.required("count").integer(1, 1000000)), std::nullopt};
    if (const Field r = o.child("range"); r.present()) {
      const auto [lo, hi] = r.interval();
      if ((hi - lo) * units.angle_to_rad > 2 * std::numbers::pi * (1.0 + 1e-12))
        r.fail("spans more than a full turn");
      config.orientation->range = {lo * units.angle_to_rad, hi * units.angle_to_rad};
    }
  }
  if (const Field g = grids.child("full"); g.present()) {
    g.expect_map({"x", "y", "count", "x_count", "y_count", "theta_count"});
    FullGridSpec spec;
    spec.plane = parse_plane(g);
    spec.theta_count = static_cast<std::size_t>(g.required("theta_count").integer(1, 100000));
    config.full = spec;
  }
  for (const char* name : {"cartesian", "polar", "orientation"})  // grids.NAME.values
    if (const Field v = grids.child(name).child("values");
        grids.child(name).present() && v.present())
      if (v.choice({"point", "cell_average"}) == "cell_average")
        config.cell_average_grids.insert(name);
  if (!config.cartesian && !config.polar && !config.orientation && !config.full)
    grids.fail("names no grid (cartesian, polar, orientation, full)");

  if (const Field q = top.child("queries"); q.present()) {
    q.expect_map({"target", "eps", "delta", "radii", "hdr", "hdr_grid", "moments"});
    if (!config.fourier) q.fail("answers come from the Fourier transform: enable methods.fourier");
    QuerySpec spec;
    spec.target = config.chain.nominal_end_pose();
    if (const Field t = q.child("target"); t.present()) {
      t.expect_map({"x", "y", "theta"});
      spec.target =
          SE2(t.child("x").number_or(spec.target.x()), t.child("y").number_or(spec.target.y()),
              t.child("theta").present() ? t.child("theta").number() * units.angle_to_rad
                                         : spec.target.theta());
    }
    // Each list asks distinct questions: empty lists ask none and repeated values ask one twice.
    auto values = [](const Field& f, double scale) {
      const auto v = numbers(f, scale);
      if (v.empty()) f.fail("needs at least one value (leave the key out to ask nothing)");
      for (std::size_t i = 0; i < v.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
          if (v[i] == v[j]) {
            std::ostringstream value;
            value << v[i] / scale;
            f.fail("duplicate value " + value.str() + " in the list");
          }
      return v;
    };
    spec.eps = values(q.required("eps"), 1.0);
    for (double e : spec.eps)
      if (!(e > 0.0)) q.child("eps").fail("radii must be > 0, got " + std::to_string(e));
    if (const Field d = q.child("delta"); d.present()) {
      spec.delta = values(d, units.angle_to_rad);
      for (double v : spec.delta)
        if (!(v > 0.0))
          d.fail("half-widths must be > 0, got " + std::to_string(v / units.angle_to_rad));
    }
    // radii: [] and hdr: [] are allowed: they turn off the default questions.
    auto probabilities = [&](const Field& f) {
      if (f.is_sequence() && f.items().empty()) return std::vector<double>{};
      const auto v = values(f, 1.0);
      for (double x : v)
        if (!(x > 0.0 && x < 1.0))
          f.fail("probabilities must lie in (0, 1), got " + std::to_string(x));
      return v;
    };
    if (q.child("radii").present()) spec.radius_probabilities = probabilities(q.child("radii"));
    if (q.child("hdr").present()) spec.hdr_probabilities = probabilities(q.child("hdr"));
    if (q.child("hdr_grid").present())
      spec.hdr_grid_count = static_cast<std::size_t>(q.child("hdr_grid").integer(8, 4000));
    if (q.child("moments").present()) spec.moments = q.child("moments").boolean();
    config.queries = spec;
  }
  if (config.fourier_spec.frame == Frame::tool && config.full)
    grids.child("full").fail("the full density is not available with fourier.frame: tool");

  if (const Field o = top.child("outputs"); o.present()) {
    o.expect_map({"npy", "png", "report"});
    if (o.child("npy").present()) config.outputs.npy = o.child("npy").boolean();
    if (o.child("png").present()) config.outputs.png = o.child("png").boolean();
    if (o.child("report").present()) config.outputs.report = o.child("report").boolean();
  }
  if (const Field l = top.child("limits"); l.present()) {  // docs/resources.md
    l.expect_map({"max_memory_gb", "max_seconds"});
    if (l.child("max_memory_gb").present())
      config.limits.max_memory_bytes = l.child("max_memory_gb").positive() * 1e9;
    if (l.child("max_seconds").present())
      config.limits.max_seconds = l.child("max_seconds").positive();
  }
  return config;
}

std::string read_config_file(const std::filesystem::path& path) {
  if (path.empty()) throw ConfigError("config", "", "the path is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path.string(), "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string(), "", "cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(path.string(), "", "cannot read the file");
  return text.str();
}

RunConfig load_run_config(const std::filesystem::path& path) {
  return parse_run_config(read_config_file(path), path.string());
}

}  // namespace kinerr
