#include "kinerr/se2/queries.hpp"

#include <algorithm>
#include <atomic>
#include <boost/math/special_functions/erf.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <mutex>
#include <numbers>
#include <sstream>

#include "core/i_power.hpp"
#include "core/parallel_for.hpp"
#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/link_error.hpp"
#include "kinerr/se2/synthesis.hpp"
#include "kinerr/se2/tool_frame.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;
using Clock = std::chrono::steady_clock;
constexpr double pi = std::numbers::pi;
/// Series terms computed per parallel step of the joint-query sum. Fixed (it was twice the
/// hardware threads, 4 on the 2-core reference machine): the sum stops at a batch boundary, so a
/// batch that followed the thread count made the answers depend on it.
constexpr int kSeriesBatch = 4;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Nodes per block of an untwisted propagate(), as of SE2SpectrumPlan::position_row(): each
/// block's fixed translations use that block's own Toeplitz band (short at small p) and their
/// scratch stays in cache.
constexpr std::size_t kNodeBlock = 32;

/// Row `start` (index m = start) of the product F_K^omega ... F_1^omega at every node: twisted
/// transforms for twistable factors, e^{i omega theta} for deterministic ones. Untwisted (the
/// base frame) block by block of kNodeBlock nodes; twisted (the tool frame) over all nodes at
/// once, since a twisted factor's set-up (its oscillatory weights for omega) is per call.
Eigen::MatrixXcd propagate(const SE2SpectrumPlan& plan, const std::vector<SE2FactorPtr>& factors,
                           int start, double omega) {
  const int band = plan.band_limit();
  const std::size_t nodes = plan.node_count();
  const std::size_t block = omega == 0.0 ? kNodeBlock : std::max<std::size_t>(nodes, 1);
  Eigen::MatrixXcd out(static_cast<Eigen::Index>(nodes), plan.dimension());
  Eigen::MatrixXcd rows;
  for (std::size_t first = 0; first < nodes; first += block) {
    const auto count = static_cast<Eigen::Index>(std::min(block, nodes - first));
    rows.setZero(count, plan.dimension());
    rows.col(start + band).setOnes();
    for (auto it = factors.rbegin(); it != factors.rend(); ++it) {
      const SE2Factor& f = **it;
      if (omega == 0.0) {
        f.apply_right_nodes(plan, first, rows);
      } else if (const auto* t = dynamic_cast<const TwistableFactor*>(&f)) {
        t->apply_right_twisted(plan, first, rows, omega);
      } else if (f.deterministic()) {
        f.apply_right_nodes(plan, first, rows);
        rows *= std::polar(1.0, omega * f.nominal().theta());
      } else {
        throw InvalidInput("queries",
                           "a twisted transform needs twistable factors (use fourier.frame: tool)");
      }
    }
    out.middleRows(static_cast<Eigen::Index>(first), count) = rows;
  }
  return out;
}

/// The Bessel values J_0 .. J_top(p_k r) of the fixed translation h = T(-t), (r, phi) its polar
/// form, at every node: made once per point and read by every shifted_column() about it (all the
/// orientation frequencies of the joint queries share one table); not cached in the plan, so
/// that a query about a new point leaves the shared plan as it was.
struct ShiftTable {
  double r = 0.0, phi = 0.0;
  int top = 0;
  std::vector<double> bessel;  // [order][node]
  ShiftTable(const SE2SpectrumPlan& plan, const Eigen::Vector2d& t, int max_order)
      : top(max_order) {
    if (!(t.norm() > 0.0)) return;
    const SE2 h = SE2::translation(-t.x(), -t.y());
    r = h.r(), phi = h.phi();
    std::vector<double> arguments(plan.quadrature().nodes);
    for (double& x : arguments) x *= r;
    bessel.resize(static_cast<std::size_t>(top + 1) * arguments.size());
    bessel_j_order_major(top, arguments, bessel);
  }
  bool zero() const { return bessel.empty(); }
};

