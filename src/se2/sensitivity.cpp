// Tolerance queries and their spread gradients (include/kinerr/se2/sensitivity.hpp).
#include "kinerr/se2/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <functional>
#include <numbers>

#include "core/parallel_for.hpp"
#include "kinerr/circle/angle.hpp"
#include "kinerr/circle/spread.hpp"
#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/factors.hpp"
#include "kinerr/se2/link_error.hpp"

namespace kinerr {
namespace {

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;
constexpr std::size_t kBlock = 32;  // nodes per parallel block

std::string field(const SpreadParameter& p) {
  return "links[" + std::to_string(p.link) + "]." +
         (p.kind == SpreadParameter::Kind::joint ? "joint_error" : "length_error");
}

const SE2Link& link_of(const SE2Chain& chain, const SpreadParameter& p) {
  if (p.link >= chain.links.size()) throw InvalidInput(field(p), "no such link");
  return chain.links[p.link];
}

bool is_identity(const SE2& g) { return g.x() == 0.0 && g.y() == 0.0 && g.theta() == 0.0; }

/// rows <- rows D for one node block [first, first + rows.rows()).
using Apply = std::function<void(const SE2SpectrumPlan&, std::size_t, Eigen::MatrixXcd&)>;

struct Factorised {
  std::vector<SE2FactorPtr> factors;  // shift first, as factorize() after it
  std::vector<Apply> derivatives;     // per parameter
  std::vector<std::size_t> index;     // per parameter: its factor
};

Apply joint_derivative(const SE2Link& link) {
  const AngleErrorModelPtr model = link.joint_error;
  const double theta0 = link.nominal_angle;
  return [model, theta0](const SE2SpectrumPlan& plan, std::size_t, Eigen::MatrixXcd& rows) {
    const int m = plan.band_limit();
    for (int n = -m; n <= m; ++n)
      rows.col(n + m) *= std::polar(1.0, n * theta0) * fourier_coefficient_derivative(*model, n);
  };
}

Apply length_derivative(const SE2Link& link, const SE2FactorPtr& factor) {
  const double length = link.length;
  if (const auto* normal = dynamic_cast<const NormalLengthError*>(link.length_error.get())) {
    const double s = normal->stddev();
    return [factor, s](const SE2SpectrumPlan& plan, std::size_t first, Eigen::MatrixXcd& rows) {
      factor->apply_right_nodes(plan, first, rows);
      const int m = plan.band_limit();
      Eigen::MatrixXcd out = -2.0 * rows;
      for (int n = -m; n <= m; ++n) {
        if (n + 2 <= m) out.col(n + m) -= rows.col(n + 2 + m);
        if (n - 2 >= -m) out.col(n + m) -= rows.col(n - 2 + m);
      }
      for (Eigen::Index k = 0; k < out.rows(); ++k) {
        const double p = plan.node(first + static_cast<std::size_t>(k));
        out.row(k) *= 0.25 * s * p * p;
      }
      rows = std::move(out);
    };
  }
  if (const auto* uniform = dynamic_cast<const UniformLengthError*>(link.length_error.get())) {
    const double w = uniform->width();
    return [factor, w, length](const SE2SpectrumPlan& plan, std::size_t first,
                               Eigen::MatrixXcd& rows) {
      Eigen::MatrixXcd mean = rows;
      factor->apply_right_nodes(plan, first, mean);
      const SE2 ends[2] = {SE2::translation(length + 0.5 * w, 0.0),
                           SE2::translation(length - 0.5 * w, 0.0)};
      const cd weights[2] = {0.5 / w, 0.5 / w};
      apply_weighted_elements(plan, first, rows, ends, weights);
      rows -= mean / w;
    };
  }
  throw InvalidInput("links[].length_error", "no spread (normal or uniform length errors only)");
}

/// factorize(chain) with T(-x0) in front, remembering which factor each parameter enters.
Factorised factorise(const SE2Chain& chain, const Eigen::Vector2d& target,
                     std::span<const SpreadParameter> parameters, LengthFactorCache* cache) {
  chain.validate();
  Factorised out;
  if (target.norm() > 0.0)
    out.factors.push_back(make_fixed_transform(SE2::translation(-target.x(), -target.y())));
  if (!is_identity(chain.base)) out.factors.push_back(make_fixed_transform(chain.base));
  std::vector<std::size_t> joint(chain.links.size()), length(chain.links.size(), SIZE_MAX);
  for (std::size_t i = 0; i < chain.links.size(); ++i) {
    const SE2Link& link = chain.links[i];
    joint[i] = out.factors.size();
    out.factors.push_back(make_joint_rotation(link.nominal_angle, link.joint_error));
    if (link.length_error) {
      length[i] = out.factors.size();
      out.factors.push_back(cache ? cache->get(link.length, link.length_error)
                                  : make_length_error_factor(link.length, link.length_error));
    } else if (link.length != 0.0) {
      out.factors.push_back(make_fixed_transform(SE2::translation(link.length, 0.0)));
    }
    if (link.end_frame_error)
      for (auto& f : make_frame_error_factors(*link.end_frame_error))
        out.factors.push_back(std::move(f));
  }
  if (!is_identity(chain.tool)) out.factors.push_back(make_fixed_transform(chain.tool));
  for (const SpreadParameter& p : parameters) {
    spread_value(chain, p);  // refuses a parameter the chain lacks
    const SE2Link& link = chain.links[p.link];
    if (p.kind == SpreadParameter::Kind::joint) {
      out.index.push_back(joint[p.link]);
      out.derivatives.push_back(joint_derivative(link));
    } else {
      out.index.push_back(length[p.link]);
      out.derivatives.push_back(length_derivative(link, out.factors[length[p.link]]));
    }
  }
  return out;
}

/// eps J_1(p eps) / p times mu: the disc weights per node (eps^2 / 2 at p = 0).
std::vector<double> disc_weights(const SE2SpectrumPlan& plan, double eps) {
  const auto& q = plan.quadrature();
  std::vector<double> w(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    const double x = q.nodes[k] * eps;
    double j[2];
    bessel_j_orders(1, x, std::span<double>(j, 2));
    w[k] = q.weights[k] * (x == 0.0 ? 0.5 * eps * eps : eps * j[1] / q.nodes[k]);
  }
  return w;
}

/// Psi_j and its parameter derivatives for one block of nodes (partial sums over the block).
void block_psi(const SE2SpectrumPlan& plan, const Factorised& f, int j, std::size_t first,
               std::size_t count, const std::vector<double>& weights, std::vector<cd>& out) {
  const int band = plan.band_limit();
  const auto rows_n = static_cast<Eigen::Index>(count);
  const std::size_t K = f.factors.size();
  Eigen::MatrixXcd rows = Eigen::MatrixXcd::Zero(rows_n, plan.dimension());
  rows.col(j + band).setOnes();
  auto read = [&](const Eigen::MatrixXcd& r) {
    cd sum = 0.0;
    for (Eigen::Index k = 0; k < rows_n; ++k)
      sum += weights[first + static_cast<std::size_t>(k)] * r(k, j + band);
    return sum;
  };
  // suffix[q] = e_j^T F_{K-1} ... F_{q+1}: the rows before factor q is applied.
  std::vector<Eigen::MatrixXcd> suffix(K);
  for (std::size_t q = K; q-- > 0;) {
    suffix[q] = rows;
    f.factors[q]->apply_right_nodes(plan, first, rows);
  }
  out.assign(1 + f.index.size(), 0.0);
  out[0] = read(rows);
  for (std::size_t a = 0; a < f.index.size(); ++a) {
    const std::size_t q = f.index[a];
    Eigen::MatrixXcd r = suffix[q];
    f.derivatives[a](plan, first, r);
    for (std::size_t i = q; i-- > 0;) f.factors[i]->apply_right_nodes(plan, first, r);
    out[1 + a] = read(r);
  }
}

/// Psi_j and derivatives summed over all nodes: blocks in parallel, the first alone (it fills the
/// plan's and the factors' lazy caches), partial sums added in block order.
std::vector<cd> psi(const SE2SpectrumPlan& plan, const Factorised& f, int j,
                    const std::vector<double>& weights) {
  const std::size_t nodes = plan.node_count();
  const std::size_t blocks = (nodes + kBlock - 1) / kBlock;
  std::vector<std::vector<cd>> parts(blocks);
  auto run = [&](std::size_t b) {
    const std::size_t first = b * kBlock;
    block_psi(plan, f, j, first, std::min(kBlock, nodes - first), weights, parts[b]);
  };
  std::vector<cd> total(1 + f.index.size(), 0.0);
  if (blocks == 0) return total;
  run(0);
  detail::parallel_for(blocks - 1, plan.threads(), [&](std::size_t b) { run(b + 1); });
  for (const auto& part : parts)
    for (std::size_t i = 0; i < total.size(); ++i) total[i] += part[i];
  return total;
}

}  // namespace

SE2FactorPtr LengthFactorCache::get(double length, const LengthErrorModelPtr& model) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it)
    if (it->length == length && it->model == model) {
      std::rotate(it, it + 1, entries_.end());
      return entries_.back().factor;
    }
  if (entries_.size() >= kCapacity) entries_.erase(entries_.begin());
  entries_.push_back({length, model, make_length_error_factor(length, model)});
  return entries_.back().factor;
}

