#pragma once
// Scrambled Sobol' points for randomised quasi-Monte Carlo (docs/conventions.md, "SE(3) Monte
// Carlo"). Direction numbers: Joe & Kuo (2008), "Constructing Sobol sequences with better
// two-dimensional projections", SIAM J. Sci. Comput. 30(5), file new-joe-kuo-6.21201, typed in
// for dimensions 2..21 (dimension 1 is van der Corput). Each replicate applies Matousek's random
// linear matrix scramble (a random lower-triangular binary matrix with unit diagonal per
// dimension) and a random digital shift, both drawn from Rng::stream(seed, replicate), so
// replicates are independent and each is a digital net with the same stratification.
#include <array>
#include <cstdint>
#include <vector>

namespace kinerr {

class SobolSequence {
 public:
  static constexpr int kMaxDimension = 21;
  static constexpr int kBits = 52;  ///< digits per coordinate (double mantissa)

  /// @throws InvalidInput ("sobol.dimension") unless 1 <= dimension <= kMaxDimension.
  /// scrambled = false gives the plain sequence (point 0 at the origin), for tests.
  SobolSequence(int dimension, std::uint64_t seed, std::uint64_t replicate, bool scrambled = true);

  int dimension() const { return dimension_; }
  /// The coordinates of point `index` as 52-bit integers (the point is (x + 1/2) 2^-52).
  void point_bits(std::uint64_t index, std::uint64_t* out) const;
  /// Coordinates in (0, 1): (x + 1/2) 2^-52, never 0 or 1.
  void point(std::uint64_t index, double* out) const;
  /// Advances bits from point index to index + 1 (Gray-code order: one XOR per coordinate).
  void next_bits(std::uint64_t index, std::uint64_t* bits) const;

  /// Primitive polynomial (degree s, interior coefficients a) and initial m_1..m_s of dimension
  /// d >= 2, as typed from Joe & Kuo; exposed for the tests that check them.
  struct Entry {
    int s;
    unsigned a;
    std::array<unsigned, 7> m;
  };
  static const Entry& entry(int d);

 private:
  int dimension_;
  std::vector<std::array<std::uint64_t, kBits>> directions_;  // per dimension, v_1..v_52
  std::vector<std::uint64_t> shift_;
};

}  // namespace kinerr
