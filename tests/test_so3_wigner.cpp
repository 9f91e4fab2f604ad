// Wigner D-matrices (include/kinerr/so3/wigner.hpp) against independent references: the explicit
// Wigner sum at 110 digits (scripts/generate_wigner_reference.py -> tests/data/
// wigner_d_reference.csv, l <= 128), the group laws D(R1 R2) = D(R1) D(R2) and D(R^-1) = D(R)^H,
// the small-d symmetries, and the closed forms at l = 1.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/so3/wigner.hpp"
#include "test_support.hpp"

namespace {

using kinerr::WignerDelta;

constexpr double eps = 2.220446049250313e-16;
// d^l_{mn}(beta) vs the 110-digit reference, absolute (|d| <= 1; entries of a unitary matrix):
// the recursion for Delta^l takes l steps of relative rounding ~eps each and the sum over k in
// W2 adds 2l+1 products, so ~l eps = 3e-14 at l = 128 bounds it; rounding adds at random, so
// ~sqrt(l) eps = 2.5e-15 is the typical scale; measured 1.6e-15 (docs/accuracy.md). Tolerance
// 1e-14.
constexpr double kReferenceTol = 1e-14;
// Homomorphism and unitarity at degree l: a product of (2l+1)-matrices of unit-norm rows
// accumulates ~sqrt(2l+1) l eps per entry in the Frobenius norm relative to sqrt(2l+1);
// 1e-13 covers l <= 128 with the factor ~3 the reference test shows.
constexpr double kGroupLawTol = 1e-13;
// Symmetries hold entry by entry up to rounding of the two entries compared.
constexpr double kSymmetryTol = 1e-13;

Eigen::Matrix3d random_rotation(kinerr::Rng& rng) {
  Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
  return q.normalized().toRotationMatrix();
}

TEST(So3Wigner, SmallDMatchesHighPrecisionReference) {
  const std::string path = std::string(KINERR_TEST_DATA_DIR) + "/wigner_d_reference.csv";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  const WignerDelta tables(128);
  std::string line;
  std::getline(in, line);
  int rows = 0;
  double worst = 0.0;
  int cached_l = -1;
  double cached_beta = -1.0;
  Eigen::MatrixXd d;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string cell[5];
    for (auto& c : cell) std::getline(fields, c, ',');
    const int l = std::stoi(cell[0]), m = std::stoi(cell[1]), n = std::stoi(cell[2]);
    const double beta = std::stod(cell[3]), expected = std::stod(cell[4]);
    if (l != cached_l || beta != cached_beta) {
      d = tables.small_d(l, beta);
      cached_l = l;
      cached_beta = beta;
    }
    const double error = std::abs(d(m + l, n + l) - expected);
    worst = std::max(worst, error);
    EXPECT_LE(error, kReferenceTol) << "l=" << l << " m=" << m << " n=" << n << " beta=" << beta;
    ++rows;
  }
  EXPECT_GT(rows, 1000);
  std::cout << "max |d - reference| over " << rows << " values: " << worst << "\n";
}

TEST(So3Wigner, HomomorphismAndUnitarity) {
  const WignerDelta tables(128);
  kinerr::Rng rng(1401);
  for (int l : {0, 1, 2, 5, 17, 64, 128}) {
    for (int trial = 0; trial < (l > 64 ? 1 : 3); ++trial) {
      const Eigen::Matrix3d r1 = random_rotation(rng), r2 = random_rotation(rng);
      const Eigen::MatrixXcd d1 = tables.wigner_D(l, r1), d2 = tables.wigner_D(l, r2);
      const Eigen::MatrixXcd d12 = tables.wigner_D(l, Eigen::Matrix3d(r1 * r2));
      EXPECT_TRUE(kinerr::testing::MatricesNear(d1 * d2, d12, kGroupLawTol)) << "l=" << l;
      const Eigen::MatrixXcd inv = tables.wigner_D(l, Eigen::Matrix3d(r1.transpose()));
      EXPECT_TRUE(kinerr::testing::MatricesNear(inv, d1.adjoint(), kGroupLawTol)) << "l=" << l;
      const Eigen::MatrixXcd id = Eigen::MatrixXcd::Identity(2 * l + 1, 2 * l + 1);
      EXPECT_TRUE(kinerr::testing::MatricesNear(d1 * d1.adjoint(), id, kGroupLawTol)) << "l=" << l;
    }
  }
}