double spread_value(const SE2Chain& chain, const SpreadParameter& p) {
  const SE2Link& link = link_of(chain, p);
  if (p.kind == SpreadParameter::Kind::joint) {
    if (!link.joint_error) throw InvalidInput(field(p), "the joint is exact (no error model)");
    const auto s = angle_spread(*link.joint_error);
    if (!s)
      throw InvalidInput(field(p),
                         "the family has no single spread (wrapped normal, von Mises, uniform "
                         "backlash, wrapped Cauchy or a shift of one)");
    return *s;
  }
  if (!link.length_error) throw InvalidInput(field(p), "the link length is exact");
  if (const auto* n = dynamic_cast<const NormalLengthError*>(link.length_error.get()))
    return n->stddev();
  if (const auto* u = dynamic_cast<const UniformLengthError*>(link.length_error.get()))
    return u->width();
  throw InvalidInput(field(p), "no spread (normal or uniform length errors only)");
}

std::string spread_name(const SE2Chain& chain, const SpreadParameter& p) {
  spread_value(chain, p);
  const SE2Link& link = chain.links[p.link];
  if (p.kind == SpreadParameter::Kind::joint) return angle_spread_name(*link.joint_error);
  return dynamic_cast<const NormalLengthError*>(link.length_error.get()) ? "stddev" : "width";
}

