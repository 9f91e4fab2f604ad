#pragma once
// The orientation part of a spatial serial chain, as a product of independent random rotations
// R_end = F_1 F_2 ... F_K (base first). Translations do not enter the orientation, so its density
// is exactly the SO(3) convolution of these factors' densities at any error size
// (docs/conventions.md, "SO(3) harmonic analysis"). se3/ builds this list from an arm; so3/
// transforms and multiplies it.
#include <vector>

#include <Eigen/Core>

#include "kinerr/circle/joint_error.hpp"

namespace kinerr {

/// One factor of the orientation product.
struct SO3Factor {
  enum class Kind {
    fixed,  ///< the constant rotation `rotation`
    joint   ///< exp(theta [axis]x) with theta = nominal_angle + e, e ~ error (null: exact)
  };
  Kind kind = Kind::fixed;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< fixed only
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         ///< joint only: unit axis, local frame
  double nominal_angle = 0.0;                              ///< joint only, rad
  AngleErrorModelPtr error;                                ///< joint only; null: exact joint
};

using SO3FactorList = std::vector<SO3Factor>;

}  // namespace kinerr
