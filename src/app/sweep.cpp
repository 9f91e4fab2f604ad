// `kinerr sweep`: the configuration's queries at many nominal poses (include/kinerr/app/sweep.hpp).
#include "kinerr/app/sweep.hpp"

#include <cairo.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>

#include "app/png_writer.hpp"
#include "app/yaml_field.hpp"
#include "core/parallel_for.hpp"
#include "kinerr/app/csv.hpp"
#include "kinerr/app/io.hpp"
#include "kinerr/app/plot.hpp"
#include "kinerr/app/provenance_json.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {
namespace {

using config_detail::Field;

constexpr std::size_t kMaxPoses = 10'000'000;

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string hex(std::uint64_t v) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016" PRIx64, v);
  return buffer;
}

/// Shortest-safe text of a double: %.17g reads back to the same bits, so shards merge exactly.
std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string label(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

double angle_factor(const RunConfig& run) {
  return run.angle_unit == "rad" ? 1.0 : std::numbers::pi / 180.0;
}

/// A number as the sweep section reads it (YAML's conversion); nullopt if it is none.
std::optional<double> sweep_number(const Field& f) {
  try {
    return f.node().as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

bool given(const Field& f) { return f.node().IsDefined(); }

std::vector<double> angle_row(const Field& f, std::size_t links, double factor) {
  if (!f.is_sequence() || f.node().size() != links)
    f.fail("expected a list of " + std::to_string(links) + " joint angles (one per link)");
  std::vector<double> row;
  for (const Field& v : f.items()) {
    const std::optional<double> a = sweep_number(v);
    if (!a) f.fail("expected numbers");
    if (!std::isfinite(*a)) f.fail("angles must be finite");
    row.push_back(*a * factor);
  }
  return row;
}

/// The sweep section; its messages name the field without a line (Field::Lines::omit).
SweepSpec parse_sweep_section(const Field& s, const RunConfig& run,
                              const std::filesystem::path& directory) {
  if (!s.is_map()) s.fail("expected a map with one of grid, list, csv");
  for (const auto& [key, value] : s.entries())
    if (key != "grid" && key != "list" && key != "csv" && key != "picture")
      value.fail("unknown key (expected grid, list, csv, picture)");
  const Field grid = s.child("grid"), list = s.child("list"), csv = s.child("csv");
  if (int(given(grid)) + int(given(list)) + int(given(csv)) != 1)
    s.fail("give exactly one of grid, list, csv");
  const std::size_t links = run.chain.links.size();
  const double factor = angle_factor(run);
  SweepSpec spec;
  if (given(grid)) {
    spec.kind = "grid";
    if (!grid.is_sequence() || grid.node().size() != links)
      grid.fail("expected one [from, to, count] per link (" + std::to_string(links) + ")");
    std::vector<std::vector<double>> axes;
    std::size_t total = 1;
    for (const Field& g : grid.items()) {
      if (!g.is_sequence() || g.node().size() != 3) g.fail("expected [from, to, count]");
      const auto parts = g.items();
      const auto from = sweep_number(parts[0]), to = sweep_number(parts[1]),
                 count = sweep_number(parts[2]);
      if (!from || !to || !count) g.fail("expected numbers [from, to, count]");
      if (!std::isfinite(*from) || !std::isfinite(*to)) g.fail("angles must be finite");
      if (!(*count >= 1 && *count <= double(kMaxPoses)) || *count != std::floor(*count))
        g.fail("count must be an integer >= 1");
      const auto n = static_cast<std::size_t>(*count);
      if (n == 1 && *from != *to) g.fail("count 1 needs from == to");
      std::vector<double> axis(n);
      for (std::size_t i = 0; i < n; ++i)
        axis[i] = (n == 1 ? *from : *from + (*to - *from) * double(i) / double(n - 1)) * factor;
      total *= n;
      if (total > kMaxPoses) grid.fail("more than 10^7 poses");
      axes.push_back(std::move(axis));
    }
    spec.poses.resize(total);
    for (std::size_t p = 0; p < total; ++p) {  // C order: the last joint varies fastest
      std::vector<double> angles(links);
      std::size_t rest = p;
      for (std::size_t j = links; j-- > 0;) {
        angles[j] = axes[j][rest % axes[j].size()];
        rest /= axes[j].size();
      }
      spec.poses[p] = std::move(angles);
    }
  } else if (given(list)) {
    spec.kind = "list";
    if (!list.is_sequence() || list.node().size() == 0) list.fail("expected a list of poses");
    if (list.node().size() > kMaxPoses) list.fail("more than 10^7 poses");
    for (const Field& row : list.items()) spec.poses.push_back(angle_row(row, links, factor));
  } else {
    spec.kind = "csv";
    std::string name;
    try {
      name = csv.node().as<std::string>();
    } catch (const YAML::Exception&) {
      csv.fail("expected a file name");
    }
    const std::filesystem::path path =
        std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : directory / name;
    CsvTable table;
    try {
      table = read_csv(path, "sweep.csv");
    } catch (const InvalidInput& e) {
      csv.fail(e.what());
    }
    if (table.columns() != links)
      csv.fail("expected " + std::to_string(links) + " columns (one per link)");
    if (table.rows.size() > kMaxPoses) csv.fail("more than 10^7 poses");
    for (const auto& row : table.rows) {
      std::vector<double> angles(row);
      for (double& a : angles) a *= factor;
      spec.poses.push_back(std::move(angles));
    }
  }
  const QuerySpec& q = *run.queries;
  if (const Field picture = s.child("picture"); given(picture)) {
    const Field eps = picture.child("eps"), radius = picture.child("radius");
    if (!picture.is_map() || picture.node().size() != 1 || !(given(eps) || given(radius)))
      picture.fail("expected {eps: E} or {radius: P}");
    const std::optional<double> value = sweep_number(given(eps) ? eps : radius);
    if (!value) picture.fail("expected a number");
    if (given(eps)) {
      if (std::find(q.eps.begin(), q.eps.end(), *value) == q.eps.end())
        eps.fail("must be one of queries.eps");
      spec.picture_eps = *value;
    } else {
      if (std::find(q.radius_probabilities.begin(), q.radius_probabilities.end(), *value) ==
          q.radius_probabilities.end())
        radius.fail("must be one of queries.radii");
      spec.picture_radius = *value;
    }
  } else if (!q.eps.empty()) {
    spec.picture_eps = q.eps.front();
  } else if (!q.radius_probabilities.empty()) {
    spec.picture_radius = q.radius_probabilities.back();
  } else {
    picture.fail("queries has neither eps nor radii to colour by");
  }
  return spec;
}

SweepConfig parse_with_directory(const std::string& yaml_text, const std::string& source,
                                 const std::filesystem::path& directory) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, "", std::string("malformed YAML: ") + e.what());
  }
  SweepConfig config = parse_sweep_config(root, source, directory);
  config.text_hash = fnv1a(yaml_text);
  return config;
}

}  // namespace

