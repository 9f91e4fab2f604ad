#include "kinerr/se2/sampling.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>
#include <string>

#include "core/parallel_for.hpp"
#include "core/sincos.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/se2/factorize.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double two_pi = 2.0 * std::numbers::pi;

/// An SE(2) element kept as translation and the rotation's (cos, sin), so that composing needs
/// no trigonometry.
struct Frame {
  double x = 0.0, y = 0.0, c = 1.0, s = 0.0;
};

inline Frame to_frame(const SE2& g) {
  double s, c;
  detail::sincos_fast(g.theta(), s, c);
  return {g.x(), g.y(), c, s};
}

/// (a, A)(b, B) = (a + A b, A B).
inline Frame compose(const Frame& a, const Frame& b) {
  return {a.x + a.c * b.x - a.s * b.y, a.y + a.s * b.x + a.c * b.y, a.c * b.c - a.s * b.s,
          a.s * b.c + a.c * b.s};
}

struct Drawn {
  double x, y, angle;
};

/// One random element of the product: a factor, or (for monte_carlo(chain)) a joint rotation
/// R(theta0 + e) with e drawn from its model directly.
struct RandomItem {
  const SE2Factor* factor = nullptr;
  const AngleErrorModel* joint = nullptr;
  double nominal_angle = 0.0;
  /// For a wrapped-normal joint: its standard deviation, to draw stddev * rng.normal() here.
  /// That is WrappedNormal::sample() without the wrap to [-pi, pi), which changes neither cos nor
  /// sin of the angle and would cost an fmod per draw (the draws stay the same; the test
  /// DrawsFollowTheDocumentedOrder replays them through WrappedNormal::sample()).
  double normal_stddev = 0.0;

  /// One draw as (x, y, angle); the trigonometry is left to the caller, so that a batch of draws
  /// (serial, through the generator) is not slowed down by it.
  Drawn draw(Rng& rng) const {
    if (normal_stddev > 0.0) return {0.0, 0.0, nominal_angle + normal_stddev * rng.normal()};
    if (joint) return {0.0, 0.0, nominal_angle + joint->sample(rng)};
    const SE2 g = factor->sample(rng);
    return {g.x(), g.y(), g.theta()};
  }
};

/// The product g_1 ... g_K rewritten as lead * (h_1 tail_1) * (h_2 tail_2) ..., where h_j are the
/// random elements and lead / tail_j the products of the deterministic ones around them.
struct ChainPlan {
  Frame lead;
  std::vector<RandomItem> random;
  std::vector<Frame> tails;

  /// Where the next deterministic element is multiplied in.
  Frame& pending() { return tails.empty() ? lead : tails.back(); }
  void add_fixed(const SE2& g) { pending() = compose(pending(), to_frame(g)); }
  void add_random(const RandomItem& item) {
    random.push_back(item);
    tails.emplace_back();
  }
};

ChainPlan plan_chain(std::span<const SE2FactorPtr> factors) {
  ChainPlan plan;
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const SE2Factor* f = factors[i].get();
    if (!f) throw InvalidInput("factors[" + std::to_string(i) + "]", "must not be null");
    if (f->deterministic())
      plan.add_fixed(f->nominal());
    else
      plan.add_random({f, nullptr, 0.0, 0.0});
  }
  return plan;
}

/// The chain's product base R_1 T(L_1) ... R_n T(L_n) tool built from its links directly, with
/// each random joint drawn from its model.
ChainPlan direct_plan(const SE2Chain& chain) {
  ChainPlan plan;
  plan.add_fixed(chain.base);
  for (const SE2Link& link : chain.links) {
    if (link.joint_error) {
      const auto* normal = dynamic_cast<const WrappedNormal*>(link.joint_error.get());
      plan.add_random(
          {nullptr, link.joint_error.get(), link.nominal_angle, normal ? normal->stddev() : 0.0});
    } else {
      plan.add_fixed(SE2::rotation(link.nominal_angle));
    }
    plan.add_fixed(SE2::translation(link.length, 0.0));
  }
  plan.add_fixed(chain.tool);
  return plan;
}

