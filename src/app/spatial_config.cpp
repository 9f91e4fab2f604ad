// Spatial `kinerr run` configurations (docs/config.md, "Spatial arms").
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <numbers>

#include "app/config_chain.hpp"
#include "app/yaml_field.hpp"
#include "kinerr/app/config.hpp"
#include "kinerr/app/spatial.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se3/urdf.hpp"

namespace kinerr {

namespace {

using config_detail::checked;
using config_detail::Field;
using config_detail::Units;

/// {xyz: [..] (length unit), rpy: [..] (angle unit; R = Rz(yaw) Ry(pitch) Rx(roll))}.
SE3 parse_pose(const Field& n, const Units& u) {
  if (!n.present()) return SE3::identity();
  n.expect_map({"xyz", "rpy"});
  const Eigen::Vector3d xyz =
      n.child("xyz").present() ? n.child("xyz").vector3(1.0) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d rpy =
      n.child("rpy").present() ? n.child("rpy").vector3(u.angle_to_rad) : Eigen::Vector3d::Zero();
  const Eigen::Matrix3d r = SE3::rotation(Eigen::Vector3d::UnitZ(), rpy[2]).rotation() *
                            SE3::rotation(Eigen::Vector3d::UnitY(), rpy[1]).rotation() *
                            SE3::rotation(Eigen::Vector3d::UnitX(), rpy[0]).rotation();
  return {r, xyz};
}

/// A joint's error: an angle family for a revolute joint, a length family for a prismatic one.
void parse_error(const Field& n, SE3Joint& joint, const Units& u) {
  if (!n.present()) return;
  if (joint.type == SE3JointType::prismatic) {
    const std::string family = n.child("family").present() ? n.child("family").text() : "";
    if (family != "normal" && family != "uniform" && family != "exact")
      n.fail("a prismatic joint's error is a length (family normal or uniform, in " + u.length +
             "), got family '" + family + "'");
    if (family == "exact") return;
    joint.length_error = config_detail::parse_length_error(n);
    return;
  }
  if (n.child("family").present() && n.child("family").text() == "normal")
    n.fail(
        "a revolute joint's error is an angle: family 'normal' is a length family (use "
        "wrapped_normal)");
  joint.angle_error = config_detail::parse_joint_error(n, u);
}

/// 6-D link error: {mean: [6], covariance: 6x6 list} in (rho, phi) order, rho in the length unit,
/// phi in rad (exponential coordinates are not converted).
std::shared_ptr<const SE3LinkError> parse_link_error(const Field& n) {
  if (!n.present()) return nullptr;
  n.expect_map({"mean", "covariance"});
  Vector6d mean = Vector6d::Zero();
  if (n.child("mean").present()) {
    const auto m = n.child("mean").items();
    if (m.size() != 6) n.child("mean").fail("must be a list of 6 numbers (rho, phi)");
    for (int i = 0; i < 6; ++i) mean[i] = m[static_cast<std::size_t>(i)].number();
  }
  const Field c = n.required("covariance");
  const auto rows = c.items();
  if (rows.size() != 6) c.fail("must be a 6 x 6 list of lists");
  Matrix6d cov;
  for (int i = 0; i < 6; ++i) {
    const auto row = rows[static_cast<std::size_t>(i)].items();
    if (row.size() != 6) rows[static_cast<std::size_t>(i)].fail("must be a list of 6 numbers");
    for (int j = 0; j < 6; ++j) cov(i, j) = row[static_cast<std::size_t>(j)].number();
  }
  return checked(
      n, [&] { return std::make_shared<const SE3LinkError>(SE3LinkError::normal(mean, cov)); });
}

SE3JointType parse_type(const Field& n) {
  if (!n.present()) return SE3JointType::revolute;
  return n.choice({"revolute", "prismatic"}) == "revolute" ? SE3JointType::revolute
                                                           : SE3JointType::prismatic;
}

/// q as a list, one per joint (angle unit for revolute, length unit for prismatic joints).
void parse_q_list(const Field& n, SE3Chain& chain, const Units& u) {
  if (!n.present()) return;
  const auto values = n.items();
  if (values.size() != chain.joints.size())
    n.fail("has " + std::to_string(values.size()) + " values, the chain has " +
           std::to_string(chain.joints.size()) + " joints");
  for (std::size_t k = 0; k < values.size(); ++k) {
    auto& joint = chain.joints[k];
    joint.q = values[k].number() * (joint.type == SE3JointType::revolute ? u.angle_to_rad : 1.0);
  }
}

SE3Chain parse_dh(const Field& c, const Units& u, std::string& description) {
  const std::string convention = c.child("convention").present()
                                     ? c.child("convention").choice({"standard", "modified"})
                                     : "standard";
  description = "dh " + convention;
  std::vector<DHRow> rows;
  const auto items = c.required("dh").items();
  if (items.empty()) c.child("dh").fail("needs at least one row");
  for (const auto& r : items) {
    r.expect_map({"a", "alpha", "d", "theta", "type", "name", "joint_error", "link_error"});
    DHRow row;
    row.a = r.required("a").number();
    row.alpha = r.required("alpha").number() * u.angle_to_rad;
    row.d = r.required("d").number();
    row.theta = r.required("theta").number() * u.angle_to_rad;
    row.type = parse_type(r.child("type"));
    if (r.child("name").present()) row.name = r.child("name").text();
    rows.push_back(row);
  }
  SE3Chain chain = checked(c.child("dh"), [&] {
    return dh_chain(rows,
                    convention == "standard" ? DHConvention::standard : DHConvention::modified);
  });
  for (std::size_t k = 0; k < items.size(); ++k) {
    parse_error(items[k].child("joint_error"), chain.joints[k], u);
    chain.joints[k].link_error = parse_link_error(items[k].child("link_error"));
  }
  parse_q_list(c.child("q"), chain, u);
  return chain;
}

SE3Chain parse_poe(const Field& c, const Units& u, std::string& description) {
  description = "poe";
  const Field p = c.required("poe");
  p.expect_map({"screws", "home", "joint_errors"});
  std::vector<Vector6d> screws;
  for (const auto& s : p.required("screws").items()) {
    const auto v = s.items();
    if (v.size() != 6) s.fail("must be a list of 6 numbers (rho, phi)");
    Vector6d screw;
    for (int i = 0; i < 6; ++i) screw[i] = v[static_cast<std::size_t>(i)].number();
    screws.push_back(screw);
  }
  if (screws.empty()) p.child("screws").fail("needs at least one screw");
  SE3Chain chain =
      checked(p.child("screws"), [&] { return poe_chain(screws, parse_pose(p.child("home"), u)); });
  if (const Field e = p.child("joint_errors"); e.present()) {
    const auto errors = e.items();
    if (errors.size() != chain.joints.size())
      e.fail("has " + std::to_string(errors.size()) + " entries, the chain has " +
             std::to_string(chain.joints.size()) + " joints");
    for (std::size_t k = 0; k < errors.size(); ++k) parse_error(errors[k], chain.joints[k], u);
  }
  parse_q_list(c.child("q"), chain, u);
  return chain;
}

SE3Chain parse_urdf(const Field& c, const Units& u, std::string& description) {
  const Field file = c.required("urdf");
  if (u.length != "m") c.fail("URDF lengths are metres: give units.length: m");
  const std::filesystem::path path = std::filesystem::path(file.text()).is_absolute()
                                         ? std::filesystem::path(file.text())
                                         : u.directory / file.text();
  description = "urdf " + file.text();
  const std::string base = c.required("base_link").text(), tip = c.required("tip_link").text();
  SE3Chain chain;
  try {
    chain = urdf_chain_from_file(path.string(), base, tip);
  } catch (const InvalidInput& e) {
    const std::string field = e.field();
    (field == "base_link" || field == "tip_link" ? c.child(field) : file).fail(e.what());
  }
  auto find = [&](const std::string& name, const Field& at) -> SE3Joint& {
    for (auto& j : chain.joints)
      if (j.name == name) return j;
    std::string list;
    for (const auto& j : chain.joints) list += (list.empty() ? "" : ", ") + j.name;
    at.fail("unknown joint '" + name + "' (moving joints from " + base + " to " + tip + ": " +
            list + ")");
  };
  if (const Field q = c.child("q"); q.present())
    for (const auto& [name, value] : q.entries()) {
      SE3Joint& j = find(name, value);
      j.q = value.number() * (j.type == SE3JointType::revolute ? u.angle_to_rad : 1.0);
    }
  if (const Field e = c.child("joint_errors"); e.present())
    for (const auto& [name, value] : e.entries()) parse_error(value, find(name, value), u);
  return chain;
}

}  // namespace

bool is_spatial_config(const YAML::Node& root) {
  if (!root.IsMap() || !root["chain"].IsDefined() || !root["chain"].IsMap()) return false;
  const YAML::Node chain = root["chain"];
  return chain["dh"].IsDefined() || chain["poe"].IsDefined() || chain["urdf"].IsDefined();
}

bool is_spatial_config_file(const std::filesystem::path& path) {
  try {
    // Read by our loader, not YAML::LoadFile: yaml-cpp leaks its stream buffer on a directory.
    return is_spatial_config(YAML::Load(read_config_file(path)));
  } catch (const std::exception&) {
    return false;
  }
}

SpatialRunConfig parse_spatial_config(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "",
                      "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return parse_spatial_config(root, source);
}

SpatialRunConfig parse_spatial_config(const YAML::Node& root, const std::string& source) {
  SpatialRunConfig config;
  config.source = source;
  const Field top(root, "", &config.source);
  if (!top.present()) throw ConfigError(source, "", "the file is empty");
  config_detail::check_structure(root, "", config.source);
  top.expect_map({"name", "units", "chain", "methods", "queries", "outputs", "threads",
                  "angle_density", "position_density"});
  if (top.child("name").present()) {
    config.name = top.child("name").text();
    if (config.name.empty() || config.name.find_first_of("/\\") != std::string::npos ||
        config.name == "." || config.name == "..")
      top.child("name").fail("must be a non-empty file stem without '/' or '\\'");
  }
  const Units u = config_detail::parse_units(top, source);
  config.angle_unit = u.angle;
  config.length_unit = u.length;

  const Field c = top.required("chain");
  const int forms = c.child("dh").present() + c.child("poe").present() + c.child("urdf").present();
  if (forms != 1) c.fail("needs exactly one of 'dh', 'poe' and 'urdf'");
  if (c.child("dh").present()) {
    c.expect_map({"dh", "convention", "q", "base", "tool"});
    config.chain = parse_dh(c, u, config.description);
  } else if (c.child("poe").present()) {
    c.expect_map({"poe", "q", "base", "tool"});
    config.chain = parse_poe(c, u, config.description);
  } else {
    c.expect_map({"urdf", "base_link", "tip_link", "q", "joint_errors", "base", "tool"});
    config.chain = parse_urdf(c, u, config.description);
  }
  config.chain.base = parse_pose(c.child("base"), u);
  config.chain.tool = parse_pose(c.child("tool"), u);
  config.chain.length_unit = u.length;
  checked(c, [&] {
    config.chain.validate();
    return 0;
  });

  if (const Field t = top.child("threads"); t.present())
    config.monte_carlo.threads = static_cast<int>(t.integer(0, 4096));
  const Field m = top.required("methods");
  m.expect_map({"monte_carlo", "gaussian", "so3_orientation"});
  {
    const Field mc = m.required("monte_carlo");
    mc.expect_map({"samples", "seed", "qmc"});
    if (mc.child("samples").present())
      config.monte_carlo.samples =
          static_cast<std::size_t>(mc.child("samples").integer(1000, 1'000'000'000));
    if (mc.child("seed").present())
      config.monte_carlo.seed =
          static_cast<std::uint64_t>(mc.child("seed").integer(0, (1LL << 53)));
    if (const Field q = mc.child("qmc"); q.present()) {
      q.expect_map({"replicates"});
      config.monte_carlo.points = SE3SamplingOptions::Points::sobol;
      if (q.child("replicates").present())
        config.monte_carlo.replicates =
            static_cast<std::size_t>(q.child("replicates").integer(2, 1024));
    }
  }
  if (const Field g = m.child("gaussian"); g.present())
    for (const auto& o : g.items()) {
      const std::string order = o.choice({"first", "second", "fourth"});
      config.gaussian_orders.push_back(order == "first"    ? SE3GaussianOrder::first
                                       : order == "second" ? SE3GaussianOrder::second
                                                           : SE3GaussianOrder::fourth);
    }
  if (const Field s = m.child("so3_orientation"); s.present()) {
    s.expect_map({"band_limit", "axis_map"});
    config.so3_band_limit = static_cast<int>(s.required("band_limit").integer(1, 256));
    if (s.child("axis_map").present()) config.so3_axis_map = s.child("axis_map").boolean();
    checked(s, [&] { return orientation_factors(config.chain).size(); });
  }
  if (const Field a = top.child("angle_density"); a.present()) {
    a.expect_map({"bins", "max"});
    if (a.child("bins").present())
      config.angle_bins = static_cast<std::size_t>(a.child("bins").integer(2, 4096));
    if (a.child("max").present()) {
      const double v = a.child("max").positive() * u.angle_to_rad;
      if (v > std::numbers::pi) a.child("max").fail("must be <= 180 deg (pi rad)");
      config.angle_max = v;
    }
  }
  if (const Field pd = top.child("position_density"); pd.present()) {
    pd.expect_map({"cells", "half_width", "radii", "regions"});
    auto& d = config.position_density;
    if (const Field c3 = pd.child("cells"); c3.present()) {
      const auto items = c3.items();
      if (items.size() != 3) c3.fail("must be a list of 3 cell counts (x, y, z)");
      for (std::size_t a = 0; a < 3; ++a)
        d.cells[a] = static_cast<std::size_t>(items[a].integer(1, 1024));
      if (static_cast<double>(d.cells[0]) * static_cast<double>(d.cells[1]) *
              static_cast<double>(d.cells[2]) >
          static_cast<double>(1u << 20))
        c3.fail("at most 2^20 cells in all");
    }
    if (const Field h = pd.child("half_width"); h.present()) {
      const Eigen::Vector3d v = h.vector3(1.0);
      if (!(v.minCoeff() > 0.0)) h.fail("must be 3 lengths > 0");
      d.half_width = v;
    }
    auto probabilities = [](const Field& f) {
      std::vector<double> out;
      for (const auto& item : f.items()) {
        const double p = item.number();
        if (!(p > 0.0 && p < 1.0)) item.fail("must lie in (0, 1)");
        out.push_back(p);
      }
      return out;
    };
    if (pd.child("radii").present()) d.radii = probabilities(pd.child("radii"));
    if (pd.child("regions").present()) d.regions = probabilities(pd.child("regions"));
  }
  if (const Field q = top.child("queries"); q.present())
    for (const auto& item : q.items()) {
      item.expect_map({"eps", "delta", "centre"});
      SpatialQuery query;
      query.eps = item.required("eps").positive();
      if (item.child("delta").present()) {
        const double d = item.child("delta").positive() * u.angle_to_rad;
        if (d > std::numbers::pi) item.child("delta").fail("must be <= 180 deg (pi rad)");
        query.delta = d;
      }
      if (item.child("centre").present()) query.centre = item.child("centre").vector3(1.0);
      config.queries.push_back(query);
    }
  if (const Field o = top.child("outputs"); o.present()) {
    o.expect_map({"npy", "png", "report"});
    if (o.child("npy").present()) config.npy = o.child("npy").boolean();
    if (o.child("png").present()) config.png = o.child("png").boolean();
    if (o.child("report").present()) config.report = o.child("report").boolean();
  }
  return config;
}

SpatialRunConfig load_spatial_config(const std::filesystem::path& path) {
  return parse_spatial_config(read_config_file(path), path.string());
}

}  // namespace kinerr
