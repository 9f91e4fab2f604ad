// Numerical extremes (issue 7, part 3): a sweep over joint deviations 1e-4..10 rad, link lengths
// 1e-3..1e3, 1..200 links and band limits 1..200. For every case kinerr must return finite
// densities, queries and moments, keep unit mass where it says the result is resolved, and say so
// (a warning, or an error with fourier.unresolved: error) where the settings cannot resolve the
// density: a grid that holds half the mass, a p-grid that aliases, a band limit too low for the
// orientation spread. The cases are a pairwise covering array (every pair of levels of any two
// factors appears at least once) plus the 16 corners; the coverage table is printed and recorded in
// docs/robustness.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "kinerr/app/config.hpp"
#include "kinerr/app/run.hpp"
#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/diagnostics.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/resolution.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;

// ----- the design ------------------------------------------------------------------------------

const std::vector<double> kDeviations{1e-4, 1e-3, 1e-2, 0.1, 1.0, 3.0, 10.0};  // rad
const std::vector<double> kLengths{1e-3, 1e-1, 1.0, 10.0, 1e3};
const std::vector<int> kLinks{1, 2, 3, 10, 50, 200};
const std::vector<int> kBands{1, 10, 50, 100, 200};

struct Case {
  std::array<int, 4> level;  // indices into the four level lists
  double deviation() const { return kDeviations[level[0]]; }
  double length() const { return kLengths[level[1]]; }
  int links() const { return kLinks[level[2]]; }
  int band() const { return kBands[level[3]]; }
  std::string name() const {
    std::ostringstream s;
    s << "dev" << deviation() << "_L" << length() << "_N" << links() << "_M" << band();
    std::string out = s.str();
    for (char& c : out)
      if (c == '.' || c == '-' || c == '+') c = 'p';
    return out;
  }
};

std::array<int, 4> level_counts() {
  return {static_cast<int>(kDeviations.size()), static_cast<int>(kLengths.size()),
          static_cast<int>(kLinks.size()), static_cast<int>(kBands.size())};
}

/// The 16 corners, then greedily (deterministic: lowest index wins ties) the case of the full
/// product that covers most still uncovered level pairs, until every pair is covered.
std::vector<Case> covering_design() {
  const auto counts = level_counts();
  std::set<std::array<int, 4>> chosen;
  std::vector<Case> cases;
  std::set<std::array<int, 4>> uncovered;  // {factor a, level a, factor b, level b}
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      for (int i = 0; i < counts[a]; ++i)
        for (int j = 0; j < counts[b]; ++j) uncovered.insert({a, i, b, j});
  auto take = [&](const std::array<int, 4>& level) {
    if (!chosen.insert(level).second) return;
    cases.push_back({level});
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) uncovered.erase({a, level[a], b, level[b]});
  };
  for (int corner = 0; corner < 16; ++corner) {
    std::array<int, 4> level{};
    for (int f = 0; f < 4; ++f) level[f] = (corner >> f) & 1 ? counts[f] - 1 : 0;
    take(level);
  }
  while (!uncovered.empty()) {
    std::array<int, 4> best{};
    int best_gain = -1;
    for (int d = 0; d < counts[0]; ++d)
      for (int l = 0; l < counts[1]; ++l)
        for (int n = 0; n < counts[2]; ++n)
          for (int m = 0; m < counts[3]; ++m) {
            const std::array<int, 4> level{d, l, n, m};
            int gain = 0;
            for (int a = 0; a < 4; ++a)
              for (int b = a + 1; b < 4; ++b) gain += uncovered.count({a, level[a], b, level[b]});
            if (gain > best_gain) best_gain = gain, best = level;
          }
    take(best);
  }
  return cases;
}

const std::vector<Case>& design() {
  static const std::vector<Case> cases = covering_design();
  return cases;
}

// ----- building a case -------------------------------------------------------------------------

SE2Chain make_chain(const Case& c) {
  SE2Chain chain;
  chain.length_unit = "unit";
  const auto joint = std::make_shared<WrappedNormal>(WrappedNormal::standard(c.deviation()));
  for (int i = 0; i < c.links(); ++i) chain.links.push_back({c.length(), 0.3, joint});
  return chain;
}

