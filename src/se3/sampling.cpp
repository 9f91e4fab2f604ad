#include "kinerr/se3/sampling.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <numbers>
#include <variant>
#include <vector>

#include "core/parallel_for.hpp"
#include "core/sincos.hpp"
#include "kinerr/circle/angle.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/sobol.hpp"

namespace kinerr {

namespace {

constexpr std::size_t B = kSE3SampleBlock;

/// A rotation taking e_z to the unit vector u (any one; the joint is symmetric about its axis).
Eigen::Matrix3d frame_with_z(const Eigen::Vector3d& u) {
  // z itself (every DH joint): the identity keeps the fixed transforms sparse.
  if (u.isApprox(Eigen::Vector3d::UnitZ(), 1e-15)) return Eigen::Matrix3d::Identity();
  const Eigen::Vector3d helper =
      std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = helper.cross(u).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = u.cross(x);
  r.col(2) = u;
  return r;
}

// Function multi-versioning as in core/simd_kernels.cpp: the block kernels below are compiled
// for AVX-512, AVX2 and the baseline, picked at load time; results are identical on all three
// (no FMA contraction differences matter at the tolerances of any test: see the no-error test).
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && \
    !defined(KINERR_NO_MULTIVERSIONING)
#define KINERR_SE3_MULTIVERSION \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define KINERR_SE3_MULTIVERSION
#endif

/// log(x) for finite x > 0 (normal numbers): x = m 2^k with m in [sqrt(1/2), sqrt(2)),
/// log m = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.1716, series to s^21 (first dropped term
/// < 1e-17). Integer bit operations only, so the loops vectorise.
inline double log_poly(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, 8);
  std::uint64_t biased = bits >> 52;
  std::uint64_t mant = (bits & 0x000FFFFFFFFFFFFFULL) | 0x3FF0000000000000ULL;
  double m;
  std::memcpy(&m, &mant, 8);
  const bool big = m > std::numbers::sqrt2;
  m = big ? 0.5 * m : m;
  biased += big ? 1 : 0;
  // biased as a double without an int-to-double conversion: 2^52 + biased, minus 2^52.
  const std::uint64_t magic = 0x4330000000000000ULL | biased;
  double k;
  std::memcpy(&k, &magic, 8);
  k = k - 4503599627370496.0 - 1023.0;
  const double t = (m - 1.0) / (m + 1.0), t2 = t * t;
  double p = 1.0 / 21.0;
  p = p * t2 + 1.0 / 19.0;
  p = p * t2 + 1.0 / 17.0;
  p = p * t2 + 1.0 / 15.0;
  p = p * t2 + 1.0 / 13.0;
  p = p * t2 + 1.0 / 11.0;
  p = p * t2 + 1.0 / 9.0;
  p = p * t2 + 1.0 / 7.0;
  p = p * t2 + 1.0 / 5.0;
  p = p * t2 + 1.0 / 3.0;
  p = p * t2 + 1.0;
  return k * std::numbers::ln2 + 2.0 * t * p;
}

/// 2h standard normals by Box-Muller from 2h raw 64-bit words: u1 = (w >> 11 + 0.5) 2^-53 in
/// (0, 1), built from bits (the top 52 bits as a mantissa in [1, 2), minus 1, plus 2^-53, so never
/// 0); z[i] = r cos(a), z[h + i] = r sin(a), r = sqrt(-2 log u1), a = 2 pi (u2 - 1/2).
KINERR_SE3_MULTIVERSION
void box_muller_block(const std::uint64_t* __restrict words, double* __restrict z, std::size_t h) {
#pragma omp simd
  for (std::size_t i = 0; i < h; ++i) {
    const std::uint64_t b1 = (words[2 * i] >> 12) | 0x3FF0000000000000ULL;
    const std::uint64_t b2 = (words[2 * i + 1] >> 12) | 0x3FF0000000000000ULL;
    // Uniforms in [1, 2) from the top 52 bits (bit_cast, not memcpy: no address, so it vectorises).
    const double u1 = (std::bit_cast<double>(b1) - 1.0) + 0x1.0p-53;
    const double u2 = std::bit_cast<double>(b2) - 1.5;
    const double r = std::sqrt(-2.0 * log_poly(u1));
    double s, c;
    detail::sincos_in_range(2.0 * std::numbers::pi * u2, s, c);
    z[i] = r * c;
    z[h + i] = r * s;
  }
}

/// R <- R Rz(theta), theta = nominal + e: cos/sin by the addition formulas from those of e.
KINERR_SE3_MULTIVERSION
void rotate_z_block(double* __restrict r0, double* __restrict r1, double* __restrict r3,
                    double* __restrict r4, double* __restrict r6, double* __restrict r7,
                    const double* __restrict e, double cn, double sn, std::size_t n) {
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    double se, ce;
    detail::sincos_in_range(e[i], se, ce);  // every error drawn above is an angle on the circle
    const double c = cn * ce - sn * se, s = sn * ce + cn * se;
    const double a0 = r0[i], a1 = r1[i], b0 = r3[i], b1 = r4[i], c0 = r6[i], c1 = r7[i];
    r0[i] = c * a0 + s * a1, r1[i] = c * a1 - s * a0;
    r3[i] = c * b0 + s * b1, r4[i] = c * b1 - s * b0;
    r6[i] = c * c0 + s * c1, r7[i] = c * c1 - s * c0;
  }
}

