// Accuracy of the Fourier position density (include/kinerr/se2/accuracy.hpp): windows, the
// hybrid p-rule against a closed-form Bessel integral, the singular terms' transforms and
// physical functions against independent quadratures, the boundary coefficient and the fitted
// fold coefficients against the exact density's limits, the accurate density against the exact
// reference, and non-negative output. The tolerance mode is tested in test_error_control.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/accuracy.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/spectrum.hpp"
#include "test_support.hpp"

namespace {

using kinerr::AccuracyOptions;
using kinerr::RadialWindow;
using kinerr::SE2;
using kinerr::SE2AccuratePosition;
using kinerr::SE2Chain;
using kinerr::SE2ExactDensity;
using kinerr::SingularTerm;
using kinerr::testing::gauss_legendre;
using kinerr::testing::RelativelyNear;

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

kinerr::AngleErrorModelPtr wn(double stddev_deg) {
  return std::make_shared<kinerr::WrappedNormal>(kinerr::WrappedNormal::standard(stddev_deg * deg));
}

/// A 3R arm with unequal links, a base, a tool and an exact joint (three random joints).
SE2Chain general_arm() {
  SE2Chain chain;
  chain.base = SE2(0.3, -0.2, 20 * deg);
  chain.tool = SE2(0.1, 0.05, 15 * deg);
  chain.links = {{0.8, 25 * deg, wn(30)},
                 {0.5, -40 * deg, nullptr},
                 {0.6, 60 * deg, std::make_shared<kinerr::VonMises>(4.0)},
                 {0.45, 10 * deg, wn(35)}};
  return chain;
}

SE2Chain five_link_arm() {
  SE2Chain chain;
  for (int i = 0; i < 5; ++i) chain.links.push_back({0.5, 20 * deg, wn(20)});
  return chain;
}

// ----- windows and the p-rule ------------------------------------------------------------------
TEST(RadialWindow, ValuesAndValidation) {
  const RadialWindow none = RadialWindow::named("none"), hann = RadialWindow::named("hann");
  const RadialWindow ex = RadialWindow::named("exponential"), erfc = RadialWindow::named("erfc");
  EXPECT_EQ(none(0.7), 1.0);
  EXPECT_EQ(none(1.1), 0.0);
  EXPECT_DOUBLE_EQ(hann(0.5), 0.5);
  EXPECT_EQ(hann(1.2), 0.0);
  EXPECT_DOUBLE_EQ(ex(0.0), 1.0);
  EXPECT_NEAR(ex(1.0), std::exp(-36.0), 1e-30);
  EXPECT_NEAR(erfc(0.0), 1.0, 1e-15);
  EXPECT_LT(erfc(1.0), 1e-16);
  EXPECT_LT(ex(ex.support()), 1.1e-18);
  EXPECT_THROW(RadialWindow::named("kaiser"), kinerr::InvalidInput);
  RadialWindow bad = ex;
  bad.order = 0.0;
  EXPECT_THROW(bad.validate(), kinerr::InvalidInput);

  const kinerr::RadialQuadrature q = kinerr::RadialQuadrature::gauss_legendre(50.0, 5, 10);
  const kinerr::RadialQuadrature w = kinerr::apply_window(q, ex);
  for (std::size_t k = 0; k < q.size(); ++k)
    EXPECT_DOUBLE_EQ(w.weights[k], q.weights[k] * ex(q.nodes[k] / 50.0));
}

TEST(HybridQuadrature, IntegratesAGaussianBesselProductToRounding) {
  // int_0^inf exp(-p^2/(2 s^2)) J_n(a p) J_n(b p) p dp = s^2 exp(-s^2 (a^2 + b^2)/2) I_n(s^2 a b)
  // (Weber's second exponential integral); the window is divided out of the integrand, which is
  // negligible before the window falls (s = p_max / 14).
  constexpr double kPmax = 200.0, kSupport = 1.5;
  const RadialWindow window = RadialWindow::named("exponential");
  const kinerr::RadialQuadrature rule =
      kinerr::hybrid_quadrature(kPmax, kSupport, kSupport, window);
  const double s = kPmax / 14.0;
  for (int n : {0, 3, 10})
    for (double a : {0.4, 1.5})
      for (double b : {0.9, 1.5}) {
        double sum = 0.0;
        for (std::size_t k = 0; k < rule.size(); ++k) {
          const double p = rule.nodes[k];
          const double w = window(p / kPmax);
          if (w < 1e-12) continue;  // the Gaussian is below e^-90 there
          sum += rule.weights[k] / w * std::exp(-p * p / (2 * s * s)) *
                 std::cyl_bessel_j(n, a * p) * std::cyl_bessel_j(n, b * p);
        }
        const double x = s * s * a * b;
        const double exact = s * s * std::exp(-s * s * (a - b) * (a - b) / 2.0) *
                             std::cyl_bessel_i(n, x) * std::exp(-x);
        // Absolute, on the scale of the integrand's largest values (~1): the design target is
        // ~1e-12 (aliasing below 1e-16, Gauss panels near p = 0 to ~1e-13).
        constexpr double kRuleAccuracy = 1e-11;
        EXPECT_TRUE(RelativelyNear(sum, exact, kRuleAccuracy, 1.0))
            << "n " << n << " a " << a << " b " << b;
      }
  EXPECT_GT(rule.parameters["trapezoid_step"].get<double>(), 0.0);
}

// ----- singular terms --------------------------------------------------------------------------
TEST(SingularTerm, SonineTransformMatchesTheHankelIntegral) {
  // int_0^R (r/R)^m (1 - r^2/R^2)^mu J_m(p r) r dr with r = R sin(tau): the integrand
  // R^2 sin^(m+1) cos^(2 mu + 1) J_m(p R sin) is smooth for the integer and half-integer mu used.
  std::vector<double> gx, gw;
  gauss_legendre(400, gx, gw);
  for (double mu : {-0.5, 0.0, 0.5, 1.0, 1.5})
    for (int m : {0, 3, 8})
      for (double p : {0.7, 13.1, 90.0}) {
        SingularTerm term;
        term.kind = SingularTerm::Kind::sonine;
        term.radius = 1.7;
        term.exponent = mu;
        double integral = 0.0;
        for (std::size_t i = 0; i < gx.size(); ++i) {
          const double tau = 0.25 * pi * (1.0 + gx[i]);
          const double r = term.radius * std::sin(tau);
          integral += 0.25 * pi * gw[i] * term.radius * term.radius *
                      std::pow(std::sin(tau), m + 1) * std::pow(std::cos(tau), 2 * mu + 1) *
                      std::cyl_bessel_j(m, p * r);
        }
        // 400-point Gauss on a smooth integrand; absolute floor on the scale R^2 ~ 3 of the values.
        constexpr double kQuadrature = 1e-11;
        EXPECT_TRUE(RelativelyNear(term.transform(m, p), integral, kQuadrature, 1e-3))
            << "mu " << mu << " m " << m << " p " << p;
      }
}

/// Q_nu(z) = int_0^inf (z + sqrt(z^2 - 1) cosh t)^(-nu-1) dt (Laplace's integral, z > 1).
double toroidal_reference(double nu, double z) {
  std::vector<double> gx, gw;
  gauss_legendre(200, gx, gw);
  const double s = std::sqrt(z * z - 1.0);
  // Substitution t = u / (1 - u) on panels [k, k+1]/40 of u in [0, 1).
  double total = 0.0;
  for (int panel = 0; panel < 40; ++panel)
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double u = (panel + 0.5 + 0.5 * gx[i]) / 40.0;
      const double t = u / (1.0 - u), dt = 1.0 / ((1.0 - u) * (1.0 - u));
      total += gw[i] * 0.5 / 40.0 * dt * std::pow(z + s * std::cosh(t), -nu - 1.0);
    }
  return total;
}