/// A cartesian grid about the mean that covers the support in the sense of the moments: the
/// reachable disk when 8 standard deviations reach past it, else mean +- 8 sigma_max.
CartesianGridSpec covering_grid(const PositionMoments& m, std::size_t count) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(m.covariance);
  const double half = 8.0 * std::sqrt(std::max(eigen.eigenvalues()(1), 0.0));
  CartesianGridSpec g;
  if (half >= m.reach) {
    g = {-1.02 * m.reach, 1.02 * m.reach, -1.02 * m.reach, 1.02 * m.reach, count, count};
  } else {
    g = {m.mean.x() - half, m.mean.x() + half, m.mean.y() - half, m.mean.y() + half, count, count};
  }
  return g;
}

/// The Fourier run of a case: Cartesian 40 x 40 and orientation 64 cells (a window of 8 standard
/// deviations when the orientation is concentrated), polar 16 x 32 on every third case, queries.
RunConfig base_config(const Case& c, const SE2Chain& chain, const PositionMoments& m,
                      std::size_t index) {
  RunConfig config;
  config.name = c.name();
  config.chain = chain;
  config.angle_unit = "rad";
  config.threads = 1;
  config.cartesian = covering_grid(m, 40);
  const double theta_spread = c.deviation() * std::sqrt(static_cast<double>(c.links()));
  const double theta0 = 0.3 * c.links();
  config.orientation = OrientationGridSpec{64, std::nullopt};
  if (8.0 * theta_spread < pi)
    config.orientation->range =
        std::make_pair(theta0 - 8.0 * theta_spread, theta0 + 8.0 * theta_spread);
  if (index % 3 == 0) config.polar = PolarGridSpec{1.02 * m.reach, 16, 32};
  QuerySpec queries;
  const double sigma = std::sqrt(std::max(m.covariance.trace(), 1e-300));
  queries.eps = {sigma};
  queries.radius_probabilities = {0.5};
  queries.hdr_probabilities = {0.5};
  queries.hdr_grid_count = 16;
  queries.target = SE2(m.mean.x(), m.mean.y(), theta0);
  config.queries = queries;
  config.outputs = {false, false, false};
  return config;
}

bool all_finite(const RunResult& r) {
  for (const auto& [method, grids] : r.densities)
    for (const auto& [grid, d] : grids)
      for (double v : d.values)
        if (!std::isfinite(v)) return false;
  if (r.queries) {
    for (const auto& a : r.queries->disc)
      if (!std::isfinite(a.probability)) return false;
    for (const auto& a : r.queries->radii)
      if (!std::isfinite(a.radius)) return false;
    for (const auto& a : r.queries->hdr)
      if (!std::isfinite(a.level) || !std::isfinite(a.area)) return false;
    if (!r.queries->moments.mean.allFinite() || !r.queries->moments.covariance.allFinite())
      return false;
  }
  return true;
}

bool has_warning(const std::vector<ResolutionFinding>& findings, const std::string& check = "") {
  return std::any_of(findings.begin(), findings.end(), [&](const ResolutionFinding& f) {
    return f.severity != FindingSeverity::note && (check.empty() || to_string(f.check) == check);
  });
}

std::string describe(const std::vector<ResolutionFinding>& findings) {
  std::string out;
  for (const auto& f : findings)
    out += "\n  " + std::string(to_string(f.check)) + " " + f.to_string();
  return out;
}

/// Mass tolerance for a result kinerr calls resolved: the assessment's own contract
/// (AssessmentOptions::mass_tolerance 1e-2 of predicted mass outside the grid and of cell
/// aliasing); the test asserts that no silently returned density breaks it.
constexpr double kMassTolerance = 1e-2;

struct Tally {
  int cases = 0, resolved = 0, warned = 0, refused = 0;
};
std::map<std::string, Tally>& tallies() {
  static std::map<std::string, Tally> t;
  return t;
}

class Extremes : public ::testing::TestWithParam<std::size_t> {};

