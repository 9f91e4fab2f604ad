// Tolerance queries (se2/queries.hpp): the closed-form disc probability against the synthesized
// density integrated over the disc by a polar Gauss rule; moments against the closed form of a
// one-link arm; the joint (disc x orientation window) probability computed two independent ways
// (integer rows in the base frame, twisted transforms with oscillatory weights in the tool
// frame); every query against a seeded Monte Carlo run with tolerances from its standard errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/angle.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/factors.hpp"
#include "kinerr/se2/link_error.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/synthesis.hpp"
#include "test_support.hpp"

namespace {

using namespace kinerr;
constexpr double pi = std::numbers::pi;
constexpr double arcmin = pi / (180.0 * 60.0);

// Monte Carlo comparisons: |Fourier - MC| <= kSigmas standard errors. With ~30 comparisons per
// test, 4.5 sigma gives a false-alarm chance of ~2e-4 (seeds fixed, so the outcome is
// reproducible); the Fourier errors at these resolutions are below 0.3 standard errors.
constexpr double kSigmas = 4.5;

TEST(Queries, DiscFormulaEqualsTheDensityIntegratedOverTheDisc) {
  // The paper's arm (sigma^2 = 0.1, eq. 9): P(|x - x0| < eps) from rhohat_00 of the shifted
  // product against a polar Gauss rule (64 radii x 256 angles) on the synthesized density. The
  // discs stay within 1.4 < r < 2.8, where the density is smooth, so the rule is exact to ~1e-10.
  const SE2Chain chain = paper_chain(0.1, 3);
  const SE2SpectrumPlan plan(40, RadialQuadrature::gauss_legendre(60.0, 40, 10));
  const PoseModel model = base_frame_model(chain);
  const SE2PositionDensity density(plan, plan.position_row(model.factors), 3.5);
  const Eigen::Vector2d x0(1.2, 1.7);
  std::vector<double> gx, gw;
  gauss_legendre_rule(64, gx, gw);
  for (double eps : {0.1, 0.3, 0.6}) {
    double integral = 0.0;
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double r = 0.5 * eps * (gx[i] + 1.0);
      for (int l = 0; l < 256; ++l) {
        const double a = 2 * pi * l / 256;
        integral += 0.5 * eps * gw[i] * r * (2 * pi / 256) *
                    density(x0.x() + r * std::cos(a), x0.y() + r * std::sin(a));
      }
    }
    const double closed = disc_probabilities(plan, model, x0, std::vector<double>{eps})[0];
    EXPECT_NEAR(closed, integral, 1e-9) << "eps " << eps;
  }
}

TEST(Queries, ShiftedQuestionsEqualTheProductWithTheTranslationInFront) {
  // The queries read a shift T(-x0) from the unshifted product (se2/queries.cpp, shifted_column);
  // the reference is the plan's own product of the factor list with the fixed transform T(-x0)
  // in front, summed here with bessel_j(). Both are the same truncated product in another order
  // of summation: 1e-13 leaves room for rounding in sums of ~800 terms of modulus <= 1.
  const SE2Chain chain = paper_chain(0.1, 3);
  const SE2SpectrumPlan plan(40, RadialQuadrature::gauss_legendre(60.0, 40, 10));
  const PoseModel model = base_frame_model(chain);
  for (const Eigen::Vector2d x0 : {Eigen::Vector2d(1.2, 1.7), Eigen::Vector2d(-0.4, 2.9)}) {
    std::vector<SE2FactorPtr> shifted{make_fixed_transform(SE2::translation(-x0.x(), -x0.y()))};
    shifted.insert(shifted.end(), model.factors.begin(), model.factors.end());
    const Eigen::MatrixXcd row = plan.position_row(shifted);
    const auto& q = plan.quadrature();
    for (double eps : {0.1, 0.3, 0.6}) {
      double reference = 0.0;
      for (std::size_t k = 0; k < q.size(); ++k)
        reference += q.weights[k] * row(static_cast<Eigen::Index>(k), 40).real() * eps *
                     bessel_j(1, q.nodes[k] * eps) / q.nodes[k];
      EXPECT_NEAR(disc_probabilities(plan, model, x0, std::vector<double>{eps})[0], reference,
                  1e-13)
          << "eps " << eps;
    }
  }
}

