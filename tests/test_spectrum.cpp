// SE(2) Fourier spectra (include/kinerr/se2/spectrum.hpp, paper section 2.2 and eqs. 2, 4, 9):
// the IUR against eq. 4 written here with std::cyl_bessel_j, its homomorphism and unitarity, the
// closed-form link transform against direct quadrature of eq. 2, the convolution order against an
// independent Monte Carlo, the position row and orientation coefficients, and the radial rules.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "test_support.hpp"

namespace {

using cd = std::complex<double>;
using kinerr::RadialQuadrature;
using kinerr::SE2;
using kinerr::SE2Chain;
using kinerr::SE2SpectrumPlan;
using kinerr::WrappedNormal;
using kinerr::testing::MatricesNear;
using kinerr::testing::RelativelyNear;

constexpr double pi = std::numbers::pi;
constexpr double eps = std::numeric_limits<double>::epsilon();

std::string sci(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::scientific << value;
  return out.str();
}

// ----- independent references ------------------------------------------------------------------
/// J_k(x) for any integer k and x >= 0 from the standard library (J_{-k} = (-1)^k J_k).
double bessel(int k, double x) {
  const double j = std::cyl_bessel_j(static_cast<double>(std::abs(k)), x);
  return (k < 0 && (-k) % 2 == 1) ? -j : j;
}

/// i^k.
cd i_pow(int k) {
  static const cd table[4] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  return table[((k % 4) + 4) % 4];
}

/// Eq. 4, u_mn(g, p) = i^(n-m) e^{-i [n theta + (m-n) phi]} J_{n-m}(p r), on |m|, |n| <= band,
/// indexed [m + band, n + band]. Written from the paper, independently of se2_iur().
Eigen::MatrixXcd iur_reference(const SE2& g, double p, int band) {
  const double r = std::hypot(g.x(), g.y()), phi = std::atan2(g.y(), g.x()), theta = g.theta();
  const int d = 2 * band + 1;
  std::vector<double> j(static_cast<std::size_t>(2 * d - 1));
  for (int k = -(d - 1); k <= d - 1; ++k) j[k + d - 1] = bessel(k, p * r);
  Eigen::MatrixXcd u(d, d);
  for (int m = -band; m <= band; ++m)
    for (int n = -band; n <= band; ++n)
      u(m + band, n + band) = i_pow(n - m) * std::polar(1.0, -n * theta) *
                              std::polar(1.0, -(m - n) * phi) * j[n - m + d - 1];
  return u;
}

/// Largest elementwise modulus of a - b.
double max_abs_diff(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// Central block |m|, |n| <= block of a matrix indexed [m + band, n + band].
Eigen::MatrixXcd central(const Eigen::MatrixXcd& a, int block) {
  const int band = static_cast<int>(a.rows() / 2);
  return a.block(band - block, band - block, 2 * block + 1, 2 * block + 1);
}

/// A quadrature with the given nodes (weights unused by spectra, set to 1).
RadialQuadrature nodes_only(std::vector<double> nodes) {
  RadialQuadrature q;
  q.rule = "test_nodes";
  q.weights.assign(nodes.size(), 1.0);
  q.nodes = std::move(nodes);
  return q;
}

kinerr::AngleErrorModelPtr standard(double s) {
  return std::make_shared<WrappedNormal>(WrappedNormal::standard(s));
}
kinerr::AngleErrorModelPtr paper(double sigma2) {
  return std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(sigma2));
}

SE2Chain one_link(double length, double theta0, kinerr::AngleErrorModelPtr model) {
  SE2Chain chain;
  chain.links.push_back({length, theta0, std::move(model)});
  return chain;
}

// ----- (a) the IUR ---------------------------------------------------------------------------
// se2_iur vs eq. 4 written here: both evaluate the same numbers; they differ by the Bessel
// implementations (library vs std::cyl_bessel_j, ~1e-15 absolute for |J| <= 1) and by the
// rounding of the phase e^{-i [n theta + (m-n) phi]}, whose argument reaches 3 M pi ~ 110 for
// M = 12: 110 eps ~ 2.5e-14.
constexpr int kIurBand = 12;
constexpr double kIurTol = 5e-14;

// Homomorphism and unitarity: the product of two truncated matrices misses the terms |k| > M of
// sum_k u_mk(g1) u_kn(g2). On the central block |m|, |n| <= B they are bounded by
// tail(m, n) = sum_{|k| > M} |J_{k-m}(p r1)| |J_{n-k}(p r2)|, with |k - m|, |n - k| >= M + 1 - B.
// With M = 48, B = 16 the orders are >= 33, and J_33(10) = 6.4e-15 (scipy), so for p r <= 10
// the tail is below kTailBudget; each case checks that with std::cyl_bessel_j before comparing.
constexpr int kProductBand = 48;
constexpr int kProductBlock = 16;
constexpr double kTailBudget = 5e-14;
// Rounding: each entry is a sum of 97 products, weighted by |J_{k-m}| |J_{n-k}|, whose sum is
// <= 1 (Cauchy-Schwarz with sum_k J_k^2 = 1), of phases with arguments up to ~ 3 M pi ~ 450:
// 450 eps ~ 1e-13, plus the tail budget.
constexpr double kProductTol = 2e-13;
// U(g^-1) = U(g)^H holds entrywise without truncation; only phase rounding (argument <= 3 M pi
// for M = 12) separates the two.
constexpr double kInverseTol = 5e-14;

struct IurCase {
  std::string name;
  SE2 g1, g2;
  double p;
};

std::vector<IurCase> iur_cases() {
  return {
      {"generic", SE2(1.0, 0.0, pi / 6), SE2(0.5, -0.3, 1.0), 2.0},
      {"large_pr", SE2(-2.0, 1.5, 3.0), SE2(1.0, 1.0, -2.9), 3.0},
      {"p_zero", SE2(1.5, -0.5, 2.0), SE2(-0.7, 0.2, -1.0), 0.0},
      {"tiny_p", SE2(1.5, -0.5, 2.0), SE2(-0.7, 0.2, -1.0), 1e-3},
      {"theta_near_pi", SE2(0.3, -0.7, pi - 1e-9), SE2(-0.2, 0.1, -pi + 1e-9), 5.0},
      {"rotation_then_translation", SE2::rotation(1.2), SE2::translation(2.0, 0.0), 4.0},
      {"translation_then_rotation", SE2::translation(0.0, -1.25), SE2::rotation(-2.2), 6.0},
      {"identity_first", SE2::identity(), SE2(0.4, 0.9, 0.5), 1.0},
      {"opposite_translations", SE2(1.0, 1.0, 0.0), SE2(-1.0, -1.0, 0.0), 3.5},
      {"pr_near_ten", SE2(2.0, -1.5, 0.7), SE2(-1.2, 2.0, 2.0), 4.0},
  };
}

/// max over the central block of sum_{|k| > M} |J_{k-m}(x1)| |J_{n-k}(x2)|.
double truncation_tail(double x1, double x2, int band, int block) {
  double worst = 0.0;
  for (int m = -block; m <= block; ++m)
    for (int n = -block; n <= block; ++n) {
      double sum = 0.0;
      for (int k = band + 1; k <= band + 200; ++k)
        sum += std::abs(bessel(k - m, x1) * bessel(n - k, x2)) +
               std::abs(bessel(-k - m, x1) * bessel(n + k, x2));
      worst = std::max(worst, sum);
    }
  return worst;
}

class IurIdentities : public ::testing::TestWithParam<IurCase> {};

TEST_P(IurIdentities, MatchesEquationFour) {
  const auto& c = GetParam();
  for (const SE2& g : {c.g1, c.g2, c.g1 * c.g2, c.g1.inverse()}) {
    const Eigen::MatrixXcd u = kinerr::se2_iur(g, c.p, kIurBand);
    const double error = max_abs_diff(u, iur_reference(g, c.p, kIurBand));
    EXPECT_LE(error, kIurTol) << "g = (" << g.x() << ", " << g.y() << ", " << g.theta() << ")";
    RecordProperty("max_abs_error", sci(error));
  }
}

TEST_P(IurIdentities, HomomorphismOnCentralBlock) {
  const auto& c = GetParam();
  const double tail = truncation_tail(c.p * c.g1.r(), c.p * c.g2.r(), kProductBand, kProductBlock);
  ASSERT_LE(tail, kTailBudget) << "band limit too small for this case";
  const Eigen::MatrixXcd product =
      kinerr::se2_iur(c.g1, c.p, kProductBand) * kinerr::se2_iur(c.g2, c.p, kProductBand);
  const Eigen::MatrixXcd direct = kinerr::se2_iur(c.g1 * c.g2, c.p, kProductBand);
  const double error =
      max_abs_diff(central(product, kProductBlock), central(direct, kProductBlock));
  EXPECT_LE(error, kProductTol);
  EXPECT_TRUE(
      MatricesNear(central(product, kProductBlock), central(direct, kProductBlock), kProductTol));
  RecordProperty("max_abs_error", sci(error));
  RecordProperty("truncation_tail", sci(tail));
}

TEST_P(IurIdentities, UnitaryOnCentralBlock) {
  const auto& c = GetParam();
  for (const SE2& g : {c.g1, c.g2}) {
    ASSERT_LE(truncation_tail(c.p * g.r(), c.p * g.r(), kProductBand, kProductBlock), kTailBudget);
    const Eigen::MatrixXcd u = kinerr::se2_iur(g, c.p, kProductBand);
    const Eigen::MatrixXcd uuh = u * u.adjoint();
    const Eigen::MatrixXcd identity =
        Eigen::MatrixXcd::Identity(2 * kProductBlock + 1, 2 * kProductBlock + 1);
    const double error = max_abs_diff(central(uuh, kProductBlock), identity);
    EXPECT_LE(error, kProductTol);
    EXPECT_LE(max_abs_diff(central(u.adjoint() * u, kProductBlock), identity), kProductTol);
    RecordProperty("max_abs_error", sci(error));
  }
}

TEST_P(IurIdentities, InverseIsAdjoint) {
  const auto& c = GetParam();
  for (const SE2& g : {c.g1, c.g2, c.g1 * c.g2}) {
    const Eigen::MatrixXcd u = kinerr::se2_iur(g, c.p, kIurBand);
    const Eigen::MatrixXcd u_inv = kinerr::se2_iur(g.inverse(), c.p, kIurBand);
    EXPECT_LE(max_abs_diff(u_inv, u.adjoint()), kInverseTol);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, IurIdentities, ::testing::ValuesIn(iur_cases()),
                         [](const auto& case_info) { return case_info.param.name; });

TEST(Iur, PZeroIsDiagonalRotationCharacter) {
  const SE2 g(1.0, -2.0, 0.7);
  const Eigen::MatrixXcd u = kinerr::se2_iur(g, 0.0, 5);
  Eigen::MatrixXcd expected = Eigen::MatrixXcd::Zero(11, 11);
  for (int n = -5; n <= 5; ++n) expected(n + 5, n + 5) = std::polar(1.0, -n * 0.7);
  EXPECT_LE(max_abs_diff(u, expected), kIurTol);
}

TEST(Iur, HomomorphismFailsOutsideCentralBlock) {
  // The same comparison on the whole truncated matrix is spoiled at the edges by the omitted
  // terms: this shows that the central-block test above can fail.
  const SE2 g1(-2.0, 1.5, 3.0), g2(1.0, 1.0, -2.9);
  constexpr int band = 10;
  const Eigen::MatrixXcd product = kinerr::se2_iur(g1, 3.0, band) * kinerr::se2_iur(g2, 3.0, band);
  EXPECT_GT(max_abs_diff(product, kinerr::se2_iur(g1 * g2, 3.0, band)), 1e-3);
}

TEST(Iur, RejectsBadInput) {
  const SE2 g(1.0, 0.0, 0.0);
  EXPECT_THROW(kinerr::se2_iur(g, -1.0, 4), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::se2_iur(g, std::numeric_limits<double>::quiet_NaN(), 4),
               kinerr::InvalidInput);
  EXPECT_THROW(kinerr::se2_iur(g, std::numeric_limits<double>::infinity(), 4),
               kinerr::InvalidInput);
  EXPECT_THROW(kinerr::se2_iur(g, 1.0, -1), kinerr::InvalidInput);
  EXPECT_THROW(kinerr::se2_iur(g, 1.0, kinerr::kMaxBandLimit + 1), kinerr::InvalidInput);
  EXPECT_NO_THROW(kinerr::se2_iur(g, 0.0, 0));
}

// ----- (b) the closed-form link transform ----------------------------------------------------
// Eq. 2 over one link: f^(p) = int f(e) U(g(e)^{-1}, p) de, g(e) = R(theta0 + e) T(L). The
// integrand is f(e) times a trigonometric polynomial of degree <= M in e, so the periodic
// trapezoid on kLinkPoints points is exact up to the aliased coefficients c_{n +- N} of f,
// below exp(-(N - M)^2 s^2 / 2) < 1e-100 for s >= 0.1; what remains is rounding of a sum of
// N terms of size <= pdf_max h, and the phase rounding of se2_iur (~3 M pi eps): ~1e-14.
constexpr int kLinkBand = 10;
constexpr int kLinkPoints = 1024;
constexpr double kLinkTol = 1e-13;

struct LinkCase {
  std::string name;
  double length, theta0;
  std::function<kinerr::AngleErrorModelPtr()> model;
};

std::vector<LinkCase> link_cases() {
  return {
      {"paper_link_eq9_0p1", 1.0, pi / 6, [] { return paper(0.1); }},
      {"paper_link_eq9_0p3", 1.0, pi / 6, [] { return paper(0.3); }},
      {"paper_link_standard_0p1", 1.0, pi / 6, [] { return standard(std::sqrt(0.1)); }},
      {"short_negative_angle", 0.5, -2.0, [] { return standard(0.4); }},
      {"long_near_pi", 2.3, 3.0, [] { return standard(1.5); }},
      {"narrow_joint", 1.7, 0.25, [] { return standard(0.1); }},
  };
}

class LinkTransform : public ::testing::TestWithParam<LinkCase> {
 protected:
  // Nodes with p L from ~0.1 to ~23: Gauss-Legendre nodes of [0, 10] (2 panels x 4).
  SE2SpectrumPlan plan() const {
    return SE2SpectrumPlan(kLinkBand, RadialQuadrature::gauss_legendre(10.0, 2, 4));
  }
};

TEST_P(LinkTransform, ClosedFormMatchesQuadratureOfEquationTwo) {
  const auto& c = GetParam();
  const auto model = c.model();
  const SE2Chain chain = one_link(c.length, c.theta0, model);
  const auto factors = kinerr::factorize(chain);
  ASSERT_EQ(factors.size(), 2u);  // JointRotation then FixedTransform
  const SE2SpectrumPlan p = plan();
  const auto spectrum = p.full_spectrum(factors);
  ASSERT_EQ(spectrum.size(), p.node_count());
  double worst = 0.0;
  for (std::size_t k = 0; k < p.node_count(); ++k) {
    const double h = 2 * pi / kLinkPoints;
    Eigen::MatrixXcd expected = Eigen::MatrixXcd::Zero(p.dimension(), p.dimension());
    for (int j = 0; j < kLinkPoints; ++j) {
      const double e = -pi + j * h;
      const SE2 g = SE2::rotation(c.theta0 + e) * SE2::translation(c.length, 0.0);
      expected += (h * model->pdf(e)) * iur_reference(g.inverse(), p.node(k), kLinkBand);
    }
    const double error = max_abs_diff(spectrum[k], expected);
    EXPECT_LE(error, kLinkTol) << "p = " << p.node(k);
    worst = std::max(worst, error);
  }
  RecordProperty("max_abs_error", sci(worst));
}

TEST_P(LinkTransform, MatchesEquationNine) {
  // rho^_mn(p) = i^(n-m) J_{m-n}(p L) e^{i n theta0} c_n, with c_n = exp(-n^2 s^2 / 2) from the
  // convention's definition (for paper_eq9(sigma2): exp(-n^2 sigma2), the paper's eq. 9).
  const auto& c = GetParam();
  const auto model = c.model();
  const double s = std::dynamic_pointer_cast<const WrappedNormal>(model)->stddev();
  const auto factors = kinerr::factorize(one_link(c.length, c.theta0, model));
  const SE2SpectrumPlan p = plan();
  const auto spectrum = p.full_spectrum(factors);
  for (std::size_t k = 0; k < p.node_count(); ++k) {
    Eigen::MatrixXcd expected(p.dimension(), p.dimension());
    for (int m = -kLinkBand; m <= kLinkBand; ++m)
      for (int n = -kLinkBand; n <= kLinkBand; ++n)
        expected(m + kLinkBand, n + kLinkBand) =
            i_pow(n - m) * bessel(m - n, p.node(k) * c.length) * std::polar(1.0, n * c.theta0) *
            std::exp(-0.5 * n * n * s * s);
    EXPECT_LE(max_abs_diff(spectrum[k], expected), kIurTol) << "p = " << p.node(k);
  }
}

INSTANTIATE_TEST_SUITE_P(Links, LinkTransform, ::testing::ValuesIn(link_cases()),
                         [](const auto& case_info) { return case_info.param.name; });

TEST(LinkTransformPaper, PaperEq9CoefficientsAreExpMinusNSquaredSigma2) {
  // The paper's eq. 9 literally, for sigma2 = 0.1: e^{i n theta0 - n^2 sigma2}.
  const auto factors = kinerr::factorize(kinerr::paper_chain(0.1, 1));
  const SE2SpectrumPlan plan(6, nodes_only({0.0, 1.0, 7.5}));
  const auto spectrum = plan.full_spectrum(factors);
  for (std::size_t k = 0; k < plan.node_count(); ++k)
    for (int m = -6; m <= 6; ++m)
      for (int n = -6; n <= 6; ++n) {
        const cd expected =
            i_pow(n - m) * bessel(m - n, plan.node(k)) * std::exp(cd(-n * n * 0.1, n * pi / 6));
        EXPECT_LE(std::abs(spectrum[k](m + 6, n + 6) - expected), kIurTol);
      }
}

TEST(FixedTransformSpectrum, IsIurOfInverse) {
  // F = U(h^{-1}, p) for a fixed element (a base or tool offset with rotation).
  const SE2 h(0.4, -1.1, 2.5);
  const std::vector<kinerr::SE2FactorPtr> factors = {kinerr::make_fixed_transform(h)};
  const SE2SpectrumPlan plan(kIurBand, nodes_only({0.0, 0.3, 2.0, 6.0}));
  const auto spectrum = plan.full_spectrum(factors);
  for (std::size_t k = 0; k < plan.node_count(); ++k)
    EXPECT_LE(max_abs_diff(spectrum[k], iur_reference(h.inverse(), plan.node(k), kIurBand)),
              kIurTol);
}

// ----- (c) the convolution order ---------------------------------------------------------------
// Two different links; the chain g = g1 g2 (link 1 at the base) has spectrum E[U(g^{-1}, p)],
// which the library computes as F2^ F1^. Monte Carlo with kConvolutionSamples draws: every entry
// of U has modulus <= 1, so the complex error of each estimated entry has standard deviation
// <= 1/sqrt(N); 6/sqrt(N) elementwise leaves a false-alarm chance below ~1e-7 per entry.
constexpr int kConvolutionSamples = 200'000;
constexpr double kConvolutionTol = 6.0 / 447.2135954999579;  // 6 / sqrt(kConvolutionSamples)
// The reversed product must miss by much more than the Monte Carlo tolerance.
constexpr double kReversedMargin = 5.0;
// The truncated product at M = 12 vs the central block |m|, |n| <= 4 of the infinite product:
// the omitted terms carry J_{m-k}(p L2) with |m - k| >= 9 and p L2 <= 2.4 (J_9(2.4) ~ 1e-6) and
// c_k of link 2 with |k| >= 13 (exp(-13^2 0.35^2/2) ~ 3e-5): below 1e-10. Checked against M = 30.
constexpr int kConvolutionBand = 12;
constexpr int kConvolutionBlock = 4;
constexpr double kTruncationTol = 1e-9;

struct TwoLinks {
  double l1 = 1.0, t1 = pi / 6;
  double l2 = 0.6, t2 = -1.0;
  kinerr::AngleErrorModelPtr e1 = standard(0.3), e2 = standard(0.35);
  SE2Chain chain() const {
    SE2Chain c;
    c.links = {{l1, t1, e1}, {l2, t2, e2}};
    return c;
  }
};

TEST(ConvolutionOrder, ChainSpectrumIsTipTimesBase) {
  const TwoLinks links;
  const SE2SpectrumPlan plan(kConvolutionBand, nodes_only({0.5, 1.5, 4.0}));
  const auto f = plan.full_spectrum(kinerr::factorize(links.chain()));
  const auto f1 = plan.full_spectrum(kinerr::factorize(one_link(links.l1, links.t1, links.e1)));
  const auto f2 = plan.full_spectrum(kinerr::factorize(one_link(links.l2, links.t2, links.e2)));
  for (std::size_t k = 0; k < plan.node_count(); ++k) {
    EXPECT_TRUE(MatricesNear(f[k], f2[k] * f1[k], 1e-14));
    EXPECT_FALSE(MatricesNear(f[k], f1[k] * f2[k], 1e-3)) << "the links must not commute";
  }
}

TEST(ConvolutionOrder, ProductMatchesMonteCarloAndReversedOrderFails) {
  const TwoLinks links;
  const std::vector<double> ps = {1.5, 4.0};
  const SE2SpectrumPlan plan(kConvolutionBand, nodes_only(ps));
  const SE2SpectrumPlan wide(30, nodes_only(ps));
  const auto f1 = plan.full_spectrum(kinerr::factorize(one_link(links.l1, links.t1, links.e1)));
  const auto f2 = plan.full_spectrum(kinerr::factorize(one_link(links.l2, links.t2, links.e2)));
  const auto f_wide = wide.full_spectrum(kinerr::factorize(links.chain()));

  // Independent Monte Carlo of E[U(g^{-1}, p)] on the central block, g = g1 g2 by plain trig.
  kinerr::Rng rng(314159);
  const int b = kConvolutionBlock, d = 2 * b + 1;
  std::vector<Eigen::MatrixXcd> mc(ps.size(), Eigen::MatrixXcd::Zero(d, d));
  for (int i = 0; i < kConvolutionSamples; ++i) {
    const double a1 = links.t1 + links.e1->sample(rng);
    const double a2 = a1 + links.t2 + links.e2->sample(rng);
    const SE2 g(links.l1 * std::cos(a1) + links.l2 * std::cos(a2),
                links.l1 * std::sin(a1) + links.l2 * std::sin(a2), a2);
    for (std::size_t k = 0; k < ps.size(); ++k) mc[k] += iur_reference(g.inverse(), ps[k], b);
  }
  for (std::size_t k = 0; k < ps.size(); ++k) {
    mc[k] /= kConvolutionSamples;
    const Eigen::MatrixXcd forward = central(f2[k] * f1[k], b);
    const Eigen::MatrixXcd reversed = central(f1[k] * f2[k], b);
    EXPECT_LE(max_abs_diff(forward, central(f_wide[k], b)), kTruncationTol);
    const double forward_error = max_abs_diff(forward, mc[k]);
    const double reversed_error = max_abs_diff(reversed, mc[k]);
    EXPECT_LE(forward_error, kConvolutionTol) << "p = " << ps[k];
    EXPECT_GT(reversed_error, kReversedMargin * kConvolutionTol) << "p = " << ps[k];
    RecordProperty("forward_error_p" + std::to_string(k), sci(forward_error));
    RecordProperty("reversed_error_p" + std::to_string(k), sci(reversed_error));
  }
}

// ----- runs of identical links ---------------------------------------------------------------
// The library multiplies runs of identical factors as matrix powers. The expected spectra here are
// plain sequential products of one-link spectra (each checked above against eq. 2), tip first.
// Repeated squaring and sequential products differ by rounding only: a few eps per factor on
// matrices of norm <= 1.
constexpr double kRunTol = 1e-12;

std::vector<Eigen::MatrixXcd> sequential_product(const SE2SpectrumPlan& plan,
                                                 const std::vector<kinerr::SE2Link>& links) {
  std::vector<Eigen::MatrixXcd> product(
      plan.node_count(), Eigen::MatrixXcd::Identity(plan.dimension(), plan.dimension()));
  for (const auto& link : links) {
    const auto f = plan.full_spectrum(
        kinerr::factorize(one_link(link.length, link.nominal_angle, link.joint_error)));
    for (std::size_t k = 0; k < plan.node_count(); ++k) product[k] = f[k] * product[k];
  }
  return product;
}

TEST(IdenticalLinks, PowersEqualSequentialProducts) {
  const auto a = standard(0.3), b = standard(0.31), eq9 = paper(0.05);
  const kinerr::SE2Link link_a{1.0, pi / 6, a};
  const std::vector<std::vector<kinerr::SE2Link>> chains = {
      kinerr::paper_chain(0.1, 5).links,
      // Runs broken by a link that differs only in its error parameter, only in its angle, only
      // in its length, by an exact joint, and by the other convention with the same parameter.
      {link_a,
       link_a,
       {1.0, pi / 6, b},
       link_a,
       link_a,
       link_a,
       {1.0, pi / 5, a},
       link_a,
       {1.0, pi / 6, nullptr},
       link_a,
       {1.1, pi / 6, a},
       link_a,
       {1.0, pi / 6, eq9},
       {1.0, pi / 6, standard(0.05)},
       link_a},
      // The same model object shared by links with different geometry.
      {{0.5, 0.2, a}, {0.5, 0.2, a}, {0.7, 0.2, a}, {0.7, 0.2, a}, {0.7, 0.2, a}}};
  const SE2SpectrumPlan plan(8, RadialQuadrature::gauss_legendre(30.0, 3, 5));
  for (std::size_t c = 0; c < chains.size(); ++c) {
    SE2Chain chain;
    chain.links = chains[c];
    const auto factors = kinerr::factorize(chain);
    const auto expected = sequential_product(plan, chain.links);
    const auto full = plan.full_spectrum(factors);
    const Eigen::MatrixXcd rows = plan.position_row(factors);
    for (std::size_t k = 0; k < plan.node_count(); ++k) {
      EXPECT_TRUE(MatricesNear(full[k], expected[k], kRunTol))
          << "chain " << c << ", p = " << plan.node(k);
      EXPECT_TRUE(MatricesNear(rows.row(static_cast<Eigen::Index>(k)), expected[k].row(8), kRunTol))
          << "chain " << c << ", p = " << plan.node(k);
    }
  }
}

// ----- (d) position row and orientation coefficients -------------------------------------------
// position_row propagates a row vector, full_spectrum whole matrices: the same products in another
// order of summation. Relative l2 error of a few eps per factor.
constexpr double kRowTol = 1e-13;
// Orientation coefficients vs the closed form e^{i n theta_total} prod_i c_n^(i): products of a
// few unit-modulus phases with arguments up to N * 6 rad, ~ N * 6 * eps.
constexpr double kOrientationTol = 1e-13;
constexpr int kOrientationSamples = 200'000;
// e^{i n theta} has modulus 1: the complex mean's error has std <= 1/sqrt(N); 6 sigma.
constexpr double kOrientationMcTol = 6.0 / 447.2135954999579;  // 6 / sqrt(kOrientationSamples)

SE2Chain rich_chain() {
  // Base and tool offsets with rotations, links of different lengths, both conventions, an exact
  // joint and a zero-length link.
  SE2Chain c;
  c.base = SE2(0.5, -0.2, 0.4);
  c.tool = SE2(0.1, 0.05, -0.3);
  c.links = {{1.0, pi / 6, paper(0.1)},
             {0.7, -0.8, standard(0.45)},
             {0.0, 1.1, standard(0.2)},
             {1.3, 2.0, nullptr},
             {0.4, -2.7, standard(1.1)}};
  return c;
}

TEST(PositionRow, EqualsRowZeroOfFullSpectrum) {
  const auto factors = kinerr::factorize(rich_chain());
  for (int band : {0, 3, 8}) {
    const SE2SpectrumPlan plan(band, RadialQuadrature::gauss_legendre(20.0, 4, 6));
    const Eigen::MatrixXcd rows = plan.position_row(factors);
    const auto full = plan.full_spectrum(factors);
    ASSERT_EQ(rows.rows(), static_cast<Eigen::Index>(plan.node_count()));
    ASSERT_EQ(rows.cols(), plan.dimension());
    for (std::size_t k = 0; k < plan.node_count(); ++k)
      EXPECT_TRUE(MatricesNear(rows.row(static_cast<Eigen::Index>(k)), full[k].row(band), kRowTol))
          << "band " << band << ", p = " << plan.node(k);
  }
}

TEST(OrientationCoefficients, EqualDiagonalAtPZeroClosedFormAndMonteCarlo) {
  const SE2Chain chain = rich_chain();
  const auto factors = kinerr::factorize(chain);
  constexpr int band = 6;
  const SE2SpectrumPlan plan(band, RadialQuadrature::trapezoid(0.5, 10));
  ASSERT_EQ(plan.node(0), 0.0);
  const auto c = plan.orientation_coefficients(factors);
  ASSERT_EQ(c.size(), static_cast<std::size_t>(2 * band + 1));
  const auto full = plan.full_spectrum(factors);
  // At p = 0 the spectrum is diagonal (J_k(0) = 0 for k != 0) with the coefficients on it.
  Eigen::MatrixXcd diagonal = Eigen::MatrixXcd::Zero(2 * band + 1, 2 * band + 1);
  for (int n = -band; n <= band; ++n) diagonal(n + band, n + band) = c[n + band];
  EXPECT_LE(max_abs_diff(full[0], diagonal), kOrientationTol);

  // Closed form: theta_ee = base + sum(theta0_i + e_i) + tool, independent wrapped normals.
  double theta_total = chain.base.theta() + chain.tool.theta();
  for (const auto& link : chain.links) theta_total += link.nominal_angle;
  const auto expected = [&](int n) {
    cd value = std::polar(1.0, n * theta_total);
    for (const auto& link : chain.links)
      if (link.joint_error) {
        const double s = std::dynamic_pointer_cast<const WrappedNormal>(link.joint_error)->stddev();
        value *= std::exp(-0.5 * n * n * s * s);
      }
    return value;
  };
  for (int n = -band; n <= band; ++n)
    EXPECT_LE(std::abs(c[n + band] - expected(n)), kOrientationTol) << "n = " << n;
  // A band limit beyond the plan's is honoured.
  const auto wide = plan.orientation_coefficients(factors, 30);
  ASSERT_EQ(wide.size(), 61u);
  for (int n = -30; n <= 30; ++n)
    EXPECT_LE(std::abs(wide[n + 30] - expected(n)), kOrientationTol) << "n = " << n;

  // Monte Carlo of E[e^{i n theta}] by composing the sampled end pose with SE2.
  kinerr::Rng rng(271828);
  std::vector<cd> mean(2 * band + 1, 0.0);
  for (int i = 0; i < kOrientationSamples; ++i) {
    SE2 g = chain.base;
    for (const auto& link : chain.links) {
      const double e = link.joint_error ? link.joint_error->sample(rng) : 0.0;
      g = g * SE2::rotation(link.nominal_angle + e) * SE2::translation(link.length, 0.0);
    }
    g = g * chain.tool;
    for (int n = -band; n <= band; ++n) mean[n + band] += std::polar(1.0, n * g.theta());
  }
  double worst = 0.0;
  for (int n = -band; n <= band; ++n) {
    const double error = std::abs(mean[n + band] / double(kOrientationSamples) - c[n + band]);
    EXPECT_LE(error, kOrientationMcTol) << "n = " << n;
    worst = std::max(worst, error);
  }
  RecordProperty("monte_carlo_max_abs_error", sci(worst));
}

// ----- (e) radial quadrature rules -------------------------------------------------------------
// int_0^inf h(p) p dp for h = exp(-a p^2) is 1/(2a). With g(p) = p h(p) (g(0) = 0, g'(0) = 1,
// g'''(0) = -6a) the Euler-Maclaurin formula gives for the uniform sum dp sum_{k>=1} g(k dp)
//   = 1/(2a) - dp^2/12 g'(0) + dp^4/720 g'''(0) + O(dp^6) = 1/(2a) - dp^2/12 - a dp^4/120 + ...
// The paper's rule is that sum (bias -dp^2/12 h(0)); the trapezoid adds dp^2/12 h(0) at p = 0
// and leaves -a dp^4/120. The tail beyond p_max = 60 is exp(-a 3600) ~ 0.
constexpr double kEulerMaclaurinSlack = 1.5;  // allow 50 % on the next-order term
double gaussian_rule(const RadialQuadrature& q, double a) {
  double sum = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k)
    sum += q.weights[k] * std::exp(-a * q.nodes[k] * q.nodes[k]);
  return sum;
}

TEST(RadialQuadrature, PaperUniformHasMinusDpSquaredOverTwelveBias) {
  for (double a : {1.0, 0.5}) {
    for (double dp : {0.2, 0.1}) {
      const auto q = RadialQuadrature::paper_uniform(dp, static_cast<int>(std::lround(60.0 / dp)));
      EXPECT_EQ(q.rule, "paper_uniform");
      const double error = gaussian_rule(q, a) - 1.0 / (2 * a);
      const double next = a * std::pow(dp, 4) / 120;
      EXPECT_NEAR(error, -dp * dp / 12, kEulerMaclaurinSlack * next) << "a " << a << " dp " << dp;
      // The bias is real: far larger than the next-order term.
      EXPECT_GT(std::abs(error), 20 * next);
    }
  }
}

TEST(RadialQuadrature, TrapezoidEndCorrectionRemovesBias) {
  for (double a : {1.0, 0.5}) {
    double previous = 0.0;
    for (double dp : {0.2, 0.1}) {
      const auto q = RadialQuadrature::trapezoid(dp, static_cast<int>(std::lround(60.0 / dp)));
      EXPECT_EQ(q.rule, "trapezoid");
      ASSERT_EQ(q.nodes.front(), 0.0);
      EXPECT_TRUE(RelativelyNear(q.weights.front(), dp * dp / 12, 4 * eps));
      EXPECT_TRUE(RelativelyNear(q.nodes.back(), 60.0, 1e-12));
      EXPECT_TRUE(RelativelyNear(q.weights.back(), 0.5 * dp * 60.0, 1e-12));
      const double error = gaussian_rule(q, a) - 1.0 / (2 * a);
      const double next = a * std::pow(dp, 4) / 120;
      EXPECT_NEAR(error, -next, 0.1 * next) << "a " << a << " dp " << dp;
      if (previous != 0.0) {
        EXPECT_NEAR(previous / error, 16.0, 1.0);  // fourth order
      }
      previous = error;
    }
  }
}

TEST(RadialQuadrature, GaussLegendreIsExactForPolynomials) {
  // h(p) = p^j makes the integrand p^(j+1), exact for j + 1 <= 2 order - 1 on every panel:
  // int_0^P p^(j+1) dp = P^(j+2) / (j+2). Relative error a few eps times the number of terms.
  constexpr double kPolynomialTol = 1e-13;
  for (int order : {1, 2, 5, 10, 20, 40}) {
    for (int panels : {1, 3}) {
      for (double pmax : {1.0, 7.5}) {
        const auto q = RadialQuadrature::gauss_legendre(pmax, panels, order);
        ASSERT_EQ(q.size(), static_cast<std::size_t>(panels * order));
        EXPECT_EQ(q.rule, "gauss_legendre");
        for (std::size_t k = 0; k < q.size(); ++k) {
          EXPECT_GT(q.nodes[k], 0.0);
          EXPECT_LT(q.nodes[k], pmax);
          if (k > 0) {
            EXPECT_GT(q.nodes[k], q.nodes[k - 1]);
          }
          EXPECT_GT(q.weights[k], 0.0);
        }
        for (int j = 0; j + 1 <= 2 * order - 1; ++j) {
          double sum = 0.0;
          for (std::size_t k = 0; k < q.size(); ++k) sum += q.weights[k] * std::pow(q.nodes[k], j);
          EXPECT_TRUE(RelativelyNear(sum, std::pow(pmax, j + 2) / (j + 2), kPolynomialTol))
              << "order " << order << " panels " << panels << " pmax " << pmax << " j " << j;
        }
        if (panels == 1 && order <= 10) {
          // Degree 2 order is not exact: for f = p^(2n) on [0, P] the Gauss-Legendre remainder
          // P^(2n+1) (n!)^4 f^(2n) / ((2n+1) ((2n)!)^3) is the relative deficit (n!)^4/((2n)!)^2
          // of the integral, 0.25 for n = 1 down to 2.9e-11 for n = 10. So the test above can fail.
          const int j = 2 * order - 1;
          double sum = 0.0;
          for (std::size_t k = 0; k < q.size(); ++k) sum += q.weights[k] * std::pow(q.nodes[k], j);
          const double exact = std::pow(pmax, j + 2) / (j + 2);
          const double deficit =
              std::exp(4 * std::lgamma(order + 1.0) - 2 * std::lgamma(2 * order + 1.0));
          EXPECT_NEAR(1.0 - sum / exact, deficit, 1e-3 * deficit + 1e-14) << "order " << order;
        }
      }
    }
  }
}

TEST(RadialQuadrature, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double dp : {0.0, -0.1, nan, inf}) {
    EXPECT_THROW(RadialQuadrature::paper_uniform(dp, 10), kinerr::InvalidInput) << dp;
    EXPECT_THROW(RadialQuadrature::trapezoid(dp, 10), kinerr::InvalidInput) << dp;
    EXPECT_THROW(RadialQuadrature::gauss_legendre(dp, 2, 4), kinerr::InvalidInput) << dp;
  }
  EXPECT_THROW(RadialQuadrature::paper_uniform(0.2, 0), kinerr::InvalidInput);
  EXPECT_THROW(RadialQuadrature::trapezoid(0.2, -3), kinerr::InvalidInput);
  EXPECT_THROW(RadialQuadrature::gauss_legendre(10.0, 0, 4), kinerr::InvalidInput);
  EXPECT_THROW(RadialQuadrature::gauss_legendre(10.0, 2, 0), kinerr::InvalidInput);
  EXPECT_THROW(RadialQuadrature::gauss_legendre(10.0, 2, 201), kinerr::InvalidInput);