/// (R, t) <- (R, t) (M, p) for every sample.
KINERR_SE3_MULTIVERSION
void fixed_block(double* const* __restrict rr, double* const* __restrict tt, const double* m,
                 const double* p, std::size_t n) {
  double* __restrict r0 = rr[0];
  double* __restrict r1 = rr[1];
  double* __restrict r2 = rr[2];
  double* __restrict r3 = rr[3];
  double* __restrict r4 = rr[4];
  double* __restrict r5 = rr[5];
  double* __restrict r6 = rr[6];
  double* __restrict r7 = rr[7];
  double* __restrict r8 = rr[8];
  double* __restrict t0 = tt[0];
  double* __restrict t1 = tt[1];
  double* __restrict t2 = tt[2];
  const double m00 = m[0], m01 = m[1], m02 = m[2], m10 = m[3], m11 = m[4], m12 = m[5], m20 = m[6],
               m21 = m[7], m22 = m[8];
  const double px = p[0], py = p[1], pz = p[2];
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double a0 = r0[i], a1 = r1[i], a2 = r2[i];
    const double b0 = r3[i], b1 = r4[i], b2 = r5[i];
    const double c0 = r6[i], c1 = r7[i], c2 = r8[i];
    t0[i] += a0 * px + a1 * py + a2 * pz;
    t1[i] += b0 * px + b1 * py + b2 * pz;
    t2[i] += c0 * px + c1 * py + c2 * pz;
    r0[i] = a0 * m00 + a1 * m10 + a2 * m20;
    r1[i] = a0 * m01 + a1 * m11 + a2 * m21;
    r2[i] = a0 * m02 + a1 * m12 + a2 * m22;
    r3[i] = b0 * m00 + b1 * m10 + b2 * m20;
    r4[i] = b0 * m01 + b1 * m11 + b2 * m21;
    r5[i] = b0 * m02 + b1 * m12 + b2 * m22;
    r6[i] = c0 * m00 + c1 * m10 + c2 * m20;
    r7[i] = c0 * m01 + c1 * m11 + c2 * m21;
    r8[i] = c0 * m02 + c1 * m12 + c2 * m22;
  }
}

/// (R, t) <- (R, t) (Rx(c, s), p): a fixed transform whose rotation is about x (every DH row's
/// Rx(alpha)): column 0 stays, columns 1 and 2 rotate.
KINERR_SE3_MULTIVERSION
void fixed_x_block(double* const* __restrict rr, double* const* __restrict tt, double c, double s,
                   const double* p, std::size_t n) {
  double* __restrict r0 = rr[0];
  double* __restrict r1 = rr[1];
  double* __restrict r2 = rr[2];
  double* __restrict r3 = rr[3];
  double* __restrict r4 = rr[4];
  double* __restrict r5 = rr[5];
  double* __restrict r6 = rr[6];
  double* __restrict r7 = rr[7];
  double* __restrict r8 = rr[8];
  double* __restrict t0 = tt[0];
  double* __restrict t1 = tt[1];
  double* __restrict t2 = tt[2];
  const double px = p[0], py = p[1], pz = p[2];
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) {
    const double a1 = r1[i], a2 = r2[i], b1 = r4[i], b2 = r5[i], c1 = r7[i], c2 = r8[i];
    t0[i] += r0[i] * px + a1 * py + a2 * pz;
    t1[i] += r3[i] * px + b1 * py + b2 * pz;
    t2[i] += r6[i] * px + c1 * py + c2 * pz;
    r1[i] = c * a1 + s * a2, r2[i] = c * a2 - s * a1;
    r4[i] = c * b1 + s * b2, r5[i] = c * b2 - s * b1;
    r7[i] = c * c1 + s * c2, r8[i] = c * c2 - s * c1;
  }
}