TEST(SingularTerm, LogarithmicTermIsTheToroidalFunction) {
  SingularTerm term;
  term.kind = SingularTerm::Kind::logarithmic;
  term.radius = 1.3;
  for (int m : {0, 1, 5, 16})
    for (double r : {0.1, 1.25, 1.299, 1.31, 2.0, 4.5}) {
      const double z = (r * r + term.radius * term.radius) / (2 * r * term.radius);
      const double expected = toroidal_reference(m - 0.5, z) / (pi * std::sqrt(r * term.radius));
      constexpr double kAgreement = 1e-10;  // the reference rule's own accuracy
      EXPECT_TRUE(RelativelyNear(term.radial(m, r), expected, kAgreement, 1e-12))
          << "m " << m << " r " << r;
    }
  // Near the circle: -log|r - rho| / (pi rho) + a constant.
  const double slope = (term.radial(0, 1.3 + 1e-7) - term.radial(0, 1.3 + 1e-5)) / std::log(100.0);
  EXPECT_NEAR(slope, 1.0 / (pi * 1.3), 1e-4);
}

TEST(BoundaryExpansion, LeadingTermIsTheExactDensityAtTheBoundary) {
  for (const SE2Chain& chain : {kinerr::paper_chain(0.1, 3), general_arm()}) {
    const SE2ExactDensity exact(chain);
    const kinerr::CanonicalChain& c = exact.canonical();
    const kinerr::SingularExpansion e = kinerr::boundary_expansion(c, 40);
    ASSERT_EQ(e.terms.size(), 1u);
    const double reach = c.reach();
    EXPECT_DOUBLE_EQ(e.terms[0].radius, reach);
    double largest = 0.0;
    for (double phi = -pi; phi < pi; phi += 0.05)
      largest = std::max(largest, e.value(reach * (1 - 1e-9), phi));
    for (double phi = -pi; phi < pi; phi += 0.05) {
      // The density is S(phi) + O(R - r) just inside the boundary.
      constexpr double kEps = 1e-7;
      const double r = reach * (1.0 - kEps);
      EXPECT_NEAR(exact.canonical_position(r * std::cos(phi), r * std::sin(phi)), e.value(r, phi),
                  1e-5 * largest)
          << "phi " << phi;
    }
  }
  // Two random joints: p(R - t) ~ S (2t/R)^(-1/2), against the 2R closed form.
  SE2Chain two;
  two.links = {{0.7, 20 * deg, wn(25)}, {0.4, 10 * deg, wn(15)}};
  const SE2ExactDensity exact(two);
  const kinerr::SingularExpansion e = kinerr::boundary_expansion(exact.canonical(), 40);
  ASSERT_EQ(e.terms.size(), 1u);
  EXPECT_EQ(e.terms[0].exponent, -0.5);
  const double reach = exact.canonical().reach();
  for (double phi = -pi; phi < pi; phi += 0.1) {
    constexpr double kEps = 1e-8;
    const double r = reach * (1.0 - kEps);
    const double x = r * std::cos(phi), y = r * std::sin(phi);
    EXPECT_TRUE(RelativelyNear(exact.canonical_position(x, y), e.value(r, phi), 1e-5,
                               1e-3 * e.value(r, 0.35)))
        << "phi " << phi;
  }
  SE2Chain one;
  one.links = {{1.0, 0.0, wn(10)}};
  EXPECT_TRUE(kinerr::boundary_expansion(kinerr::canonical_chain(one), 10).empty());
}

