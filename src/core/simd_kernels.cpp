#include "core/simd_kernels.hpp"

#include <algorithm>
#include <cstring>

// Function multi-versioning needs GNU ifuncs (x86-64 Linux with glibc); elsewhere one baseline
// version is built.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && \
    !defined(KINERR_NO_MULTIVERSIONING)
#define KINERR_MULTIVERSION \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define KINERR_MULTIVERSION
#endif

// The 32-byte vector helpers below are internal and inlined, so the ABI note GCC gives for
// passing them without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace kinerr::detail {

namespace {

using v4d = double __attribute__((vector_size(32)));

// An unaligned 4-wide load as an expression. A function returning v4d would be a call with an
// AVX-sized return value in the baseline version, which clang rejects (GCC only warns).
#define KINERR_LOAD4(p)                              \
  __extension__({                                    \
    v4d loaded_;                                     \
    __builtin_memcpy(&loaded_, (p), sizeof loaded_); \
    loaded_;                                         \
  })

inline void store(double* p, const v4d& v) { std::memcpy(p, &v, sizeof v); }

inline double lane_sum(const v4d& v) { return (v[0] + v[1]) + (v[2] + v[3]); }

}  // namespace

KINERR_MULTIVERSION
void dot2_rows_radii(const double* rows, std::size_t radius_stride, std::size_t radii,
                     const double* a, const double* b, std::size_t row_count, std::size_t count,
                     double* out_a, double* out_b) {
  // Four radii per pass: each coefficient vector is loaded once for four table rows, so the
  // coefficients' traffic is a quarter of the table's instead of twice it. A last pass with
  // fewer radii repeats its last one and drops the copies, so every radius is summed alike.
  for (std::size_t j = 0; j < radii; j += 4) {
    const std::size_t here = std::min<std::size_t>(4, radii - j);
    const double* r[4];
    for (std::size_t q = 0; q < 4; ++q) r[q] = rows + (j + std::min(q, here - 1)) * radius_stride;
    for (std::size_t n = 0; n < row_count; ++n) {
      const std::size_t base = n * count;
      v4d sa0{}, sa1{}, sa2{}, sa3{}, sb0{}, sb1{}, sb2{}, sb3{};
      std::size_t k = 0;
      for (; k + 4 <= count; k += 4) {
        const v4d va = KINERR_LOAD4(a + base + k), vb = KINERR_LOAD4(b + base + k);
        const v4d t0 = KINERR_LOAD4(r[0] + base + k), t1 = KINERR_LOAD4(r[1] + base + k),
                  t2 = KINERR_LOAD4(r[2] + base + k), t3 = KINERR_LOAD4(r[3] + base + k);
        sa0 += t0 * va;
        sb0 += t0 * vb;
        sa1 += t1 * va;
        sb1 += t1 * vb;
        sa2 += t2 * va;
        sb2 += t2 * vb;
        sa3 += t3 * va;
        sb3 += t3 * vb;
      }
      double sums[8] = {lane_sum(sa0), lane_sum(sb0), lane_sum(sa1), lane_sum(sb1),
                        lane_sum(sa2), lane_sum(sb2), lane_sum(sa3), lane_sum(sb3)};
      for (; k < count; ++k)
        for (std::size_t q = 0; q < 4; ++q) {
          sums[2 * q] += r[q][base + k] * a[base + k];
          sums[2 * q + 1] += r[q][base + k] * b[base + k];
        }
      for (std::size_t q = 0; q < here; ++q) {
        out_a[(j + q) * row_count + n] = sums[2 * q];
        out_b[(j + q) * row_count + n] = sums[2 * q + 1];
      }
    }
  }
}

