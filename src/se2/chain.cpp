#include "kinerr/se2/chain.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

void require_finite(double value, const std::string& field) {
  if (!std::isfinite(value)) throw InvalidInput(field, "must be finite");
}

}  // namespace

void SE2Chain::validate() const {
  if (links.empty()) throw InvalidInput("links", "a chain needs at least one link");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string name = "links[" + std::to_string(i) + "]";
    if (!std::isfinite(links[i].length) || links[i].length < 0.0)
      throw InvalidInput(name + ".length", "must be finite and >= 0");
    require_finite(links[i].nominal_angle, name + ".nominal_angle");
  }
  for (const SE2* g : {&base, &tool}) {
    const char* name = g == &base ? "base" : "tool";
    require_finite(g->x(), std::string(name) + ".x");
    require_finite(g->y(), std::string(name) + ".y");
    require_finite(g->theta(), std::string(name) + ".theta");
  }
}

SE2 SE2Chain::nominal_end_pose() const {
  SE2 g = base;
  for (const auto& link : links)
    g = g * SE2::rotation(link.nominal_angle) * SE2::translation(link.length, 0.0);
  return g * tool;
}

SE2 SE2Chain::end_pose(std::span<const double> joint_errors) const {
  if (joint_errors.size() != links.size())
    throw InvalidInput("joint_errors", "needs one value per link");
  SE2 g = base;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const double e = links[i].joint_error ? joint_errors[i] : 0.0;
    g = g * SE2::rotation(links[i].nominal_angle + e) * SE2::translation(links[i].length, 0.0);
  }
  return g * tool;
}

double SE2Chain::reach() const {
  double sum = 0.0;
  for (const auto& link : links) sum += link.length;
  return sum;
}

Provenance SE2Chain::describe() const {
  Provenance j;
  j["length_unit"] = length_unit;
  j["base"] = {base.x(), base.y(), base.theta()};
  j["tool"] = {tool.x(), tool.y(), tool.theta()};
  for (const auto& link : links) {
    Provenance l{{"length", link.length}, {"nominal_angle_rad", link.nominal_angle}};
    l["joint_error"] = link.joint_error ? link.joint_error->describe() : Provenance("exact");
    if (link.length_error) l["length_error"] = link.length_error->describe();
    if (link.end_frame_error) l["end_frame_error"] = link.end_frame_error->describe();
    j["links"].push_back(l);
  }
  return j;
}

SE2Chain paper_chain(double sigma2, int link_count) {
  if (link_count < 1) throw InvalidInput("link_count", "must be at least 1");
  SE2Chain chain;
  auto joint = std::make_shared<WrappedNormal>(WrappedNormal::paper_eq9(sigma2));
  for (int i = 0; i < link_count; ++i)
    chain.links.push_back({1.0, std::numbers::pi / 6.0, joint, nullptr, nullptr});
  return chain;
}

}  // namespace kinerr