SE2Chain with_spreads(const SE2Chain& chain, std::span<const SpreadParameter> parameters,
                      std::span<const double> spreads) {
  if (parameters.size() != spreads.size())
    throw InvalidInput("spreads", "one spread per parameter expected");
  SE2Chain out = chain;
  for (std::size_t a = 0; a < parameters.size(); ++a) {
    const SpreadParameter& p = parameters[a];
    spread_value(chain, p);
    SE2Link& link = out.links[p.link];
    if (!std::isfinite(spreads[a]) || !(spreads[a] > 0.0))
      throw InvalidInput(field(p), "spread must be finite and > 0");
    if (p.kind == SpreadParameter::Kind::joint)
      link.joint_error = with_angle_spread(*link.joint_error, spreads[a]);
    else if (dynamic_cast<const NormalLengthError*>(link.length_error.get()))
      link.length_error = std::make_shared<NormalLengthError>(spreads[a]);
    else
      link.length_error = std::make_shared<UniformLengthError>(spreads[a]);
  }
  return out;
}

QueryGradient tolerance_query(const SE2SpectrumPlan& plan, const SE2Chain& chain,
                              const ToleranceQuery& query,
                              std::span<const SpreadParameter> parameters,
                              LengthFactorCache* cache) {
  if (!std::isfinite(query.eps) || !(query.eps > 0.0))
    throw InvalidInput("eps", "must be finite and > 0");
  if (query.delta && (!std::isfinite(*query.delta) || !(*query.delta > 0.0)))
    throw InvalidInput("delta", "must be finite and > 0");
  if (!query.target.allFinite() || !std::isfinite(query.theta0))
    throw InvalidInput("target", "must be finite");
  const Factorised f = factorise(chain, query.target, parameters, cache);
  const std::vector<double> weights = disc_weights(plan, query.eps);
  QueryGradient result;
  result.gradient.assign(parameters.size(), 0.0);
  std::vector<cd> p0 = psi(plan, f, 0, weights);
  if (!query.delta) {
    result.value = p0[0].real();
    for (std::size_t a = 0; a < parameters.size(); ++a) result.gradient[a] = p0[1 + a].real();
    return result;
  }
  const double delta = *query.delta, theta0 = wrap_angle(query.theta0);
  const double w0 = std::min(1.0, delta / pi);  // delta >= pi: the whole circle
  auto add = [&](const std::vector<cd>& values, cd coefficient, double scale) {
    result.value += scale * (coefficient * values[0]).real();
    for (std::size_t a = 0; a < parameters.size(); ++a)
      result.gradient[a] += scale * (coefficient * values[1 + a]).real();
    return std::abs(scale * (coefficient * values[0]).real());
  };
  add(p0, w0, 1.0);
  int quiet = 0, j = 1;
  for (; j <= plan.band_limit() && delta < pi; ++j) {
    const cd a = std::polar(std::sin(j * delta) / (pi * j), -j * theta0);
    const double term = add(psi(plan, f, j, weights), a, 2.0);
    quiet = term < query.joint_tolerance ? quiet + 1 : 0;
    if (quiet >= 8) {
      ++j;
      break;
    }
  }
  result.frequencies = j;
  return result;
}

}  // namespace kinerr
