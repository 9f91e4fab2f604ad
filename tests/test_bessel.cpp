// Bessel functions J_n(x): accuracy against an mpmath reference (tests/data/bessel_reference.csv,
// written by scripts/generate_bessel_reference.py), against libstdc++'s std::cyl_bessel_j,
// identities, the table against the single-argument routine, and input validation.
//
// Error metric used throughout (bessel_error below): for a computed J and a reference Jref at
// order n and argument x,
//     err = |J - Jref| / scale,  scale = |Jref|                            if |x| <= |n|,
//                                scale = max(|Jref|, sqrt(2 / (pi |x|)))   if |x| > |n|.
// Where J_n oscillates (|x| > |n|) it has zeros, and near them no method has a small relative
// error: the error is then measured against the local envelope sqrt(2/(pi x)) of the oscillation.
// Where J_n decays monotonically (|x| <= |n|) there are no zeros and the error is the plain
// relative error, however small J_n is (down to 1e-300, the smallest reference value).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "test_support.hpp"

namespace {

using kinerr::bessel_j;
using kinerr::bessel_j_order_major;
using kinerr::bessel_j_orders;
using kinerr::BesselTable;

constexpr double kPi = 3.14159265358979323846;

double bessel_error(double value, double reference, int n, double x) {
  double scale = std::abs(reference);
  if (std::abs(x) > std::abs(n)) scale = std::max(scale, std::sqrt(2.0 / (kPi * std::abs(x))));
  return std::abs(value - reference) / scale;
}

double sign_of_order(int n) { return n % 2 == 0 ? 1.0 : -1.0; }

// Tolerances on bessel_error against the mpmath reference, per regime of the CSV. Each is about
// twice the largest error measured with this implementation (Release, x86-64, g++ 12), so that a
// real loss of accuracy fails while rounding differences between compilers do not:
//   small (x <= 1, Miller):                 7e-15 measured
//   decay (n well above x > 1, Miller):     8e-15 measured
//   transition (x ~ n):                     1.6e-14 measured, at n = 120, x ~ 114 (the forward
//       recurrence over ~114 orders, then the matched backward recurrence; J there is about a
//       fifth of its turning-point size, so the envelope-relative error grows accordingly)
//   oscillatory (x well above n, to 1e5):   7.4e-16 measured (Hankel J_0, J_1, short recurrence)
//   zero (near zeros of J_n, to 1e5):       5.7e-15 measured
//   random (whole range):                   1.2e-14 measured
//   fitted (8 <= x < 25, n <= x: J_0, J_1 from the fits, forward recurrence): 1.6e-15 measured
const std::map<std::string, double> kReferenceTolerance = {
    {"small", 1.5e-14}, {"decay", 1.6e-14},  {"transition", 3.2e-14}, {"oscillatory", 2e-15},
    {"zero", 1.2e-14},  {"random", 2.4e-14}, {"fitted", 3.2e-15},
};

struct ReferenceRow {
  std::string regime;
  int n;
  double x;
  double j;
};

const std::vector<ReferenceRow>& reference_rows() {
  static const std::vector<ReferenceRow> rows = [] {
    std::vector<ReferenceRow> out;
    const std::string path = std::string(KINERR_TEST_DATA_DIR) + "/bessel_reference.csv";
    std::ifstream file(path);
    if (!file) ADD_FAILURE() << "cannot open " << path;
    std::string line;
    bool header = true;
    while (std::getline(file, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (header) {  // column names
        header = false;
        continue;
      }
      std::stringstream fields(line);
      std::string regime, n, x, j;
      std::getline(fields, regime, ',');
      std::getline(fields, n, ',');
      std::getline(fields, x, ',');
      std::getline(fields, j, ',');
      out.push_back(
          {regime, std::stoi(n), std::strtod(x.c_str(), nullptr), std::strtod(j.c_str(), nullptr)});
    }
    return out;
  }();
  return rows;
}

// Largest error per regime, printed so that the measured accuracy is visible in the test log.
class RegimeMaxima {
 public:
  void add(const std::string& regime, double error) {
    double& m = max_[regime];
    m = std::max(m, error);
  }
  void check(const char* what) const {
    for (const auto& [regime, error] : max_) {
      std::cout << "[ measured ] " << what << ", " << regime << ": max error " << error << "\n";
      EXPECT_LE(error, kReferenceTolerance.at(regime)) << what << ", regime " << regime;
    }
  }

 private:
  std::map<std::string, double> max_;
};

TEST(BesselReference, FileCoversEveryRegime) {
  const auto& rows = reference_rows();
  EXPECT_GT(rows.size(), 2000u);
  std::map<std::string, int> count;
  for (const auto& r : rows) {
    ++count[r.regime];
    EXPECT_TRUE(std::isfinite(r.x) && std::isfinite(r.j) && r.j != 0.0) << r.n << " " << r.x;
  }
  for (const auto& [regime, tolerance] : kReferenceTolerance)
    EXPECT_GE(count[regime], 50) << regime;
  EXPECT_EQ(count.size(), kReferenceTolerance.size());
}

// All orders up to n, and up to 120 (a different start order and, for x > n, a Miller tail).
TEST(BesselReference, OrdersMatchMpmath) {
  constexpr int kWideOrder = 120;
  RegimeMaxima exact_top;
  RegimeMaxima wide;
  std::vector<double> out(kWideOrder + 1);
  for (const auto& r : reference_rows()) {
    bessel_j_orders(r.n, r.x, out);
    exact_top.add(r.regime, bessel_error(out[r.n], r.j, r.n, r.x));
    bessel_j_orders(kWideOrder, r.x, out);
    wide.add(r.regime, bessel_error(out[r.n], r.j, r.n, r.x));
  }
  exact_top.check("bessel_j_orders(n, x)[n]");
  wide.check("bessel_j_orders(120, x)[n]");
}

TEST(BesselReference, SingleOrderMatchesMpmath) {
  RegimeMaxima direct;
  RegimeMaxima mirrored;
  for (const auto& r : reference_rows()) {
    direct.add(r.regime, bessel_error(bessel_j(r.n, r.x), r.j, r.n, r.x));
    // J_{-n}(x) = (-1)^n J_n(x) and J_n(-x) = (-1)^n J_n(x).
    const double s = sign_of_order(r.n);
    mirrored.add(r.regime, bessel_error(s * bessel_j(-r.n, r.x), r.j, r.n, r.x));
    mirrored.add(r.regime, bessel_error(s * bessel_j(r.n, -r.x), r.j, r.n, r.x));
  }
  direct.check("bessel_j(n, x)");
  mirrored.check("bessel_j(-n, x), bessel_j(n, -x)");
}

// The table groups arguments by regime and evaluates them several at a time; two top orders give
// two different groupings of the same arguments.
TEST(BesselReference, TableMatchesMpmath) {
  const auto& rows = reference_rows();
  std::vector<double> xs;
  for (const auto& r : rows) xs.push_back(r.x);
  for (const int top : {40, 120}) {
    const BesselTable table(top, xs);
    ASSERT_EQ(table.size(), rows.size());
    RegimeMaxima maxima;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows[i].n <= top)
        maxima.add(rows[i].regime,
                   bessel_error(table.at(i, rows[i].n), rows[i].j, rows[i].n, rows[i].x));
    maxima.check(top == 40 ? "BesselTable(40)" : "BesselTable(120)");
  }
}

// libstdc++'s std::cyl_bessel_j as an independent second implementation on dense sweeps. Its own
// error dominates: on the mpmath reference rows it is off by up to 1.2e-13 for x <= n and up to
// 1.3e-11 for large x (where this implementation is within 1e-15), and it differs from this
// implementation by 7.8e-13 on [0, 200]. The tolerances are those levels with a margin; they still
// catch a wrong regime, order or sign, which gives errors of order 1.
constexpr double kStdHotRangeTolerance = 2e-12;  // largest seen: 7.8e-13 (n = 38, x = 199.8)
constexpr double kStdWideTolerance = 3e-11;      // largest seen: 1.3e-11 (n = 119, x = 980)

TEST(BesselStd, DenseSweepOfTheHotRange) {
  constexpr int kTop = 40;
  std::vector<double> xs;
  for (int i = 0; i <= 200 * 32; ++i) xs.push_back(i / 32.0);  // [0, 200] in steps of 1/32
  const BesselTable table(kTop, xs);
  double worst = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i)
    for (int n = 0; n <= kTop; ++n)
      worst = std::max(worst, bessel_error(table.at(i, n), std::cyl_bessel_j(n, xs[i]), n, xs[i]));
  std::cout << "[ measured ] vs std::cyl_bessel_j, x in [0, 200], n <= 40: " << worst << "\n";
  EXPECT_LE(worst, kStdHotRangeTolerance);
}

