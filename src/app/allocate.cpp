// `kinerr allocate`: optimiser, stack-ups, certificate and outputs
// (include/kinerr/app/allocate.hpp; the method is stated in docs/conventions.md, "Tolerance
// allocation").
#include "kinerr/app/allocate.hpp"

#include <boost/math/distributions/normal.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <numeric>
#include <sstream>
#include <tuple>

#include "kinerr/app/io.hpp"
#include "kinerr/app/output_set.hpp"
#include "kinerr/app/sweep.hpp"
#include "kinerr/circle/angle.hpp"
#include "kinerr/circle/joint_error_families.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/factorize.hpp"

namespace kinerr {
namespace {

constexpr double pi = std::numbers::pi;

/// Constraints c_i(u) >= 0 on the log-spreads u, normalised to O(1), with their gradients.
struct Constraints {
  std::size_t count = 0;
  std::function<double(std::size_t, const std::vector<double>&)> value;
  std::function<std::vector<double>(std::size_t, const std::vector<double>&)> gradient;
};

std::vector<double> exp_of(const std::vector<double>& u) {
  std::vector<double> s(u.size());
  for (std::size_t j = 0; j < u.size(); ++j) s[j] = std::exp(u[j]);
  return s;
}

double total_cost(const std::vector<AllocationVariable>& vars, const std::vector<double>& s) {
  double c = 0.0;
  for (std::size_t j = 0; j < vars.size(); ++j) c += vars[j].cost(s[j]);
  return c;
}

/// One SQP step: minimise the cost's second-order model in u (diagonal: the cost is separable)
/// subject to the linearised active constraints and the box lo <= u + d <= hi, |d| <= radius,
/// by coordinate ascent on the dual (each multiplier by bisection: the residual is monotone).
std::vector<double> qp_step(const std::vector<AllocationVariable>& vars,
                            const std::vector<double>& u, const std::vector<double>& c,
                            const std::vector<std::vector<double>>& g, double radius) {
  const std::size_t n = u.size(), m = c.size();
  const double scale = total_cost(vars, exp_of(u));
  std::vector<double> grad(n), hess(n), lo(n), hi(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double a = vars[j].cost(std::exp(u[j])) / scale, k = vars[j].exponent;
    grad[j] = -k * a, hess[j] = std::max(k * k * a, 1e-9);
    lo[j] = std::max(std::log(vars[j].lower) - u[j], -radius);
    hi[j] = std::min(std::log(vars[j].upper) - u[j], radius);
  }
  std::vector<double> lambda(m, 0.0), d(n);
  auto primal = [&] {
    for (std::size_t j = 0; j < n; ++j) {
      double v = -grad[j];
      for (std::size_t i = 0; i < m; ++i) v += lambda[i] * g[i][j];
      d[j] = std::clamp(v / hess[j], lo[j], hi[j]);
    }
  };
  auto residual = [&](std::size_t i) {
    primal();
    double r = c[i];
    for (std::size_t j = 0; j < n; ++j) r += g[i][j] * d[j];
    return r;
  };
  for (int sweep = 0; sweep < 60; ++sweep) {
    double change = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double old = lambda[i];
      lambda[i] = 0.0;
      if (residual(i) < 0.0) {
        double a = 0.0, b = 1.0;
        while (lambda[i] = b, residual(i) < 0.0 && b < 1e12) a = b, b *= 4.0;
        for (int it = 0; it < 60; ++it) {
          lambda[i] = 0.5 * (a + b);
          (residual(i) < 0.0 ? a : b) = lambda[i];
        }
        lambda[i] = b;
      }
      change = std::max(change, std::abs(lambda[i] - old) / (1.0 + lambda[i]));
    }
    if (change < 1e-10) break;
  }
  primal();
  return d;
}

struct OptimiseStats {
  int iterations = 0;
};

/// Active constraints: the smallest values, within 0.5 of the worst, at most 6.
std::vector<std::size_t> active_set(const std::vector<double>& c) {
  std::vector<std::size_t> order(c.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return c[a] < c[b]; });
  std::vector<std::size_t> out;
  for (std::size_t i : order)
    if (out.size() < 6 && c[i] <= c[order[0]] + 0.5) out.push_back(i);
  return out;
}

