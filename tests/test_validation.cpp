// Input validation, one case per rule of docs/validation.md: every rule ID names a bad input, the
// exception type it must raise and two parts of the message (the field and the rule). A second
// test reads the rule tables (docs/validation.md, docs/resources.md if present) and fails if a
// documented rule has no test case here, in tests/cli/test_validation.sh or in
// python/tests/test_validation.py, or if a test case names a rule that is not documented.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <unistd.h>

#include "kinerr/app/config.hpp"
#include "kinerr/app/csv.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"

namespace {

namespace fs = std::filesystem;
using kinerr::ConfigError;
using kinerr::InvalidInput;

/// Where the bad input enters: YAML text or a file given to load_run_config(), CSV text or a file
/// given to read_csv(), or a RunConfig built in code and given to execute_run().
enum class Source { yaml, yaml_file, csv, csv_file, api };

struct Rule {
  const char* id;
  Source source;
  /// YAML or CSV text, a path (for *_file; "{dir}" is the test's data directory) or the name of
  /// an edit of a valid RunConfig (api).
  std::string input;
  const char* field;  ///< must occur in the exception's field()
  const char* rule;   ///< must occur in the message (what())
};

std::ostream& operator<<(std::ostream& out, const Rule& r) { return out << r.id; }

const std::string kUnits = "units: {length: m, angle: deg}\n";
const std::string kChain =
    "chain:\n  links:\n    - {length: 1, nominal_angle: 30, joint_error: {family: wrapped_normal, "
    "stddev: 5}}\n";
const std::string kGrid = "grids: {orientation: {count: 8}}\n";
/// A valid file: the cases below change one thing of it.
const std::string kValid = kUnits + kChain + kGrid;

std::string with_link(const std::string& link) {
  return kUnits + "chain:\n  links:\n    - " + link + "\n" + kGrid;
}
std::string with_joint(const std::string& joint) {
  return with_link("{length: 1, joint_error: " + joint + "}");
}
std::string with(const std::string& extra) { return kValid + extra; }
std::string with_grids(const std::string& grids) {
  return kUnits + kChain + "grids: " + grids + "\n";
}

/// The data directory of this test run: CSV files and a directory for the *_file rules.
const fs::path& data_dir() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("kinerr-validation-" + std::to_string(::getpid()));
    fs::create_directories(d / "a-directory.csv");
    fs::create_directories(d / "a-directory.yaml");
    std::ofstream(d / "two-columns.csv") << "0.1, 0.2\n0.3, 0.4\n";
    std::ofstream(d / "no-theta.csv") << "x, y, angle\n0.1, 0.2, 0.3\n";
    return d;
  }();
  return dir;
}

std::string substitute(std::string text) {
  for (std::size_t at; (at = text.find("{dir}")) != std::string::npos;)
    text.replace(at, 5, data_dir().string());
  return text;
}

