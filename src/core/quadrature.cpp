#include "kinerr/core/quadrature.hpp"

#include <cmath>
#include <cstddef>
#include <numbers>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {
constexpr double pi = std::numbers::pi;
}  // namespace

void gauss_legendre_rule(int order, std::vector<double>& nodes, std::vector<double>& weights) {
  if (order < 1 || order > 256) throw InvalidInput("gauss_legendre.order", "must lie in [1, 256]");
  nodes.assign(static_cast<std::size_t>(order), 0.0);
  weights.assign(static_cast<std::size_t>(order), 0.0);
  const double n = order;
  for (int i = 0; i < (order + 1) / 2; ++i) {
    // Newton on P_n from the asymptotic guess cos(pi (i + 3/4) / (n + 1/2)).
    double t = std::cos(pi * (i + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double previous = 1.0, current = t;
      for (int k = 2; k <= order; ++k) {
        const double next = ((2.0 * k - 1.0) * t * current - (k - 1.0) * previous) / k;
        previous = current;
        current = next;
      }
      if (order == 1) previous = 1.0, current = t;
      derivative = n * (t * current - previous) / (t * t - 1.0);
      const double step = current / derivative;
      t -= step;
      if (std::abs(step) < 1e-16) break;
    }
    const auto lo = static_cast<std::size_t>(i), hi = static_cast<std::size_t>(order - 1 - i);
    nodes[lo] = -t;
    nodes[hi] = t;
    weights[lo] = weights[hi] = 2.0 / ((1.0 - t * t) * derivative * derivative);
  }
  if (order % 2 == 1) nodes[static_cast<std::size_t>(order / 2)] = 0.0;
}

void composite_gauss_legendre(double a, double b, std::size_t panels, int order,
                              std::vector<double>& nodes, std::vector<double>& weights) {
  std::vector<double> x, w;
  gauss_legendre_rule(order, x, w);
  nodes.clear();
  weights.clear();
  const double width = (b - a) / static_cast<double>(panels);
  for (std::size_t panel = 0; panel < panels; ++panel) {
    const double mid = a + (static_cast<double>(panel) + 0.5) * width;
    for (std::size_t i = 0; i < x.size(); ++i) {
      nodes.push_back(mid + 0.5 * width * x[i]);
      weights.push_back(0.5 * width * w[i]);
    }
  }
}

}  // namespace kinerr