std::vector<double> clamp_box(const std::vector<AllocationVariable>& vars, std::vector<double> u) {
  for (std::size_t j = 0; j < u.size(); ++j)
    u[j] = std::clamp(u[j], std::log(vars[j].lower), std::log(vars[j].upper));
  return u;
}

/// Continuous allocation (docs/conventions.md, "Tolerance allocation"): feasible descent on the
/// log-spreads. From a point on the boundary min_i c_i = 0, an SQP step (qp_step: the cost's
/// model, the active constraints linearised, a trust radius) proposes d; restoration then moves
/// u + d along u + t (every spread scaled by e^t, within the box) back to the boundary by secant
/// steps on min_i c_i; the step is taken if the cost fell, else the radius shrinks. The cost
/// falls monotonically, so the iteration cannot cycle. The constraints are watched on a subset
/// (the poses within 0.5 of the worst at the last full pass, at least 8): every pose is checked
/// at the start and at the end, and a pose found violated at the end joins the watch and the
/// iteration resumes.
std::vector<double> optimise_continuous(const std::vector<AllocationVariable>& vars,
                                        const Constraints& cons, std::vector<double> u,
                                        OptimiseStats& stats) {
  constexpr double kBoundaryTolerance = 2e-3;  // accept 0 <= min c <= this (normalised)
  const std::size_t n = u.size();
  u = clamp_box(vars, u);
  auto shift = [&](const std::vector<double>& x, double t) {
    std::vector<double> y = x;
    for (double& v : y) v += t;
    return clamp_box(vars, y);
  };
  auto full = [&](const std::vector<double>& x) {
    std::vector<double> c(cons.count);
    for (std::size_t i = 0; i < cons.count; ++i) c[i] = cons.value(i, x);
    return c;
  };
  auto watch_of = [](const std::vector<double>& c) {
    std::vector<std::size_t> order(c.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return c[a] < c[b]; });
    std::vector<std::size_t> w;
    for (std::size_t i : order)
      if (w.size() < 8 || c[i] <= c[order[0]] + 0.5) w.push_back(i);
    return w;
  };
  auto minimum = [&](const std::vector<double>& x, const std::vector<std::size_t>& watch,
                     std::size_t& worst) {
    double m = std::numeric_limits<double>::infinity();
    for (std::size_t i : watch)
      if (const double v = cons.value(i, x); v < m) m = v, worst = i;
    return m;
  };
  // The largest t (to the accuracy kBoundaryTolerance) with min c(u + t) >= 0 on the watch.
  auto restore = [&](const std::vector<double>& x,
                     const std::vector<std::size_t>& watch) -> std::optional<std::vector<double>> {
    std::size_t worst = watch.front();
    double t0 = 0.0, f0 = minimum(x, watch, worst);
    if (f0 >= 0.0 && f0 <= kBoundaryTolerance) return x;
    const std::vector<double> g = cons.gradient(worst, x);
    double slope = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      if (x[j] > std::log(vars[j].lower) || g[j] > 0.0) slope += g[j];
    if (!(slope < 0.0)) slope = -1.0;
    // lo: the largest t found feasible, hi: the smallest found infeasible (t = 0 is one of them).
    constexpr double inf = std::numeric_limits<double>::infinity();
    double lo = f0 >= 0.0 ? 0.0 : -inf, hi = f0 >= 0.0 ? inf : 0.0;
    double best = f0 >= 0.0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    double t1 = std::clamp(-(f0 - 0.5 * kBoundaryTolerance) / slope, -2.0, 2.0);
    for (int it = 0; it < 16; ++it) {
      if (std::isfinite(lo) && std::isfinite(hi) && !(t1 > lo && t1 < hi)) t1 = 0.5 * (lo + hi);
      const double f1 = minimum(shift(x, t1), watch, worst);
      if (f1 >= 0.0) {
        lo = std::max(lo, t1), best = std::isnan(best) ? t1 : std::max(best, t1);
        if (f1 <= kBoundaryTolerance) break;
      } else {
        hi = std::min(hi, t1);
        if (t1 < -40.0) return std::nullopt;  // infeasible at the lower bounds
      }
      // A secant only through two distinct points with a falling value; otherwise a unit step.
      const double secant = t1 != t0 ? (f1 - f0) / (t1 - t0) : 0.0;
      double t2 = secant < 0.0 ? t1 - (f1 - 0.5 * kBoundaryTolerance) / secant
                               : t1 + (f1 < 0.0 ? -1.0 : 1.0);
      if (!std::isfinite(t2)) t2 = t1 + (f1 < 0.0 ? -1.0 : 1.0);
      t0 = t1, f0 = f1, t1 = std::clamp(t2, t1 - 4.0, t1 + 4.0);
    }
    if (std::isnan(best)) return std::nullopt;
    return shift(x, best);
  };
  std::vector<std::size_t> watch = watch_of(full(u));
  auto restored = restore(u, watch);
  if (!restored)
    throw InvalidInput("allocate.variables",
                       "no allocation within the bounds meets the requirement");
  u = *restored;
  double cost = total_cost(vars, exp_of(u)), radius = 0.3;
  for (int round = 0; round < 4; ++round) {
    for (int it = 0; it < 40; ++it) {
      ++stats.iterations;
      std::vector<double> c;
      for (std::size_t i : watch) c.push_back(cons.value(i, u));
      std::vector<double> ca;
      std::vector<std::vector<double>> ga;
      for (std::size_t k : active_set(c))
        ca.push_back(c[k]), ga.push_back(cons.gradient(watch[k], u));
      const std::vector<double> d = qp_step(vars, u, ca, ga, radius);
      double step = 0.0;
      std::vector<double> x = u;
      for (std::size_t j = 0; j < n; ++j) x[j] += d[j], step = std::max(step, std::abs(d[j]));
      if (step < 1e-4) break;
      const auto y = restore(clamp_box(vars, x), watch);
      const double next =
          y ? total_cost(vars, exp_of(*y)) : std::numeric_limits<double>::infinity();
      // Stop when a step gains less than 1e-4 of the cost, or the radius falls below 0.01
      // (spreads within 1 %): the allocation's cost is then within ~1e-4 of the optimum.
      if (next < cost) {
        const bool small = cost - next < 1e-4 * cost;
        u = *y, cost = next, radius = std::min(1.0, 1.5 * radius);
        if (small) break;
      } else {
        radius *= 0.3;
        if (radius < 0.01) break;
      }
    }
    // Every pose at the end: a violated pose joins the watch and the iteration resumes.
    const std::vector<double> c = full(u);
    if (*std::min_element(c.begin(), c.end()) >= 0.0) return u;
    const auto more = watch_of(c);
    for (std::size_t i : more)
      if (std::find(watch.begin(), watch.end(), i) == watch.end()) watch.push_back(i);
    restored = restore(u, watch);
    if (!restored) break;
    u = *restored, cost = total_cost(vars, exp_of(u)), radius = 0.5;
  }
  const std::vector<double> c = full(u);
  if (*std::min_element(c.begin(), c.end()) < 0.0)
    throw InvalidInput("allocate.variables",
                       "no allocation within the bounds meets the requirement");
  return u;
}

