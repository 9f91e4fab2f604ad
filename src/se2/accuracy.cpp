#include "kinerr/se2/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <unordered_map>

#include <Eigen/QR>
#include <unsupported/Eigen/FFT>

#include "core/i_power.hpp"
#include "kinerr/core/bessel.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"
#include "kinerr/se2/factorize.hpp"

namespace kinerr {

namespace {

using detail::i_power;

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

// The fold-term fit (fit_fold_terms()) starts at p_fit = kFitStart p_max at least: far enough
// out that the leading singular transforms dominate (the fitted coefficients changed by < 10 %
// of the remaining error between p_fit = 3 and 20 p_max on the paper's arm).
constexpr double kFitStart = 4.0;

}  // namespace

// ---------------------------------------------------------------------------------------------
void AccuracyOptions::validate() const {
  if (band_limit < 0 || band_limit > kMaxBandLimit)
    throw InvalidInput("band_limit", "must lie in [0, " + std::to_string(kMaxBandLimit) + "]");
  if (!std::isfinite(p_max) || !(p_max > 0.0))
    throw InvalidInput("p_max", "must be finite and > 0");
  if (!(synthesis_tolerance >= 1e-15 && synthesis_tolerance <= 1e-3))
    throw InvalidInput("synthesis_tolerance", "must lie in [1e-15, 1e-3]");
  if (threads < 0) throw InvalidInput("threads", "must be >= 0");
  window.validate();
}

Provenance AccuracyOptions::describe() const {
  return {{"band_limit", band_limit},       {"p_max", p_max},
          {"window", window.describe()},    {"boundary_correction", boundary_correction},
          {"clamp_support", clamp_support}, {"synthesis_tolerance", synthesis_tolerance}};
}

namespace {

constexpr int kChebyshevPoints = 16;  // Lobatto points per radial panel

/// a_c(r), c = 0..columns-1, as piecewise Chebyshev interpolants on Lobatto points.
class ChebyshevTable {
 public:
  struct Panel {
    double lo = 0.0, hi = 0.0;
    std::vector<cd> values;  // [point * columns + c], points x_j = mid + half cos(pi j/(q-1))
  };

  template <class Eval>
  void build(double r_lo, double r_hi, std::size_t columns, double relative_tolerance,
             int initial_panels, double min_width, const Eval& evaluate) {
    columns_ = columns;
    std::vector<Panel> pending;
    for (int i = 0; i < initial_panels; ++i)
      pending.push_back(make_panel(r_lo + (r_hi - r_lo) * i / initial_panels,
                                   r_lo + (r_hi - r_lo) * (i + 1) / initial_panels, evaluate));
    double scale = 0.0;
    for (const auto& p : pending)
      for (const cd& v : p.values) scale = std::max(scale, std::abs(v));
    const double tolerance = relative_tolerance * std::max(scale, 1e-300);
    panels_.clear();
    while (!pending.empty()) {
      Panel p = std::move(pending.back());
      pending.pop_back();
      if (tail(p) <= tolerance || (p.hi - p.lo) <= min_width) {
        panels_.push_back(std::move(p));
        continue;
      }
      const double mid = 0.5 * (p.lo + p.hi);
      pending.push_back(make_panel(mid, p.hi, evaluate));
      pending.push_back(make_panel(p.lo, mid, evaluate));
    }
    std::sort(panels_.begin(), panels_.end(),
              [](const Panel& a, const Panel& b) { return a.lo < b.lo; });
    edges_.clear();
    for (const auto& p : panels_) edges_.push_back(p.lo);
    edges_.push_back(panels_.back().hi);
  }

  /// Interpolated values into out[0..columns); r must lie in [edges.front(), edges.back()].
  void evaluate(double r, cd* out) const {
    auto it = std::upper_bound(edges_.begin(), edges_.end(), r);
    std::size_t index =
        it == edges_.begin() ? 0 : static_cast<std::size_t>(it - edges_.begin()) - 1;
    index = std::min(index, panels_.size() - 1);
    const Panel& p = panels_[index];
    const double mid = 0.5 * (p.lo + p.hi), half = 0.5 * (p.hi - p.lo);
    const double x = (r - mid) / half;
    double lambda[kChebyshevPoints];
    double total = 0.0;
    for (int j = 0; j < kChebyshevPoints; ++j) {
      const double d = x - node(j);
      if (d == 0.0) {
        std::copy(p.values.begin() + static_cast<long>(j * columns_),
                  p.values.begin() + static_cast<long>((j + 1) * columns_), out);
        return;
      }
      double w = (j % 2 == 0) ? 1.0 : -1.0;
      if (j == 0 || j == kChebyshevPoints - 1) w *= 0.5;
      lambda[j] = w / d;
      total += lambda[j];
    }
    for (std::size_t c = 0; c < columns_; ++c) out[c] = 0.0;
    for (int j = 0; j < kChebyshevPoints; ++j) {
      const double w = lambda[j] / total;
      const cd* row = p.values.data() + static_cast<std::size_t>(j) * columns_;
      for (std::size_t c = 0; c < columns_; ++c) out[c] += w * row[c];
    }
  }

