// Inverse transforms on grids (include/kinerr/se2/synthesis.hpp): unit mass of every marginal and
// the paper rule's mass deficit, interpolated vs direct evaluation, polar vs Cartesian synthesis,
// the position marginal and the full density against independent Monte Carlo written here, the
// convolution order, and the orientation marginal against the exact wrapped normal.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"
#include "test_support.hpp"

namespace {

using kinerr::GridDensity;
using kinerr::RadialQuadrature;
using kinerr::SE2Chain;
using kinerr::SE2PositionDensity;
using kinerr::SE2SpectrumPlan;
using kinerr::WrappedNormal;
using kinerr::testing::gauss_legendre;
using kinerr::testing::RelativelyNear;

constexpr double pi = std::numbers::pi;

std::string sci(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::scientific << value;
  return out.str();
}

kinerr::AngleErrorModelPtr standard(double s) {
  return std::make_shared<WrappedNormal>(WrappedNormal::standard(s));
}

/// The paper's arm geometry (3 links, L = 1, theta0 = 30 deg) with standard-convention joints.
SE2Chain paper_geometry_standard(double variance) {
  SE2Chain chain;
  for (int i = 0; i < 3; ++i) chain.links.push_back({1.0, pi / 6, standard(std::sqrt(variance))});
  return chain;
}

/// A Cartesian histogram of end positions: counts on `cells` x `cells` over [lo, hi]^2.
struct Histogram2D {
  double lo, hi;
  int cells;
  std::vector<double> counts;  // [i * cells + j], x cell i, y cell j
  double total = 0.0;
  double width() const { return (hi - lo) / cells; }
  void add(double x, double y) {
    total += 1.0;
    const int i = static_cast<int>(std::floor((x - lo) / width()));
    const int j = static_cast<int>(std::floor((y - lo) / width()));
    if (i >= 0 && i < cells && j >= 0 && j < cells) counts[i * cells + j] += 1.0;
  }
};

/// Independent Monte Carlo of the end pose: each joint's error from its model's sample(), the pose
/// composed with plain trigonometry (link frame at (L cos a, L sin a) with orientation a).
Histogram2D monte_carlo_positions(const SE2Chain& chain, int samples, std::uint64_t seed, double lo,
                                  double hi, int cells) {
  Histogram2D h{lo, hi, cells, std::vector<double>(cells * cells, 0.0)};
  kinerr::Rng rng(seed);
  for (int s = 0; s < samples; ++s) {
    double a = 0.0, x = 0.0, y = 0.0;
    for (const auto& link : chain.links) {
      a += link.nominal_angle + (link.joint_error ? link.joint_error->sample(rng) : 0.0);
      x += link.length * std::cos(a);
      y += link.length * std::sin(a);
    }
    h.add(x, y);
  }
  return h;
}

/// Cell averages of a position density over the histogram's cells, by a sub x sub tensor
/// Gauss-Legendre rule in each cell.
std::vector<double> cell_averages(const SE2PositionDensity& density, const Histogram2D& h,
                                  int sub) {
  std::vector<double> x, w;
  gauss_legendre(sub, x, w);
  std::vector<double> out(h.counts.size(), 0.0);
  const double cw = h.width();
  for (int i = 0; i < h.cells; ++i)
    for (int j = 0; j < h.cells; ++j) {
      double sum = 0.0;
      for (int a = 0; a < sub; ++a)
        for (int b = 0; b < sub; ++b)
          sum += w[a] * w[b] *
                 density(h.lo + (i + 0.5 + 0.5 * x[a]) * cw, h.lo + (j + 0.5 + 0.5 * x[b]) * cw);
      out[i * h.cells + j] = sum / 4.0;
    }
  return out;
}

/// Per-cell comparison of Monte Carlo counts with Fourier cell probabilities q = (cell average) x
/// (cell measure). A count is binomial(N, q): sd sqrt(N q (1 - q)). Each cell must satisfy
///   |count - N q| <= kCellSigmas sd + kCountFloor + N x measure x allowance(cell),
/// where allowance is the Fourier method's own error in that cell's average; the floor of a few
/// counts keeps nearly empty cells (Poisson tails are heavier than 5 sd when N q < 1, but
/// P(count >= 4) < 1e-3 for N q <= 0.1) from failing on a single stray draw. The chi-square
/// sum (count - N q)^2 / (N q (1 - q)) runs over the cells with N q >= kMinExpected and no
/// allowance: for sampling noise alone chi2 / cells = 1 +- sqrt(2 / cells).
constexpr double kCellSigmas = 5.0;
constexpr double kCountFloor = 3.0;
constexpr double kMinExpected = 50.0;

struct Comparison {
  double chi2 = 0.0;
  int chi2_cells = 0;
  double worst_excess = -std::numeric_limits<double>::infinity();  // in counts; <= 0 passes
  double worst_z = 0.0;                                            // over the chi-square cells
  double chi2_per_cell() const { return chi2 / std::max(chi2_cells, 1); }
  /// Noise-only bound: 1 + 5 sqrt(2 / cells).
  double chi2_bound() const { return 1.0 + 5.0 * std::sqrt(2.0 / std::max(chi2_cells, 1)); }
};

Comparison compare_counts(const std::vector<double>& counts, double samples,
                          const std::vector<double>& fourier, const std::vector<double>& measure,
                          const std::vector<double>& allowance) {
  Comparison c;
  for (std::size_t k = 0; k < counts.size(); ++k) {
    const double q = fourier[k] * measure[k];
    const double q_plus = std::clamp(q, 0.0, 1.0);
    const double sd = std::sqrt(samples * q_plus * (1.0 - q_plus));
    const double diff = std::abs(counts[k] - samples * q);
    c.worst_excess = std::max(c.worst_excess, diff - (kCellSigmas * sd + kCountFloor +
                                                      samples * measure[k] * allowance[k]));
    if (allowance[k] == 0.0 && samples * q >= kMinExpected) {
      c.chi2 += (diff / sd) * (diff / sd);
      c.worst_z = std::max(c.worst_z, diff / sd);
      ++c.chi2_cells;
    }
  }
  return c;
}

void record(const Comparison& c, const std::string& prefix) {
  ::testing::Test::RecordProperty(prefix + "chi2_per_cell", sci(c.chi2_per_cell()));
  ::testing::Test::RecordProperty(prefix + "chi2_bound", sci(c.chi2_bound()));
  ::testing::Test::RecordProperty(prefix + "chi2_cells", std::to_string(c.chi2_cells));
  ::testing::Test::RecordProperty(prefix + "worst_z", sci(c.worst_z));
  ::testing::Test::RecordProperty(prefix + "worst_excess_counts", sci(c.worst_excess));
}

// =============================================================================================
// (a) Unit mass
// =============================================================================================
// The midpoint rule with spacing h < 2 pi / p_max sums a function band-limited to p_max (every
// term of the synthesis is a superposition of plane waves with |k| = p_k <= p_max) exactly over
// the plane: by Poisson summation only the zero frequency of the lattice (2 pi / h) Z^2 falls in
// the disk |k| <= p_max. What is left is the reconstruction's ringing outside the box. The sharp
// p cut-off rings around the density's jump at the workspace edge r = 3 (the jump J(phi) is the
// density just inside; its integral over the edge, from Monte Carlo, is about 2.2); in 1-D the
// mass of sinc ringing beyond a distance d from a jump J is J sin(p d) / (pi p^2 d), so the mass
// outside a box at distance d from the edge is at most ~ (int J dl) / (pi p_max^2 d).
constexpr double kEdgeJumpIntegral = 2.5;  // bound on int J dl along r = 3 (measured: ~2.2)
constexpr double kRingingSafety = 2.0;
double ringing_mass(double pmax, double distance) {
  return kRingingSafety * kEdgeJumpIntegral / (pi * pmax * pmax * distance);
}

// The paper arm as the paper computes it (eq. 9 convention, sigma2 = 0.1), at an accurate
// resolution: the angular band saturates by M = 16; Gauss-Legendre panels of width 2.5 with 10
// nodes resolve the oscillation e^{i p r} of the p-integrand for r <= 6 to ~1e-10.
constexpr int kAccurateBand = 16;
constexpr double kAccuratePmax = 150.0;
RadialQuadrature accurate_rule() { return RadialQuadrature::gauss_legendre(kAccuratePmax, 60, 10); }

TEST(UnitMass, CartesianPositionDensity) {
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  const SE2SpectrumPlan plan(kAccurateBand, accurate_rule());
  const SE2PositionDensity density(plan, plan.position_row(factors), 6.0);
  constexpr double half = 4.0;    // the box [-4, 4]^2: 1 from the workspace edge
  const std::size_t count = 214;  // h = 8 / 214 = 0.0374 < 2 pi / 150 = 0.0419
  ASSERT_LT(2 * half / count, 2 * pi / kAccuratePmax);
  const GridDensity grid = density.on_grid(kinerr::make_cartesian_grid(-half, half, count, "m"));
  const double mass = kinerr::total_mass(grid);
  EXPECT_NEAR(mass, 1.0, ringing_mass(kAccuratePmax, half - 3.0));
  RecordProperty("mass_minus_one", sci(mass - 1.0));
  RecordProperty("tolerance", sci(ringing_mass(kAccuratePmax, half - 3.0)));
}

TEST(UnitMass, PolarPositionDensity) {
  // Polar cells r_j = (j + 1/2) dr, 0 < r < 4: in phi the equispaced rule is exact for the
  // trigonometric polynomial of degree M < count, so the mass is int_0^4 F(r) dr with
  // F(r) = r a_0(r) (the angular mean of the density times 2 pi r). The composite midpoint rule
  // misses (dr^2 / 24) (F'(4) - F'(0)) + O(dr^4 F^(3)), with F'(0) = a_0(0) = 2 pi p(0) <= 2 pi
  // peak; the dr^4 term is ~ dr^4 p_max^2 F' / 1000 (band-limited), negligible at dr = 0.002.
  // Beyond r = 4 only the ringing remains, bounded as for the Cartesian grid.
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  const SE2SpectrumPlan plan(kAccurateBand, accurate_rule());
  constexpr double dr = 0.002, r_max = 4.0;
  const auto r_count = static_cast<std::size_t>(std::lround(r_max / dr));
  const kinerr::SE2PolarSynthesis synthesis(
      plan, kinerr::make_polar_grid(0.5 * dr, dr, r_count, 40, "m"));
  const GridDensity polar = synthesis.execute(plan.position_row(factors));
  const double mass = kinerr::total_mass(polar);
  const double peak = *std::max_element(polar.values.begin(), polar.values.end());
  const double tolerance = ringing_mass(kAccuratePmax, r_max - 3.0) + dr * dr / 24 * 2 * pi * peak;
  EXPECT_NEAR(mass, 1.0, tolerance);
  RecordProperty("mass_minus_one", sci(mass - 1.0));
  RecordProperty("tolerance", sci(tolerance));
}

TEST(UnitMass, OrientationMarginalIsExact) {
  // The marginal is a trigonometric polynomial of degree N; the midpoint rule on K > N
  // equispaced cells integrates it exactly, so only rounding remains.
  constexpr double kOrientationMassTol = 1e-14;
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.3));
  const SE2SpectrumPlan plan(10, accurate_rule());
  for (int band : {3, 10, 40}) {
    const auto coefficients = plan.orientation_coefficients(factors, band);
    for (std::size_t count : {static_cast<std::size_t>(band + 1), std::size_t{360}}) {
      const GridDensity d =
          kinerr::orientation_marginal(coefficients, kinerr::make_orientation_grid(count));
      EXPECT_NEAR(kinerr::total_mass(d), 1.0, kOrientationMassTol) << band << " " << count;
    }
  }
}