TEST_P(Extremes, FiniteUnitMassOrWarned) {
  const std::size_t index = GetParam();
  const Case c = design()[index];
  const SE2Chain chain = make_chain(c);
  const PositionMoments m = position_moments(chain);
  ASSERT_TRUE(m.mean.allFinite() && m.covariance.allFinite()) << c.name();
  Tally& tally = tallies()["all"];
  ++tally.cases;

  // 1. The configured band limit on a p-grid from the chain's scales (8 / the smallest spread,
  // capped by the work a test may do): whatever kinerr returns is finite, and either it is
  // resolved with unit mass or it says why not.
  RunConfig config = base_config(c, chain, m, index);
  config.fourier_spec.band_limit = c.band();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(m.covariance);
  const double sigma_min = std::sqrt(std::max(eigen.eigenvalues()(0), 1e-300));
  const double p_max = std::min(8.0 / sigma_min, 1e7 / std::max(m.reach, 1e-300));
  // nodes * links * M^2 <= 2e8 multiply-adds per row keeps every case below about a second.
  const int nodes = std::clamp(
      static_cast<int>(2e8 / (2.0 * c.links() * (2.0 * c.band() + 1) * (2.0 * c.band() + 1))), 20,
      400);
  // The test's own budget for the Cartesian radial table (2 r p_max / 0.5 points x nodes x (M + 1),
  // 5 ns each): 3e7, so that the sweep stays within a minute; p_max beyond it is capped, and the
  // assessment must then report the cut-off.
  const double table_radius =
      std::max(m.mean.norm() + 8.0 * std::sqrt(m.covariance.trace()), 1e-300);
  const double p_budget = 3e7 / (4.0 * table_radius * nodes * (c.band() + 1.0));
  config.fourier_spec.quadrature =
      RadialQuadrature::gauss_legendre(std::min(p_max, p_budget), std::max(1, nodes / 20), 20);
  RunResult result;
  try {
    result = execute_run(config);
  } catch (const InvalidInput& e) {
    ++tally.refused;
    SUCCEED() << "refused: " << e.what();
    return;
  } catch (const ResourceLimit& e) {
    ++tally.refused;
    SUCCEED() << "refused: " << e.what();
    return;
  }
  ASSERT_TRUE(all_finite(result)) << c.name();
  if (has_warning(result.findings)) {
    ++tally.warned;
  } else {
    ++tally.resolved;
    for (const auto& [grid, d] : result.densities.at(Method::fourier))
      EXPECT_NEAR(total_mass(d), 1.0, kMassTolerance) << c.name() << " grid " << to_string(grid);
  }

  // 2. Deliberately too coarse, each time one thing: kinerr must say which.
  // (a) A grid over one half of the density: about half of the mass lies outside.
  GridDensity half = make_cartesian_grid(0.0, 1.0, 8, "unit");
  {
    const CartesianGridSpec g = covering_grid(m, 8);
    const double dx = (g.x_max - m.mean.x()) / 8.0, dy = (g.y_max - g.y_min) / 8.0;
    half.axes[0] = {"x", "unit", m.mean.x() + 0.5 * dx, dx, 8};
    half.axes[1] = {"y", "unit", g.y_min + 0.5 * dy, dy, 8};
    half.allocate();
  }
  const PoseModel model = base_frame_model(chain);
  const SE2SpectrumPlan coarse_plan(c.band(), config.fourier_spec.quadrature);
  const auto half_findings = assess_resolution(model, coarse_plan, {{"cartesian", half}});
  EXPECT_TRUE(has_warning(half_findings, "grid_extent")) << c.name() << describe(half_findings);

  // (b) A uniform p-grid whose aliasing period 2 pi / dp is half of the density's diameter.
  const GridDensity full_grid = [&] {
    const CartesianGridSpec g = covering_grid(m, 8);
    GridDensity d = make_cartesian_grid(0.0, 1.0, 8, "unit");
    d.axes[0] = {"x", "unit", g.x_min + (g.x_max - g.x_min) / 16, (g.x_max - g.x_min) / 8, 8};
    d.axes[1] = {"y", "unit", g.y_min + (g.y_max - g.y_min) / 16, (g.y_max - g.y_min) / 8, 8};
    d.allocate();
    return d;
  }();
  const double dp =
      2.0 * pi / std::max(m.mean.norm(), m.reach * 1e-3);  // period: |mean| or reach/1000
  const SE2SpectrumPlan aliasing_plan(std::min(c.band(), 16),
                                      RadialQuadrature::paper_uniform(dp, 8));
  const auto alias_findings = assess_resolution(model, aliasing_plan, {{"cartesian", full_grid}});
  EXPECT_TRUE(has_warning(alias_findings, "p_grid_aliasing"))
      << c.name() << describe(alias_findings);

  // (c) Band limit 1 where the orientation needs more: |E e^{2 i theta}| above the mass tolerance.
  const double c2 = std::pow(std::exp(-2.0 * c.deviation() * c.deviation()), c.links());
  if (2.0 * c2 > kMassTolerance) {
    const SE2SpectrumPlan low_band(1, RadialQuadrature::gauss_legendre(1.0, 1, 4));
    const auto band_findings =
        assess_resolution(model, low_band, {{"orientation", make_orientation_grid(64)}});
    EXPECT_TRUE(has_warning(band_findings, "orientation_band"))
        << c.name() << describe(band_findings);
  }

  // (d) The refusal: with fourier.unresolved: error a warned result is not returned, and the
  // error names the field the warning names.
  if (has_warning(result.findings) && index % 4 == 0) {
    RunConfig strict = config;
    strict.fourier_spec.unresolved_error = true;
    try {
      (void)execute_run(strict);
      ADD_FAILURE() << c.name() << ": fourier.unresolved: error returned a warned result";
    } catch (const InvalidInput& e) {
      EXPECT_EQ(e.field(), result.findings.front().field) << e.what();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, Extremes, ::testing::Range<std::size_t>(0, design().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& info) {
                           return std::to_string(info.param) + "_" + design()[info.param].name();
                         });

TEST(ExtremesDesign, CoversEveryPairAndTheCorners) {
  const auto counts = level_counts();
  const auto& cases = design();
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b)
      for (int i = 0; i < counts[a]; ++i)
        for (int j = 0; j < counts[b]; ++j)
          EXPECT_TRUE(
              std::any_of(cases.begin(), cases.end(),
                          [&](const Case& c) { return c.level[a] == i && c.level[b] == j; }))
              << "factors " << a << ", " << b << " levels " << i << ", " << j;
  // The coverage: cases per level of each factor.
  const char* names[4] = {"deviation [rad]", "length", "links", "band limit"};
  std::ostringstream table;
  table << cases.size() << " cases (16 corners + greedy pairwise cover of "
        << 7 * 5 + 7 * 6 + 7 * 5 + 5 * 6 + 5 * 5 + 6 * 5 << " level pairs)\n";
  for (int f = 0; f < 4; ++f) {
    table << "  " << names[f] << ":";
    for (int i = 0; i < counts[f]; ++i) {
      const auto n =
          std::count_if(cases.begin(), cases.end(), [&](const Case& c) { return c.level[f] == i; });
      const double v = f == 0   ? kDeviations[i]
                       : f == 1 ? kLengths[i]
                       : f == 2 ? kLinks[i]
                                : kBands[i];
      table << " " << v << " (" << n << ")";
    }
    table << "\n";
  }
  std::cout << table.str();
  EXPECT_LE(cases.size(), 80u);
}

}  // namespace

