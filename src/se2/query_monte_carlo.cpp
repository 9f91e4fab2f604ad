// The queries' Monte Carlo counterparts (monte_carlo_queries(), kinerr/se2/queries.hpp).
#include "kinerr/se2/queries.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>

#include "core/parallel_for.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/random.hpp"

namespace kinerr {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Monte Carlo

namespace {

/// Sums of one block of draws.
/// The moment sums of one batch of draws: the moments' standard errors come from the spread of
/// the batch values.
struct MomentSums {
  std::uint64_t draws = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, s_one_minus_cos = 0, s_sin = 0;
};

/// Draws per batch of the moments' standard errors: 16 batches per block, so that a run of one
/// or two blocks still has enough batches for their spread to estimate the error (with batches
/// of whole blocks, 10^5 draws gave two batches and standard errors ~100x too small).
inline constexpr std::uint64_t kMomentBatchSize = kMonteCarloBlockSize / 16;

struct BlockSums {
  std::uint64_t draws = 0;
  std::vector<std::uint64_t> disc, joint, radii;
  std::uint64_t in_disc = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;  // z = x - x0 (world), within R
  double s_one_minus_cos = 0, s_sin = 0;
  std::vector<MomentSums> batches;
};

}  // namespace

QueryMonteCarlo monte_carlo_queries(std::span<const SE2FactorPtr> factors, const QuerySpec& spec,
                                    const QueryAnswers& answers, const MonteCarloOptions& options) {
  if (options.samples == 0) throw InvalidInput("monte_carlo.samples", "must be at least 1");
  const auto start = Clock::now();
  const std::uint64_t block = kMonteCarloBlockSize;
  const std::uint64_t blocks = (options.samples + block - 1) / block;
  const Eigen::Vector2d x0 = spec.target.translation();
  const double theta0 = spec.target.theta();
  const SE2 inverse = answers.frame.inverse();
  const std::size_t n = answers.hdr_grid.axes.size() == 2 ? answers.hdr_grid.axes[0].count : 0;
  const double hdr_lo =
      n ? answers.hdr_grid.axes[0].start - 0.5 * answers.hdr_grid.axes[0].step : 0.0;
  const double hdr_step = n ? answers.hdr_grid.axes[0].step : 1.0;

  std::vector<BlockSums> sums(blocks);
  std::vector<char> fixed_factor(factors.size());
  std::vector<SE2> fixed_pose(factors.size());
  std::vector<double> fixed_cos(factors.size()), fixed_sin(factors.size());
  for (std::size_t k = 0; k < factors.size(); ++k) {
    fixed_factor[k] = factors[k]->deterministic();
    fixed_pose[k] = factors[k]->nominal();
    fixed_cos[k] = std::cos(fixed_pose[k].theta());
    fixed_sin[k] = std::sin(fixed_pose[k].theta());
  }
  std::mutex hist_mutex;
  std::vector<std::uint64_t> histogram(n * n, 0);
  std::vector<double> eps2;
  for (double e : spec.eps) eps2.push_back(e * e);
  std::vector<double> radii2;
  for (const auto& r : answers.radii) radii2.push_back(r.radius * r.radius);

  const std::size_t threads =
      std::min<std::size_t>(blocks, static_cast<std::size_t>(resolve_threads(options.threads)));
  std::atomic<std::uint64_t> next{0};
  // One loop index per thread: each takes blocks until none are left.
  detail::parallel_for(threads, static_cast<int>(threads), [&](std::size_t) {
    std::vector<std::uint64_t> local_histogram(n * n, 0);
    for (;;) {
      const std::uint64_t b = next++;
      if (b >= blocks) break;
      BlockSums s;
      s.disc.assign(spec.eps.size(), 0);
      s.joint.assign(spec.eps.size() * spec.delta.size(), 0);
      s.radii.assign(radii2.size(), 0);
      Rng rng = Rng::stream(options.seed, b);
      const std::uint64_t draws = std::min(block, options.samples - b * block);
      s.draws = draws;
      s.batches.resize((draws + kMomentBatchSize - 1) / kMomentBatchSize);
      for (std::uint64_t i = 0; i < draws; ++i) {
        // The running product as position, rotation (cos, sin) and angle: one sincos per
        // random rotation, none for the fixed factors (precomputed).
        double px = 0.0, py = 0.0, c = 1.0, sn = 0.0, angle = 0.0;
        for (std::size_t k = 0; k < factors.size(); ++k) {
          const bool fixed = fixed_factor[k];
          const SE2 h = fixed ? fixed_pose[k] : factors[k]->sample(rng);
          px += c * h.x() - sn * h.y();
          py += sn * h.x() + c * h.y();
          if (h.theta() != 0.0) {
            const double hc = fixed ? fixed_cos[k] : std::cos(h.theta()),
                         hs = fixed ? fixed_sin[k] : std::sin(h.theta());
            const double nc = c * hc - sn * hs;
            sn = sn * hc + c * hs;
            c = nc;
            angle += h.theta();
          }
        }
        const SE2 g(px, py, angle);
        const double zx = g.x() - x0.x(), zy = g.y() - x0.y();
        const double d2 = zx * zx + zy * zy;
        const Eigen::Vector2d local = inverse.act(g.translation());
        const double dt = wrap_angle(g.theta() - theta0);
        for (std::size_t e = 0; e < eps2.size(); ++e) {
          if (d2 < eps2[e]) {
            ++s.disc[e];
            for (std::size_t d = 0; d < spec.delta.size(); ++d)
              if (std::abs(dt) < spec.delta[d]) ++s.joint[e * spec.delta.size() + d];
          }
        }
        for (std::size_t r = 0; r < radii2.size(); ++r) s.radii[r] += d2 < radii2[r];
        {
          ++s.in_disc;
          s.sx += zx;
          s.sy += zy;
          s.sxx += zx * zx;
          s.sxy += zx * zy;
          s.syy += zy * zy;
        }
        const double half = std::sin(0.5 * dt);
        s.s_one_minus_cos += 2.0 * half * half;
        s.s_sin += std::sin(dt);
        MomentSums& m = s.batches[i / kMomentBatchSize];
        ++m.draws;
        m.sx += zx;
        m.sy += zy;
        m.sxx += zx * zx;
        m.sxy += zx * zy;
        m.syy += zy * zy;
        m.s_one_minus_cos += 2.0 * half * half;
        m.s_sin += std::sin(dt);
        if (n) {
          const Eigen::Vector2d u = local - answers.hdr_origin;
          const double fi = (u.x() - hdr_lo) / hdr_step, fj = (u.y() - hdr_lo) / hdr_step;
          if (fi >= 0.0 && fj >= 0.0 && fi < static_cast<double>(n) && fj < static_cast<double>(n))
            ++local_histogram[static_cast<std::size_t>(fi) * n + static_cast<std::size_t>(fj)];
        }
      }
      sums[b] = std::move(s);
    }
    std::lock_guard<std::mutex> lock(hist_mutex);
    for (std::size_t i = 0; i < local_histogram.size(); ++i) histogram[i] += local_histogram[i];
  });

  // Combine in block order.
  QueryMonteCarlo mc;
  mc.samples = options.samples;
  mc.seed = options.seed;
  const double total = static_cast<double>(options.samples);
  auto binomial = [&](std::uint64_t count) {
    const double p = static_cast<double>(count) / total;
    return Estimate{p, std::sqrt(std::max(p * (1.0 - p), 1.0 / total) / total)};
  };
  std::vector<std::uint64_t> disc(spec.eps.size(), 0),
      joint(spec.eps.size() * spec.delta.size(), 0), radii(radii2.size(), 0);
  std::uint64_t in_disc = 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0, somc = 0, ssin = 0;
  for (const auto& s : sums) {
    for (std::size_t i = 0; i < disc.size(); ++i) disc[i] += s.disc[i];
    for (std::size_t i = 0; i < joint.size(); ++i) joint[i] += s.joint[i];
    for (std::size_t i = 0; i < radii.size(); ++i) radii[i] += s.radii[i];
    in_disc += s.in_disc;
    sx += s.sx, sy += s.sy, sxx += s.sxx, sxy += s.sxy, syy += s.syy;
    somc += s.s_one_minus_cos, ssin += s.s_sin;
  }
  for (auto c : disc) mc.disc.push_back(binomial(c));
  for (auto c : joint) mc.joint.push_back(binomial(c));
  for (auto c : radii) mc.radii.push_back(binomial(c));

  // Moments: values from all draws, standard errors from the spread of the block values.
  struct Stat {
    double mx, my, cxx, cxy, cyy, omc, sn;
  };
  auto stat_of = [&](double n_in, double ax, double ay, double axx, double axy, double ayy,
                     double n_all, double omc, double sn) {
    const double mx = ax / n_in, my = ay / n_in;
    return Stat{
        x0.x() + mx, x0.y() + my, axx / n_in - mx * mx, axy / n_in - mx * my, ayy / n_in - my * my,
        omc / n_all, sn / n_all};
  };
  const Stat all = stat_of(static_cast<double>(std::max<std::uint64_t>(in_disc, 1)), sx, sy, sxx,
                           sxy, syy, total, somc, ssin);
  std::vector<Stat> per_block;
  for (const auto& s : sums)
    for (const MomentSums& m : s.batches)
      if (m.draws > 1)
        per_block.push_back(stat_of(static_cast<double>(m.draws), m.sx, m.sy, m.sxx, m.sxy, m.syy,
                                    static_cast<double>(m.draws), m.s_one_minus_cos, m.s_sin));
  auto batch_error = [&](double Stat::*member) {
    const double b = static_cast<double>(per_block.size());
    if (b < 2) return 0.0;
    double mean = 0.0, var = 0.0;
    for (const auto& s : per_block) mean += s.*member;
    mean /= b;
    for (const auto& s : per_block) var += (s.*member - mean) * (s.*member - mean);
    return std::sqrt(var / (b - 1.0) / b);
  };
  mc.mean_x = {all.mx, batch_error(&Stat::mx)};
  mc.mean_y = {all.my, batch_error(&Stat::my)};
  mc.cov_xx = {all.cxx, batch_error(&Stat::cxx)};
  mc.cov_xy = {all.cxy, batch_error(&Stat::cxy)};
  mc.cov_yy = {all.cyy, batch_error(&Stat::cyy)};
  mc.orientation_one_minus_cos = {all.omc, batch_error(&Stat::omc)};
  mc.orientation_sin = {all.sn, batch_error(&Stat::sn)};

  // HDR: the Monte Carlo mass of the cells the Fourier method put in each region.
  if (n) {
    std::vector<std::size_t> order(n * n);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return answers.hdr_grid.values[x] > answers.hdr_grid.values[y];
    });
    for (const auto& h : answers.hdr) {
      std::uint64_t count = 0;
      for (std::size_t c = 0; c < h.cells; ++c) count += histogram[order[c]];
      mc.hdr.push_back(binomial(count));
      mc.hdr_fourier_mass.push_back({h.mass, 0.0});
    }
  }
  mc.seconds = seconds_since(start);
  return mc;
}

}  // namespace kinerr