bool frames_close(const Frame& a, const Frame& b) {
  constexpr double kTolerance = 1e-12;
  const double scale = 1.0 + std::max(std::abs(a.x), std::abs(a.y));
  return std::abs(a.x - b.x) <= kTolerance * scale && std::abs(a.y - b.y) <= kTolerance * scale &&
         std::abs(a.c - b.c) <= kTolerance && std::abs(a.s - b.s) <= kTolerance;
}

/// True if `direct` describes the same random product as `general` (from factorize()): the same
/// deterministic parts and, in the same places, random factors whose nominal value is the joint's
/// rotation. Anything else that factorize() draws (length or frame errors) adds random factors or
/// changes the fixed parts, and then the general plan must be used.
bool same_product(const ChainPlan& general, const ChainPlan& direct) {
  if (general.random.size() != direct.random.size()) return false;
  if (!frames_close(general.lead, direct.lead)) return false;
  for (std::size_t j = 0; j < general.random.size(); ++j) {
    if (!frames_close(general.tails[j], direct.tails[j])) return false;
    const Frame nominal = to_frame(general.random[j].factor->nominal());
    if (!frames_close(nominal, to_frame(SE2::rotation(direct.random[j].nominal_angle))))
      return false;
  }
  return true;
}

/// T(x, y) R(angle), with flags for the parts that are not the identity.
struct Motion {
  double x = 0.0, y = 0.0, angle = 0.0;
  bool translates = false, rotates = false;
};

Motion to_motion(const Frame& f) {
  Motion m{f.x, f.y, std::atan2(f.s, f.c)};
  m.translates = f.x != 0.0 || f.y != 0.0;
  m.rotates = m.angle != 0.0;
  return m;
}

/// The running product of one Monte Carlo sample as position and accumulated angle; the angle's
/// cos/sin are computed only when a translation needs them, and rotations are additions. For a
/// chain of joints and links that is one sincos per link and no rotation products.
struct Accumulator {
  double x, y, angle, c, s;
  bool stale;

  /// Starts at `lead`, whose angle is lead_angle = atan2(lead.s, lead.c).
  Accumulator(const Frame& lead, double lead_angle)
      : x(lead.x), y(lead.y), angle(lead_angle), c(lead.c), s(lead.s), stale(false) {}
  void rotate(double a) {
    angle += a;
    stale = true;
  }
  void translate(double tx, double ty) {
    if (stale) {
      detail::sincos_fast(angle, s, c);
      stale = false;
    }
    x += c * tx - s * ty;
    y += s * tx + c * ty;
  }
  void apply(const Motion& m) {
    if (m.translates) translate(m.x, m.y);
    if (m.rotates) rotate(m.angle);
  }
};

/// The end-pose coordinates the grids need (theta is not wrapped: the binners are periodic).
struct EndPose {
  double x, y, theta, r, phi;
};

constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();

/// Cell lookup along one axis: cell i is [value(i) - step/2, value(i) + step/2). Periodic axes
/// (angles) are taken modulo 2 pi.
struct AxisBinner {
  double lo = 0.0;        // lower edge of cell 0
  double inv_step = 1.0;  // 1 / step
  double count_d = 0.0;
  std::uint32_t count = 0;
  bool periodic = false;
  bool full_circle = false;  // the periodic axis's cells cover the whole circle

  AxisBinner() = default;
  AxisBinner(const Axis& axis, bool is_periodic)
      : lo(axis.start - 0.5 * axis.step),
        inv_step(1.0 / axis.step),
        count_d(static_cast<double>(axis.count)),
        count(static_cast<std::uint32_t>(axis.count)),
        periodic(is_periodic) {
    const double span = axis.step * count_d;
    full_circle = periodic && std::abs(span - two_pi) <= 1e-12 * two_pi;
  }