/// A valid configuration built in code, and the edits the api rules make to it.
kinerr::RunConfig valid_run_config() {
  kinerr::RunConfig c = kinerr::parse_run_config(kValid, "api");
  c.fourier_spec.band_limit = 4;
  return c;
}
const std::map<std::string, std::function<void(kinerr::RunConfig&)>>& api_edits() {
  static const std::map<std::string, std::function<void(kinerr::RunConfig&)>> edits{
      {"name with a slash", [](kinerr::RunConfig& c) { c.name = "../elsewhere"; }},
      {"empty name", [](kinerr::RunConfig& c) { c.name = ""; }},
      {"nan length", [](kinerr::RunConfig& c) { c.chain.links[0].length = std::nan(""); }},
      {"no chain", [](kinerr::RunConfig& c) { c.chain.links.clear(); }},
      {"no method", [](kinerr::RunConfig& c) { c.fourier = false; }},
      {"no grid", [](kinerr::RunConfig& c) { c.orientation.reset(); }},
      {"zero count",
       [](kinerr::RunConfig& c) { c.cartesian = kinerr::CartesianGridSpec{-1, 1, -1, 1, 0, 4}; }},
      {"reversed extent",
       [](kinerr::RunConfig& c) { c.cartesian = kinerr::CartesianGridSpec{1, -1, -1, 1, 4, 4}; }},
      {"inf extent",
       [](kinerr::RunConfig& c) {
         c.polar = kinerr::PolarGridSpec{INFINITY, 4, 4};
       }},
      {"negative threads", [](kinerr::RunConfig& c) { c.threads = -1; }},
      {"huge band limit", [](kinerr::RunConfig& c) { c.fourier_spec.band_limit = 100000; }},
      {"tool frame full grid",
       [](kinerr::RunConfig& c) {
         c.fourier_spec.frame = kinerr::Frame::tool;
         c.full = kinerr::FullGridSpec{};
       }},
      {"tool frame accurate",
       [](kinerr::RunConfig& c) {
         c.fourier_spec.frame = kinerr::Frame::tool;
         c.fourier_spec.accuracy.p_max = 10.0;
       }},
      {"queries without fourier",
       [](kinerr::RunConfig& c) {
         c.fourier = false;
         c.monte_carlo = kinerr::MonteCarloOptions{10, 1, 1};
         c.queries = kinerr::QuerySpec{};
         c.queries->eps = {0.1};
       }},
      {"exact one joint", [](kinerr::RunConfig& c) { c.exact = true; }},
      {"zero samples",
       [](kinerr::RunConfig& c) {
         c.monte_carlo = kinerr::MonteCarloOptions{0, 1, 1};
       }},
  };
  return edits;
}