KINERR_MULTIVERSION
void combine_rows(const double* coefficients, std::size_t terms, const double* basis,
                  std::size_t stride, std::size_t count, double* out) {
  // 32 outputs at a time in eight registers (eight independent chains), one broadcast
  // coefficient per basis row.
  std::size_t l = 0;
  for (; l + 32 <= count; l += 32) {
    v4d o[8] = {};
    for (std::size_t c = 0; c < terms; ++c) {
      const double* row = basis + c * stride + l;
      const v4d w = v4d{} + coefficients[c];
      for (int q = 0; q < 8; ++q) o[q] += w * KINERR_LOAD4(row + 4 * q);
    }
    for (int q = 0; q < 8; ++q) store(out + l + 4 * q, o[q]);
  }
  for (; l + 4 <= count; l += 4) {
    v4d o{};
    for (std::size_t c = 0; c < terms; ++c)
      o += (v4d{} + coefficients[c]) * KINERR_LOAD4(basis + c * stride + l);
    store(out + l, o);
  }
  for (; l < count; ++l) {
    double o = 0.0;
    for (std::size_t c = 0; c < terms; ++c) o += coefficients[c] * basis[c * stride + l];
    out[l] = o;
  }
}

// The complex scalings below are plain loops over real and imaginary parts: the vectoriser turns
// them into the interleaving shuffles of each instruction set (and std::complex's product, which
// checks for NaN/Inf recovery, is avoided).
KINERR_MULTIVERSION
void scale_complex(double* data, std::size_t count, double factor_re, double factor_im) {
  for (std::size_t i = 0; i < count; ++i) {
    const double re = data[2 * i], im = data[2 * i + 1];
    data[2 * i] = re * factor_re - im * factor_im;
    data[2 * i + 1] = re * factor_im + im * factor_re;
  }
}

KINERR_MULTIVERSION
void scale_complex_split(const double* in, std::size_t count, double factor_re, double factor_im,
                         double* out_re, double* out_im) {
  for (std::size_t i = 0; i < count; ++i) {
    const double re = in[2 * i], im = in[2 * i + 1];
    out_re[i] = re * factor_re - im * factor_im;
    out_im[i] = re * factor_im + im * factor_re;
  }
}

KINERR_MULTIVERSION
void scale_complex_join(const double* in_re, const double* in_im, std::size_t count,
                        double factor_re, double factor_im, double* out) {
  for (std::size_t i = 0; i < count; ++i) {
    out[2 * i] = in_re[i] * factor_re - in_im[i] * factor_im;
    out[2 * i + 1] = in_re[i] * factor_im + in_im[i] * factor_re;
  }
}

KINERR_MULTIVERSION
void mirror_complex(const double* in, std::size_t count, double sign, double* out) {
  for (std::size_t i = 0; i < count; ++i) {
    out[2 * i] = sign * in[2 * i];
    out[2 * i + 1] = -sign * in[2 * i + 1];
  }
}

KINERR_MULTIVERSION
bool is_mirror_complex(const double* in, std::size_t count, double sign, const double* other) {
  // No early exit: the comparison of a whole column vectorises, and columns are short.
  bool equal = true;
  for (std::size_t i = 0; i < count; ++i)
    equal &= (other[2 * i] == sign * in[2 * i]) & (other[2 * i + 1] == -sign * in[2 * i + 1]);
  return equal;
}

KINERR_MULTIVERSION
void write_symmetric_images(const double* partial, std::size_t stride, std::size_t reps,
                            std::size_t count, std::size_t q, double* values) {
  const double* cos_even = partial;
  const double* cos_odd = partial + stride;
  const double* sin_even = partial + 2 * stride;
  const double* sin_odd = partial + 3 * stride;
  // phi_i for i < reps, then its images: -phi_i at L - q - i (mod L), phi_i + pi at L/2 + i and
  // pi - phi_i at L/2 - q - i. The reversed images are written first: where two coincide (q = 0:
  // i = 0 and i = L/4) the exact image (identity or half turn) wins.
  const std::size_t half = count / 2;
  double* mirror_out = values + (count - q);  // -phi_i at mirror_out[-i] (i + q > 0)
  double* turned_out = values + (half - q);   // pi - phi_i at turned_out[-i]
  for (std::size_t i = q == 0 ? 1 : 0; i < reps; ++i)
    mirror_out[-static_cast<std::ptrdiff_t>(i)] =
        (cos_even[i] + cos_odd[i]) - (sin_even[i] + sin_odd[i]);
  for (std::size_t i = 0; i < reps; ++i)
    turned_out[-static_cast<std::ptrdiff_t>(i)] =
        (cos_even[i] - cos_odd[i]) - (sin_even[i] - sin_odd[i]);
  for (std::size_t i = 0; i < reps; ++i)
    values[half + i] = (cos_even[i] - cos_odd[i]) + (sin_even[i] - sin_odd[i]);
  for (std::size_t i = 0; i < reps; ++i)
    values[i] = (cos_even[i] + cos_odd[i]) + (sin_even[i] + sin_odd[i]);
}