/// Grades: every combination in order of cost; the first that meets every constraint wins. A
/// combination looser (index >=) in every variable than a failed one fails too and is skipped;
/// the constraints are tried most-recently-violated first.
std::vector<double> optimise_grades(const std::vector<AllocationVariable>& vars,
                                    const Constraints& cons, OptimiseStats& stats) {
  const std::size_t n = vars.size();
  std::size_t combos = 1;
  for (const auto& v : vars) combos *= v.grades.size();
  std::vector<std::vector<int>> index(combos, std::vector<int>(n));
  std::vector<double> cost(combos, 0.0);
  for (std::size_t c = 0; c < combos; ++c) {
    std::size_t rest = c;
    for (std::size_t j = n; j-- > 0;) {
      index[c][j] = static_cast<int>(rest % vars[j].grades.size());
      rest /= vars[j].grades.size();
      cost[c] += vars[j].grades[static_cast<std::size_t>(index[c][j])].second;
    }
  }
  std::vector<std::size_t> order(combos);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return cost[a] < cost[b]; });
  std::vector<std::vector<int>> failed;
  std::vector<std::size_t> tries(cons.count);
  std::iota(tries.begin(), tries.end(), 0);
  for (std::size_t c : order) {
    const auto& idx = index[c];
    const bool dominated = std::any_of(failed.begin(), failed.end(), [&](const auto& f) {
      for (std::size_t j = 0; j < n; ++j)
        if (idx[j] < f[j]) return false;
      return true;
    });
    if (dominated) continue;
    ++stats.iterations;
    std::vector<double> u(n);
    for (std::size_t j = 0; j < n; ++j)
      u[j] = std::log(vars[j].grades[static_cast<std::size_t>(idx[j])].first);
    bool ok = true;
    for (std::size_t k = 0; k < tries.size() && ok; ++k)
      if (cons.value(tries[k], u) < 0.0) {
        ok = false;
        std::rotate(tries.begin(), tries.begin() + static_cast<long>(k),
                    tries.begin() + static_cast<long>(k) + 1);
      }
    if (ok) return u;
    failed.push_back(idx);
  }
  throw InvalidInput("allocate.variables", "no grade combination meets the requirement");
}

