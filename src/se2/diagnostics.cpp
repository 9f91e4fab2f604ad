#include "kinerr/se2/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"
#include "kinerr/se2/resolution.hpp"

namespace kinerr {

namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

ResolutionFinding finding(std::string field, FindingCheck check, FindingSeverity severity,
                          std::string message, double value, double limit) {
  return {std::move(field), check, severity, std::move(message), value, limit};
}

/// Position rows at single nodes p (one plan per node set), band limit M.
Eigen::MatrixXcd probe_rows(const std::vector<SE2FactorPtr>& factors, int band_limit,
                            const std::vector<double>& nodes, int threads) {
  RadialQuadrature probe;
  probe.rule = "probe";
  probe.nodes = nodes;
  probe.weights.assign(nodes.size(), 1.0);
  SE2SpectrumPlan plan(band_limit, probe);
  plan.set_threads(threads);
  return plan.position_row(factors);
}

/// sum_n |row(k, n)|: a bound on the 2-D transform of the position density at |k| = p_k.
double row_sum(const Eigen::MatrixXcd& rows, Eigen::Index k) {
  return rows.row(k).cwiseAbs().sum();
}

/// Standard normal CDF.
double phi(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

bool is_position(const std::string& name) {
  return name == "cartesian" || name == "polar" || name == "full";
}

}  // namespace

const char* to_string(FindingSeverity severity) {
  switch (severity) {
    case FindingSeverity::note:
      return "note";
    case FindingSeverity::warning:
      return "warning";
    case FindingSeverity::error:
      return "error";
  }
  return "?";
}

const char* to_string(FindingCheck check) {
  switch (check) {
    case FindingCheck::orientation_band:
      return "orientation_band";
    case FindingCheck::position_band:
      return "position_band";
    case FindingCheck::p_max:
      return "p_max";
    case FindingCheck::p_grid_aliasing:
      return "p_grid_aliasing";
    case FindingCheck::radial_table:
      return "radial_table";
    case FindingCheck::bessel_range:
      return "bessel_range";
    case FindingCheck::grid_extent:
      return "grid_extent";
    case FindingCheck::grid_cells:
      return "grid_cells";
    case FindingCheck::mass:
      return "mass";
    case FindingCheck::negative_values:
      return "negative_values";
    case FindingCheck::non_finite:
      return "non_finite";
    case FindingCheck::error_estimate:
      return "error_estimate";
    case FindingCheck::queries:
      return "queries";
    case FindingCheck::cross_check:
      return "cross_check";
  }
  return "?";
}

Provenance ResolutionFinding::describe() const {
  return {{"field", field},
          {"check", kinerr::to_string(check)},
          {"severity", kinerr::to_string(severity)},
          {"message", message},
          {"value", value},
          {"limit", limit}};
}

std::string ResolutionFinding::to_string() const { return field + ": " + message; }

double normal_box_probability(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                              double x0, double x1, double y0, double y1) {
  const double sx = std::sqrt(std::max(covariance(0, 0), 0.0));
  const double sy = std::sqrt(std::max(covariance(1, 1), 0.0));
  const auto inside_1d = [](double m, double s, double lo, double hi) {
    if (!(s > 0.0)) return (m >= lo && m <= hi) ? 1.0 : 0.0;
    return std::clamp(phi((hi - m) / s) - phi((lo - m) / s), 0.0, 1.0);
  };
  if (!(sx > 0.0) || !(sy > 0.0))
    return inside_1d(mean.x(), sx, x0, x1) * inside_1d(mean.y(), sy, y0, y1);
  // y | x is normal with mean my + c (x - mx)/sx^2 and variance sy^2 (1 - rho^2): integrate over
  // x by Gauss-Legendre on 8 panels of [mx - 9 sx, mx + 9 sx] clipped to [x0, x1].
  const double rho = std::clamp(covariance(0, 1) / (sx * sy), -1.0, 1.0);
  const double lo = std::max(x0, mean.x() - 9.0 * sx), hi = std::min(x1, mean.x() + 9.0 * sx);
  if (!(hi > lo)) return 0.0;
  const double sc = sy * std::sqrt(std::max(1.0 - rho * rho, 0.0));
  std::vector<double> nodes, weights;
  gauss_legendre_rule(16, nodes, weights);
  double sum = 0.0;
  constexpr int kPanels = 8;
  const double h = (hi - lo) / kPanels;
  for (int panel = 0; panel < kPanels; ++panel)
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const double x = lo + h * (panel + 0.5 * (nodes[i] + 1.0));
      const double z = (x - mean.x()) / sx;
      const double density = std::exp(-0.5 * z * z) / (std::sqrt(2.0 * kPi) * sx);
      const double my = mean.y() + rho * sy * z;
      sum += 0.5 * h * weights[i] * density * inside_1d(my, sc, y0, y1);
    }
  return std::clamp(sum, 0.0, 1.0);
}

