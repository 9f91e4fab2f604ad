// Exact cell averages (SE2ExactDensity::cell_averages, docs/conventions.md §15): the mass of a
// probability density whose support lies inside the grid is exactly 1, so the cell averages'
// total mass is an independent check of the rule, including the cells that the jump at the reach
// and the fold circle cross (point values miss that mass: their total is 1.0035 for the paper arm
// at the paper's grid, 1.03 at this test's). Away from the singular circles the averages converge
// with the number of Gauss-Legendre nodes.
#include <gtest/gtest.h>

#include <cmath>

#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/exact.hpp"

namespace {

using kinerr::GridDensity;
using kinerr::SE2ExactDensity;

// The paper's arm reaches 3; [-3.2, 3.2]^2 holds the whole support. 40 cells per axis (h = 0.16)
// keep the test short and make the singular cells a large share of the mass.
GridDensity paper_grid() { return kinerr::make_cartesian_grid(-3.2, 3.2, 40, "m"); }

// Mass error budget: the quadrature's relative tolerance (1e-11) is negligible; what remains is
// the 8-node rule in cells that the logarithmic fold circle r = 1 crosses and the 2-node rule in
// smooth cells (measured here: 1.4e-5 and 3.4e-5 for sigma2 = 0.1 and 0.3). 2e-4 leaves a factor
// of 6; point values at this grid are off by 2.9e-2 (the second test), and 8 x 8 midpoint
// sub-cells in the singular cells were off by 1.2e-4 (measured while the rule was written).
constexpr double kMassTolerance = 2e-4;

TEST(ExactCellAverages, PaperArmCellAveragesHoldTheWholeMass) {
  for (const double sigma2 : {0.1, 0.3}) {
    const SE2ExactDensity exact(kinerr::paper_chain(sigma2, 3));
    const GridDensity cells = exact.cell_averages(paper_grid(), 2);
    EXPECT_NEAR(kinerr::total_mass(cells), 1.0, kMassTolerance) << "sigma2 = " << sigma2;
    EXPECT_EQ(cells.method, "exact");
  }
}

TEST(ExactCellAverages, PointValuesMissTheMassThatTheCellRuleKeeps) {
  // The check above can fail: point values at cell centres miss the jump at the reach.
  const SE2ExactDensity exact(kinerr::paper_chain(0.3, 3));
  const GridDensity points = exact.on_grid(paper_grid());
  EXPECT_GT(std::abs(kinerr::total_mass(points) - 1.0), 50.0 * kMassTolerance);
}

TEST(ExactCellAverages, SmoothCellsConvergeWithTheNodeCount) {
  // A 2-node and a 4-node Gauss-Legendre rule agree where the density is smooth: their
  // difference is the 2-node rule's error, ~ (h / width)^4 / 4320 of the value, width ~ 0.5.
  const SE2ExactDensity exact(kinerr::paper_chain(0.1, 3));
  const GridDensity grid = kinerr::make_cartesian_grid(2.0, 2.6, 6, "m");  // around the peak
  const GridDensity two = exact.cell_averages(grid, 2), four = exact.cell_averages(grid, 4);
  for (std::size_t i = 0; i < two.values.size(); ++i)
    EXPECT_NEAR(two.values[i], four.values[i], 1e-4 * four.values[i] + 1e-12) << "cell " << i;
}

TEST(ExactCellAverages, RefusesOtherGridsAndNodeCounts) {
  const SE2ExactDensity exact(kinerr::paper_chain(0.1, 3));
  EXPECT_THROW((void)exact.cell_averages(kinerr::make_orientation_grid(16), 2),
               kinerr::InvalidInput);
  EXPECT_THROW((void)exact.cell_averages(paper_grid(), 0), kinerr::InvalidInput);
  EXPECT_THROW((void)exact.cell_averages(paper_grid(), 17), kinerr::InvalidInput);
}

}  // namespace
