#include "kinerr/se2/spectrum.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

#include "core/i_power.hpp"
#include "core/parallel_for.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/parallel.hpp"
#include "kinerr/core/quadrature.hpp"

namespace kinerr {

namespace {

using detail::i_power;

using cd = std::complex<double>;

void require_band_limit(int band_limit) {
  if (band_limit < 0 || band_limit > kMaxBandLimit)
    throw InvalidInput("band_limit", "must lie in [0, " + std::to_string(kMaxBandLimit) +
                                         "], got " + std::to_string(band_limit));
}

}  // namespace

Eigen::MatrixXcd se2_iur(const SE2& g, double p, int band_limit) {
  require_band_limit(band_limit);
  if (!std::isfinite(p) || p < 0.0) throw InvalidInput("p", "must be finite and >= 0");
  const int d = 2 * band_limit + 1;
  std::vector<double> bessel(static_cast<std::size_t>(2 * band_limit + 1));
  bessel_j_orders(2 * band_limit, p * g.r(), bessel);
  const double phi = g.phi(), theta = g.theta();
  Eigen::MatrixXcd u(d, d);
  for (int m = -band_limit; m <= band_limit; ++m)
    for (int n = -band_limit; n <= band_limit; ++n) {
      // eq. 4: u_mn = i^(n-m) exp(-i [n theta + (m-n) phi]) J_{n-m}(p r)
      const int k = n - m;
      const double j = k >= 0 ? bessel[static_cast<std::size_t>(k)]
                              : ((-k) % 2 ? -bessel[static_cast<std::size_t>(-k)]
                                          : bessel[static_cast<std::size_t>(-k)]);
      u(m + band_limit, n + band_limit) = i_power(k) * std::polar(j, -(n * theta + (m - n) * phi));
    }
  return u;
}

RadialQuadrature RadialQuadrature::paper_uniform(double dp, int count) {
  if (!std::isfinite(dp) || !(dp > 0.0))
    throw InvalidInput("p_grid.step", "must be finite and > 0");
  if (count < 1) throw InvalidInput("p_grid.count", "must be at least 1");
  // step 1e308 with count 2 would give infinite nodes and weights (p_max dp is the largest weight).
  if (!std::isfinite(dp * count) || !std::isfinite(dp * count * dp))
    throw InvalidInput("p_grid.step", "step x count (p_max) and step x p_max must be finite");
  if (count > kMaxRadialNodes)
    throw ResourceLimit("p_grid.count: " + std::to_string(count) + " nodes, more than " +
                        std::to_string(kMaxRadialNodes));
  RadialQuadrature q;
  q.rule = "paper_uniform";
  q.parameters = {{"rule", q.rule}, {"step", dp}, {"count", count}, {"p_max", dp * count}};
  for (int k = 1; k <= count; ++k) {
    q.nodes.push_back(k * dp);
    q.weights.push_back(dp * k * dp);
  }
  return q;
}

RadialQuadrature RadialQuadrature::trapezoid(double dp, int count) {
  RadialQuadrature q = paper_uniform(dp, count);
  q.rule = "trapezoid";
  q.parameters["rule"] = q.rule;
  q.weights.back() *= 0.5;
  // Euler-Maclaurin at p = 0 for the odd integrand g(p) = p h(p): -(dp^2/12) (g'(pmax) - g'(0));
  // the p = 0 part is +(dp^2/12) h(0). The pmax part is dropped with the truncated tail.
  q.nodes.insert(q.nodes.begin(), 0.0);
  q.weights.insert(q.weights.begin(), dp * dp / 12.0);
  return q;
}

RadialQuadrature RadialQuadrature::gauss_legendre(double pmax, int panels, int order) {
  if (!std::isfinite(pmax) || !(pmax > 0.0))
    throw InvalidInput("p_grid.p_max", "must be finite and > 0");
  if (panels < 1) throw InvalidInput("p_grid.panels", "must be at least 1");
  if (order < 1 || order > 200) throw InvalidInput("p_grid.order", "must lie in [1, 200]");
  if (static_cast<long long>(panels) * order > kMaxRadialNodes)
    throw ResourceLimit(
        "p_grid: panels x order = " + std::to_string(static_cast<long long>(panels) * order) +
        " nodes, more than " + std::to_string(kMaxRadialNodes));
  RadialQuadrature q;
  q.rule = "gauss_legendre";
  q.parameters = {{"rule", q.rule}, {"p_max", pmax}, {"panels", panels}, {"order", order}};
  std::vector<double> x, w;
  gauss_legendre_rule(order, x, w);
  const double width = pmax / panels;
  for (int panel = 0; panel < panels; ++panel) {
    const double mid = (panel + 0.5) * width;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double p = mid + 0.5 * width * x[i];
      q.nodes.push_back(p);
      q.weights.push_back(0.5 * width * w[i] * p);
    }
  }
  return q;
}