/// Column n of rows F at every node, F = the transform of the shift's translation h = T(-t): the
/// product of a factor list with T(-t) in front (its position is x - t), whose last (base)
/// factor it is, from the unshifted product's rows alone. entry(m, n) of F is
/// (-i)^(m-n) e^{-i (m-n) phi} J_{m-n}(p r) (eq. 4, as the plan's fixed transforms compute it).
/// The table must hold the orders up to M + |n|.
Eigen::VectorXcd shifted_column(const SE2SpectrumPlan& plan, const Eigen::MatrixXcd& rows,
                                const ShiftTable& shift, int n) {
  const int band = plan.band_limit();
  if (shift.zero()) return rows.col(n + band);
  if (band + std::abs(n) > shift.top) throw std::logic_error("shifted_column: table too short");
  const auto nodes = static_cast<std::size_t>(rows.rows());
  Eigen::VectorXcd out = Eigen::VectorXcd::Zero(static_cast<Eigen::Index>(nodes));
  for (int m = -band; m <= band; ++m) {
    const int d = m - n;
    const cd phase =
        (d < 0 && (-d) % 2 ? -1.0 : 1.0) * detail::i_power(-d) * std::polar(1.0, -d * shift.phi);
    const double* j = shift.bessel.data() + static_cast<std::size_t>(std::abs(d)) * nodes;
    const cd* v = rows.col(m + band).data();
    for (std::size_t k = 0; k < nodes; ++k)
      out(static_cast<Eigen::Index>(k)) += v[k] * (phase * j[k]);
  }
  return out;
}

/// J_0(p_k r) and J_1(p_k r) at every node (one vectorised table, bessel_j_order_major()).
struct NodeBessel {
  std::vector<double> values;  // J_0 at [k], J_1 at [nodes + k]
  NodeBessel(const RadialQuadrature& q, double r) : values(2 * q.size()) {
    std::vector<double> arguments(q.nodes);
    for (double& x : arguments) x *= r;
    bessel_j_order_major(1, arguments, values);
  }
};

/// sum_k mu_k column(k) eps J_1(p_k eps)/p_k (eps^2 / 2 at a node p = 0).
cd disc_sum(const SE2SpectrumPlan& plan, const Eigen::VectorXcd& column, double eps) {
  const auto& q = plan.quadrature();
  const NodeBessel b(q, eps);
  const double* j1 = b.values.data() + q.size();
  cd sum = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double kernel = q.nodes[k] > 0.0 ? eps * j1[k] / q.nodes[k] : 0.5 * eps * eps;
    sum += q.weights[k] * column(static_cast<Eigen::Index>(k)) * kernel;
  }
  return sum;
}

/// The disc probability about a row's origin as a function of the radius,
///   P(r) = sum_k a_k r J_1(p_k r)/p_k,  a_k = mu_k Re column_k,
/// and its derivative P'(r) = sum_k a_k r J_0(p_k r) (d/dr [r J_1(p r)/p] = r J_0(p r)): the
/// probability density of |x - x0| at r.
class DiscSeries {
 public:
  DiscSeries(const SE2SpectrumPlan& plan, const Eigen::VectorXcd& column) : q_(plan.quadrature()) {
    a_.resize(q_.size());
    for (std::size_t k = 0; k < q_.size(); ++k)
      a_[k] = q_.weights[k] * column(static_cast<Eigen::Index>(k)).real();
  }
  double operator()(double r) const { return evaluate(r, false).first; }
  /// (P(r), P'(r)).
  std::pair<double, double> with_derivative(double r) const { return evaluate(r, true); }

 private:
  std::pair<double, double> evaluate(double r, bool derivative) const {
    const NodeBessel b(q_, r);
    const std::size_t n = q_.size();
    double p = 0.0, dp = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      p += a_[k] * (q_.nodes[k] > 0.0 ? r * b.values[n + k] / q_.nodes[k] : 0.5 * r * r);
      if (derivative) dp += a_[k] * r * b.values[k];
    }
    return {p, dp};
  }
  const RadialQuadrature& q_;
  std::vector<double> a_;
};