  /// Cell index or kOutside.
  std::uint32_t index(double v) const {
    if (periodic) {
      double u = v - lo;
      u -= two_pi * std::floor(u * (1.0 / two_pi));  // [0, 2 pi], 2 pi only by rounding
      const double t = u * inv_step;
      if (t < count_d) return static_cast<std::uint32_t>(t);
      return full_circle ? count - 1 : kOutside;
    }
    const double t = (v - lo) * inv_step;
    if (!(t >= 0.0 && t < count_d)) return kOutside;  // also rejects NaN
    return std::min(static_cast<std::uint32_t>(t), count - 1);
  }
};

/// Maps an end pose to the flat (C-order) cell index of one grid.
struct GridBinner {
  GridKind kind = GridKind::cartesian_xy;
  AxisBinner a[3];

  std::uint32_t index(const EndPose& g) const {
    switch (kind) {
      case GridKind::cartesian_xy:
        return combine(a[0].index(g.x), a[1].index(g.y));
      case GridKind::polar_rphi:
        return combine(a[0].index(g.r), a[1].index(g.phi));
      case GridKind::orientation:
        return a[0].index(g.theta);
      case GridKind::cartesian_xytheta: {
        const std::uint32_t xy = combine(a[0].index(g.x), a[1].index(g.y));
        const std::uint32_t t = a[2].index(g.theta);
        if (xy == kOutside || t == kOutside) return kOutside;
        return xy * a[2].count + t;
      }
    }
    return kOutside;
  }

 private:
  std::uint32_t combine(std::uint32_t i, std::uint32_t j) const {
    if (i == kOutside || j == kOutside) return kOutside;
    return i * a[1].count + j;
  }
};

std::size_t expected_axes(GridKind kind) {
  switch (kind) {
    case GridKind::cartesian_xy:
      return 2;
    case GridKind::polar_rphi:
      return 2;
    case GridKind::orientation:
      return 1;
    case GridKind::cartesian_xytheta:
      return 3;
  }
  return 0;
}

bool axis_is_periodic(GridKind kind, std::size_t axis) {
  return (kind == GridKind::polar_rphi && axis == 1) || (kind == GridKind::orientation) ||
         (kind == GridKind::cartesian_xytheta && axis == 2);
}

/// Checks every grid, allocates its values and builds its binner.
struct GridSet {
  std::vector<GridBinner> binners;
  std::vector<std::size_t> offsets;  // start of grid k in a concatenated count array
  std::size_t total_cells = 0;
  bool need_theta = false, need_polar = false;
};

GridSet prepare_grids(std::span<GridDensity> grids) {
  if (grids.empty()) throw InvalidInput("grids", "needs at least one grid");
  GridSet set;
  for (std::size_t k = 0; k < grids.size(); ++k) {
    GridDensity& grid = grids[k];
    const std::string name = "grids[" + std::to_string(k) + "]";
    if (grid.axes.size() != expected_axes(grid.kind))
      throw InvalidInput(name + ".axes", std::string("a ") + to_string(grid.kind) + " grid needs " +
                                             std::to_string(expected_axes(grid.kind)) + " axes");
    GridBinner binner;
    binner.kind = grid.kind;
    for (std::size_t i = 0; i < grid.axes.size(); ++i) {
      const Axis& axis = grid.axes[i];
      axis.validate();
      const bool periodic = axis_is_periodic(grid.kind, i);
      if (periodic && axis.step * static_cast<double>(axis.count) > two_pi * (1.0 + 1e-12))
        throw InvalidInput(name + "." + axis.name, "angular cells must not cover more than 2 pi");
      binner.a[i] = AxisBinner(axis, periodic);
    }
    if (grid.kind == GridKind::polar_rphi && grid.axes[0].start < 0.0)
      throw InvalidInput(name + "." + grid.axes[0].name + ".start", "radii must be >= 0");
    grid.allocate();  // validates sizes against kMaxGridValues (< 2^32, so uint32 indices fit)
    set.binners.push_back(binner);
    set.offsets.push_back(set.total_cells);
    set.total_cells += grid.values.size();
    set.need_theta |=
        grid.kind == GridKind::orientation || grid.kind == GridKind::cartesian_xytheta;
    set.need_polar |= grid.kind == GridKind::polar_rphi;
  }
  return set;
}