/// Eight xoshiro256** generators side by side (seeded from the block's Rng), so that the raw
/// words for Box-Muller come out of a vectorised loop; the constants 5 and 9 are shifts and adds.
struct LaneRng {
  static constexpr std::size_t L = 8;
  std::uint64_t s0[L], s1[L], s2[L], s3[L];
  explicit LaneRng(Rng& rng) {
    for (std::size_t l = 0; l < L; ++l) {
      std::uint64_t sm = rng.next_u64();
      s0[l] = splitmix64(sm), s1[l] = splitmix64(sm), s2[l] = splitmix64(sm),
      s3[l] = splitmix64(sm);
    }
  }
};

static inline std::uint64_t rotl64(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/// words[0..count) (count a multiple of LaneRng::L) from the lanes, lane l filling l, l + L, ...
KINERR_SE3_MULTIVERSION
void lane_words(LaneRng& g, std::uint64_t* __restrict words, std::size_t count) {
  constexpr std::size_t L = LaneRng::L;
  for (std::size_t i = 0; i < count; i += L) {
#pragma omp simd
    for (std::size_t l = 0; l < L; ++l) {
      words[i + l] = rotl64(g.s1[l] * 5, 7) * 9;
      const std::uint64_t t = g.s1[l] << 17;
      g.s2[l] ^= g.s0[l];
      g.s3[l] ^= g.s1[l];
      g.s1[l] ^= g.s2[l];
      g.s0[l] ^= g.s3[l];
      g.s2[l] ^= t;
      g.s3[l] = rotl64(g.s3[l], 45);
    }
  }
}

struct FixedOp {
  SE3 g;
};
struct RevoluteOp {
  double c0, s0;  // cos, sin of the nominal angle
  AngleErrorModelPtr error;
  double wrapped_normal_sd = 0.0;  // > 0: fast path for WrappedNormal
  int dim = -1;                    // Sobol' coordinate
};
struct PrismaticOp {
  double d0;
  LengthErrorModelPtr error;
  int dim = -1;
};
struct LinkOp {
  std::shared_ptr<const SE3LinkError> error;
  int dim = -1;  // first of 6 (normal) or 1 (frames)
};

/// Inverse of the standard normal cdf on (0, 1): Abramowitz & Stegun 26.2.23 (|error| < 4.5e-4)
/// refined by three Halley steps on 0.5 erfc(-x / sqrt 2) = u (cubic convergence: to rounding).
double normal_quantile(double u) {
  const double p = u < 0.5 ? u : 1.0 - u;
  const double t = std::sqrt(-2.0 * std::log(p));
  double x = t - (2.515517 + t * (0.802853 + t * 0.010328)) /
                     (1.0 + t * (1.432788 + t * (0.189269 + t * 0.001308)));
  if (u < 0.5) x = -x;
  for (int it = 0; it < 3; ++it) {
    const double f = 0.5 * std::erfc(-x / std::numbers::sqrt2) - u;
    const double e = f * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
    x -= e / (1.0 + 0.5 * x * e);
  }
  return x;
}
using Op = std::variant<FixedOp, RevoluteOp, PrismaticOp, LinkOp>;

struct Block {
  std::array<std::vector<double>, 9> r;
  std::array<std::vector<double>, 3> t;
  std::vector<double> e, ce, se;
  std::vector<std::uint64_t> words;
  std::vector<std::vector<double>> u;  // Sobol' coordinates, per dimension
  Block() {
    words.resize(B);
    for (auto& v : r) v.resize(B);
    for (auto& v : t) v.resize(B);
    e.resize(B);
    ce.resize(B);
    se.resize(B);
  }
};

}  // namespace

struct SE3SamplingPlan::Impl {
  std::vector<Op> ops;  // ops[0] is a FixedOp (the pose every sample starts from)
  int dimension = 0;
};

SE3 SE3PoseBlock::pose(std::size_t i) const {
  Eigen::Matrix3d rot;
  rot << r[0][i], r[1][i], r[2][i], r[3][i], r[4][i], r[5][i], r[6][i], r[7][i], r[8][i];
  return {rot, Eigen::Vector3d(t[0][i], t[1][i], t[2][i])};
}

