// The planar chain section of a configuration (src/app/config_chain.hpp).
#include "app/config_chain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "kinerr/app/csv.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/se2/link_error.hpp"

namespace kinerr::config_detail {

namespace {

std::filesystem::path data_path(const Field& f, const Units& units) {
  const std::filesystem::path path(f.text());
  return path.is_absolute() ? path : units.directory / path;
}

AngleErrorModelPtr parse_joint_error_with(const Field& f, const Units& units,
                                          std::vector<const char*> extra);

/// Measured angle errors: `samples: [..]` in the angle unit, or `file:` (CSV, `column:` or the
/// first column).
std::vector<double> angle_samples(const Field& f, const Units& units) {
  if (f.child("samples").present()) {
    if (f.child("file").present()) f.child("file").fail("give either samples or file, not both");
    if (f.child("column").present())
      f.child("column").fail("selects a column of a file: give it with file, not samples");
    const Field list = f.child("samples");
    auto values = numbers(list, units.angle_to_rad);
    if (values.empty()) list.fail("needs at least one measured value");
    return values;
  }
  const Field file = f.required("file");
  const CsvTable table = checked(file, [&] { return read_csv(data_path(file, units), "file"); });
  const std::size_t column =
      f.child("column").present()
          ? checked(f.child("column"),
                    [&] { return table.column(f.child("column").text(), "column"); })
          : 0;
  std::vector<double> values;
  for (const auto& row : table.rows) values.push_back(row[column] * units.angle_to_rad);
  return values;
}

/// One family with its parameters; `extra` are keys the caller handles (offset, weight).
AngleErrorModelPtr parse_family(const Field& f, const Units& units,
                                const std::vector<const char*>& extra) {
  const std::string family = f.required("family").choice(
      {"exact", "wrapped_normal", "wrapped_normal_paper_eq9", "von_mises", "uniform",
       "wrapped_cauchy", "mixture", "empirical"});
  auto keys = [&](std::initializer_list<const char*> own) {
    std::vector<const char*> all(own);
    all.insert(all.end(), extra.begin(), extra.end());
    f.expect_keys(all);
  };
  auto exactly_one = [&](const char* a, const char* b) {
    if (f.child(a).present() == f.child(b).present())
      f.fail(std::string("needs exactly one of '") + a + "' and '" + b + "'");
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
    return std::make_shared<WrappedNormal>(
        WrappedNormal::paper_eq9(f.required("sigma2").positive()));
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
    return checked(r,
                   [&] { return std::make_shared<WrappedCauchy>(WrappedCauchy::from_rho(rho)); });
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
  const double bandwidth =
      f.child("bandwidth").present() ? f.child("bandwidth").positive() * units.angle_to_rad : 0.0;
  return checked(f, [&] { return std::make_shared<EmpiricalAngleError>(samples, bandwidth); });
}

AngleErrorModelPtr parse_joint_error_with(const Field& f, const Units& units,
                                          std::vector<const char*> extra) {
  extra.push_back("offset");
  AngleErrorModelPtr model = parse_family(f, units, extra);
  if (const Field o = f.child("offset"); o.present()) {
    const double offset = o.number() * units.angle_to_rad;
    if (!model) o.fail("an exact joint has no error to shift; use nominal_angle");
    if (offset != 0.0) model = std::make_shared<ShiftedAngleError>(std::move(model), offset);
  }
  return model;
}

}  // namespace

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

namespace {

/// Measured end-frame errors: `samples: [[x, y, theta], ...]` or `file:` (CSV with columns x, y,
/// theta, or the first three), lengths in the length unit, theta in the angle unit.
FrameErrorSamplesPtr parse_frame_error(const Field& f, const Units& units) {
  if (!f.present()) return nullptr;
  f.expect_map({"samples", "file", "smoothing"});
  auto out = std::make_shared<FrameErrorSamples>();
  auto add = [&](double x, double y, double theta) {
    out->samples.emplace_back(x, y, theta * units.angle_to_rad);
  };
  if (f.child("samples").present() == f.child("file").present())
    f.fail("needs exactly one of 'samples' and 'file'");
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
    if (s.child("angle").present())
      out->angle_smoothing = s.child("angle").non_negative() * units.angle_to_rad;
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
  f.expect_map(
      {"length", "nominal_angle", "joint_error", "range", "length_error", "end_frame_error"});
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

}  // namespace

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
    f.child("repeat").fail(std::to_string(pattern.size()) + " links repeated " +
                           std::to_string(repeat) + " times: more than " +
                           std::to_string(kMaxLinks) + " links in all");
  for (long long r = 0; r < repeat; ++r)
    chain.links.insert(chain.links.end(), pattern.begin(), pattern.end());
  return chain;
}

}  // namespace kinerr::config_detail
