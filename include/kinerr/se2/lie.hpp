#pragma once
// The Lie-group structure of SE(2) that the small-error methods and the factors' moments use:
// exp and log in exponential coordinates xi = (v_x, v_y, omega), adjoints (docs/conventions.md,
// "Gaussians in exponential coordinates").
#include <Eigen/Core>

#include "kinerr/se2/group.hpp"

namespace kinerr {

/// sin(w/2) / (w/2), with its series near 0.
double half_sinc(double w);
/// The 2 x 2 rotation matrix R(a).
Eigen::Matrix2d rotation_matrix(double a);

/// exp: se(2) -> SE(2). For xi = (v, omega): exp(xi^) = (V(omega) v, omega) with
/// V(omega) = [[sin w / w, -(1 - cos w) / w], [(1 - cos w) / w, sin w / w]]
///          = (sin(w/2) / (w/2)) R(w/2).
SE2 se2_exp(const Eigen::Vector3d& xi);
/// The principal logarithm: omega = theta in [-pi, pi), v = V(omega)^{-1} t.
Eigen::Vector3d se2_log(const SE2& g);
/// V(omega) of se2_exp() (2 x 2).
Eigen::Matrix2d se2_exp_translation_jacobian(double omega);
/// Ad(g) on (v, omega): g exp(xi^) g^{-1} = exp((Ad(g) xi)^), Ad(g) = [[R, (y, -x)^T], [0, 1]].
Eigen::Matrix3d se2_adjoint(const SE2& g);
/// ad(xi): [xi, eta] = ad(xi) eta, ad(v, omega) = [[0, -omega, v_y], [omega, 0, -v_x], [0, 0, 0]].
Eigen::Matrix3d se2_ad(const Eigen::Vector3d& xi);

}  // namespace kinerr