SE3SamplingPlan::SE3SamplingPlan(const SE3Chain& chain) {
  chain.validate();
  auto impl = std::make_unique<Impl>();
  SE3 pending = chain.base;
  for (const SE3Joint& j : chain.joints) {
    // exp(S^ v) = A Z(v) A^{-1} with Z a rotation about / translation along z.
    SE3 a;
    const double value = j.offset + j.q;
    if (j.type == SE3JointType::revolute) {
      const Eigen::Vector3d w = j.screw.tail<3>().normalized();
      const Eigen::Vector3d point = w.cross(j.screw.head<3>());  // rho = p x w, p . w = 0
      const double pitch = w.dot(j.screw.head<3>());
      if (std::abs(pitch) > 1e-12)
        throw InvalidInput("joint '" + j.name + "'.axis", "a revolute screw has no pitch");
      a = SE3(frame_with_z(w), point);
      impl->ops.push_back(FixedOp{pending * j.before * a});
      double sv, cv;
      const double wrapped = wrap_angle(value);
      detail::sincos_fast(wrapped, sv, cv);
      RevoluteOp op{cv, sv, j.angle_error, 0.0, j.angle_error ? impl->dimension++ : -1};
      if (const auto* wn = dynamic_cast<const WrappedNormal*>(j.angle_error.get()))
        op.wrapped_normal_sd = wn->stddev();
      impl->ops.push_back(op);
    } else {
      a = SE3(frame_with_z(j.screw.head<3>().normalized()), Eigen::Vector3d::Zero());
      impl->ops.push_back(FixedOp{pending * j.before * a});
      impl->ops.push_back(
          PrismaticOp{value, j.length_error, j.length_error ? impl->dimension++ : -1});
    }
    pending = a.inverse() * j.after;
    if (j.link_error) {
      impl->ops.push_back(FixedOp{pending});
      impl->ops.push_back(LinkOp{j.link_error, impl->dimension});
      impl->dimension += j.link_error->is_normal() ? 6 : 1;
      pending = SE3::identity();
    }
  }
  impl->ops.push_back(FixedOp{pending * chain.tool});
  // Merge consecutive fixed transforms.
  std::vector<Op> merged;
  for (Op& op : impl->ops) {
    if (!merged.empty() && std::holds_alternative<FixedOp>(op) &&
        std::holds_alternative<FixedOp>(merged.back()))
      std::get<FixedOp>(merged.back()).g =
          std::get<FixedOp>(merged.back()).g * std::get<FixedOp>(op).g;
    else
      merged.push_back(std::move(op));
  }
  if (merged.empty() || !std::holds_alternative<FixedOp>(merged.front()))
    merged.insert(merged.begin(), FixedOp{SE3::identity()});
  impl->ops = std::move(merged);
  impl_ = std::move(impl);
}

SE3SamplingPlan::~SE3SamplingPlan() = default;

int SE3SamplingPlan::random_dimension() const { return impl_->dimension; }