double RadialQuadrature::pmax() const { return nodes.empty() ? 0.0 : nodes.back(); }

void RadialQuadrature::validate() const {
  if (nodes.empty() || nodes.size() != weights.size())
    throw InvalidInput("p_grid", "needs as many weights as nodes, and at least one node");
  for (std::size_t k = 0; k < nodes.size(); ++k)
    if (!std::isfinite(nodes[k]) || nodes[k] < 0.0 || !std::isfinite(weights[k]))
      throw InvalidInput("p_grid", "nodes must be finite and >= 0, weights finite");
}

SE2SpectrumPlan::SE2SpectrumPlan(int band_limit, RadialQuadrature quadrature)
    : band_limit_(band_limit), quadrature_(std::move(quadrature)) {
  require_band_limit(band_limit);
  quadrature_.validate();
}

const SE2SpectrumPlan::TranslationTables& SE2SpectrumPlan::translation_tables(double r) const {
  // References stay valid after the lock is released: map nodes do not move, and the tables
  // are never erased or changed once built.
  const std::lock_guard<std::mutex> lock(translation_cache_->mutex);
  auto it = translation_cache_->tables.find(r);
  if (it != translation_cache_->tables.end()) return *it->second;
  std::vector<double> arguments(quadrature_.nodes);
  for (double& x : arguments) x *= r;
  auto tables = std::make_unique<TranslationTables>();
  tables->by_node = BesselTable(2 * band_limit_, arguments);
  const int width = 2 * band_limit_;
  tables->signed_orders.resize(static_cast<Eigen::Index>(node_count()), 2 * width + 1);
  for (std::size_t k = 0; k < node_count(); ++k)
    for (int j = -width; j <= width; ++j)
      tables->signed_orders(static_cast<Eigen::Index>(k), j + width) =
          tables->by_node.signed_order(k, j);
  tables->node_bandwidth.assign(node_count(), 0);
  for (std::size_t k = 0; k < node_count(); ++k) {
    for (int j = width; j > 0; --j)
      if (std::abs(tables->by_node.at(k, j)) >= kNegligibleBessel) {
        tables->node_bandwidth[k] = j;
        break;
      }
    tables->bandwidth = std::max(tables->bandwidth, tables->node_bandwidth[k]);
  }
  return *translation_cache_->tables.emplace(r, std::move(tables)).first->second;
}

int SE2SpectrumPlan::translation_bandwidth(double r) const {
  return translation_tables(r).bandwidth;
}

int SE2SpectrumPlan::translation_bandwidth(double r, std::size_t first_node,
                                           std::size_t count) const {
  const auto& widths = translation_tables(r).node_bandwidth;
  if (first_node + count > widths.size())
    throw InvalidInput("nodes", "range exceeds the plan's nodes");
  int width = 0;
  for (std::size_t k = first_node; k < first_node + count; ++k) width = std::max(width, widths[k]);
  return width;
}

void SE2SpectrumPlan::set_threads(int threads) {
  if (threads < 0) throw InvalidInput("threads", "must be >= 0 (0: all cores)");
  threads_ = threads;
}

int SE2SpectrumPlan::threads() const { return resolve_threads(threads_); }

const BesselTable& SE2SpectrumPlan::translation_bessel(double r) const {
  return translation_tables(r).by_node;
}

const Eigen::MatrixXd& SE2SpectrumPlan::translation_bessel_signed(double r) const {
  return translation_tables(r).signed_orders;
}

