// The SE(3) Gaussian sweep of docs/accuracy.md: the UR5 (Universal Robots' DH table, pose
// q = (0.3, -1.2, 1.4, -0.8, 1.1, 0.4)) with the same wrapped-normal error on every joint, sd
// swept from 1 arcmin to 60 deg; for each order the relative Frobenius distance of its covariance
// from the Monte Carlo second moment of xi = log(T T_nom^{-1}), and the MC noise of that metric.
// Writes CSV to stdout. Usage: kinerr_se3_gaussian_sweep [samples] [seed]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/se3/gaussian.hpp"
#include "kinerr/se3/sampling.hpp"

int main(int argc, char** argv) {
  using namespace kinerr;
  constexpr double pi = std::numbers::pi;
  const std::size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1'000'000;
  const std::uint64_t seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 2024;
  const double a[] = {0, -0.425, -0.39225, 0, 0, 0};
  const double d[] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double alpha[] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
  std::vector<DHRow> rows;
  for (int k = 0; k < 6; ++k)
    rows.push_back({a[k], alpha[k], d[k], 0.0, SE3JointType::revolute, ""});
  std::printf("sd_deg,first,second,fourth,mc_noise,position_sd_mm\n");
  for (double deg : {1.0 / 60, 0.1, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0}) {
    SE3Chain chain = dh_chain(rows, DHConvention::standard);
    chain.set_q(std::vector<double>{0.3, -1.2, 1.4, -0.8, 1.1, 0.4});
    for (auto& j : chain.joints)
      j.angle_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(deg * pi / 180));
    const auto mc = monte_carlo_summary(chain, {n, seed, 0});
    const Matrix6d m = mc.xi_covariance + mc.xi_mean * mc.xi_mean.transpose();
    double err[3];
    int k = 0;
    for (auto order : {SE3GaussianOrder::first, SE3GaussianOrder::second, SE3GaussianOrder::fourth})
      err[k++] = (propagate_gaussian(chain, order).covariance - m).norm() / m.norm();
    std::printf("%.6g,%.4e,%.4e,%.4e,%.4e,%.4g\n", deg, err[0], err[1], err[2],
                mc.xi_covariance_se.norm() / m.norm(),
                1e3 * std::sqrt(mc.position_covariance.trace()));
  }
}
