#pragma once
// The planar chain section of a configuration (docs/config.md: chain, links, joint, length and
// end-frame errors), app-private: read by parse_run_config() (config.cpp) and, for the joint
// errors of spatial arms, by parse_spatial_config() (spatial_config.cpp).
#include "app/yaml_field.hpp"
#include "kinerr/circle/joint_error.hpp"
#include "kinerr/circle/line_error.hpp"
#include "kinerr/se2/chain.hpp"

namespace kinerr::config_detail {

/// chain: {links, repeat, base, tool}. @throws ConfigError naming the field.
SE2Chain parse_chain(const Field& f, const Units& units);
/// A joint's angle error: one of the seven families (with offset) or exact (nullptr); absent:
/// nullptr. @throws ConfigError naming the field.
AngleErrorModelPtr parse_joint_error(const Field& f, const Units& units);
/// A length error {family: normal, stddev} or {family: uniform, width}; absent: nullptr.
LengthErrorModelPtr parse_length_error(const Field& f);

}  // namespace kinerr::config_detail