// The full density costs (2M+1)^2 radial functions; M = 10 and p_max = 60 keep it fast.
constexpr int kFullBand = 10;
constexpr double kFullPmax = 60.0;

TEST(UnitMass, FullDensityAndConsistencyWithPositionMarginal) {
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  const SE2SpectrumPlan plan(kFullBand, RadialQuadrature::gauss_legendre(kFullPmax, 24, 10));
  constexpr double half = 4.0;
  const std::size_t count = 84;  // h = 0.0952 < 2 pi / 60 = 0.105
  ASSERT_LT(2 * half / count, 2 * pi / kFullPmax);
  GridDensity grid;
  grid.kind = kinerr::GridKind::cartesian_xytheta;
  const double h = 2 * half / count, dt = 2 * pi / 12;  // 12 > M theta cells: exact in theta
  grid.axes = {{"x", "m", -half + 0.5 * h, h, count},
               {"y", "m", -half + 0.5 * h, h, count},
               {"theta", "rad", -pi + 0.5 * dt, dt, 12}};
  const GridDensity full = kinerr::full_density(plan, plan.full_spectrum(factors), grid);
  const double mass = kinerr::total_mass(full);
  EXPECT_NEAR(mass, 1.0, ringing_mass(kFullPmax, half - 3.0));
  RecordProperty("mass_minus_one", sci(mass - 1.0));

  // (f) int rho dtheta = p(x, y): the theta sum is exact for |m| <= M < 12, so the two differ by
  // the interpolation of two radial tables (~5e-11 of the coefficient scale, see
  // SE2RadialTable) and rounding. 1e-9 of the peak.
  constexpr double kConsistencyTol = 1e-9;
  const SE2PositionDensity position(plan, plan.position_row(factors), 6.0);
  const GridDensity cartesian =
      position.on_grid(kinerr::make_cartesian_grid(-half, half, count, "m"));
  const double peak = *std::max_element(cartesian.values.begin(), cartesian.values.end());
  double worst = 0.0;
  for (std::size_t i = 0; i < count * count; ++i) {
    double sum = 0.0;
    for (std::size_t l = 0; l < 12; ++l) sum += full.values[i * 12 + l] * dt;
    worst = std::max(worst, std::abs(sum - cartesian.values[i]));
  }
  EXPECT_LE(worst, kConsistencyTol * peak);
  RecordProperty("theta_integral_vs_position_max_error_over_peak", sci(worst / peak));
}