/// The tolerance band of a spread: the half-width T = tau s of the interval holding p of the
/// error (the whole play for bounded families): normal-like tau = z_{(1+p)/2}, uniform 1/2,
/// Cauchy tan(pi p / 2).
double band_factor(const SE2Chain& chain, const SpreadParameter& parameter, double p) {
  const std::string name = spread_name(chain, parameter);
  if (name == "width") return 0.5;
  if (name == "scale") return std::tan(0.5 * pi * p);
  return boost::math::quantile(boost::math::normal(), 0.5 * (1.0 + p));
}

/// Lever arm of each link's joint at a pose: |tool point - joint|.
std::vector<double> lever_arms(const SE2Chain& chain) {
  std::vector<double> out;
  SE2 g = chain.base;
  const Eigen::Vector2d tool = chain.nominal_end_pose().translation();
  for (const auto& link : chain.links) {
    out.push_back((tool - g.translation()).norm());
    g = g * SE2::rotation(link.nominal_angle) * SE2::translation(link.length, 0.0);
  }
  return out;
}

struct Context {
  const AllocateConfig& config;
  SE2SpectrumPlan plan;
  std::vector<SE2Chain> chains;  // per pose, the configuration's spreads
  std::vector<ToleranceQuery> queries;
  std::vector<SpreadParameter> params;
  std::size_t evaluations = 0;
  LengthFactorCache factor_cache;
  // Per variable: the model of each spread asked for, so that chains share model objects (and
  // the length factors their tables) across evaluations.
  std::vector<std::vector<std::pair<double, SE2Chain>>> models;

  explicit Context(const AllocateConfig& c)
      : config(c), plan(c.run.fourier_spec.band_limit, c.run.fourier_spec.quadrature) {
    plan.set_threads(resolve_threads(c.run.threads));
    for (const auto& v : c.allocate.variables) params.push_back(v.parameter);
    models.resize(params.size());
    for (const auto& angles : c.poses) {
      chains.push_back(chain_at_pose(c.run.chain, angles));
      const SE2 nominal = chains.back().nominal_end_pose();
      ToleranceQuery q;
      q.target = nominal.translation();
      q.theta0 = nominal.theta();
      q.eps = c.allocate.eps;
      q.delta = c.allocate.delta;
      // The orientation series stops below 1e-4 of the failure budget 1 - p per term.
      q.joint_tolerance = 1e-4 * (1.0 - c.allocate.probability);
      queries.push_back(q);
    }
  }
  /// The pose's chain with the spreads, its models taken from (or added to) `models`.
  SE2Chain chain(std::size_t pose, const std::vector<double>& spreads) {
    SE2Chain out = chains[pose];
    for (std::size_t j = 0; j < params.size(); ++j) {
      auto& list = models[j];
      auto it = std::find_if(list.begin(), list.end(),
                             [&](const auto& m) { return m.first == spreads[j]; });
      if (it == list.end()) {
        if (list.size() >= 64) list.erase(list.begin());
        list.emplace_back(spreads[j], with_spreads(chains[0], std::span(&params[j], 1),
                                                   std::span(&spreads[j], 1)));
        it = list.end() - 1;
      }
      const SE2Link& from = it->second.links[params[j].link];
      SE2Link& to = out.links[params[j].link];
      if (params[j].kind == SpreadParameter::Kind::joint)
        to.joint_error = from.joint_error;
      else
        to.length_error = from.length_error;
    }
    return out;
  }
  QueryGradient query(std::size_t pose, const std::vector<double>& spreads, bool gradient) {
    ++evaluations;
    const SE2Chain c = chain(pose, spreads);
    return gradient ? tolerance_query(plan, c, queries[pose], params, &factor_cache)
                    : tolerance_query(plan, c, queries[pose], {}, &factor_cache);
  }
};

