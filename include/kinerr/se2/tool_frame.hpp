#pragma once
// The chain's error in the nominal tool frame (docs/conventions.md, "Tool-frame factors"): for
// small errors the density of g is concentrated near the nominal pose g_nom, so its Fourier
// transform in the base frame needs a band limit M ~ p_max * reach; the error
// Delta = g_nom^{-1} g lives near the identity and needs only M ~ p_max * spread.
//
// Write every factor as nominal times error, g_i = gbar_i eps_i (R(theta0 + e) = R(theta0) R(e),
// T(L + delta) = T(L) T(delta), a measured frame G = I G), and let H_i = gbar_{i+1} ... gbar_K be
// the nominal motion from factor i to the tool. Moving every error past the nominal factors after
// it gives the exact identity
//
//   g = gbar_1 ... gbar_K * c_1 c_2 ... c_K,    c_i = H_i^{-1} eps_i H_i,
//
// so Delta = c_1 ... c_K is again a product of independent random factors, each close to the
// identity when eps_i is: a joint error becomes the rotation by e about the joint's position in
// the tool frame, c(e) = (R(-alpha)(R(e) - I) t, e) for H = (t, alpha); a length error a
// translation along the link's direction seen from the tool, R(-alpha) (delta, 0); a measured
// frame G_s the conjugated frame H^{-1} G_s H. Nominal (fixed) factors disappear.
#include <memory>
#include <vector>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/se2/chain.hpp"
#include "kinerr/se2/group.hpp"
#include "kinerr/se2/link_error.hpp"

namespace kinerr {

/// The frame a run's Fourier densities and queries are computed in (fourier.frame): the base
/// frame (the paper's product) or the nominal tool frame (the factors below).
enum class Frame { base, tool };
/// "base" or "tool", the spelling of fourier.frame and of the sidecars.
const char* to_string(Frame frame);

struct ToolFrameFactors {
  SE2 nominal;                        ///< g_nom = gbar_1 ... gbar_K (base and tool included)
  std::vector<SE2FactorPtr> factors;  ///< c_1 ... c_K, base first; each a TwistableFactor
};

/// The chain's error factors in the nominal tool frame. @throws as factorize().
ToolFrameFactors factorize_tool_frame(const SE2Chain& chain);

/// c(e) = h^{-1} R(e) h, e ~ model: the rotation by e about the point h^{-1}(0). Its Fourier
/// matrix E[U(c(e)^{-1}, p)] is computed by angle_error_quadrature() over e with panels of width
/// 32 / (2M + p_max |t| + 1) (t the translation of h), as a weighted sum of fixed elements
/// (apply_weighted_elements()); twists e^{i omega e} use oscillatory_weights() on the same nodes.
/// @throws InvalidInput for a null model.
SE2FactorPtr make_conjugated_rotation(const SE2& h, AngleErrorModelPtr model);

}  // namespace kinerr
