#include "simd_kernels.hpp"

#include <cstring>

// Function multi-versioning needs GNU ifuncs (x86-64 Linux with glibc); elsewhere one baseline
// version is built.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(KINERR_NO_MULTIVERSIONING)
#define KINERR_MULTIVERSION __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define KINERR_MULTIVERSION
#endif

// The 32-byte vector helpers below are internal and inlined, so the ABI note GCC gives for
// passing them without AVX does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace kinerr::detail {

namespace {

using v4d = double __attribute__((vector_size(32)));

inline v4d load(const double* p) {
  v4d v;
  std::memcpy(&v, p, sizeof v);  // unaligned load
  return v;
}

inline void store(double* p, v4d v) { std::memcpy(p, &v, sizeof v); }

inline double lane_sum(v4d v) { return (v[0] + v[1]) + (v[2] + v[3]); }

}  // namespace

KINERR_MULTIVERSION
void dot2(const double* row, const double* a, const double* b, std::size_t count, double& out_a,
          double& out_b) {
  // Four independent accumulators per product hide the add latency.
  v4d sa0{}, sa1{}, sb0{}, sb1{};
  std::size_t k = 0;
  for (; k + 8 <= count; k += 8) {
    const v4d r0 = load(row + k), r1 = load(row + k + 4);
    sa0 += r0 * load(a + k);
    sa1 += r1 * load(a + k + 4);
    sb0 += r0 * load(b + k);
    sb1 += r1 * load(b + k + 4);
  }
  double tail_a = 0.0, tail_b = 0.0;
  for (; k < count; ++k) {
    tail_a += row[k] * a[k];
    tail_b += row[k] * b[k];
  }
  out_a = lane_sum(sa0 + sa1) + tail_a;
  out_b = lane_sum(sb0 + sb1) + tail_b;
}

KINERR_MULTIVERSION
void combine_rows(const double* coefficients, std::size_t terms, const double* basis,
                  std::size_t stride, std::size_t count, double* out) {
  // Sixteen outputs at a time in registers, one broadcast coefficient per basis row.
  std::size_t l = 0;
  for (; l + 16 <= count; l += 16) {
    v4d o0{}, o1{}, o2{}, o3{};
    for (std::size_t c = 0; c < terms; ++c) {
      const double* row = basis + c * stride + l;
      const v4d w = v4d{} + coefficients[c];
      o0 += w * load(row);
      o1 += w * load(row + 4);
      o2 += w * load(row + 8);
      o3 += w * load(row + 12);
    }
    store(out + l, o0);
    store(out + l + 4, o1);
    store(out + l + 8, o2);
    store(out + l + 12, o3);
  }
  for (; l + 4 <= count; l += 4) {
    v4d o{};
    for (std::size_t c = 0; c < terms; ++c) o += (v4d{} + coefficients[c]) * load(basis + c * stride + l);
    store(out + l, o);
  }
  for (; l < count; ++l) {
    double o = 0.0;
    for (std::size_t c = 0; c < terms; ++c) o += coefficients[c] * basis[c * stride + l];
    out[l] = o;
  }
}

}  // namespace kinerr::detail