SweepConfig parse_sweep_config(const YAML::Node& root, const std::string& source,
                               const std::filesystem::path& directory) {
  if (!root.IsMap() || !root["sweep"])
    throw ConfigError(source, "sweep", "missing (kinerr sweep needs a sweep section)");
  const YAML::Node sweep = root["sweep"];
  const bool fixed_target = root["queries"] && root["queries"].IsMap() && root["queries"]["target"];
  // The run configuration is the tree without its sweep key (the nodes themselves, so that
  // messages keep the file's line numbers).
  YAML::Node run(YAML::NodeType::Map);
  for (const auto& kv : root)
    if (!(kv.first.IsScalar() && kv.first.Scalar() == "sweep"))
      run.force_insert(kv.first, kv.second);
  SweepConfig config;
  config.run = parse_run_config(run, source);
  if (!config.run.queries)
    throw ConfigError(source, "queries", "missing (a sweep evaluates the queries)");
  if (!config.run.fourier)
    throw ConfigError(source, "methods.fourier", "a sweep needs the Fourier method");
  if (config.run.fourier_spec.resolution_tolerance)
    throw ConfigError(
        source, "fourier.resolution",
        "a sweep shares one plan: give band_limit and p_grid (the resolution of the longest pose)");
  if (config.run.fourier_spec.frame != Frame::base)  // not checked against Monte Carlo in a sweep
    throw ConfigError(source, "fourier.frame", "a sweep computes in the base frame only");
  config.sweep = parse_sweep_section(Field(sweep, "sweep", &source, Field::Lines::omit), config.run,
                                     directory);
  config.sweep.fixed_target = fixed_target;
  return config;
}

