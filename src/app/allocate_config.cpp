// Parsing of the `allocate` section (include/kinerr/app/allocate.hpp, docs/config.md).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "kinerr/app/allocate.hpp"
#include "kinerr/app/sweep.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {
namespace {

double number(const YAML::Node& node, const std::string& source, const std::string& field) {
  double v = 0.0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(source, field, "expected a number");
  }
  if (!std::isfinite(v)) throw ConfigError(source, field, "must be finite");
  return v;
}

void only_keys(const YAML::Node& node, std::initializer_list<const char*> keys,
               const std::string& source, const std::string& field) {
  if (!node.IsMap()) throw ConfigError(source, field, "expected a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
      std::string list;
      for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
      throw ConfigError(source, field + "." + key, "unknown key (expected " + list + ")");
    }
  }
}

AllocationVariable parse_variable(const YAML::Node& node, const RunConfig& run,
                                  const std::string& source, const std::string& field,
                                  double angle) {
  only_keys(node, {"joint", "link", "bounds", "cost", "grades"}, source, field);
  if (bool(node["joint"]) == bool(node["link"]))
    throw ConfigError(source, field, "give exactly one of joint, link (1-based)");
  const bool joint = bool(node["joint"]);
  const double index = number(node[joint ? "joint" : "link"], source, field);
  if (index < 1 || index > double(run.chain.links.size()) || index != std::floor(index))
    throw ConfigError(source, field + (joint ? ".joint" : ".link"),
                      "must be an integer in [1, " + std::to_string(run.chain.links.size()) + "]");
  AllocationVariable v;
  v.parameter.kind = joint ? SpreadParameter::Kind::joint : SpreadParameter::Kind::length;
  v.parameter.link = static_cast<std::size_t>(index) - 1;
  v.name = std::string(joint ? "joint_" : "link_") + std::to_string(v.parameter.link + 1);
  try {
    spread_value(run.chain, v.parameter);
  } catch (const InvalidInput& e) {
    throw ConfigError(source, field, std::string("cannot vary ") + e.what());
  }
  const double unit = joint ? angle : 1.0;  // spreads are given in the angle / length unit
  if (node["grades"]) {
    if (node["bounds"] || node["cost"])
      throw ConfigError(source, field, "give either grades or bounds and cost");
    const YAML::Node g = node["grades"];
    if (!g.IsSequence() || g.size() < 1 || g.size() > 64)
      throw ConfigError(source, field + ".grades", "expected 1 to 64 [spread, price] pairs");
    for (std::size_t i = 0; i < g.size(); ++i) {
      const std::string f = field + ".grades[" + std::to_string(i) + "]";
      if (!g[i].IsSequence() || g[i].size() != 2)
        throw ConfigError(source, f, "expected [spread, price]");
      const double s = number(g[i][0], source, f), price = number(g[i][1], source, f);
      if (!(s > 0.0) || !(price >= 0.0))
        throw ConfigError(source, f, "spread must be > 0 and price >= 0");
      v.grades.emplace_back(s * unit, price);
    }
    std::sort(v.grades.begin(), v.grades.end());
    for (std::size_t i = 1; i < v.grades.size(); ++i)
      if (v.grades[i].first == v.grades[i - 1].first)
        throw ConfigError(source, field + ".grades", "two grades with the same spread");
    v.lower = v.grades.front().first, v.upper = v.grades.back().first;
    return v;
  }
  const YAML::Node b = node["bounds"];
  if (!b || !b.IsSequence() || b.size() != 2)
    throw ConfigError(source, field + ".bounds", "expected [lower, upper] (or grades)");
  v.lower = number(b[0], source, field + ".bounds") * unit;
  v.upper = number(b[1], source, field + ".bounds") * unit;
  if (!(v.lower > 0.0) || !(v.upper > v.lower))
    throw ConfigError(source, field + ".bounds", "need 0 < lower < upper");
  if (const YAML::Node c = node["cost"]) {
    only_keys(c, {"coefficient", "exponent"}, source, field + ".cost");
    if (c["coefficient"])
      v.coefficient = number(c["coefficient"], source, field + ".cost.coefficient");
    if (c["exponent"]) v.exponent = number(c["exponent"], source, field + ".cost.exponent");
    if (!(v.coefficient > 0.0))
      throw ConfigError(source, field + ".cost.coefficient", "must be > 0");
    if (!(v.exponent > 0.0) || v.exponent > 8.0)
      throw ConfigError(source, field + ".cost.exponent", "must lie in (0, 8]");
  }
  // The cost is coefficient / s^exponent with s in the file's unit.
  v.coefficient *= std::pow(unit, v.exponent);
  return v;
}