TEST(BesselStd, LogarithmicSweepToLargeArguments) {
  constexpr int kTop = 120;
  std::vector<double> xs;
  for (int i = 0; i <= 1500; ++i)  // 2^-10 .. 1e5, rounded to multiples of 2^-10
    xs.push_back(std::ldexp(std::round(std::exp2(-10.0 + 26.6 * i / 1500.0) * 1024.0), -10));
  const BesselTable table(kTop, xs);
  double worst = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (int n = 0; n <= kTop; ++n) {
      const double ref = std::cyl_bessel_j(n, xs[i]);
      if (std::abs(ref) < 1e-290) continue;  // libstdc++ loses accuracy near underflow
      worst = std::max(worst, bessel_error(table.at(i, n), ref, n, xs[i]));
    }
  }
  std::cout << "[ measured ] vs std::cyl_bessel_j, x in [1e-3, 1e5], n <= 120: " << worst << "\n";
  EXPECT_LE(worst, kStdWideTolerance);
}

// Arguments log-uniform over [2^-10, 2^17] with a fixed seed.
std::vector<double> random_arguments(std::size_t count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> exponent(-10.0, 17.0);
  std::vector<double> xs(count);
  for (double& x : xs) x = std::exp2(exponent(rng));
  return xs;
}

// J_{n-1} + J_{n+1} = (2n/x) J_n, measured against the size of the terms. The values come from
// several methods (Hankel plus forward recurrence, Miller, and their junction at n ~ x), so a
// misplaced order or a mismatched normalisation at a junction breaks it (by O(1)). The residual
// is the values' own error relative to the envelope plus rounding: measured 5.1e-15.
constexpr double kRecurrenceTolerance = 1e-14;