/// E|X|^2 for the end position X = sum_i L_i (cos a_i, sin a_i) of a chain of wrapped-normal
/// joints: E cos(a_j - a_i) = Re prod_{k = i+1..j} e^{i theta0_k} exp(-s_k^2 / 2) (closed form).
double mean_square_reach(const SE2Chain& chain) {
  const auto& links = chain.links;
  double sum = 0.0;
  for (std::size_t i = 0; i < links.size(); ++i) {
    sum += links[i].length * links[i].length;
    std::complex<double> phase = 1.0;
    for (std::size_t j = i + 1; j < links.size(); ++j) {
      const double s =
          std::dynamic_pointer_cast<const WrappedNormal>(links[j].joint_error)->stddev();
      phase *= std::polar(std::exp(-0.5 * s * s), links[j].nominal_angle);
      sum += 2.0 * links[i].length * links[j].length * phase.real();
    }
  }
  return sum;
}

// The uniform rules on p_k = k dp. With H(p; x) the exact p-integrand of the position density
// (the angular average of its plane-wave expansion: H(0) = 1 / 2 pi, H''(0) = -E|X - x|^2 / 4 pi)
// the Euler-Maclaurin formula for int_0^inf p H dp gives, from the end p = 0,
//   paper rule:            - (dp^2 / 12) H(0) + (dp^4 / 720) 3 H''(0) + O(dp^6)
//   with the p = 0 node:                       (dp^4 / 720) 3 H''(0) + O(dp^6),
// i.e. the density is shifted by the constant -dp^2 / (24 pi) and by -dp^4 E|X - x|^2 / (960 pi).
// Over the box [-a, a]^2 (area A) the mass is short by dp^2 A / (24 pi) (2.7 % here) plus
// dp^4 A (2 a^2 / 3 + E|X|^2) / (960 pi) (4.3e-4 here); the end p_max only rings.
TEST(UnitMass, PaperRuleShiftsDensityByMinusDpSquaredOver24Pi) {
  constexpr double dp = 0.2;
  constexpr int count = 300;  // p in (0, 60], the project's reading of the paper
  const SE2Chain chain = kinerr::paper_chain(0.1);
  const auto factors = kinerr::factorize(chain);
  const RadialQuadrature paper_rule = RadialQuadrature::paper_uniform(dp, count);
  RadialQuadrature corrected = paper_rule;  // the same rule plus the p = 0 node
  corrected.nodes.insert(corrected.nodes.begin(), 0.0);
  corrected.weights.insert(corrected.weights.begin(), dp * dp / 12);
  const SE2SpectrumPlan plan_paper(kFullBand, paper_rule), plan_corrected(kFullBand, corrected);
  const SE2PositionDensity paper(plan_paper, plan_paper.position_row(factors), 6.0);
  const SE2PositionDensity fixed(plan_corrected, plan_corrected.position_row(factors), 6.0);

  constexpr double half = 3.6;
  const std::size_t cells = 120;  // h = 0.06 < 2 pi / 60
  const auto grid = kinerr::make_cartesian_grid(-half, half, cells, "m");
  const GridDensity a = paper.on_grid(grid), b = fixed.on_grid(grid);
  const double shift = dp * dp / (24 * pi);
  // Pointwise the two differ by exactly the constant: the p = 0 node adds
  // (dp^2 / 12) rho^_00(0) J_0(0) / 2 pi, and rho^_00(0) = 1. Rounding only.
  constexpr double kShiftTol = 1e-12;
  double worst = 0.0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    worst = std::max(worst, std::abs(a.values[i] - b.values[i] + shift));
  EXPECT_LE(worst, kShiftTol);

  const double area = (2 * half) * (2 * half);
  const double fourth_order =
      std::pow(dp, 4) * area * (2 * half * half / 3 + mean_square_reach(chain)) / (960 * pi);
  const double tolerance = ringing_mass(60.0, half - 3.0);
  const double mass_paper = kinerr::total_mass(a), mass_fixed = kinerr::total_mass(b);
  EXPECT_NEAR(mass_fixed, 1.0 - fourth_order, tolerance);
  EXPECT_NEAR(mass_paper, 1.0 - shift * area - fourth_order, tolerance);
  // The deficit is the paper rule's: far beyond the ringing and the fourth-order term.
  EXPECT_GT(1.0 - mass_paper, 20 * (tolerance + fourth_order));
  // The library's trapezoid rule adds the same node (and halves the last weight, which changes
  // only the ringing).
  const SE2SpectrumPlan plan_trap(kFullBand, RadialQuadrature::trapezoid(dp, count));
  const SE2PositionDensity trap(plan_trap, plan_trap.position_row(factors), 6.0);
  const double mass_trap = kinerr::total_mass(trap.on_grid(grid));
  EXPECT_NEAR(mass_trap, 1.0 - fourth_order, tolerance);
  RecordProperty("pointwise_shift_error", sci(worst));
  RecordProperty("paper_mass_deficit", sci(1.0 - mass_paper));
  RecordProperty("expected_deficit", sci(shift * area + fourth_order));
  RecordProperty("corrected_mass_minus_one", sci(mass_fixed - 1.0));
  RecordProperty("trapezoid_mass_minus_one", sci(mass_trap - 1.0));
  RecordProperty("fourth_order_term", sci(fourth_order));
  RecordProperty("tolerance", sci(tolerance));
}

