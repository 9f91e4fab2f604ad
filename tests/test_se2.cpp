// Group axioms of kinerr::SE2 (paper section 2.1, eq. 1) over a parameterised set of elements,
// in the style of manif's common_tester: associativity, identity, inverse, the matrix
// homomorphism, round trips, the action on points, polar accessors and angle wrapping.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "kinerr/se2/group.hpp"
#include "test_support.hpp"

namespace {

using kinerr::SE2;
using kinerr::wrap_angle;
using kinerr::testing::MatricesNear;
using kinerr::testing::RelativelyNear;

constexpr double pi = std::numbers::pi;
constexpr double eps = std::numeric_limits<double>::epsilon();

// A product of two or three elements costs a few roundings of terms as large as the translations
// involved; 64 eps of the translation scale leaves room for them (errors seen are a few eps).
constexpr double kTranslationTol = 64 * eps;
// Angles are compared modulo 2 pi; a product adds at most a few ulps of pi.
constexpr double kAngleTol = 16 * eps * pi;
// Relative l2 error of 3x3 homogeneous matrices built from the same numbers: a few eps.
constexpr double kMatrixTol = 32 * eps;

/// |a - b| modulo 2 pi, in [0, pi].
double angle_distance(double a, double b) {
  const double d = std::remainder(a - b, 2 * pi);
  return std::abs(d);
}

struct NamedElement {
  std::string name;
  SE2 g;
};

const std::vector<NamedElement>& elements() {
  static const std::vector<NamedElement> list = {
      {"identity", SE2::identity()},
      {"generic", SE2(1.0, 2.0, 0.3)},
      {"near_plus_pi", SE2(-3.0, 0.5, pi - 1e-12)},
      {"near_minus_pi", SE2(0.1, -0.2, -pi + 1e-12)},
      {"exactly_pi", SE2(0.7, 0.7, pi)},
      {"tiny", SE2(1e-9, -1e-9, 1e-9)},
      {"tiny_negative_angle", SE2(-2e-9, 3e-9, -1e-9)},
      {"large_translation", SE2(1e6, -2e6, 2.0)},
      {"pure_rotation", SE2::rotation(-2.5)},
      {"pure_translation", SE2::translation(-4.0, 7.5)},
      {"angle_beyond_two_pi", SE2(0.3, -0.4, 7.0)},
  };
  return list;
}

/// Scale of the translations taking part in a product, for absolute tolerances.
double scale_of(std::initializer_list<SE2> gs) {
  double s = 1.0;
  for (const SE2& g : gs) s = std::max({s, std::abs(g.x()), std::abs(g.y())});
  return s;
}

::testing::AssertionResult PosesNear(const SE2& a, const SE2& b, double scale) {
  const double dx = std::abs(a.x() - b.x()), dy = std::abs(a.y() - b.y());
  const double dt = angle_distance(a.theta(), b.theta());
  if (dx <= kTranslationTol * scale && dy <= kTranslationTol * scale && dt <= kAngleTol)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "(" << a.x() << ", " << a.y() << ", " << a.theta() << ") vs (" << b.x() << ", " << b.y()
         << ", " << b.theta() << "): |dx| " << dx << ", |dy| " << dy << ", |dtheta| " << dt
         << " (tolerances " << kTranslationTol * scale << ", " << kAngleTol << ")";
}

std::string element_name(const ::testing::TestParamInfo<std::size_t>& info) {
  return elements()[info.param].name;
}

// ----- single elements -----------------------------------------------------------------------
class SE2Element : public ::testing::TestWithParam<std::size_t> {
 protected:
  const SE2& g() const { return elements()[GetParam()].g; }
};

TEST_P(SE2Element, ThetaIsWrappedToHalfOpenInterval) {
  EXPECT_GE(g().theta(), -pi);
  EXPECT_LT(g().theta(), pi);
}

TEST_P(SE2Element, IdentityIsNeutral) {
  const double s = scale_of({g()});
  EXPECT_TRUE(PosesNear(g() * SE2::identity(), g(), s));
  EXPECT_TRUE(PosesNear(SE2::identity() * g(), g(), s));
}

TEST_P(SE2Element, InverseGivesIdentity) {
  const double s = scale_of({g()});
  EXPECT_TRUE(PosesNear(g() * g().inverse(), SE2::identity(), s));
  EXPECT_TRUE(PosesNear(g().inverse() * g(), SE2::identity(), s));
  EXPECT_TRUE(PosesNear(g().inverse().inverse(), g(), s));
}

TEST_P(SE2Element, InverseMatrixIsMatrixInverse) {
  const Eigen::Matrix3d expected = g().matrix().inverse();
  EXPECT_TRUE(MatricesNear(g().inverse().matrix(), expected, kMatrixTol));
}

TEST_P(SE2Element, MatrixHasEquationOneForm) {
  const Eigen::Matrix3d m = g().matrix();
  Eigen::Matrix3d expected;
  expected << std::cos(g().theta()), -std::sin(g().theta()), g().x(),  //
      std::sin(g().theta()), std::cos(g().theta()), g().y(),           //
      0.0, 0.0, 1.0;
  EXPECT_TRUE(MatricesNear(m, expected, kMatrixTol));
  // Rotation block orthogonal with determinant 1.
  const Eigen::Matrix2d a = m.topLeftCorner<2, 2>();
  EXPECT_TRUE(MatricesNear(a * a.transpose(), Eigen::Matrix2d::Identity(), kMatrixTol));
  EXPECT_NEAR(a.determinant(), 1.0, kMatrixTol);
}

TEST_P(SE2Element, FromMatrixRoundTrip) {
  EXPECT_TRUE(PosesNear(SE2::from_matrix(g().matrix()), g(), scale_of({g()})));
}

TEST_P(SE2Element, ActAgreesWithMatrix) {
  const std::vector<Eigen::Vector2d> points = {
      {0.0, 0.0}, {1.0, 0.0}, {-2.5, 3.25}, {1e-9, -1e-9}, {1e5, 3e5}};
  for (const auto& q : points) {
    const Eigen::Vector3d expected = g().matrix() * Eigen::Vector3d(q.x(), q.y(), 1.0);
    const Eigen::Vector2d actual = g().act(q);
    const double s = scale_of({g(), SE2::translation(q.x(), q.y())});
    EXPECT_NEAR(actual.x(), expected.x(), kTranslationTol * s);
    EXPECT_NEAR(actual.y(), expected.y(), kTranslationTol * s);
    // g q = translation part of g * T(q).
    const SE2 moved = g() * SE2::translation(q.x(), q.y());
    EXPECT_NEAR(actual.x(), moved.x(), kTranslationTol * s);
    EXPECT_NEAR(actual.y(), moved.y(), kTranslationTol * s);
  }
}

TEST_P(SE2Element, PolarAccessorsRoundTrip) {
  const double r = g().r(), phi = g().phi();
  EXPECT_TRUE(RelativelyNear(r, std::sqrt(g().x() * g().x() + g().y() * g().y()), 4 * eps, 1e-300));
  EXPECT_GE(phi, -pi);
  EXPECT_LE(phi, pi);
  const SE2 rebuilt = SE2::from_polar(r, phi, g().theta());
  EXPECT_TRUE(PosesNear(rebuilt, g(), scale_of({g()})));
  const Eigen::Vector2d t = g().translation();
  EXPECT_EQ(t.x(), g().x());
  EXPECT_EQ(t.y(), g().y());
}

INSTANTIATE_TEST_SUITE_P(Elements, SE2Element, ::testing::Range<std::size_t>(0, elements().size()),
                         element_name);

// ----- pairs and triples -----------------------------------------------------------------------
using Pair = std::tuple<std::size_t, std::size_t>;

class SE2Pair : public ::testing::TestWithParam<Pair> {
 protected:
  const SE2& g() const { return elements()[std::get<0>(GetParam())].g; }
  const SE2& h() const { return elements()[std::get<1>(GetParam())].g; }
};

TEST_P(SE2Pair, MatrixIsHomomorphism) {
  EXPECT_TRUE(MatricesNear((g() * h()).matrix(), g().matrix() * h().matrix(), kMatrixTol));
}

TEST_P(SE2Pair, GroupLawMatchesPaper) {
  // (a, A)(b, B) = (a + A b, A B), written out independently of operator*.
  const double c = std::cos(g().theta()), s = std::sin(g().theta());
  const SE2 expected(g().x() + c * h().x() - s * h().y(), g().y() + s * h().x() + c * h().y(),
                     g().theta() + h().theta());
  EXPECT_TRUE(PosesNear(g() * h(), expected, scale_of({g(), h()})));
}

TEST_P(SE2Pair, InverseOfProductReversesOrder) {
  const double sc = scale_of({g(), h(), g() * h()});
  EXPECT_TRUE(PosesNear((g() * h()).inverse(), h().inverse() * g().inverse(), sc));
}

TEST_P(SE2Pair, ActionComposes) {
  const Eigen::Vector2d q(0.75, -1.25);
  const Eigen::Vector2d lhs = (g() * h()).act(q);
  const Eigen::Vector2d rhs = g().act(h().act(q));
  const double sc = scale_of({g(), h(), g() * h()});
  EXPECT_NEAR(lhs.x(), rhs.x(), kTranslationTol * sc);
  EXPECT_NEAR(lhs.y(), rhs.y(), kTranslationTol * sc);
}

TEST_P(SE2Pair, CompoundAssignmentEqualsProduct) {
  SE2 a = g();
  a *= h();
  const SE2 b = g() * h();
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
  EXPECT_EQ(a.theta(), b.theta());
}

std::string pair_name(const ::testing::TestParamInfo<Pair>& info) {
  return elements()[std::get<0>(info.param)].name + "_x_" +
         elements()[std::get<1>(info.param)].name;
}

INSTANTIATE_TEST_SUITE_P(Elements, SE2Pair,
                         ::testing::Combine(::testing::Range<std::size_t>(0, elements().size()),
                                            ::testing::Range<std::size_t>(0, elements().size())),
                         pair_name);

using Triple = std::tuple<std::size_t, std::size_t, std::size_t>;
class SE2Triple : public ::testing::TestWithParam<Triple> {};

TEST_P(SE2Triple, Associativity) {
  const SE2& a = elements()[std::get<0>(GetParam())].g;
  const SE2& b = elements()[std::get<1>(GetParam())].g;
  const SE2& c = elements()[std::get<2>(GetParam())].g;
  EXPECT_TRUE(PosesNear((a * b) * c, a * (b * c), scale_of({a, b, c, a * b, b * c})));
}

INSTANTIATE_TEST_SUITE_P(Elements, SE2Triple,
                         ::testing::Combine(::testing::Range<std::size_t>(0, elements().size()),
                                            ::testing::Range<std::size_t>(0, elements().size()),
                                            ::testing::Range<std::size_t>(0, elements().size())));

// ----- hand-picked cases -----------------------------------------------------------------------
TEST(SE2, RotationByPiAndMinusPiAreTheSameElement) {
  const SE2 a = SE2::rotation(pi), b = SE2::rotation(-pi);
  EXPECT_EQ(a.theta(), -pi);  // [-pi, pi): +pi maps to -pi
  EXPECT_TRUE(PosesNear(a, b, 1.0));
  EXPECT_TRUE(MatricesNear(a.matrix(), b.matrix(), kMatrixTol));
}

TEST(SE2, ComposingAcrossPiWraps) {
  // Two rotations of 0.75 pi make 1.5 pi = -0.5 pi.
  const SE2 g = SE2::rotation(0.75 * pi) * SE2::rotation(0.75 * pi);
  EXPECT_NEAR(g.theta(), -0.5 * pi, kAngleTol);
}

TEST(SE2, TinyAnglesComposeToAbsolutePrecision) {
  // Absolute precision of an angle is ulp(pi) after wrapping (see the WrapAngle bug tests below).
  const SE2 g = SE2::rotation(1e-9) * SE2::rotation(2e-9);
  EXPECT_NEAR(g.theta(), 3e-9, kAngleTol);
  EXPECT_NEAR((g * SE2::rotation(-3e-9)).theta(), 0.0, kAngleTol);
}

TEST(SE2, TinyAnglesKeepRelativePrecision) {
  // Fails with the current wrap_angle (library bug, see report): rotation(1e-9) is stored as
  // 1e-9 + O(ulp(pi)), a relative error of ~1e-7, because wrap_angle adds and subtracts pi.
  const SE2 g = SE2::rotation(1e-9) * SE2::rotation(2e-9);
  EXPECT_TRUE(RelativelyNear(g.theta(), 3e-9, 4 * eps));
  EXPECT_LE(std::abs((g * SE2::rotation(-3e-9)).theta()), 1e-24);
}

TEST(SE2, PolarAngleAtOriginIsZero) {
  EXPECT_EQ(SE2::identity().phi(), 0.0);
  EXPECT_EQ(SE2::identity().r(), 0.0);
  EXPECT_EQ(SE2::rotation(1.0).phi(), 0.0);
}

TEST(SE2, FromPolarMatchesEquationOne) {
  const SE2 g = SE2::from_polar(2.0, 2.5, -1.0);
  EXPECT_NEAR(g.x(), 2.0 * std::cos(2.5), 4 * eps);
  EXPECT_NEAR(g.y(), 2.0 * std::sin(2.5), 4 * eps);
  EXPECT_NEAR(g.r(), 2.0, 4 * eps);
  EXPECT_NEAR(g.phi(), 2.5, 4 * eps);
  EXPECT_NEAR(g.theta(), -1.0, 4 * eps);
  // phi beyond pi is reported modulo 2 pi.
  EXPECT_LE(angle_distance(SE2::from_polar(1.0, 4.0, 0.0).phi(), 4.0), kAngleTol);
}

// ----- wrap_angle -------------------------------------------------------------------------------
TEST(WrapAngle, EdgeCases) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_EQ(wrap_angle(-pi), -pi);
  EXPECT_EQ(wrap_angle(pi), -pi);  // half-open interval [-pi, pi)
  EXPECT_NEAR(wrap_angle(3 * pi), -pi, 4 * eps * pi);
  EXPECT_NEAR(wrap_angle(2 * pi), 0.0, 4 * eps * pi);
  EXPECT_NEAR(wrap_angle(-2 * pi), 0.0, 4 * eps * pi);
  EXPECT_NEAR(wrap_angle(1e-300), 0.0, eps * pi);
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::quiet_NaN())));
  const double w = wrap_angle(std::nextafter(pi, 4.0));
  EXPECT_GE(w, -pi);
  EXPECT_LT(w, -pi + 8 * eps * pi);
}