TEST(Queries, RadiusIsTheFirstCrossingOfItsProbability) {
  // The radius search (bracketing scans, then Newton on P(r) - q): P at the radius is q to
  // ~1e-14 (rounding in P), and P stays below q on 400 radii short of it (the first crossing).
  const SE2Chain chain = paper_chain(0.1, 3);
  const SE2SpectrumPlan plan(40, RadialQuadrature::gauss_legendre(60.0, 40, 10));
  const PoseModel model = base_frame_model(chain);
  QuerySpec spec;
  spec.target = chain.nominal_end_pose();
  spec.eps = {};
  spec.radius_probabilities = {0.05, 0.5, 0.9, 0.99, 0.9999};
  spec.hdr_probabilities = {};
  spec.moments = false;
  const QueryAnswers a = answer_queries(plan, model, spec);
  ASSERT_EQ(a.radii.size(), spec.radius_probabilities.size());
  const Eigen::Vector2d x0 = spec.target.translation();
  for (const auto& r : a.radii) {
    std::vector<double> below;
    for (int i = 1; i <= 400; ++i) below.push_back(r.radius * i / 400.0 * (1.0 - 1e-9));
    const double at = disc_probabilities(plan, model, x0, std::vector<double>{r.radius})[0];
    EXPECT_NEAR(at, r.probability, 1e-12) << "q " << r.probability;
    const std::vector<double> p = disc_probabilities(plan, model, x0, below);
    EXPECT_LT(*std::max_element(p.begin(), p.end()), r.probability) << "q " << r.probability;
  }
}

TEST(Queries, MomentsOfOneLinkAreTheClosedForm) {
  // x = L e^{i (theta0 + e)}: E[z] = L e^{i theta0} c_1, E|z|^2 = L^2, E[z^2] = L^2 e^{2 i theta0}
  // c_2.
  const double length = 0.7, theta0 = 0.4;
  const auto model_error = std::make_shared<VonMises>(5.0);
  SE2Chain chain;
  chain.links.push_back({length, theta0, model_error, nullptr, nullptr});
  // The moments come from their own small-p probe, whatever the plan's band limit: band limit 1
  // (the probe reads orders up to 2) once read past the end of its row.
  for (const int band : {16, 1}) {
    SCOPED_TRACE("band limit " + std::to_string(band));
    const SE2SpectrumPlan plan(band, RadialQuadrature::gauss_legendre(40.0, 8, 10));
    QuerySpec spec;
    spec.target = SE2(0.0, 0.0, 0.0);
    spec.eps = {0.2};
    spec.hdr_probabilities = {};
    const QueryAnswers a = answer_queries(plan, base_frame_model(chain), spec);
    const std::complex<double> c1 = model_error->fourier_coefficient(1),
                               c2 = model_error->fourier_coefficient(2);
    const std::complex<double> mean = length * std::polar(1.0, theta0) * c1;
    const std::complex<double> second =
        length * length * std::polar(1.0, 2 * theta0) * c2 - mean * mean;
    const double trace = length * length - std::norm(mean);
    // Richardson from p R = 0.02 and 0.01: neglected terms ~ (pR)^4 / 1000 ~ 1e-10 relative.
    constexpr double kMomentTol = 1e-9;
    EXPECT_NEAR(a.moments.mean.x(), mean.real(), kMomentTol);
    EXPECT_NEAR(a.moments.mean.y(), mean.imag(), kMomentTol);
    EXPECT_NEAR(a.moments.covariance(0, 0), 0.5 * (trace + second.real()), kMomentTol);
    EXPECT_NEAR(a.moments.covariance(1, 1), 0.5 * (trace - second.real()), kMomentTol);
    EXPECT_NEAR(a.moments.covariance(0, 1), 0.5 * second.imag(), kMomentTol);
    EXPECT_NEAR(std::abs(a.moments.orientation - std::polar(1.0, theta0) * c1), 0.0, 1e-14);
  }
}

