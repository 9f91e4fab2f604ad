#pragma once
// Gauss-Legendre rules shared by the radial p-grids, the joint and link error models, the
// Gaussian methods and the accuracy machinery: one implementation, reused everywhere.
#include <cstddef>
#include <vector>

namespace kinerr {

/// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_order from Tricomi's initial guesses;
/// exact to a few ulps for orders <= 256). @throws InvalidInput if order is outside [1, 256].
void gauss_legendre_rule(int order, std::vector<double>& nodes, std::vector<double>& weights);

/// Composite Gauss-Legendre rule on [a, b]: `panels` equal panels of `order` nodes each.
void composite_gauss_legendre(double a, double b, std::size_t panels, int order,
                              std::vector<double>& nodes, std::vector<double>& weights);

}  // namespace kinerr
