#pragma once
// The elementary factors of a chain: a joint rotation with its error model and a fixed rigid
// transform, each with its Fourier matrix (eq. 2, through the spectrum plan's Bessel tables), its
// draws and its moments. Link errors (se2/link_error.hpp) and tool-frame factors build on them.
#include "kinerr/circle/joint_error.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/group.hpp"

namespace kinerr {

/// Joint rotation R(theta0 + e), e ~ model: F = diag(exp(i n theta0) c_n).
SE2FactorPtr make_joint_rotation(double nominal_angle, AngleErrorModelPtr model);
/// Fixed element h: F = U(h^{-1}, p).
SE2FactorPtr make_fixed_transform(const SE2& h);

}  // namespace kinerr