double normal_disk_probability(const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                               double radius) {
  // The disk between the inscribed and the circumscribed square's probabilities; their mean is
  // within a few percent of the truth for the coverage question asked here (is the mass outside
  // below a percent?), and exact in the limits.
  const double a = radius / std::numbers::sqrt2;
  const double inner = normal_box_probability(mean, covariance, -a, a, -a, a);
  const double outer = normal_box_probability(mean, covariance, -radius, radius, -radius, radius);
  return 0.5 * (inner + outer);
}

std::vector<ResolutionFinding> assess_resolution(const PoseModel& model,
                                                 const SE2SpectrumPlan& plan,
                                                 const std::map<std::string, GridDensity>& grids,
                                                 const AssessmentOptions& options) {
  std::vector<ResolutionFinding> out;
  const auto& factors = model.factors;
  for (std::size_t j = 0; j < factors.size(); ++j)
    if (!factors[j]) throw InvalidInput("factors[" + std::to_string(j) + "]", "is null");
  const int M = plan.band_limit();
  const int threads = plan.threads();
  const double p_max =
      options.p_max > 0.0 ? options.p_max : (options.p_max < 0.0 ? -1.0 : plan.quadrature().pmax());
  const bool any_position =
      std::any_of(grids.begin(), grids.end(), [](const auto& g) { return is_position(g.first); });
  const bool any_orientation = grids.count("orientation") || grids.count("full");

  // Exact moments in the model frame, then in the world frame (x_world = frame * x_model).
  const PositionMoments moments = partial_moments(factors).front();
  const double c = std::cos(model.frame.theta()), s = std::sin(model.frame.theta());
  Eigen::Matrix2d rotation;
  rotation << c, -s, s, c;
  const Eigen::Vector2d origin(model.frame.x(), model.frame.y());
  const Eigen::Vector2d mean = origin + rotation * moments.mean;
  const Eigen::Matrix2d covariance = rotation * moments.covariance * rotation.transpose();
  const double support =
      model.support_radius > 0.0 ? std::min(model.support_radius, moments.reach) : moments.reach;
  const double spread = std::sqrt(std::max(moments.covariance.trace(), 0.0));
  // The density's radius about the model frame's origin: the support, or 8 standard deviations
  // beyond the mean where that is smaller (nearly all of the mass of any density with these
  // moments that is not heavy-tailed).
  const double density_radius = std::min(support, moments.mean.norm() + 8.0 * spread);

  // ----- orientation: the band limit against the orientation spread ---------------------------
  // A tool-frame model's orientation density is not truncated at M: it is the series of the
  // small angle on a period just above its support, summed until its terms vanish
  // (model_densities()), so the base-frame harmonics' tail says nothing about it.
  if (any_orientation && !model.tool_frame) {
    // |C_n| = prod_f |c_n(f)|; the returned density drops |n| > M: its L1 error <= 2 sum_{n>M}
    // |C_n|.
    constexpr int kScan = 4096;
    std::vector<cd> coefficient(static_cast<std::size_t>(M + kScan) + 1);
    double tail = 0.0;
    int small_run = 0;
    for (int n = 0; n <= M + kScan; ++n) {
      cd C = std::polar(1.0, n * model.frame.theta());
      for (const auto& f : factors) {
        C *= f->orientation_coefficient(n);
        if (std::abs(C) < 1e-300) {
          C = 0.0;
          break;
        }
      }
      coefficient[static_cast<std::size_t>(n)] = C;
      if (n > M) {
        tail += 2.0 * std::abs(C);
        small_run = std::abs(C) < 1e-17 ? small_run + 1 : 0;
        if (small_run >= 16) {
          coefficient.resize(static_cast<std::size_t>(n) + 1);
          break;
        }
      }
    }
    if (tail > options.mass_tolerance)
      out.push_back(finding(
          "fourier.band_limit", FindingCheck::orientation_band, FindingSeverity::warning,
          "band limit " + std::to_string(M) + " is too low for the orientation spread: " +
              // 2 sum |C_n| bounds the L1 error only while it is below 2
              (tail <= 2.0 ? "the dropped harmonics |n| > M carry up to " + fmt(tail) + " of L1"
                           : std::string("the dropped harmonics |n| > M do not "
                                         "decay (the orientation density is "
                                         "not resolved at all)")) +
              " (|E e^{i(M+1)theta}| = " +
              fmt(std::abs(coefficient[static_cast<std::size_t>(M) + 1])) +
              "); raise fourier.band_limit",
          tail, options.mass_tolerance));
    if (const auto it = grids.find("orientation"); it != grids.end()) {
      const Axis& a = it->second.axes[0];
      const double width = a.step * static_cast<double>(a.count);
      const double lo = a.value(0) - 0.5 * a.step, hi = lo + width;
      if (width < 2.0 * kPi * (1.0 - 1e-12)) {  // a window: the mass inside it
        double inside = width / (2.0 * kPi);
        for (std::size_t n = 1; n < coefficient.size(); ++n) {
          const double k = static_cast<double>(n);
          const cd integral = (std::polar(1.0, -k * hi) - std::polar(1.0, -k * lo)) / cd(0.0, -k);
          inside += 2.0 * (coefficient[n] * integral).real() / (2.0 * kPi);
        }
        inside = std::clamp(inside, 0.0, 1.0);
        if (1.0 - inside > options.mass_tolerance)
          out.push_back(
              finding("grids.orientation", FindingCheck::grid_extent, FindingSeverity::warning,
                      "the orientation window [" + fmt(lo) + ", " + fmt(hi) + "] rad holds " +
                          fmt(inside) + " of the mass; widen grids.orientation.range",
                      1.0 - inside, options.mass_tolerance));
      }
      // Point values on cells of width h sum to the mass up to the harmonics n = 2 pi k / h of the
      // returned density (n <= M) that the cell centres alias to 0.
      const double period = 2.0 * kPi / a.step;
      double alias = 0.0;
      for (int k = 1; k * period <= M + 0.5; ++k) {
        const auto n = static_cast<std::size_t>(std::lround(k * period));
        if (n < coefficient.size()) alias += 2.0 * std::abs(coefficient[n]);
      }
      if (alias > options.mass_tolerance)
        out.push_back(finding("grids.orientation", FindingCheck::grid_cells,
                              FindingSeverity::warning,
                              "orientation cells of " + fmt(a.step) +
                                  " rad are too coarse for the density's width: "
                                  "point values miss up to " +
                                  fmt(alias) + " of the mass; use more cells",
                              alias, options.mass_tolerance));
    }
  }

  if (!any_position) return out;

  // ----- position: band limit and p cut-off from probes of the row ----------------------------
  const int M2 = std::min(kMaxBandLimit, std::max(2 * M, M + 16));
  int harmonics = 0;  // largest |n| with a row entry above the spectrum tolerance at a probe
  auto note_harmonics = [&](const Eigen::MatrixXcd& rows, int band) {
    for (Eigen::Index k = 0; k < rows.rows(); ++k)
      for (int col = 0; col < rows.cols(); ++col)
        if (std::abs(rows(k, col)) >= options.spectrum_tolerance)
          harmonics = std::max(harmonics, std::abs(col - band));
  };
  if (p_max > 0.0) {
    const std::vector<double> nodes{0.5 * p_max, p_max};
    const Eigen::MatrixXcd wide = probe_rows(factors, M2, nodes, threads);
    const Eigen::MatrixXcd own = probe_rows(factors, M, nodes, threads);
    note_harmonics(wide, M2);
    double dropped = 0.0;
    for (Eigen::Index k = 0; k < wide.rows(); ++k) {
      double d = 0.0;
      for (int n = -M2; n <= M2; ++n) {
        const cd w = wide(k, n + M2);
        d += std::abs(n) > M ? std::abs(w) : std::abs(w - own(k, n + M));
      }
      dropped = std::max(dropped, d);
    }
    if (M < kMaxBandLimit && dropped > options.spectrum_tolerance)
      out.push_back(finding(
          "fourier.band_limit", FindingCheck::position_band, FindingSeverity::warning,
          "band limit " + std::to_string(M) + " truncates the position spectrum: band limit " +
              std::to_string(M2) + " changes the row at p <= " + fmt(p_max) + " by " +
              fmt(dropped) +
              " (Bessel orders up to p_max * radius = " + fmt(p_max * density_radius) +
              " matter); raise fourier.band_limit or use fourier.resolution / fourier.tolerance",
          dropped, options.spectrum_tolerance));
    const double at_cutoff = row_sum(wide, 1);
    if (options.p_grid_checks && at_cutoff > options.spectrum_tolerance)
      out.push_back(finding(
          "fourier.p_grid", FindingCheck::p_max, FindingSeverity::warning,
          "p_max = " + fmt(p_max) + " cuts the spectrum where it is still " + fmt(at_cutoff) +
              " (1 at p = 0): features finer than 2 pi / p_max = " + fmt(2.0 * kPi / p_max) +
              " are lost (ringing, negative values; the density's smallest spread is " +
              fmt(std::sqrt(
                  std::max(std::min(covariance.eigenvalues().real().minCoeff(), 1e300), 0.0))) +
              "); raise p_max or use fourier.resolution / fourier.tolerance",
          at_cutoff, options.spectrum_tolerance));
  }

  // The largest radius (about the model frame's origin) any position grid is evaluated at.
  double grid_radius = 0.0;
  for (const auto& [name, g] : grids) {
    if (!is_position(name)) continue;
    if (g.kind == GridKind::polar_rphi) {
      const Axis& r = g.axes[0];
      grid_radius = std::max(grid_radius,
                             std::hypot(r.value(r.count - 1) + 0.5 * r.step, 0.0) + origin.norm());
    } else {
      grid_radius = std::max(grid_radius, corner_radius(g, true, origin.x(), origin.y()));
    }
  }

  // ----- the p-grid: aliasing ----------------------------------------------------------------
  const RadialQuadrature& q = plan.quadrature();
  if (options.p_grid_checks && q.size() >= 2) {
    const double frequency = density_radius + grid_radius;  // of the integrands J(p r') J(p r)
    const std::string& rule = q.rule;
    if (rule.rfind("paper_uniform", 0) == 0 || rule.rfind("trapezoid", 0) == 0) {
      const double step = q.nodes[q.size() - 1] - q.nodes[q.size() - 2];
      const double period = 2.0 * kPi / step;
      if (period < frequency)
        out.push_back(finding(
            "fourier.p_grid", FindingCheck::p_grid_aliasing, FindingSeverity::warning,
            "p-grid step " + fmt(step) +
                " aliases: the reconstruction repeats every 2 pi / step = " + fmt(period) +
                ", less than the density's radius " + fmt(density_radius) + " plus the grid's " +
                fmt(grid_radius) + "; use step < " + fmt(2.0 * kPi / frequency),
            frequency, period));
    } else if (rule.rfind("gauss_legendre", 0) == 0 && q.parameters.contains("panels") &&
               q.parameters.contains("order")) {
      const double panels = q.parameters["panels"].get<double>();
      const double order = q.parameters["order"].get<double>();
      const double width = q.pmax() / panels;
      // A q-point panel integrates e^{i w p} over a phase t with error ~ (t/2)^(2q) / (2q)!: below
      // eps = spectrum_tolerance / 10 for t < 2 (eps (2q)!)^(1/(2q)).
      const double eps = options.spectrum_tolerance / 10.0;
      const double limit =
          2.0 * std::exp((std::log(eps) + std::lgamma(2.0 * order + 1.0)) / (2.0 * order));
      if (width * frequency > limit)
        out.push_back(finding("fourier.p_grid", FindingCheck::p_grid_aliasing,
                              FindingSeverity::warning,
                              "Gauss-Legendre panels of width " + fmt(width) +
                                  " under-resolve the p-integrand's "
                                  "oscillation (phase " +
                                  fmt(width * frequency) + " per panel, limit " + fmt(limit) +
                                  " for order " + fmt(order) + "): use at least " +
                                  fmt(std::ceil(q.pmax() * frequency / limit)) + " panels",
                              width * frequency, limit));
    }
  }

  // ----- the radial table's size ---------------------------------------------------------------
  if (options.radial_table_radius > 0.0) {
    const double p_table = q.pmax();
    const double points = 2.0 * options.radial_table_radius * p_table / 0.5 + 32.0;
    const double work = points * static_cast<double>(q.size()) * (M + 1.0);
    if (!(work <= kMaxRadialTableWork))
      out.push_back(
          finding("fourier.p_grid", FindingCheck::radial_table, FindingSeverity::error,
                  "the radial table for p_max = " + fmt(p_table) +
                      " out to r = " + fmt(options.radial_table_radius) + " would need " +
                      fmt(points) + " points x " + std::to_string(q.size()) + " nodes x " +
                      std::to_string(M + 1) + " orders (limit " + fmt(kMaxRadialTableWork) +
                      "): lower p_max to the density's scale on this grid, or use a polar grid",
                  work, kMaxRadialTableWork));
  }

  // ----- Bessel arguments --------------------------------------------------------------------
  if (p_max > 0.0) {
    const double argument = p_max * std::max({grid_radius, support});
    if (argument > options.bessel_argument_limit)
      out.push_back(finding("fourier.p_grid", FindingCheck::bessel_range, FindingSeverity::warning,
                            "Bessel arguments p r reach " + fmt(argument) + ", beyond the " +
                                fmt(options.bessel_argument_limit) +
                                " the tables are verified on (core/bessel.hpp)",
                            argument, options.bessel_argument_limit));
  }

  // ----- grids: extent and cells -------------------------------------------------------------
  const double p_limit =
      options.p_grid_checks && p_max > 0.0 ? p_max : std::numeric_limits<double>::infinity();
  for (const auto& [name, g] : grids) {
    if (!is_position(name)) continue;
    const std::string field = "grids." + name;
    double inside = 1.0;
    std::vector<double> steps;
    if (g.kind == GridKind::polar_rphi) {
      const Axis& r = g.axes[0];
      const double r_max = r.value(r.count - 1) + 0.5 * r.step;
      if (origin.norm() + support > r_max)
        inside = normal_disk_probability(mean, covariance, r_max);
      steps.push_back(r.step);
      const Axis& ph = g.axes[1];
      if (static_cast<int>(ph.count) <= harmonics)
        out.push_back(finding(
            field, FindingCheck::grid_cells, FindingSeverity::warning,
            std::to_string(ph.count) +
                " angles cannot hold the density's angular harmonics up to |n| = " +
                std::to_string(harmonics) + "; use phi_count > " + std::to_string(2 * harmonics),
            static_cast<double>(harmonics), static_cast<double>(ph.count)));
    } else {
      const Axis &x = g.axes[0], &y = g.axes[1];
      const double x0 = x.value(0) - 0.5 * x.step, x1 = x.value(x.count - 1) + 0.5 * x.step;
      const double y0 = y.value(0) - 0.5 * y.step, y1 = y.value(y.count - 1) + 0.5 * y.step;
      const bool covers = x0 <= origin.x() - support && x1 >= origin.x() + support &&
                          y0 <= origin.y() - support && y1 >= origin.y() + support;
      if (!covers) inside = normal_box_probability(mean, covariance, x0, x1, y0, y1);
      steps = {x.step, y.step};
    }
    if (1.0 - inside > options.mass_tolerance)
      out.push_back(finding(field, FindingCheck::grid_extent, FindingSeverity::warning,
                            "the grid holds about " + fmt(inside) + " of the mass (mean (" +
                                fmt(mean.x()) + ", " + fmt(mean.y()) + "), spread " + fmt(spread) +
                                ", support radius " + fmt(support) + "); enlarge " + field,
                            1.0 - inside, options.mass_tolerance));
    // Point values on cells of width h sum to the mass up to the density's transform at the
    // reciprocal lattice 2 pi / h (if the reconstruction has content there).
    std::vector<double> wave;
    for (double h : steps)
      if (2.0 * kPi / h < p_limit) wave.push_back(2.0 * kPi / h);
    if (!wave.empty()) {
      const Eigen::MatrixXcd rows = probe_rows(factors, M, wave, threads);
      double alias = 0.0;
      for (Eigen::Index k = 0; k < rows.rows(); ++k) alias += 2.0 * row_sum(rows, k);
      if (alias > options.mass_tolerance)
        out.push_back(finding(
            field, FindingCheck::grid_cells, FindingSeverity::warning,
            "cells of " + fmt(*std::max_element(steps.begin(), steps.end())) +
                " are coarser than the density's finest scale (its spectrum at 2 pi / h is still " +
                fmt(alias / 2.0) + "): point values miss up to " + fmt(alias) +
                " of the mass; use cells below " +
                fmt(density_radius > 0 ? std::min(spread, 2.0 * kPi / p_limit) : spread),
            alias, options.mass_tolerance));
    }
  }
  return out;
}

