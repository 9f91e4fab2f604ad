#include "kinerr/se2/link_error_models.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "kinerr/core/errors.hpp"

namespace kinerr {

// ---------------------------------------------------------------------------------------------
// Frame error samples

void FrameErrorSamples::validate() const {
  if (samples.empty())
    throw InvalidInput("end_frame_error.samples", "needs at least one measured frame");
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (!std::isfinite(samples[i].x()) || !std::isfinite(samples[i].y()) ||
        !std::isfinite(samples[i].theta()))
      throw InvalidInput("end_frame_error.samples",
                         "sample " + std::to_string(i) + " is not finite");
  if (!std::isfinite(position_smoothing) || position_smoothing < 0.0)
    throw InvalidInput("end_frame_error.position_smoothing", "must be finite and >= 0");
  if (!std::isfinite(angle_smoothing) || angle_smoothing < 0.0)
    throw InvalidInput("end_frame_error.angle_smoothing", "must be finite and >= 0");
}

Provenance FrameErrorSamples::describe() const {
  double mx = 0, my = 0, mt = 0;
  for (const SE2& g : samples) {
    mx += g.x();
    my += g.y();
    mt += g.theta();
  }
  const double n = static_cast<double>(samples.size());
  return {{"samples", samples.size()},
          {"source", source},
          {"mean", {mx / n, my / n, mt / n}},
          {"position_smoothing", position_smoothing},
          {"angle_smoothing_rad", angle_smoothing}};
}

}  // namespace kinerr