  const std::vector<double>& edges() const { return edges_; }
  std::size_t points() const { return panels_.size() * kChebyshevPoints; }

  static double node(int j) { return std::cos(pi * j / (kChebyshevPoints - 1)); }

 private:
  template <class Eval>
  Panel make_panel(double lo, double hi, const Eval& evaluate) const {
    Panel p;
    p.lo = lo;
    p.hi = hi;
    p.values.resize(kChebyshevPoints * columns_);
    const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    for (int j = 0; j < kChebyshevPoints; ++j)
      evaluate(mid + half * node(j), p.values.data() + static_cast<std::size_t>(j) * columns_);
    return p;
  }
  /// Largest |c_{q-1}| + |c_{q-2}| over the columns (Chebyshev coefficients by DCT-I).
  double tail(const Panel& p) const {
    const int q = kChebyshevPoints, last = q - 1;
    double worst = 0.0;
    for (std::size_t c = 0; c < columns_; ++c) {
      double t = 0.0;
      for (int k = last - 1; k <= last; ++k) {
        cd sum = 0.0;
        for (int j = 0; j <= last; ++j) {
          const double w = (j == 0 || j == last) ? 0.5 : 1.0;
          sum += w * p.values[static_cast<std::size_t>(j) * columns_ + c] *
                 std::cos(pi * j * k / last);
        }
        sum *= (k == last ? 1.0 : 2.0) / last;
        t += std::abs(sum);
      }
      worst = std::max(worst, t);
    }
    return worst;
  }
  std::size_t columns_ = 0;
  std::vector<Panel> panels_;
  std::vector<double> edges_;
};

}  // namespace

namespace {
/// p_fit for fit_fold_terms(): kFitStart p_max, and far enough that p rho >> M at the smallest
/// singular radius and p R >> 1 (at least 2000 / R).
double fit_start(const CanonicalChain& chain, const AccuracyOptions& options) {
  double smallest = chain.reach();
  for (double rho : fold_radii(chain)) smallest = std::min(smallest, rho);
  return std::max({kFitStart * options.p_max, 2000.0 / chain.reach(),
                   40.0 * (options.band_limit + 4) / smallest});
}
}  // namespace

struct SE2AccuratePosition::Impl {
  AccuracyOptions options;
  bool canonical = false;
  SE2 to_local;  // world -> canonical frame (or identity)
  SingularExpansion singular;
  double support = std::numeric_limits<double>::infinity();  // density is 0 beyond (canonical)
  double table_radius = 0.0;
  RadialQuadrature quadrature;
  Eigen::MatrixXcd weights;  // W(k, n) = mu_k i^-n (-1)^n row(k, n): a_n(r) = sum_k W J_n(p_k r)
  ChebyshevTable table;
  Provenance description;

  void direct(double r, cd* out) const {
    const int band = options.band_limit;
    const auto nodes = static_cast<std::size_t>(weights.rows());
    std::vector<double> arguments(nodes);
    for (std::size_t k = 0; k < nodes; ++k) arguments[k] = quadrature.nodes[k] * r;
    const BesselTable bessel(band, arguments);
    for (int n = 0; n <= band; ++n) out[n] = 0.0;
    for (std::size_t k = 0; k < nodes; ++k) {
      const double* j = bessel.data() + k * bessel.stride();
      for (int n = 0; n <= band; ++n) out[n] += j[n] * weights(static_cast<Eigen::Index>(k), n);
    }
  }

  /// Harmonic coefficients b_n(r) = a_n(r) + singular terms, n = 0..M (canonical radius r).
  void coefficients(double r, cd* out) const {
    if (r > support) {
      for (int n = 0; n <= options.band_limit; ++n) out[n] = 0.0;
      return;
    }
    if (r <= table_radius)
      table.evaluate(r, out);
    else
      direct(r, out);
    singular.add_radial(r, out);
  }