TEST(BoundaryExpansion, RemovesTheSlowTailOfTheSpectrum) {
  // Beyond the p range the density's boundary singularity (inverse square root for K = 2, jump
  // for 3, square root for 4, kink for 5) dominates the row; with the closed-form term
  // subtracted the tail is a small fraction of it.
  SE2Chain two, four;
  two.links = {{0.7, 20 * deg, wn(25)}, {0.4, 10 * deg, wn(15)}};
  for (int i = 0; i < 4; ++i) four.links.push_back({0.6, 15 * deg, wn(15)});
  for (const SE2Chain& chain : {kinerr::paper_chain(0.1, 3), five_link_arm(), two, four}) {
    const kinerr::CanonicalChain c = kinerr::canonical_chain(chain);
    const kinerr::SingularExpansion e = kinerr::boundary_expansion(c, 16);
    ASSERT_FALSE(e.empty());
    kinerr::RadialQuadrature q;
    for (double p = 2000.0; p < 2050.0; p += 0.05) {
      q.nodes.push_back(p);
      q.weights.push_back(1.0);
    }
    const kinerr::SE2SpectrumPlan plan(16, q);
    const Eigen::MatrixXcd row = plan.position_row(kinerr::factorize(chain));
    const Eigen::MatrixXcd rest = row - e.transform_row(q);
    constexpr double kReduction = 30.0;  // measured: about 200 (K = 3), 100 (K = 5), see below
    EXPECT_GT(row.cwiseAbs().maxCoeff(), kReduction * rest.cwiseAbs().maxCoeff());
  }
}

TEST(FoldTerms, FittedLogarithmMatchesTheExactDensitysLogSlope) {
  const SE2Chain chain = kinerr::paper_chain(0.3, 3);
  const SE2ExactDensity exact(chain);
  const kinerr::CanonicalChain& c = exact.canonical();
  ASSERT_EQ(kinerr::fold_radii(c), std::vector<double>{1.0});
  constexpr int kBand = 12;
  kinerr::SingularExpansion e = kinerr::boundary_expansion(c, kBand);
  kinerr::fit_fold_terms(c, e, 1200.0);
  const SingularTerm* log_term = nullptr;
  for (const auto& t : e.terms)
    if (t.kind == SingularTerm::Kind::logarithmic) log_term = &t;
  ASSERT_NE(log_term, nullptr);
  double largest = 0.0;
  std::vector<double> slopes;
  for (double phi = -pi; phi < pi; phi += 0.25) {
    // kappa(phi) = -d p / d log|r - 1|, from the exact density at 1e-5 and 1e-7 from the circle;
    // the fitted term's kappa is (1/2pi) sum_n c_n e^{-i n phi} / (pi rho).
    const double p1 =
        exact.canonical_position((1 + 1e-5) * std::cos(phi), (1 + 1e-5) * std::sin(phi));
    const double p2 =
        exact.canonical_position((1 + 1e-7) * std::cos(phi), (1 + 1e-7) * std::sin(phi));
    const double kappa_exact = (p2 - p1) / std::log(100.0);
    double kappa_fit = log_term->coefficients[0].real();
    for (int n = 1; n <= kBand; ++n)
      kappa_fit +=
          2.0 *
          (log_term->coefficients[static_cast<std::size_t>(n)] * std::polar(1.0, -n * phi)).real();
    kappa_fit /= 2 * pi * pi * 1.0;
    slopes.push_back(kappa_exact - kappa_fit);
    largest = std::max(largest, std::abs(kappa_exact));
  }
  constexpr double kAgreement = 2e-3;  // O(eps log eps) in the exact slope, O(1/p) in the fit
  for (double d : slopes) EXPECT_LT(std::abs(d), kAgreement * largest);
}

