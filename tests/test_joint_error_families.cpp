// Joint error families (include/kinerr/circle/joint_error_families.hpp): for every family, pdf,
// Fourier coefficients, cdf, quantile and sampling are checked against each other and against
// references written here: Romberg integration of the pdf on pieces between its breakpoints,
// closed forms (sinc, rho^n, std::cyl_bessel_i ratios, the defining sums of mixtures and kernel
// estimates), the empirical characteristic function of seeded samples and a Kolmogorov-Smirnov
// distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/group.hpp"
#include "test_support.hpp"

namespace {

using namespace kinerr;
using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;
constexpr double arcmin = pi / (180.0 * 60.0);

/// Romberg integration of f over [a, b]: trapezoid sums on 2^k intervals, Richardson-extrapolated,
/// until two successive diagonal entries agree to 1e-15 relative (or 2^18 intervals). Accurate to
/// rounding for integrands smooth on [a, b] whose width is resolved by a few thousand points. The
/// end values are taken 1e-14 (b - a) inside, so that a density that jumps at a piece's end
/// contributes its one-sided limit.
double romberg(const std::function<double(double)>& f, double a, double b) {
  if (!(b > a)) return 0.0;
  const double inset = 1e-14 * (b - a);
  std::vector<double> previous{0.5 * (b - a) * (f(a + inset) + f(b - inset))}, current;
  for (int level = 1; level <= 18; ++level) {
    const long intervals = 1L << level;
    const double h = (b - a) / static_cast<double>(intervals);
    double sum = 0.0;
    for (long i = 1; i < intervals; i += 2) sum += f(a + static_cast<double>(i) * h);
    current.assign(static_cast<std::size_t>(level) + 1, 0.0);
    current[0] = 0.5 * previous[0] + h * sum;
    double factor = 1.0;
    for (int j = 1; j <= level; ++j) {
      factor *= 4.0;
      current[static_cast<std::size_t>(j)] =
          current[static_cast<std::size_t>(j) - 1] +
          (current[static_cast<std::size_t>(j) - 1] - previous[static_cast<std::size_t>(j) - 1]) /
              (factor - 1.0);
    }
    const double diff = std::abs(current.back() - previous.back());
    if (level >= 6 && diff <= 1e-15 * std::max(1.0, std::abs(current.back())))
      return current.back();
    previous = current;
  }
  return previous.back();
}

/// int_a^b f with the model's breakpoints (and any fine-structure points) splitting [a, b].
double integrate(const std::function<double(double)>& f, double a, double b,
                 std::vector<double> cuts) {
  cuts.push_back(a);
  cuts.push_back(b);
  std::sort(cuts.begin(), cuts.end());
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double lo = std::max(a, cuts[i]), hi = std::min(b, cuts[i + 1]);
    if (hi > lo) sum += romberg(f, lo, hi);
  }
  return sum;
}

struct Case {
  std::string name;
  std::function<AngleErrorModelPtr()> make;
  /// Points in [-pi, pi] where the pdf jumps or has a peak narrower than ~pi/1000 (integration
  /// pieces end there).
  std::vector<double> cuts;
  /// Independent closed form of c_n, or empty.
  std::function<cd(int)> closed_form;
};

/// Cuts around a peak of width s at c: the peak gets pieces of one width each out to 40 s.
std::vector<double> peak_cuts(double c, double s) {
  std::vector<double> cuts;
  for (int k = -40; k <= 40; ++k) cuts.push_back(wrap_angle(c + k * s));
  return cuts;
}

std::vector<double> measured_angles() {
  // Seeded "measurements": a skewed cluster around 0.1 rad (normal plus a one-sided tail).
  Rng rng(2024);
  std::vector<double> v;
  for (int i = 0; i < 150; ++i)
    v.push_back(0.1 + 0.04 * rng.normal() + (i % 5 == 0 ? 0.08 * rng.uniform() : 0.0));
  return v;
}