  double synthesize(const cd* b, double phi) const {
    // Re sum_n b_n e^{-i n phi} with the phase advanced by real arithmetic (std::complex's
    // multiplication checks for infinities on every step).
    const double cs = std::cos(phi), sn = -std::sin(phi);
    double pr = 1.0, pi_ = 0.0, sum = 0.0;
    for (int n = 1; n <= options.band_limit; ++n) {
      const double nr = pr * cs - pi_ * sn;
      pi_ = pr * sn + pi_ * cs;
      pr = nr;
      if (n % 64 == 0) {
        pr = std::cos(n * phi);
        pi_ = -std::sin(n * phi);
      }
      sum += b[n].real() * pr - b[n].imag() * pi_;
    }
    return (b[0].real() + 2.0 * sum) / (2 * pi);
  }
};

SE2AccuratePosition::SE2AccuratePosition(const SE2Chain& chain, const AccuracyOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  Impl& s = *impl_;
  s.options = options;
  const int band = options.band_limit;
  std::vector<SE2FactorPtr> factors;
  double support_radius = 0.0;
  try {
    const CanonicalChain canonical = canonical_chain(chain);
    SE2Chain local;
    local.length_unit = chain.length_unit;
    for (const auto& joint : canonical.joints) {
      SE2Link link;
      link.length = joint.length;
      link.nominal_angle = joint.nominal;
      link.joint_error = joint.model;
      local.links.push_back(link);
    }
    factors = factorize(local);
    s.canonical = true;
    s.to_local = canonical.base.inverse();
    support_radius = std::max(canonical.reach(), 1e-12);
    if (options.clamp_support) s.support = support_radius;
    s.singular.band_limit = band;
    if (options.boundary_correction) {
      s.singular = boundary_expansion(canonical, band);
      if (options.fold_correction && canonical.position_joints() == 3)
        fit_fold_terms(canonical, s.singular, fit_start(canonical, options));
    } else {
      s.singular.note = "switched off";
    }
  } catch (const InvalidInput&) {
    // Link errors: no canonical form. World frame, no boundary term, no clamp; the support
    // radius for the quadrature is the nominal reach around the world origin plus a margin.
    factors = factorize(chain);
    s.singular.band_limit = band;
    s.singular.note = "the chain has no canonical form (link errors)";
    support_radius = 1.25 * (std::hypot(chain.base.x(), chain.base.y()) + chain.reach() +
                             std::hypot(chain.tool.x(), chain.tool.y()));
  }
  s.table_radius = s.canonical && options.clamp_support ? support_radius : 1.5 * support_radius;
  s.quadrature = hybrid_quadrature(options.p_max, support_radius, s.table_radius, options.window);
  SE2SpectrumPlan plan(band, s.quadrature);
  plan.set_threads(options.threads == 0 ? 0 : options.threads);
  Eigen::MatrixXcd row = plan.position_row(factors);
  if (!s.singular.empty()) row -= s.singular.transform_row(s.quadrature);
  s.weights.resize(row.rows(), band + 1);
  for (int n = 0; n <= band; ++n)
    s.weights.col(n) = row.col(n + band) * (i_power(-n) * ((n % 2) ? -1.0 : 1.0));
  for (Eigen::Index k = 0; k < row.rows(); ++k)
    s.weights.row(k) *= s.quadrature.weights[static_cast<std::size_t>(k)];

  // 4 to 16 initial panels, about four wavelengths 2 pi / p_max of the a_n(r) each, then halved
  // where needed: a count in length units (0.25 per panel before) gave mm chains 1000x the
  // panels, and one of wavelengths alone over-seeds the smooth tables of large p_max.
  const int initial = static_cast<int>(
      std::clamp(std::ceil(s.table_radius * options.p_max / (8.0 * std::numbers::pi)), 4.0, 16.0));
  const double min_width = 1e-3 / options.p_max;
  s.table.build(0.0, s.table_radius, static_cast<std::size_t>(band) + 1,
                options.synthesis_tolerance, initial, min_width,
                [&](double r, cd* out) { s.direct(r, out); });
  s.description = options.describe();
  s.description["p_grid"] = s.quadrature.parameters;
  s.description["frame"] =
      s.canonical ? "canonical (exact joints, base and tool folded in)" : "world";
  s.description["singular_terms"] = s.singular.describe();
  s.description["support_radius"] =
      std::isfinite(s.support) ? Provenance(s.support) : Provenance("none");
  s.description["radial_table"] = {{"panels", s.table.edges().size() - 1},
                                   {"points", s.table.points()},
                                   {"chebyshev_points_per_panel", kChebyshevPoints}};
}

SE2AccuratePosition::~SE2AccuratePosition() = default;
SE2AccuratePosition::SE2AccuratePosition(SE2AccuratePosition&&) noexcept = default;
SE2AccuratePosition& SE2AccuratePosition::operator=(SE2AccuratePosition&&) noexcept = default;

double SE2AccuratePosition::operator()(double x, double y) const {
  const Impl& s = *impl_;
  const SE2 local = s.to_local * SE2(x, y, 0.0);
  std::vector<cd> b(static_cast<std::size_t>(s.options.band_limit) + 1);
  s.coefficients(local.r(), b.data());
  return s.synthesize(b.data(), local.phi());
}

GridDensity SE2AccuratePosition::on_grid(const GridDensity& grid) const {
  const Impl& s = *impl_;
  if ((grid.kind != GridKind::cartesian_xy && grid.kind != GridKind::polar_rphi) ||
      grid.axes.size() != 2)
    throw InvalidInput("grid", "the position density needs a cartesian_xy or polar_rphi grid");
  GridDensity out = grid;
  out.allocate();
  const Axis &a0 = out.axes[0], &a1 = out.axes[1];
  const std::size_t width = static_cast<std::size_t>(s.options.band_limit) + 1;
  // local = R(-theta) (world - t): the canonical frame's rotation and origin, computed once.
  const double c = std::cos(s.to_local.theta()), sn = std::sin(s.to_local.theta());
  const double tx = s.to_local.x(), ty = s.to_local.y();
  // Points sorted by canonical radius: each distinct radius is interpolated once and its
  // coefficients stay in cache while its points are synthesised.
  struct Point {
    double r, phi;
    std::size_t index;
  };
  std::vector<Point> points;
  points.reserve(out.size());
  for (std::size_t i = 0; i < a0.count; ++i)
    for (std::size_t j = 0; j < a1.count; ++j) {
      double x, y;
      if (grid.kind == GridKind::cartesian_xy) {
        x = a0.value(i);
        y = a1.value(j);
      } else {
        x = a0.value(i) * std::cos(a1.value(j));
        y = a0.value(i) * std::sin(a1.value(j));
      }
      const double lx = tx + c * x - sn * y, ly = ty + sn * x + c * y;
      const double r = std::sqrt(lx * lx + ly * ly);
      const std::size_t f = i * a1.count + j;
      if (r > s.support) {
        out.values[f] = 0.0;
        continue;
      }
      points.push_back({r, std::atan2(ly, lx), f});
    }
  std::sort(points.begin(), points.end(), [](const Point& u, const Point& v) { return u.r < v.r; });
  std::vector<cd> b(width);
  double current = -1.0;
  for (const Point& point : points) {
    if (point.r != current) {
      current = point.r;
      s.coefficients(current, b.data());
    }
    out.values[point.index] = s.synthesize(b.data(), point.phi);
  }
  out.method = "fourier";
  out.sampling = "point values";
  out.parameters["accuracy"] = s.description;
  return out;
}

double SE2AccuratePosition::l1_distance(const SE2AccuratePosition& other) const {
  const Impl &a = *impl_, &b = *other.impl_;
  const int band = std::max(a.options.band_limit, b.options.band_limit);
  // Radial breaks: both tables' panel edges (they resolve both functions) and the supports.
  std::vector<double> breaks = a.table.edges();
  breaks.insert(breaks.end(), b.table.edges().begin(), b.table.edges().end());
  for (double r : {a.support, b.support})
    if (std::isfinite(r) && r > 0.0) breaks.push_back(r);
  for (const auto* e : {&a.singular, &b.singular})
    for (const auto& t : e->terms) breaks.push_back(t.radius);
  const double r_end = std::max(a.table_radius, b.table_radius);
  breaks.push_back(r_end);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  while (!breaks.empty() && breaks.back() > r_end) breaks.pop_back();
  std::vector<double> gx, gw;
  gauss_legendre_rule(24, gx, gw);
  // Trapezoid in phi on a power of two >= 8(M+1) angles: the difference's values at all angles
  // are one DFT of its harmonics (synthesize(): p(phi_l) = (2 Re X_l - Re d_0) / 2pi with
  // X_l = sum_n d_n e^{-2 pi i n l / N}), O(N log N) per radius instead of O(N M).
  std::size_t angles = 64;
  while (angles < 8 * static_cast<std::size_t>(band + 1)) angles *= 2;
  std::vector<cd> ca(static_cast<std::size_t>(a.options.band_limit) + 1),
      cb(static_cast<std::size_t>(b.options.band_limit) + 1), d(angles), ring_values(angles);
  Eigen::FFT<double> fft;
  // Both in the same canonical frame (the same chain): a's frame.
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = breaks[k], hi = breaks[k + 1];
    if (!(hi > lo)) continue;
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double r = lo + (0.5 + 0.5 * gx[i]) * (hi - lo);
      a.coefficients(r, ca.data());
      b.coefficients(r, cb.data());
      std::fill(d.begin(), d.end(), cd(0.0));
      for (std::size_t n = 0; n < ca.size(); ++n) d[n] += ca[n];
      for (std::size_t n = 0; n < cb.size(); ++n) d[n] -= cb[n];
      fft.fwd(ring_values, d);
      double ring = 0.0;
      for (const cd& x : ring_values) ring += std::abs(2.0 * x.real() - d[0].real());
      total += 0.5 * (hi - lo) * gw[i] * r * ring / static_cast<double>(angles);
    }
  }
  return total;
}