// clang-format off
const Rule kRules[] = {
    // ----- YAML: the file as a whole
    {"V-yaml-syntax", Source::yaml, "chain: [unclosed\n", "", "malformed YAML at line 2"},
    {"V-yaml-empty", Source::yaml, "# only a comment\n", "", "the file is empty"},
    {"V-yaml-root-mapping", Source::yaml, "- 1\n- 2\n", "(top level)", "must be a mapping (key: value), got a list"},
    {"V-yaml-unknown-key", Source::yaml, with("colour: red\n"), "colour", "unknown key (allowed:"},
    {"V-yaml-unknown-key", Source::yaml, with_link("{length: 1, lenght: 2}"), "chain.links[0].lenght", "unknown key"},
    {"V-yaml-duplicate-key", Source::yaml, "units: {length: m, angle: deg, length: mm}\n" + kChain + kGrid, "units.length", "duplicate key"},
    {"V-yaml-duplicate-key", Source::yaml, with("grids: {polar: {r_max: 1, r_count: 4, phi_count: 4}}\n"), "grids", "duplicate key"},
    {"V-yaml-key-type", Source::yaml, with("? [a, b]\n: 1\n"), "(top level)", "a key must be a name"},
    {"V-yaml-depth", Source::yaml, with("name: " + std::string(70, '[') + std::string(70, ']') + "\n"), "name", "nested more than 64 levels"},
    {"V-yaml-file-missing", Source::yaml_file, "{dir}/no-such-file.yaml", "", "cannot read the file"},
    {"V-yaml-file-directory", Source::yaml_file, "{dir}/a-directory.yaml", "", "is a directory, not a file"},
    // ----- YAML: missing and wrongly typed values
    {"V-yaml-required", Source::yaml, kUnits + "chain: {}\n" + kGrid, "chain.links", "missing required key 'links'"},
    {"V-yaml-required", Source::yaml, kChain + kGrid, "units", "missing required key 'units'"},
    {"V-yaml-type-number", Source::yaml, with_link("{length: long}"), "chain.links[0].length", "must be a number, got 'long'"},
    {"V-yaml-type-number", Source::yaml, with_link("{length: [1, 2]}"), "chain.links[0].length", "must be a number, got a list"},
    {"V-yaml-quoted-number", Source::yaml, with_link("{length: \"1.5\"}"), "chain.links[0].length", "got the quoted string '1.5'"},
    {"V-yaml-type-mapping", Source::yaml, kUnits + "chain: [1, 2]\n" + kGrid, "chain", "must be a mapping (key: value), got a list"},
    {"V-yaml-type-mapping", Source::yaml, with_link("{length: 1, length_error: normal}"), "chain.links[0].length_error", "must be a mapping"},
    {"V-yaml-type-list", Source::yaml, kUnits + "chain: {links: {length: 1}}\n" + kGrid, "chain.links", "must be a list, got a mapping"},
    {"V-yaml-type-bool", Source::yaml, with("outputs: {png: maybe}\n"), "outputs.png", "must be true or false, got 'maybe'"},
    {"V-yaml-type-bool", Source::yaml, with("outputs: {png: \"false\"}\n"), "outputs.png", "got the quoted string 'false'"},
    {"V-yaml-type-string", Source::yaml, with("name: [a, b]\n"), "name", "must be a string, got a list"},
    {"V-yaml-choice", Source::yaml, "units: {length: furlong, angle: deg}\n" + kChain + kGrid, "units.length", "unknown value 'furlong' (expected one of: m, mm"},
    {"V-yaml-choice", Source::yaml, with_joint("{family: gaussian}"), "joint_error.family", "unknown value 'gaussian'"},
    {"V-yaml-integer", Source::yaml, with("fourier: {band_limit: 2.5}\n"), "fourier.band_limit", "must be an integer, got 2.5"},
    {"V-yaml-integer-range", Source::yaml, with("fourier: {band_limit: 513}\n"), "fourier.band_limit", "must lie in [0, 512], got 513"},
    {"V-yaml-integer-range", Source::yaml, with("threads: -1\n"), "threads", "must lie in [0, 4096]"},
    {"V-yaml-integer-overflow", Source::yaml, with("methods: {monte_carlo: {samples: 10, seed: 99999999999999999999999}}\n"), "methods.monte_carlo.seed", "must lie in [0, 9007199254740992]"},
    {"V-yaml-integer-overflow", Source::yaml, with("methods: {monte_carlo: {samples: 10, seed: 9007199254740993}}\n"), "methods.monte_carlo.seed", "must lie in [0, 9007199254740992], got 9007199254740993"},
    // ----- YAML: numbers that break a rule
    {"V-yaml-nan", Source::yaml, with_link("{length: 1, nominal_angle: .nan}"), "chain.links[0].nominal_angle", "must be a finite number, got '.nan'"},
    {"V-yaml-nan", Source::yaml, with_joint("{family: wrapped_normal, stddev: .NaN}"), "joint_error.stddev", "must be a finite number"},
    {"V-yaml-inf", Source::yaml, with_link("{length: .inf}"), "chain.links[0].length", "must be a finite number, got '.inf'"},
    {"V-yaml-inf", Source::yaml, kUnits + "chain: {links: [{length: 1}], base: {x: -.Inf}}\n" + kGrid, "chain.base.x", "must be a finite number, got '-.Inf'"},
    {"V-yaml-overflow", Source::yaml, with_link("{length: 1e999}"), "chain.links[0].length", "overflows a double"},
    {"V-yaml-negative", Source::yaml, with_link("{length: -1}"), "chain.links[0].length", "must be >= 0, got -1"},
    {"V-yaml-negative", Source::yaml, with_link("{length: 1, end_frame_error: {samples: [[0, 0, 0]], smoothing: {position: -1}}}"), "end_frame_error.smoothing.position", "must be >= 0"},
    {"V-yaml-positive", Source::yaml, with_joint("{family: wrapped_normal, stddev: 0}"), "joint_error.stddev", "must be > 0, got 0"},
    {"V-yaml-positive", Source::yaml, with_link("{length: 1, length_error: {family: uniform, width: -0.1}}"), "length_error.width", "must be > 0"},
    {"V-yaml-positive", Source::yaml, with_grids("{polar: {r_max: 0, r_count: 4, phi_count: 4}}"), "grids.polar.r_max", "must be > 0"},
    {"V-yaml-interval-order", Source::yaml, with_grids("{cartesian: {x: [1, -1], y: [-1, 1], count: 4}}"), "grids.cartesian.x", "needs lo < hi"},
    {"V-yaml-interval-shape", Source::yaml, with_grids("{cartesian: {x: [-1, 0, 1], y: [-1, 1], count: 4}}"), "grids.cartesian.x", "must be a list [lo, hi]"},
    {"V-yaml-full-turn", Source::yaml, with_link("{length: 1, range: [-200, 200]}"), "chain.links[0].range", "spans more than a full turn"},
    {"V-yaml-full-turn", Source::yaml, with_grids("{orientation: {count: 8, range: [0, 400]}}"), "grids.orientation.range", "spans more than a full turn"},
    {"V-yaml-probability", Source::yaml, with("queries: {eps: 0.1, radii: [0.5, 1.5]}\n"), "queries.radii", "probabilities must lie in (0, 1)"},
    {"V-yaml-tolerance-range", Source::yaml, with("fourier: {tolerance: 0.9}\n"), "fourier.tolerance", "must lie in [1e-10, 0.5]"},
    {"V-yaml-tolerance-range", Source::yaml, with("fourier: {resolution: {tolerance: 0.2}}\n"), "fourier.resolution.tolerance", "must be < 0.1"},
    {"V-yaml-family-parameter", Source::yaml, with_joint("{family: uniform, width: 400}"), "joint_error.width", "width"},
    {"V-yaml-family-parameter", Source::yaml, with_joint("{family: wrapped_cauchy, rho: 1}"), "joint_error.rho", "rho"},
    {"V-yaml-family-parameter", Source::yaml, with_joint("{family: von_mises, kappa: 1e12}"), "joint_error.kappa", "kappa"},
    {"V-yaml-window", Source::yaml, with("fourier: {window: {kind: exponential, alpha: 1000}}\n"), "fourier.window", "alpha"},
    {"V-yaml-name", Source::yaml, with("name: ../../etc/run\n"), "name", "must be a file stem without '/'"},
    {"V-yaml-name", Source::yaml, with("name: \"\"\n"), "name", "must not be empty"},
    // ----- YAML: lists
    {"V-yaml-empty-list", Source::yaml, kUnits + "chain: {links: []}\n" + kGrid, "chain.links", "needs at least one link"},
    {"V-yaml-empty-list", Source::yaml, with("queries: {eps: []}\n"), "queries.eps", "needs at least one value"},
    {"V-yaml-empty-list", Source::yaml, with_joint("{family: mixture, components: []}"), "joint_error.components", "needs at least one component"},
    {"V-yaml-duplicate-value", Source::yaml, with("queries: {eps: [0.1, 0.2, 0.1]}\n"), "queries.eps", "duplicate value"},
    {"V-yaml-duplicate-value", Source::yaml, with("queries: {eps: 0.1, hdr: [0.5, 0.5]}\n"), "queries.hdr", "duplicate value"},
    {"V-yaml-frame-sample-shape", Source::yaml, with_link("{length: 1, end_frame_error: {samples: [[0.1, 0.2]]}}"), "end_frame_error.samples[0]", "must be a list [x, y, theta]"},
    // ----- YAML: combinations
    {"V-yaml-no-method", Source::yaml, with("methods: {fourier: false}\n"), "methods", "enables no method"},
    {"V-yaml-no-grid", Source::yaml, kUnits + kChain + "grids: {}\n", "grids", "names no grid"},
    {"V-yaml-range-excludes", Source::yaml, with_link("{length: 1, range: [-10, 10], joint_error: {family: wrapped_normal, stddev: 1}}"), "chain.links[0].range", "give neither with it"},
    {"V-yaml-tolerance-excludes", Source::yaml, with("fourier: {tolerance: 1e-4, band_limit: 10}\n"), "fourier.tolerance", "give no band_limit with it"},
    {"V-yaml-resolution-excludes", Source::yaml, with("fourier: {resolution: {tolerance: 1e-4}, band_limit: 10}\n"), "fourier.resolution", "give neither with it"},
    {"V-yaml-p-max-excludes", Source::yaml, with("fourier: {p_max: 50, p_grid: {rule: paper_uniform, step: 0.2, count: 10}}\n"), "fourier.p_max", "give no p_grid with it"},
    {"V-yaml-accurate-only", Source::yaml, with("fourier: {singular_terms: false}\n"), "fourier.singular_terms", "applies to the accurate path"},
    {"V-yaml-queries-need-fourier", Source::yaml, with("methods: {fourier: false, monte_carlo: {samples: 10}}\nqueries: {eps: 0.1}\n"), "queries", "enable methods.fourier"},
    {"V-yaml-tool-frame-full", Source::yaml, kUnits + kChain + "fourier: {frame: tool}\ngrids: {full: {x: [0, 1], y: [0, 1], count: 2, theta_count: 4}}\n", "grids.full", "not available with fourier.frame: tool"},
    {"V-yaml-tool-frame-accurate", Source::yaml, with("fourier: {frame: tool, tolerance: 1e-4}\n"), "fourier.tolerance", "not with fourier.frame: tool"},
    {"V-yaml-tool-frame-accurate", Source::yaml, with("fourier: {frame: tool, p_max: 40}\n"), "fourier.p_max", "not with fourier.frame: tool"},
    {"V-yaml-exactly-one", Source::yaml, with_joint("{family: von_mises, kappa: 3, stddev: 2}"), "joint_error", "needs exactly one of 'kappa' and 'stddev'"},
    {"V-yaml-exactly-one", Source::yaml, with_link("{length: 1, end_frame_error: {smoothing: {position: 1}}}"), "end_frame_error", "needs exactly one of 'samples' and 'file'"},
    {"V-yaml-exactly-one", Source::yaml, with_joint("{family: empirical, samples: [1, 2], file: a.csv}"), "joint_error.file", "give either samples or file, not both"},
    {"V-yaml-column-needs-file", Source::yaml, with_joint("{family: empirical, samples: [1, 2, 3], column: angle}"), "joint_error.column", "give it with file, not samples"},
    {"V-yaml-total-links", Source::yaml, kUnits + "chain:\n  repeat: 60000\n  links:\n    - {length: 1}\n    - {length: 1}\n" + kGrid, "chain.repeat", "more than 100000 links in all"},
    {"V-yaml-p-grid-nodes", Source::yaml, with("fourier: {p_grid: {rule: gauss_legendre, p_max: 1, panels: 1000000, order: 200}}\n"), "fourier.p_grid", "at most 10000000"},
    {"V-yaml-p-grid-finite", Source::yaml, with("fourier: {p_grid: {rule: paper_uniform, step: 1e308, count: 2}}\n"), "fourier.p_grid", "must be finite"},
    {"V-yaml-count-excludes", Source::yaml, with_grids("{cartesian: {x: [-1, 1], y: [-1, 1], count: 4, x_count: 8, y_count: 8}}"), "grids.cartesian.count", "give either count or x_count and y_count"},
    {"V-yaml-exact-chain", Source::yaml, with("methods: {exact: true}\n"), "methods.exact", "two or three random joints"},
    {"V-yaml-offset-exact", Source::yaml, with_joint("{family: exact, offset: 2}"), "joint_error.offset", "an exact joint has no error to shift"},
    {"V-yaml-mixture-weights", Source::yaml, with_joint("{family: mixture, components: [{weight: 0.5, family: uniform, width: 1}, {weight: 0.4, family: wrapped_normal, stddev: 1}]}"), "joint_error.components", "weights must sum to 1"},
    {"V-yaml-mixture-exact", Source::yaml, with_joint("{family: mixture, components: [{weight: 1, family: exact}]}"), "components[0].family", "needs a density (not 'exact')"},
    {"V-yaml-empirical-spread", Source::yaml, with_joint("{family: empirical, samples: [1, 1, 1]}"), "joint_error", "bandwidth"},
    // ----- CSV sample files (text given to parse_csv, files to read_csv, and through a configuration)
    {"V-csv-missing", Source::csv_file, "{dir}/no-such-file.csv", "file", "cannot read the file"},
    {"V-csv-missing", Source::yaml, with_joint("{family: empirical, file: {dir}/no-such-file.csv}"), "joint_error.file", "cannot read the file"},
    {"V-csv-directory", Source::csv_file, "{dir}/a-directory.csv", "file", "is a directory, not a file"},
    {"V-csv-not-regular", Source::csv_file, "/dev/zero", "file", "is not a regular file"},
    {"V-csv-empty", Source::csv, "", "file", "holds no data records"},
    {"V-csv-empty", Source::csv, "# a comment\n\n", "file", "holds no data records"},
    {"V-csv-header-only", Source::csv, "x, y, theta\n", "file", "holds no data records"},
    {"V-csv-non-numeric", Source::csv, "x, y\n1, 2\n3, four\n", "file", "line 3: every cell must be a number, column 2 ('y') holds 'four'"},
    {"V-csv-empty-cell", Source::csv, "1, , 3\n", "file", "line 1: every cell must be a number, column 2 holds ''"},
    {"V-csv-non-finite", Source::csv, "x, y\n1, nan\n", "file", "line 2: values must be finite, column 2 ('y') holds 'nan'"},
    {"V-csv-non-finite", Source::csv, "-inf, 1\n", "file", "line 1: values must be finite, column 1 holds '-inf'"},
    {"V-csv-non-finite", Source::csv, "1e999, 1\n", "file", "values must be finite"},
    {"V-csv-ragged", Source::csv, "1, 2, 3\n4, 5\n", "file", "line 2: has 2 values, expected 3"},
    {"V-csv-ragged", Source::csv, "x, y, theta\n1, 2, 3, 4\n", "file", "line 2: has 4 values, expected 3"},
    {"V-csv-header-empty", Source::csv, "x, , theta\n1, 2, 3\n", "file", "header column 2 has no name"},
    {"V-csv-header-duplicate", Source::csv, "x, x, theta\n1, 2, 3\n", "file", "header names column 'x' twice"},
    {"V-csv-columns", Source::yaml, with_link("{length: 1, end_frame_error: {file: {dir}/two-columns.csv}}"), "end_frame_error.file", "needs three columns x, y, theta"},
    {"V-csv-column-name", Source::yaml, with_link("{length: 1, end_frame_error: {file: {dir}/no-theta.csv}}"), "end_frame_error.file", "has no column 'theta' (columns: x, y, angle)"},
    {"V-csv-column-name", Source::yaml, with_joint("{family: empirical, file: {dir}/two-columns.csv, column: angle}"), "joint_error.column", "has no column 'angle' (it has no header)"},
    // ----- RunConfig built in code (C++ and Python), checked by execute_run() before computing
    {"V-api-name", Source::api, "name with a slash", "name", "must be a file stem without '/'"},
    {"V-api-name", Source::api, "empty name", "name", "must not be empty"},
    {"V-api-chain", Source::api, "nan length", "links[0].length", "must be finite and >= 0"},
    {"V-api-chain", Source::api, "no chain", "links", "a chain needs at least one link"},
    {"V-api-no-method", Source::api, "no method", "methods", "enables no method"},
    {"V-api-no-grid", Source::api, "no grid", "grids", "names no grid"},
    {"V-api-grid", Source::api, "zero count", "cartesian.x_count", "must lie in [1, 100000], got 0"},
    {"V-api-grid", Source::api, "reversed extent", "cartesian.x_max", "needs x_min < x_max"},
    {"V-api-grid", Source::api, "inf extent", "polar.r_max", "must be finite and > 0"},
    {"V-api-threads", Source::api, "negative threads", "threads", "must lie in [0, 4096]"},
    {"V-api-band-limit", Source::api, "huge band limit", "fourier_spec.band_limit", "must lie in [0, 512]"},
    {"V-api-frame", Source::api, "tool frame full grid", "full", "not available with fourier.frame: tool"},
    {"V-api-frame", Source::api, "tool frame accurate", "fourier_spec.accuracy", "not with frame 'tool'"},
    {"V-api-queries-fourier", Source::api, "queries without fourier", "queries", "enable fourier"},
    {"V-api-exact-chain", Source::api, "exact one joint", "exact", "two or three random joints"},
    {"V-api-samples", Source::api, "zero samples", "monte_carlo.samples", "must be at least 1"},
};
// clang-format on

