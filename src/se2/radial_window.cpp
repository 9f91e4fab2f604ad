#include "kinerr/se2/radial_window.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/quadrature.hpp"

namespace kinerr {

namespace {

constexpr double pi = std::numbers::pi;

// Gauss-Legendre order of the panels near p = 0 and the largest phase kappa = omega h (h the
// panel half-width) for which 16 nodes integrate e^{i omega p} to ~1e-13.
constexpr int kPanelOrder = 16;
constexpr double kPanelPhase = 10.0;
// Erfc split between the Gauss part and the trapezoid part: chi(p) = erfc((p - 6.2 d)/d)/2 is
// 1 - 1e-18 at p = 0 and 1e-18 at p = 12.4 d; the trapezoid then needs a step 2 pi/(omega +
// 12.2/d) for aliasing below 1e-16.
constexpr double kSplitReach = 6.2;
constexpr double kAliasMargin = 12.2;

}  // namespace

// ---------------------------------------------------------------------------------------------
double RadialWindow::operator()(double q) const {
  switch (kind) {
    case WindowKind::none:
      return q <= 1.0 ? 1.0 : 0.0;
    case WindowKind::hann:
      return q <= 1.0 ? 0.5 * (1.0 + std::cos(pi * q)) : 0.0;
    case WindowKind::exponential:
      return std::exp(-alpha * std::pow(q, order));
    case WindowKind::erfc:
      return 0.5 * std::erfc((q - centre) / width);
  }
  return 0.0;
}

double RadialWindow::support() const {
  switch (kind) {
    case WindowKind::none:
    case WindowKind::hann:
      return 1.0;
    case WindowKind::exponential:
      return std::pow(41.5 / alpha, 1.0 / order);  // e^-41.5 ~ 1e-18
    case WindowKind::erfc:
      return centre + 6.2 * width;  // erfc(6.2)/2 ~ 1e-18
  }
  return 1.0;
}

std::string RadialWindow::name() const {
  switch (kind) {
    case WindowKind::none:
      return "none";
    case WindowKind::hann:
      return "hann";
    case WindowKind::exponential:
      return "exponential";
    case WindowKind::erfc:
      return "erfc";
  }
  return "none";
}

Provenance RadialWindow::describe() const {
  Provenance j{{"kind", name()}};
  if (kind == WindowKind::exponential) {
    j["alpha"] = alpha;
    j["order"] = order;
    j["formula"] = "exp(-alpha q^order), q = p/p_max";
  } else if (kind == WindowKind::erfc) {
    j["centre"] = centre;
    j["width"] = width;
    j["formula"] = "erfc((q - centre)/width)/2, q = p/p_max";
  } else if (kind == WindowKind::hann) {
    j["formula"] = "(1 + cos(pi q))/2, q = p/p_max <= 1";
  }
  return j;
}

void RadialWindow::validate() const {
  if (kind == WindowKind::exponential) {
    if (!(alpha > 0.0 && alpha <= 745.0))
      throw InvalidInput("window.alpha", "must lie in (0, 745]");
    if (!(order >= 1.0 && order <= 64.0)) throw InvalidInput("window.order", "must lie in [1, 64]");
  }
  if (kind == WindowKind::erfc) {
    if (!(centre > 0.0 && centre < 1.0)) throw InvalidInput("window.centre", "must lie in (0, 1)");
    if (!(width > 0.0 && width < 1.0)) throw InvalidInput("window.width", "must lie in (0, 1)");
  }
}

RadialWindow RadialWindow::named(const std::string& name) {
  RadialWindow w;
  if (name == "none")
    w.kind = WindowKind::none;
  else if (name == "hann")
    w.kind = WindowKind::hann;
  else if (name == "exponential")
    w.kind = WindowKind::exponential;
  else if (name == "erfc")
    w.kind = WindowKind::erfc;
  else
    throw InvalidInput("window",
                       "unknown window '" + name + "' (expected none, hann, exponential, erfc)");
  return w;
}

RadialQuadrature apply_window(const RadialQuadrature& quadrature, const RadialWindow& window) {
  window.validate();
  quadrature.validate();
  RadialQuadrature out = quadrature;
  double p_max = quadrature.pmax();
  if (quadrature.parameters.is_object() && quadrature.parameters.contains("p_max"))
    p_max = quadrature.parameters["p_max"].get<double>();
  if (!(p_max > 0.0)) throw InvalidInput("p_grid", "a window needs p_max > 0");
  for (std::size_t k = 0; k < out.size(); ++k) out.weights[k] *= window(out.nodes[k] / p_max);
  out.rule = quadrature.rule + "+" + window.name();
  out.parameters["window"] = window.describe();
  return out;
}

RadialQuadrature hybrid_quadrature(double p_max, double support_radius, double max_radius,
                                   const RadialWindow& window) {
  window.validate();
  if (!std::isfinite(p_max) || !(p_max > 0.0))
    throw InvalidInput("p_max", "must be finite and > 0");
  if (!std::isfinite(support_radius) || !(support_radius > 0.0))
    throw InvalidInput("support_radius", "must be finite and > 0");
  if (!std::isfinite(max_radius) || !(max_radius > 0.0))
    throw InvalidInput("max_radius", "must be finite and > 0");
  const double omega = support_radius + max_radius;  // fastest oscillation of the integrand in p
  const double p_end = p_max * window.support();
  // Split width: balance the Gauss part (12.4 d long, omega/(2 kappa) ... per unit) against the
  // trapezoid's alias margin; d = 2 kappa / omega ... chosen by minimising the node count.
  const double gauss_density = omega / (2.0 * kPanelPhase) * kPanelOrder;  // nodes per unit p
  double best = std::numeric_limits<double>::infinity(), delta = 1.0;
  for (double d = 0.25; d <= 64.0; d *= 1.1892) {
    const double step = 2 * pi / (omega + kAliasMargin / d);
    const double count = 2 * kSplitReach * d * gauss_density + std::max(0.0, p_end - 0.0) / step;
    if (count < best) {
      best = count;
      delta = d;
    }
  }
  RadialQuadrature q;
  q.rule = "hybrid";
  std::vector<double> gx, gw;
  gauss_legendre_rule(kPanelOrder, gx, gw);
  auto add_gauss = [&](double lo, double hi, auto&& weight_of) {
    const int panels =
        std::max(1, static_cast<int>(std::ceil((hi - lo) * omega / (2.0 * kPanelPhase))));
    const double width = (hi - lo) / panels;
    for (int panel = 0; panel < panels; ++panel)
      for (std::size_t i = 0; i < gx.size(); ++i) {
        const double p = lo + (panel + 0.5 + 0.5 * gx[i]) * width;
        const double w = 0.5 * width * gw[i] * p * weight_of(p);
        if (w != 0.0) {
          q.nodes.push_back(p);
          q.weights.push_back(w);
        }
      }
  };
  const double split_end = 2 * kSplitReach * delta;
  double step = 0.0;
  if (p_end <= split_end || window.kind == WindowKind::none) {
    // Short rules, and the hard cut-off (whose jump the trapezoid would not resolve): Gauss
    // panels all the way.
    add_gauss(0.0,
              std::min(p_end, p_max * (window.kind == WindowKind::none ? 1.0 : window.support())),
              [&](double p) { return window(p / p_max); });
  } else {
    const double centre = kSplitReach * delta;
    auto chi = [&](double p) { return 0.5 * std::erfc((p - centre) / delta); };
    add_gauss(0.0, split_end, [&](double p) { return chi(p) * window(p / p_max); });
    step = 2 * pi / (omega + kAliasMargin / delta);
    for (long k = 1;; ++k) {
      const double p = static_cast<double>(k) * step;
      if (p > p_end) break;
      const double w = step * p * (1.0 - chi(p)) * window(p / p_max);
      if (w > 1e-300) {
        q.nodes.push_back(p);
        q.weights.push_back(w);
      }
    }
  }
  q.parameters = {{"rule", "hybrid"},
                  {"p_max", p_max},
                  {"window", window.describe()},
                  {"support_radius", support_radius},
                  {"max_radius", max_radius},
                  {"split_width", delta},
                  {"trapezoid_step", step},
                  {"nodes", q.nodes.size()}};
  q.validate();
  return q;
}

}  // namespace kinerr