// =============================================================================================
// (b), (c) Interpolation and the polar path
// =============================================================================================
// SE2RadialTable documents ~5e-11 of sum_k |mu_k C(k, c)|, the coefficient scale, which for these
// densities is within a factor ~10 of the peak: 1e-9 of the peak.
constexpr double kInterpolationTol = 1e-9;
// Polar synthesis vs direct(): the same sums of ~600 terms whose scale exceeds the peak ~10
// times, with two Bessel code paths (BesselTable vs bessel_j_orders) accurate to a few ulps.
constexpr double kDirectPathTol = 1e-11;

TEST(PositionDensity, InterpolationMatchesDirectSum) {
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  const SE2SpectrumPlan plan(kAccurateBand, accurate_rule());
  constexpr double r_max = 4.0;
  const SE2PositionDensity density(plan, plan.position_row(factors), r_max);
  kinerr::Rng rng(99);
  std::vector<std::pair<double, double>> points = {{0.0, 0.0},   {1e-12, 0.0},  {0.0, -1e-7},
                                                   {r_max, 0.0}, {0.0, -r_max}, {3.0, 0.0}};
  for (int i = 0; i < 1500; ++i) {
    const double r = r_max * std::sqrt(rng.uniform()), phi = 2 * pi * rng.uniform();
    points.emplace_back(r * std::cos(phi), r * std::sin(phi));
  }
  double peak = 0.0, worst = 0.0;
  std::vector<double> direct(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    direct[i] = density.direct(points[i].first, points[i].second);
    peak = std::max(peak, direct[i]);
  }
  for (std::size_t i = 0; i < points.size(); ++i)
    worst = std::max(worst, std::abs(density(points[i].first, points[i].second) - direct[i]));
  EXPECT_LE(worst, kInterpolationTol * peak);
  // Beyond r_max the density falls back to the direct sum.
  EXPECT_NEAR(density(4.5, 0.3), density.direct(4.5, 0.3), 1e-15);
  RecordProperty("max_error_over_peak", sci(worst / peak));
}