Constraints probability_constraints(Context& ctx, double target) {
  Constraints c;
  c.count = ctx.chains.size();
  const double budget = 1.0 - target;
  c.value = [&ctx, target, budget](std::size_t i, const std::vector<double>& u) {
    return (ctx.query(i, exp_of(u), false).value - target) / budget;
  };
  c.gradient = [&ctx, budget](std::size_t i, const std::vector<double>& u) {
    const std::vector<double> s = exp_of(u);
    const QueryGradient q = ctx.query(i, s, true);
    std::vector<double> g(s.size());
    for (std::size_t j = 0; j < s.size(); ++j) g[j] = q.gradient[j] * s[j] / budget;
    return g;
  };
  return c;
}

/// Worst case (sum) or RSS stack-up of the tolerance bands at every pose: position eps, and the
/// orientation delta (the joints' bands alone) when the requirement has one. Errors of the arm
/// that are not variables add their fixed bands.
Constraints stack_up_constraints(const Context& ctx, bool rss) {
  const AllocateConfig& config = ctx.config;
  const double p = config.allocate.probability;
  const std::size_t poses = ctx.chains.size(), n = ctx.params.size();
  auto arms = std::make_shared<std::vector<std::vector<double>>>();  // [constraint][variable]
  auto fixed = std::make_shared<std::vector<double>>();
  auto limit = std::make_shared<std::vector<double>>();
  std::vector<double> tau(n);
  for (std::size_t j = 0; j < n; ++j) tau[j] = band_factor(config.run.chain, ctx.params[j], p);
  auto is_variable = [&](const SpreadParameter& q) {
    return std::any_of(ctx.params.begin(), ctx.params.end(),
                       [&](const auto& v) { return v.kind == q.kind && v.link == q.link; });
  };
  auto add = [&](const std::vector<double>& lever, bool orientation, double bound) {
    std::vector<double> a(n);
    double f = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const bool joint = ctx.params[j].kind == SpreadParameter::Kind::joint;
      a[j] =
          orientation ? (joint ? tau[j] : 0.0) : tau[j] * (joint ? lever[ctx.params[j].link] : 1.0);
    }
    for (std::size_t l = 0; l < config.run.chain.links.size(); ++l)
      for (auto kind : {SpreadParameter::Kind::joint, SpreadParameter::Kind::length}) {
        const SpreadParameter q{kind, l};
        if (is_variable(q) || (orientation && kind == SpreadParameter::Kind::length)) continue;
        try {
          const double s = spread_value(config.run.chain, q);
          const double band =
              band_factor(config.run.chain, q, p) * s *
              (orientation || kind == SpreadParameter::Kind::length ? 1.0 : lever[l]);
          f += rss ? band * band : band;
        } catch (const InvalidInput&) {
        }
      }
    arms->push_back(std::move(a));
    fixed->push_back(f);
    limit->push_back(bound);
  };
  for (std::size_t i = 0; i < poses; ++i)
    add(lever_arms(ctx.chains[i]), false, config.allocate.eps);
  if (config.allocate.delta) add({}, true, *config.allocate.delta);
  Constraints c;
  c.count = arms->size();
  c.value = [=](std::size_t i, const std::vector<double>& u) {
    double sum = (*fixed)[i];
    for (std::size_t j = 0; j < u.size(); ++j) {
      const double b = (*arms)[i][j] * std::exp(u[j]);
      sum += rss ? b * b : b;
    }
    return 1.0 - (rss ? std::sqrt(sum) : sum) / (*limit)[i];
  };
  c.gradient = [=](std::size_t i, const std::vector<double>& u) {
    std::vector<double> g(u.size());
    double sum = (*fixed)[i];
    for (std::size_t j = 0; j < u.size(); ++j) {
      const double b = (*arms)[i][j] * std::exp(u[j]);
      sum += rss ? b * b : b;
      g[j] = rss ? b * b : b;
    }
    const double root = std::sqrt(std::max(sum, 1e-300));
    for (double& v : g) v = -(rss ? v / root : v) / (*limit)[i];
    return g;
  };
  return c;
}