double SE2AccuratePosition::l1_distance_to(const std::function<double(double, double)>& reference,
                                           int radial_nodes, int angles,
                                           double radius_limit) const {
  const Impl& a = *impl_;
  if (radial_nodes < 1 || angles < 0)
    throw InvalidInput("l1_distance_to", "needs radial_nodes >= 1, angles >= 0");
  std::vector<double> breaks = a.table.edges();
  if (std::isfinite(a.support)) breaks.push_back(a.support);
  for (const auto& t : a.singular.terms) breaks.push_back(t.radius);
  const double end = std::min(a.table_radius, radius_limit);
  breaks.push_back(end);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  while (!breaks.empty() && breaks.back() > end) breaks.pop_back();
  std::vector<double> gx, gw;
  gauss_legendre_rule(radial_nodes, gx, gw);
  const int count = angles > 0 ? angles : std::max(48, 4 * (a.options.band_limit + 1));
  std::vector<cd> b(static_cast<std::size_t>(a.options.band_limit) + 1);
  const SE2 to_world = a.to_local.inverse();
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double lo = breaks[k], hi = breaks[k + 1];
    if (!(hi > lo)) continue;
    for (std::size_t i = 0; i < gx.size(); ++i) {
      const double r = lo + (0.5 + 0.5 * gx[i]) * (hi - lo);
      a.coefficients(r, b.data());
      double ring = 0.0;
      for (int l = 0; l < count; ++l) {
        const double phi = 2 * pi * (l + 0.5) / count;
        const SE2 world = to_world * SE2(r * std::cos(phi), r * std::sin(phi), 0.0);
        ring += std::abs(a.synthesize(b.data(), phi) - reference(world.x(), world.y()));
      }
      total += 0.5 * (hi - lo) * gw[i] * r * ring * (2 * pi / count);
    }
  }
  return total;
}

const AccuracyOptions& SE2AccuratePosition::options() const { return impl_->options; }
const SingularExpansion& SE2AccuratePosition::singular_terms() const { return impl_->singular; }
std::size_t SE2AccuratePosition::node_count() const { return impl_->quadrature.size(); }
std::size_t SE2AccuratePosition::table_points() const { return impl_->table.points(); }
double SE2AccuratePosition::support_radius() const { return impl_->support; }
Provenance SE2AccuratePosition::describe() const { return impl_->description; }

GridDensity clip_and_renormalise(const GridDensity& density) {
  GridDensity out = density;
  const double before = total_mass(density);
  for (double& v : out.values) v = std::max(v, 0.0);
  const double after = total_mass(out);
  const double scale = after > 0.0 ? before / after : 1.0;
  for (double& v : out.values) v *= scale;
  out.parameters["nonnegative"] = {
      {"rule", "clip negative values, rescale to the mass before clipping"},
      {"mass_before", before},
      {"clipped_mass", after - before},
      {"scale", scale}};
  return out;
}

}  // namespace kinerr
