#include "kinerr/app/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include "kinerr/app/csv.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/link_error.hpp"

namespace kinerr {

namespace {

/// .nan, .inf, -.Inf, nan, infinity, ... in any case: YAML's and C's spellings of non-finite values.
bool non_finite_spelling(std::string text) {
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.erase(0, 1);
  if (!text.empty() && text[0] == '.') text.erase(0, 1);
  std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return std::tolower(c); });
  return text == "nan" || text == "inf" || text == "infinity";
}

bool is_integer_literal(const std::string& text) {
  const std::size_t digits = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  return text.size() > digits &&
         std::all_of(text.begin() + static_cast<std::ptrdiff_t>(digits), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// A YAML node together with its dotted path, so that every error names the field.
class Field {
 public:
  Field(YAML::Node node, std::string path, const std::string* source)
      : node_(std::move(node)), path_(std::move(path)), source_(source) {}

  [[noreturn]] void fail(const std::string& problem) const {
    std::string where = path_.empty() ? std::string("(top level)") : path_;
    if (node_.IsDefined() && node_.Mark().line >= 0)
      where += " (line " + std::to_string(node_.Mark().line + 1) + ")";
    throw ConfigError(*source_, where, problem);
  }
  bool present() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  const std::string& path() const { return path_; }

  Field child(const std::string& key) const {
    return {present() && node_.IsMap() ? node_[key] : YAML::Node(YAML::NodeType::Undefined),
            path_.empty() ? key : path_ + "." + key, source_};
  }
  Field required(const std::string& key) const {
    if (present() && !node_.IsMap()) fail("must be a mapping (key: value), got " + kind());
    Field f = child(key);
    if (!f.present()) Field(node_, f.path_, source_).fail("missing required key '" + key + "'");
    return f;
  }
  /// What the node is, for messages: "a list", "a mapping", "'TEXT'".
  std::string kind() const {
    if (node_.IsSequence()) return "a list";
    if (node_.IsMap()) return "a mapping";
    if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
    return "nothing";
  }
  /// A quoted ('3', "3") or !!str scalar: YAML's string, never a number or a boolean.
  bool quoted() const { return node_.Tag() == "!" || node_.Tag() == "tag:yaml.org,2002:str"; }
  /// Requires a mapping whose keys are all in `allowed`.
  void expect_map(std::initializer_list<const char*> allowed) const {
    expect_keys(std::vector<const char*>(allowed));
  }
  void expect_keys(const std::vector<const char*>& allowed) const {
    if (!node_.IsMap()) fail("must be a mapping (key: value), got " + kind());
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& item : node_) {
      const auto key = item.first.as<std::string>();
      if (!ok.count(key)) {
        std::string list;
        for (const auto& a : ok) list += (list.empty() ? "" : ", ") + a;
        Field(item.first, path_.empty() ? key : path_ + "." + key, source_)
            .fail("unknown key (allowed: " + list + ")");
      }
    }
  }
  bool is_sequence() const { return node_.IsSequence(); }
  std::vector<Field> items() const {
    if (!node_.IsSequence()) fail("must be a list, got " + kind());
    std::vector<Field> out;
    for (std::size_t i = 0; i < node_.size(); ++i)
      out.emplace_back(node_[i], path_ + "[" + std::to_string(i) + "]", source_);
    return out;
  }

  double number() const {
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
  double number_or(double fallback) const { return present() ? number() : fallback; }
  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be > 0, got " + node_.Scalar());
    return v;
  }
  double non_negative() const {
    const double v = number();
    if (v < 0.0) fail("must be >= 0, got " + node_.Scalar());
    return v;
  }
  long long integer(long long lo, long long hi) const {
    const auto range = [&] {
      fail("must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + node_.Scalar());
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
  std::string text() const {
    if (!node_.IsScalar()) fail("must be a string, got " + kind());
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
    if (!node_.IsScalar()) fail("must be true or false, got " + kind());
    const auto& s = node_.Scalar();
    if (quoted()) fail("must be true or false, got the quoted string '" + s + "'");
    if (s == "true" || s == "True" || s == "yes") return true;
    if (s == "false" || s == "False" || s == "no") return false;
    fail("must be true or false, got '" + s + "'");
  }
  /// [lo, hi] with lo < hi.
  std::pair<double, double> interval() const {
    auto parts = items();
    if (parts.size() != 2) fail("must be a list [lo, hi]");
    const double lo = parts[0].number(), hi = parts[1].number();
    if (!(lo < hi)) fail("needs lo < hi");
    return {lo, hi};
  }

 private:
  YAML::Node node_;
  std::string path_;
  const std::string* source_;
};

/// Keys are names and are given once: yaml-cpp keeps the first of two equal keys silently, and a
/// list or mapping as a key names no field. Also bounds the nesting (no schema nests past 8).
void check_structure(const YAML::Node& node, const std::string& path, const std::string& source, int depth = 0) {
  constexpr int kMaxDepth = 64;
  if (depth > kMaxDepth) Field(node, path, &source).fail("nested more than " + std::to_string(kMaxDepth) + " levels deep");
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (const auto& item : node) {
      if (!item.first.IsScalar()) Field(item.first, path, &source).fail("a key must be a name, not a list or a mapping");
      const std::string key = item.first.Scalar();
      const std::string child = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) Field(item.first, child, &source).fail("duplicate key: given twice in one mapping");
      check_structure(item.second, child, source, depth + 1);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      check_structure(node[i], path + "[" + std::to_string(i) + "]", source, depth + 1);
  }
}

struct Units {
  double angle_to_rad = std::numbers::pi / 180.0;
  std::string length = "m", angle = "deg";
  std::filesystem::path directory;  ///< relative data-file paths are read from here
};

/// Runs `make`, turning a library InvalidInput into a ConfigError at `f`.
template <class Make>
auto checked(const Field& f, Make&& make) {
  try {
    return make();
  } catch (const InvalidInput& e) {
    // "name: rule" at the field "name" would name it twice.
    const std::string& path = f.path();
    const bool same = path.size() >= e.field().size() && path.compare(path.size() - e.field().size(), e.field().size(), e.field()) == 0;
    f.fail(same ? std::string(e.what()).substr(e.field().size() + 2) : std::string(e.what()));
  }
}

/// A number or a list of numbers, each scaled.
std::vector<double> numbers(const Field& f, double scale) {
  std::vector<double> out;
  if (f.present() && f.is_sequence()) {
    for (const auto& item : f.items()) out.push_back(item.number() * scale);
  } else {
    out.push_back(f.number() * scale);
  }
  return out;
}

std::filesystem::path data_path(const Field& f, const Units& units) {
  const std::filesystem::path path(f.text());
  return path.is_absolute() ? path : units.directory / path;
}

AngleErrorModelPtr parse_joint_error_with(const Field& f, const Units& units, std::vector<const char*> extra);

/// Measured angle errors: `samples: [..]` in the angle unit, or `file:` (CSV, `column:` or the
/// first column).
std::vector<double> angle_samples(const Field& f, const Units& units) {
  if (f.child("samples").present()) {
    if (f.child("file").present()) f.child("file").fail("give either samples or file, not both");
    if (f.child("column").present()) f.child("column").fail("selects a column of a file: give it with file, not samples");
    const Field list = f.child("samples");
    auto values = numbers(list, units.angle_to_rad);
    if (values.empty()) list.fail("needs at least one measured value");
    return values;
  }
  const Field file = f.required("file");
  const CsvTable table = checked(file, [&] { return read_csv(data_path(file, units), "file"); });
  const std::size_t column = f.child("column").present()
                                 ? checked(f.child("column"), [&] { return table.column(f.child("column").text(), "column"); })
                                 : 0;
  std::vector<double> values;
  for (const auto& row : table.rows) values.push_back(row[column] * units.angle_to_rad);
  return values;
}

/// One family with its parameters; `extra` are keys the caller handles (offset, weight).
AngleErrorModelPtr parse_family(const Field& f, const Units& units, const std::vector<const char*>& extra) {
  const std::string family = f.required("family").choice({"exact", "wrapped_normal", "wrapped_normal_paper_eq9", "von_mises",
                                                          "uniform", "wrapped_cauchy", "mixture", "empirical"});
  auto keys = [&](std::initializer_list<const char*> own) {
    std::vector<const char*> all(own);
    all.insert(all.end(), extra.begin(), extra.end());
    f.expect_keys(all);
  };
  auto exactly_one = [&](const char* a, const char* b) {
    if (f.child(a).present() == f.child(b).present()) f.fail(std::string("needs exactly one of '") + a + "' and '" + b + "'");
    return f.child(a).present();
  };
  if (family == "exact") {
    keys({"family"});
    return nullptr;
  }
  if (family == "wrapped_normal") {
    keys({"family", "stddev"});
    const double stddev = f.required("stddev").positive() * units.angle_to_rad;
    return std::make_shared<WrappedNormal>(WrappedNormal::standard(stddev));
  }
  if (family == "wrapped_normal_paper_eq9") {
    keys({"family", "sigma2"});
    // The paper's parameter is in rad^2 whatever the angle unit of the file.
    return std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(f.required("sigma2").positive()));
  }
  if (family == "von_mises") {
    keys({"family", "kappa", "stddev"});
    // kappa in 1/rad^2; or the equivalent standard deviation s (angle unit), kappa = 1/s^2.
    const double kappa = exactly_one("kappa", "stddev")
                             ? f.child("kappa").positive()
                             : 1.0 / std::pow(f.child("stddev").positive() * units.angle_to_rad, 2);
    return checked(f.child(f.child("kappa").present() ? "kappa" : "stddev"),
                   [&] { return std::make_shared<VonMises>(kappa); });
  }
  if (family == "uniform") {
    keys({"family", "width"});
    const Field w = f.required("width");
    const double width = w.positive() * units.angle_to_rad;
    return checked(w, [&] { return std::make_shared<UniformBacklash>(width); });
  }
  if (family == "wrapped_cauchy") {
    keys({"family", "scale", "rho"});
    if (exactly_one("scale", "rho")) {
      const double gamma = f.child("scale").positive() * units.angle_to_rad;
      return std::make_shared<WrappedCauchy>(WrappedCauchy::from_scale(gamma));
    }
    const Field r = f.child("rho");
    const double rho = r.number();
    return checked(r, [&] { return std::make_shared<WrappedCauchy>(WrappedCauchy::from_rho(rho)); });
  }
  if (family == "mixture") {
    keys({"family", "components"});
    const Field list = f.required("components");
    std::vector<MixtureAngleError::Component> parts;
    for (const auto& c : list.items()) {
      const double weight = c.required("weight").positive();
      AngleErrorModelPtr model = parse_joint_error_with(c, units, {"weight"});
      // An exact component is a point mass at zero: a uniform of zero width is not a density.
      if (!model) c.child("family").fail("a mixture component needs a density (not 'exact')");
      parts.push_back({weight, std::move(model)});
    }
    if (parts.empty()) list.fail("needs at least one component");
    double sum = 0.0;
    for (const auto& part : parts) sum += part.weight;
    if (!(std::abs(sum - 1.0) <= MixtureAngleError::kWeightSumTolerance))
      list.fail("weights must sum to 1, they sum to " + std::to_string(sum));
    return checked(list, [&] { return std::make_shared<MixtureAngleError>(parts); });
  }
  keys({"family", "samples", "file", "column", "bandwidth"});
  const std::vector<double> samples = angle_samples(f, units);
  const double bandwidth = f.child("bandwidth").present() ? f.child("bandwidth").positive() * units.angle_to_rad : 0.0;
  return checked(f, [&] { return std::make_shared<EmpiricalAngleError>(samples, bandwidth); });
}

AngleErrorModelPtr parse_joint_error_with(const Field& f, const Units& units, std::vector<const char*> extra) {
  extra.push_back("offset");
  AngleErrorModelPtr model = parse_family(f, units, extra);
  if (const Field o = f.child("offset"); o.present()) {
    const double offset = o.number() * units.angle_to_rad;
    if (!model) o.fail("an exact joint has no error to shift; use nominal_angle");
    if (offset != 0.0) model = std::make_shared<ShiftedAngleError>(std::move(model), offset);
  }
  return model;
}

AngleErrorModelPtr parse_joint_error(const Field& f, const Units& units) {
  if (!f.present()) return nullptr;
  return parse_joint_error_with(f, units, {});
}

LengthErrorModelPtr parse_length_error(const Field& f) {
  if (!f.present()) return nullptr;
  const std::string family = f.required("family").choice({"normal", "uniform"});
  if (family == "normal") {
    f.expect_map({"family", "stddev"});
    return std::make_shared<NormalLengthError>(f.required("stddev").positive());
  }
  f.expect_map({"family", "width"});
  return std::make_shared<UniformLengthError>(f.required("width").positive());
}

/// Measured end-frame errors: `samples: [[x, y, theta], ...]` or `file:` (CSV with columns x, y,
/// theta, or the first three), lengths in the length unit, theta in the angle unit.
FrameErrorSamplesPtr parse_frame_error(const Field& f, const Units& units) {
  if (!f.present()) return nullptr;
  f.expect_map({"samples", "file", "smoothing"});
  auto out = std::make_shared<FrameErrorSamples>();
  auto add = [&](double x, double y, double theta) { out->samples.emplace_back(x, y, theta * units.angle_to_rad); };
  if (f.child("samples").present() == f.child("file").present()) f.fail("needs exactly one of 'samples' and 'file'");
  if (const Field list = f.child("samples"); list.present()) {
    for (const auto& item : list.items()) {
      const auto xyz = item.items();
      if (xyz.size() != 3) item.fail("must be a list [x, y, theta]");
      add(xyz[0].number(), xyz[1].number(), xyz[2].number());
    }
    if (out->samples.empty()) list.fail("needs at least one measured frame");
    out->source = "inline";
  } else {
    const Field file = f.child("file");
    const CsvTable table = checked(file, [&] { return read_csv(data_path(file, units), "file"); });
    std::size_t cx = 0, cy = 1, ct = 2;
    if (!table.header.empty()) {
      cx = checked(file, [&] { return table.column("x", "file"); });
      cy = checked(file, [&] { return table.column("y", "file"); });
      ct = checked(file, [&] { return table.column("theta", "file"); });
    } else if (table.columns() < 3) {
      file.fail(table.source + " needs three columns x, y, theta");
    }
    for (const auto& row : table.rows) add(row[cx], row[cy], row[ct]);
    out->source = table.source;
  }
  if (const Field s = f.child("smoothing"); s.present()) {
    s.expect_map({"position", "angle"});
    if (s.child("position").present()) out->position_smoothing = s.child("position").non_negative();
    if (s.child("angle").present()) out->angle_smoothing = s.child("angle").non_negative() * units.angle_to_rad;
  }
  checked(f, [&] {
    out->validate();
    return 0;
  });
  return out;
}

SE2 parse_pose(const Field& f, const Units& units) {
  if (!f.present()) return SE2::identity();
  f.expect_map({"x", "y", "theta"});
  return {f.child("x").number_or(0.0), f.child("y").number_or(0.0),
          f.child("theta").number_or(0.0) * units.angle_to_rad};
}

SE2Link parse_link(const Field& f, const Units& units) {
  f.expect_map({"length", "nominal_angle", "joint_error", "range", "length_error", "end_frame_error"});
  SE2Link link;
  link.length = f.required("length").non_negative();
  link.length_error = parse_length_error(f.child("length_error"));
  link.end_frame_error = parse_frame_error(f.child("end_frame_error"), units);
  if (const Field range = f.child("range"); range.present()) {
    // A joint range [min, max] (workspace densities): uniform over the range, i.e. nominal angle
    // the midpoint and a uniform backlash of the range's width.
    if (f.child("nominal_angle").present() || f.child("joint_error").present())
      range.fail("a range sets the nominal angle and the joint error; give neither with it");
    const auto [lo, hi] = range.interval();
    const double width = (hi - lo) * units.angle_to_rad;
    if (width > 2 * std::numbers::pi * (1.0 + 1e-12)) range.fail("spans more than a full turn");
    link.nominal_angle = 0.5 * (lo + hi) * units.angle_to_rad;
    link.joint_error = std::make_shared<UniformBacklash>(std::min(width, 2 * std::numbers::pi));
    return link;
  }
  link.nominal_angle = f.child("nominal_angle").number_or(0.0) * units.angle_to_rad;
  link.joint_error = parse_joint_error(f.child("joint_error"), units);
  return link;
}

SE2Chain parse_chain(const Field& f, const Units& units) {
  f.expect_map({"base", "tool", "links", "repeat"});
  SE2Chain chain;
  chain.length_unit = units.length;
  chain.base = parse_pose(f.child("base"), units);
  chain.tool = parse_pose(f.child("tool"), units);
  const auto links = f.required("links").items();
  if (links.empty()) f.required("links").fail("needs at least one link");
  std::vector<SE2Link> pattern;
  for (const auto& l : links) pattern.push_back(parse_link(l, units));
  const long long repeat = f.child("repeat").present() ? f.child("repeat").integer(1, 100000) : 1;
  // The repeated list is stored link by link: a long list repeated 100000 times would take
  // gigabytes before any check of the run (a fuzzing finding, tests/data/fuzz_regressions/).
  constexpr long long kMaxLinks = 100000;
  if (repeat * static_cast<long long>(pattern.size()) > kMaxLinks)
    f.child("repeat").fail(std::to_string(pattern.size()) + " links repeated " + std::to_string(repeat) +
                           " times: more than " + std::to_string(kMaxLinks) + " links in all");
  for (long long r = 0; r < repeat; ++r) chain.links.insert(chain.links.end(), pattern.begin(), pattern.end());
  return chain;
}

RadialQuadrature parse_p_grid(const Field& f) {
  const std::string rule = f.required("rule").choice({"paper_uniform", "trapezoid", "gauss_legendre"});
  if (rule == "gauss_legendre") {
    f.expect_map({"rule", "p_max", "panels", "order"});
    const double p_max = f.required("p_max").positive();
    const long long panels = f.required("panels").integer(1, 1000000);
    const long long order = f.child("order").present() ? f.child("order").integer(1, 200) : 10;
    // As many nodes as the other rules allow (their count <= 1e7): the rule is built here, and
    // 1e6 panels of 200 nodes would take 3 GB (a fuzzing finding, tests/data/fuzz_regressions/).
    if (panels * order > 10000000)
      f.child("panels").fail("panels x order = " + std::to_string(panels * order) + " nodes: at most 10000000");
    return RadialQuadrature::gauss_legendre(p_max, static_cast<int>(panels), static_cast<int>(order));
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
      if (f.child(other).present()) t.fail(std::string("chooses the resolution itself; give no ") + other + " with it");
    const double tolerance = t.positive();
    if (!(tolerance >= 1e-10 && tolerance <= 0.5)) t.fail("must lie in [1e-10, 0.5]");
    a.tolerance = tolerance;
  }
  if (const Field p = f.child("p_max"); p.present()) {
    for (const char* other : {"p_grid", "resolution"})
      if (f.child(other).present()) p.fail(std::string("selects the accurate path, which builds its own p-rule; give no ") + other + " with it");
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
    if (f.child(key).present() && !a.accurate()) f.child(key).fail("applies to the accurate path: give p_max or tolerance");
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
  if (name.empty()) throw InvalidInput("name", "must not be empty (it is the stem of every output file)");
  if (name.size() > 200) throw InvalidInput("name", "must be at most 200 characters");
  if (name == "." || name == "..") throw InvalidInput("name", "must not be '.' or '..'");
  for (const char c : name) {
    if (c == '/' || c == '\\')
      throw InvalidInput("name", "must be a file stem without '/' or '\\' (outputs go into --out), got '" + name + "'");
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) throw InvalidInput("name", "must not hold control characters");
  }
}

void validate_run_config(const RunConfig& c) {
  const auto finite = [](double v, const std::string& field) {
    if (!std::isfinite(v)) throw InvalidInput(field, "must be finite");
  };
  const auto count = [](std::size_t v, std::size_t hi, const std::string& field) {
    if (v < 1 || v > hi) throw InvalidInput(field, "must lie in [1, " + std::to_string(hi) + "], got " + std::to_string(v));
  };
  const auto plane = [&](const CartesianGridSpec& g, const std::string& name) {
    for (const auto& [v, key] : {std::pair{g.x_min, "x_min"}, {g.x_max, "x_max"}, {g.y_min, "y_min"}, {g.y_max, "y_max"}})
      finite(v, name + "." + key);
    if (!(g.x_min < g.x_max)) throw InvalidInput(name + ".x_max", "needs x_min < x_max");
    if (!(g.y_min < g.y_max)) throw InvalidInput(name + ".y_max", "needs y_min < y_max");
    count(g.x_count, 100000, name + ".x_count");
    count(g.y_count, 100000, name + ".y_count");
  };
  validate_run_name(c.name);
  if (c.angle_unit != "deg" && c.angle_unit != "rad") throw InvalidInput("angle_unit", "must be 'deg' or 'rad'");
  c.chain.validate();
  if (!c.fourier && !c.brute_force && !c.monte_carlo && !c.gaussian_first_order && !c.gaussian_second_order && !c.exact)
    throw InvalidInput("methods", "enables no method");
  if (c.threads < 0 || c.threads > 4096) throw InvalidInput("threads", "must lie in [0, 4096]");
  if (c.brute_force && c.brute_force->samples_per_factor < 1)
    throw InvalidInput("brute_force.samples_per_factor", "must be at least 1");
  if (c.monte_carlo && c.monte_carlo->samples < 1) throw InvalidInput("monte_carlo.samples", "must be at least 1");
  if (!c.cartesian && !c.polar && !c.orientation && !c.full)
    throw InvalidInput("grids", "names no grid (cartesian, polar, orientation, full)");
  if (c.cartesian) plane(*c.cartesian, "cartesian");
  if (c.polar) {
    if (!(std::isfinite(c.polar->r_max) && c.polar->r_max > 0)) throw InvalidInput("polar.r_max", "must be finite and > 0");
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
    throw InvalidInput("fourier_spec.band_limit", "must lie in [0, " + std::to_string(kMaxBandLimit) + "]");
  f.quadrature.validate();
  if (f.resolution_tolerance && !(*f.resolution_tolerance > 0.0 && *f.resolution_tolerance < 0.1))
    throw InvalidInput("fourier_spec.resolution_tolerance", "must lie in (0, 0.1)");
  if (f.frame != "base" && f.frame != "tool") throw InvalidInput("fourier_spec.frame", "must be 'base' or 'tool'");
  if (f.frame == "tool" && c.full) throw InvalidInput("full", "the full density is not available with fourier.frame: tool");
  if (f.frame == "tool" && f.accuracy.accurate())
    throw InvalidInput("fourier_spec.accuracy", "tolerance and p_max work in the base frame: not with frame 'tool'");
  if (f.accuracy.tolerance && !(*f.accuracy.tolerance >= 1e-10 && *f.accuracy.tolerance <= 0.5))
    throw InvalidInput("fourier_spec.accuracy.tolerance", "must lie in [1e-10, 0.5]");
  if (f.accuracy.p_max && !(std::isfinite(*f.accuracy.p_max) && *f.accuracy.p_max > 0.0))
    throw InvalidInput("fourier_spec.accuracy.p_max", "must be finite and > 0");
  if (f.accuracy.window) f.accuracy.window->validate();
  if (c.queries) {
    if (!c.fourier) throw InvalidInput("queries", "answers come from the Fourier transform: enable fourier");
    c.queries->validate();
  }
  if (c.exact) SE2ExactDensity probe(c.chain);  // throws InvalidInput ("exact") for chains it cannot do
}

RunConfig parse_run_config(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", "malformed YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return parse_run_config(root, source);
}

RunConfig parse_run_config(const YAML::Node& root, const std::string& source) {
  RunConfig config;
  config.source = source;
  const Field top(root, "", &config.source);
  if (!top.present()) throw ConfigError(source, "", "the file is empty");
  check_structure(root, "", config.source);
  top.expect_map({"name", "units", "chain", "fourier", "methods", "grids", "outputs", "threads", "queries",
                  "limits"});
  if (const Field n = top.child("name"); n.present()) {
    config.name = n.text();
    checked(n, [&] {
      validate_run_name(config.name);
      return 0;
    });
  }

  Units units;
  {
    // Units are stated, never assumed: every number of the file and of every output carries them.
    const Field u = top.required("units");
    u.expect_map({"length", "angle"});
    units.length = u.required("length").choice({"m", "mm", "cm", "um", "in", "ft", "unit"});
    units.angle = u.required("angle").choice({"deg", "rad"});
    units.angle_to_rad = units.angle == "deg" ? std::numbers::pi / 180.0 : 1.0;
    const std::filesystem::path source_path(source);
    units.directory = source_path.has_parent_path() ? source_path.parent_path() : std::filesystem::path(".");
  }
  config.angle_unit = units.angle;
  config.chain = parse_chain(top.required("chain"), units);

  if (const Field f = top.child("fourier"); f.present()) {
    f.expect_map({"band_limit", "p_grid", "resolution", "frame", "tolerance", "p_max", "window", "singular_terms",
                  "clamp_support", "nonnegative", "unresolved"});
    if (f.child("unresolved").present())
      config.fourier_spec.unresolved_error = f.child("unresolved").choice({"warn", "error"}) == "error";
    if (f.child("frame").present()) config.fourier_spec.frame = f.child("frame").choice({"base", "tool"});
    if (const Field r = f.child("resolution"); r.present()) {
      if (f.child("band_limit").present() || f.child("p_grid").present())
        r.fail("chooses band_limit and p_grid itself; give neither with it");
      r.expect_map({"tolerance"});
      const double tolerance = r.required("tolerance").positive();
      if (!(tolerance < 0.1)) r.child("tolerance").fail("must be < 0.1");
      config.fourier_spec.resolution_tolerance = tolerance;
    }
    if (f.child("band_limit").present())
      config.fourier_spec.band_limit = static_cast<int>(f.child("band_limit").integer(0, kMaxBandLimit));
    if (f.child("p_grid").present()) {
      try {
        config.fourier_spec.quadrature = parse_p_grid(f.child("p_grid"));
      } catch (const InvalidInput& e) {
        f.child("p_grid").fail(e.what());
      }
    }
    parse_fourier_accuracy(f, config.fourier_spec);
    // The accurate path (tolerance, p_max) computes in the base frame; the tool frame would drop it.
    if (config.fourier_spec.frame == "tool")
      for (const char* key : {"tolerance", "p_max"})
        if (f.child(key).present()) f.child(key).fail("works in the base frame: not with fourier.frame: tool");
  }

  if (const Field m = top.child("methods"); m.present()) {
    m.expect_map({"fourier", "brute_force", "monte_carlo", "gaussian_first_order", "gaussian_second_order", "exact"});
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
      options.samples_per_factor = static_cast<int>(b.required("samples_per_joint").integer(1, 100000));
      config.brute_force = options;
    }
    if (const Field mc = m.child("monte_carlo"); mc.present()) {
      mc.expect_map({"samples", "seed"});
      MonteCarloOptions options;
      options.samples = static_cast<std::uint64_t>(mc.required("samples").integer(1, 1LL << 40));
      options.seed = static_cast<std::uint64_t>(mc.child("seed").present() ? mc.child("seed").integer(0, 1LL << 53) : 1);
      config.monte_carlo = options;
    }
  }
  if (!config.fourier && !config.brute_force && !config.monte_carlo && !config.gaussian_first_order &&
      !config.gaussian_second_order && !config.exact)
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
    config.orientation = OrientationGridSpec{static_cast<std::size_t>(o.required("count").integer(1, 1000000)), std::nullopt};
    if (const Field r = o.child("range"); r.present()) {
      const auto [lo, hi] = r.interval();
      if ((hi - lo) * units.angle_to_rad > 2 * std::numbers::pi * (1.0 + 1e-12)) r.fail("spans more than a full turn");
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
    if (const Field v = grids.child(name).child("values"); grids.child(name).present() && v.present())
      if (v.choice({"point", "cell_average"}) == "cell_average") config.cell_average_grids.insert(name);
  if (!config.cartesian && !config.polar && !config.orientation && !config.full)
    grids.fail("names no grid (cartesian, polar, orientation, full)");

  if (const Field q = top.child("queries"); q.present()) {
    q.expect_map({"target", "eps", "delta", "radii", "hdr", "hdr_grid", "moments"});
    if (!config.fourier) q.fail("answers come from the Fourier transform: enable methods.fourier");
    QuerySpec spec;
    spec.target = config.chain.nominal_end_pose();
    if (const Field t = q.child("target"); t.present()) {
      t.expect_map({"x", "y", "theta"});
      spec.target = SE2(t.child("x").number_or(spec.target.x()), t.child("y").number_or(spec.target.y()),
                        t.child("theta").present() ? t.child("theta").number() * units.angle_to_rad : spec.target.theta());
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
        if (!(v > 0.0)) d.fail("half-widths must be > 0, got " + std::to_string(v / units.angle_to_rad));
    }
    // radii: [] and hdr: [] are allowed: they turn off the default questions.
    auto probabilities = [&](const Field& f) {
      if (f.is_sequence() && f.items().empty()) return std::vector<double>{};
      const auto v = values(f, 1.0);
      for (double x : v)
        if (!(x > 0.0 && x < 1.0)) f.fail("probabilities must lie in (0, 1), got " + std::to_string(x));
      return v;
    };
    if (q.child("radii").present()) spec.radius_probabilities = probabilities(q.child("radii"));
    if (q.child("hdr").present()) spec.hdr_probabilities = probabilities(q.child("hdr"));
    if (q.child("hdr_grid").present()) spec.hdr_grid_count = static_cast<std::size_t>(q.child("hdr_grid").integer(8, 4000));
    if (q.child("moments").present()) spec.moments = q.child("moments").boolean();
    config.queries = spec;
  }
  if (config.fourier_spec.frame == "tool" && config.full)
    grids.child("full").fail("the full density is not available with fourier.frame: tool");

  if (const Field o = top.child("outputs"); o.present()) {
    o.expect_map({"npy", "png", "report"});
    if (o.child("npy").present()) config.outputs.npy = o.child("npy").boolean();
    if (o.child("png").present()) config.outputs.png = o.child("png").boolean();
    if (o.child("report").present()) config.outputs.report = o.child("report").boolean();
  }
  if (const Field l = top.child("limits"); l.present()) {  // docs/resources.md
    l.expect_map({"max_memory_gb", "max_seconds"});
    if (l.child("max_memory_gb").present()) config.limits.max_memory_bytes = l.child("max_memory_gb").positive() * 1e9;
    if (l.child("max_seconds").present()) config.limits.max_seconds = l.child("max_seconds").positive();
  }
  return config;
}

std::string read_config_file(const std::filesystem::path& path) {
  if (path.empty()) throw ConfigError("config", "", "the path is empty");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path.string(), "", "is a directory, not a file");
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

// Shared with the spatial configuration (src/app/spatial_config.cpp).
AngleErrorModelPtr parse_angle_error_node(const YAML::Node& node, const std::string& path, const std::string& source,
                                          const std::string& angle_unit, const std::filesystem::path& directory) {
  Units units;
  units.angle = angle_unit;
  units.angle_to_rad = angle_unit == "deg" ? std::numbers::pi / 180.0 : 1.0;
  units.directory = directory;
  return parse_joint_error(Field(node, path, &source), units);
}

LengthErrorModelPtr parse_length_error_node(const YAML::Node& node, const std::string& path, const std::string& source) {
  return parse_length_error(Field(node, path, &source));
}

}  // namespace kinerr