TEST(PositionDensity, PolarSynthesisMatchesCartesian) {
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  const SE2SpectrumPlan plan(kAccurateBand, accurate_rule());
  const Eigen::MatrixXcd row = plan.position_row(factors);
  const SE2PositionDensity density(plan, row, 4.0);
  const GridDensity polar_grid = kinerr::make_polar_grid(0.0, 0.0625, 60, 37, "m");
  const GridDensity polar = kinerr::SE2PolarSynthesis(plan, polar_grid).execute(row);
  const auto& r_axis = polar.axes[0];
  const auto& phi_axis = polar.axes[1];
  double peak = 0.0, worst_direct = 0.0, worst_interpolated = 0.0;
  for (double v : polar.values) peak = std::max(peak, v);
  for (std::size_t j = 0; j < r_axis.count; ++j)
    for (std::size_t l = 0; l < phi_axis.count; ++l) {
      const double r = r_axis.value(j), phi = phi_axis.value(l);
      const double v = polar.values[j * phi_axis.count + l];
      worst_direct = std::max(worst_direct,
                              std::abs(v - density.direct(r * std::cos(phi), r * std::sin(phi))));
      worst_interpolated =
          std::max(worst_interpolated, std::abs(v - density(r * std::cos(phi), r * std::sin(phi))));
    }
  EXPECT_LE(worst_direct, kDirectPathTol * peak);
  EXPECT_LE(worst_interpolated, kInterpolationTol * peak);
  RecordProperty("polar_vs_direct_over_peak", sci(worst_direct / peak));
  RecordProperty("polar_vs_interpolated_over_peak", sci(worst_interpolated / peak));
}

/// The polar synthesis uses the circle's mirror and half-turn symmetry when the angles allow it
/// (a full circle of 4Q angles from 0 or from half a step) and plain rows otherwise: every case
/// against the direct sum at the grid's own angles.
struct PhiAxisCase {
  const char* name;
  std::size_t count;
  double start_in_steps;  // start = this * step
};

class PolarAngles : public ::testing::TestWithParam<PhiAxisCase> {};

TEST_P(PolarAngles, MatchDirectSumAtEveryAngle) {
  const PhiAxisCase c = GetParam();
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  const SE2SpectrumPlan plan(kAccurateBand, accurate_rule());
  const Eigen::MatrixXcd row = plan.position_row(factors);
  const SE2PositionDensity density(plan, row, 4.0);
  GridDensity grid = kinerr::make_polar_grid(0.05, 0.25, 14, c.count, "m");
  grid.axes[1].start = c.start_in_steps * grid.axes[1].step;
  const kinerr::SE2PolarSynthesis synthesis(plan, grid);
  const GridDensity polar = synthesis.execute(row);
  const auto& r_axis = polar.axes[0];
  const auto& phi_axis = polar.axes[1];
  double peak = 0.0, worst = 0.0;
  for (double v : polar.values) peak = std::max(peak, v);
  for (std::size_t j = 0; j < r_axis.count; ++j)
    for (std::size_t l = 0; l < phi_axis.count; ++l) {
      const double r = r_axis.value(j), phi = phi_axis.value(l);
      worst = std::max(worst, std::abs(polar.values[j * phi_axis.count + l] -
                                       density.direct(r * std::cos(phi), r * std::sin(phi))));
    }
  EXPECT_LE(worst, kDirectPathTol * peak) << c.name;
  // Into a reused output: the same values (this second call also reads the radius blocks in the
  // opposite order, see SE2PolarSynthesis::execute); an output on another grid is refused.
  GridDensity reused = polar;
  std::fill(reused.values.begin(), reused.values.end(), -1.0);
  synthesis.execute(row, reused);
  EXPECT_EQ(reused.values, polar.values);
  GridDensity other = kinerr::make_polar_grid(0.05, 0.25, 14, c.count + 1, "m");
  EXPECT_THROW(synthesis.execute(row, other), kinerr::InvalidInput);
  RecordProperty("polar_vs_direct_over_peak", sci(worst / peak));
}

