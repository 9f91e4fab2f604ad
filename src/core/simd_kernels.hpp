#pragma once
// Internal: the few inner loops that dominate the grid syntheses, written once with explicit
// 4-wide vectors and compiled for several instruction sets (AVX-512, AVX2+FMA, baseline x86-64)
// with the best one picked when the library is loaded. The library itself is built for the
// baseline so that it runs on any x86-64; these loops are where the wider units pay.
//
// The summation order inside each kernel is fixed (four vector lanes, then lane order), so a
// kernel's result depends only on its inputs and the instruction set chosen at load time, never
// on the thread count. FMA and non-FMA variants may differ in the last bits.
#include <cstddef>
#include <vector>

namespace kinerr::detail {

/// Two dot products per table row, for `radii` blocks of row_count rows (block j at
/// rows + j radius_stride, row n of it at + n count): out_a[j row_count + n] =
/// sum_k row[k] a[n count + k] and out_b likewise with b, k < count. Four blocks at a time share
/// each load of a and b; every block is summed in the same order whatever its neighbours.
void dot2_rows_radii(const double* rows, std::size_t radius_stride, std::size_t radii,
                     const double* a, const double* b, std::size_t row_count, std::size_t count,
                     double* out_a, double* out_b);

/// out[l] = sum_c coefficients[c] basis[c * stride + l] for l < count, c < terms.
void combine_rows(const double* coefficients, std::size_t terms, const double* basis,
                  std::size_t stride, std::size_t count, double* out);

/// data[i] *= factor for i < count, complex values stored as (re, im) pairs.
void scale_complex(double* data, std::size_t count, double factor_re, double factor_im);

/// out_re[i] + i out_im[i] = in[i] * factor (in as (re, im) pairs).
void scale_complex_split(const double* in, std::size_t count, double factor_re, double factor_im,
                         double* out_re, double* out_im);

/// out[i] = (in_re[i] + i in_im[i]) * factor (out as (re, im) pairs).
void scale_complex_join(const double* in_re, const double* in_im, std::size_t count,
                        double factor_re, double factor_im, double* out);

/// out[i] = sign * conj(in[i]) (both as (re, im) pairs): the mirror v_{-n} = (-1)^n conj(v_n).
void mirror_complex(const double* in, std::size_t count, double sign, double* out);

/// True if other[i] == sign * conj(in[i]) for every i < count, exactly.
bool is_mirror_complex(const double* in, std::size_t count, double sign, const double* other);

/// One radius of a polar density on a symmetric circle of `count` = 4Q angles from the four
/// partial sums (cos even n, cos odd n, sin even n, sin odd n, `stride` apart; `reps` values each,
/// at the representative angles) with mirror offset q (SE2PolarSynthesis::plan_angular_symmetry).
void write_symmetric_images(const double* partial, std::size_t stride, std::size_t reps,
                            std::size_t count, std::size_t q, double* values);

/// sum_re/im(i, c_out) = sum over live c with |c - c_out| <= width of re/im(i, c) J_{c - c_out}(i)
/// for c_out = first..last (column-major, `nodes` rows; J column j + 2 band at bessel +
/// (j + 2 band) stride). Four output columns and four nodes at a time, so that the partial sums
/// stay in registers; each sum still runs over c in increasing order, as a plain loop would.
void banded_toeplitz(const double* re, const double* im, const std::vector<char>& live, int lo,
                     int hi, int width, const double* bessel, std::size_t stride, int band,
                     std::size_t nodes, int first, int last, double* out_re, double* out_im);

}  // namespace kinerr::detail