std::vector<FactorRun> find_factor_runs(std::span<const SE2FactorPtr> factors) {
  // Factors as small integers, equal for equal keys; a factor without a key equals only itself.
  std::vector<std::size_t> id(factors.size());
  std::unordered_map<std::string, std::size_t> classes;
  for (std::size_t i = 0; i < factors.size(); ++i) {
    if (!factors[i]) throw InvalidInput("factors[" + std::to_string(i) + "]", "is null");
    std::string key = factors[i]->identity_key();
    if (key.empty())  // '\n' cannot start a non-empty key of the built-in factors
      key = std::string(1, '\n').append(
          std::to_string(reinterpret_cast<std::uintptr_t>(factors[i].get())));
    id[i] = classes.emplace(std::move(key), classes.size()).first->second;
  }
  std::vector<FactorRun> runs;
  std::size_t i = 0;
  while (i < factors.size()) {
    FactorRun best{i, 1, 1};
    const std::size_t left = factors.size() - i;
    for (std::size_t period = 1; period <= std::min(kMaxRunPeriod, left / 2); ++period) {
      std::size_t same = 0;  // factors after the first block that continue the pattern
      while (period + same < left && id[i + period + same] == id[i + same % period]) ++same;
      const std::size_t repeats = 1 + same / period;
      if (repeats >= 2 && repeats * period > best.repeats * best.period)
        best = {i, period, repeats};
    }
    runs.push_back(best);
    i += best.period * best.repeats;
  }
  return runs;
}

namespace {

/// Nodes per block of position_row(): fixed, so the work split never depends on the thread count.
constexpr std::size_t kNodeBlock = 32;
/// Speed of Eigen's complex matrix products per estimated multiply-add relative to the row
/// products' (measured 0.69 at M = 8 and 0.72 at M = 32 for 1000 links, BM_RunPowersPositionRow:
/// without AVX the complex products need shuffles); the cost model divides by it.
constexpr double kMatrixProductSpeedup = 0.7;

/// B = F_{begin+period-1} ... F_begin at node k.
Eigen::MatrixXcd block_matrix(const SE2SpectrumPlan& plan, std::span<const SE2FactorPtr> factors,
                              const FactorRun& run, std::size_t k) {
  Eigen::MatrixXcd block, factor;
  factors[run.begin]->fourier_matrix(plan, k, block);
  for (std::size_t j = 1; j < run.period; ++j) {
    factors[run.begin + j]->fourier_matrix(plan, k, factor);
    block = (factor * block).eval();
  }
  return block;
}

/// True if repeated squaring of the block matrix is cheaper than the run's row products.
bool row_power_is_cheaper(const SE2SpectrumPlan& plan, std::span<const SE2FactorPtr> factors,
                          const FactorRun& run) {
  if (run.repeats < 2) return false;
  double row_cost = 0.0;
  for (std::size_t j = 0; j < run.period; ++j) row_cost += factors[run.begin + j]->row_cost(plan);
  row_cost *= static_cast<double>(run.repeats);
  const double d = plan.dimension();
  const auto k = static_cast<unsigned long long>(run.repeats);
  const double products =
      static_cast<double>(run.period - 1) + static_cast<double>(std::bit_width(k) - 1);
  const double power_cost =
      (4.0 * d * d * d * products + 4.0 * d * d * static_cast<double>(std::popcount(k))) /
      kMatrixProductSpeedup;
  return power_cost < row_cost;
}

}  // namespace