class ValidationRule : public ::testing::TestWithParam<Rule> {};

/// Runs the rule's input; returns the exception's field() and what() after checking its type.
std::pair<std::string, std::string> refusal(const Rule& r) {
  const std::string input = substitute(r.input);
  try {
    switch (r.source) {
      case Source::yaml:
        kinerr::parse_run_config(input, "test.yaml");
        break;
      case Source::yaml_file:
        kinerr::load_run_config(input);
        break;
      case Source::csv:
        kinerr::parse_csv(input, "samples.csv", "file");
        break;
      case Source::csv_file:
        kinerr::read_csv(input, "file");
        break;
      case Source::api: {
        kinerr::RunConfig c = valid_run_config();
        api_edits().at(r.input)(c);
        kinerr::execute_run(c);
        break;
      }
    }
  } catch (const ConfigError& e) {
    if (r.source != Source::yaml && r.source != Source::yaml_file)
      ADD_FAILURE() << "ConfigError from a non-YAML input";
    return {e.field(), e.what()};
  } catch (const InvalidInput& e) {
    if (r.source == Source::yaml || r.source == Source::yaml_file)
      ADD_FAILURE() << "YAML input must raise ConfigError (file and line), got InvalidInput: "
                    << e.what();
    return {e.field(), e.what()};
  }
  ADD_FAILURE() << r.id << ": accepted: " << input;
  return {};
}

