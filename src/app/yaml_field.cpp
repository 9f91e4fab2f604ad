// The YAML accessor of the configuration readers (src/app/yaml_field.hpp).
#include "app/yaml_field.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

namespace kinerr::config_detail {

namespace {

/// .nan, .inf, -.Inf, nan, infinity, ... in any case: YAML's and C's spellings of non-finite
/// values.
bool non_finite_spelling(std::string text) {
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.erase(0, 1);
  if (!text.empty() && text[0] == '.') text.erase(0, 1);
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return text == "nan" || text == "inf" || text == "infinity";
}

bool is_integer_literal(const std::string& text) {
  const std::size_t digits = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  return text.size() > digits &&
         std::all_of(text.begin() + static_cast<std::ptrdiff_t>(digits), text.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

void Field::fail(const std::string& problem) const {
  std::string where = path_.empty() ? std::string("(top level)") : path_;
  if (lines_ == Lines::add && node_.IsDefined() && node_.Mark().line >= 0)
    where += " (line " + std::to_string(node_.Mark().line + 1) + ")";
  throw ConfigError(*source_, where, problem);
}

Field Field::child(const std::string& key) const {
  return {present() && node_.IsMap() ? node_[key] : YAML::Node(YAML::NodeType::Undefined),
          path_.empty() ? key : path_ + "." + key, source_, lines_};
}

Field Field::required(const std::string& key) const {
  if (present() && !node_.IsMap()) fail("must be a mapping (key: value), got " + kind());
  Field f = child(key);
  if (!f.present())
    Field(node_, f.path_, source_, lines_).fail("missing required key '" + key + "'");
  return f;
}

std::string Field::kind() const {
  if (node_.IsSequence()) return "a list";
  if (node_.IsMap()) return "a mapping";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  return "nothing";
}

void Field::expect_keys(const std::vector<const char*>& allowed) const {
  if (!node_.IsMap()) fail("must be a mapping (key: value), got " + kind());
  std::set<std::string> ok(allowed.begin(), allowed.end());
  for (const auto& item : node_) {
    const auto key = item.first.as<std::string>();
    if (!ok.count(key)) {
      std::string list;
      for (const auto& a : ok) list += (list.empty() ? "" : ", ") + a;
      Field(item.first, path_.empty() ? key : path_ + "." + key, source_, lines_)
          .fail("unknown key (allowed: " + list + ")");
    }
  }
}

std::vector<Field> Field::items() const {
  if (!node_.IsSequence()) fail("must be a list, got " + kind());
  std::vector<Field> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.emplace_back(node_[i], path_ + "[" + std::to_string(i) + "]", source_, lines_);
  return out;
}

std::vector<std::pair<std::string, Field>> Field::entries() const {
  if (!node_.IsMap()) fail("must be a mapping (name: value), got " + kind());
  std::vector<std::pair<std::string, Field>> out;
  for (const auto& item : node_) {
    const std::string key = item.first.Scalar();
    out.emplace_back(key, Field(item.second, path_ + "." + key, source_, lines_));
  }
  return out;
}

double Field::number() const {
  if (!node_.IsScalar()) fail("must be a number, got " + kind());
  const auto& text = node_.Scalar();
  if (quoted()) fail("must be a number, got the quoted string '" + text + "'");
  if (non_finite_spelling(text)) fail("must be a finite number, got '" + text + "'");
  std::istringstream in(text);
  in.imbue(std::locale::classic());
  double value = 0.0;
  if (!(in >> value)) {
    // num_get stores +-max on overflow (and fails): 1e999 is a number, but not a double.
    if (std::abs(value) == std::numeric_limits<double>::max())
      fail("must be a finite number, '" + text + "' overflows a double");
    fail("must be a number, got '" + text + "'");
  }
  if (!(in >> std::ws).eof()) fail("must be a number, got '" + text + "'");
  if (!std::isfinite(value)) fail("must be a finite number, got '" + text + "'");
  return value;
}

double Field::positive() const {
  const double v = number();
  if (!(v > 0.0)) fail("must be > 0, got " + node_.Scalar());
  return v;
}

double Field::non_negative() const {
  const double v = number();
  if (v < 0.0) fail("must be >= 0, got " + node_.Scalar());
  return v;
}

long long Field::integer(long long lo, long long hi) const {
  const auto range = [&] {
    fail("must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
         node_.Scalar());
  };
  // An integer literal is read exactly: through a double, 2^53 + 1 would silently become 2^53.
  if (node_.IsScalar() && !quoted() && is_integer_literal(node_.Scalar())) {
    const std::string& text = node_.Scalar();
    const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
    long long v = 0;
    const auto [end, error] = std::from_chars(begin, text.data() + text.size(), v);
    if (error != std::errc() || end != text.data() + text.size() || v < lo || v > hi) range();
    return v;
  }
  const double v = number();
  if (v != std::floor(v)) fail("must be an integer, got " + node_.Scalar());
  if (v < static_cast<double>(lo) || v > static_cast<double>(hi)) range();
  return static_cast<long long>(v);
}

std::string Field::text() const {
  if (!node_.IsScalar()) fail("must be a string, got " + kind());
  return node_.Scalar();
}

std::string Field::choice(std::initializer_list<const char*> options) const {
  const std::string value = text();
  std::string list;
  for (const char* o : options) {
    if (value == o) return value;
    list += (list.empty() ? "" : ", ") + std::string(o);
  }
  fail("unknown value '" + value + "' (expected one of: " + list + ")");
}

bool Field::boolean() const {
  if (!node_.IsScalar()) fail("must be true or false, got " + kind());
  const auto& s = node_.Scalar();
  if (quoted()) fail("must be true or false, got the quoted string '" + s + "'");
  if (s == "true" || s == "True" || s == "yes") return true;
  if (s == "false" || s == "False" || s == "no") return false;
  fail("must be true or false, got '" + s + "'");
}

std::pair<double, double> Field::interval() const {
  auto parts = items();
  if (parts.size() != 2) fail("must be a list [lo, hi]");
  const double lo = parts[0].number(), hi = parts[1].number();
  if (!(lo < hi)) fail("needs lo < hi");
  return {lo, hi};
}

Eigen::Vector3d Field::vector3(double scale) const {
  const auto parts = items();
  if (parts.size() != 3) fail("must be a list of 3 numbers");
  return {parts[0].number() * scale, parts[1].number() * scale, parts[2].number() * scale};
}

std::vector<double> numbers(const Field& f, double scale) {
  std::vector<double> out;
  if (f.present() && f.is_sequence()) {
    for (const auto& item : f.items()) out.push_back(item.number() * scale);
  } else {
    out.push_back(f.number() * scale);
  }
  return out;
}

void check_structure(const YAML::Node& node, const std::string& path, const std::string& source,
                     int depth) {
  constexpr int kMaxDepth = 64;
  if (depth > kMaxDepth)
    Field(node, path, &source)
        .fail("nested more than " + std::to_string(kMaxDepth) + " levels deep");
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& item : node) {
      if (!item.first.IsScalar())
        Field(item.first, path, &source).fail("a key must be a name, not a list or a mapping");
      const std::string key = item.first.Scalar();
      const std::string child = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second)
        Field(item.first, child, &source).fail("duplicate key: given twice in one mapping");
      check_structure(item.second, child, source, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_structure(node[i], path + "[" + std::to_string(i) + "]", source, depth + 1);
  }
}

Units parse_units(const Field& top, const std::string& source) {
  // Units are stated, never assumed: every number of the file and of every output carries them.
  const Field u = top.required("units");
  u.expect_map({"length", "angle"});
  Units units;
  units.length = u.required("length").choice({"m", "mm", "cm", "um", "in", "ft", "unit"});
  units.angle = u.required("angle").choice({"deg", "rad"});
  units.angle_to_rad = units.angle == "deg" ? std::numbers::pi / 180.0 : 1.0;
  const std::filesystem::path source_path(source);
  units.directory =
      source_path.has_parent_path() ? source_path.parent_path() : std::filesystem::path(".");
  return units;
}

}  // namespace kinerr::config_detail