std::vector<ResolutionFinding> assess_densities(const std::map<std::string, GridDensity>& densities,
                                                const std::map<std::string, bool>& expect_unit_mass,
                                                const AssessmentOptions& options) {
  std::vector<ResolutionFinding> out;
  for (const auto& [name, d] : densities) {
    const std::string field = "grids." + name;
    std::size_t bad = 0;
    double largest = 0.0;
    for (double v : d.values) {
      if (!std::isfinite(v))
        ++bad;
      else
        largest = std::max(largest, v);
    }
    if (bad > 0) {
      out.push_back(
          finding(field, FindingCheck::non_finite, FindingSeverity::error,
                  std::to_string(bad) + " of " + std::to_string(d.values.size()) +
                      " values are not finite; the resolution is outside what kinerr can compute",
                  static_cast<double>(bad), 0.0));
      continue;
    }
    const double mass = total_mass(d);
    const auto expect = expect_unit_mass.find(name);
    if (expect != expect_unit_mass.end() && expect->second &&
        std::abs(mass - 1.0) > options.mass_tolerance)
      out.push_back(finding(field, FindingCheck::mass, FindingSeverity::warning,
                            "mass " + fmt(mass) +
                                " on a grid that holds the support: the density is not resolved "
                                "(cells, p-grid or band limit)",
                            std::abs(mass - 1.0), options.mass_tolerance));
    const double negative = most_negative(d);
    if (largest > 0.0 && -negative > options.negative_tolerance * largest)
      out.push_back(finding(field, FindingCheck::negative_values, FindingSeverity::warning,
                            "negative lobes down to " + fmt(negative) + " (" +
                                fmt(-negative / largest * 100.0) +
                                " % of the peak): ringing of an under-resolved density; "
                                "fourier.nonnegative clips them",
                            -negative / largest, options.negative_tolerance));
  }
  return out;
}

}  // namespace kinerr