inline EndPose end_pose(double x, double y, double theta, bool need_polar) {
  EndPose e{x, y, theta, 0.0, 0.0};
  if (need_polar) {
    e.r = std::sqrt(x * x + y * y);
    e.phi = std::atan2(y, x);
  }
  return e;
}

inline EndPose end_pose(const Frame& g, bool need_theta, bool need_polar) {
  return end_pose(g.x, g.y, need_theta ? std::atan2(g.s, g.c) : 0.0, need_polar);
}

/// The measure a histogram cell's weight is divided by: GridDensity::cell_measure, which is the
/// cell's exact area, except for a polar cell reaching below r = 0, where only its r >= 0 part
/// (area dphi (r_hi^2) / 2) can hold points.
double histogram_measure(const GridDensity& grid, std::size_t flat) {
  if (grid.kind == GridKind::polar_rphi) {
    const Axis& r = grid.axes[0];
    const double r_lo = r.value(flat / grid.axes[1].count) - 0.5 * r.step;
    if (r_lo < 0.0) {
      const double r_hi = r_lo + r.step;
      return 0.5 * r_hi * r_hi * grid.axes[1].step;
    }
  }
  return grid.cell_measure(flat);
}

/// Neumaier's compensated summation: the error stays near one rounding of the total, whatever
/// the number of terms.
class CompensatedSum {
 public:
  void add(double term) {
    const double t = sum_ + term;
    compensation_ += std::abs(sum_) >= std::abs(term) ? (sum_ - t) + term : (term - t) + sum_;
    sum_ = t;
  }
  double value() const { return sum_ + compensation_; }

 private:
  double sum_ = 0.0;
  double compensation_ = 0.0;
};

/// More threads than this are not started.
constexpr int kMaxThreads = 256;

int sampler_threads(int requested) { return std::min(resolve_threads(requested), kMaxThreads); }

/// Extra memory the per-thread count arrays may take; fewer threads are used past it.
constexpr std::size_t kCountMemoryBudget = std::size_t{1} << 30;

void finish_grids(std::span<GridDensity> grids, const GridSet& set,
                  const std::vector<double>& cell_weight, const std::vector<double>& outside,
                  double total_weight, const std::string& method, const Provenance& parameters) {
  for (std::size_t k = 0; k < grids.size(); ++k) {
    GridDensity& grid = grids[k];
    for (std::size_t i = 0; i < grid.values.size(); ++i)
      grid.values[i] =
          cell_weight[set.offsets[k] + i] / (total_weight * histogram_measure(grid, i));
    grid.method = method;
    grid.sampling = "cell averages (histogram)";
    grid.parameters = parameters;
    grid.parameters["outside_fraction"] = outside[k] / total_weight;
  }
}