KINERR_MULTIVERSION
void banded_toeplitz(const double* re, const double* im, const std::vector<char>& live, int lo,
                     int hi, int width, const double* bessel, std::size_t stride, int band,
                     std::size_t nodes, int first, int last, double* out_re, double* out_im) {
  constexpr int kOutputs = 4;
  // J column of order j at jcol[j + offset], a column of zeros outside the band.
  const std::vector<double> zeros(nodes, 0.0);
  const int offset = width + kOutputs;
  std::vector<const double*> jcol(static_cast<std::size_t>(2 * offset + 1), zeros.data());
  for (int j = -width; j <= width; ++j)
    jcol[static_cast<std::size_t>(j + offset)] =
        bessel + static_cast<std::size_t>(j + 2 * band) * stride;
  auto column = [&](int c, int c_out) {
    return jcol[static_cast<std::size_t>(c - c_out + offset)];
  };
  std::vector<int> active;
  for (int c = lo; c <= hi; ++c)
    if (live[static_cast<std::size_t>(c)]) active.push_back(c);
  for (int c_next = first; c_next <= last; c_next += kOutputs) {
    // A last group of fewer than four outputs moves back to end at `last`: it recomputes a few
    // outputs of the group before, bit for bit (the sums only gain exact zeros from the columns
    // outside each output's band), instead of taking the scalar path below.
    const int c0 =
        last - c_next + 1 < kOutputs && last - first + 1 >= kOutputs ? last - kOutputs + 1 : c_next;
    const int outputs = std::min(kOutputs, last - c0 + 1);
    const int m_lo = c0 - width, m_hi = c0 + outputs - 1 + width;
    const auto begin = std::lower_bound(active.begin(), active.end(), m_lo);
    const auto end = std::upper_bound(active.begin(), active.end(), m_hi);
    std::size_t k = 0;
    if (outputs == kOutputs) {
      for (; k + 4 <= nodes; k += 4) {
        v4d ar[kOutputs] = {}, ai[kOutputs] = {};
        for (auto it = begin; it != end; ++it) {
          const int c = *it;
          const v4d vr = KINERR_LOAD4(re + static_cast<std::size_t>(c) * nodes + k);
          const v4d vi = KINERR_LOAD4(im + static_cast<std::size_t>(c) * nodes + k);
          const double* const* j = jcol.data() + (c - c0 + offset);  // j[-q]: order c - c0 - q
          for (int q = 0; q < kOutputs; ++q) {
            const v4d jq = KINERR_LOAD4(j[-q] + k);
            ar[q] += vr * jq;
            ai[q] += vi * jq;
          }
        }
        for (int q = 0; q < kOutputs; ++q) {
          store(out_re + static_cast<std::size_t>(c0 + q) * nodes + k, ar[q]);
          store(out_im + static_cast<std::size_t>(c0 + q) * nodes + k, ai[q]);
        }
      }
    }
    for (; k < nodes; ++k)  // the last nodes (fewer than four), or fewer than four outputs left
      for (int q = 0; q < outputs; ++q) {
        double ar = 0.0, ai = 0.0;
        for (auto it = begin; it != end; ++it) {
          const int c = *it;
          const double j = column(c, c0 + q)[k];
          ar += re[static_cast<std::size_t>(c) * nodes + k] * j;
          ai += im[static_cast<std::size_t>(c) * nodes + k] * j;
        }
        out_re[static_cast<std::size_t>(c0 + q) * nodes + k] = ar;
        out_im[static_cast<std::size_t>(c0 + q) * nodes + k] = ai;
      }
  }
}

}  // namespace kinerr::detail
