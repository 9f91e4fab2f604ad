// Exact references (include/kinerr/se2/exact.hpp): the canonical form against the chain's own
// forward kinematics, the 2R/3R position densities and the 3R full density against large seeded
// Monte Carlo runs by chi-square tests on bins in which the singularities are substituted away,
// the 3R marginal against an independent quadrature (conditioning on the shoulder angle instead
// of the link-3 angle), normalisation, the orientation density, rigid base/tool motions and the
// refusals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/exact.hpp"
#include "kinerr/se2/link_error.hpp"
#include "test_support.hpp"

namespace {

using kinerr::CanonicalChain;
using kinerr::SE2;
using kinerr::SE2Chain;
using kinerr::SE2ExactDensity;
using kinerr::testing::gauss_legendre;
using kinerr::testing::RelativelyNear;

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

kinerr::AngleErrorModelPtr wn(double stddev_deg) {
  return std::make_shared<kinerr::WrappedNormal>(kinerr::WrappedNormal::standard(stddev_deg * deg));
}
kinerr::AngleErrorModelPtr von_mises(double kappa) {
  return std::make_shared<kinerr::VonMises>(kappa);
}

/// Seeded Monte Carlo draws of the end pose, through the chain's own forward kinematics.
template <class Visit>
void draw_end_poses(const SE2Chain& chain, std::uint64_t samples, std::uint64_t seed,
                    Visit&& visit) {
  kinerr::Rng rng(seed);
  std::vector<double> errors(chain.links.size(), 0.0);
  for (std::uint64_t s = 0; s < samples; ++s) {
    for (std::size_t i = 0; i < chain.links.size(); ++i)
      errors[i] = chain.links[i].joint_error ? chain.links[i].joint_error->sample(rng) : 0.0;
    visit(chain.end_pose(errors));
  }
}

/// Pearson's chi-square of observed counts against expected probabilities (bins with expected
/// count below kMinExpected are pooled into one), converted to a standard normal deviate by the
/// Wilson-Hilferty transformation.
struct ChiSquare {
  double statistic = 0.0;
  int dof = 0;
  double z = 0.0;
};
ChiSquare chi_square(const std::vector<double>& observed, const std::vector<double>& probability,
                     double samples) {
  constexpr double kMinExpected = 20.0;  // the chi-square approximation needs large cells
  ChiSquare out;
  double pooled_observed = 0.0, pooled_expected = 0.0;
  int bins = 0;
  for (std::size_t i = 0; i < observed.size(); ++i) {
    const double expected = probability[i] * samples;
    if (expected < kMinExpected) {
      pooled_observed += observed[i];
      pooled_expected += expected;
      continue;
    }
    out.statistic += (observed[i] - expected) * (observed[i] - expected) / expected;
    ++bins;
  }
  if (pooled_expected > 0.0) {
    out.statistic += (pooled_observed - pooled_expected) * (pooled_observed - pooled_expected) /
                     std::max(pooled_expected, 1.0);
    ++bins;
  }
  out.dof = bins - 1;
  const double k = out.dof;
  out.z = (std::cbrt(out.statistic / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
  std::printf("  chi-square %.1f on %d dof (Wilson-Hilferty z = %.2f, %.0f samples)\n",
              out.statistic, out.dof, out.z, samples);
  return out;
}
/// p = 1e-4 one-sided: a correct density fails once in 10^4 seeds; the tests use fixed seeds.
constexpr double kChiSquareZ = 3.72;

/// Singular radii of a canonical 3R arm's position marginal (around the canonical base): the
/// workspace boundary l3 + l1 + l2 and the circles where the wrist can reach distance l1 + l2 or
/// |l1 - l2| with link 3 along the radius.
std::vector<double> radial_edges(const CanonicalChain& c, int per_interval) {
  const double l1 = c.joints[0].length, l2 = c.joints[1].length, l3 = c.joints[2].length;
  const double a = std::abs(l1 - l2), b = l1 + l2, reach = l1 + l2 + l3;
  std::vector<double> singular{0.0, reach, std::abs(b - l3), l3 + a, std::abs(l3 - a)};
  std::sort(singular.begin(), singular.end());
  singular.erase(std::unique(singular.begin(), singular.end(),
                             [](double u, double v) { return std::abs(u - v) < 1e-12; }),
                 singular.end());
  std::vector<double> edges;
  for (std::size_t i = 0; i + 1 < singular.size(); ++i)
    for (int k = 0; k < per_interval; ++k)
      edges.push_back(singular[i] + (singular[i + 1] - singular[i]) * k / per_interval);
  edges.push_back(singular.back());
  return edges;
}

// ----- canonical form --------------------------------------------------------------------------
SE2Chain general_arm() {
  SE2Chain chain;
  chain.base = SE2(0.3, -0.2, 20 * deg);
  chain.tool = SE2(0.1, 0.05, 15 * deg);
  chain.links = {{0.8, 25 * deg, wn(30)},
                 {0.5, -40 * deg, nullptr},
                 {0.6, 60 * deg, von_mises(4.0)},
                 {0.45, 10 * deg, wn(35)}};
  return chain;
}

TEST(CanonicalChain, ReproducesTheChainsEndPoses) {
  const SE2Chain chain = general_arm();
  const CanonicalChain c = kinerr::canonical_chain(chain);
  ASSERT_EQ(c.joints.size(), 3u);
  kinerr::Rng rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<double> errors(chain.links.size(), 0.0);
    for (auto& e : errors) e = (rng.uniform() - 0.5) * 2 * pi;
    SE2 g = c.base;
    for (const auto& joint : c.joints)
      g = g * SE2::rotation(joint.nominal + errors[joint.link_index]) *
          SE2::translation(joint.length, 0.0);
    g = g * SE2::rotation(c.final_rotation);
    const SE2 expected = chain.end_pose(errors);
    constexpr double kRounding = 1e-12;  // a dozen rotations and translations of unit size
    EXPECT_NEAR(g.x(), expected.x(), kRounding);
    EXPECT_NEAR(g.y(), expected.y(), kRounding);
    EXPECT_NEAR(kinerr::wrap_angle(g.theta() - expected.theta()), 0.0, kRounding);
  }
}

// ----- 2R position density against Monte Carlo ------------------------------------------------
TEST(ExactPosition, TwoLinkArmMatchesMonteCarloByChiSquare) {
  auto arm = [](double stddev_deg) {
    SE2Chain chain;
    chain.base = SE2(0.1, 0.2, 30 * deg);
    chain.tool = SE2(0.05, 0.02, 0.0);
    chain.links = {{0.7, 20 * deg, wn(stddev_deg)}, {0.4, 70 * deg, von_mises(8.0)}};
    return chain;
  };
  const SE2Chain chain = arm(25.0);
  const SE2ExactDensity exact(chain);
  const CanonicalChain& c = exact.canonical();
  const double l1 = c.joints[0].length, l2 = c.joints[1].length;
  const double a = std::abs(l1 - l2), b = l1 + l2;
  // Radial bins uniform in t, r = a + (b - a)(1 - cos t)/2: the density's 1/sqrt((b - r)(r - a))
  // at both ends of the annulus cancels against dr/dt, so each bin integrand is smooth.
  constexpr int kT = 12, kPhi = 24, kNodes = 4;
  std::vector<double> gx, gw;
  gauss_legendre(kNodes, gx, gw);
  auto bin_probabilities = [&](const SE2ExactDensity& density) {
    std::vector<double> probability(kT * kPhi, 0.0);
    for (int it = 0; it < kT; ++it)
      for (int ip = 0; ip < kPhi; ++ip)
        for (int i = 0; i < kNodes; ++i)
          for (int k = 0; k < kNodes; ++k) {
            const double t = pi * (it + 0.5 + 0.5 * gx[i]) / kT;
            const double phi = 2 * pi * (ip + 0.5 + 0.5 * gx[k]) / kPhi - pi;
            const double r = a + 0.5 * (b - a) * (1.0 - std::cos(t));
            const double dr_dt = 0.5 * (b - a) * std::sin(t);
            const SE2 world = c.base * SE2(r * std::cos(phi), r * std::sin(phi), 0.0);
            probability[static_cast<std::size_t>(it * kPhi + ip)] +=
                gw[i] * gw[k] * (0.5 * pi / kT) * (pi / kPhi) *
                density.position(world.x(), world.y()) * r * dr_dt;
          }
    return probability;
  };
  const std::vector<double> probability = bin_probabilities(exact);
  double mass = 0.0;
  for (double p : probability) mass += p;
  constexpr double kMassTolerance = 1e-6;  // 4-point Gauss per bin on smooth integrands
  EXPECT_NEAR(mass, 1.0, kMassTolerance);

  constexpr std::uint64_t kSamples = 2'000'000;
  std::vector<double> counts(probability.size(), 0.0);
  const SE2 base_inverse = c.base.inverse();
  draw_end_poses(chain, kSamples, 11, [&](const SE2& g) {
    const SE2 local = base_inverse * g;
    const double r = std::clamp(local.r(), a, b);
    const double t = std::acos(std::clamp(1.0 - 2.0 * (r - a) / (b - a), -1.0, 1.0));
    const int it = std::min(kT - 1, static_cast<int>(t / pi * kT));
    const int ip = std::min(kPhi - 1, static_cast<int>((local.phi() + pi) / (2 * pi) * kPhi));
    counts[static_cast<std::size_t>(it * kPhi + ip)] += 1.0;
  });
  const ChiSquare x2 = chi_square(counts, probability, kSamples);
  EXPECT_LT(x2.z, kChiSquareZ) << "chi2 = " << x2.statistic << " on " << x2.dof << " dof";
  EXPECT_GT(x2.dof, 100);
  // Power: the density of a joint-1 error 4 % wider must be rejected by a wide margin.
  const ChiSquare wrong =
      chi_square(counts, bin_probabilities(SE2ExactDensity(arm(26.0))), kSamples);
  constexpr double kRejected = 10.0;
  EXPECT_GT(wrong.z, kRejected);
}

// ----- 3R position marginal against Monte Carlo -----------------------------------------------
void check_three_link_marginal(const SE2Chain& chain, std::uint64_t seed) {
  const SE2ExactDensity exact(chain);
  const CanonicalChain& c = exact.canonical();
  ASSERT_EQ(c.position_joints(), 3u);
  const std::vector<double> edges = radial_edges(c, 6);
  constexpr int kPhi = 32, kRadialNodes = 8, kAngularNodes = 4;
  std::vector<double> rx, rw, ax, aw;
  gauss_legendre(kRadialNodes, rx, rw);
  gauss_legendre(kAngularNodes, ax, aw);
  const int bins_r = static_cast<int>(edges.size()) - 1;
  std::vector<double> probability(static_cast<std::size_t>(bins_r * kPhi), 0.0);
  for (int ir = 0; ir < bins_r; ++ir) {
    const double lo = edges[static_cast<std::size_t>(ir)],
                 h = edges[static_cast<std::size_t>(ir) + 1] - lo;
    for (int ip = 0; ip < kPhi; ++ip)
      for (int i = 0; i < kRadialNodes; ++i)
        for (int k = 0; k < kAngularNodes; ++k) {
          // r = lo + h (3 tau^2 - 2 tau^3): dr/dtau vanishes at both bin edges, where the
          // marginal may jump or diverge logarithmically.
          const double tau = 0.5 * (1.0 + rx[i]);
          const double r = lo + h * tau * tau * (3.0 - 2.0 * tau);
          const double dr = h * 6.0 * tau * (1.0 - tau) * 0.5;
          const double phi = 2 * pi * (ip + 0.5 + 0.5 * ax[k]) / kPhi - pi;
          const SE2 world = c.base * SE2(r * std::cos(phi), r * std::sin(phi), 0.0);
          probability[static_cast<std::size_t>(ir * kPhi + ip)] +=
              rw[i] * aw[k] * dr * (pi / kPhi) * exact.position(world.x(), world.y()) * r;
        }
  }
  double mass = 0.0;
  for (double p : probability) mass += p;
  constexpr double kMassTolerance = 2e-5;  // 8-point rule on bins touching log singularities
  EXPECT_NEAR(mass, 1.0, kMassTolerance);

  constexpr std::uint64_t kSamples = 4'000'000;
  std::vector<double> counts(probability.size(), 0.0);
  const SE2 base_inverse = c.base.inverse();
  draw_end_poses(chain, kSamples, seed, [&](const SE2& g) {
    const SE2 local = base_inverse * g;
    const auto upper = std::upper_bound(edges.begin(), edges.end(), local.r());
    const int ir = std::clamp(static_cast<int>(upper - edges.begin()) - 1, 0, bins_r - 1);
    const int ip = std::min(kPhi - 1, static_cast<int>((local.phi() + pi) / (2 * pi) * kPhi));
    counts[static_cast<std::size_t>(ir * kPhi + ip)] += 1.0;
  });
  const ChiSquare x2 = chi_square(counts, probability, kSamples);
  EXPECT_LT(x2.z, kChiSquareZ) << "chi2 = " << x2.statistic << " on " << x2.dof << " dof";
  EXPECT_GT(x2.dof, 100);
}

TEST(ExactPosition, PaperArmMatchesMonteCarloByChiSquare) {
  check_three_link_marginal(kinerr::paper_chain(0.3, 3), 21);
}

TEST(ExactPosition, GeneralArmWithBaseToolAndExactJointMatchesMonteCarlo) {
  check_three_link_marginal(general_arm(), 22);
}

// ----- 3R marginal against an independent quadrature ------------------------------------------
/// Density of the end point of the 2R sub-arm (joints 2, 3) at y in joint 2's frame: the closed
/// form, written out here independently of the library.
double two_link_density(double l2, double l3, double nu2, double nu3,
                        const kinerr::AngleErrorModel& f2, const kinerr::AngleErrorModel& f3,
                        double yx, double yy) {
  const double d2 = yx * yx + yy * yy;
  const double c = (d2 - l2 * l2 - l3 * l3) / (2 * l2 * l3);
  if (!(c > -1.0 && c < 1.0)) return 0.0;
  double sum = 0.0;
  for (const double s : {1.0, -1.0}) {
    const double q3 = s * std::acos(c);
    const double q2 = std::atan2(yy, yx) - std::atan2(l3 * std::sin(q3), l2 + l3 * std::cos(q3));
    sum += f2.pdf(q2 - nu2) * f3.pdf(q3 - nu3);
  }
  return sum / (l2 * l3 * std::sqrt(1.0 - c * c));
}

/// p(X) = int f1(q1 - nu1) p_23(R(-q1) (X - l1 e^{i q1})) dq1, split at the shoulder angles where
/// |X - l1 e^{i q1}| = l2 + l3 or |l2 - l3| and integrated with the cosine substitution on each
/// piece (which removes the inverse-square-root ends).
double shoulder_conditioned(const CanonicalChain& c, double x, double y) {
  const auto& j = c.joints;
  const double l1 = j[0].length, l2 = j[1].length, l3 = j[2].length;
  const double r = std::hypot(x, y), phi = std::atan2(y, x);
  std::vector<double> cuts{phi - pi, phi + pi};
  for (const double dist : {l2 + l3, std::abs(l2 - l3)}) {
    const double cosine = (r * r + l1 * l1 - dist * dist) / (2 * r * l1);
    if (cosine > -1.0 && cosine < 1.0) {
      cuts.push_back(phi + std::acos(cosine));
      cuts.push_back(phi - std::acos(cosine));
    }
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> gx, gw;
  gauss_legendre(200, gx, gw);
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double lo = cuts[k], hi = cuts[k + 1];
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double t = 0.5 * pi * (1.0 + gx[i]);
      const double q1 = lo + 0.5 * (hi - lo) * (1.0 - std::cos(t));
      const double dq = 0.5 * (hi - lo) * std::sin(t) * 0.5 * pi * gw[i];
      const double cx = x - l1 * std::cos(q1), cy = y - l1 * std::sin(q1);
      const double yx = std::cos(q1) * cx + std::sin(q1) * cy,
                   yy = -std::sin(q1) * cx + std::cos(q1) * cy;
      total +=
          dq * j[0].model->pdf(q1 - j[0].nominal) *
          two_link_density(l2, l3, j[1].nominal, j[2].nominal, *j[1].model, *j[2].model, yx, yy);
    }
  }
  return total;
}

TEST(ExactPosition, ThreeLinkMarginalAgreesWithShoulderConditioning) {
  for (const SE2Chain& chain :
       {kinerr::paper_chain(0.1, 3), kinerr::paper_chain(0.3, 3), general_arm()}) {
    const SE2ExactDensity exact(chain);
    const CanonicalChain& c = exact.canonical();
    const std::vector<double> singular = radial_edges(c, 1);
    kinerr::Rng rng(5);
    for (int trial = 0; trial < 40; ++trial) {
      const double rr = c.reach() * std::sqrt(rng.uniform()), ph = 2 * pi * rng.uniform();
      // Within a few hundredths of a singular circle two cuts of the reference nearly coincide
      // and its fixed rules lose accuracy (the library's substitution does not); skip those.
      constexpr double kClearance = 0.02;
      if (std::any_of(singular.begin(), singular.end(),
                      [&](double s) { return std::abs(rr - s) < kClearance; }))
        continue;
      const double x = rr * std::cos(ph), y = rr * std::sin(ph);
      const double reference = shoulder_conditioned(c, x, y);
      // The reference's 200-point rules per piece agree with their 1600-point versions to
      // ~1e-11 relative at such points.
      constexpr double kAgreement = 1e-9;
      EXPECT_TRUE(RelativelyNear(exact.canonical_position(x, y), reference, kAgreement, 1e-6))
          << "at (" << x << ", " << y << ")";
    }
  }
}

TEST(ExactPosition, VanishingLastLinkApproachesTheTwoLinkDensity) {
  SE2Chain two;
  two.links = {{0.9, 10 * deg, wn(15)}, {0.6, 50 * deg, wn(25)}};
  SE2Chain three = two;
  // The 3R density is the 2R one shifted by about l3 E[e^{i theta}] (the link-3 direction and
  // the shoulder and elbow angles are correlated through f3), a relative change of order
  // l3 |grad ln p| <= 1e-9 x 1e3 here.
  constexpr double kTiny = 1e-9;
  three.links.push_back({kTiny, 0.0, wn(30)});
  const SE2ExactDensity p2(two), p3(three);
  kinerr::Rng rng(9);
  for (int trial = 0; trial < 30; ++trial) {
    const double rr = 0.35 + 1.1 * rng.uniform(), ph = 2 * pi * rng.uniform();
    constexpr double kAgreement = 1e-6;
    EXPECT_TRUE(RelativelyNear(p3.position(rr * std::cos(ph), rr * std::sin(ph)),
                               p2.position(rr * std::cos(ph), rr * std::sin(ph)), kAgreement,
                               1e-8));
  }
}

// ----- 3R full density against Monte Carlo ----------------------------------------------------
TEST(ExactFull, GeneralArmMatchesMonteCarloByChiSquare) {
  SE2Chain chain;
  chain.base = SE2(-0.2, 0.1, -15 * deg);
  chain.tool = SE2(0.1, -0.05, 25 * deg);
  chain.links = {
      {0.7, 30 * deg, wn(20)}, {0.55, 45 * deg, von_mises(6.0)}, {0.4, -30 * deg, wn(30)}};
  const SE2ExactDensity exact(chain);
  ASSERT_TRUE(exact.has_full_density());
  const CanonicalChain& c = exact.canonical();
  const double l1 = c.joints[0].length, l2 = c.joints[1].length, l3 = c.joints[2].length;
  const double a = std::abs(l1 - l2), b = l1 + l2;
  // Coordinates (t, beta, theta): canonical orientation theta, wrist w = position - l3 e^{i theta}
  // at polar (d, beta) with d = a + (b - a)(1 - cos t)/2. dx dy dtheta = d dd dbeta dtheta, and
  // dd/dt cancels the density's 1/sqrt((b^2 - d^2)(d^2 - a^2)).
  constexpr int kT = 8, kBeta = 12, kTheta = 12, kNodes = 4;
  std::vector<double> gx, gw;
  gauss_legendre(kNodes, gx, gw);
  const SE2 final_rotation = SE2::rotation(c.final_rotation);
  std::vector<double> probability(kT * kBeta * kTheta, 0.0);
  for (int it = 0; it < kT; ++it)
    for (int ib = 0; ib < kBeta; ++ib)
      for (int ih = 0; ih < kTheta; ++ih)
        for (int i = 0; i < kNodes; ++i)
          for (int k = 0; k < kNodes; ++k)
            for (int m = 0; m < kNodes; ++m) {
              const double t = pi * (it + 0.5 + 0.5 * gx[i]) / kT;
              const double beta = 2 * pi * (ib + 0.5 + 0.5 * gx[k]) / kBeta - pi;
              const double theta = 2 * pi * (ih + 0.5 + 0.5 * gx[m]) / kTheta - pi;
              const double d = a + 0.5 * (b - a) * (1.0 - std::cos(t));
              const double dd_dt = 0.5 * (b - a) * std::sin(t);
              const SE2 canonical_pose(d * std::cos(beta) + l3 * std::cos(theta),
                                       d * std::sin(beta) + l3 * std::sin(theta), theta);
              const SE2 world = c.base * canonical_pose * final_rotation;
              probability[static_cast<std::size_t>((it * kBeta + ib) * kTheta + ih)] +=
                  gw[i] * gw[k] * gw[m] * (0.5 * pi / kT) * (pi / kBeta) * (pi / kTheta) * d *
                  dd_dt * exact.full(world.x(), world.y(), world.theta());
            }
  double mass = 0.0;
  for (double p : probability) mass += p;
  constexpr double kMassTolerance = 1e-6;  // 4^3-point Gauss per bin on smooth integrands
  EXPECT_NEAR(mass, 1.0, kMassTolerance);

  constexpr std::uint64_t kSamples = 4'000'000;
  std::vector<double> counts(probability.size(), 0.0);
  const SE2 base_inverse = c.base.inverse();
  const SE2 final_inverse = final_rotation.inverse();
  draw_end_poses(chain, kSamples, 31, [&](const SE2& g) {
    const SE2 local = base_inverse * g * final_inverse;
    const double wx = local.x() - l3 * std::cos(local.theta()),
                 wy = local.y() - l3 * std::sin(local.theta());
    const double d = std::clamp(std::hypot(wx, wy), a, b);
    const double t = std::acos(std::clamp(1.0 - 2.0 * (d - a) / (b - a), -1.0, 1.0));
    const int it = std::min(kT - 1, static_cast<int>(t / pi * kT));
    const int ib =
        std::min(kBeta - 1, static_cast<int>((std::atan2(wy, wx) + pi) / (2 * pi) * kBeta));
    const int ih = std::min(kTheta - 1, static_cast<int>((local.theta() + pi) / (2 * pi) * kTheta));
    counts[static_cast<std::size_t>((it * kBeta + ib) * kTheta + ih)] += 1.0;
  });
  const ChiSquare x2 = chi_square(counts, probability, kSamples);
  EXPECT_LT(x2.z, kChiSquareZ) << "chi2 = " << x2.statistic << " on " << x2.dof << " dof";
  EXPECT_GT(x2.dof, 200);
}

// ----- orientation, rigid motions, grids, refusals --------------------------------------------
TEST(ExactOrientation, IsTheConvolutionOfTheJointDensities) {
  SE2Chain chain;
  chain.base = SE2(0.0, 0.0, 10 * deg);
  chain.tool = SE2(0.1, 0.0, -5 * deg);
  chain.links = {{1.0, 30 * deg, wn(10)}, {0.8, 20 * deg, wn(20)}, {0.5, -40 * deg, wn(15)}};
  const SE2ExactDensity exact(chain);
  // Wrapped normals add: the end angle is wrapped normal with variance sum s_i^2 around the sum
  // of the nominal angles and the base and tool rotations.
  const auto sum = kinerr::WrappedNormal::standard(std::sqrt(10.0 * 10 + 20 * 20 + 15 * 15) * deg);
  const double mean = (10 + 30 + 20 - 40 - 5) * deg;
  for (double theta = -pi; theta < pi; theta += 0.1) {
    constexpr double kSeriesAccuracy = 1e-13;  // coefficients summed down to 1e-17
    EXPECT_NEAR(exact.orientation(theta), sum.pdf(theta - mean), kSeriesAccuracy);
  }
}

TEST(ExactDensity, BaseAndToolActAsRigidMotions) {
  SE2Chain plain;
  plain.links = {{0.7, 30 * deg, wn(20)}, {0.55, 45 * deg, wn(25)}, {0.4, -30 * deg, wn(30)}};
  SE2Chain moved = plain;
  moved.base = SE2(0.4, -0.3, 35 * deg);
  moved.tool = SE2(0.0, 0.0, 50 * deg);  // a pure rotation: the position density is unchanged
  const SE2ExactDensity p(plain), q(moved);
  kinerr::Rng rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const SE2 g(rng.uniform() * 2 - 1, rng.uniform() * 2 - 1, (rng.uniform() * 2 - 1) * pi);
    const SE2 h = moved.base * g * moved.tool;
    constexpr double kRounding = 1e-12;  // the same arithmetic on rotated coordinates
    EXPECT_TRUE(
        RelativelyNear(q.position(h.x(), h.y()), p.position(g.x(), g.y()), kRounding, 1e-12));
    EXPECT_TRUE(RelativelyNear(q.full(h.x(), h.y(), h.theta()), p.full(g.x(), g.y(), g.theta()),
                               kRounding, 1e-12));
  }
}

