#include "kinerr/se2_spectrum.hpp"

#include <cmath>
#include <numbers>

#include "kinerr/errors.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;

void require_band_limit(int band_limit) {
  if (band_limit < 0 || band_limit > kMaxBandLimit)
    throw InvalidInput("band_limit", "must lie in [0, " + std::to_string(kMaxBandLimit) + "], got " +
                                         std::to_string(band_limit));
}

/// i^k for any integer k.
cd i_power(int k) {
  switch (((k % 4) + 4) % 4) {
    case 0: return {1.0, 0.0};
    case 1: return {0.0, 1.0};
    case 2: return {-1.0, 0.0};
    default: return {0.0, -1.0};
  }
}

/// Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on P_order (our own, with the
/// Tricomi initial guesses); accurate to a few ulps for the orders kinerr uses (<= 200).
void gauss_legendre_unit(int order, std::vector<double>& x, std::vector<double>& w) {
  x.assign(static_cast<std::size_t>(order), 0.0);
  w.assign(static_cast<std::size_t>(order), 0.0);
  const double n = order;
  for (int i = 0; i < (order + 1) / 2; ++i) {
    double t = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double derivative = 0.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = t;
      for (int k = 2; k <= order; ++k) {
        const double p2 = ((2.0 * k - 1.0) * t * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (t * p1 - p0) / (t * t - 1.0);
      const double delta = p1 / derivative;
      t -= delta;
      if (std::abs(delta) < 1e-16) break;
    }
    const auto lo = static_cast<std::size_t>(i), hi = static_cast<std::size_t>(order - 1 - i);
    x[lo] = -t;
    x[hi] = t;
    w[lo] = w[hi] = 2.0 / ((1.0 - t * t) * derivative * derivative);
  }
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
  if (!std::isfinite(dp) || !(dp > 0.0)) throw InvalidInput("p_grid.step", "must be finite and > 0");
  if (count < 1) throw InvalidInput("p_grid.count", "must be at least 1");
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
  if (!std::isfinite(pmax) || !(pmax > 0.0)) throw InvalidInput("p_grid.p_max", "must be finite and > 0");
  if (panels < 1) throw InvalidInput("p_grid.panels", "must be at least 1");
  if (order < 1 || order > 200) throw InvalidInput("p_grid.order", "must lie in [1, 200]");
  RadialQuadrature q;
  q.rule = "gauss_legendre";
  q.parameters = {{"rule", q.rule}, {"p_max", pmax}, {"panels", panels}, {"order", order}};
  std::vector<double> x, w;
  gauss_legendre_unit(order, x, w);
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
  auto it = translation_cache_.find(r);
  if (it != translation_cache_.end()) return *it->second;
  std::vector<double> arguments(quadrature_.nodes);
  for (double& x : arguments) x *= r;
  auto tables = std::make_unique<TranslationTables>();
  tables->by_node = BesselTable(2 * band_limit_, arguments);
  const int width = 2 * band_limit_;
  tables->signed_orders.resize(static_cast<Eigen::Index>(node_count()), 2 * width + 1);
  for (std::size_t k = 0; k < node_count(); ++k)
    for (int j = -width; j <= width; ++j)
      tables->signed_orders(static_cast<Eigen::Index>(k), j + width) = tables->by_node.signed_order(k, j);
  return *translation_cache_.emplace(r, std::move(tables)).first->second;
}

const BesselTable& SE2SpectrumPlan::translation_bessel(double r) const {
  return translation_tables(r).by_node;
}

const Eigen::MatrixXd& SE2SpectrumPlan::translation_bessel_signed(double r) const {
  return translation_tables(r).signed_orders;
}

Eigen::MatrixXcd SE2SpectrumPlan::position_row(std::span<const SE2FactorPtr> factors) const {
  // e_0^T F_K ... F_1 at every node: start from e_0 and multiply from the tip factor down to the
  // base factor.
  Eigen::MatrixXcd rows = Eigen::MatrixXcd::Zero(static_cast<Eigen::Index>(node_count()), dimension());
  rows.col(band_limit_).setOnes();
  for (auto it = factors.rbegin(); it != factors.rend(); ++it) (*it)->apply_right(*this, rows);
  return rows;
}

std::vector<Eigen::MatrixXcd> SE2SpectrumPlan::full_spectrum(
    std::span<const SE2FactorPtr> factors) const {
  const int d = dimension();
  std::vector<Eigen::MatrixXcd> spectrum(node_count());
  Eigen::MatrixXcd factor_matrix;
  for (std::size_t k = 0; k < node_count(); ++k) {
    Eigen::MatrixXcd product = Eigen::MatrixXcd::Identity(d, d);
    for (const auto& factor : factors) {
      // F_j ... F_1 <- F_j (F_{j-1} ... F_1), base first.
      factor->fourier_matrix(*this, k, factor_matrix);
      product = factor_matrix * product;
    }
    spectrum[k] = std::move(product);
  }
  return spectrum;
}

std::vector<std::complex<double>> SE2SpectrumPlan::orientation_coefficients(
    std::span<const SE2FactorPtr> factors, int band_limit) const {
  const int n_max = band_limit < 0 ? band_limit_ : band_limit;
  require_band_limit(n_max);
  std::vector<cd> c(static_cast<std::size_t>(2 * n_max + 1), cd(1.0, 0.0));
  for (int n = -n_max; n <= n_max; ++n)
    for (const auto& factor : factors) c[static_cast<std::size_t>(n + n_max)] *= factor->orientation_coefficient(n);
  return c;
}

}  // namespace kinerr
