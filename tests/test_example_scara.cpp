// The shipped example examples/scara-2r-mm.yaml: every query agrees with the example's own seeded
// Monte Carlo run (see example_check.hpp for the tolerance).
#include <gtest/gtest.h>

#include "example_check.hpp"

TEST(Example, scara_QueriesAgreeWithMonteCarlo) {
  const auto comparisons = kinerr::testing::check_example("scara-2r-mm.yaml");
  EXPECT_GE(comparisons.size(), 10u);
}
