// The shipped example examples/five-link-mixed.yaml: every query agrees with the example's own
// seeded Monte Carlo run (see example_check.hpp for the tolerance).
#include <gtest/gtest.h>

#include "example_check.hpp"

TEST(Example, five_link_QueriesAgreeWithMonteCarlo) {
  const auto comparisons = kinerr::testing::check_example("five-link-mixed.yaml");
  EXPECT_GE(comparisons.size(), 10u);
}