TEST_P(ValidationRule, IsRefusedNamingTheFieldAndTheRule) {
  const Rule& r = GetParam();
  const auto [field, message] = refusal(r);
  EXPECT_NE(field.find(r.field), std::string::npos)
      << r.id << ": field '" << field << "' lacks '" << r.field << "'";
  EXPECT_NE(message.find(r.rule), std::string::npos)
      << r.id << ": message '" << message << "' lacks '" << r.rule << "'";
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  if (r.source == Source::yaml)
    EXPECT_EQ(message.rfind("test.yaml: ", 0), 0u) << "names the file: " << message;
  RecordProperty("message", message);  // --gtest_output=json lists every message (docs examples)
}

std::string test_name(const ::testing::TestParamInfo<Rule>& info) {
  std::string name = info.param.id + std::string("_") + std::to_string(info.index);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

INSTANTIATE_TEST_SUITE_P(Rules, ValidationRule, ::testing::ValuesIn(kRules), test_name);

// ----- accepted inputs next to the refused ones: the rules do not refuse valid values

TEST(Validation, ValuesNextToTheRulesAreAccepted) {
  // An integer literal beyond 2^53 is refused, 2^53 itself and 1e6-style integers are not.
  EXPECT_NO_THROW(kinerr::parse_run_config(
      with("methods: {monte_carlo: {samples: 1e6, seed: 9007199254740992}}\n"), "t"));
  // radii: [] and hdr: [] turn the default questions off.
  const auto c = kinerr::parse_run_config(with("queries: {eps: 0.1, radii: [], hdr: []}\n"), "t");
  EXPECT_TRUE(c.queries->radius_probabilities.empty());
  EXPECT_TRUE(c.queries->hdr_probabilities.empty());
  // Equal keys in different mappings are not duplicates; names may hold spaces and dots.
  EXPECT_NO_THROW(kinerr::parse_run_config(
      kUnits + "name: my arm v1.2\nchain: {links: [{length: 1}], base: {x: 1}, tool: {x: 1}}\n" +
          kGrid,
      "t"));
}

TEST(Validation, CsvWithAByteOrderMarkKeepsItsHeader) {
  const auto table = kinerr::parse_csv("\xEF\xBB\xBFx, y, theta\n1, 2, 3\n", "bom.csv", "file");
  ASSERT_EQ(table.header.size(), 3u);
  EXPECT_EQ(table.header[0], "x");
  EXPECT_EQ(table.column("x", "file"), 0u);
}

// ----- the rule tables and the tests agree

/// Rule IDs in the first column of the tables of a Markdown file ("| `V-yaml-nan` | ...").
std::set<std::string> documented_ids(const fs::path& file) {
  std::set<std::string> ids;
  std::ifstream in(file);
  const std::regex row(R"(^\|\s*`?([VR]-[a-z0-9-]+)`?\s*\|)");
  std::smatch m;
  for (std::string line; std::getline(in, line);)
    if (std::regex_search(line, m, row)) ids.insert(m[1]);
  return ids;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

/// V- IDs a test file names (CLI script, Python tests).
std::set<std::string> ids_in(const std::string& text) {
  std::set<std::string> ids;
  const std::regex id(R"(\bV-[a-z0-9]+(-[a-z0-9]+)+)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), id); it != std::sregex_iterator();
       ++it)
    ids.insert(it->str());
  return ids;
}

TEST(Validation, EveryDocumentedRuleHasATestAndEveryTestADocumentedRule) {
  const fs::path source(KINERR_SOURCE_DIR);
  const std::set<std::string> documented = documented_ids(source / "docs/validation.md");
  ASSERT_GT(documented.size(), 50u) << "docs/validation.md: the rule table was not found";
  std::set<std::string> tested;
  for (const Rule& r : kRules) tested.insert(r.id);
  for (const char* file : {"tests/cli/test_validation.sh", "python/tests/test_validation.py"}) {
    ASSERT_TRUE(fs::exists(source / file)) << file;
    const auto ids = ids_in(read_text(source / file));
    EXPECT_FALSE(ids.empty()) << file << " names no rule";
    tested.insert(ids.begin(), ids.end());
  }
  for (const auto& id : documented)
    if (id[0] == 'V')
      EXPECT_TRUE(tested.count(id))
          << id << " is documented in docs/validation.md but has no test case";
  for (const auto& id : tested)
    EXPECT_TRUE(documented.count(id)) << id << " has a test case but is not in docs/validation.md";

  // Resource limits (docs/resources.md, R- IDs): each must be named by some test file.
  if (const fs::path resources = source / "docs/resources.md"; fs::exists(resources)) {
    const std::set<std::string> limits = documented_ids(resources);
    EXPECT_FALSE(limits.empty()) << "docs/resources.md holds no R- rule table";
    std::string all_tests;
    for (const char* dir : {"tests", "python/tests", "fuzz"})
      if (fs::exists(source / dir))
        for (const auto& entry : fs::recursive_directory_iterator(source / dir))
          if (entry.is_regular_file() && entry.path().extension() != ".csv")
            all_tests += read_text(entry.path());
    for (const auto& id : limits) {
      EXPECT_EQ(id[0], 'R') << id << ": docs/resources.md holds R- rules";
      EXPECT_NE(all_tests.find(id), std::string::npos)
          << id << " is documented in docs/resources.md but no test names it";
    }
    for (const auto& id : documented) EXPECT_FALSE(limits.count(id)) << id << " is in both tables";
  }
}

}  // namespace
