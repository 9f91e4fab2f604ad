// The paper's three-link arm (section 4) through an installed kinerr: a YAML configuration in,
// the end-effector position and orientation densities out, checked against what they must be.
#include <cmath>
#include <cstdio>

#include <kinerr/app/config.hpp>
#include <kinerr/core/grid.hpp>
#include <kinerr/app/run.hpp>

// The arm as `kinerr run` reads it (docs/config.md).
constexpr const char* kArm = R"(
name: paper-sigma2-0.1
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
  repeat: 3
fourier:
  band_limit: 10
  p_grid: {rule: trapezoid, step: 0.2, count: 300}
methods: {fourier: true}
grids:
  polar: {r_max: 3.5, r_count: 140, phi_count: 180}
  orientation: {count: 90}
)";

int main() {
  const kinerr::RunConfig config = kinerr::parse_run_config(kArm, "arm.yaml");
  const kinerr::RunResult result = kinerr::execute_run(config);
  const double position_mass = kinerr::total_mass(result.densities.at("fourier").at("polar"));
  const double angle_mass = kinerr::total_mass(result.densities.at("fourier").at("orientation"));
  std::printf("mass of p(x, y) over r < 3.5: %.6f, of p(theta): %.15f\n", position_mass,
              angle_mass);
  // The arm reaches r <= 3, so p(x, y) integrates to 1 over the disc up to the ringing that the
  // cut-off at p = 60 leaves outside it: 7e-4 (the same with 5x finer cells). The paper's p-grid
  // without the p = 0 end correction would lose dp^2/(24 pi) * pi 3.5^2 = 0.020 here. The
  // orientation marginal's Fourier sum integrates exactly on a uniform grid (round-off only).
  constexpr double kPositionMassTolerance = 2e-3;
  constexpr double kOrientationMassTolerance = 1e-12;
  const bool ok = std::abs(position_mass - 1.0) < kPositionMassTolerance &&
                  std::abs(angle_mass - 1.0) < kOrientationMassTolerance;
  return ok ? 0 : 1;
}