/// The radius about the series' origin holding probability q, or r_max if the probability never
/// reaches it: the first of the radii r_max k / 64 (k = 1..64) at or above q brackets it (the
/// scan keeps the search away from radii the p-grid no longer represents, where the computed
/// probability need not be monotone), then Newton's method on P(r) - q inside the bracket, with
/// P' the density of |x - x0|, bisecting whenever a step would leave it, to a step below
/// 1e-15 r_max. Where P is monotone (every radius the p-grid resolves) the crossing in the
/// bracket is the only one.
double radius_for(const DiscSeries& disc, double q, double r_max) {
  constexpr int kSteps = 64;
  double lo = 0.0, hi = r_max, p_lo = 0.0, p_hi = 0.0;
  bool found = false;
  for (int k = 1; k <= kSteps && !found; ++k) {
    const double r = k < kSteps ? r_max * k / kSteps : r_max;
    const double p = disc(r);
    if (p >= q) {
      hi = r, p_hi = p;
      found = true;
    } else {
      lo = r, p_lo = p;
    }
  }
  if (!found) return r_max;
  // Start from the chord's crossing.
  double r = p_hi > p_lo ? lo + (hi - lo) * (q - p_lo) / (p_hi - p_lo) : 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const auto [p, dp] = disc.with_derivative(r);
    (p < q ? lo : hi) = r;
    double next = r - (p - q) / dp;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool converged = std::abs(next - r) <= 1e-15 * r_max || hi - lo <= 1e-15 * r_max;
    r = next;
    if (converged) break;
  }
  return r;
}

/// A bound on the real angle |theta| of a tool-frame product: the sum of the factors' bounds, or,
/// if smaller, |mean| + 8 standard deviations of the sum (mean and variance from its twisted
/// orientation coefficient at a small frequency h: phi(h) = e^{i h mean - h^2 var / 2 + ...});
/// a sum of many errors lies within 8 of its standard deviations but for ~1e-15 of its mass,
/// far inside the sum of the individual bounds. Heavy tails (wrapped Cauchy) give a large
/// variance estimate, so the strict bound is used for them.
double angle_bound(const PoseModel& model) {
  double strict = 0.0;
  for (const auto& f : model.factors)
    if (const auto* t = dynamic_cast<const TwistableFactor*>(f.get())) strict += t->max_abs_angle();
  if (!(strict > 0.0)) return strict;
  const double h = 1e-3 / strict;
  cd phi(1.0, 0.0);
  for (const auto& f : model.factors)
    if (const auto* t = dynamic_cast<const TwistableFactor*>(f.get()))
      phi *= t->twisted_orientation(h);
  const double variance = -2.0 * std::log(std::abs(phi)) / (h * h);
  const double mean = std::arg(phi) / h;
  if (!(variance >= 0.0) || !std::isfinite(variance)) return strict;
  return std::min(strict, std::abs(mean) + 8.0 * std::sqrt(variance));
}

/// pi / (largest gap between p-nodes): beyond this radius the p-grid aliases the density.
double representable_radius(const RadialQuadrature& q) {
  double gap = q.nodes.empty() ? 1.0 : q.nodes.front();
  for (std::size_t k = 1; k < q.nodes.size(); ++k) gap = std::max(gap, q.nodes[k] - q.nodes[k - 1]);
  return pi / std::max(gap, 1e-300);
}

double max_translation(const SE2& g) { return g.r(); }

