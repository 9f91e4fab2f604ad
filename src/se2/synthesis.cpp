#include "kinerr/se2/synthesis.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/i_power.hpp"
#include "core/parallel_for.hpp"
#include "core/simd_kernels.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

using detail::i_power;

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

double parity(int order) { return (order % 2 == 0) ? 1.0 : -1.0; }

void require_row_shape(const SE2SpectrumPlan& plan, const Eigen::MatrixXcd& row) {
  if (row.rows() != static_cast<Eigen::Index>(plan.node_count()) || row.cols() != plan.dimension())
    throw InvalidInput("position_row", "shape does not match the plan (nodes x (2M+1))");
}

/// Barycentric weights (-1)^i C(q-1, i) of Lagrange interpolation on q equispaced nodes.
std::vector<double> equispaced_barycentric_weights(int q) {
  std::vector<double> w(static_cast<std::size_t>(q));
  double binomial = 1.0;
  for (int i = 0; i < q; ++i) {
    w[static_cast<std::size_t>(i)] = (i % 2 ? -1.0 : 1.0) * binomial;
    binomial = binomial * (q - 1 - i) / (i + 1);
  }
  return w;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
namespace {
// The grid's description without its values (a grid from make_polar_grid holds zeros already).
GridDensity without_values(const GridDensity& grid) {
  GridDensity out;
  out.kind = grid.kind;
  out.axes = grid.axes;
  out.method = grid.method;
  out.sampling = grid.sampling;
  out.parameters = grid.parameters;
  return out;
}
}  // namespace

SE2PolarSynthesis::SE2PolarSynthesis(const SE2SpectrumPlan& plan, const GridDensity& polar_grid)
    : template_(without_values(polar_grid)),
      band_limit_(plan.band_limit()),
      node_count_(plan.node_count()),
      threads_(plan.threads()) {
  if (polar_grid.kind != GridKind::polar_rphi || polar_grid.axes.size() != 2)
    throw InvalidInput("grid", "the polar synthesis needs a polar_rphi grid");
  const Axis& r_axis = polar_grid.axes[0];
  const Axis& phi_axis = polar_grid.axes[1];
  r_axis.validate();
  phi_axis.validate();
  if (r_axis.start < 0.0) throw InvalidInput("grid.r.start", "must be >= 0");
  radius_count_ = r_axis.count;

  const std::size_t orders = static_cast<std::size_t>(band_limit_) + 1;
  if (node_count_ != 0 && radius_count_ > std::vector<double>().max_size() / orders / node_count_)
    throw ResourceLimit("polar synthesis: (M + 1) x radii x nodes is too large");
  bessel_.resize(orders * radius_count_ * node_count_);
  weights_ = plan.quadrature().weights;
  // One radius at a time, its Bessel values straight into the order-major layout. The weights
  // mu_k go with the position row in execute() (11 x 300 products a call instead of a pass over
  // the whole table here).
  detail::parallel_for(radius_count_, threads_, [&](std::size_t j) {
    std::vector<double> arguments(node_count_);
    for (std::size_t k = 0; k < node_count_; ++k) arguments[k] = r_axis.value(j) * plan.node(k);
    bessel_j_order_major(
        band_limit_, arguments,
        std::span<double>(bessel_.data() + j * orders * node_count_, orders * node_count_));
  });

  plan_angular_symmetry(phi_axis);
}

void SE2PolarSynthesis::plan_angular_symmetry(const Axis& phi_axis) {
  const std::size_t count = phi_axis.count;
  const double h = phi_axis.step;
  // Symmetric grids: a full circle of 4Q angles starting at 0 or at half a step (q = 2 start / h
  // = 0 or 1), so that -phi_l and phi_l + pi are grid angles too. Others get no symmetry.
  const bool full_circle = std::abs(static_cast<double>(count) * h - 2 * pi) <= 1e-12 * 2 * pi;
  const double q = 2.0 * phi_axis.start / h;
  symmetry_offset_ = std::abs(q) <= 1e-9 ? 0 : 1;
  symmetric_ = full_circle && count % 4 == 0 && (std::abs(q) <= 1e-9 || std::abs(q - 1.0) <= 1e-9);
  representative_count_ = symmetric_ ? count / 4 + (symmetry_offset_ == 0 ? 1 : 0) : count;

  // Basis rows grouped: cos even n, cos odd n, sin even n, sin odd n.
  cos_row_.assign(static_cast<std::size_t>(band_limit_) + 1, 0);
  sin_row_.assign(static_cast<std::size_t>(band_limit_) + 1, 0);
  std::vector<std::pair<int, bool>> rows;  // (n, is_sine)
  for (int group = 0; group < 4; ++group) {
    group_begin_[group] = rows.size();
    const bool sine = group >= 2, odd = group % 2 == 1;
    for (int n = sine ? 1 : 0; n <= band_limit_; ++n)
      if ((n % 2 == 1) == odd) {
        (sine ? sin_row_ : cos_row_)[static_cast<std::size_t>(n)] = rows.size();
        rows.emplace_back(n, sine);
      }
  }
  group_begin_[4] = rows.size();
  // Rows padded with zeros to a multiple of four angles: the combination then has no scalar tail.
  angular_stride_ = (representative_count_ + 3) / 4 * 4;
  angular_.assign(rows.size() * angular_stride_, 0.0);
  for (std::size_t b = 0; b < rows.size(); ++b) {
    const auto [n, sine] = rows[b];
    for (std::size_t i = 0; i < representative_count_; ++i) {
      const double phi = phi_axis.value(i);
      const double value = n == 0 ? 1.0 : 2.0 * (sine ? std::sin(n * phi) : std::cos(n * phi));
      angular_[b * angular_stride_ + i] = value / (2 * pi);
    }
  }
}

GridDensity SE2PolarSynthesis::execute(const Eigen::MatrixXcd& position_row) const {
  GridDensity out = template_;
  out.values.resize(out.size());
  execute(position_row, out);
  return out;
}

void SE2PolarSynthesis::execute(const Eigen::MatrixXcd& position_row, GridDensity& out) const {
  if (position_row.rows() != static_cast<Eigen::Index>(node_count_) ||
      position_row.cols() != 2 * band_limit_ + 1)
    throw InvalidInput("position_row", "shape does not match the synthesis plan");
  if (out.kind != template_.kind || out.axes != template_.axes || out.values.size() != out.size())
    throw InvalidInput("out",
                       "must be a density on this plan's polar grid, with its values allocated");
  const std::size_t orders = static_cast<std::size_t>(band_limit_) + 1;
  const std::size_t terms = 2 * orders - 1;
  const std::size_t phi_count = template_.axes[1].count;
  const std::size_t reps = representative_count_;
  // mu_k f^_0n(p_k) for n = 0..M, order-major, split into real and imaginary parts.
  std::vector<double> row_re(orders * node_count_), row_im(orders * node_count_);
  for (std::size_t n = 0; n < orders; ++n) {
    const cd* column = position_row.col(static_cast<Eigen::Index>(n) + band_limit_).data();
    for (std::size_t k = 0; k < node_count_; ++k) {
      row_re[n * node_count_ + k] = weights_[k] * column[k].real();
      row_im[n * node_count_ + k] = weights_[k] * column[k].imag();
    }
  }
  // Coefficients i^(-n) (-1)^n, in the order of the angular basis rows.
  std::vector<cd> order_factor(orders);
  for (std::size_t n = 0; n < orders; ++n)
    order_factor[n] = i_power(-static_cast<int>(n)) * parity(static_cast<int>(n));

  // a_n(r_j) = i^(-n) (-1)^n sum_k mu_k f^_0n(p_k) J_n(p_k r_j)   (J_{-n} = (-1)^n J_n), then
  // p(r_j, .) = [Re a_0, Re a_1..a_M, Im a_1..a_M] times the angular rows. Blocks of radii share
  // one small scratch (a per-call buffer for all radii would be megabytes of fresh pages).
  constexpr std::size_t kRadiusBlock = 8;
  const std::size_t blocks = (radius_count_ + kRadiusBlock - 1) / kRadiusBlock;
  // Successive calls stream the table in alternate directions: the blocks a call reads last are
  // still in the core's L2 cache when the next call starts with them. Each radius's values do not
  // depend on the order.
  const bool backwards = (calls_.value.fetch_add(1, std::memory_order_relaxed) & 1U) != 0;
  detail::parallel_for(blocks, threads_, [&](std::size_t pass) {
    const std::size_t block = backwards ? blocks - 1 - pass : pass;
    const std::size_t stride = angular_stride_;
    std::vector<double> scratch(2 * kRadiusBlock * orders + terms + 4 * stride);
    double* block_re = scratch.data();
    double* block_im = block_re + kRadiusBlock * orders;
    double* group_coefficients = block_im + kRadiusBlock * orders;  // Re/Im a_n, basis rows' order
    double* partial = group_coefficients + terms;
    const std::size_t j_begin = block * kRadiusBlock;
    const std::size_t j_end = std::min(radius_count_, j_begin + kRadiusBlock);
    const std::size_t radius_stride = orders * node_count_;
    detail::dot2_rows_radii(bessel_.data() + j_begin * radius_stride, radius_stride,
                            j_end - j_begin, row_re.data(), row_im.data(), orders, node_count_,
                            block_re, block_im);
    for (std::size_t j = j_begin; j < j_end; ++j) {
      const double* re = block_re + (j - j_begin) * orders;
      const double* im = block_im + (j - j_begin) * orders;
      for (std::size_t n = 0; n < orders; ++n) {
        const cd a = order_factor[n] * cd(re[n], im[n]);
        group_coefficients[cos_row_[n]] = a.real();
        if (n > 0) group_coefficients[sin_row_[n]] = a.imag();
      }
      // Partial sums over the four groups at the representative angles, then every image with
      // its signs: the mirror phi -> -phi flips the sines, the half turn the odd orders.
      for (int g = 0; g < 4; ++g)
        detail::combine_rows(group_coefficients + group_begin_[g],
                             group_begin_[g + 1] - group_begin_[g],
                             angular_.data() + group_begin_[g] * stride, stride, stride,
                             partial + static_cast<std::size_t>(g) * stride);
      double* values = out.values.data() + j * phi_count;
      const double* cos_even = partial;
      const double* cos_odd = partial + stride;
      const double* sin_even = partial + 2 * stride;
      const double* sin_odd = partial + 3 * stride;
      if (!symmetric_) {
        for (std::size_t i = 0; i < reps; ++i)
          values[i] = (cos_even[i] + cos_odd[i]) + (sin_even[i] + sin_odd[i]);
        continue;
      }
      detail::write_symmetric_images(partial, stride, reps, phi_count, symmetry_offset_, values);
    }
  });
  out.method = "fourier";
  out.sampling = "point values";
}

// ---------------------------------------------------------------------------------------------
SE2RadialTable::SE2RadialTable(const RadialQuadrature& quadrature,
                               const Eigen::MatrixXcd& coefficients, std::vector<int> orders,
                               double r_max, int threads)
    : nodes_(quadrature.nodes),
      weights_(quadrature.weights),
      coefficients_(coefficients),
      orders_(std::move(orders)),
      r_max_(r_max) {
  if (!std::isfinite(r_max) || !(r_max > 0.0))
    throw InvalidInput("r_max", "must be finite and > 0");
  if (coefficients.rows() != static_cast<Eigen::Index>(nodes_.size()) ||
      coefficients.cols() != static_cast<Eigen::Index>(orders_.size()))
    throw InvalidInput("coefficients", "must have one row per node and one column per order");
  for (int o : orders_) max_order_ = std::max(max_order_, std::abs(o));
  const double pmax = std::max(quadrature.pmax(), 1e-300);
  step_ = std::min(kStepTimesPmax / pmax, r_max);
  margin_ = static_cast<std::size_t>(kInterpolationOrder / 2 + 1);
  // r_max p_max / 0.5 points, each a Bessel table per node: a density 1e-11 wide on a 1e-3 grid
  // asked for 4e7 points (minutes, gigabytes). Refuse what would take more than ~10 s.
  const double points = std::ceil(r_max / step_) + 2.0 * static_cast<double>(margin_) + 1.0;
  if (!(points * static_cast<double>(nodes_.size()) * static_cast<double>(max_order_ + 1) <= 2e9))
    throw ResourceLimit("radial table: r_max * p_max = " + std::to_string(r_max * pmax) +
                        " needs too many points for " + std::to_string(nodes_.size()) + " nodes");
  count_ = static_cast<std::size_t>(points);
  const std::size_t cols = orders_.size();
  table_.resize(count_ * cols);
  detail::parallel_for(count_, threads, [&](std::size_t j) {
    const double r = (static_cast<double>(j) - static_cast<double>(margin_)) * step_;
    direct(r, table_.data() + j * cols);
  });
}

void SE2RadialTable::direct(double r, std::complex<double>* out) const {
  const std::size_t cols = orders_.size();
  std::vector<double> bessel(static_cast<std::size_t>(max_order_) + 1);
  for (std::size_t c = 0; c < cols; ++c) out[c] = 0.0;
  for (std::size_t k = 0; k < nodes_.size(); ++k) {
    bessel_j_orders(max_order_, nodes_[k] * r, bessel);
    for (std::size_t c = 0; c < cols; ++c) {
      const int o = orders_[c];
      const double j = o >= 0 ? bessel[static_cast<std::size_t>(o)]
                              : parity(o) * bessel[static_cast<std::size_t>(-o)];
      out[c] += (weights_[k] * j) *
                coefficients_(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(c));
    }
  }
}

void SE2RadialTable::evaluate(double r, std::complex<double>* out) const {
  const std::size_t cols = orders_.size();
  const double t = r / step_ + static_cast<double>(margin_);
  const int q = kInterpolationOrder;
  const auto base = static_cast<long>(std::floor(t)) - (q / 2 - 1);
  if (!(r >= 0.0) || base < 0 || base + q > static_cast<long>(count_)) {
    direct(r, out);
    return;
  }
  static const std::vector<double> barycentric = equispaced_barycentric_weights(q);
  double lambda[kInterpolationOrder];
  double total = 0.0;
  for (int i = 0; i < q; ++i) {
    const double offset = t - static_cast<double>(base + i);
    if (offset == 0.0) {
      const cd* row = table_.data() + static_cast<std::size_t>(base + i) * cols;
      std::copy(row, row + cols, out);
      return;
    }
    lambda[i] = barycentric[static_cast<std::size_t>(i)] / offset;
    total += lambda[i];
  }
  for (std::size_t c = 0; c < cols; ++c) out[c] = 0.0;
  for (int i = 0; i < q; ++i) {
    const cd* row = table_.data() + static_cast<std::size_t>(base + i) * cols;
    const double w = lambda[i] / total;
    for (std::size_t c = 0; c < cols; ++c) out[c] += w * row[c];
  }
}

// ---------------------------------------------------------------------------------------------
namespace {
Eigen::MatrixXcd position_coefficients(const SE2SpectrumPlan& plan, const Eigen::MatrixXcd& row) {
  require_row_shape(plan, row);
  const int band = plan.band_limit();
  Eigen::MatrixXcd c(row.rows(), band + 1);
  for (int n = 0; n <= band; ++n) c.col(n) = i_power(-n) * row.col(n + band);
  return c;
}

std::vector<int> position_orders(int band) {
  std::vector<int> orders;
  for (int n = 0; n <= band; ++n) orders.push_back(-n);  // J_{-n}
  return orders;
}
}  // namespace

SE2PositionDensity::SE2PositionDensity(const SE2SpectrumPlan& plan,
                                       const Eigen::MatrixXcd& position_row, double r_max)
    : band_limit_(plan.band_limit()),
      threads_(plan.threads()),
      table_(plan.quadrature(), position_coefficients(plan, position_row),
             position_orders(plan.band_limit()), r_max, plan.threads()) {}

double SE2PositionDensity::synthesize(const std::complex<double>* a, double phi) const {
  double sum = a[0].real();
  const cd step = std::polar(1.0, -phi);
  cd phase = 1.0;
  for (int n = 1; n <= band_limit_; ++n) {
    phase *= step;
    if (n % 64 == 0) phase = std::polar(1.0, -n * phi);  // keep the recurrence from drifting
    sum += 2.0 * (a[n] * phase).real();
  }
  return sum / (2 * pi);
}

double SE2PositionDensity::operator()(double x, double y) const {
  std::vector<cd> a(static_cast<std::size_t>(band_limit_) + 1);
  table_.evaluate(std::hypot(x, y), a.data());
  return synthesize(a.data(), std::atan2(y, x));
}

double SE2PositionDensity::direct(double x, double y) const {
  std::vector<cd> a(static_cast<std::size_t>(band_limit_) + 1);
  table_.direct(std::hypot(x, y), a.data());
  return synthesize(a.data(), std::atan2(y, x));
}

GridDensity SE2PositionDensity::on_grid(const GridDensity& cartesian_grid) const {
  if (cartesian_grid.kind != GridKind::cartesian_xy || cartesian_grid.axes.size() != 2)
    throw InvalidInput("grid", "needs a cartesian_xy grid");
  GridDensity out = cartesian_grid;
  out.allocate();
  const Axis &x_axis = out.axes[0], &y_axis = out.axes[1];
  detail::parallel_for(x_axis.count, threads_, [&](std::size_t i) {
    std::vector<cd> a(static_cast<std::size_t>(band_limit_) + 1);
    for (std::size_t j = 0; j < y_axis.count; ++j) {
      const double x = x_axis.value(i), y = y_axis.value(j);
      table_.evaluate(std::hypot(x, y), a.data());
      out.values[i * y_axis.count + j] = synthesize(a.data(), std::atan2(y, x));
    }
  });
  out.method = "fourier";
  out.sampling = "point values";
  return out;
}

// ---------------------------------------------------------------------------------------------
GridDensity orientation_marginal(std::span<const std::complex<double>> coefficients,
                                 const GridDensity& orientation_grid) {
  if (orientation_grid.kind != GridKind::orientation || orientation_grid.axes.size() != 1)
    throw InvalidInput("grid", "needs an orientation grid");
  if (coefficients.size() % 2 == 0) throw InvalidInput("coefficients", "needs n = -N..N");
  const int band = static_cast<int>(coefficients.size() / 2);
  GridDensity out = orientation_grid;
  out.allocate();
  for (std::size_t l = 0; l < out.axes[0].count; ++l) {
    const double theta = out.axes[0].value(l);
    double sum = 0.0;
    for (int n = -band; n <= band; ++n)
      sum +=
          (coefficients[static_cast<std::size_t>(n + band)] * std::polar(1.0, -n * theta)).real();
    out.values[l] = sum / (2 * pi);
  }
  out.method = "fourier";
  out.sampling = "point values";
  return out;
}

GridDensity full_density(const SE2SpectrumPlan& plan, std::span<const Eigen::MatrixXcd> spectrum,
                         const GridDensity& xytheta_grid) {
  if (xytheta_grid.kind != GridKind::cartesian_xytheta || xytheta_grid.axes.size() != 3)
    throw InvalidInput("grid", "needs a cartesian_xytheta grid");
  if (spectrum.size() != plan.node_count())
    throw InvalidInput("spectrum", "needs one matrix per node of the plan");
  const int band = plan.band_limit(), d = plan.dimension();
  for (const auto& m : spectrum)
    if (m.rows() != d || m.cols() != d)
      throw InvalidInput("spectrum", "matrix size does not match the plan");

  // Columns (m, n) with Bessel order m - n: G_mn(r) = int f^_mn(p) i^(m-n) J_{m-n}(p r) p dp.
  Eigen::MatrixXcd coefficients(static_cast<Eigen::Index>(spectrum.size()), d * d);
  std::vector<int> orders(static_cast<std::size_t>(d * d));
  for (int m = -band; m <= band; ++m)
    for (int n = -band; n <= band; ++n) {
      const int c = (m + band) * d + (n + band);
      orders[static_cast<std::size_t>(c)] = m - n;
      for (std::size_t k = 0; k < spectrum.size(); ++k)
        coefficients(static_cast<Eigen::Index>(k), c) =
            i_power(m - n) * spectrum[k](m + band, n + band);
    }
  GridDensity out = xytheta_grid;
  out.allocate();
  const Axis &x_axis = out.axes[0], &y_axis = out.axes[1], &t_axis = out.axes[2];
  double r_max = 0.0;
  for (double x : {x_axis.value(0), x_axis.value(x_axis.count - 1)})
    for (double y : {y_axis.value(0), y_axis.value(y_axis.count - 1)})
      r_max = std::max(r_max, std::hypot(x, y));
  const SE2RadialTable table(plan.quadrature(), coefficients, orders, std::max(r_max, 1e-12),
                             plan.threads());

  // rho = (1/4pi^2) Re sum_m e^{-i m theta} H_m,  H_m = sum_n e^{-i (n-m) phi} G_mn(r).
  Eigen::MatrixXcd theta_phase(static_cast<Eigen::Index>(t_axis.count), d);
  for (std::size_t l = 0; l < t_axis.count; ++l)
    for (int m = -band; m <= band; ++m)
      theta_phase(static_cast<Eigen::Index>(l), m + band) = std::polar(1.0, -m * t_axis.value(l));
  detail::parallel_for(x_axis.count, plan.threads(), [&](std::size_t i) {
    std::vector<cd> g(static_cast<std::size_t>(d * d)),
        phi_phase(static_cast<std::size_t>(2 * d - 1));
    Eigen::VectorXcd h(d);
    for (std::size_t j = 0; j < y_axis.count; ++j) {
      const double x = x_axis.value(i), y = y_axis.value(j);
      table.evaluate(std::hypot(x, y), g.data());
      const double phi = std::atan2(y, x);
      for (int k = -(d - 1); k <= d - 1; ++k)
        phi_phase[static_cast<std::size_t>(k + d - 1)] = std::polar(1.0, -k * phi);
      for (int m = -band; m <= band; ++m) {
        cd sum = 0.0;
        for (int n = -band; n <= band; ++n)
          sum += phi_phase[static_cast<std::size_t>(n - m + d - 1)] *
                 g[static_cast<std::size_t>((m + band) * d + n + band)];
        h(m + band) = sum;
      }
      const Eigen::VectorXcd per_theta = theta_phase * h;
      double* cell = out.values.data() + (i * y_axis.count + j) * t_axis.count;
      for (std::size_t l = 0; l < t_axis.count; ++l)
        cell[l] = per_theta(static_cast<Eigen::Index>(l)).real() / (4 * pi * pi);
    }
  });
  out.method = "fourier";
  out.sampling = "point values";
  return out;
}

}  // namespace kinerr
