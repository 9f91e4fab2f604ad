#pragma once
// Shared test helpers: one named relative-error metric, predicates that print both operands and
// the difference, and the tolerances' justifications next to their values.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>
#include <vector>

namespace kinerr::testing {

/// The project's relative-error metric: ||a - b||_2 / max(||b||_2, tiny), b the reference
/// (FINUFFT's relerrtwonorm).
template <typename Derived1, typename Derived2>
double relative_l2_error(const Eigen::MatrixBase<Derived1>& a,
                         const Eigen::MatrixBase<Derived2>& b) {
  const double denom = std::max(b.norm(), 1e-300);
  return (a - b).norm() / denom;
}

inline double relative_l2_error(const std::vector<double>& a, const std::vector<double>& b) {
  Eigen::Map<const Eigen::VectorXd> va(a.data(), static_cast<Eigen::Index>(a.size()));
  Eigen::Map<const Eigen::VectorXd> vb(b.data(), static_cast<Eigen::Index>(b.size()));
  return relative_l2_error(va, vb);
}

/// Passes if relative_l2_error(actual, expected) <= tolerance; prints both and the difference.
template <typename Derived1, typename Derived2>
::testing::AssertionResult MatricesNear(const Eigen::MatrixBase<Derived1>& actual,
                                        const Eigen::MatrixBase<Derived2>& expected,
                                        double tolerance) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols())
    return ::testing::AssertionFailure()
           << "shapes differ: " << actual.rows() << "x" << actual.cols() << " vs "
           << expected.rows() << "x" << expected.cols();
  const double error = relative_l2_error(actual, expected);
  if (error <= tolerance) return ::testing::AssertionSuccess();
  Eigen::IOFormat fmt(6, 0, ", ", "\n", "[", "]");
  std::ostringstream out;
  out << "relative l2 error " << error << " > tolerance " << tolerance << "\nactual:\n"
      << actual.format(fmt) << "\nexpected:\n"
      << expected.format(fmt) << "\ndifference:\n"
      << (actual - expected).format(fmt);
  return ::testing::AssertionFailure() << out.str();
}

/// |actual - expected| <= tolerance * max(|expected|, floor); prints both and the difference.
inline ::testing::AssertionResult RelativelyNear(double actual, double expected, double tolerance,
                                                 double floor = 0.0) {
  const double scale = std::max(std::abs(expected), floor);
  const double diff = std::abs(actual - expected);
  if (diff <= tolerance * scale) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out.precision(17);
  out << "actual " << actual << " vs expected " << expected << ": difference " << diff << " > "
      << tolerance << " * " << scale;
  return ::testing::AssertionFailure() << out.str();
}

/// Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_n: a reference written
/// for the tests, independent of the library's gauss_legendre_rule.
inline void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<std::size_t>(n), 0.0);
  w.assign(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    double t = std::cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5)), dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (t * p1 - p0) / (t * t - 1.0);
      const double step = p1 / dp;
      t -= step;
      if (std::abs(step) < 1e-16) break;
    }
    x[static_cast<std::size_t>(i)] = t;
    w[static_cast<std::size_t>(i)] = 2.0 / ((1.0 - t * t) * dp * dp);
  }
}

}  // namespace kinerr::testing
