// The shipped example examples/paper-arm.yaml: every query agrees with the example's own seeded
// Monte Carlo run (see example_check.hpp for the tolerance).
#include <gtest/gtest.h>

#include "example_check.hpp"

TEST(Example, paper_arm_QueriesAgreeWithMonteCarlo) {
  const auto comparisons = kinerr::testing::check_example("paper-arm.yaml");
  EXPECT_GE(comparisons.size(), 10u);
}
