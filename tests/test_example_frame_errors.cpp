// The shipped example examples/measured-frame-errors.yaml: every query agrees with the example's
// own seeded Monte Carlo run (see example_check.hpp for the tolerance).
#include <gtest/gtest.h>

#include "example_check.hpp"

TEST(Example, frame_errors_QueriesAgreeWithMonteCarlo) {
  const auto comparisons = kinerr::testing::check_example("measured-frame-errors.yaml");
  EXPECT_GE(comparisons.size(), 10u);
}