std::vector<double> start_point(const AllocateConfig& config) {
  std::vector<double> u;
  for (const auto& v : config.allocate.variables) u.push_back(0.5 * std::log(v.lower * v.upper));
  return u;
}

Allocation evaluate(Context& ctx, const std::string& method, const std::vector<double>& u,
                    double required, std::vector<double>* per_pose) {
  Allocation a;
  a.method = method;
  a.spreads = exp_of(u);
  a.cost = total_cost(ctx.config.allocate.variables, a.spreads);
  a.min_probability = 2.0;
  for (std::size_t i = 0; i < ctx.chains.size(); ++i) {
    const double p = ctx.query(i, a.spreads, false).value;
    if (per_pose) per_pose->push_back(p);
    if (p < a.min_probability) a.min_probability = p, a.worst_pose = i;
  }
  a.feasible = a.min_probability >= required;
  return a;
}

/// P(|x - x0| < eps [, |theta - theta0| < delta]) by Monte Carlo from the factors' own draws:
/// blocks of 65536 draws, block b from Rng::stream(seed, b), the same streams at every pose.
std::pair<double, double> monte_carlo(const SE2Chain& chain, const ToleranceQuery& q,
                                      std::uint64_t samples, std::uint64_t seed) {
  const auto factors = factorize(chain);
  constexpr std::uint64_t kBlock = 65536;
  std::uint64_t inside = 0;
  for (std::uint64_t b = 0, done = 0; done < samples; ++b) {
    Rng rng = Rng::stream(seed, b);
    const std::uint64_t count = std::min(kBlock, samples - done);
    for (std::uint64_t s = 0; s < count; ++s) {
      SE2 g = SE2::identity();
      for (const auto& f : factors) g = g * f->sample(rng);
      bool in = (g.translation() - q.target).norm() < q.eps;
      if (in && q.delta) in = std::abs(wrap_angle(g.theta() - q.theta0)) < *q.delta;
      inside += in ? 1 : 0;
    }
    done += count;
  }
  const double p = double(inside) / double(samples);
  return {p, std::sqrt(std::max(p * (1.0 - p), 1.0 / double(samples)) / double(samples))};
}

}  // namespace

bool AllocationResult::certified() const {
  return !certificate.empty() &&
         std::all_of(certificate.begin(), certificate.end(), [](const auto& c) { return c.holds; });
}

AllocationResult allocate(const AllocateConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  const AllocateSpec& spec = config.allocate;
  Context ctx(config);
  AllocationResult result;
  OptimiseStats stats;
  const Constraints probability = probability_constraints(ctx, spec.target());
  const std::vector<double> u =
      spec.graded() ? optimise_grades(spec.variables, probability, stats)
                    : optimise_continuous(spec.variables, probability, start_point(config), stats);
  result.best = evaluate(ctx, "kinerr", u, spec.target(), &result.probabilities);
  result.iterations = stats.iterations;
  for (const bool rss : {false, true}) {
    OptimiseStats s;
    const Constraints c = stack_up_constraints(ctx, rss);
    try {
      const std::vector<double> v =
          spec.graded() ? optimise_grades(spec.variables, c, s)
                        : optimise_continuous(spec.variables, c, start_point(config), s);
      result.stack_ups.push_back(
          evaluate(ctx, rss ? "rss" : "worst_case", v, spec.probability, nullptr));
    } catch (const InvalidInput&) {
      Allocation none;
      none.method = rss ? "rss" : "worst_case";
      result.stack_ups.push_back(none);  // no stack-up allocation within the bounds
    }
  }
  // Binding poses: within (1 - p)/10 of the worst Fourier P, lowest first.
  std::vector<std::size_t> order(result.probabilities.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
    return result.probabilities[a] < result.probabilities[b];
  });
  const double band = 0.1 * (1.0 - spec.probability);
  for (std::size_t i : order)
    if (result.probabilities[i] <= result.probabilities[order[0]] + band &&
        result.binding_poses.size() < spec.max_certified_poses)
      result.binding_poses.push_back(i);
  result.samples = spec.certificate_samples, result.seed = spec.certificate_seed;
  for (std::size_t i : result.binding_poses) {
    const SE2Chain chain = ctx.chain(i, result.best.spreads);
    const auto [p, se] = monte_carlo(chain, ctx.queries[i], result.samples, result.seed);
    result.certificate.push_back(
        {i, result.probabilities[i], p, se, p >= spec.probability - 3.0 * se});
  }
  for (const auto& c : result.certificate)
    if (c.pose == result.best.worst_pose)
      result.best.monte_carlo = c.monte_carlo, result.best.standard_error = c.standard_error;
  for (Allocation& a : result.stack_ups) {
    if (a.spreads.empty()) continue;
    const SE2Chain chain = ctx.chain(a.worst_pose, a.spreads);
    std::tie(a.monte_carlo, a.standard_error) =
        monte_carlo(chain, ctx.queries[a.worst_pose], result.samples, result.seed);
  }
  result.evaluations = ctx.evaluations;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