std::vector<Case> cases() {
  std::vector<Case> c;
  for (double kappa : {0.5, 4.0, 400.0}) {
    c.push_back({"von_mises_" + std::to_string(static_cast<int>(kappa * 10)),
                 [kappa] { return std::make_shared<VonMises>(kappa); },
                 kappa > 100 ? peak_cuts(0.0, 1.0 / std::sqrt(kappa)) : std::vector<double>{},
                 [kappa](int n) {
                   return cd(std::cyl_bessel_i(std::abs(n), kappa) / std::cyl_bessel_i(0, kappa),
                             0.0);
                 }});
  }
  // Three arc-minutes: kappa = 1 / s^2 ~ 1.3e6, far beyond what cyl_bessel_i can take.
  c.push_back({"von_mises_3arcmin",
               [] { return std::make_shared<VonMises>(1.0 / (9.0 * arcmin * arcmin)); },
               peak_cuts(0.0, 3.0 * arcmin),
               {}});
  for (double w : {0.3, 4.0 * arcmin, 2.0 * pi}) {
    c.push_back({"uniform_" + std::to_string(static_cast<int>(w * 1e4)),
                 [w] { return std::make_shared<UniformBacklash>(w); },
                 {-0.5 * w, 0.5 * w},
                 [w](int n) {
                   return n == 0 || w == 2.0 * pi ? cd(n == 0 ? 1.0 : 0.0)
                                                  : cd(std::sin(n * w / 2) / (n * w / 2));
                 }});
  }
  for (double gamma : {0.05, 1.2}) {
    c.push_back(
        {"wrapped_cauchy_" + std::to_string(static_cast<int>(gamma * 100)),
         [gamma] { return std::make_shared<WrappedCauchy>(WrappedCauchy::from_scale(gamma)); },
         peak_cuts(0.0, gamma),
         [gamma](int n) { return cd(std::pow(std::exp(-gamma), std::abs(n)), 0.0); }});
  }
  c.push_back(
      {"shifted_von_mises_across_pi",
       [] { return std::make_shared<ShiftedAngleError>(std::make_shared<VonMises>(50.0), 3.0); },
       peak_cuts(3.0, 1.0 / std::sqrt(50.0)),
       [](int n) {
         return std::polar(1.0, 3.0 * n) * std::cyl_bessel_i(std::abs(n), 50.0) /
                std::cyl_bessel_i(0, 50.0);
       }});
  c.push_back(
      {"mixture_normal_uniform_cauchy",
       [] {
         std::vector<MixtureAngleError::Component> parts{
             {0.5, std::make_shared<WrappedNormal>(WrappedNormal::standard(0.2))},
             {0.3,
              std::make_shared<ShiftedAngleError>(std::make_shared<UniformBacklash>(0.6), -0.5)},
             {0.2, std::make_shared<WrappedCauchy>(WrappedCauchy::from_rho(0.7))}};
         return std::make_shared<MixtureAngleError>(parts);
       },
       {-0.8, -0.2},
       [](int n) {
         const double nn = n;
         const cd uniform =
             n == 0 ? cd(1.0) : std::sin(0.3 * nn) / (0.3 * nn) * std::polar(1.0, -0.5 * nn);
         return 0.5 * std::exp(-0.02 * nn * nn) + 0.3 * uniform + 0.2 * std::pow(0.7, std::abs(n));
       }});
  c.push_back({"empirical_silverman",
               [] { return std::make_shared<EmpiricalAngleError>(measured_angles()); },
               peak_cuts(0.12, 0.03),
               [](int n) {
                 // The definition: empirical characteristic function times the kernel's
                 // coefficients, with Silverman's bandwidth recomputed here.
                 const auto v = measured_angles();
                 double sx = 0, sy = 0;
                 for (double e : v) sx += std::cos(e), sy += std::sin(e);
                 const double r = std::hypot(sx, sy) / v.size();
                 const double h =
                     1.06 * std::sqrt(-2.0 * std::log(r)) * std::pow(double(v.size()), -0.2);
                 cd sum = 0.0;
                 for (double e : v) sum += std::polar(1.0, n * e);
                 return sum / double(v.size()) * std::exp(-0.5 * n * n * h * h);
               }});
  c.push_back({"empirical_given_bandwidth_across_pi",
               [] {
                 return std::make_shared<EmpiricalAngleError>(
                     std::vector<double>{3.1, -3.1, 3.05, 2.9, -3.0}, 0.05);
               },
               peak_cuts(3.0, 0.05),
               [](int n) {
                 cd sum = 0.0;
                 for (double e : {3.1, -3.1, 3.05, 2.9, -3.0}) sum += std::polar(1.0, n * e);
                 return sum / 5.0 * std::exp(-0.5 * n * n * 0.0025);
               }});
  return c;
}

class Family : public ::testing::TestWithParam<Case> {};

// Integrals of a pdf bounded by B over pieces: Romberg is converged to ~1e-15 relative on each of
// up to ~80 pieces, and pdf values carry rounding of a few ulps: 1e-12 absolute in total.
constexpr double kIntegralTol = 1e-12;
// The cyl_bessel_i ratio and the library's recurrence each carry ~1e-15 relative error growing
// with n; sinc/rho^n/sums to a few ulps. Compared with an absolute floor, 1e-13.
constexpr double kClosedFormTol = 1e-13;