namespace {

/// One block. qmc: the block's Sobol' coordinates (w.u) are used instead of rng.
void run_block(const std::vector<Op>& ops, Rng& rng, std::size_t n, Block& w, bool qmc) {
  double* __restrict r0 = w.r[0].data();
  double* __restrict r1 = w.r[1].data();
  double* __restrict r2 = w.r[2].data();
  double* __restrict r3 = w.r[3].data();
  double* __restrict r4 = w.r[4].data();
  double* __restrict r5 = w.r[5].data();
  double* __restrict r6 = w.r[6].data();
  double* __restrict r7 = w.r[7].data();
  double* __restrict r8 = w.r[8].data();
  double* __restrict t0 = w.t[0].data();
  double* __restrict t1 = w.t[1].data();
  double* __restrict t2 = w.t[2].data();
  double* __restrict e = w.e.data();
  double* __restrict ce = w.ce.data();
  {
    const SE3& g = std::get<FixedOp>(ops.front()).g;
    const Eigen::Matrix3d& m = g.rotation();
    for (std::size_t i = 0; i < n; ++i) {
      r0[i] = m(0, 0), r1[i] = m(0, 1), r2[i] = m(0, 2);
      r3[i] = m(1, 0), r4[i] = m(1, 1), r5[i] = m(1, 2);
      r6[i] = m(2, 0), r7[i] = m(2, 1), r8[i] = m(2, 2);
      t0[i] = g.translation().x(), t1[i] = g.translation().y(), t2[i] = g.translation().z();
    }
  }
  for (std::size_t k = 1; k < ops.size(); ++k) {
    const Op& op = ops[k];
    if (const auto* f = std::get_if<FixedOp>(&op)) {
      double m[9], p[3];
      for (int a = 0; a < 3; ++a) {
        p[a] = f->g.translation()(a);
        for (int b = 0; b < 3; ++b) m[3 * a + b] = f->g.rotation()(a, b);
      }
      double* rr[9] = {r0, r1, r2, r3, r4, r5, r6, r7, r8};
      double* tt[3] = {t0, t1, t2};
      // Exactly a rotation about x (structural zeros and ones, as DH rows produce them).
      const bool about_x = m[0] == 1.0 && m[1] == 0.0 && m[2] == 0.0 && m[3] == 0.0 &&
                           m[6] == 0.0 && m[4] == m[8] && m[7] == -m[5];
      if (about_x)
        fixed_x_block(rr, tt, m[4], m[7], p, n);
      else
        fixed_block(rr, tt, m, p, n);
    } else if (const auto* rv = std::get_if<RevoluteOp>(&op)) {
      if (qmc && rv->error) {
        const double* u = w.u[static_cast<std::size_t>(rv->dim)].data();
        if (rv->wrapped_normal_sd > 0.0)
          for (std::size_t i = 0; i < n; ++i)
            e[i] = wrap_angle(rv->wrapped_normal_sd * normal_quantile(u[i]));
        else
          for (std::size_t i = 0; i < n; ++i) e[i] = rv->error->quantile(u[i]);
      } else if (rv->wrapped_normal_sd > 0.0) {
        // Box-Muller over the block; |z| < 8.7 always (u1 >= 2^-53), so no wrap is needed
        // while 8.7 sd < pi.
        const std::size_t h = (n + 1) / 2;
        LaneRng lanes(rng);
        lane_words(lanes, w.words.data(), (2 * h + LaneRng::L - 1) / LaneRng::L * LaneRng::L);
        box_muller_block(w.words.data(), ce, h);
        const double sd = rv->wrapped_normal_sd;
        if (8.7 * sd < std::numbers::pi)
          for (std::size_t i = 0; i < n; ++i) e[i] = sd * ce[i];
        else
          for (std::size_t i = 0; i < n; ++i) e[i] = wrap_angle(sd * ce[i]);
      } else if (rv->error) {
        for (std::size_t i = 0; i < n; ++i) e[i] = rv->error->sample(rng);
      } else {
        std::fill(e, e + n, 0.0);
      }
      rotate_z_block(r0, r1, r3, r4, r6, r7, e, rv->c0, rv->s0, n);
    } else if (const auto* pr = std::get_if<PrismaticOp>(&op)) {
      for (std::size_t i = 0; i < n; ++i)
        e[i] = pr->d0 + (pr->error ? pr->error->sample(rng) : 0.0);
      for (std::size_t i = 0; i < n; ++i) {
        t0[i] += e[i] * r2[i];
        t1[i] += e[i] * r5[i];
        t2[i] += e[i] * r8[i];
      }
    } else {
      const LinkOp& lk = std::get<LinkOp>(op);
      const SE3LinkError& link = *lk.error;
      for (std::size_t i = 0; i < n; ++i) {
        SE3 g;
        if (!qmc) {
          g = link.sample(rng);
        } else if (link.is_normal()) {
          Vector6d z;
          for (int c = 0; c < 6; ++c)
            z[c] = normal_quantile(w.u[static_cast<std::size_t>(lk.dim + c)][i]);
          g = se3_exp(link.mean() + link.factor() * z);
        } else {
          const auto count = static_cast<double>(link.frames().size());
          const auto frame =
              static_cast<std::size_t>(w.u[static_cast<std::size_t>(lk.dim)][i] * count);
          g = link.frames()[std::min(frame, link.frames().size() - 1)];
        }
        Eigen::Matrix3d a;
        a << r0[i], r1[i], r2[i], r3[i], r4[i], r5[i], r6[i], r7[i], r8[i];
        const Eigen::Vector3d dt = a * g.translation();
        t0[i] += dt.x(), t1[i] += dt.y(), t2[i] += dt.z();
        const Eigen::Matrix3d b = a * g.rotation();
        r0[i] = b(0, 0), r1[i] = b(0, 1), r2[i] = b(0, 2);
        r3[i] = b(1, 0), r4[i] = b(1, 1), r5[i] = b(1, 2);
        r6[i] = b(2, 0), r7[i] = b(2, 1), r8[i] = b(2, 2);
      }
    }
  }
}

}  // namespace