namespace {

double unit_of(const AllocateConfig& config, const AllocationVariable& v) {
  const bool deg = config.run.angle_unit != "rad";
  return v.parameter.kind == SpreadParameter::Kind::joint && deg ? 180.0 / pi : 1.0;
}

std::string g17(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

nlohmann::json allocation_json(const AllocateConfig& config, const Allocation& a) {
  nlohmann::json spreads = nlohmann::json::object();
  for (std::size_t j = 0; j < a.spreads.size(); ++j)
    spreads[config.allocate.variables[j].name] =
        a.spreads[j] * unit_of(config, config.allocate.variables[j]);
  if (a.spreads.empty()) return {{"method", a.method}, {"found", false}};
  return {{"method", a.method},
          {"found", true},
          {"spreads", spreads},
          {"cost", a.cost},
          {"min_probability", a.min_probability},
          {"worst_pose", a.worst_pose},
          {"monte_carlo_at_worst_pose",
           {{"probability", a.monte_carlo}, {"standard_error", a.standard_error}}},
          {"meets_requirement", a.min_probability >= config.allocate.probability}};
}

}  // namespace

nlohmann::json allocation_report(const AllocateConfig& config, const AllocationResult& r) {
  const AllocateSpec& spec = config.allocate;
  const double to_angle = config.run.angle_unit == "rad" ? 1.0 : 180.0 / pi;
  nlohmann::json vars = nlohmann::json::array();
  for (const auto& v : spec.variables) {
    nlohmann::json j{
        {"name", v.name},
        {"spread", spread_name(config.run.chain, v.parameter)},
        {"unit", v.parameter.kind == SpreadParameter::Kind::joint ? config.run.angle_unit
                                                                  : config.run.chain.length_unit}};
    const double u = unit_of(config, v);
    if (v.grades.empty()) {
      j["bounds"] = {v.lower * u, v.upper * u};
      j["cost"] = {{"coefficient", v.coefficient / std::pow(u, v.exponent)},
                   {"exponent", v.exponent}};
    } else {
      nlohmann::json g = nlohmann::json::array();
      for (const auto& [s, price] : v.grades) g.push_back({s * u, price});
      j["grades"] = g;
    }
    vars.push_back(j);
  }
  nlohmann::json binding = nlohmann::json::array();
  for (std::size_t i : r.binding_poses) {
    std::vector<double> angles;
    for (double a : config.poses[i]) angles.push_back(a * to_angle);
    binding.push_back({{"pose", i}, {"joints", angles}, {"probability", r.probabilities[i]}});
  }
  nlohmann::json certificate = nlohmann::json::array();
  for (const auto& c : r.certificate)
    certificate.push_back({{"pose", c.pose},
                           {"fourier", c.fourier},
                           {"monte_carlo", c.monte_carlo},
                           {"standard_error", c.standard_error},
                           {"holds", c.holds}});
  nlohmann::json stack = nlohmann::json::array();
  for (const auto& a : r.stack_ups) stack.push_back(allocation_json(config, a));
  nlohmann::json requirement{{"eps", spec.eps}, {"probability", spec.probability}};
  if (spec.delta) requirement["delta"] = *spec.delta * to_angle;
  return nlohmann::json{
      {"kind", "allocation"},
      {"run", config.run.name},
      {"requirement", requirement},
      {"margin", spec.margin},
      {"design_target", spec.target()},
      {"poses", config.poses.size()},
      {"pose_source", config.pose_source},
      {"units", {{"length", config.run.chain.length_unit}, {"angle", config.run.angle_unit}}},
      {"band_limit", config.run.fourier_spec.band_limit},
      {"variables", vars},
      {"optimiser", spec.graded() ? "grades: cost-ordered enumeration with dominance pruning"
                                  : "SQP on log-spreads with Fourier gradients, then restoration"},
      {"allocation", allocation_json(config, r.best)},
      {"stack_ups", stack},
      {"binding_poses", binding},
      {"certificate",
       {{"samples", r.samples},
        {"seed", r.seed},
        {"rule", "Monte Carlo P >= p - 3 SE at every binding pose"},
        {"poses", certificate},
        {"holds", r.certified()}}},
      {"iterations", r.iterations},
      {"pose_evaluations", r.evaluations},
      {"seconds", r.seconds}};
}

void write_allocation_outputs(const AllocateConfig& config, const AllocationResult& r,
                              const std::filesystem::path& directory) {
  OutputSet set(directory, config.run.name);
  const std::string stem = config.run.name + "-allocation";
  const AllocateSpec& spec = config.allocate;
  write_file_atomically(directory / (stem + ".json"), allocation_report(config, r).dump(2) + "\n");
  set.add(stem + ".json");
  std::string csv = "method,variable,spread,unit,cost,min_probability\n";
  for (const Allocation* a : {&r.best, &r.stack_ups[0], &r.stack_ups[1]}) {
    if (a->spreads.empty()) continue;
    for (std::size_t j = 0; j < spec.variables.size(); ++j) {
      const auto& v = spec.variables[j];
      csv += a->method + "," + v.name + "," + g17(a->spreads[j] * unit_of(config, v)) + "," +
             (v.parameter.kind == SpreadParameter::Kind::joint ? config.run.angle_unit
                                                               : config.run.chain.length_unit) +
             "," + g17(v.cost(a->spreads[j])) + "," + g17(a->min_probability) + "\n";
    }
    csv += a->method + ",total,,," + g17(a->cost) + "," + g17(a->min_probability) + "\n";
  }
  write_file_atomically(directory / (stem + ".csv"), csv);
  set.add(stem + ".csv");
  set.publish();
}

std::string format_allocation(const AllocateConfig& config, const AllocationResult& r) {
  std::ostringstream out;
  const AllocateSpec& spec = config.allocate;
  char line[256];
  std::snprintf(
      line, sizeof line, "%s: P(|x - x0| < %g%s) >= %g at %zu poses (design target %g)\n",
      config.run.name.c_str(), spec.eps,
      spec.delta
          ? (", |theta - theta0| < " +
             std::to_string(*spec.delta * (config.run.angle_unit == "rad" ? 1.0 : 180.0 / pi)))
                .c_str()
          : "",
      spec.probability, config.poses.size(), spec.target());
  out << line;
  out << "method        cost        min P     MC P (worst pose)      ";
  for (const auto& v : spec.variables) out << " " << v.name;
  out << "\n";
  for (const Allocation* a : {&r.best, &r.stack_ups[0], &r.stack_ups[1]}) {
    if (a->spreads.empty()) {
      out << a->method << ": none within the bounds\n";
      continue;
    }
    std::snprintf(line, sizeof line, "%-12s %10.5g  %.6f  %.6f +- %.6f ", a->method.c_str(),
                  a->cost, a->min_probability, a->monte_carlo, a->standard_error);
    out << line;
    for (std::size_t j = 0; j < a->spreads.size(); ++j) {
      std::snprintf(line, sizeof line, " %.4g", a->spreads[j] * unit_of(config, spec.variables[j]));
      out << line;
    }
    out << "\n";
  }
  for (const auto& c : r.certificate) {
    std::snprintf(line, sizeof line,
                  "certificate pose %zu: Fourier %.6f, Monte Carlo %.6f +- %.6f (%s)\n", c.pose,
                  c.fourier, c.monte_carlo, c.standard_error, c.holds ? "holds" : "FAILS");
    out << line;
  }
  out << "certificate " << (r.certified() ? "holds" : "DOES NOT HOLD") << " (" << r.samples
      << " samples, seed " << r.seed << "); " << r.evaluations << " pose evaluations, " << r.seconds
      << " s\n";
  return out.str();
}

}  // namespace kinerr
