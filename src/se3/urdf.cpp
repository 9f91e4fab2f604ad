#include "kinerr/se3/urdf.hpp"

#include <fstream>
#include <sstream>
#include <vector>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

SE3 to_se3(const urdf::Pose& pose) {
  const auto& r = pose.rotation;
  const Eigen::Quaterniond quat(r.w, r.x, r.y, r.z);
  return {quat.normalized().toRotationMatrix(),
          Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z)};
}

}  // namespace

SE3Chain urdf_chain(const std::string& xml, const std::string& base_link,
                    const std::string& tip_link, const std::string& source) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw InvalidInput("urdf", source + " is not a valid URDF robot");
  if (!model->getLink(base_link))
    throw InvalidInput("base_link", "no link '" + base_link + "' in " + source);
  urdf::LinkConstSharedPtr link = model->getLink(tip_link);
  if (!link) throw InvalidInput("tip_link", "no link '" + tip_link + "' in " + source);

  std::vector<urdf::JointConstSharedPtr> path;  // tip to base
  while (link->name != base_link) {
    if (!link->parent_joint)
      throw InvalidInput("tip_link", "link '" + tip_link + "' is not below base_link '" +
                                         base_link + "' in " + source);
    path.push_back(link->parent_joint);
    link = model->getLink(link->parent_joint->parent_link_name);
    if (!link) throw InvalidInput("urdf", "broken link tree in " + source);
  }

  SE3Chain chain;
  SE3 pending;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Joint& j = **it;
    const std::string field = "urdf: joint '" + j.name + "'";
    const SE3 origin = to_se3(j.parent_to_joint_origin_transform);
    if (j.mimic) throw InvalidInput(field, "mimic joints are not supported");
    if (j.type == urdf::Joint::FIXED) {
      pending = pending * origin;
      continue;
    }
    if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR ||
        j.type == urdf::Joint::UNKNOWN)
      throw InvalidInput(field, "floating, planar and unknown joints are not supported");
    SE3Joint joint;
    joint.name = j.name;
    joint.before = pending * origin;
    pending = SE3::identity();
    Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 0.0)) throw InvalidInput(field, "axis is zero");
    axis.normalize();
    joint.screw.setZero();
    if (j.type == urdf::Joint::PRISMATIC) {
      joint.type = SE3JointType::prismatic;
      joint.screw.head<3>() = axis;
    } else {
      joint.type = SE3JointType::revolute;
      joint.screw.tail<3>() = axis;
    }
    if (j.type != urdf::Joint::CONTINUOUS && j.limits) {
      joint.lower = j.limits->lower;
      joint.upper = j.limits->upper;
    }
    chain.joints.push_back(std::move(joint));
  }
  chain.tool = pending;
  return chain;
}

SE3Chain urdf_chain_from_file(const std::string& path, const std::string& base_link,
                              const std::string& tip_link) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("urdf", "cannot read '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return urdf_chain(text.str(), base_link, tip_link, path);
}

}  // namespace kinerr