Eigen::MatrixXcd SE2SpectrumPlan::position_row(std::span<const SE2FactorPtr> factors) const {
  // e_0^T F_K ... F_1 at every node: start from e_0 and multiply from the tip factor down to the
  // base factor, run by run.
  const auto runs = find_factor_runs(factors);
  std::vector<bool> power(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r)
    power[r] = runs[r].repeats >= 2 && (run_power_policy_ == RunPowerPolicy::matrix_powers ||
                                        (run_power_policy_ == RunPowerPolicy::automatic &&
                                         row_power_is_cheaper(*this, factors, runs[r])));
  const std::size_t nodes = node_count();
  const int d = dimension();
  Eigen::MatrixXcd out(static_cast<Eigen::Index>(nodes), d);
  const std::size_t blocks = (nodes + kNodeBlock - 1) / kNodeBlock;
  auto process_block = [&](std::size_t b) {
    const std::size_t first = b * kNodeBlock, count = std::min(kNodeBlock, nodes - first);
    Eigen::MatrixXcd rows = Eigen::MatrixXcd::Zero(static_cast<Eigen::Index>(count), d);
    rows.col(band_limit_).setOnes();
    for (std::size_t r = runs.size(); r-- > 0;) {
      const FactorRun& run = runs[r];
      if (power[r]) {
        // v B^k by repeated squaring: v <- v B^(2^j) for each set bit j of k.
        for (std::size_t i = 0; i < count; ++i) {
          Eigen::MatrixXcd square = block_matrix(*this, factors, run, first + i);
          Eigen::RowVectorXcd v = rows.row(static_cast<Eigen::Index>(i));
          for (std::size_t k = run.repeats;;) {
            if (k & 1U) v = (v * square).eval();
            k >>= 1U;
            if (k == 0) break;
            square = (square * square).eval();
          }
          rows.row(static_cast<Eigen::Index>(i)) = v;
        }
        continue;
      }
      for (std::size_t repeat = 0; repeat < run.repeats; ++repeat)
        for (std::size_t j = run.period; j-- > 0;)
          factors[run.begin + j]->apply_right_nodes(*this, first, rows);
    }
    out.middleRows(static_cast<Eigen::Index>(first), static_cast<Eigen::Index>(count)) = rows;
  };
  if (blocks == 0) return out;
  process_block(0);  // alone first: fills the lazily built caches before threads share them
  detail::parallel_for(blocks - 1, threads(), [&](std::size_t b) { process_block(b + 1); });
  return out;
}

std::vector<Eigen::MatrixXcd> SE2SpectrumPlan::full_spectrum(
    std::span<const SE2FactorPtr> factors) const {
  const auto runs = find_factor_runs(factors);
  const int d = dimension();
  std::vector<Eigen::MatrixXcd> spectrum(node_count());
  auto process_node = [&](std::size_t k) {
    Eigen::MatrixXcd product = Eigen::MatrixXcd::Identity(d, d);
    bool identity = true;  // the first factor's matrix is the product: no multiplication by I
    for (const FactorRun& run : runs) {
      if (run.repeats >= 2 && run_power_policy_ != RunPowerPolicy::row_products) {
        // B^k (F_{j-1} ... F_1) by repeated squaring of the block matrix B.
        Eigen::MatrixXcd square = block_matrix(*this, factors, run, k);
        for (std::size_t n = run.repeats;;) {
          if (n & 1U) {
            product = identity ? square : (square * product).eval();
            identity = false;
          }
          n >>= 1U;
          if (n == 0) break;
          square = (square * square).eval();
        }
        continue;
      }
      for (std::size_t repeat = 0; repeat < run.repeats; ++repeat)
        for (std::size_t j = 0; j < run.period; ++j) {
          // F_j ... F_1 <- F_j (F_{j-1} ... F_1), base first.
          if (identity) {
            factors[run.begin + j]->fourier_matrix(*this, k, product);
            identity = false;
          } else {
            factors[run.begin + j]->apply_left(*this, k, product);
          }
        }
    }
    spectrum[k] = std::move(product);
  };
  if (spectrum.empty()) return spectrum;
  process_node(0);  // alone first: fills the lazily built caches before threads share them
  detail::parallel_for(spectrum.size() - 1, threads(), [&](std::size_t k) { process_node(k + 1); });
  return spectrum;
}

std::vector<std::complex<double>> SE2SpectrumPlan::orientation_coefficients(
    std::span<const SE2FactorPtr> factors, int band_limit) const {
  const int n_max = band_limit < 0 ? band_limit_ : band_limit;
  require_band_limit(n_max);
  std::vector<cd> c(static_cast<std::size_t>(2 * n_max + 1), cd(1.0, 0.0));
  for (int n = -n_max; n <= n_max; ++n)
    for (const auto& factor : factors)
      c[static_cast<std::size_t>(n + n_max)] *= factor->orientation_coefficient(n);
  return c;
}

}  // namespace kinerr