TEST(So3Wigner, SmallDSymmetries) {
  const WignerDelta tables(100);
  for (int l : {1, 4, 33, 100}) {
    for (double beta : {0.3, 1.2, 2.9}) {
      const Eigen::MatrixXd d = tables.small_d(l, beta);
      const Eigen::MatrixXd dminus = tables.small_d(l, -beta);
      const Eigen::MatrixXd dpi = tables.small_d(l, std::numbers::pi - beta);
      for (int m = -l; m <= l; ++m)
        for (int n = -l; n <= l; ++n) {
          const double v = d(m + l, n + l);
          const double sign_mn = ((m - n) % 2 != 0) ? -1.0 : 1.0;
          const double sign_lm = ((l + m) % 2 != 0) ? -1.0 : 1.0;
          EXPECT_NEAR(v, sign_mn * d(n + l, m + l), kSymmetryTol);  // d_mn = (-1)^(m-n) d_nm
          EXPECT_NEAR(v, d(-n + l, -m + l), kSymmetryTol);          // d_mn = d_{-n,-m}
          EXPECT_NEAR(v, dminus(n + l, m + l), kSymmetryTol);       // d(-b) = d(b)^T
          // d_mn(pi - b) = (-1)^(l+m) d_{m,-n}(b)
          EXPECT_NEAR(dpi(m + l, n + l), sign_lm * d(m + l, -n + l), kSymmetryTol);
        }
    }
  }
}

TEST(So3Wigner, DegreeOneAndZRotationsInClosedForm) {
  const WignerDelta tables(3);
  const double beta = 0.7;
  const Eigen::MatrixXd d1 = tables.small_d(1, beta);
  const double c = std::cos(beta), s = std::sin(beta);
  Eigen::Matrix3d expected;  // rows/cols m, n = -1, 0, 1
  expected << (1 + c) / 2, s / std::sqrt(2.0), (1 - c) / 2, -s / std::sqrt(2.0), c,
      s / std::sqrt(2.0), (1 - c) / 2, -s / std::sqrt(2.0), (1 + c) / 2;
  EXPECT_TRUE(kinerr::testing::MatricesNear(d1, expected, 4 * eps));
  // D^l(R_z(t)) = diag(exp(-i m t)).
  const double t = 1.1;
  const Eigen::MatrixXcd dz =
      tables.wigner_D(3, Eigen::Matrix3d(Eigen::AngleAxisd(t, Eigen::Vector3d::UnitZ())));
  Eigen::MatrixXcd diag = Eigen::MatrixXcd::Zero(7, 7);
  for (int m = -3; m <= 3; ++m) diag(m + 3, m + 3) = std::polar(1.0, -m * t);
  EXPECT_TRUE(kinerr::testing::MatricesNear(dz, diag, 8 * eps));
}

TEST(So3Wigner, EulerAnglesRoundTripIncludingPoles) {
  kinerr::Rng rng(77);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d r = random_rotation(rng);
    const Eigen::Matrix3d back = kinerr::rotation_from_zyz(kinerr::zyz_from_rotation(r));
    EXPECT_LE((back - r).norm(), 16 * eps);
  }
  for (double beta : {0.0, std::numbers::pi}) {
    const Eigen::Matrix3d r = kinerr::rotation_from_zyz({0.4, beta, -1.3});
    const Eigen::Matrix3d back = kinerr::rotation_from_zyz(kinerr::zyz_from_rotation(r));
    EXPECT_LE((back - r).norm(), 16 * eps);
  }
}

TEST(So3Wigner, RejectsBadDegrees) {
  EXPECT_THROW(WignerDelta(-1), kinerr::InvalidInput);
  EXPECT_THROW(WignerDelta(1025), kinerr::InvalidInput);
  const WignerDelta tables(4);
  EXPECT_THROW(tables.small_d(5, 0.1), kinerr::InvalidInput);
}

}  // namespace