void run_monte_carlo(const ChainPlan& plan, std::span<GridDensity> grids,
                     const MonteCarloOptions& options) {
  if (options.samples == 0) throw InvalidInput("monte_carlo.samples", "must be at least 1");
  if (options.samples > kMaxMonteCarloSamples)
    throw ResourceLimit("monte_carlo.samples: " + std::to_string(options.samples) +
                        " samples exceed the limit of 2^40; at about 2e7 samples/s they would "
                        "take about " +
                        std::to_string(options.samples / 20'000'000 / 3600) + " hours");
  const int requested_threads = sampler_threads(options.threads);
  const GridSet set = prepare_grids(grids);

  const std::uint64_t blocks = (options.samples + kMonteCarloBlockSize - 1) / kMonteCarloBlockSize;
  const std::size_t per_thread_bytes = (set.total_cells + grids.size()) * sizeof(std::uint64_t);
  std::uint64_t threads = static_cast<std::uint64_t>(requested_threads);
  threads = std::min(
      {threads, blocks, std::max<std::uint64_t>(1, kCountMemoryBudget / per_thread_bytes)});

  const std::size_t grid_count = grids.size();
  std::vector<std::vector<std::uint64_t>> counts(threads);
  std::vector<std::vector<std::uint64_t>> outside(threads);
  std::atomic<std::uint64_t> next_block{0};
  std::atomic<bool> stop{false};
  ProgressTracker progress(options.progress, "monte_carlo", options.samples);

  // One loop index per thread: each takes blocks until none are left.
  detail::parallel_for(threads, static_cast<int>(threads), [&](std::size_t t) {
    std::vector<std::uint64_t>& my_counts = counts[t];
    std::vector<std::uint64_t>& my_outside = outside[t];
    my_counts.assign(set.total_cells, 0);
    my_outside.assign(grid_count, 0);
    const std::size_t random_count = plan.random.size();
    constexpr std::uint64_t kBatch = 64;
    std::vector<Drawn> drawn(kBatch * random_count);
    std::vector<Motion> tails;
    std::vector<char> rotation_only;  // draws of joints are pure rotations
    const double lead_angle = std::atan2(plan.lead.s, plan.lead.c);
    for (std::size_t j = 0; j < random_count; ++j) {
      tails.push_back(to_motion(plan.tails[j]));
      rotation_only.push_back(plan.random[j].joint != nullptr);
    }
    try {
      while (!stop.load(std::memory_order_relaxed)) {
        const std::uint64_t b = next_block.fetch_add(1, std::memory_order_relaxed);
        if (b >= blocks) break;
        Rng rng = Rng::stream(options.seed, b);
        const std::uint64_t n = std::min<std::uint64_t>(kMonteCarloBlockSize,
                                                        options.samples - b * kMonteCarloBlockSize);
        // Draws are made sample by sample, factor by factor (base first); they are stored for a
        // batch of samples and then composed, so that the batch's products can overlap.
        for (std::uint64_t first = 0; first < n; first += kBatch) {
          const std::size_t batch = static_cast<std::size_t>(std::min(kBatch, n - first));
          for (std::size_t i = 0; i < batch; ++i)
            for (std::size_t j = 0; j < random_count; ++j)
              drawn[i * random_count + j] = plan.random[j].draw(rng);
          for (std::size_t i = 0; i < batch; ++i) {
            Accumulator g(plan.lead, lead_angle);
            for (std::size_t j = 0; j < random_count; ++j) {
              const Drawn& h = drawn[i * random_count + j];
              if (!rotation_only[j]) g.translate(h.x, h.y);
              g.rotate(h.angle);
              g.apply(tails[j]);
            }
            const EndPose e = end_pose(g.x, g.y, g.angle, set.need_polar);
            for (std::size_t k = 0; k < grid_count; ++k) {
              const std::uint32_t cell = set.binners[k].index(e);
              if (cell == kOutside)
                ++my_outside[k];
              else
                ++my_counts[set.offsets[k] + cell];
            }
          }
        }
        progress.advance(n);
      }
    } catch (...) {
      stop = true;
      throw;
    }
  });
  progress.finish();

  // Integer counts: the sums do not depend on which thread drew which block.
  std::vector<double> cell_weight(set.total_cells);
  for (std::size_t i = 0; i < set.total_cells; ++i) {
    std::uint64_t sum = 0;
    for (const auto& c : counts)
      if (!c.empty()) sum += c[i];  // empty: a thread that could not be started
    cell_weight[i] = static_cast<double>(sum);
  }
  std::vector<double> outside_weight(grid_count);
  for (std::size_t k = 0; k < grid_count; ++k) {
    std::uint64_t sum = 0;
    for (const auto& o : outside)
      if (!o.empty()) sum += o[k];
    outside_weight[k] = static_cast<double>(sum);
  }

  Provenance parameters{{"samples", options.samples},
                        {"seed", options.seed},
                        {"block_size", kMonteCarloBlockSize},
                        {"blocks", blocks},
                        {"generator", "xoshiro256**, block b drawn from Rng::stream(seed, b)"},
                        {"random_factors", plan.random.size()}};
  finish_grids(grids, set, cell_weight, outside_weight, static_cast<double>(options.samples),
               "monte_carlo", parameters);
}

}  // namespace