TEST_P(Family, PdfIntegratesToOneAndCoefficientsMatchQuadratureAndClosedForm) {
  const auto model = GetParam().make();
  const auto& cuts = GetParam().cuts;
  EXPECT_NEAR(integrate([&](double e) { return model->pdf(e); }, -pi, pi, cuts), 1.0, kIntegralTol);
  for (int n : {0, 1, 2, 3, 7, 20, -5}) {
    const double re =
        integrate([&](double e) { return model->pdf(e) * std::cos(n * e); }, -pi, pi, cuts);
    const double im =
        integrate([&](double e) { return model->pdf(e) * std::sin(n * e); }, -pi, pi, cuts);
    const cd c = model->fourier_coefficient(n);
    EXPECT_NEAR(c.real(), re, kIntegralTol) << "n = " << n;
    EXPECT_NEAR(c.imag(), im, kIntegralTol) << "n = " << n;
    if (GetParam().closed_form) {
      const cd ref = GetParam().closed_form(n);
      EXPECT_NEAR(c.real(), ref.real(), kClosedFormTol) << "n = " << n;
      EXPECT_NEAR(c.imag(), ref.imag(), kClosedFormTol) << "n = " << n;
    }
  }
}

TEST_P(Family, CdfIsTheIntegralOfThePdfAndQuantileInvertsIt) {
  const auto model = GetParam().make();
  EXPECT_NEAR(model->cdf(-pi), 0.0, kIntegralTol);
  EXPECT_NEAR(model->cdf(pi), 1.0, kIntegralTol);
  for (double e : {-3.0, -1.0, -0.3, -1e-3, 0.0, 2e-4, 0.05, 0.31, 1.7, 3.1}) {
    const double ref = integrate([&](double t) { return model->pdf(t); }, -pi, e, GetParam().cuts);
    // The library integrates with its own rule (Gauss-Legendre, closed forms or erf sums).
    EXPECT_NEAR(model->cdf(e), ref, 1e-11) << "e = " << e;
  }
  for (double u : {1e-6, 0.01, 0.25, 0.5, 0.77, 0.999}) {
    const double e = model->quantile(u);
    EXPECT_GE(e, -pi);
    EXPECT_LT(e, pi);
    // Bisection to 1e-15 in e, worth pdf_max * 1e-15 in u (pdf_max up to ~1e3 here); closed
    // forms do better.
    EXPECT_NEAR(model->cdf(e), u, 1e-11) << "u = " << u;
  }
}

// Samples for the empirical characteristic function: each of Re, Im of (1/N) sum e^{i n e_j} has
// standard deviation <= 1/sqrt(2N) ~ 1.1e-3 (Var cos, Var sin <= 1/2 + |c_2n|/2 <= 1); 5 standard
// deviations over ~14 models x 6 orders x 2 parts gives a false alarm chance below 1e-4, and the
// seed is fixed.
constexpr int kSamples = 400'000;
constexpr double kSigmas = 5.0;
// Kolmogorov-Smirnov: P(sqrt(N) D > 2.7) < 1e-6 for the true cdf.
constexpr int kKsSamples = 20'000;
constexpr double kKsCritical = 2.7;

TEST_P(Family, SamplesFollowTheCoefficientsAndTheCdf) {
  const auto model = GetParam().make();
  Rng rng(17);
  std::vector<double> draws(kSamples);
  for (double& e : draws) {
    e = model->sample(rng);
    ASSERT_TRUE(e >= -pi && e < pi) << e;
  }
  for (int n = 1; n <= 6; ++n) {
    cd sum = 0.0;
    for (double e : draws) sum += std::polar(1.0, n * e);
    sum /= static_cast<double>(kSamples);
    const cd c = model->fourier_coefficient(n);
    const double c2 = std::abs(model->fourier_coefficient(2 * n));
    const double sigma = std::sqrt((1.0 + c2) / 2.0 / kSamples);
    EXPECT_NEAR(sum.real(), c.real(), kSigmas * sigma) << "n = " << n;
    EXPECT_NEAR(sum.imag(), c.imag(), kSigmas * sigma) << "n = " << n;
  }
  std::vector<double> ks(draws.begin(), draws.begin() + kKsSamples);
  std::sort(ks.begin(), ks.end());
  double d = 0.0;
  for (std::size_t i = 0; i < ks.size(); ++i) {
    const double f = model->cdf(ks[i]);
    d = std::max({d, std::abs(f - double(i) / ks.size()), std::abs(f - double(i + 1) / ks.size())});
  }
  EXPECT_LT(std::sqrt(double(kKsSamples)) * d, kKsCritical);
}