TEST(Queries, BaseAndToolFrameGiveTheSameAnswers) {
  // Two exact factorizations, two ways of integrating the orientation window: integer rows of
  // the base-frame product versus twisted tool-frame transforms with oscillatory weights on a
  // period just above the orientation's support. A coarse p-grid: the two must agree with each
  // other, not with the true density.
  SE2Chain chain;
  chain.base = SE2(0.05, 0.0, 0.1);
  chain.tool = SE2(0.04, 0.01, 0.0);
  chain.links.push_back({0.6, 0.5, std::make_shared<VonMises>(400.0),
                         std::make_shared<NormalLengthError>(0.01), nullptr});
  chain.links.push_back({0.4, 0.9, std::make_shared<UniformBacklash>(0.1), nullptr, nullptr});
  const SE2 nominal = chain.nominal_end_pose();
  QuerySpec spec;
  spec.target = SE2(nominal.x() + 0.01, nominal.y() - 0.02, nominal.theta() + 0.02);
  spec.eps = {0.03, 0.08};
  spec.delta = {0.03, 0.1};
  spec.hdr_probabilities = {};
  // The same p-grid (p_max = 40/m, panels of 2.7/m) for both. Base frame: M = 160, above p_max
  // * (reach 1.1 m) and above the orientation harmonics the window sum needs (the orientation's
  // spread 0.06 rad: |m| <~ 8 / 0.06); tool frame: M = 40 > p_max * 0.45 m (the error's support).
  const RadialQuadrature grid = RadialQuadrature::gauss_legendre(40.0, 15, 10);
  const SE2SpectrumPlan base_plan(160, grid);
  const SE2SpectrumPlan tool_plan(40, grid);
  const QueryAnswers b = answer_queries(base_plan, base_frame_model(chain), spec);
  const QueryAnswers t = answer_queries(tool_plan, tool_frame_model(chain), spec);
  // Truncation of the two products differs at ~1e-7; the joint sums stop at 1e-6 per term.
  for (std::size_t i = 0; i < b.disc.size(); ++i)
    EXPECT_NEAR(b.disc[i].probability, t.disc[i].probability, 1e-6);
  for (std::size_t i = 0; i < b.joint.size(); ++i)
    EXPECT_NEAR(b.joint[i].probability, t.joint[i].probability, 1e-5);
  EXPECT_LT((b.moments.mean - t.moments.mean).norm(), 1e-8);
  EXPECT_LT((b.moments.covariance - t.moments.covariance).norm(), 1e-8);
}

/// The joint series of se2/queries.cpp (window half-width delta about theta0, period P) over the
/// frequencies omega_j = 2 pi j / P, j = 0..psi.size() - 1, from psi_j = the disc sum of
/// frequency j.
double joint_series(const std::vector<std::complex<double>>& psi, double period, double delta,
                    double theta0) {
  double sum = (2.0 * delta / period) * psi[0].real();
  for (std::size_t j = 1; j < psi.size(); ++j) {
    const double omega = 2.0 * pi * static_cast<double>(j) / period;
    sum += 2.0 *
           (std::polar(2.0 * std::sin(omega * delta) / (omega * period), -omega * theta0) * psi[j])
               .real();
  }
  return sum;
}

/// sum_k mu_k column(k) eps J_1(p_k eps) / p_k.
std::complex<double> disc_of(const RadialQuadrature& q, const Eigen::VectorXcd& column,
                             double eps) {
  std::complex<double> sum = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k)
    sum += q.weights[k] * column(static_cast<Eigen::Index>(k)) * eps *
           bessel_j(1, q.nodes[k] * eps) / q.nodes[k];
  return sum;
}