TEST(WrapAngle, StaysInHalfOpenIntervalJustBelowMinusPi) {
  // Library bug (see report): for a just below -pi, fmod(a + pi, 2 pi) is -ulp, adding 2 pi
  // rounds to 2 pi, and the result is +pi, outside the documented [-pi, pi).
  for (double a : {std::nextafter(-pi, -4.0), -pi - 2e-16, -3 * pi - 4e-16}) {
    const double w = wrap_angle(a);
    EXPECT_GE(w, -pi) << a;
    EXPECT_LT(w, pi) << a;
  }
  EXPECT_LT(SE2(0.0, 0.0, std::nextafter(-pi, -4.0)).theta(), pi);
}

TEST(WrapAngle, ReturnsAnglesAlreadyInRangeUnchanged) {
  // Library bug (see report): adding and subtracting pi rounds in-range angles to multiples of
  // ulp(pi) = 4.4e-16, so tiny angles lose all relative precision and angles just below pi
  // become -pi.
  for (double a : {1e-300, -1e-300, 1e-9, -1e-9, 0.1, -3.0, std::nextafter(pi, 0.0)})
    EXPECT_EQ(wrap_angle(a), a) << a;
}

TEST(WrapAngle, ResultIsInRangeAndEquivalent) {
  // The reduction loses about ulp(angle) (the input's own precision) plus ulp(2 pi) per turn.
  for (double a = -1000.0; a <= 1000.0; a += 0.37) {
    const double w = wrap_angle(a);
    ASSERT_GE(w, -pi) << a;
    ASSERT_LT(w, pi) << a;
    const double tol = 8 * eps * (std::abs(a) + pi);
    EXPECT_NEAR(std::cos(w), std::cos(a), tol) << a;
    EXPECT_NEAR(std::sin(w), std::sin(a), tol) << a;
  }
}

}  // namespace