void SE3SamplingPlan::sample(const SE3SamplingOptions& options,
                             const std::function<void(const SE3PoseBlock&)>& visit) const {
  if (options.samples == 0) throw InvalidInput("samples", "must be >= 1");
  const int threads = resolve_threads(options.threads);
  const std::size_t blocks = block_count(options.samples);
  const std::size_t workers = static_cast<std::size_t>(std::max(threads, 1));
  std::vector<Block> work(std::min(workers, blocks));
  const bool qmc = options.points == SE3SamplingOptions::Points::sobol;
  std::unique_ptr<SobolSequence> sobol;
  if (qmc && impl_->dimension > 0) {
    if (impl_->dimension > SobolSequence::kMaxDimension)
      throw InvalidInput(
          "points", "sobol supports up to " + std::to_string(SobolSequence::kMaxDimension) +
                        " random coordinates, this arm has " + std::to_string(impl_->dimension));
    sobol = std::make_unique<SobolSequence>(impl_->dimension, options.seed, options.replicate);
    for (Block& w : work)
      w.u.assign(static_cast<std::size_t>(impl_->dimension), std::vector<double>(B));
  }
  // Blocks are handed out in chunks of one per worker slot, so each slot owns its work arrays.
  const std::size_t slots = work.size();
  detail::parallel_for(slots, threads, [&](std::size_t slot) {
    Block& w = work[slot];
    for (std::size_t b = slot; b < blocks; b += slots) {
      Rng rng = Rng::stream(options.seed, b);
      const std::size_t first = b * B;
      const std::size_t n = std::min(B, options.samples - first);
      if (sobol) {
        std::uint64_t bits[SobolSequence::kMaxDimension];
        sobol->point_bits(first, bits);
        for (std::size_t i = 0; i < n; ++i) {
          if (i > 0) sobol->next_bits(first + i - 1, bits);
          for (int d = 0; d < impl_->dimension; ++d)
            w.u[static_cast<std::size_t>(d)][i] = (static_cast<double>(bits[d]) + 0.5) * 0x1.0p-52;
        }
      }
      run_block(impl_->ops, rng, n, w, sobol != nullptr);
      SE3PoseBlock view;
      view.first = first;
      view.count = n;
      for (int i = 0; i < 9; ++i) view.r[i] = w.r[i].data();
      for (int i = 0; i < 3; ++i) view.t[i] = w.t[i].data();
      visit(view);
    }
  });
}