TEST(Queries, JointQueriesEqualThePerFrequencyProductsOfTheShiftedFactors) {
  // The joint queries propagate the unshifted product's row j (base frame, node block by node
  // block) or its omega-twisted row 0 (tool frame) and read the shift T(-x0) through one Bessel
  // table shared by every frequency (se2/queries.cpp). References, with T(-x0) in front of the
  // factor list instead: base frame, the diagonal entries (j, j) of the plan's whole spectrum
  // (matrix products); tool frame, row 0 twisted by omega over all nodes at once. The same
  // truncated products in another order of summation (the skipped Bessel orders and row
  // entries are below 1e-18): 1e-12 leaves room for rounding in ~20 frequencies of sums of at
  // most 200 node terms of modulus <= 1. Coarse resolutions: the two need not be accurate, only
  // equal.
  constexpr double kTol = 1e-12;
  {
    const SE2Chain chain = paper_chain(0.05, 3);
    const SE2SpectrumPlan plan(20, RadialQuadrature::gauss_legendre(40.0, 20, 10));
    const PoseModel model = base_frame_model(chain);
    const SE2 nominal = chain.nominal_end_pose();
    QuerySpec spec;
    spec.target = SE2(nominal.x() + 0.15, nominal.y() - 0.1, nominal.theta() + 0.04);
    spec.eps = {0.2, 0.5};
    spec.delta = {0.05, 0.3};
    spec.radius_probabilities = {};
    spec.hdr_probabilities = {};
    const QueryAnswers a = answer_queries(plan, model, spec);
    std::vector<SE2FactorPtr> shifted{
        make_fixed_transform(SE2::translation(-spec.target.x(), -spec.target.y()))};
    shifted.insert(shifted.end(), model.factors.begin(), model.factors.end());
    const std::vector<Eigen::MatrixXcd> full = plan.full_spectrum(shifted);
    const int band = plan.band_limit();
    ASSERT_EQ(a.joint.size(), 4U);
    for (const JointAnswer& j : a.joint) {
      ASSERT_GE(j.frequencies, 8);
      ASSERT_LE(j.frequencies, band + 1);
      std::vector<std::complex<double>> psi;
      for (int f = 0; f < j.frequencies; ++f) {
        Eigen::VectorXcd column(static_cast<Eigen::Index>(full.size()));
        for (std::size_t k = 0; k < full.size(); ++k)
          column(static_cast<Eigen::Index>(k)) = full[k](band + f, band + f);
        psi.push_back(disc_of(plan.quadrature(), column, j.eps));
      }
      EXPECT_NEAR(j.probability, joint_series(psi, j.period, j.delta, spec.target.theta()), kTol)
          << "eps " << j.eps << ", delta " << j.delta;
    }
  }
  {
    SE2Chain chain;
    chain.base = SE2(0.05, 0.0, 0.1);
    chain.tool = SE2(0.04, 0.01, 0.0);
    chain.links.push_back({0.6, 0.5, std::make_shared<VonMises>(400.0),
                           std::make_shared<NormalLengthError>(0.01), nullptr});
    chain.links.push_back({0.4, 0.9, std::make_shared<UniformBacklash>(0.1), nullptr, nullptr});
    const SE2SpectrumPlan plan(16, RadialQuadrature::gauss_legendre(40.0, 6, 10));
    const PoseModel model = tool_frame_model(chain);
    const SE2 nominal = chain.nominal_end_pose();
    QuerySpec spec;
    spec.target = SE2(nominal.x() + 0.01, nominal.y() - 0.02, nominal.theta() + 0.02);
    spec.eps = {0.03, 0.08};
    spec.delta = {0.03, 0.1};
    spec.radius_probabilities = {};
    spec.hdr_probabilities = {};
    const QueryAnswers a = answer_queries(plan, model, spec);
    const Eigen::Vector2d t = model.frame.inverse().act(spec.target.translation());
    std::vector<SE2FactorPtr> shifted{make_fixed_transform(SE2::translation(-t.x(), -t.y()))};
    shifted.insert(shifted.end(), model.factors.begin(), model.factors.end());
    const double theta0 = wrap_angle(spec.target.theta() - model.frame.theta());
    const int band = plan.band_limit();
    ASSERT_EQ(a.joint.size(), 4U);
    std::vector<Eigen::VectorXcd> columns;  // row 0 twisted by omega_f, column 0, per node
    for (const JointAnswer& j : a.joint) {
      ASSERT_GE(j.frequencies, 8);
      ASSERT_EQ(j.period, a.joint[0].period);
      for (int f = static_cast<int>(columns.size()); f < j.frequencies; ++f) {
        const double omega = 2.0 * pi * f / j.period;
        Eigen::MatrixXcd rows =
            Eigen::MatrixXcd::Zero(static_cast<Eigen::Index>(plan.node_count()), 2 * band + 1);
        rows.col(band).setOnes();
        for (auto it = shifted.rbegin(); it != shifted.rend(); ++it) {
          if (const auto* tw = dynamic_cast<const TwistableFactor*>(it->get())) {
            tw->apply_right_twisted(plan, 0, rows, omega);
          } else {  // the shift: a translation, theta = 0, so its twist is the identity
            ASSERT_TRUE((*it)->deterministic() && (*it)->nominal().theta() == 0.0);
            (*it)->apply_right(plan, rows);
          }
        }
        columns.push_back(rows.col(band));
      }
      std::vector<std::complex<double>> psi;
      for (int f = 0; f < j.frequencies; ++f)
        psi.push_back(disc_of(plan.quadrature(), columns[static_cast<std::size_t>(f)], j.eps));
      EXPECT_NEAR(j.probability, joint_series(psi, j.period, j.delta, theta0), kTol)
          << "eps " << j.eps << ", delta " << j.delta;
    }
  }
}