TEST_P(Family, QuadratureReproducesTheCoefficients) {
  // The tool-frame factors average over the joint error with angle_error_quadrature(); with
  // panels of width <= 32 / (n + 1) (Gauss-Legendre with 32 nodes integrates e^{i n e} exactly to
  // rounding while n * half-width <= 16), it must give every c_n up to n = 40.
  const auto model = GetParam().make();
  const AngleQuadrature q = angle_error_quadrature(*model, 32.0 / 41.0);
  double total = 0.0;
  for (double w : q.weights) {
    EXPECT_GT(w, 0.0);
    total += w;
  }
  EXPECT_NEAR(total, 1.0, 1e-14);
  for (int n : {1, 2, 5, 13, 40}) {
    cd sum = 0.0;
    for (std::size_t i = 0; i < q.nodes.size(); ++i)
      sum += q.weights[i] * std::polar(1.0, n * q.nodes[i]);
    // The rule's support cuts (mass below 1e-18) and its density weights: 1e-12.
    EXPECT_NEAR(std::abs(sum - model->fourier_coefficient(n)), 0.0, 1e-12) << "n = " << n;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Family, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

TEST(VonMises, LargeConcentrationApproachesTheNormal) {
  // kappa = 1e8: c_n = I_n/I_0 = exp(-n^2 / 2 kappa) (1 + O(n^2 / kappa^2)): the normal limit.
  const VonMises vm(1e8);
  for (int n : {1, 100, 3000, 20000}) {
    const double expected = std::exp(-0.5 * n * double(n) / 1e8);
    EXPECT_TRUE(kinerr::testing::RelativelyNear(vm.fourier_coefficient(n).real(), expected, 1e-6))
        << n;
  }
  // Coefficients beyond the table are recomputed, not cut off: c_{2^18} is still about e^{-344}.
  EXPECT_GT(vm.fourier_coefficient(1 << 18).real(), 0.0);
}

TEST(UniformBacklash, FullCircleIsTheUniformDensityAndWiderIsRefused) {
  const UniformBacklash full(2 * pi);
  EXPECT_DOUBLE_EQ(full.pdf(3.0), 1.0 / (2 * pi));
  EXPECT_EQ(full.fourier_coefficient(3), cd(0.0));
  EXPECT_NO_THROW(UniformBacklash(360.0 * pi / 180.0));
  EXPECT_THROW(UniformBacklash(2 * pi + 1e-6), InvalidInput);
}

TEST(EmpiricalAngleError, SilvermanBandwidthFollowsTheStatedRule) {
  const auto v = measured_angles();
  const EmpiricalAngleError model(v);
  double sx = 0, sy = 0;
  for (double e : v) sx += std::cos(e), sy += std::sin(e);
  const double sigma = std::sqrt(-2.0 * std::log(std::hypot(sx, sy) / v.size()));
  EXPECT_NEAR(model.bandwidth(), 1.06 * sigma * std::pow(double(v.size()), -0.2), 1e-12);
  EXPECT_TRUE(model.bandwidth_from_rule());
}

TEST(BadParameters, AreRefusedNamingTheField) {
  auto field_of = [](const std::function<void()>& f) -> std::string {
    try {
      f();
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return "";
  };
  EXPECT_EQ(field_of([] { VonMises(-1.0); }), "von_mises.kappa");
  EXPECT_EQ(field_of([] { VonMises(0.0); }), "von_mises.kappa");
  EXPECT_EQ(field_of([] { UniformBacklash(-0.1); }), "uniform.width");
  EXPECT_EQ(field_of([] { UniformBacklash(std::nan("")); }), "uniform.width");
  EXPECT_EQ(field_of([] { WrappedCauchy::from_rho(1.0); }), "wrapped_cauchy.rho");
  EXPECT_EQ(field_of([] { WrappedCauchy::from_scale(0.0); }), "wrapped_cauchy.scale");
  EXPECT_EQ(field_of([] { EmpiricalAngleError({}); }), "empirical.samples");
  EXPECT_EQ(field_of([] { EmpiricalAngleError({0.1, 0.1, 0.1}); }), "empirical.bandwidth");
  EXPECT_EQ(field_of([] { EmpiricalAngleError({0.1, 0.2}, -1.0); }), "");  // <= 0 means the rule
  const auto u = std::make_shared<UniformBacklash>(0.1);
  EXPECT_EQ(field_of([&] { MixtureAngleError({{0.5, u}, {0.4, u}}); }), "mixture.components");
  EXPECT_EQ(field_of([&] {
              MixtureAngleError({{1.2, u}, {-0.2, u}});
            }),
            "mixture.components[1].weight");
  EXPECT_EQ(field_of([] { MixtureAngleError({}); }), "mixture.components");
}

}  // namespace
