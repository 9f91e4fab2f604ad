#pragma once
// The general 3R arm of issue 12 (base offset, three joint families, queries of every kind): the
// arm whose tolerance-mode queries were wrong, shared by the agreement tests.
#include <string>

#include "kinerr/app/config.hpp"

namespace kinerr::testing {

inline const std::string kArm3 = R"(
name: arm3
units: {length: m, angle: deg}
threads: 2
chain:
  base: {x: 0.1, y: -0.2, theta: 15}
  links:
    - {length: 0.5, nominal_angle: 40, joint_error: {family: von_mises, stddev: 6}}
    - {length: 0.4, nominal_angle: -60, joint_error: {family: wrapped_normal, stddev: 5}}
    - {length: 0.3, nominal_angle: 80, joint_error: {family: wrapped_normal, stddev: 4}}
methods:
  fourier: true
  monte_carlo: {samples: 200000, seed: 12}
grids:
  cartesian: {x: [0.5, 1.2], y: [0.1, 0.8], count: 35}
queries: {eps: [0.05, 0.1], delta: [5], radii: [0.5, 0.9], hdr: [0.5, 0.9], hdr_grid: 101}
outputs: {npy: false, png: false, report: false}
)";

inline RunConfig arm3(const std::string& fourier) {
  return parse_run_config(kArm3 + "fourier: " + fourier + "\n", "arm3.yaml");
}

}  // namespace kinerr::testing