TEST(ExactDensity, GridsCarryPointValuesAndTheMethodName) {
  const SE2ExactDensity exact(kinerr::paper_chain(0.1, 3));
  const kinerr::GridDensity grid = kinerr::make_cartesian_grid(-3.2, 3.2, 16, "m");
  const kinerr::GridDensity d = exact.on_grid(grid);
  EXPECT_EQ(d.method, "exact");
  EXPECT_EQ(d.sampling, "point values");
  for (std::size_t i = 0; i < grid.axes[0].count; ++i)
    for (std::size_t k = 0; k < grid.axes[1].count; ++k)
      EXPECT_EQ(d.values[i * grid.axes[1].count + k],
                exact.position(grid.axes[0].value(i), grid.axes[1].value(k)));
  const kinerr::GridDensity o = exact.on_grid(kinerr::make_orientation_grid(36));
  EXPECT_EQ(o.values[5], exact.orientation(o.axes[0].value(5)));
}

TEST(ExactDensity, RefusesChainsWithoutAClosedForm) {
  using kinerr::InvalidInput;
  SE2Chain one;
  one.links = {{1.0, 0.0, wn(10)}, {1.0, 0.0, nullptr}};
  EXPECT_THROW(SE2ExactDensity{one}, InvalidInput);
  EXPECT_THROW(SE2ExactDensity{kinerr::paper_chain(0.1, 4)}, InvalidInput);
  SE2Chain zero_first;
  zero_first.links = {{0.0, 0.0, wn(10)}, {1.0, 0.0, wn(10)}, {1.0, 0.0, wn(10)}};
  EXPECT_THROW(SE2ExactDensity{zero_first}, InvalidInput);
  SE2Chain two;
  two.links = {{1.0, 0.0, wn(10)}, {1.0, 0.0, wn(10)}};
  const SE2ExactDensity exact_two(two);
  EXPECT_FALSE(exact_two.has_full_density());
  EXPECT_THROW(exact_two.full(0.5, 0.5, 0.0), InvalidInput);
  SE2Chain with_length_error = kinerr::paper_chain(0.1, 3);
  with_length_error.links[1].length_error = std::make_shared<kinerr::NormalLengthError>(0.01);
  EXPECT_THROW(SE2ExactDensity{with_length_error}, InvalidInput);
  EXPECT_THROW(SE2ExactDensity(kinerr::paper_chain(0.1, 3), kinerr::ExactOptions{0.0, 1}),
               InvalidInput);
  EXPECT_THROW(SE2ExactDensity(kinerr::paper_chain(0.1, 3), kinerr::ExactOptions{1e-10, -1}),
               InvalidInput);
}

}  // namespace
