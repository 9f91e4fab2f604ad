// Link errors (se2/link_error.hpp) and the tool-frame factors (se2/tool_frame.hpp): Fourier
// matrices against quadrature of the definition F(p) = E[U(g^{-1}, p)] written here with
// std::cyl_bessel_j or se2_iur(); batched products against the dense matrices; the tool-frame
// identity g = g_nom c_1 ... c_K on explicit error values; twisted transforms; position densities
// of base-frame and tool-frame products against each other and against Monte Carlo.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/app/csv.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/link_error.hpp"
#include "kinerr/se2/sampling.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "kinerr/se2/synthesis.hpp"
#include "kinerr/se2/tool_frame.hpp"
#include "test_support.hpp"

namespace {

using namespace kinerr;
using cd = std::complex<double>;
using kinerr::testing::MatricesNear;
constexpr double pi = std::numbers::pi;

/// Composite Simpson on [a, b] with `intervals` (even) intervals of a complex matrix integrand.
Eigen::MatrixXcd simpson(const std::function<Eigen::MatrixXcd(double)>& f, double a, double b,
                         int intervals) {
  const double h = (b - a) / intervals;
  Eigen::MatrixXcd sum = f(a) + f(b);
  for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return sum * (h / 3.0);
}

SE2SpectrumPlan small_plan(int band, double p_max) {
  return SE2SpectrumPlan(band, RadialQuadrature::gauss_legendre(p_max, 2, 4));
}

// Simpson with 20000 intervals over supports of <= 20 rad of phase: error ~ (h w)^4 / 180 per unit
// length, ~1e-15; the library's Gauss-Legendre rules are exact to rounding. 1e-11 relative in l2.
constexpr double kQuadratureTol = 1e-11;

TEST(LengthError, FourierMatrixIsTheMeanOfTheTranslationTransform) {
  const double length = 0.8;
  const std::vector<std::pair<LengthErrorModelPtr, std::pair<double, double>>> models{
      {std::make_shared<NormalLengthError>(0.05), {-0.5, 0.5}},
      {std::make_shared<UniformLengthError>(0.2), {-0.1, 0.1}}};
  const auto plan = small_plan(6, 40.0);
  for (const auto& [model, support] : models) {
    const auto factor = make_length_error_factor(length, model);
    for (std::size_t k = 0; k < plan.node_count(); ++k) {
      const double p = plan.node(k);
      const auto reference = simpson(
          [&](double d) -> Eigen::MatrixXcd {
            return model->pdf(d) * se2_iur(SE2::translation(length + d, 0.0), p, 6).adjoint();
          },
          support.first, std::nextafter(support.second, 0.0), 20000);
      Eigen::MatrixXcd f;
      factor->fourier_matrix(plan, k, f);
      EXPECT_TRUE(MatricesNear(f, reference, kQuadratureTol))
          << "node " << k << " " << model->describe().dump();
    }
  }
}

/// rows(k, :) F(p_k) by the dense matrices, the reference for apply_right.
Eigen::MatrixXcd dense_product(const SE2Factor& factor, const SE2SpectrumPlan& plan,
                               const Eigen::MatrixXcd& rows) {
  Eigen::MatrixXcd out(rows.rows(), rows.cols()), f;
  for (Eigen::Index k = 0; k < rows.rows(); ++k) {
    factor.fourier_matrix(plan, static_cast<std::size_t>(k), f);
    out.row(k) = rows.row(k) * f;
  }
  return out;
}

std::vector<SE2> measured_frames() {
  return {
      {0.010, -0.004, 0.02}, {-0.006, 0.002, -0.01}, {0.001, 0.008, 0.005}, {0.004, -0.001, -0.03}};
}

TEST(LinkErrorFactors, BatchedProductsEqualTheDenseMatricesOnEveryBlock) {
  const auto plan = small_plan(9, 60.0);
  FrameErrorSamples frames;
  frames.samples = measured_frames();
  frames.position_smoothing = 0.003;
  const std::vector<SE2FactorPtr> factors{
      make_length_error_factor(0.7, std::make_shared<NormalLengthError>(0.02)),
      make_length_error_factor(0.0, std::make_shared<UniformLengthError>(0.05), 0.7),
      make_frame_error_factors(frames).front(),
      make_conjugated_rotation(SE2(0.4, -0.3, 0.6), std::make_shared<VonMises>(300.0)),
      make_conjugated_rotation(SE2(0.2, 0.5, -1.0), std::make_shared<UniformBacklash>(0.08))};
  Rng rng(5);
  Eigen::MatrixXcd rows(static_cast<Eigen::Index>(plan.node_count()), plan.dimension());
  for (Eigen::Index i = 0; i < rows.size(); ++i) rows.data()[i] = cd(rng.normal(), rng.normal());
  for (const auto& factor : factors) {
    Eigen::MatrixXcd batched = rows;
    factor->apply_right(plan, batched);
    // Dense products sum the same terms in another order: rounding only.
    EXPECT_TRUE(MatricesNear(batched, dense_product(*factor, plan, rows), 1e-13));
    // A block of nodes on its own gives the same rows.
    Eigen::MatrixXcd block = rows.middleRows(3, 4);
    dynamic_cast<const TwistableFactor&>(*factor).apply_right_nodes(plan, 3, block);
    EXPECT_TRUE(MatricesNear(block, batched.middleRows(3, 4), 1e-15));
  }
}

TEST(FrameError, FourierMatrixIsTheSampleMeanTimesTheBlur) {
  const auto plan = small_plan(7, 80.0);
  FrameErrorSamples frames;
  frames.samples = measured_frames();
  frames.position_smoothing = 0.004;
  frames.angle_smoothing = 0.01;
  const auto factors = make_frame_error_factors(frames);
  ASSERT_EQ(factors.size(), 2u) << "samples, then the angle blur as its own rotation";
  for (std::size_t k = 0; k < plan.node_count(); ++k) {
    const double p = plan.node(k);
    Eigen::MatrixXcd reference = Eigen::MatrixXcd::Zero(15, 15);
    for (const SE2& g : frames.samples) reference += se2_iur(g, p, 7).adjoint() / 4.0;
    reference *= std::exp(-0.5 * p * p * 0.004 * 0.004);
    Eigen::MatrixXcd f;
    factors[0]->fourier_matrix(plan, k, f);
    EXPECT_TRUE(MatricesNear(f, reference, 1e-14));
    factors[1]->fourier_matrix(plan, k, f);
    for (int n = -7; n <= 7; ++n)
      EXPECT_NEAR(f(n + 7, n + 7).real(), std::exp(-0.5 * n * n * 1e-4), 1e-15);
  }
  FrameErrorSamples empty;
  EXPECT_THROW(make_frame_error_factors(empty), InvalidInput);
  frames.position_smoothing = -1.0;
  EXPECT_THROW(make_frame_error_factors(frames), InvalidInput);
}

TEST(ToolFrame, ConjugatedRotationIsTheMeanOverTheJointError) {
  // c(e) = h^{-1} R(e) h, built here from group products; the mean of U(c(e)^{-1}, p) over
  // e ~ WN(0.05) on +-10 s (mass outside ~1e-23).
  const SE2 h(0.35, -0.2, 0.4);
  const auto model = std::make_shared<WrappedNormal>(WrappedNormal::standard(0.05));
  const auto factor = make_conjugated_rotation(h, model);
  const auto plan = small_plan(8, 50.0);
  for (std::size_t k = 0; k < plan.node_count(); ++k) {
    const double p = plan.node(k);
    const auto reference = simpson(
        [&](double e) -> Eigen::MatrixXcd {
          return model->pdf(e) * se2_iur(h.inverse() * SE2::rotation(e) * h, p, 8).adjoint();
        },
        -0.5, 0.5, 20000);
    Eigen::MatrixXcd f;
    factor->fourier_matrix(plan, k, f);
    EXPECT_TRUE(MatricesNear(f, reference, kQuadratureTol)) << "node " << k;
  }
}

/// A 3-link arm with every kind of error, a base pose and a tool offset (lengths in m).
SE2Chain mixed_chain() {
  SE2Chain chain;
  chain.base = SE2(0.1, -0.05, 0.3);
  chain.tool = SE2(0.05, 0.02, -0.2);
  auto frames = std::make_shared<FrameErrorSamples>();
  frames->samples = measured_frames();
  frames->position_smoothing = 0.002;
  frames->angle_smoothing = 0.005;
  chain.links.push_back({0.5, 0.4, std::make_shared<VonMises>(20000.0),
                         std::make_shared<NormalLengthError>(0.004), nullptr});
  chain.links.push_back({0.35, -0.9, std::make_shared<UniformBacklash>(0.03), nullptr, frames});
  chain.links.push_back({0.2, 0.6, std::make_shared<WrappedNormal>(WrappedNormal::standard(0.02)),
                         std::make_shared<UniformLengthError>(0.01), nullptr});
  return chain;
}

TEST(ToolFrame, NominalPoseTimesConjugatedErrorsIsTheChain) {
  // With K values per factor, factor i's value v is F_i^{-1}((v + 1/2)/K) in both
  // factorizations; pick the same value index for each error and compare the end poses.
  const SE2Chain chain = mixed_chain();
  const auto base = factorize(chain);
  const ToolFrameFactors tool = factorize_tool_frame(chain);
  EXPECT_NEAR((tool.nominal.translation() - chain.nominal_end_pose().translation()).norm(), 0.0,
              1e-15);
  std::vector<const SE2Factor*> random_base, random_tool;
  for (const auto& f : base)
    if (!f->deterministic()) random_base.push_back(f.get());
  for (const auto& f : tool.factors) random_tool.push_back(f.get());
  ASSERT_EQ(random_base.size(), random_tool.size());
  constexpr int kValues = 5;
  for (int v = 0; v < kValues; ++v) {
    SE2 g_base = SE2::identity(), g_tool = tool.nominal;
    std::size_t r = 0;
    for (const auto& f : base)
      g_base = g_base * (f->deterministic() ? f->nominal()
                                            : f->enumerate(kValues)[(v + r++) % kValues].pose);
    r = 0;
    for (const auto* f : random_tool)
      g_tool = g_tool * f->enumerate(kValues)[(v + r++) % kValues].pose;
    EXPECT_NEAR(g_base.x(), g_tool.x(), 1e-14);
    EXPECT_NEAR(g_base.y(), g_tool.y(), 1e-14);
    EXPECT_NEAR(wrap_angle(g_base.theta() - g_tool.theta()), 0.0, 1e-14);
  }
}

TEST(ToolFrame, TwistByAnIntegerShiftsTheRowIndex) {
  // E[e^{i m theta} U(g^{-1})]_{0n} = E[U(g^{-1})]_{m, n+m}: row 0 of the product twisted by m is
  // row m of the untwisted product, shifted. Truncation at |n| <= M touches both only where the
  // coefficients have decayed (errors of ~0.02 rad, radii ~0.4 m, p <= 40: |n| <~ 12 << M = 30).
  const ToolFrameFactors tool = factorize_tool_frame(mixed_chain());
  const auto plan = small_plan(30, 40.0);
  const int m = 3, band = 30;
  Eigen::MatrixXcd twisted =
      Eigen::MatrixXcd::Zero(static_cast<Eigen::Index>(plan.node_count()), plan.dimension());
  twisted.col(band).setOnes();
  Eigen::MatrixXcd shifted = twisted;
  shifted.col(band).setZero();
  shifted.col(band + m).setOnes();
  for (auto it = tool.factors.rbegin(); it != tool.factors.rend(); ++it) {
    dynamic_cast<const TwistableFactor&>(**it).apply_right_twisted(plan, 0, twisted, m);
    (*it)->apply_right(plan, shifted);
  }
  EXPECT_TRUE(MatricesNear(twisted.middleCols(band - 15, 31), shifted.middleCols(band - 15 + m, 31),
                           1e-12));
  for (const auto& f : tool.factors) {
    const auto& t = dynamic_cast<const TwistableFactor&>(*f);
    EXPECT_NEAR(std::abs(t.twisted_orientation(2.0) - f->orientation_coefficient(2)), 0.0, 1e-14);
  }
}

/// Position density at world points from a factor list whose product is the pose in `frame`.
std::vector<double> density_at(const std::vector<SE2FactorPtr>& factors, const SE2& frame,
                               const SE2SpectrumPlan& plan,
                               const std::vector<Eigen::Vector2d>& points, double r_max) {
  const SE2PositionDensity density(plan, plan.position_row(factors), r_max);
  std::vector<double> out;
  const SE2 inverse = frame.inverse();
  for (const auto& x : points) {
    const Eigen::Vector2d local = inverse.act(x);
    out.push_back(density(local.x(), local.y()));
  }
  return out;
}

TEST(ToolFrame, PositionDensityAgreesWithTheBaseFrameAndWithMonteCarlo) {
  const SE2Chain chain = mixed_chain();
  const ToolFrameFactors tool = factorize_tool_frame(chain);
  const Eigen::Vector2d centre = chain.nominal_end_pose().translation();
  // Spread: 4-7 mm in every direction (VM 0.007 rad at ~0.9 m, uniform +-0.015 rad at ~0.4 m,
  // WN 0.02 rad at 0.25 m, lengths 4-5 mm). The base frame needs M ~ p_max * reach, so the two
  // factorizations are compared on a p range of 200/m (base M = 300 > 200 * 1.2 m): the same
  // p-integral, two exact products. The tool frame is then checked at full resolution
  // (p_max = 1600/m ~ 8 / 5 mm, M = 64 > p_max * 3 cm) against Monte Carlo.
  std::vector<Eigen::Vector2d> points;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) points.push_back(centre + Eigen::Vector2d(0.004 * i, 0.004 * j));
  const SE2SpectrumPlan coarse_tool(40, RadialQuadrature::gauss_legendre(200.0, 10, 10));
  const SE2SpectrumPlan coarse_base(300, RadialQuadrature::gauss_legendre(200.0, 30, 10));
  const auto a = density_at(tool.factors, tool.nominal, coarse_tool, points, 0.2);
  const auto b = density_at(factorize(chain), SE2::identity(), coarse_base, points, 1.5);
  double peak = 0.0, diff = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    peak = std::max(peak, b[i]);
    diff = std::max(diff, std::abs(a[i] - b[i]));
  }
  // Same p-integral, two exact factorizations: agreement to the truncation of the base frame's
  // band (1e-6 of the peak).
  EXPECT_LT(diff, 1e-6 * peak) << "peak " << peak;

  // Against Monte Carlo on 4 mm cells: the tool-frame density integrated over each cell by a
  // 4x4 Gauss rule against the histogram; tolerance from the counts.
  const SE2SpectrumPlan fine(64, RadialQuadrature::gauss_legendre(1600.0, 16, 10));
  const SE2PositionDensity density(fine, fine.position_row(tool.factors), 0.1);
  GridDensity grid = make_cartesian_grid(-0.03, 0.03, 15, "m");
  grid.axes[0].start += centre.x();
  grid.axes[1].start += centre.y();
  MonteCarloOptions options;
  options.samples = 4'000'000;
  options.seed = 11;
  std::vector<GridDensity> grids{grid};
  monte_carlo(factorize(chain), grids, options);
  const double cell = grid.axes[0].step;
  const double g4[] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                       0.8611363115940526};
  const double w4[] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                       0.3478548451374538};
  const SE2 inverse = tool.nominal.inverse();
  int outliers = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < grid.axes[0].count; ++i)
    for (std::size_t j = 0; j < grid.axes[1].count; ++j) {
      double mass = 0.0;
      for (int u = 0; u < 4; ++u)
        for (int v = 0; v < 4; ++v) {
          const Eigen::Vector2d x(grid.axes[0].value(i) + 0.5 * cell * g4[u],
                                  grid.axes[1].value(j) + 0.5 * cell * g4[v]);
          const Eigen::Vector2d local = inverse.act(x);
          mass += 0.25 * cell * cell * w4[u] * w4[v] * density(local.x(), local.y());
        }
      const double count_fraction = grids[0].values[i * grid.axes[1].count + j] * cell * cell;
      const double sigma = std::sqrt(std::max(mass, 1e-7) * (1.0 - mass) / options.samples);
      const double z = std::abs(mass - count_fraction) / sigma;
      worst = std::max(worst, z);
      outliers += z > 4.5;
    }
  // 225 cells: P(any |z| > 4.5) ~ 225 * 7e-6 ~ 0.2%; the seed is fixed.
  EXPECT_EQ(outliers, 0) << "worst z " << worst;
}

TEST(Csv, ParsesHeadersCommentsAndRefusesBadRecords) {
  const CsvTable t = parse_csv("# measured\nx,y,theta\n1, 2, 3\n\n4,5,6\n", "f.csv", "field");
  EXPECT_EQ(t.header, (std::vector<std::string>{"x", "y", "theta"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[1][2], 6.0);
  EXPECT_EQ(t.lines[1], 5);
  EXPECT_EQ(t.column("theta", "field"), 2u);
  EXPECT_THROW(t.column("z", "field"), InvalidInput);
  EXPECT_THROW(parse_csv("x\n", "f.csv", "field"), InvalidInput);            // no records
  EXPECT_THROW(parse_csv("1,2\n3\n", "f.csv", "field"), InvalidInput);       // ragged
  EXPECT_THROW(parse_csv("x,y\n1,oops\n", "f.csv", "field"), InvalidInput);  // not a number
  EXPECT_THROW(read_csv("/nonexistent/kinerr.csv", "field"), InvalidInput);
}

}  // namespace