double frame_support(const FrameErrorSamples& f) {
  double m = 0.0;
  for (const SE2& g : f.samples) m = std::max(m, g.r());
  return m + 9.0 * std::numbers::sqrt2 * f.position_smoothing;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

PoseModel base_frame_model(const SE2Chain& chain) {
  PoseModel m;
  m.factors = factorize(chain);
  double r = max_translation(chain.base) + max_translation(chain.tool);
  for (const auto& link : chain.links) {
    double length = link.length;
    if (link.length_error) {
      const auto [lo, hi] = link.length_error->support();
      length = std::max(std::abs(link.length + lo), std::abs(link.length + hi));
    }
    r += length + (link.end_frame_error ? frame_support(*link.end_frame_error) : 0.0);
  }
  m.support_radius = r;
  return m;
}

PoseModel tool_frame_model(const SE2Chain& chain) {
  ToolFrameFactors t = factorize_tool_frame(chain);
  PoseModel m;
  m.frame = t.nominal;
  m.factors = std::move(t.factors);
  m.tool_frame = true;
  for (const auto& f : m.factors)
    m.support_radius += dynamic_cast<const TwistableFactor&>(*f).max_radius();
  return m;
}

void QuerySpec::validate() const {
  auto positive = [](const std::vector<double>& v, const char* field) {
    for (double x : v)
      if (!std::isfinite(x) || !(x > 0.0))
        throw InvalidInput(field, "must be finite and > 0, got " + std::to_string(x));
  };
  auto probability = [](const std::vector<double>& v, const char* field) {
    for (double x : v)
      if (!(x > 0.0 && x < 1.0))
        throw InvalidInput(field, "probabilities must lie in (0, 1), got " + std::to_string(x));
  };
  positive(eps, "queries.eps");
  positive(delta, "queries.delta");
  probability(radius_probabilities, "queries.radii");
  probability(hdr_probabilities, "queries.hdr");
  if (hdr_grid_count < 8 || hdr_grid_count > 4000)
    throw InvalidInput("queries.hdr_grid", "must lie in [8, 4000]");
  if (!std::isfinite(target.x()) || !std::isfinite(target.y()) || !std::isfinite(target.theta()))
    throw InvalidInput("queries.target", "must be finite");
}

std::vector<double> disc_probabilities(const SE2SpectrumPlan& plan, const PoseModel& model,
                                       const Eigen::Vector2d& target, std::span<const double> eps) {
  const Eigen::Vector2d t = model.frame.inverse().act(target);
  const DiscSeries disc(plan, shifted_column(plan, plan.position_row(model.factors),
                                             ShiftTable(plan, t, plan.band_limit()), 0));
  std::vector<double> out;
  for (double e : eps) out.push_back(disc(e));
  return out;
}

QueryAnswers answer_queries(const SE2SpectrumPlan& plan, const PoseModel& model,
                            const QuerySpec& spec) {
  spec.validate();
  const auto start = Clock::now();
  QueryAnswers a;
  a.frame = model.frame;
  const SE2 inverse = model.frame.inverse();
  const Eigen::Vector2d t = inverse.act(spec.target.translation());
  a.target_local = t;
  const int band = plan.band_limit();
  const auto& quad = plan.quadrature();
  // One product of the factors; every shifted question reads it through shifted_column().
  const Eigen::MatrixXcd origin_row = plan.position_row(model.factors);
  const DiscSeries about_target(plan,
                                shifted_column(plan, origin_row, ShiftTable(plan, t, band), 0));
  const double reach = t.norm() + model.support_radius;

  for (double e : spec.eps) a.disc.push_back({e, about_target(e)});
  for (double q : spec.radius_probabilities)
    a.radii.push_back({q, radius_for(about_target, q, reach)});

  // The disc integrals oscillate in p at up to eps + |x - x0|: warn when that exceeds what the
  // p-grid integrates (~ 0.6 pi / largest node gap, i.e. ~1.2 order / panel width), with |x|
  // out to the radius holding 0.9999 of the probability about the frame's origin.
  // A hybrid rule (se2/accuracy.hpp) is built for a stated distance: its trapezoid step stays
  // below the aliasing limit of e^{i p (support_radius + max_radius)}.
  const double resolved =
      quad.parameters.value("rule", "") == "hybrid"
          ? quad.parameters.value("support_radius", 0.0) + quad.parameters.value("max_radius", 0.0)
          : 0.6 * representable_radius(quad);
  const double eps_max =
      spec.eps.empty() ? 0.0 : *std::max_element(spec.eps.begin(), spec.eps.end());
  // The extent is at most the support radius: no search where even that stays resolved.
  const double extent =
      t.norm() + model.support_radius + eps_max > resolved
          ? radius_for(DiscSeries(plan, origin_row.col(band)), 1.0 - 1e-4, model.support_radius)
          : 0.0;
  if (t.norm() + extent + eps_max > resolved)
    a.warnings.push_back("the p-grid integrates distances up to ~" + std::to_string(resolved) +
                         " but the queries reach " + std::to_string(t.norm() + extent + eps_max) +
                         ": use more p panels (width <= order / distance)");
  // Moments: the exact integrals of the density, from its transform near p = 0 (about the
  // frame's origin, then made central): E[z] = lim 2i rhohat_01(p)/p, E|z|^2 =
  // lim 4 (1 - rhohat_00(p))/p^2, E[z^2] = lim -8 rhohat_02(p)/p^2, each Richardson-extrapolated
  // from p and p/2 with p R = 0.02 (R the support radius: neglected terms ~ (pR)^4 ~ 1e-7
  // relative). Integrating the band-limited density instead converges only slowly in R.
  MomentAnswer& mo = a.moments;
  mo.radius = model.support_radius;
  mo.mass = 1.0;
  {
    RadialQuadrature small;
    const double p = 0.02 / std::max(model.support_radius, 1e-300);
    small.nodes = {p, 0.5 * p};
    small.weights = {1.0, 1.0};
    small.rule = "moments";
    // Orders 0..2 of the row are read below: the tiny plan needs M >= 2 whatever the run's band.
    const SE2SpectrumPlan tiny(std::clamp(band, 2, 8), small);
    const Eigen::MatrixXcd r = tiny.position_row(model.factors);
    const int c = tiny.band_limit();
    auto extrapolate = [](cd at_p, cd at_half) { return (4.0 * at_half - at_p) / 3.0; };
    const cd z1 =
        extrapolate(2.0 * cd(0, 1) * r(0, c + 1) / p, 2.0 * cd(0, 1) * r(1, c + 1) / (0.5 * p));
    const double s2 = extrapolate(4.0 * (1.0 - r(0, c).real()) / (p * p),
                                  4.0 * (1.0 - r(1, c).real()) / (0.25 * p * p))
                          .real();
    const cd z2 = extrapolate(-8.0 * r(0, c + 2) / (p * p), -8.0 * r(1, c + 2) / (0.25 * p * p));
    const double a_sum = s2 - std::norm(z1);  // C_xx + C_yy
    const cd b_diff = z2 - z1 * z1;           // C_xx - C_yy + 2 i C_xy
    Eigen::Matrix2d cov;
    cov << 0.5 * (a_sum + b_diff.real()), 0.5 * b_diff.imag(), 0.5 * b_diff.imag(),
        0.5 * (a_sum - b_diff.real());
    const Eigen::Matrix2d rot = SE2::rotation(model.frame.theta()).matrix().topLeftCorner<2, 2>();
    mo.mean = model.frame.act(Eigen::Vector2d(z1.real(), z1.imag()));
    mo.covariance = rot * cov * rot.transpose();
    cd c1(1.0, 0.0);
    for (const auto& f : model.factors) c1 *= f->orientation_coefficient(1);
    mo.orientation = c1 * std::polar(1.0, model.frame.theta() - spec.target.theta());
  }

  // Joint queries: the window's Fourier series on a period P that no alias of the window can
  // reach from the orientation's support.
  if (!spec.delta.empty() && !spec.eps.empty()) {
    const double delta_max = *std::max_element(spec.delta.begin(), spec.delta.end());
    const double theta0 = wrap_angle(spec.target.theta() - model.frame.theta());
    double period = 2.0 * pi;
    if (model.tool_frame) {
      const double bound = angle_bound(model);
      const double needed = (bound + std::abs(theta0) + delta_max) * (1.0 + 1e-9) + 1e-15;
      period = std::min(2.0 * pi, needed);
    }
    const bool integer = period == 2.0 * pi;
    const double step = 2.0 * pi / period;
    const int max_j = model.tool_frame ? spec.max_frequencies : band;
    const std::size_t pairs = spec.eps.size() * spec.delta.size();
    std::vector<double> sums(pairs, 0.0), last(pairs, 0.0);
    std::vector<int> quiet(pairs, 0);
    // Psi_e(omega_j) for every eps from one propagation per frequency; one Bessel table of the
    // shift for all of them (column j of the base frame's row j reads orders up to M + j).
    const ShiftTable joint_shift(plan, t, model.tool_frame ? band : 2 * band);
    auto psi = [&](int j) {
      const double omega = j * step;
      // Row 0 twisted by omega (tool frame), or row j (base frame), of the unshifted product;
      // the shift T(-t) is its last factor, a translation (not twisted: theta = 0).
      const int n = model.tool_frame || j == 0 ? 0 : j;
      const Eigen::VectorXcd column = shifted_column(
          plan,
          j == 0 ? origin_row : propagate(plan, model.factors, n, model.tool_frame ? omega : 0.0),
          joint_shift, n);
      std::vector<cd> values;
      for (double e : spec.eps) values.push_back(disc_sum(plan, column, e));
      return values;
    };
    auto add_term = [&](int j, const std::vector<cd>& values) {
      const double omega = j * step;
      for (std::size_t ie = 0; ie < spec.eps.size(); ++ie)
        for (std::size_t id = 0; id < spec.delta.size(); ++id) {
          const double d = spec.delta[id];
          const std::size_t i = ie * spec.delta.size() + id;
          double term;
          if (j == 0) {
            term = (2.0 * d / period) * values[ie].real();
          } else {
            const cd coefficient =
                std::polar(2.0 * std::sin(omega * d) / (omega * period), -omega * theta0);
            term = 2.0 * (coefficient * values[ie]).real();
          }
          sums[i] += term;
          // Largest |term| of the current run of terms below the tolerance.
          last[i] = std::abs(term) < spec.joint_tolerance
                        ? std::max(quiet[i] ? last[i] : 0.0, std::abs(term))
                        : std::abs(term);

          quiet[i] = std::abs(term) < spec.joint_tolerance ? quiet[i] + 1 : 0;
        }
    };
    // Frequency 0 alone first: it fills the plan's and factors' caches before threads share them.
    add_term(0, psi(0));
    int used = 1;
    // A fixed batch: where the series stops must not depend on the thread count.
    constexpr int batch = kSeriesBatch;
    while (used <= max_j) {
      bool done = used >= 8;
      for (int qn : quiet) done = done && qn >= 8;
      if (done) break;
      const int count = std::min(batch, max_j - used + 1);
      std::vector<std::vector<cd>> values(static_cast<std::size_t>(count));
      detail::parallel_for(static_cast<std::size_t>(count), plan.threads(),
                           [&](std::size_t i) { values[i] = psi(used + static_cast<int>(i)); });
      for (int i = 0; i < count; ++i) add_term(used + i, values[static_cast<std::size_t>(i)]);
      used += count;
    }
    for (std::size_t ie = 0; ie < spec.eps.size(); ++ie)
      for (std::size_t id = 0; id < spec.delta.size(); ++id) {
        const std::size_t i = ie * spec.delta.size() + id;
        a.joint.push_back(
            {spec.eps[ie], spec.delta[id], sums[i], period, used, 0.5 * used * last[i]});
      }
    (void)integer;
  }

  // Highest-density regions on a grid about the mean (local frame).
  if (!spec.hdr_probabilities.empty()) {
    const Eigen::Vector2d centre = inverse.act(a.moments.mean);
    const DiscSeries about_mean(
        plan, shifted_column(plan, origin_row, ShiftTable(plan, centre, band), 0));
    const double limit = centre.norm() + model.support_radius;
    // The grid holds the largest region asked for with room to spare: the disc about the mean
    // holding 1 - (1 - q_max)/10 of the probability (a highest-density region of probability q
    // lies inside the disc of any larger probability only approximately; 10x the outside mass
    // leaves the margin), widened by 10 %.
    const double q_max =
        *std::max_element(spec.hdr_probabilities.begin(), spec.hdr_probabilities.end());
    const double half =
        std::min(limit, 1.1 * radius_for(about_mean, 1.0 - 0.1 * (1.0 - q_max), limit));
    const std::size_t n = spec.hdr_grid_count;
    a.hdr_origin = centre;
    a.hdr_grid = make_cartesian_grid(-half, half, n, "");
    a.hdr_grid.allocate();
    // The density comes from the unshifted row: a shifted row is exact in its column 0 (all the
    // disc queries use), but its other columns would need a band limit ~ p_max |shift| more.
    const SE2PositionDensity unshifted(plan, origin_row,
                                       centre.norm() + half * std::numbers::sqrt2 * 1.01);
    const auto density = [&](double x, double y) {
      return unshifted(centre.x() + x, centre.y() + y);
    };
    const double h = a.hdr_grid.axes[0].step;
    const double g = 0.5 / std::sqrt(3.0);  // 2-point Gauss offsets +-h/(2 sqrt 3)
    detail::parallel_for(n, plan.threads(), [&](std::size_t i) {
      for (std::size_t j = 0; j < n; ++j) {
        const double x = a.hdr_grid.axes[0].value(i), y = a.hdr_grid.axes[1].value(j);
        double sum = 0.0;
        for (double u : {-g, g})
          for (double v : {-g, g}) sum += density(x + u * h, y + v * h);
        a.hdr_grid.values[i * n + j] = 0.25 * sum;
      }
    });
    a.hdr_grid.method = "fourier";
    a.hdr_grid.sampling = "cell averages (2 x 2 Gauss)";
    std::vector<std::size_t> order(n * n);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return a.hdr_grid.values[x] > a.hdr_grid.values[y];
    });
    const double area = h * h;
    for (double q : spec.hdr_probabilities) {
      HdrAnswer ans;
      ans.probability = q;
      double mass = 0.0;
      std::size_t c = 0;
      while (c < order.size() && mass < q) mass += a.hdr_grid.values[order[c++]] * area;
      ans.cells = c;
      ans.mass = mass;
      ans.level = c > 0 ? a.hdr_grid.values[order[c - 1]] : 0.0;
      ans.area = static_cast<double>(c) * area;
      a.hdr.push_back(ans);
    }
  }
  a.seconds = seconds_since(start);
  return a;
}