TEST(BesselIdentities, ThreeTermRecurrence) {
  constexpr int kTop = 150;
  const auto xs = random_arguments(2000, 12345);
  const BesselTable table(kTop, xs);
  double worst = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) {
    const double x = xs[i];
    const double envelope = x > 1.0 ? std::sqrt(2.0 / (kPi * x)) : 0.0;
    for (int n = 1; n < kTop; ++n) {
      const double c = 2.0 * n / x;
      const double lhs = table.at(i, n - 1) + table.at(i, n + 1);
      const double rhs = c * table.at(i, n);
      const double size = std::max({std::abs(table.at(i, n - 1)), std::abs(table.at(i, n + 1)),
                                    std::abs(rhs), x > n ? envelope : 0.0});
      if (size < 1e-290) continue;  // values near underflow carry no relative precision
      worst = std::max(worst, std::abs(lhs - rhs) / size);
    }
  }
  std::cout << "[ measured ] recurrence residual: " << worst << "\n";
  EXPECT_LE(worst, kRecurrenceTolerance);
}

// J_0 + 2 sum_k J_2k = 1 and J_0^2 + 2 sum_k J_k^2 = 1, with orders well past x so that the
// omitted tail is below 1e-30. For x >= 25 nothing in the evaluation uses either sum, so both are
// independent checks there; for x < 25 the first is the Miller normalisation and the second is
// still independent. With orders up to ~x the sums see the rounding errors of the recurrences
// over ~x orders, which grow about linearly with the number of orders: measured |sum - 1| up to
// 1.6e-15 for x <= 100 and about 2.5e-17 x beyond (1.1e-13 at x = 4321, 1.3e-12 at x = 1e5, the
// even sum; the sum of squares is ten times closer).
constexpr double kSumRuleBase = 4e-15;
constexpr double kSumRulePerArgument = 5e-17;

