#pragma once
// The error models of a link beyond its joint (docs/conventions.md, "Link errors"): a length
// error delta = L_actual - L (circle/line_error.hpp), and measured errors of a link's end frame
// as SE(2) samples. An SE2Link holds them; se2/link_error.hpp turns them into factors.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "kinerr/core/provenance.hpp"

#include "kinerr/circle/line_error.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se2/group.hpp"

namespace kinerr {

/// Measured errors of a link's end frame: samples g_s = (x, y, theta) of the actual end frame in
/// the nominal end frame (lengths in the chain's unit, theta in rad), each of weight 1/S.
struct FrameErrorSamples {
  std::vector<SE2> samples;
  /// Isotropic normal blur of the position (standard deviation per coordinate), >= 0.
  double position_smoothing = 0.0;
  /// Wrapped-normal blur of the angle (rad), >= 0; becomes its own factor R(eta).
  double angle_smoothing = 0.0;
  std::string source = "inline";  ///< file name, for reports

  /// @throws InvalidInput ("end_frame_error.samples", ".position_smoothing", ".angle_smoothing")
  /// for no samples, non-finite values or negative smoothing.
  void validate() const;
  Provenance describe() const;
};

using FrameErrorSamplesPtr = std::shared_ptr<const FrameErrorSamples>;

}  // namespace kinerr
