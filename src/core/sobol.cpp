#include "kinerr/core/sobol.hpp"

#include <bit>
#include <string>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"

namespace kinerr {

namespace {

// new-joe-kuo-6.21201, dimensions 2..21: d, s, a, m_1..m_s.
const SobolSequence::Entry kTable[] = {
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
    {5, 4, {1, 1, 5, 5, 5}},
    {5, 7, {1, 1, 7, 11, 19}},
    {5, 11, {1, 1, 5, 1, 1}},
    {5, 13, {1, 1, 1, 3, 11}},
    {5, 14, {1, 3, 5, 5, 31}},
    {6, 1, {1, 3, 3, 9, 7, 49}},
    {6, 13, {1, 1, 1, 15, 21, 21}},
    {6, 16, {1, 3, 1, 13, 27, 49}},
    {6, 19, {1, 1, 1, 15, 7, 5}},
    {6, 22, {1, 3, 1, 15, 13, 25}},
    {6, 25, {1, 1, 5, 5, 19, 61}},
    {7, 1, {1, 3, 7, 11, 23, 15, 103}},
    {7, 4, {1, 3, 7, 13, 13, 15, 69}},
};

constexpr int B = SobolSequence::kBits;

/// Direction integers v_k = m_k 2^(B - k), k = 1..B, by Bratley & Fox's recurrence
/// m_k = 2 a_1 m_{k-1} ^ 4 a_2 m_{k-2} ^ ... ^ 2^s m_{k-s} ^ m_{k-s}.
std::array<std::uint64_t, B> directions(int d) {
  std::array<std::uint64_t, B> v{};
  if (d == 1) {
    for (int k = 1; k <= B; ++k) v[k - 1] = std::uint64_t{1} << (B - k);
    return v;
  }
  const SobolSequence::Entry& e = SobolSequence::entry(d);
  std::array<std::uint64_t, B + 1> m{};
  for (int k = 1; k <= e.s; ++k) m[k] = e.m[k - 1];
  for (int k = e.s + 1; k <= B; ++k) {
    std::uint64_t mk = m[k - e.s] ^ (m[k - e.s] << e.s);
    for (int j = 1; j < e.s; ++j)
      if ((e.a >> (e.s - 1 - j)) & 1U) mk ^= m[k - j] << j;
    m[k] = mk;
  }
  for (int k = 1; k <= B; ++k) v[k - 1] = m[k] << (B - k);
  return v;
}

}  // namespace

const SobolSequence::Entry& SobolSequence::entry(int d) {
  if (d < 2 || d > kMaxDimension)
    throw InvalidInput("sobol.dimension",
                       "table holds dimensions 2.." + std::to_string(kMaxDimension));
  return kTable[d - 2];
}

SobolSequence::SobolSequence(int dimension, std::uint64_t seed, std::uint64_t replicate,
                             bool scrambled)
    : dimension_(dimension) {
  if (dimension < 1 || dimension > kMaxDimension)
    throw InvalidInput("sobol.dimension", "must lie in [1, " + std::to_string(kMaxDimension) +
                                              "], got " + std::to_string(dimension));
  Rng rng = Rng::stream(seed ^ 0x5AB01DC0FFEEULL, replicate);
  const std::uint64_t mask = (std::uint64_t{1} << B) - 1;
  for (int d = 1; d <= dimension; ++d) {
    std::array<std::uint64_t, B> v = directions(d);
    if (scrambled) {
      // Row i (bit B-1-i of the output, most significant first) of a lower-triangular matrix
      // with unit diagonal: output bit i depends on input bits 0..i (most significant first).
      std::array<std::uint64_t, B> rows{};
      for (int i = 0; i < B; ++i) {
        const std::uint64_t above = i == 0 ? 0 : (rng.next_u64() & mask) >> (B - i) << (B - i);
        rows[i] = above | (std::uint64_t{1} << (B - 1 - i));
      }
      for (auto& vk : v) {
        std::uint64_t out = 0;
        for (int i = 0; i < B; ++i)
          out |= static_cast<std::uint64_t>(std::popcount(rows[i] & vk) & 1) << (B - 1 - i);
        vk = out;
      }
      shift_.push_back(rng.next_u64() & mask);
    } else {
      shift_.push_back(0);
    }
    directions_.push_back(v);
  }
}

void SobolSequence::point_bits(std::uint64_t index, std::uint64_t* out) const {
  const std::uint64_t gray = index ^ (index >> 1);
  for (int d = 0; d < dimension_; ++d) {
    std::uint64_t x = shift_[d];
    for (int k = 0; k < B && (gray >> k); ++k)
      if ((gray >> k) & 1U) x ^= directions_[d][k];
    out[d] = x;
  }
}

void SobolSequence::point(std::uint64_t index, double* out) const {
  std::uint64_t bits[kMaxDimension];
  point_bits(index, bits);
  for (int d = 0; d < dimension_; ++d) out[d] = (static_cast<double>(bits[d]) + 0.5) * 0x1.0p-52;
}

void SobolSequence::next_bits(std::uint64_t index, std::uint64_t* bits) const {
  // gray(i + 1) = gray(i) ^ 2^c, c = number of trailing ones of i.
  const int c = std::countr_one(index);
  for (int d = 0; d < dimension_; ++d) bits[d] ^= directions_[d][c];
}

}  // namespace kinerr