INSTANTIATE_TEST_SUITE_P(
    Symmetries, PolarAngles,
    ::testing::Values(PhiAxisCase{"mirror_and_half_turn_from_0", 360, 0.0},
                      PhiAxisCase{"mirror_and_half_turn_from_half_step", 36, 0.5},
                      PhiAxisCase{"four_angles", 4, 0.0}, PhiAxisCase{"count_2_mod_4", 38, 0.0},
                      PhiAxisCase{"odd_count", 37, 0.0}, PhiAxisCase{"shifted_start", 40, 0.3},
                      PhiAxisCase{"one_angle", 1, 0.0}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(PositionDensity, RejectsBadInput) {
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1));
  const SE2SpectrumPlan plan(4, RadialQuadrature::gauss_legendre(10.0, 2, 4));
  const Eigen::MatrixXcd row = plan.position_row(factors);
  EXPECT_THROW(SE2PositionDensity(plan, row, 0.0), kinerr::InvalidInput);
  EXPECT_THROW(SE2PositionDensity(plan, row, std::numeric_limits<double>::infinity()),
               kinerr::InvalidInput);
  EXPECT_THROW(SE2PositionDensity(plan, row.leftCols(3), 2.0), kinerr::InvalidInput);
  const SE2PositionDensity density(plan, row, 2.0);
  EXPECT_THROW(density.on_grid(kinerr::make_orientation_grid(8)), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::SE2PolarSynthesis(plan, kinerr::make_cartesian_grid(-1, 1, 4, "m")),
               kinerr::InvalidInput);
  const kinerr::SE2PolarSynthesis polar(plan, kinerr::make_polar_grid(0.0, 0.1, 4, 4, "m"));
  EXPECT_THROW(polar.execute(row.topRows(2)), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::full_density(plan, plan.full_spectrum(factors),
                                    kinerr::make_cartesian_grid(-1, 1, 4, "m")),
               kinerr::InvalidInput);
  const std::vector<std::complex<double>> even(4, 1.0);
  EXPECT_THROW(kinerr::orientation_marginal(even, kinerr::make_orientation_grid(8)),
               kinerr::InvalidInput);
}

// =============================================================================================
// (d) Position marginal against Monte Carlo
// =============================================================================================
// 4e6 draws binned on 32 x 32 cells of 0.2 x 0.2 over [-3.2, 3.2]^2; Fourier cell averages by
// 16 x 16 Gauss-Legendre points per cell (exact to ~1e-6 for the band-limited reconstruction,
// whose highest frequency p_max = 150 makes p_max w / 2 = 15 radians across a cell). Resolution:
// M = 20, p_max = 150 on 60 Gauss-Legendre panels of 10 nodes.
//
// The Fourier method's own error: the 3-link density jumps at the workspace edge r = R (by up to
// J = 0.6, the largest density just inside r = 3, from 8e6 Monte Carlo draws), and the sharp p
// cut-off rings around it with envelope J / (pi p_max delta) at distance delta. Cells within
// 2 cell widths of the edge get that allowance (delta floored at w / 2 for cells the edge cuts)
// and stay out of the chi-square; every other cell gets none. Elsewhere the density is
// continuous except for weak logarithmic singularities on the fold circles, whose ringing at
// this p_max is far below the sampling noise (checked by the chi-square, which would grow with it).
constexpr int kMonteCarloSamples = 4'000'000;
constexpr int kCells = 32;
constexpr double kBox = 3.2;
constexpr int kMcBand = 20;
constexpr int kSubPoints = 16;
constexpr double kEdgeJump = 0.6;
constexpr double kEdgeBandCells = 2.0;

std::vector<double> cell_measures(const Histogram2D& h) {
  return std::vector<double>(h.counts.size(), h.width() * h.width());
}

/// Edge-ringing allowance per cell for a workspace edge at radius `reach` (0 away from it).
std::vector<double> edge_allowance(const Histogram2D& h, double reach, double pmax) {
  std::vector<double> out(h.counts.size(), 0.0);
  const double w = h.width();
  for (int i = 0; i < h.cells; ++i)
    for (int j = 0; j < h.cells; ++j) {
      const double x0 = h.lo + i * w, y0 = h.lo + j * w;
      // Nearest and farthest distance of the cell [x0, x0 + w] x [y0, y0 + w] from the origin.
      const double nx = std::clamp(0.0, x0, x0 + w), ny = std::clamp(0.0, y0, y0 + w);
      const double fx = std::max(std::abs(x0), std::abs(x0 + w));
      const double fy = std::max(std::abs(y0), std::abs(y0 + w));
      const double r_near = std::hypot(nx, ny), r_far = std::hypot(fx, fy);
      const double delta = (r_near <= reach && reach <= r_far)
                               ? 0.0
                               : std::min(std::abs(r_near - reach), std::abs(r_far - reach));
      if (delta <= kEdgeBandCells * w)
        out[i * h.cells + j] = kEdgeJump / (pi * pmax * std::max(delta, 0.5 * w));
    }
  return out;
}

Comparison compare_positions(const Histogram2D& mc, const SE2PositionDensity& density,
                             const std::vector<double>& allowance) {
  return compare_counts(mc.counts, mc.total, cell_averages(density, mc, kSubPoints),
                        cell_measures(mc), allowance);
}

