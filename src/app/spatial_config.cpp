// Spatial `kinerr run` configurations (docs/config.md, "Spatial arms").
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "kinerr/app/config.hpp"
#include "kinerr/app/spatial.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se3/urdf.hpp"

namespace kinerr {

namespace {

/// A node with its dotted path (the SE(2) parser's Field, reduced to what this schema needs).
class Node {
 public:
  Node(YAML::Node node, std::string path, const std::string* source)
      : node_(std::move(node)), path_(std::move(path)), source_(source) {}
  [[noreturn]] void fail(const std::string& problem) const {
    std::string where = path_.empty() ? std::string("(top level)") : path_;
    if (node_.IsDefined() && node_.Mark().line >= 0)
      where += " (line " + std::to_string(node_.Mark().line + 1) + ")";
    throw ConfigError(*source_, where, problem);
  }
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  const YAML::Node& yaml() const { return node_; }
  const std::string& path() const { return path_; }
  const std::string& source() const { return *source_; }
  Node child(const std::string& key) const {
    return {present() && node_.IsMap() ? node_[key] : YAML::Node(YAML::NodeType::Undefined),
            path_.empty() ? key : path_ + "." + key, source_};
  }
  Node required(const std::string& key) const {
    if (present() && !node_.IsMap()) fail("must be a mapping (key: value)");
    Node n = child(key);
    if (!n.present()) Node(node_, n.path_, source_).fail("missing required key '" + key + "'");
    return n;
  }
  void keys(std::initializer_list<const char*> allowed) const {
    if (!node_.IsMap()) fail("must be a mapping (key: value)");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    std::set<std::string> seen;
    for (const auto& item : node_) {
      const std::string key = item.first.IsScalar() ? item.first.Scalar() : std::string("?");
      Node k(item.first, path_.empty() ? key : path_ + "." + key, source_);
      if (!item.first.IsScalar()) k.fail("a key must be a name");
      if (!ok.count(key)) {
        std::string list;
        for (const auto& a : ok) list += (list.empty() ? "" : ", ") + a;
        k.fail("unknown key (allowed: " + list + ")");
      }
      if (!seen.insert(key).second) k.fail("duplicate key: given twice in one mapping");
    }
  }
  std::vector<Node> items() const {
    if (!node_.IsSequence()) fail("must be a list");
    std::vector<Node> out;
    for (std::size_t i = 0; i < node_.size(); ++i)
      out.emplace_back(node_[i], path_ + "[" + std::to_string(i) + "]", source_);
    return out;
  }
  std::vector<std::pair<std::string, Node>> entries() const {
    if (!node_.IsMap()) fail("must be a mapping (name: value)");
    std::vector<std::pair<std::string, Node>> out;
    for (const auto& item : node_) {
      const std::string key = item.first.Scalar();
      out.emplace_back(key, Node(item.second, path_ + "." + key, source_));
    }
    return out;
  }
  double number() const {
    if (!node_.IsScalar()) fail("must be a number");
    const std::string& text = node_.Scalar();
    const bool quoted = node_.Tag() == "!" || node_.Tag() == "tag:yaml.org,2002:str";
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    double v = 0.0;
    std::string lower;
    for (const char ch : text)
      lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      fail("must be a finite number, got '" + text + "'");
    if (quoted || !(in >> v) || !(in >> std::ws).eof())
      fail("must be a number, got '" + text + "'");
    if (!std::isfinite(v)) fail("must be a finite number, got '" + text + "'");
    return v;
  }
  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be > 0, got " + node_.Scalar());
    return v;
  }
  long long integer(long long lo, long long hi) const {
    const double v = number();
    if (v != std::floor(v) || v < static_cast<double>(lo) || v > static_cast<double>(hi))
      fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
           node_.Scalar());
    return static_cast<long long>(v);
  }
  std::string text() const {
    if (!node_.IsScalar()) fail("must be a string");
    return node_.Scalar();
  }
  std::string choice(std::initializer_list<const char*> options) const {
    const std::string value = text();
    std::string list;
    for (const char* o : options) {
      if (value == o) return value;
      list += (list.empty() ? "" : ", ") + std::string(o);
    }
    fail("unknown value '" + value + "' (expected one of: " + list + ")");
  }
  bool boolean() const {
    const std::string s = text();
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
    fail("must be true or false, got '" + s + "'");
  }
  Eigen::Vector3d vector3(double scale) const {
    const auto parts = items();
    if (parts.size() != 3) fail("must be a list of 3 numbers");
    return {parts[0].number() * scale, parts[1].number() * scale, parts[2].number() * scale};
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* source_;
};

struct Units {
  std::string length = "m", angle = "deg";
  double angle_to_rad = std::numbers::pi / 180.0;
  std::filesystem::path directory = ".";
};

template <class Make>
auto checked(const Node& n, Make&& make) {
  try {
    return make();
  } catch (const InvalidInput& e) {
    n.fail(e.what());
  }
}

/// {xyz: [..] (length unit), rpy: [..] (angle unit; R = Rz(yaw) Ry(pitch) Rx(roll))}.
SE3 parse_pose(const Node& n, const Units& u) {
  if (!n.present()) return SE3::identity();
  n.keys({"xyz", "rpy"});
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
void parse_error(const Node& n, SE3Joint& joint, const Units& u) {
  if (!n.present()) return;
  if (joint.type == SE3JointType::prismatic) {
    const std::string family = n.child("family").present() ? n.child("family").text() : "";
    if (family != "normal" && family != "uniform" && family != "exact")
      n.fail("a prismatic joint's error is a length (family normal or uniform, in " + u.length +
             "), got family '" + family + "'");
    if (family == "exact") return;
    joint.length_error = parse_length_error_node(n.yaml(), n.path(), n.source());
    return;
  }
  if (n.child("family").present() && n.child("family").text() == "normal")
    n.fail(
        "a revolute joint's error is an angle: family 'normal' is a length family (use "
        "wrapped_normal)");
  joint.angle_error = parse_angle_error_node(n.yaml(), n.path(), n.source(), u.angle, u.directory);
}

/// 6-D link error: {mean: [6], covariance: 6x6 list} in (rho, phi) order, rho in the length unit,
/// phi in rad (exponential coordinates are not converted).
std::shared_ptr<const SE3LinkError> parse_link_error(const Node& n) {
  if (!n.present()) return nullptr;
  n.keys({"mean", "covariance"});
  Vector6d mean = Vector6d::Zero();
  if (n.child("mean").present()) {
    const auto m = n.child("mean").items();
    if (m.size() != 6) n.child("mean").fail("must be a list of 6 numbers (rho, phi)");
    for (int i = 0; i < 6; ++i) mean[i] = m[static_cast<std::size_t>(i)].number();
  }
  const Node c = n.required("covariance");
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

SE3JointType parse_type(const Node& n) {
  if (!n.present()) return SE3JointType::revolute;
  return n.choice({"revolute", "prismatic"}) == "revolute" ? SE3JointType::revolute
                                                           : SE3JointType::prismatic;
}

/// q as a list, one per joint (angle unit for revolute, length unit for prismatic joints).
void parse_q_list(const Node& n, SE3Chain& chain, const Units& u) {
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

SE3Chain parse_dh(const Node& c, const Units& u, std::string& description) {
  const std::string convention = c.child("convention").present()
                                     ? c.child("convention").choice({"standard", "modified"})
                                     : "standard";
  description = "dh " + convention;
  std::vector<DHRow> rows;
  const auto items = c.required("dh").items();
  if (items.empty()) c.child("dh").fail("needs at least one row");
  for (const auto& r : items) {
    r.keys({"a", "alpha", "d", "theta", "type", "name", "joint_error", "link_error"});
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

SE3Chain parse_poe(const Node& c, const Units& u, std::string& description) {
  description = "poe";
  const Node p = c.required("poe");
  p.keys({"screws", "home", "joint_errors"});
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
  if (const Node e = p.child("joint_errors"); e.present()) {
    const auto errors = e.items();
    if (errors.size() != chain.joints.size())
      e.fail("has " + std::to_string(errors.size()) + " entries, the chain has " +
             std::to_string(chain.joints.size()) + " joints");
    for (std::size_t k = 0; k < errors.size(); ++k) parse_error(errors[k], chain.joints[k], u);
  }
  parse_q_list(c.child("q"), chain, u);
  return chain;
}

SE3Chain parse_urdf(const Node& c, const Units& u, std::string& description) {
  const Node file = c.required("urdf");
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
  auto find = [&](const std::string& name, const Node& at) -> SE3Joint& {
    for (auto& j : chain.joints)
      if (j.name == name) return j;
    std::string list;
    for (const auto& j : chain.joints) list += (list.empty() ? "" : ", ") + j.name;
    at.fail("unknown joint '" + name + "' (moving joints from " + base + " to " + tip + ": " +
            list + ")");
  };
  if (const Node q = c.child("q"); q.present())
    for (const auto& [name, value] : q.entries()) {
      SE3Joint& j = find(name, value);
      j.q = value.number() * (j.type == SE3JointType::revolute ? u.angle_to_rad : 1.0);
    }
  if (const Node e = c.child("joint_errors"); e.present())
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
  const Node top(root, "", &config.source);
  if (!top.present()) throw ConfigError(source, "", "the file is empty");
  top.keys({"name", "units", "chain", "methods", "queries", "outputs", "threads", "angle_density"});
  if (top.child("name").present()) {
    config.name = top.child("name").text();
    if (config.name.empty() || config.name.find_first_of("/\\") != std::string::npos ||
        config.name == "." || config.name == "..")
      top.child("name").fail("must be a non-empty file stem without '/' or '\\'");
  }
  Units u;
  {
    const Node n = top.required("units");
    n.keys({"length", "angle"});
    u.length = n.required("length").choice({"m", "mm", "cm", "um", "in", "ft", "unit"});
    u.angle = n.required("angle").choice({"deg", "rad"});
    u.angle_to_rad = u.angle == "deg" ? std::numbers::pi / 180.0 : 1.0;
    const std::filesystem::path p(source);
    u.directory = p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
  }
  config.angle_unit = u.angle;
  config.length_unit = u.length;

  const Node c = top.required("chain");
  const int forms = c.child("dh").present() + c.child("poe").present() + c.child("urdf").present();
  if (forms != 1) c.fail("needs exactly one of 'dh', 'poe' and 'urdf'");
  if (c.child("dh").present()) {
    c.keys({"dh", "convention", "q", "base", "tool"});
    config.chain = parse_dh(c, u, config.description);
  } else if (c.child("poe").present()) {
    c.keys({"poe", "q", "base", "tool"});
    config.chain = parse_poe(c, u, config.description);
  } else {
    c.keys({"urdf", "base_link", "tip_link", "q", "joint_errors", "base", "tool"});
    config.chain = parse_urdf(c, u, config.description);
  }
  config.chain.base = parse_pose(c.child("base"), u);
  config.chain.tool = parse_pose(c.child("tool"), u);
  config.chain.length_unit = u.length;
  checked(c, [&] {
    config.chain.validate();
    return 0;
  });

  if (const Node t = top.child("threads"); t.present())
    config.monte_carlo.threads = static_cast<int>(t.integer(0, 4096));
  const Node m = top.required("methods");
  m.keys({"monte_carlo", "gaussian", "so3_orientation"});
  {
    const Node mc = m.required("monte_carlo");
    mc.keys({"samples", "seed", "qmc"});
    if (mc.child("samples").present())
      config.monte_carlo.samples =
          static_cast<std::size_t>(mc.child("samples").integer(1000, 1'000'000'000));
    if (mc.child("seed").present())
      config.monte_carlo.seed =
          static_cast<std::uint64_t>(mc.child("seed").integer(0, (1LL << 53)));
    if (const Node q = mc.child("qmc"); q.present()) {
      q.keys({"replicates"});
      config.monte_carlo.points = SE3SamplingOptions::Points::sobol;
      if (q.child("replicates").present())
        config.monte_carlo.replicates =
            static_cast<std::size_t>(q.child("replicates").integer(2, 1024));
    }
  }
  if (const Node g = m.child("gaussian"); g.present())
    for (const auto& o : g.items()) {
      const std::string order = o.choice({"first", "second", "fourth"});
      config.gaussian_orders.push_back(order == "first"    ? SE3GaussianOrder::first
                                       : order == "second" ? SE3GaussianOrder::second
                                                           : SE3GaussianOrder::fourth);
    }
  if (const Node s = m.child("so3_orientation"); s.present()) {
    s.keys({"band_limit"});
    config.so3_band_limit = static_cast<int>(s.required("band_limit").integer(1, 256));
    checked(s, [&] { return orientation_factors(config.chain).size(); });
  }
  if (const Node a = top.child("angle_density"); a.present()) {
    a.keys({"bins", "max"});
    if (a.child("bins").present())
      config.angle_bins = static_cast<std::size_t>(a.child("bins").integer(2, 4096));
    if (a.child("max").present()) {
      const double v = a.child("max").positive() * u.angle_to_rad;
      if (v > std::numbers::pi) a.child("max").fail("must be <= 180 deg (pi rad)");
      config.angle_max = v;
    }
  }
  if (const Node q = top.child("queries"); q.present())
    for (const auto& item : q.items()) {
      item.keys({"eps", "delta", "centre"});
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
  if (const Node o = top.child("outputs"); o.present()) {
    o.keys({"npy", "png", "report"});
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