TEST(BesselIdentities, SumRules) {
  for (const double x : {0.0, 0x1p-20, 0.001, 0.5, 3.0, 24.9, 25.0, 30.5, 100.25, 1000.0, 4321.125,
                         20000.5, 99999.5}) {
    const int top = static_cast<int>(x + 20.0 * std::cbrt(x) + 40.0);
    std::vector<double> j(top + 1);
    bessel_j_orders(top, x, j);
    double even = j[0];
    double squares = j[0] * j[0];
    for (int n = 1; n <= top; ++n) {
      if (n % 2 == 0) even += 2.0 * j[n];
      squares += 2.0 * j[n] * j[n];
    }
    const double tolerance = kSumRuleBase + kSumRulePerArgument * x;
    EXPECT_NEAR(even, 1.0, tolerance) << "x = " << x;
    EXPECT_NEAR(squares, 1.0, tolerance) << "x = " << x;
  }
}

// The symmetries are implemented as sign flips, so they hold exactly.
TEST(BesselIdentities, NegativeOrdersAndArguments) {
  const auto xs = random_arguments(200, 777);
  constexpr int kTop = 60;
  std::vector<double> plus(kTop + 1);
  std::vector<double> minus(kTop + 1);
  for (const double x : xs) {
    bessel_j_orders(kTop, x, plus);
    bessel_j_orders(kTop, -x, minus);
    for (int n = 0; n <= kTop; ++n) {
      EXPECT_EQ(minus[n], sign_of_order(n) * plus[n]) << "n = " << n << ", x = " << x;
      EXPECT_EQ(bessel_j(-n, x), sign_of_order(n) * bessel_j(n, x)) << n << " " << x;
      EXPECT_EQ(bessel_j(-n, -x), bessel_j(n, x)) << n << " " << x;
    }
  }
  std::vector<double> negated;
  for (const double x : xs) negated.push_back(-x);
  const BesselTable table(kTop, xs);
  const BesselTable mirror(kTop, negated);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    for (int n = -kTop; n <= kTop; ++n) {
      const double s = n < 0 ? sign_of_order(n) : 1.0;
      EXPECT_EQ(table.signed_order(i, n), s * table.at(i, std::abs(n)));
      EXPECT_EQ(mirror.signed_order(i, n), sign_of_order(n) * table.signed_order(i, n));
    }
  }
}

// The table evaluates arguments in vector groups with a shared start order, in a build that may
// contract a * b + c into fused multiply-adds (its AVX2 and AVX-512 versions); the single-argument
// routine uses each argument's own start order and plain scalar arithmetic. Both carry the errors
// above, so they differ by the two rounding histories: measured 2.4e-15 up to order 41 and 8.2e-15
// at order 300 (long forward recurrences up to x ~ n, the "transition" regime, where each alone
// is within 1.6e-14 of mpmath). The tolerance is that transition-regime error.
constexpr double kTableConsistencyTolerance = 1.6e-14;

TEST(BesselTable, AgreesWithSingleArgumentRoutine) {
  std::vector<double> xs = random_arguments(1500, 4242);
  for (int i = 0; i < 400; ++i) xs.push_back((i * 37 % 400) * 0.5);  // hot range, shuffled
  for (const double x : {0.0, -0.0, 1e-300, 0x1p-14, 0x1p-13, 24.999, 25.0, -25.0, 1.5e6, 1e12})
    xs.push_back(x);
  for (const int top : {0, 1, 10, 20, 41, 300}) {
    const BesselTable table(top, xs);
    EXPECT_EQ(table.max_order(), top);
    EXPECT_EQ(table.size(), xs.size());
    EXPECT_EQ(table.stride(), static_cast<std::size_t>(top) + 1);
    std::vector<double> row(top + 1);
    double worst = 0.0;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      bessel_j_orders(top, xs[i], row);
      for (int n = 0; n <= top; ++n) {
        ASSERT_EQ(table.data()[i * table.stride() + n], table.at(i, n));
        ASSERT_TRUE(std::isfinite(table.at(i, n)));
        if (std::abs(row[n]) < 1e-290 && std::abs(table.at(i, n)) < 1e-290) continue;
        worst = std::max(worst, bessel_error(table.at(i, n), row[n], n, xs[i]));
      }
    }
    std::cout << "[ measured ] table vs bessel_j_orders, max_order " << top << ": " << worst
              << "\n";
    EXPECT_LE(worst, kTableConsistencyTolerance) << "max_order " << top;
  }
}