TEST(PositionVsMonteCarlo, PaperGeometryStandardSigma2Point3) {
  const SE2Chain chain = paper_geometry_standard(0.3);
  const SE2SpectrumPlan plan(kMcBand, accurate_rule());
  const SE2PositionDensity density(plan, plan.position_row(kinerr::factorize(chain)), 5.0);
  const Histogram2D mc =
      monte_carlo_positions(chain, kMonteCarloSamples, 2024, -kBox, kBox, kCells);
  const Comparison c = compare_positions(mc, density, edge_allowance(mc, 3.0, kAccuratePmax));
  EXPECT_LE(c.worst_excess, 0.0);
  EXPECT_LE(c.chi2_per_cell(), c.chi2_bound());
  EXPECT_GT(c.chi2_cells, 200);  // the chi-square is not vacuous
  record(c, "");
}

TEST(PositionVsMonteCarlo, ConvolutionOrderMattersForDifferentLinks) {
  SE2Chain chain;
  chain.links = {
      {1.2, pi / 6, standard(0.5)}, {1.0, -pi / 4, standard(0.6)}, {0.8, pi / 3, standard(0.45)}};
  SE2Chain reversed;
  reversed.links.assign(chain.links.rbegin(), chain.links.rend());
  const SE2SpectrumPlan plan(kMcBand, accurate_rule());
  const SE2PositionDensity forward(plan, plan.position_row(kinerr::factorize(chain)), 5.0);
  // rho^_1 rho^_2 rho^_3 instead of rho^_3 rho^_2 rho^_1: the link spectra multiplied in the
  // order of the links instead of the reversed order that the convolution theorem demands.
  const SE2PositionDensity backward(plan, plan.position_row(kinerr::factorize(reversed)), 5.0);
  const Histogram2D mc = monte_carlo_positions(chain, kMonteCarloSamples, 77, -kBox, kBox, kCells);
  const auto allowance = edge_allowance(mc, 3.0, kAccuratePmax);
  const Comparison good = compare_positions(mc, forward, allowance);
  const Comparison bad = compare_positions(mc, backward, allowance);
  EXPECT_LE(good.worst_excess, 0.0);
  EXPECT_LE(good.chi2_per_cell(), good.chi2_bound());
  EXPECT_GT(bad.chi2_per_cell(), 100 * bad.chi2_bound());
  EXPECT_GT(bad.worst_excess, 1000.0);
  record(good, "forward_");
  record(bad, "reversed_");
}

TEST(PositionVsMonteCarlo, FiveLinkArm) {
  // Five links of 0.6 (reach 3): the density is continuous at the workspace edge, so no cell
  // gets an allowance and the chi-square runs over all well-populated cells.
  SE2Chain chain;
  for (int i = 0; i < 5; ++i) chain.links.push_back({0.6, pi / 6, standard(0.4)});
  const SE2SpectrumPlan plan(kMcBand, accurate_rule());
  const SE2PositionDensity density(plan, plan.position_row(kinerr::factorize(chain)), 5.0);
  const Histogram2D mc = monte_carlo_positions(chain, kMonteCarloSamples, 5, -kBox, kBox, kCells);
  const Comparison c = compare_positions(mc, density, std::vector<double>(mc.counts.size(), 0.0));
  EXPECT_LE(c.worst_excess, 0.0);
  EXPECT_LE(c.chi2_per_cell(), c.chi2_bound());
  record(c, "");
}

// =============================================================================================
// (e) Orientation marginal: sum of independent wrapped normals
// =============================================================================================
// theta_ee = sum(theta0_i + e_i) is a wrapped normal with the summed variance. Truncation at
// N = 40: sum_{n > 40} 2 e^{-n^2 v/2} / 2 pi < 1e-100 for v >= 0.3; rounding of 81 unit phases
// times coefficients <= 1: a few 1e-16 on values <= 1.
constexpr double kOrientationTol = 1e-14;

double wrapped_normal(double theta, double mean, double variance) {
  const double s = std::sqrt(variance);
  double sum = 0.0;
  for (int k = -10; k <= 10; ++k) {
    const double z = (theta - mean + 2 * pi * k) / s;
    sum += std::exp(-0.5 * z * z);
  }
  return sum / (std::sqrt(2 * pi) * s);
}

TEST(OrientationMarginal, IsWrappedNormalOfSummedVariances) {
  struct Case {
    SE2Chain chain;
    double mean, variance;
  };
  SE2Chain mixed;
  mixed.links = {{1.0, 0.5, standard(0.2)}, {0.3, -1.5, standard(0.5)}, {2.0, 2.5, standard(1.0)}};
  const std::vector<Case> cases = {
      {kinerr::paper_chain(0.1), pi / 2, 3 * 0.2},  // eq. 9: variance 2 sigma2 per joint
      {kinerr::paper_chain(0.3), pi / 2, 3 * 0.6},
      {mixed, 1.5, 0.04 + 0.25 + 1.0}};
  for (const auto& c : cases) {
    const auto factors = kinerr::factorize(c.chain);
    const SE2SpectrumPlan plan(4, RadialQuadrature::gauss_legendre(10.0, 1, 4));
    const GridDensity d = kinerr::orientation_marginal(plan.orientation_coefficients(factors, 40),
                                                       kinerr::make_orientation_grid(360));
    double worst = 0.0;
    for (std::size_t l = 0; l < d.values.size(); ++l)
      worst = std::max(
          worst, std::abs(d.values[l] - wrapped_normal(d.axes[0].value(l), c.mean, c.variance)));
    EXPECT_LE(worst, kOrientationTol) << "variance " << c.variance;
    RecordProperty("max_abs_error_variance_" + std::to_string(c.variance), sci(worst));
    // A low band limit is visibly wrong for the narrowest case: the comparison can fail.
    if (c.variance < 1.0) {
      const GridDensity low = kinerr::orientation_marginal(
          plan.orientation_coefficients(factors, 1), kinerr::make_orientation_grid(360));
      double low_error = 0.0;
      for (std::size_t l = 0; l < low.values.size(); ++l)
        low_error = std::max(low_error, std::abs(low.values[l] - d.values[l]));
      EXPECT_GT(low_error, 1e-2);
    }
  }
}

