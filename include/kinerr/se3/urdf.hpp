#pragma once
// URDF arms (urdfdom): the joints on the path from base_link down to tip_link become an SE3Chain.
// Revolute, continuous and prismatic joints move; fixed joints fold into the neighbouring fixed
// transforms; floating and planar joints and mimic joints are refused. A joint is
//   T = origin(xyz, rpy) * exp(axis q)       (rpy: R = Rz(yaw) Ry(pitch) Rx(roll), URDF's rule),
// its limits are read for revolute and prismatic joints. URDF lengths are metres.
#include <string>

#include "kinerr/se3/chain.hpp"

namespace kinerr {

/// @param source  file name for messages. @throws InvalidInput ("urdf", "base_link", "tip_link",
/// "urdf: joint 'NAME'") for unparsable XML, unknown links, a tip_link not below base_link, and
/// unsupported joints.
SE3Chain urdf_chain(const std::string& xml, const std::string& base_link,
                    const std::string& tip_link, const std::string& source = "urdf");
/// Reads the file, then urdf_chain(). @throws InvalidInput ("urdf") if it cannot be read.
SE3Chain urdf_chain_from_file(const std::string& path, const std::string& base_link,
                              const std::string& tip_link);

}  // namespace kinerr
