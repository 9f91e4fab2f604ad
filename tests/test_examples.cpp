// The shipped examples with a `queries:` section: every query agrees with the example's own
// seeded Monte Carlo run (see example_check.hpp for the tolerance). One parameterised test, one
// executable for all of them.
#include <gtest/gtest.h>

#include <string>

#include "example_check.hpp"

namespace {

struct Example {
  const char* name;  // the test's name
  const char* file;  // examples/FILE
};

class ExampleQueries : public ::testing::TestWithParam<Example> {};

TEST_P(ExampleQueries, AgreeWithMonteCarlo) {
  const auto comparisons = kinerr::testing::check_example(GetParam().file);
  EXPECT_GE(comparisons.size(), 10u);
}

INSTANTIATE_TEST_SUITE_P(Example, ExampleQueries,
                         ::testing::Values(Example{"five_link", "five-link-mixed.yaml"},
                                           Example{"frame_errors", "measured-frame-errors.yaml"},
                                           Example{"paper_arm", "paper-arm.yaml"},
                                           Example{"scara", "scara-2r-mm.yaml"}),
                         [](const ::testing::TestParamInfo<Example>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