SweepConfig parse_sweep_config(const std::string& yaml_text, const std::string& source) {
  return parse_with_directory(yaml_text, source, ".");
}

SweepConfig load_sweep_config(const std::filesystem::path& path) {
  return parse_with_directory(
      read_config_file(path), path.string(),
      path.has_parent_path() ? path.parent_path() : std::filesystem::path("."));
}

SE2Chain chain_at_pose(const SE2Chain& chain, const std::vector<double>& angles) {
  if (angles.size() != chain.links.size())
    throw InvalidInput("pose", "one angle per link expected");
  SE2Chain out = chain;
  for (std::size_t i = 0; i < angles.size(); ++i) out.links[i].nominal_angle = angles[i];
  return out;
}

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  std::size_t i = 0, n = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%zu/%zu%c", &i, &n, &tail) != 2 ||
      text.find('-') != std::string::npos)
    throw InvalidInput("--shard", "expected I/N with 1 <= I <= N, got '" + text + "'");
  return {i, n};
}

ShardRange shard_range(std::size_t poses, std::size_t index, std::size_t count) {
  if (count < 1 || index < 1 || index > count)
    throw InvalidInput("--shard", "expected I/N with 1 <= I <= N, got " + std::to_string(index) +
                                      "/" + std::to_string(count));
  ShardRange r{index, count, 0, 0};
  // 128-bit-free floor((I-1) P / N): P <= 1e7 and N small, no overflow in 64 bits.
  r.first = (index - 1) * poses / count;
  r.last = index * poses / count;
  return r;
}

std::size_t SweepTable::column(const std::string& name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw InvalidInput("column", "no column '" + name + "'");
  return static_cast<std::size_t>(it - columns.begin());
}

std::vector<std::string> sweep_columns(const SweepConfig& config) {
  const QuerySpec& q = *config.run.queries;
  std::vector<std::string> c{"pose"};
  for (std::size_t j = 0; j < config.run.chain.links.size(); ++j)
    c.push_back("joint_" + std::to_string(j + 1));
  for (const char* t : {"x0", "y0", "theta0"}) c.push_back(t);
  for (double e : q.eps) c.push_back("p_eps_" + label(e));
  const double to_angle = 1.0 / angle_factor(config.run);
  for (double e : q.eps)
    for (double d : q.delta) c.push_back("p_eps_" + label(e) + "_delta_" + label(d * to_angle));
  for (double p : q.radius_probabilities) c.push_back("radius_" + label(p));
  for (double p : q.hdr_probabilities) c.push_back("hdr_area_" + label(p));
  if (q.moments)
    for (const char* t : {"mean_x", "mean_y", "cov_xx", "cov_xy", "cov_yy"}) c.push_back(t);
  c.push_back("warnings");
  return c;
}