TEST(BesselTable, DefaultAndEmpty) {
  const BesselTable none;
  EXPECT_EQ(none.size(), 0u);
  EXPECT_EQ(none.max_order(), 0);
  const BesselTable empty(12, std::vector<double>{});
  EXPECT_EQ(empty.size(), 0u);
  EXPECT_EQ(empty.max_order(), 12);
}

// The order-major layout holds the table's values, bit for bit, for every regime and both signs
// (the same kernels write both; only the addresses differ).
TEST(BesselTable, OrderMajorLayoutHoldsTheSameValues) {
  std::vector<double> xs = random_arguments(700, 99);
  for (int i = 0; i < 300; ++i) xs.push_back((i * 37 % 300) * 0.64);
  for (const double x : {0.0, -0.0, 1e-300, -0x1p-14, 24.999, -25.0, 1e12}) xs.push_back(x);
  for (const int top : {0, 10, 41, 300}) {
    const BesselTable table(top, xs);
    std::vector<double> order_major(static_cast<std::size_t>(top + 1) * xs.size(), std::nan(""));
    bessel_j_order_major(top, xs, order_major);
    for (std::size_t i = 0; i < xs.size(); ++i)
      for (int n = 0; n <= top; ++n)
        ASSERT_EQ(order_major[static_cast<std::size_t>(n) * xs.size() + i], table.at(i, n))
            << "n = " << n << ", x = " << xs[i] << ", max_order " << top;
  }
}

// Values far below the smallest double underflow to zero or a subnormal, never to NaN.
TEST(BesselUnderflow, TinyValuesAreFiniteAndOrdered) {
  for (const double x : {0x1p-10, 0.01, 0.3, 2.0}) {
    constexpr int kTop = 400;
    std::vector<double> j(kTop + 1);
    bessel_j_orders(kTop, x, j);
    for (int n = 1; n <= kTop; ++n) {
      ASSERT_TRUE(std::isfinite(j[n])) << n << " " << x;
      // x <= 2 lies below the first zero of every J_n (j_{0,1} = 2.40...), so J_n(x) >= 0, and
      // J_n(x) decreases in n from n = 1 on.
      EXPECT_GE(j[n], 0.0) << n << " " << x;
      if (n >= 2) EXPECT_LE(j[n], j[n - 1]) << n << " " << x;
    }
    EXPECT_EQ(j[kTop], 0.0) << x;  // J_400(2) ~ 1e-749
  }
  // The first order of a long range past which J_n(1) underflows: J_150(1) ~ 1e-302 is still a
  // normal double, J_200(1) ~ 1e-435 is not representable.
  std::vector<double> j(1001);
  bessel_j_orders(1000, 1.0, j);
  EXPECT_TRUE(kinerr::testing::RelativelyNear(j[150], std::cyl_bessel_j(150, 1.0), 1e-12));
  EXPECT_EQ(j[200], 0.0);
  EXPECT_EQ(j[1000], 0.0);
}

// The largest growth of the backward recurrence: the smallest argument it is used for (2^-13)
// and a long order range, where f grows by up to 2^44 per two orders and must be rescaled often.
// Reference: the power series (x/2)^n/n! (1 - (x/2)^2/(n+1)), exact to 1e-26 relative here,
// evaluated in long double so that it does not underflow.
TEST(BesselUnderflow, StrongGrowthOfTheBackwardRecurrence) {
  constexpr int kTop = 256;
  const std::vector<double> xs = {0x1p-13, 0x1.8p-13, 0x1p-12, 0x1p-13, 0x1p-11, 0x1p-13, 0x1p-13};
  const BesselTable table(kTop, xs);
  std::vector<double> row(kTop + 1);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    bessel_j_orders(kTop, xs[i], row);
    const long double half = 0.5L * xs[i];
    long double term = 1.0L;  // (x/2)^n / n!
    for (int n = 0; n <= kTop; ++n) {
      if (n > 0) term *= half / n;
      const double expected = static_cast<double>(term * (1.0L - half * half / (n + 1)));
      ASSERT_TRUE(std::isfinite(table.at(i, n)) && std::isfinite(row[n])) << n;
      if (expected < 1e-300) {  // subnormal or zero: no relative precision to check
        EXPECT_LE(table.at(i, n), 1e-300);
        EXPECT_LE(row[n], 1e-300);
        continue;
      }
      EXPECT_TRUE(kinerr::testing::RelativelyNear(table.at(i, n), expected,
                                                  kReferenceTolerance.at("small")))
          << "table, x = " << xs[i] << ", n = " << n;
      EXPECT_TRUE(
          kinerr::testing::RelativelyNear(row[n], expected, kReferenceTolerance.at("small")))
          << "bessel_j_orders, x = " << xs[i] << ", n = " << n;
    }
  }
}

