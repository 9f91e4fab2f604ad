#pragma once
// The YAML accessor of every configuration reader (app-private: config.cpp, config_chain.cpp,
// spatial_config.cpp, sweep.cpp). A Field is a node with its dotted path, so that every message
// names the field ("SOURCE: chain.links[0].length (line 4): must be a number, got 'long'"); one
// class decides the types, ranges and their wording for every schema (docs/validation.md).
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <initializer_list>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kinerr/core/errors.hpp"

namespace kinerr::config_detail {

class Field {
 public:
  /// Whether messages add the node's "(line N)": the sweep section's messages name the field
  /// alone (docs/config.md quotes them so).
  enum class Lines { add, omit };

  Field(YAML::Node node, std::string path, const std::string* source, Lines lines = Lines::add)
      : node_(std::move(node)), path_(std::move(path)), source_(source), lines_(lines) {}

  [[noreturn]] void fail(const std::string& problem) const;
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_sequence() const { return node_.IsSequence(); }
  const std::string& path() const { return path_; }
  const std::string& source() const { return *source_; }
  const YAML::Node& node() const { return node_; }

  Field child(const std::string& key) const;
  /// The child `key`. @throws ConfigError ("missing required key 'KEY'") if absent.
  Field required(const std::string& key) const;
  /// What the node is, for messages: "a list", "a mapping", "'TEXT'".
  std::string kind() const;
  /// A quoted ('3', "3") or !!str scalar: YAML's string, never a number or a boolean.
  bool quoted() const { return node_.Tag() == "!" || node_.Tag() == "tag:yaml.org,2002:str"; }
  /// Requires a mapping whose keys are all in `allowed` ("unknown key (allowed: ...)").
  void expect_map(std::initializer_list<const char*> allowed) const {
    expect_keys(std::vector<const char*>(allowed));
  }
  void expect_keys(const std::vector<const char*>& allowed) const;
  std::vector<Field> items() const;
  /// A mapping's (name, value) pairs in file order.
  std::vector<std::pair<std::string, Field>> entries() const;

  double number() const;
  double number_or(double fallback) const { return present() ? number() : fallback; }
  double positive() const;
  double non_negative() const;
  /// An integer in [lo, hi]; integer literals are read exactly (not through a double).
  long long integer(long long lo, long long hi) const;
  std::string text() const;
  std::string choice(std::initializer_list<const char*> options) const;
  bool boolean() const;
  /// [lo, hi] with lo < hi.
  std::pair<double, double> interval() const;
  /// A list of 3 numbers, each times `scale`.
  Eigen::Vector3d vector3(double scale) const;

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* source_;
  Lines lines_;
};

/// A number or a list of numbers, each times `scale`.
std::vector<double> numbers(const Field& f, double scale);

/// Keys are names and are given once: yaml-cpp keeps the first of two equal keys silently, and a
/// list or mapping as a key names no field. Also bounds the nesting (no schema nests past 8).
void check_structure(const YAML::Node& node, const std::string& path, const std::string& source,
                     int depth = 0);

/// units: the stated length and angle units, and the folder relative data files are read from.
struct Units {
  double angle_to_rad = std::numbers::pi / 180.0;
  std::string length = "m", angle = "deg";
  std::filesystem::path directory;
};
/// Reads `units: {length, angle}` (both required); data files are relative to `source`'s folder.
Units parse_units(const Field& top, const std::string& source);

/// Runs `make`, turning a library InvalidInput into a ConfigError at `f` ("name: rule" at the
/// field "name" is not named twice).
template <class Make>
auto checked(const Field& f, Make&& make) {
  try {
    return make();
  } catch (const InvalidInput& e) {
    const std::string& path = f.path();
    const bool same =
        path.size() >= e.field().size() &&
        path.compare(path.size() - e.field().size(), e.field().size(), e.field()) == 0;
    f.fail(same ? std::string(e.what()).substr(e.field().size() + 2) : std::string(e.what()));
  }
}

}  // namespace kinerr::config_detail