// =============================================================================================
// (f) Full density against Monte Carlo in (x, y, theta)
// =============================================================================================
// 16 x 16 x 8 cells (0.4 x 0.4 x pi/4) over [-3.2, 3.2]^2 x [-pi, pi), 4e6 draws. A 3-link arm's
// full density has inverse-square-root singularities where the arm is stretched or folded (the
// map from three joint angles to SE(2) is singular there), which a band limit smears over many
// cells; an 8-link arm of the same reach (L = 0.375, s = 0.5) has a continuous density, for which
// M = 16, p_max = 60 is converged (raising M to 24 changes the cell averages by ~1e-5 of the
// peak). Cell averages by composite Simpson on 6 x 6 x 4 sub-intervals per cell: O(h^4), below
// 1e-5 of the peak for this smooth density. No allowance: the statistics are those of the
// sampling noise alone.
TEST(FullDensityVsMonteCarlo, CellAveragesMatch) {
  SE2Chain chain;
  for (int i = 0; i < 8; ++i) chain.links.push_back({0.375, pi / 6, standard(0.5)});
  const auto factors = kinerr::factorize(chain);
  const SE2SpectrumPlan plan(16, RadialQuadrature::gauss_legendre(60.0, 24, 10));
  constexpr int cells_xy = 16, cells_t = 8, sub_xy = 6, sub_t = 4;  // sub-intervals, even
  const double cw = 2 * kBox / cells_xy, ct = 2 * pi / cells_t;
  GridDensity grid;
  grid.kind = kinerr::GridKind::cartesian_xytheta;
  const std::size_t nxy = cells_xy * sub_xy + 1, nt = cells_t * sub_t + 1;  // cell edges included
  grid.axes = {{"x", "m", -kBox, cw / sub_xy, nxy},
               {"y", "m", -kBox, cw / sub_xy, nxy},
               {"theta", "rad", -pi, ct / sub_t, nt}};
  const GridDensity fine = kinerr::full_density(plan, plan.full_spectrum(factors), grid);
  const auto simpson = [](int i, int intervals) {
    return (i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
  };
  std::vector<double> fourier(cells_xy * cells_xy * cells_t, 0.0);
  const double norm = 1.0 / (27.0 * sub_xy * sub_xy * sub_t);  // (1/3)^3 / (sub_xy^2 sub_t)
  for (int ci = 0; ci < cells_xy; ++ci)
    for (int cj = 0; cj < cells_xy; ++cj)
      for (int cl = 0; cl < cells_t; ++cl) {
        double sum = 0.0;
        for (int a = 0; a <= sub_xy; ++a)
          for (int b = 0; b <= sub_xy; ++b)
            for (int c = 0; c <= sub_t; ++c) {
              const std::size_t i = ci * sub_xy + a, j = cj * sub_xy + b, l = cl * sub_t + c;
              sum += simpson(a, sub_xy) * simpson(b, sub_xy) * simpson(c, sub_t) *
                     fine.values[(i * nxy + j) * nt + l];
            }
        fourier[(ci * cells_xy + cj) * cells_t + cl] = sum * norm;
      }

  // Independent Monte Carlo in (x, y, theta).
  std::vector<double> counts(fourier.size(), 0.0);
  kinerr::Rng rng(4242);
  for (int s = 0; s < kMonteCarloSamples; ++s) {
    double a = 0.0, x = 0.0, y = 0.0;
    for (const auto& link : chain.links) {
      a += link.nominal_angle + link.joint_error->sample(rng);
      x += link.length * std::cos(a);
      y += link.length * std::sin(a);
    }
    const int i = static_cast<int>(std::floor((x + kBox) / cw));
    const int j = static_cast<int>(std::floor((y + kBox) / cw));
    const int l =
        std::clamp(static_cast<int>(std::floor((kinerr::wrap_angle(a) + pi) / ct)), 0, cells_t - 1);
    if (i >= 0 && i < cells_xy && j >= 0 && j < cells_xy)
      counts[(i * cells_xy + j) * cells_t + l] += 1;
  }
  const Comparison c = compare_counts(counts, kMonteCarloSamples, fourier,
                                      std::vector<double>(fourier.size(), cw * cw * ct),
                                      std::vector<double>(fourier.size(), 0.0));
  EXPECT_LE(c.worst_excess, 0.0);
  EXPECT_LE(c.chi2_per_cell(), c.chi2_bound());
  EXPECT_GT(c.chi2_cells, 400);
  record(c, "");
}

}  // namespace