namespace {

/// One pass (pseudo-random, or one Sobol' replicate) of monte_carlo_summary().
SE3MonteCarloSummary one_summary(const SE3SamplingPlan& plan, const SE3Chain& chain,
                                 const SE3SamplingOptions& options) {
  SE3MonteCarloSummary out;
  out.samples = options.samples;
  out.nominal = chain.nominal();
  const SE3 nominal_inverse = out.nominal.inverse();
  // Pilot centre from block 0 (the same draws as in the main pass), so that the raw moments
  // below are taken about a point within ~sd/45 of the mean.
  Vector6d centre_xi = Vector6d::Zero();
  Eigen::Vector3d centre_t = Eigen::Vector3d::Zero();
  {
    SE3SamplingOptions pilot = options;
    pilot.samples = std::min(options.samples, B);
    pilot.threads = 1;
    plan.sample(pilot, [&](const SE3PoseBlock& b) {
      for (std::size_t i = 0; i < b.count; ++i) {
        const SE3 g = b.pose(i);
        centre_xi += se3_log(g * nominal_inverse);
        centre_t += g.translation();
      }
      centre_xi /= static_cast<double>(b.count);
      centre_t /= static_cast<double>(b.count);
    });
  }
  struct Sums {
    Vector6d s1 = Vector6d::Zero();
    Matrix6d s2 = Matrix6d::Zero(), s4 = Matrix6d::Zero();
    Eigen::Vector3d t1 = Eigen::Vector3d::Zero();
    Eigen::Matrix3d t2 = Eigen::Matrix3d::Zero(), t4 = Eigen::Matrix3d::Zero();
  };
  std::vector<Sums> sums(SE3SamplingPlan::block_count(options.samples));
  plan.sample(options, [&](const SE3PoseBlock& b) {
    Sums& s = sums[b.first / B];
    for (std::size_t i = 0; i < b.count; ++i) {
      const SE3 g = b.pose(i);
      const Vector6d d = se3_log(g * nominal_inverse) - centre_xi;
      const Matrix6d dd = d * d.transpose();
      s.s1 += d;
      s.s2 += dd;
      s.s4 += dd.cwiseProduct(dd);
      const Eigen::Vector3d dt = g.translation() - centre_t;
      s.t1 += dt;
      const Eigen::Matrix3d tt = dt * dt.transpose();
      s.t2 += tt;
      s.t4 += tt.cwiseProduct(tt);
    }
  });
  Sums total;
  for (const Sums& s : sums) {
    total.s1 += s.s1, total.s2 += s.s2, total.s4 += s.s4, total.t1 += s.t1, total.t2 += s.t2;
    total.t4 += s.t4;
  }
  const double n = static_cast<double>(options.samples);
  const Vector6d m = total.s1 / n;
  out.xi_mean = centre_xi + m;
  out.xi_covariance = total.s2 / n - m * m.transpose();
  const Matrix6d second = total.s2 / n;
  out.xi_covariance_se =
      ((total.s4 / n - second.cwiseProduct(second)).cwiseMax(0.0) / n).cwiseSqrt();
  const Eigen::Vector3d mt = total.t1 / n;
  out.position_mean = centre_t + mt;
  out.position_covariance = total.t2 / n - mt * mt.transpose();
  out.position_mean_se = (out.position_covariance.diagonal() / n).cwiseSqrt();
  const Eigen::Matrix3d t_second = total.t2 / n;
  out.position_covariance_se =
      ((total.t4 / n - t_second.cwiseProduct(t_second)).cwiseMax(0.0) / n).cwiseSqrt();
  out.xi_mean_se = (out.xi_covariance.diagonal().cwiseMax(0.0) / n).cwiseSqrt();
  return out;
}

}  // namespace

SE3MonteCarloSummary monte_carlo_summary(const SE3Chain& chain, const SE3SamplingOptions& options) {
  const SE3SamplingPlan plan(chain);
  if (options.points == SE3SamplingOptions::Points::pseudo_random)
    return one_summary(plan, chain, options);
  if (options.replicates < 2) throw InvalidInput("replicates", "sobol needs at least 2");
  // Independent scrambles: average the estimates; their spread gives the error bars.
  const auto r = static_cast<double>(options.replicates);
  std::vector<SE3MonteCarloSummary> reps;
  for (std::size_t k = 0; k < options.replicates; ++k) {
    SE3SamplingOptions o = options;
    o.replicate = k;
    reps.push_back(one_summary(plan, chain, o));
  }
  SE3MonteCarloSummary out = reps.front();
  out.samples = options.samples * options.replicates;
  out.position_mean.setZero();
  out.position_covariance.setZero();
  out.xi_mean.setZero();
  out.xi_covariance.setZero();
  for (const auto& s : reps) {
    out.position_mean += s.position_mean / r;
    out.position_covariance += s.position_covariance / r;
    out.xi_mean += s.xi_mean / r;
    out.xi_covariance += s.xi_covariance / r;
  }
  Eigen::Vector3d var_t = Eigen::Vector3d::Zero();
  Matrix6d var_c = Matrix6d::Zero();
  Eigen::Matrix3d var_tc = Eigen::Matrix3d::Zero();
  Vector6d var_m = Vector6d::Zero();
  for (const auto& s : reps) {
    var_t += (s.position_mean - out.position_mean).cwiseAbs2() / (r - 1.0);
    var_c += (s.xi_covariance - out.xi_covariance).cwiseAbs2() / (r - 1.0);
    var_tc += (s.position_covariance - out.position_covariance).cwiseAbs2() / (r - 1.0);
    var_m += (s.xi_mean - out.xi_mean).cwiseAbs2() / (r - 1.0);
  }
  out.position_mean_se = (var_t / r).cwiseSqrt();
  out.xi_covariance_se = (var_c / r).cwiseSqrt();
  out.position_covariance_se = (var_tc / r).cwiseSqrt();
  out.xi_mean_se = (var_m / r).cwiseSqrt();
  return out;
}

}  // namespace kinerr
