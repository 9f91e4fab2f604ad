#include "kinerr/se2/factorize.hpp"

#include "kinerr/se2/factors.hpp"
#include "kinerr/se2/link_error.hpp"

namespace kinerr {

namespace {

bool is_identity(const SE2& g) { return g.x() == 0.0 && g.y() == 0.0 && g.theta() == 0.0; }

}  // namespace

std::vector<SE2FactorPtr> factorize(const SE2Chain& chain) {
  chain.validate();
  std::vector<SE2FactorPtr> factors;
  if (!is_identity(chain.base)) factors.push_back(make_fixed_transform(chain.base));
  for (const auto& link : chain.links) {
    factors.push_back(make_joint_rotation(link.nominal_angle, link.joint_error));
    if (link.length_error)
      factors.push_back(make_length_error_factor(link.length, link.length_error));
    else if (link.length != 0.0)
      factors.push_back(make_fixed_transform(SE2::translation(link.length, 0.0)));
    if (link.end_frame_error)
      for (auto& f : make_frame_error_factors(*link.end_frame_error))
        factors.push_back(std::move(f));
  }
  if (!is_identity(chain.tool)) factors.push_back(make_fixed_transform(chain.tool));
  return factors;
}

}  // namespace kinerr