// ----- the accurate density against the exact reference ---------------------------------------
TEST(AccuratePosition, PaperCasesAgainstTheExactReference) {
  struct Case {
    double sigma2;
    int band;
    double p_max;
    double whole, inner;  // bounds: 3x the measured L1 errors
  };
  for (const Case k : {Case{0.1, 16, 150.0, 1.5e-4, 5e-7}, Case{0.3, 10, 300.0, 5e-6, 3e-6}}) {
    const SE2Chain chain = kinerr::paper_chain(k.sigma2, 3);
    const SE2ExactDensity exact(chain, kinerr::ExactOptions{1e-9, 0});
    AccuracyOptions options;
    options.band_limit = k.band;
    options.p_max = k.p_max;
    const SE2AccuratePosition fourier(chain, options);
    auto reference = [&](double x, double y) { return exact.position(x, y); };
    const double whole = fourier.l1_distance_to(reference, 8, 48);
    const double inner = fourier.l1_distance_to(reference, 8, 48, 2.8);
    std::printf("  sigma2 %.1f, p_max %.0f: L1 %.3e (plane), %.3e (r < 2.8)\n", k.sigma2, k.p_max,
                whole, inner);
    EXPECT_LT(whole, k.whole);
    EXPECT_LT(inner, k.inner);
    // Plain truncation at the same p_max is far worse: the corrections are what gets there.
    AccuracyOptions plain = options;
    plain.window = RadialWindow::named("none");
    plain.boundary_correction = false;
    plain.clamp_support = false;
    EXPECT_GT(SE2AccuratePosition(chain, plain).l1_distance_to(reference, 4, 24), 30.0 * whole);
  }
}

TEST(AccuratePosition, GridValuesAreThePointValues) {
  const SE2Chain chain = general_arm();
  AccuracyOptions options;
  options.p_max = 100.0;
  const SE2AccuratePosition fourier(chain, options);
  const kinerr::GridDensity grid = kinerr::make_cartesian_grid(-2.0, 2.5, 23, "m");
  const kinerr::GridDensity d = fourier.on_grid(grid);
  for (std::size_t i = 0; i < 23; ++i)
    for (std::size_t j = 0; j < 23; ++j)
      EXPECT_NEAR(d.values[i * 23 + j], fourier(grid.axes[0].value(i), grid.axes[1].value(j)),
                  1e-14);
  // Zero outside the reachable disk around the canonical base.
  const SE2 base = kinerr::canonical_chain(chain).base;
  const SE2 far = base * SE2(fourier.support_radius() * 1.01, 0.0, 0.0);
  EXPECT_EQ(fourier(far.x(), far.y()), 0.0);
  EXPECT_THROW(fourier.on_grid(kinerr::make_orientation_grid(10)), kinerr::InvalidInput);
}

TEST(Nonnegative, ClipAndRenormaliseKeepsTheMassAndDoesNotDoubleTheError) {
  const SE2Chain chain = kinerr::paper_chain(0.1, 3);
  const SE2ExactDensity exact(chain);
  AccuracyOptions plain;
  plain.band_limit = 10;
  plain.p_max = 60.0;
  plain.window = RadialWindow::named("none");
  plain.boundary_correction = false;
  plain.clamp_support = false;
  const kinerr::GridDensity grid = kinerr::make_cartesian_grid(-3.2, 3.2, 64, "m");
  const kinerr::GridDensity raw = SE2AccuratePosition(chain, plain).on_grid(grid);
  ASSERT_LT(kinerr::most_negative(raw), -1e-3);  // ringing
  const kinerr::GridDensity clipped = kinerr::clip_and_renormalise(raw);
  EXPECT_EQ(kinerr::most_negative(clipped), 0.0);
  EXPECT_NEAR(kinerr::total_mass(clipped), kinerr::total_mass(raw), 1e-12);
  const kinerr::GridDensity reference = exact.on_grid(grid);
  // |clip(q) - p| <= |q - p| pointwise for p >= 0, and rescaling adds at most the clipped mass.
  EXPECT_LE(kinerr::l1_distance(clipped, reference), 2.0 * kinerr::l1_distance(raw, reference));
}

}  // namespace