TEST(BesselUnderflow, ExtremeArgumentsAndOrders) {
  for (const double x : {1e-300, 5e-324}) {
    EXPECT_EQ(bessel_j(0, x), 1.0);
    EXPECT_EQ(bessel_j(1, x), 0.5 * x);
    EXPECT_EQ(bessel_j(2, x), 0.125 * x * x);  // underflows to 0
  }
  EXPECT_EQ(bessel_j(0, 0.0), 1.0);
  EXPECT_EQ(bessel_j(7, 0.0), 0.0);
  EXPECT_EQ(bessel_j(INT_MAX, 1.0), 0.0);
  EXPECT_EQ(bessel_j(INT_MIN, 0.5), 0.0);
  EXPECT_EQ(bessel_j(1000, 100.0), 0.0);  // ~1e-1200
  // Huge arguments: J_0 and J_1 against the leading Hankel term, whose relative error at 1e15 is
  // about 1/(8x) ~ 1e-16 of the envelope; the arguments are beyond the own sin/cos reduction.
  for (const double x : {1e15, 0x1p60, 1e300}) {
    const double envelope = std::sqrt(2.0 / (kPi * x));
    EXPECT_NEAR(bessel_j(0, x), envelope * (std::cos(x) + std::sin(x)) / std::sqrt(2.0),
                1e-14 * envelope);
    EXPECT_NEAR(bessel_j(1, x), envelope * (std::sin(x) - std::cos(x)) / std::sqrt(2.0),
                1e-14 * envelope);
  }
}

TEST(BesselErrors, BadInputThrows) {
  std::vector<double> out(11);
  EXPECT_THROW(bessel_j_orders(-1, 1.0, out), kinerr::InvalidInput);
  EXPECT_THROW(bessel_j_orders(10, std::nan(""), out), kinerr::InvalidInput);
  EXPECT_THROW(bessel_j_orders(10, INFINITY, out), kinerr::InvalidInput);
  EXPECT_THROW(bessel_j_orders(10, -INFINITY, out), kinerr::InvalidInput);
  EXPECT_THROW(bessel_j_orders(11, 1.0, out), kinerr::InvalidInput);  // out too short
  EXPECT_THROW(bessel_j(3, std::nan("")), kinerr::InvalidInput);
  EXPECT_THROW(bessel_j(3, -INFINITY), kinerr::InvalidInput);
  const std::vector<double> args = {1.0, 2.0, std::nan(""), 3.0};
  EXPECT_THROW(BesselTable(5, args), kinerr::InvalidInput);
  EXPECT_THROW(BesselTable(-2, std::vector<double>{1.0}), kinerr::InvalidInput);
  std::vector<double> order_major(6 * args.size());
  EXPECT_THROW(bessel_j_order_major(5, args, order_major), kinerr::InvalidInput);  // the NaN
  const std::vector<double> good = {1.0, 2.0, 3.0};
  EXPECT_THROW(bessel_j_order_major(-1, good, order_major), kinerr::InvalidInput);
  std::vector<double> short_out(6 * good.size() - 1);
  try {
    bessel_j_order_major(5, good, short_out);
    ADD_FAILURE() << "an output one value short was accepted";
  } catch (const kinerr::InvalidInput& e) {
    EXPECT_EQ(e.field(), "out");
  }
  try {
    bessel_j_orders(-1, 1.0, out);
  } catch (const kinerr::InvalidInput& e) {
    EXPECT_EQ(e.field(), "max_order");
  }
}

}  // namespace