namespace {

/// Regression (found by the sweep, case dev 1e-4, L 1e-3, 1 link): a p-grid at the density's own
/// scale (p_max 1e10 for a radial spread of 1e-11) made the Cartesian synthesis build a radial
/// table of 4e7 points with a Bessel table per node each: minutes of work and 2.4 GB. It is now
/// refused up front with ResourceLimit naming the p-grid.
TEST(ExtremesRegression, HugeRadialTableIsRefusedQuickly) {
  RunConfig config;
  config.chain = make_chain(Case{{0, 0, 0, 0}});
  config.fourier_spec.band_limit = 1;
  config.fourier_spec.quadrature = RadialQuadrature::gauss_legendre(1e10, 20, 20);
  config.cartesian = CartesianGridSpec{0.9e-3, 1.1e-3, -1e-4, 1e-4, 16, 16};
  config.outputs = {false, false, false};
  config.threads = 1;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW((void)execute_run(config), ResourceLimit);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
}

/// choose_resolution's choice is resolved by the assessment's own standard, keeps unit mass and
/// agrees with seeded Monte Carlo: 10 links of 0.1 at 0.3 rad, joint sd 0.05 rad.
TEST(ExtremesRegression, ChosenResolutionIsResolvedAndAgreesWithMonteCarlo) {
  Case c{{2, 1, 3, 1}};  // levels: dev 1e-2 is replaced below by 0.05
  SE2Chain chain;
  chain.length_unit = "unit";
  const auto joint = std::make_shared<WrappedNormal>(WrappedNormal::standard(0.05));
  for (int i = 0; i < 10; ++i) chain.links.push_back({0.1, 0.3, joint});
  const PositionMoments m = position_moments(chain);
  const Resolution res = choose_resolution(chain, 1e-6);
  RunConfig config = base_config(c, chain, m, 1);
  config.orientation.reset();
  // The window choose_resolution sized its panels for (evaluation within r_max).
  const Eigen::Vector2d w = res.window_centre;
  const double h = res.window_half_width;
  config.cartesian = CartesianGridSpec{w.x() - h, w.x() + h, w.y() - h, w.y() + h, 40, 40};
  config.fourier_spec.band_limit = res.band_limit;
  config.fourier_spec.quadrature = res.quadrature;
  config.monte_carlo = MonteCarloOptions{200'000, 7, 1};
  const RunResult r = execute_run(config);
  EXPECT_FALSE(has_warning(r.findings)) << describe(r.findings);
  EXPECT_NEAR(total_mass(r.densities.at(Method::fourier, GridName::cartesian)), 1.0,
              kMassTolerance);
  ASSERT_TRUE(r.queries && r.query_monte_carlo);
  // z = (Fourier - MC) / SE: 5 standard errors (a false alarm probability of 6e-7).
  const double z = (r.queries->disc[0].probability - r.query_monte_carlo->disc[0].value) /
                   r.query_monte_carlo->disc[0].standard_error;
  EXPECT_LT(std::abs(z), 5.0) << r.queries->disc[0].probability << " vs "
                              << r.query_monte_carlo->disc[0].value;
}

/// fourier.unresolved: error in a configuration file refuses a grid that holds half the mass,
/// naming the grid; the default only warns. (Error control: a plain p-grid would first be told
/// that the 2R density's inverse-square-root edge at r = 2 is not resolved at any p_max.)
TEST(ExtremesRegression, UnresolvedErrorRefusesHalfAGrid) {
  const std::string yaml = R"(
units: {length: m, angle: rad}
chain:
  links:
    - {length: 1, nominal_angle: 0, joint_error: {family: wrapped_normal, stddev: 0.3}}
    - {length: 1, nominal_angle: 0, joint_error: {family: wrapped_normal, stddev: 0.3}}
fourier: {tolerance: 1.0e-2UNRESOLVED}
grids:
  cartesian: {x: [0.5, 2.2], y: [0.0, 2.2], count: 48}
outputs: {npy: false, png: false, report: false}
)";
  auto with = [&](const std::string& key) {
    std::string text = yaml;
    text.replace(text.find("UNRESOLVED"), 10, key);
    return parse_run_config(text, "half.yaml");
  };
  const RunResult warned = execute_run(with(""));
  EXPECT_TRUE(has_warning(warned.findings, "grid_extent")) << describe(warned.findings);
  try {
    (void)execute_run(with(", unresolved: error"));
    ADD_FAILURE() << "fourier.unresolved: error returned a result that holds half the mass";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "grids.cartesian") << e.what();
  }
}

class PrintTally : public ::testing::Environment {
 public:
  void TearDown() override {
    for (const auto& [name, t] : tallies())
      std::cout << "sweep: " << t.cases << " cases run: " << t.resolved
                << " resolved (unit mass checked), " << t.warned << " warned, " << t.refused
                << " refused\n";
  }
};
const auto* const kTally = ::testing::AddGlobalTestEnvironment(new PrintTally);

}  // namespace
