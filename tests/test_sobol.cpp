// Scrambled Sobol' points: the typed-in Joe & Kuo table (primitive polynomials, odd m_k < 2^k),
// the published first points, the digital-net stratification of the plain and the scrambled
// sequence, and randomised-QMC error bars on a smooth integral with a known value.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "kinerr/core/sobol.hpp"

namespace kinerr {
namespace {

// x^k mod p over GF(2), p of degree s given by its full bit pattern.
std::uint64_t mulmod(std::uint64_t a, std::uint64_t b, std::uint64_t p, int s) {
  std::uint64_t r = 0;
  for (; b; b >>= 1) {
    if (b & 1) r ^= a;
    a <<= 1;
    if (a >> s & 1) a ^= p;
  }
  return r;
}
std::uint64_t x_power(std::uint64_t k, std::uint64_t p, int s) {
  std::uint64_t result = 1, base = 2 % p;
  if (s == 1) base = 1;  // x = 1 mod (x + 1)
  for (; k; k >>= 1) {
    if (k & 1) result = mulmod(result, base, p, s);
    base = mulmod(base, base, p, s);
  }
  return result;
}

TEST(Sobol, TableHoldsPrimitivePolynomialsAndValidInitialNumbers) {
  for (int d = 2; d <= SobolSequence::kMaxDimension; ++d) {
    const auto& e = SobolSequence::entry(d);
    const std::uint64_t p = (std::uint64_t{1} << e.s) | (std::uint64_t{e.a} << 1) | 1;
    const std::uint64_t order = (std::uint64_t{1} << e.s) - 1;
    EXPECT_EQ(x_power(order, p, e.s), 1u) << "d " << d;
    for (std::uint64_t q = 2; q <= order; ++q) {  // every prime factor q of the order
      bool prime = true;
      for (std::uint64_t f = 2; f * f <= q; ++f) prime = prime && q % f;
      if (prime && order % q == 0 && order != q)
        EXPECT_NE(x_power(order / q, p, e.s), 1u) << "d " << d << " not primitive";
    }
    for (int k = 1; k <= e.s; ++k) {
      EXPECT_EQ(e.m[k - 1] % 2, 1u) << "d " << d;
      EXPECT_LT(e.m[k - 1], 1u << k) << "d " << d;
    }
  }
  // Distinct polynomials per degree.
  for (int d = 2; d <= SobolSequence::kMaxDimension; ++d)
    for (int d2 = d + 1; d2 <= SobolSequence::kMaxDimension; ++d2)
      EXPECT_FALSE(SobolSequence::entry(d).s == SobolSequence::entry(d2).s &&
                   SobolSequence::entry(d).a == SobolSequence::entry(d2).a);
}

TEST(Sobol, FirstPointsAreThePublishedOnes) {
  // Joe & Kuo's reference program (Gray-code order), dimensions 1 and 2.
  const double expected[8][2] = {{0, 0},         {0.5, 0.5},     {0.75, 0.25},   {0.25, 0.75},
                                 {0.375, 0.375}, {0.875, 0.875}, {0.625, 0.125}, {0.125, 0.625}};
  const SobolSequence seq(2, 0, 0, false);
  std::uint64_t bits[2];
  for (std::uint64_t i = 0; i < 8; ++i) {
    seq.point_bits(i, bits);
    EXPECT_EQ(std::ldexp(static_cast<double>(bits[0]), -52), expected[i][0]) << i;
    EXPECT_EQ(std::ldexp(static_cast<double>(bits[1]), -52), expected[i][1]) << i;
  }
}

// Every elementary interval [k 2^-a, (k+1) 2^-a) x [l 2^-b, (l+1) 2^-b), a + b = m, holds
// exactly one of the first 2^m points of dimensions (d1, d2): the (0, m, 2)-net property of the
// first two dimensions, preserved by the linear scramble and the digital shift.
void expect_net(const SobolSequence& seq, int d1, int d2, int m, std::uint64_t start) {
  const std::uint64_t n = std::uint64_t{1} << m;
  std::vector<std::uint64_t> bits(seq.dimension());
  for (int a = 0; a <= m; ++a) {
    std::vector<int> count(n, 0);
    seq.point_bits(start, bits.data());
    for (std::uint64_t i = 0; i < n; ++i) {
      if (i) seq.next_bits(start + i - 1, bits.data());
      const std::uint64_t cx = bits[d1] >> (52 - a), cy = a == m ? 0 : bits[d2] >> (52 - (m - a));
      ++count[(cx << (m - a)) | cy];
    }
    for (std::uint64_t c = 0; c < n; ++c) ASSERT_EQ(count[c], 1) << "a " << a << " cell " << c;
  }
}

TEST(Sobol, PlainAndScrambledAreNets) {
  expect_net(SobolSequence(3, 0, 0, false), 0, 1, 10, 0);
  expect_net(SobolSequence(3, 77, 3, true), 0, 1, 10, 0);
  // Blocks of 2^m points starting at a multiple of 2^m are nets too (what the sampler's blocks
  // rely on), and so is every single coordinate.
  expect_net(SobolSequence(3, 77, 3, true), 0, 1, 8, 256 * 5);
  const SobolSequence s(SobolSequence::kMaxDimension, 9, 1, true);
  for (int d = 0; d < s.dimension(); ++d) expect_net(s, d, d, 0, 0);
  std::vector<std::uint64_t> bits(s.dimension());
  for (int d = 0; d < s.dimension(); ++d) {
    std::vector<int> count(1024, 0);
    for (std::uint64_t i = 0; i < 1024; ++i) {
      s.point_bits(i, bits.data());
      ++count[bits[d] >> 42];
    }
    for (int c : count) ASSERT_EQ(c, 1) << "dimension " << d;
  }
}

TEST(Sobol, ReplicatesGiveUnbiasedEstimatesWithSmallErrorBars) {
  // f(u) = prod_d (1 + (u_d - 1/2) c_d) ... with a smooth nonlinear factor:
  // int_0^1 (pi/2) sin(pi u) du = 1 per coordinate, so the integral is 1.
  const int dim = 6;
  const int reps = 16;
  const std::uint64_t n = 4096;
  std::vector<double> estimates;
  std::vector<double> u(dim);
  for (int r = 0; r < reps; ++r) {
    const SobolSequence seq(dim, 12345, static_cast<std::uint64_t>(r));
    double sum = 0.0;
    for (std::uint64_t i = 0; i < n; ++i) {
      seq.point(i, u.data());
      double f = 1.0;
      for (double x : u) f *= 0.5 * std::numbers::pi * std::sin(std::numbers::pi * x);
      sum += f;
    }
    estimates.push_back(sum / static_cast<double>(n));
  }
  double mean = 0.0, var = 0.0;
  for (double e : estimates) mean += e / reps;
  for (double e : estimates) var += (e - mean) * (e - mean) / (reps - 1);
  const double se = std::sqrt(var / reps);
  EXPECT_NEAR(mean, 1.0, 4.0 * se);  // a t_15 quantile at 1e-3 is 4.07
  // Plain MC at the same 65536 points: sd of f is sqrt((pi^2/8)^6 - 1) = 2.2, SE 8.6e-3.
  EXPECT_LT(se, 1e-3);
}

TEST(Sobol, RefusesUnsupportedDimensions) {
  EXPECT_THROW(SobolSequence(0, 1, 0), std::invalid_argument);
  EXPECT_THROW(SobolSequence(SobolSequence::kMaxDimension + 1, 1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace kinerr