SweepTable run_sweep(const SweepConfig& config, const ShardRange& range,
                     const ProgressCallback& progress) {
  const RunConfig& run = config.run;
  SweepTable table;
  table.columns = sweep_columns(config);
  table.first_pose = range.first;
  table.rows = range.last - range.first;
  const std::size_t width = table.columns.size();
  table.values.assign(table.rows * width, 0.0);
  // One plan for every pose, shared by the threads: its Bessel tables are those of the link
  // lengths (the queries' shifts do not enter it, se2/queries.cpp) and are filled under a lock.
  // A pose runs on one thread from start to end (the plan's own loops on one thread), so its
  // numbers do not depend on the thread count, the shard or the order; the poses themselves run
  // in parallel, which keeps the threads busy where a pose's node loops are too short to share.
  const double to_angle = 1.0 / angle_factor(run);
  const int threads = resolve_threads(run.threads);
  ProgressTracker tracker(progress, "sweep", table.rows);
  SE2SpectrumPlan plan(run.fourier_spec.band_limit, run.fourier_spec.quadrature);
  plan.set_threads(1);
  detail::parallel_for(table.rows, threads, [&](std::size_t r) {
    const std::size_t pose = range.first + r;
    const std::vector<double>& angles = config.sweep.poses[pose];
    const SE2Chain chain = chain_at_pose(run.chain, angles);
    const PoseModel model = base_frame_model(chain);
    QuerySpec spec = *run.queries;
    if (!config.sweep.fixed_target) spec.target = chain.nominal_end_pose();
    const QueryAnswers a = answer_queries(plan, model, spec);
    double* row = &table.values[r * width];
    std::size_t c = 0;
    row[c++] = double(pose);
    for (double angle : angles) row[c++] = angle * to_angle;
    row[c++] = spec.target.x(), row[c++] = spec.target.y(),
    row[c++] = spec.target.theta() * to_angle;
    for (const auto& d : a.disc) row[c++] = d.probability;
    for (const auto& j : a.joint) row[c++] = j.probability;
    for (const auto& x : a.radii) row[c++] = x.radius;
    for (const auto& h : a.hdr) row[c++] = h.area;
    if (spec.moments) {
      const auto& m = a.moments;
      for (double v :
           {m.mean.x(), m.mean.y(), m.covariance(0, 0), m.covariance(0, 1), m.covariance(1, 1)})
        row[c++] = v;
    }
    row[c++] = double(a.warnings.size());
    if (c != width) throw std::logic_error("sweep: column count mismatch");
    tracker.advance(1);
  });
  tracker.finish();
  return table;
}

std::filesystem::path shard_path(const std::filesystem::path& directory, const SweepConfig& config,
                                 const ShardRange& range) {
  return directory / (config.run.name + "-shard-" + std::to_string(range.index) + "-of-" +
                      std::to_string(range.count) + ".csv");
}

namespace {

std::string shard_head(const SweepConfig& config, const ShardRange& range) {
  return "# kinerr sweep shard v1 config=" + hex(config.text_hash) +
         " shard=" + std::to_string(range.index) + "/" + std::to_string(range.count) +
         " poses=" + std::to_string(range.first) + "-" + std::to_string(range.last) + "\n";
}

std::string table_csv(const SweepTable& table) {
  std::string out;
  for (std::size_t c = 0; c < table.columns.size(); ++c) out += (c ? "," : "") + table.columns[c];
  out += "\n";
  for (std::size_t r = 0; r < table.rows; ++r) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      if (c) out += ',';
      out += number(table.at(r, c));
    }
    out += '\n';
  }
  return out;
}

}  // namespace

void write_shard(const std::filesystem::path& path, const SweepConfig& config,
                 const ShardRange& range, const SweepTable& table) {
  const std::string body = shard_head(config, range) + table_csv(table);
  write_file_atomically(path, body + "# complete rows=" + std::to_string(table.rows) +
                                  " fnv1a64=" + hex(fnv1a(body)) + "\n");
}