AllocateSpec parse_allocate_section(const YAML::Node& node, const RunConfig& run,
                                    const std::string& source) {
  only_keys(node, {"requirement", "margin", "variables", "certificate"}, source, "allocate");
  const double angle = run.angle_unit == "rad" ? 1.0 : std::numbers::pi / 180.0;
  AllocateSpec spec;
  const YAML::Node r = node["requirement"];
  if (!r) throw ConfigError(source, "allocate.requirement", "missing");
  only_keys(r, {"eps", "delta", "probability"}, source, "allocate.requirement");
  if (!r["eps"] || !r["probability"])
    throw ConfigError(source, "allocate.requirement", "needs eps and probability");
  spec.eps = number(r["eps"], source, "allocate.requirement.eps");
  if (!(spec.eps > 0.0)) throw ConfigError(source, "allocate.requirement.eps", "must be > 0");
  spec.probability = number(r["probability"], source, "allocate.requirement.probability");
  if (!(spec.probability > 0.0 && spec.probability < 1.0))
    throw ConfigError(source, "allocate.requirement.probability", "must lie in (0, 1)");
  if (r["delta"]) {
    spec.delta = number(r["delta"], source, "allocate.requirement.delta") * angle;
    if (!(*spec.delta > 0.0 && *spec.delta < std::numbers::pi))
      throw ConfigError(source, "allocate.requirement.delta", "must lie in (0, 180 deg)");
  }
  if (node["margin"]) {
    spec.margin = number(node["margin"], source, "allocate.margin");
    if (!(spec.margin >= 0.0) || spec.probability + spec.margin >= 1.0)
      throw ConfigError(source, "allocate.margin", "need margin >= 0 and probability + margin < 1");
  }
  const YAML::Node vars = node["variables"];
  if (!vars || !vars.IsSequence() || vars.size() == 0 || vars.size() > 32)
    throw ConfigError(source, "allocate.variables", "expected a list of 1 to 32 variables");
  for (std::size_t i = 0; i < vars.size(); ++i) {
    AllocationVariable v = parse_variable(vars[i], run, source,
                                          "allocate.variables[" + std::to_string(i) + "]", angle);
    for (const auto& w : spec.variables)
      if (w.name == v.name)
        throw ConfigError(source, "allocate.variables[" + std::to_string(i) + "]",
                          v.name + " appears twice");
    spec.variables.push_back(std::move(v));
  }
  for (const auto& v : spec.variables)
    if (v.grades.empty() != spec.variables.front().grades.empty())
      throw ConfigError(source, "allocate.variables",
                        "either every variable has grades or none (bounds and cost)");
  if (spec.graded()) {
    double combos = 1.0;
    for (const auto& v : spec.variables) combos *= double(v.grades.size());
    if (combos > 1e6)
      throw ConfigError(source, "allocate.variables", "more than 10^6 grade combinations");
  }
  if (const YAML::Node c = node["certificate"]) {
    only_keys(c, {"samples", "seed"}, source, "allocate.certificate");
    if (c["samples"]) {
      const double n = number(c["samples"], source, "allocate.certificate.samples");
      if (!(n >= 1000 && n <= 1e9) || n != std::floor(n))
        throw ConfigError(source, "allocate.certificate.samples",
                          "must be an integer in [1000, 10^9]");
      spec.certificate_samples = static_cast<std::uint64_t>(n);
    }
    if (c["seed"]) {
      const double s = number(c["seed"], source, "allocate.certificate.seed");
      if (!(s >= 0 && s < 9.007e15) || s != std::floor(s))
        throw ConfigError(source, "allocate.certificate.seed", "must be an integer >= 0");
      spec.certificate_seed = static_cast<std::uint64_t>(s);
    }
  }
  return spec;
}

}  // namespace

double AllocationVariable::cost(double spread) const {
  if (grades.empty()) return coefficient / std::pow(spread, exponent);
  // Grades come back through exp(log(s)): equal to ~1e-15 relative.
  for (const auto& [s, price] : grades)
    if (std::abs(s - spread) <= 1e-12 * s) return price;
  throw InvalidInput(name, "spread is not one of its grades");
}

AllocateConfig parse_allocate_config(const std::string& yaml_text, const std::string& source,
                                     const std::filesystem::path& directory) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", std::string("malformed YAML: ") + e.what());
  }
  if (!root.IsMap() || !root["allocate"])
    throw ConfigError(source, "allocate", "missing (kinerr allocate needs an allocate section)");
  if (root["queries"])
    throw ConfigError(source, "queries", "not used: allocate.requirement states the query");
  const YAML::Node section = YAML::Clone(root["allocate"]);
  root.remove("allocate");
  // The run configuration's required parts that allocation does not use.
  YAML::Node queries;
  queries["eps"].push_back(1.0);
  queries["radii"] = YAML::Load("[]");
  queries["hdr"] = YAML::Load("[]");
  queries["moments"] = false;
  root["queries"] = queries;
  if (!root["grids"]) root["grids"] = YAML::Load("{orientation: {count: 8}}");
  AllocateConfig config;
  if (root["sweep"]) {
    // sweep.csv is relative to the configuration's directory, as for kinerr sweep.
    if (root["sweep"].IsMap() && root["sweep"]["csv"] && root["sweep"]["csv"].IsScalar()) {
      const std::filesystem::path csv(root["sweep"]["csv"].as<std::string>());
      if (!csv.is_absolute()) root["sweep"]["csv"] = (directory / csv).string();
    }
    SweepConfig sweep = parse_sweep_config(YAML::Dump(root), source);
    config.run = std::move(sweep.run);
    config.poses = std::move(sweep.sweep.poses);
    config.pose_source = sweep.sweep.kind;
  } else {
    config.run = parse_run_config(YAML::Dump(root), source);
    if (!config.run.fourier)
      throw ConfigError(source, "methods.fourier", "allocation needs the Fourier method");
    if (config.run.fourier_spec.resolution_tolerance)
      throw ConfigError(source, "fourier.resolution",
                        "allocation shares one plan: give band_limit and p_grid");
    if (config.run.fourier_spec.frame != Frame::base)
      throw ConfigError(source, "fourier.frame", "allocation computes in the base frame only");
    std::vector<double> angles;
    for (const auto& link : config.run.chain.links) angles.push_back(link.nominal_angle);
    config.poses.push_back(std::move(angles));
    config.pose_source = "nominal";
  }
  config.run.queries.reset();
  config.allocate = parse_allocate_section(section, config.run, source);
  return config;
}

AllocateConfig load_allocate_config(const std::filesystem::path& path) {
  return parse_allocate_config(read_config_file(path), path.string(),
                               path.has_parent_path() ? path.parent_path() : ".");
}

}  // namespace kinerr