void monte_carlo(std::span<const SE2FactorPtr> factors, std::span<GridDensity> grids,
                 const MonteCarloOptions& options) {
  run_monte_carlo(plan_chain(factors), grids, options);
}

void monte_carlo(const SE2Chain& chain, std::span<GridDensity> grids,
                 const MonteCarloOptions& options) {
  const std::vector<SE2FactorPtr> factors = factorize(chain);  // validates; owns the factors
  const ChainPlan general = plan_chain(factors);
  const ChainPlan direct = direct_plan(chain);
  run_monte_carlo(same_product(general, direct) ? direct : general, grids, options);
}

void brute_force(std::span<const SE2FactorPtr> factors, std::span<GridDensity> grids,
                 const BruteForceOptions& options) {
  const int k_values = options.samples_per_factor;
  if (k_values < 1) throw InvalidInput("brute_force.samples_per_factor", "must be at least 1");
  if (static_cast<std::uint64_t>(k_values) > kMaxBruteForceSamplesPerFactor)
    throw ResourceLimit("brute_force.samples_per_factor: " + std::to_string(k_values) +
                        " values per factor exceed the limit of " +
                        std::to_string(kMaxBruteForceSamplesPerFactor));
  const int requested_threads = sampler_threads(options.threads);
  const ChainPlan plan = plan_chain(factors);
  const std::size_t random_count = plan.random.size();

  std::uint64_t poses = 1;
  for (std::size_t j = 0; j < random_count; ++j) {
    if (poses > kMaxBruteForcePoses / static_cast<std::uint64_t>(k_values)) {
      const double estimate =
          std::pow(static_cast<double>(k_values), static_cast<double>(random_count));
      std::ostringstream message;
      message.precision(3);
      message << "brute force: " << k_values << "^" << random_count << " (about " << estimate
              << ") poses exceed the limit of 2^36 (" << kMaxBruteForcePoses << ")";
      throw ResourceLimit(message.str());
    }
    poses *= static_cast<std::uint64_t>(k_values);
  }
  const GridSet set = prepare_grids(grids);

  // Values of each random factor with the deterministic tail after it folded in.
  std::vector<std::vector<Frame>> values(random_count);
  std::vector<std::vector<double>> weights(random_count);
  for (std::size_t j = 0; j < random_count; ++j) {
    const std::vector<WeightedPose> list = plan.random[j].factor->enumerate(k_values);
    if (list.size() != static_cast<std::size_t>(k_values))
      throw InvalidInput("factors", "enumerate(" + std::to_string(k_values) + ") returned " +
                                        std::to_string(list.size()) + " values");
    for (const WeightedPose& wp : list) {
      if (!std::isfinite(wp.weight) || wp.weight < 0.0)
        throw InvalidInput("factors", "enumerate() returned a negative or non-finite weight");
      values[j].push_back(compose(to_frame(wp.pose), plan.tails[j]));
      weights[j].push_back(wp.weight);
    }
  }

  // Poses are computed in parallel in chunks of consecutive odometer positions, then added to the
  // histograms one chunk after the other, in odometer order: the floating-point sums are those of
  // a single sequential pass, whatever the thread count.
  constexpr std::uint64_t kChunk = std::uint64_t{1} << 14;
  const std::uint64_t chunks = (poses + kChunk - 1) / kChunk;
  const std::size_t grid_count = grids.size();
  const int threads = static_cast<int>(
      std::min<std::uint64_t>(static_cast<std::uint64_t>(requested_threads), chunks));

  // Compensated sums: millions of small weights would otherwise lose ~1e-11 of the total.
  std::vector<CompensatedSum> cell_weight(set.total_cells);
  std::vector<CompensatedSum> outside_weight(grid_count);
  CompensatedSum total_weight;
  std::atomic<std::uint64_t> next_chunk{0};
  std::mutex merge_mutex;
  std::condition_variable merge_turn;
  std::uint64_t merged = 0;
  ProgressTracker progress(options.progress, "brute_force", poses);

  // One loop index per thread: each takes chunks until none are left. A chunk's merge waits only
  // for earlier chunks, which running threads hold, so fewer threads than indices cannot deadlock.
  detail::parallel_for(static_cast<std::size_t>(threads), threads, [&](std::size_t) {
    std::vector<double> chunk_weight(kChunk);
    std::vector<std::uint32_t> chunk_cells(kChunk * grid_count);
    std::vector<std::uint32_t> digit(random_count);
    std::vector<Frame> prefix(random_count + 1);
    std::vector<double> prefix_weight(random_count + 1);
    while (true) {
      const std::uint64_t c = next_chunk.fetch_add(1);
      if (c >= chunks) break;
      const std::uint64_t first = c * kChunk;
      const std::uint64_t n = std::min(kChunk, poses - first);
      // Odometer digits of `first`; the last random factor turns fastest.
      std::uint64_t rest = first;
      for (std::size_t j = random_count; j-- > 0;) {
        digit[j] = static_cast<std::uint32_t>(rest % static_cast<std::uint64_t>(k_values));
        rest /= static_cast<std::uint64_t>(k_values);
      }
      // prefix[j] = lead * values_1[d_1] ... values_j[d_j]; recomputed from the first digit that
      // changed, which gives the same numbers as a full left-to-right product.
      prefix[0] = plan.lead;
      prefix_weight[0] = 1.0;
      std::size_t valid = 0;
      for (std::uint64_t i = 0; i < n; ++i) {
        for (std::size_t j = valid; j < random_count; ++j) {
          prefix[j + 1] = compose(prefix[j], values[j][digit[j]]);
          prefix_weight[j + 1] = prefix_weight[j] * weights[j][digit[j]];
        }
        const EndPose e = end_pose(prefix[random_count], set.need_theta, set.need_polar);
        chunk_weight[i] = prefix_weight[random_count];
        for (std::size_t k = 0; k < grid_count; ++k)
          chunk_cells[i * grid_count + k] = set.binners[k].index(e);
        // Advance the odometer.
        valid = random_count;
        for (std::size_t j = random_count; j-- > 0;) {
          valid = j;
          if (++digit[j] < static_cast<std::uint32_t>(k_values)) break;
          digit[j] = 0;
        }
      }
      std::unique_lock lock(merge_mutex);
      merge_turn.wait(lock, [&] { return merged == c; });
      for (std::uint64_t i = 0; i < n; ++i) {
        const double w = chunk_weight[i];
        total_weight.add(w);
        for (std::size_t k = 0; k < grid_count; ++k) {
          const std::uint32_t cell = chunk_cells[i * grid_count + k];
          if (cell == kOutside)
            outside_weight[k].add(w);
          else
            cell_weight[set.offsets[k] + cell].add(w);
        }
      }
      ++merged;
      lock.unlock();
      merge_turn.notify_all();
      progress.advance(n);
    }
  });
  progress.finish();

  const double total = total_weight.value();
  if (!(total > 0.0)) throw InvalidInput("factors", "enumerated weights sum to zero");
  std::vector<double> cell_sums(set.total_cells), outside_sums(grid_count);
  for (std::size_t i = 0; i < set.total_cells; ++i) cell_sums[i] = cell_weight[i].value();
  for (std::size_t k = 0; k < grid_count; ++k) outside_sums[k] = outside_weight[k].value();
  Provenance parameters{
      {"samples_per_factor", k_values},
      {"random_factors", random_count},
      {"poses", poses},
      {"values",
       "SE2Factor::enumerate(K): for joints, the equal-probability midpoint quantiles "
       "F^-1((i + 1/2) / K), i = 0..K-1, each of weight 1/K"},
      {"combinations", "all K^R combinations of the R random factors' values"},
      {"total_weight", total}};
  finish_grids(grids, set, cell_sums, outside_sums, total, "brute_force", parameters);
}

}  // namespace kinerr