std::optional<SweepTable> read_finished_shard(const std::filesystem::path& path,
                                              const SweepConfig& config, const ShardRange& range) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.empty() || text.back() != '\n') return std::nullopt;
  const std::size_t tail_start = text.rfind('\n', text.size() - 2);
  if (tail_start == std::string::npos) return std::nullopt;
  const std::string body = text.substr(0, tail_start + 1);
  const std::string expected_columns = [&] {
    SweepTable t;
    t.columns = sweep_columns(config);
    return table_csv(t);
  }();
  const std::size_t rows = range.last - range.first;
  if (text.substr(tail_start + 1) !=
      "# complete rows=" + std::to_string(rows) + " fnv1a64=" + hex(fnv1a(body)) + "\n")
    return std::nullopt;
  const std::string head = shard_head(config, range);
  if (body.compare(0, head.size(), head) != 0) return std::nullopt;
  if (body.compare(head.size(), expected_columns.size(), expected_columns) != 0)
    return std::nullopt;
  SweepTable table;
  table.columns = sweep_columns(config);
  table.first_pose = range.first;
  table.rows = rows;
  table.values.reserve(rows * table.columns.size());
  const char* p = body.c_str() + head.size() + expected_columns.size();
  const char* end = body.c_str() + body.size();
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      char* next = nullptr;
      const double v = std::strtod(p, &next);
      const char want = c + 1 == table.columns.size() ? '\n' : ',';
      if (next == p || next >= end || *next != want) return std::nullopt;
      table.values.push_back(v);
      p = next + 1;
    }
  if (p != end) return std::nullopt;
  return table;
}

SweepTable merge_tables(const std::vector<SweepTable>& tables, std::size_t poses) {
  SweepTable out;
  if (tables.empty()) throw InvalidInput("merge", "no shards");
  out.columns = tables.front().columns;
  for (const SweepTable& t : tables) {
    if (t.columns != out.columns) throw InvalidInput("merge", "shards with different columns");
    if (t.first_pose != out.rows) throw InvalidInput("merge", "shards do not tile the poses");
    out.values.insert(out.values.end(), t.values.begin(), t.values.end());
    out.rows += t.rows;
  }
  if (out.rows != poses) throw InvalidInput("merge", "shards do not cover every pose");
  return out;
}

std::size_t worst_pose(const SweepConfig& config, const SweepTable& table) {
  const bool by_eps = config.sweep.picture_eps.has_value();
  const std::size_t c = table.column(by_eps ? "p_eps_" + label(*config.sweep.picture_eps)
                                            : "radius_" + label(*config.sweep.picture_radius));
  std::size_t worst = 0;
  for (std::size_t r = 1; r < table.rows; ++r)
    if (by_eps ? table.at(r, c) < table.at(worst, c) : table.at(r, c) > table.at(worst, c))
      worst = r;
  return worst;
}