  RadialQuadrature empty;
  EXPECT_THROW(empty.validate(), kinerr::InvalidInput);
  RadialQuadrature mismatched = nodes_only({1.0, 2.0});
  mismatched.weights.pop_back();
  EXPECT_THROW(mismatched.validate(), kinerr::InvalidInput);
  RadialQuadrature negative = nodes_only({-1.0, 2.0});
  EXPECT_THROW(negative.validate(), kinerr::InvalidInput);
  RadialQuadrature nan_weight = nodes_only({1.0, 2.0});
  nan_weight.weights[1] = nan;
  EXPECT_THROW(nan_weight.validate(), kinerr::InvalidInput);
  EXPECT_THROW(SE2SpectrumPlan(4, negative), kinerr::InvalidInput);
  EXPECT_THROW(SE2SpectrumPlan(-1, nodes_only({1.0})), kinerr::InvalidInput);
  EXPECT_THROW(SE2SpectrumPlan(kinerr::kMaxBandLimit + 1, nodes_only({1.0})), kinerr::InvalidInput);
  EXPECT_NO_THROW(SE2SpectrumPlan(0, nodes_only({1.0})));
  const SE2SpectrumPlan plan(4, nodes_only({1.0}));
  const std::vector<kinerr::SE2FactorPtr> none;
  EXPECT_THROW(plan.orientation_coefficients(none, kinerr::kMaxBandLimit + 1),
               kinerr::InvalidInput);
}

}  // namespace
