// The paper's three-link arm (section 4) through an installed kinerr::kinerr (the numerics
// alone): plan a spectrum, synthesise the end-effector position and orientation densities, and
// check what they must be.
#include <cmath>
#include <cstdio>

#include <kinerr/core/grid.hpp>
#include <kinerr/se2/chain.hpp>
#include <kinerr/se2/factorize.hpp>
#include <kinerr/se2/spectrum.hpp>
#include <kinerr/se2/synthesis.hpp>

int main() {
  // Three unit links at 30 deg, wrapped-normal joints with the paper's sigma2 = 0.1 (eq. 9).
  const kinerr::SE2Chain chain = kinerr::paper_chain(0.1);
  const auto factors = kinerr::factorize(chain);
  // Band limit 10, trapezoid p-grid k dp (dp = 0.2, k = 0..300) with the p = 0 end correction.
  const kinerr::SE2SpectrumPlan plan(10, kinerr::RadialQuadrature::trapezoid(0.2, 300));
  // p(r, phi) at cell centres r_j = (j + 1/2) dr (dr = 3.5 / 140), phi_l = 2 pi l / 180.
  constexpr double kRadius = 3.5;
  constexpr std::size_t kRadialCount = 140;
  const double dr = kRadius / static_cast<double>(kRadialCount);
  const kinerr::GridDensity polar_grid =
      kinerr::make_polar_grid(0.5 * dr, dr, kRadialCount, 180, "m");
  const kinerr::GridDensity position =
      kinerr::SE2PolarSynthesis(plan, polar_grid).execute(plan.position_row(factors));
  const kinerr::GridDensity orientation = kinerr::orientation_marginal(
      plan.orientation_coefficients(factors), kinerr::make_orientation_grid(90));
  const double position_mass = kinerr::total_mass(position);
  const double angle_mass = kinerr::total_mass(orientation);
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
