// Joint error models (include/kinerr/circle/joint_error.hpp): the wrapped normal in both
// conventions (docs/conventions.md, "The wrapped Gaussian: eq. 8 contradicts itself") against
// independent references: numerical quadrature of the pdf, a sum of normal images written here, the
// empirical characteristic function of seeded samples, and the closed forms exp(-n^2 s^2 / 2) and
// the paper's eq. 9 exp(-n^2 sigma2).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "test_support.hpp"

namespace {

using kinerr::WrappedNormal;
using kinerr::testing::RelativelyNear;

constexpr double pi = std::numbers::pi;
constexpr double eps = std::numeric_limits<double>::epsilon();

// Periodic trapezoid on this many points: the aliasing error of c_n is sum_{j != 0} c_{n + j N},
// below exp(-(N - n)^2 s^2 / 2) < 1e-100 for s >= 0.05, so only rounding remains (~1e-15).
constexpr int kPeriodicPoints = 2048;
// c_n by quadrature vs the library: the sum of kPeriodicPoints terms of size <= pdf_max h,
// rounding ~ sqrt(N) eps <~ 1e-14.
constexpr double kCoefficientQuadratureTol = 2e-14;
// The library's c_n vs the closed form exp(-x), x = n^2 s^2/2: the rounding of s^2 (s = sqrt(2
// sigma2) in the paper convention) changes x by a few ulps, which exp turns into a relative error
// of x times that; so the tolerance is a few eps times (1 + x).
constexpr double kClosedFormTol = 8 * eps;
double closed_form_tol(double exponent) { return kClosedFormTol * (1.0 + exponent); }
// pdf vs the image sum written here: both are sums of exponentials, a few ulps relative (the wide
// branch sums the Fourier series instead, which agrees to rounding of terms <= 1/pi) ...
constexpr double kPdfTol = 1e-14;
// ... plus the argument's rounding: wrapping e (or e + 2 pi) to [-pi, pi) moves it by a few ulps
// of 2 pi, which changes exp(-e^2 / 2 s^2) by the relative amount |e| / s^2 times that.
constexpr double kArgumentRounding = 8 * eps * 2 * pi;
double pdf_tol(double e, double s) { return kPdfTol + kArgumentRounding * std::abs(e) / (s * s); }
// cdf vs composite Gauss-Legendre (kPanels x 16 nodes) of the pdf: each panel is at most
// 2 pi / kPanels wide, under half a standard deviation for s >= 0.05, where a 16-point rule is
// exact to rounding; the sum of kPanels panel integrals adds ~ kPanels eps.
constexpr int kPanels = 256;
constexpr double kCdfTol = 1e-13;
// cdf(quantile(u)) = u: bisection stops at 1e-15 in e, worth pdf_max * 1e-15 <= 8e-15 in u.
constexpr double kQuantileTol = 1e-13;
// Samples for the empirical characteristic function, and how many standard deviations of the
// estimate (exact: Var cos(n e) = (1 + c_2n)/2 - c_n^2, Var sin(n e) = (1 - c_2n)/2, both <= 1)
// an estimate may deviate. With 8 models x 6 orders x 2 parts the chance of a false alarm at
// 5 sigma is ~5e-5 (and the seed is fixed, so the outcome is reproducible).
constexpr int kSamples = 1'000'000;
constexpr double kSigmas = 5.0;

struct ModelCase {
  std::string name;
  std::function<WrappedNormal()> make;
  double expected_stddev;  // of the underlying normal, from the convention's definition
};

std::vector<ModelCase> model_cases() {
  return {
      {"standard_0p05", [] { return WrappedNormal::standard(0.05); }, 0.05},
      {"standard_0p3", [] { return WrappedNormal::standard(0.3); }, 0.3},
      {"standard_1", [] { return WrappedNormal::standard(1.0); }, 1.0},
      {"standard_2", [] { return WrappedNormal::standard(2.0); }, 2.0},
      {"standard_3_wide_branch", [] { return WrappedNormal::standard(3.0); }, 3.0},
      {"standard_6", [] { return WrappedNormal::standard(6.0); }, 6.0},
      {"paper_eq9_0p1", [] { return WrappedNormal::paper_eq9(0.1); }, std::sqrt(0.2)},
      {"paper_eq9_0p3", [] { return WrappedNormal::paper_eq9(0.3); }, std::sqrt(0.6)},
  };
}

/// Scientific notation for RecordProperty (std::to_string prints 6 fixed decimals).
std::string sci(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::scientific << value;
  return out.str();
}

/// Wrapped normal density by its sum of images, written independently of the library.
double wrapped_normal_pdf(double e, double s) {
  const int images = 8 + static_cast<int>(10.0 * s);  // 2 pi images >= 8 s beyond the window
  double sum = 0.0;
  for (int k = -images; k <= images; ++k) {
    const double z = (e + 2 * pi * k) / s;
    sum += std::exp(-0.5 * z * z);
  }
  return sum / (std::sqrt(2 * pi) * s);
}

/// int_a^b f by composite Gauss-Legendre with 16 nodes per panel (test_support's reference rule).
double integrate(const std::function<double(double)>& f, double a, double b, int panels) {
  static const auto rule = [] {
    std::vector<double> x, w;
    kinerr::testing::gauss_legendre(16, x, w);
    std::vector<std::pair<double, double>> nodes;
    for (std::size_t i = 0; i < x.size(); ++i) nodes.emplace_back(x[i], w[i]);
    return nodes;
  }();
  const double width = (b - a) / panels;
  double sum = 0.0;
  for (int j = 0; j < panels; ++j) {
    const double mid = a + (j + 0.5) * width;
    double panel = 0.0;
    for (const auto& [x, w] : rule) panel += w * f(mid + 0.5 * width * x);
    sum += 0.5 * width * panel;
  }
  return sum;
}

class WrappedNormalModel : public ::testing::TestWithParam<ModelCase> {
 protected:
  WrappedNormal model() const { return GetParam().make(); }
  double s() const { return GetParam().expected_stddev; }
};

TEST_P(WrappedNormalModel, StddevMatchesConvention) {
  EXPECT_TRUE(RelativelyNear(model().stddev(), s(), 2 * eps));
}

TEST_P(WrappedNormalModel, FourierCoefficientsMatchClosedForm) {
  const WrappedNormal m = model();
  for (int n = -20; n <= 20; ++n) {
    const std::complex<double> c = m.fourier_coefficient(n);
    const double exponent = 0.5 * n * n * s() * s();
    EXPECT_TRUE(RelativelyNear(c.real(), std::exp(-exponent), closed_form_tol(exponent), 1e-300))
        << "n = " << n;
    EXPECT_EQ(c.imag(), 0.0) << "n = " << n;
  }
  EXPECT_EQ(m.fourier_coefficient(0), std::complex<double>(1.0, 0.0));
  // Far orders underflow to zero, never NaN.
  EXPECT_EQ(m.fourier_coefficient(100000).real(), 0.0);
}

TEST_P(WrappedNormalModel, FourierCoefficientsMatchQuadratureOfPdf) {
  const WrappedNormal m = model();
  const double h = 2 * pi / kPeriodicPoints;
  double worst = 0.0;
  for (int n = 0; n <= 24; ++n) {
    std::complex<double> c = 0.0;
    for (int j = 0; j < kPeriodicPoints; ++j) {
      const double e = -pi + j * h;
      c += h * m.pdf(e) * std::polar(1.0, n * e);
    }
    const double error = std::abs(c - m.fourier_coefficient(n));
    worst = std::max(worst, error);
    EXPECT_LE(error, kCoefficientQuadratureTol) << "n = " << n << ", quadrature " << c;
  }
  RecordProperty("max_abs_error", sci(worst));
}

TEST_P(WrappedNormalModel, PdfIntegratesToOne) {
  const WrappedNormal m = model();
  const double h = 2 * pi / kPeriodicPoints;
  double mass = 0.0;
  for (int j = 0; j < kPeriodicPoints; ++j) mass += h * m.pdf(-pi + j * h);
  EXPECT_NEAR(mass, 1.0, kCoefficientQuadratureTol);
}

TEST_P(WrappedNormalModel, PdfMatchesSumOfImages) {
  const WrappedNormal m = model();
  for (double e = -pi; e < pi; e += 0.0123) {
    const double expected = wrapped_normal_pdf(e, s());
    const double tol = pdf_tol(e, s());
    EXPECT_TRUE(RelativelyNear(m.pdf(e), expected, tol, 1e-300)) << "e = " << e;
    // Periodic, symmetric, non-negative.
    EXPECT_TRUE(RelativelyNear(m.pdf(e + 2 * pi), m.pdf(e), tol, 1e-300)) << "e = " << e;
    EXPECT_TRUE(RelativelyNear(m.pdf(-e), m.pdf(e), tol, 1e-300)) << "e = " << e;
    EXPECT_GE(m.pdf(e), 0.0);
  }
}

TEST_P(WrappedNormalModel, CdfIsIntegralOfPdf) {
  const WrappedNormal m = model();
  const auto pdf = [&m](double e) { return m.pdf(e); };
  EXPECT_NEAR(m.cdf(-pi), 0.0, kCdfTol);
  double previous = 0.0, worst = 0.0;
  for (int j = 1; j <= 40; ++j) {
    const double e = -pi + j * (2 * pi / 40.0) - (j == 40 ? 1e-12 : 0.0);
    const double expected = integrate(pdf, -pi, e, kPanels);
    const double actual = m.cdf(e);
    EXPECT_NEAR(actual, expected, kCdfTol) << "e = " << e;
    EXPECT_GE(actual, previous) << "cdf must be non-decreasing";
    previous = actual;
    worst = std::max(worst, std::abs(actual - expected));
  }
  RecordProperty("max_abs_error", sci(worst));
  EXPECT_NEAR(m.cdf(0.0), 0.5, kCdfTol);  // symmetric density
}

TEST_P(WrappedNormalModel, QuantileInvertsCdf) {
  const WrappedNormal m = model();
  for (double u : {1e-9, 1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.999, 1.0 - 1e-9}) {
    const double e = m.quantile(u);
    EXPECT_GE(e, -pi);
    EXPECT_LT(e, pi);
    EXPECT_NEAR(m.cdf(e), u, kQuantileTol) << "u = " << u;
  }
  // And in e: where the density is not small, quantile(cdf(e)) = e to kQuantileTol / pdf(e).
  for (double e = -3.0; e <= 3.0; e += 0.25) {
    if (m.pdf(e) < 0.05) continue;
    EXPECT_NEAR(m.quantile(m.cdf(e)), e, kQuantileTol / m.pdf(e) + 4 * eps) << "e = " << e;
  }
}

TEST_P(WrappedNormalModel, QuantileRejectsBadProbabilities) {
  const WrappedNormal m = model();
  for (double u : {0.0, 1.0, -0.5, 1.5, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(m.quantile(u), kinerr::InvalidInput) << "u = " << u;
}

TEST_P(WrappedNormalModel, EmpiricalCharacteristicFunctionMatchesCoefficients) {
  const WrappedNormal m = model();
  kinerr::Rng rng(20240611);
  constexpr int orders = 6;
  std::vector<double> sum_cos(orders + 1, 0.0), sum_sin(orders + 1, 0.0);
  for (int i = 0; i < kSamples; ++i) {
    const double e = m.sample(rng);
    ASSERT_GE(e, -pi);
    ASSERT_LT(e, pi);
    for (int n = 1; n <= orders; ++n) {
      sum_cos[n] += std::cos(n * e);
      sum_sin[n] += std::sin(n * e);
    }
  }
  double worst_sigmas = 0.0;
  for (int n = 1; n <= orders; ++n) {
    // Exact moments of the wrapped normal with the convention's s (closed form, not the library).
    const double cn = std::exp(-0.5 * n * n * s() * s());
    const double c2n = std::exp(-2.0 * n * n * s() * s());
    const double sd_cos = std::sqrt(std::max((1.0 + c2n) / 2 - cn * cn, 0.0) / kSamples);
    const double sd_sin = std::sqrt(std::max((1.0 - c2n) / 2, 0.0) / kSamples);
    EXPECT_NEAR(sum_cos[n] / kSamples, m.fourier_coefficient(n).real(), kSigmas * sd_cos + 1e-15)
        << "n = " << n;
    EXPECT_NEAR(sum_sin[n] / kSamples, m.fourier_coefficient(n).imag(), kSigmas * sd_sin + 1e-15)
        << "n = " << n;
    worst_sigmas = std::max(
        {worst_sigmas, std::abs(sum_cos[n] / kSamples - m.fourier_coefficient(n).real()) / sd_cos,
         std::abs(sum_sin[n] / kSamples - m.fourier_coefficient(n).imag()) / sd_sin});
  }
  RecordProperty("max_deviation_in_sigmas", sci(worst_sigmas));
}

TEST_P(WrappedNormalModel, SamplingIsReproducibleFromSeed) {
  const WrappedNormal m = model();
  kinerr::Rng a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = m.sample(a), y = m.sample(b), z = m.sample(c);
    EXPECT_EQ(x, y);
    differs = differs || x != z;
  }
  EXPECT_TRUE(differs) << "another seed must give other draws";
}

INSTANTIATE_TEST_SUITE_P(Models, WrappedNormalModel, ::testing::ValuesIn(model_cases()),
                         [](const auto& case_info) { return case_info.param.name; });

// ----- the two conventions ---------------------------------------------------------------------
TEST(WrappedNormalConventions, PaperEq9IsStandardWithDoubledVariance) {
  for (double sigma2 : {0.01, 0.1, 0.3, 2.0}) {
    const WrappedNormal paper = WrappedNormal::paper_eq9(sigma2);
    const WrappedNormal standard = WrappedNormal::standard(std::sqrt(2.0 * sigma2));
    EXPECT_EQ(paper.convention(), WrappedNormal::Convention::paper_eq9);
    EXPECT_EQ(standard.convention(), WrappedNormal::Convention::standard);
    EXPECT_TRUE(RelativelyNear(paper.stddev(), standard.stddev(), 2 * eps));
    for (int n = -12; n <= 12; ++n) {
      // Eq. 9: the joint's coefficient is exp(-n^2 sigma2).
      const double exponent = n * n * sigma2;
      EXPECT_TRUE(RelativelyNear(paper.fourier_coefficient(n).real(), std::exp(-exponent),
                                 closed_form_tol(exponent), 1e-300))
          << "sigma2 = " << sigma2 << ", n = " << n;
      EXPECT_TRUE(RelativelyNear(paper.fourier_coefficient(n).real(),
                                 standard.fourier_coefficient(n).real(), closed_form_tol(exponent),
                                 1e-300));
    }
    for (double e = -pi; e < pi; e += 0.1) {
      EXPECT_TRUE(
          RelativelyNear(paper.pdf(e), standard.pdf(e), pdf_tol(e, paper.stddev()), 1e-300));
      EXPECT_NEAR(paper.cdf(e), standard.cdf(e), kCdfTol);
    }
  }
}

TEST(WrappedNormalConventions, ConventionsGiveMeasurablyDifferentJointDensities) {
  // At sigma2 = 0.1 the paper's joint is a wrapped normal of variance 0.2, the standard reading
  // one of variance 0.1. Their L1 distance, by mpmath (30 digits, split at the crossing
  // e = 0.3723297411059034): 0.3321281499670258.
  constexpr double kExpectedL1 = 0.3321281499670258;
  // Periodic trapezoid of |f - g|, which has kinks at the two crossings: error O(h^2 |jump of
  // derivative|) ~ (1e-4)^2, far below this tolerance.
  constexpr double kL1Tol = 1e-7;
  constexpr int points = 1 << 16;
  const WrappedNormal paper = WrappedNormal::paper_eq9(0.1);
  const WrappedNormal standard = WrappedNormal::standard(std::sqrt(0.1));
  const double h = 2 * pi / points;
  double l1 = 0.0;
  for (int j = 0; j < points; ++j) {
    const double e = -pi + j * h;
    l1 += h * std::abs(paper.pdf(e) - standard.pdf(e));
  }
  EXPECT_NEAR(l1, kExpectedL1, kL1Tol);
  // The first coefficients differ by far more than any numerical error.
  EXPECT_GT(std::abs(paper.fourier_coefficient(1) - standard.fourier_coefficient(1)), 0.04);
}

TEST(WrappedNormalConventions, DescribeNamesConvention) {
  const auto paper = WrappedNormal::paper_eq9(0.3).describe();
  EXPECT_EQ(paper.at("family"), "wrapped_normal");
  EXPECT_EQ(paper.at("convention"), "paper_eq9");
  EXPECT_DOUBLE_EQ(paper.at("sigma2").get<double>(), 0.3);
  EXPECT_TRUE(RelativelyNear(paper.at("stddev_rad").get<double>(), std::sqrt(0.6), 2 * eps));
  const auto standard = WrappedNormal::standard(0.25).describe();
  EXPECT_EQ(standard.at("convention"), "standard");
  EXPECT_DOUBLE_EQ(standard.at("stddev_rad").get<double>(), 0.25);
}

// ----- bad parameters --------------------------------------------------------------------------
TEST(WrappedNormalInput, RejectsNonPositiveOrNonFiniteParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -0.0, -1.0, -1e-300, nan, inf, -inf}) {
    EXPECT_THROW(WrappedNormal::standard(bad), kinerr::InvalidInput) << bad;
    EXPECT_THROW(WrappedNormal::paper_eq9(bad), kinerr::InvalidInput) << bad;
  }
  try {
    WrappedNormal::standard(-1.0);
    ADD_FAILURE() << "no exception";
  } catch (const kinerr::InvalidInput& e) {
    EXPECT_EQ(e.field(), "wrapped_normal.stddev");
  }
  try {
    WrappedNormal::paper_eq9(nan);
    ADD_FAILURE() << "no exception";
  } catch (const kinerr::InvalidInput& e) {
    EXPECT_EQ(e.field(), "wrapped_normal.sigma2");
  }
  EXPECT_NO_THROW(WrappedNormal::standard(1e-3));
  EXPECT_NO_THROW(WrappedNormal::paper_eq9(50.0));
}

}  // namespace