TEST(Queries, OscillatoryWeightsIntegrateFastTwistsExactly) {
  // E[e^{i omega e}] for omega far beyond what the panels resolve: uniform backlash of width w
  // (sin(omega w/2)/(omega w/2)) and a narrow wrapped normal (e^{-omega^2 s^2/2}).
  const UniformBacklash uniform(0.02);
  const WrappedNormal normal = WrappedNormal::standard(0.01);
  const AngleQuadrature qu = angle_error_quadrature(uniform, 1.0),
                        qn = angle_error_quadrature(normal, 1.0);
  for (double omega : {0.5, 37.0, 1234.5, 98765.0}) {
    std::complex<double> su = 0.0, sn = 0.0;
    for (const auto& w : oscillatory_weights(qu, omega)) su += w;
    for (const auto& w : oscillatory_weights(qn, omega)) sn += w;
    EXPECT_NEAR(std::abs(su - std::sin(0.01 * omega) / (0.01 * omega)), 0.0, 1e-13) << omega;
    EXPECT_NEAR(std::abs(sn - std::exp(-0.5 * omega * omega * 1e-4)), 0.0, 1e-13) << omega;
  }
}

/// Every query of `spec` against a seeded Monte Carlo run.
void expect_agreement(const QuerySpec& spec, const QueryAnswers& a, const SE2Chain& chain,
                      std::uint64_t samples) {
  MonteCarloOptions options;
  options.samples = samples;
  options.seed = 42;
  const QueryMonteCarlo mc = monte_carlo_queries(factorize(chain), spec, a, options);
  const auto comparisons = compare_queries(spec, a, mc);
  EXPECT_GT(comparisons.size(), 10u);
  for (const auto& c : comparisons)
    EXPECT_LE(std::abs(c.z), kSigmas) << c.name << ": Fourier " << c.fourier << " MC "
                                      << c.monte_carlo << " +- " << c.standard_error;
}

TEST(Queries, ScaraInMillimetresAgreesWithMonteCarlo) {
  // Two links (325, 275 mm), uniform backlash of 2 arc-minutes per joint, normal length errors of
  // 25 um: a spread of ~0.1 mm, so the tool frame with p_max = 120/mm (~6/25 um), M = 50.
  SE2Chain chain;
  chain.length_unit = "mm";
  chain.links.push_back({325, 20 * pi / 180, std::make_shared<UniformBacklash>(2 * arcmin),
                         std::make_shared<NormalLengthError>(0.025), nullptr});
  chain.links.push_back({275, 70 * pi / 180, std::make_shared<UniformBacklash>(2 * arcmin),
                         std::make_shared<NormalLengthError>(0.025), nullptr});
  QuerySpec spec;
  spec.target = chain.nominal_end_pose();
  spec.eps = {0.05, 0.1};
  spec.delta = {1 * arcmin};
  spec.hdr_grid_count = 121;
  const SE2SpectrumPlan plan(50, RadialQuadrature::gauss_legendre(120.0, 10, 10));
  const QueryAnswers a = answer_queries(plan, tool_frame_model(chain), spec);
  EXPECT_TRUE(a.warnings.empty());
  expect_agreement(spec, a, chain, 2'000'000);
}

TEST(Queries, BadSpecificationsAreRefusedNamingTheField) {
  auto field_of = [](QuerySpec spec) -> std::string {
    try {
      spec.validate();
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return "";
  };
  QuerySpec good;
  good.eps = {0.1};
  EXPECT_EQ(field_of(good), "");
  QuerySpec s = good;
  s.eps = {0.0};
  EXPECT_EQ(field_of(s), "queries.eps");
  s = good;
  s.eps = {-1.0};
  EXPECT_EQ(field_of(s), "queries.eps");
  s = good;
  s.delta = {std::nan("")};
  EXPECT_EQ(field_of(s), "queries.delta");
  s = good;
  s.radius_probabilities = {1.0};
  EXPECT_EQ(field_of(s), "queries.radii");
  s = good;
  s.hdr_probabilities = {0.0};
  EXPECT_EQ(field_of(s), "queries.hdr");
}

}  // namespace