// ---------------------------------------------------------------------------------------------
// Densities of a model on world grids

void model_densities(const SE2SpectrumPlan& plan, const PoseModel& model,
                     const std::map<std::string, GridDensity>& grids,
                     std::map<std::string, GridDensity>& out, int max_terms) {
  const SE2 inverse = model.frame.inverse();
  const bool positions = grids.count("cartesian") || grids.count("polar");
  if (positions) {
    double r_max = 1e-12;
    std::vector<std::pair<std::string, std::vector<Eigen::Vector2d>>> points;
    for (const char* name : {"cartesian", "polar"}) {
      auto it = grids.find(name);
      if (it == grids.end()) continue;
      const GridDensity& g = it->second;
      std::vector<Eigen::Vector2d> local;
      for (std::size_t i = 0; i < g.axes[0].count; ++i)
        for (std::size_t j = 0; j < g.axes[1].count; ++j) {
          const double a = g.axes[0].value(i), b = g.axes[1].value(j);
          const Eigen::Vector2d world = g.kind == GridKind::polar_rphi
                                            ? Eigen::Vector2d(a * std::cos(b), a * std::sin(b))
                                            : Eigen::Vector2d(a, b);
          local.push_back(inverse.act(world));
          r_max = std::max(r_max, local.back().norm());
        }
      points.emplace_back(name, std::move(local));
    }
    const SE2PositionDensity density(plan, plan.position_row(model.factors), r_max * (1.0 + 1e-9));
    for (const auto& point_set : points) {
      // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
      const auto& name = point_set.first;
      const auto& local_points = point_set.second;
      GridDensity d = grids.at(name);
      d.allocate();
      detail::parallel_for(local_points.size(), plan.threads(), [&](std::size_t i) {
        d.values[i] = density(local_points[i].x(), local_points[i].y());
      });
      d.method = "fourier";
      d.sampling = "point values";
      d.parameters["frame"] = model.tool_frame ? "tool" : "base";
      out[name] = std::move(d);
    }
  }
  if (auto it = grids.find("orientation"); it != grids.end()) {
    GridDensity d = it->second;
    d.allocate();
    // p(theta) = (1/P) sum_j phi(omega_j) e^{-i omega_j (theta - theta_frame)}, omega_j = 2 pi j /
    // P, phi = prod of the factors' (twisted) orientation coefficients; P = 2 pi (integer
    // frequencies) unless the real angle's support [-T, T] is narrower: then P = 2.1 T.
    double bound = 0.0;
    bool twistable = true;
    for (const auto& f : model.factors) {
      if (const auto* t = dynamic_cast<const TwistableFactor*>(f.get()))
        bound += t->max_abs_angle();
      else
        twistable = twistable && f->deterministic() && f->nominal().theta() == 0.0;
    }
    const double period =
        model.tool_frame && twistable ? std::min(2.0 * pi, 2.1 * bound + 1e-15) : 2.0 * pi;
    const double step = 2.0 * pi / period;
    auto phi = [&](int j) {
      cd c(1.0, 0.0);
      for (const auto& f : model.factors) {
        const auto* t = dynamic_cast<const TwistableFactor*>(f.get());
        c *= period == 2.0 * pi || !t ? f->orientation_coefficient(j)
                                      : t->twisted_orientation(j * step);
      }
      return c;
    };
    std::vector<double> sum(d.values.size(), 0.0);
    std::vector<double> local(d.values.size());
    for (std::size_t l = 0; l < local.size(); ++l)
      local[l] = wrap_angle(d.axes[0].value(l) - model.frame.theta());
    int quiet = 0;
    for (int j = 0; j <= max_terms && quiet < 8; ++j) {
      const cd c = phi(j);
      quiet = std::abs(c) < 1e-8 ? quiet + 1 : 0;
      for (std::size_t l = 0; l < local.size(); ++l) {
        if (std::abs(local[l]) > 0.5 * period) continue;  // outside the support
        const double term = (c * std::polar(1.0, -j * step * local[l])).real() / period;
        sum[l] += j == 0 ? term : 2.0 * term;
      }
    }
    d.values = sum;
    d.method = "fourier";
    d.sampling = "point values";
    d.parameters["frame"] = model.tool_frame ? "tool" : "base";
    d.parameters["orientation_period_rad"] = period;
    out["orientation"] = std::move(d);
  }
  if (grids.count("full")) {
    if (model.tool_frame)
      throw InvalidInput("grids.full", "is not available with fourier.frame: tool");
    out["full"] = full_density(plan, plan.full_spectrum(model.factors), grids.at("full"));
  }
}

std::vector<std::pair<double, double>> nominal_arm(const SE2Chain& chain) {
  std::vector<std::pair<double, double>> points;
  SE2 g = chain.base;
  points.emplace_back(g.x(), g.y());
  for (const auto& link : chain.links) {
    g = g * SE2::rotation(link.nominal_angle) * SE2::translation(link.length, 0.0);
    points.emplace_back(g.x(), g.y());
  }
  const SE2 tool = g * chain.tool;
  if (chain.tool.x() != 0.0 || chain.tool.y() != 0.0) points.emplace_back(tool.x(), tool.y());
  return points;
}

}  // namespace kinerr