namespace {

void write_picture(const std::filesystem::path& path, const SweepConfig& config,
                   const SweepTable& table) {
  const bool by_eps = config.sweep.picture_eps.has_value();
  const std::string column = by_eps ? "p_eps_" + label(*config.sweep.picture_eps)
                                    : "radius_" + label(*config.sweep.picture_radius);
  const std::size_t c = table.column(column), cx = table.column("x0"), cy = table.column("y0");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  double reach = config.run.chain.reach();
  for (std::size_t r = 0; r < table.rows; ++r) {
    lo = std::min(lo, table.at(r, c)), hi = std::max(hi, table.at(r, c));
    reach = std::max({reach, std::abs(table.at(r, cx)), std::abs(table.at(r, cy))});
  }
  const std::size_t worst = worst_pose(config, table);
  const int size = 640, top = 40;
  const double scale = (size - 40) / (2.2 * reach);
  const double ox = config.run.chain.base.x(), oy = config.run.chain.base.y();
  auto X = [&](double x) { return size / 2.0 + (x - ox) * scale; };
  auto Y = [&](double y) { return top + (size - 40) / 2.0 - (y - oy) * scale + 20; };
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, size, size + top);
  cairo_t* cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  // Dark = worse: low probability or large radius.
  const double dot =
      std::clamp(0.35 * scale * 2.2 * reach / std::sqrt(double(table.rows) + 1.0), 1.5, 8.0);
  for (std::size_t r = 0; r < table.rows; ++r) {
    const double t =
        hi > lo ? (by_eps ? hi - table.at(r, c) : table.at(r, c) - lo) / (hi - lo) : 0.5;
    const Colour colour = density_colour(0.08 + 0.92 * t, 0.0, 1.0);
    cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
    cairo_arc(cr, X(table.at(r, cx)), Y(table.at(r, cy)), dot, 0, 2 * std::numbers::pi);
    cairo_fill(cr);
  }
  // The worst pose: its nominal arm and a ring around its tool point.
  const auto arm =
      nominal_arm(chain_at_pose(config.run.chain, config.sweep.poses[table.first_pose + worst]));
  cairo_set_source_rgb(cr, 0.1, 0.3, 0.9);
  cairo_set_line_width(cr, 2.0);
  for (std::size_t i = 0; i < arm.size(); ++i)
    (i ? cairo_line_to : cairo_move_to)(cr, X(arm[i].first), Y(arm[i].second));
  cairo_stroke(cr);
  cairo_arc(cr, X(table.at(worst, cx)), Y(table.at(worst, cy)), dot + 6, 0, 2 * std::numbers::pi);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  const std::string& unit = config.run.chain.length_unit;
  char title[256];
  std::snprintf(
      title, sizeof title,
      "%s: %zu poses, %s from %.4g (light) to %.4g (dark); worst pose %zu ringed",
      config.run.name.c_str(), table.rows,
      by_eps ? ("P(|x-x0| < " + label(*config.sweep.picture_eps) + " " + unit + ")").c_str()
             : (label(100 * *config.sweep.picture_radius) + " % radius [" + unit + "]").c_str(),
      by_eps ? hi : lo, by_eps ? lo : hi, std::size_t(table.at(worst, 0)));
  cairo_move_to(cr, 10, 22);
  cairo_show_text(cr, title);
  cairo_destroy(cr);
  const std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> owned(
      surface, cairo_surface_destroy);
  write_png_atomically(surface, path);
}

}  // namespace

void write_sweep_outputs(const SweepConfig& config, const SweepTable& table,
                         const std::filesystem::path& directory) {
  const std::string stem = config.run.name + "-sweep";
  write_file_atomically(directory / (stem + ".csv"), table_csv(table));
  const std::size_t shape[2] = {table.rows, table.columns.size()};
  write_file_atomically(directory / (stem + ".npy"), encode_npy(shape, table.values));
  write_file_atomically(directory / (stem + ".json"), sweep_sidecar(config, table).dump(2) + "\n");
  if (config.run.outputs.png) write_picture(directory / (stem + ".png"), config, table);
}

nlohmann::json sweep_sidecar(const SweepConfig& config, const SweepTable& table) {
  const std::size_t worst = worst_pose(config, table);
  return nlohmann::json{
      {"kind", "sweep"},
      {"run", config.run.name},
      {"poses", table.rows},
      {"pose_source", config.sweep.kind},
      {"columns", table.columns},
      {"shape", {table.rows, table.columns.size()}},
      {"dtype", "float64"},
      {"order", "C"},
      {"index", "values[pose, column]"},
      {"units", {{"length", config.run.chain.length_unit}, {"angle", config.run.angle_unit}}},
      {"target", config.sweep.fixed_target ? "queries.target (fixed)" : "nominal tool pose"},
      {"frame", config.run.fourier_spec.frame},
      {"band_limit", config.run.fourier_spec.band_limit},
      {"p_grid", provenance_to_json(config.run.fourier_spec.quadrature.parameters)},
      {"worst_pose",
       {{"pose", std::size_t(table.at(worst, 0))},
        {"by", config.sweep.picture_eps ? "p_eps_" + label(*config.sweep.picture_eps)
                                        : "radius_" + label(*config.sweep.picture_radius)}}},
      {"warnings_total", [&] {
         double s = 0;
         for (std::size_t r = 0; r < table.rows; ++r) s += table.at(r, table.columns.size() - 1);
         return s;
       }()}};
}

}  // namespace kinerr
