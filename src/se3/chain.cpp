#include "kinerr/se3/chain.hpp"

#include <cmath>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "kinerr/core/errors.hpp"

namespace kinerr {

namespace {

// A unit screw's norm must be 1 to this: DH and URDF axes are normalised by us, PoE axes typed by
// users to ~1e-9 are accepted and renormalised.
constexpr double kUnitTolerance = 1e-6;

bool finite(const SE3& g) { return g.matrix().allFinite(); }

std::string joint_field(std::size_t k, const std::string& key) {
  return "joints[" + std::to_string(k) + "]." + key;
}

}  // namespace

const char* to_string(SE3JointType type) {
  return type == SE3JointType::revolute ? "revolute" : "prismatic";
}

const char* to_string(DHConvention convention) {
  return convention == DHConvention::standard ? "standard" : "modified";
}

// ---------------------------------------------------------------------------------------------
// Link errors

SE3LinkError SE3LinkError::normal(const Vector6d& mean, const Matrix6d& covariance) {
  if (!mean.allFinite()) throw InvalidInput("link_error.mean", "must be 6 finite numbers");
  if (!covariance.allFinite())
    throw InvalidInput("link_error.covariance", "must be 36 finite numbers");
  const double scale = std::max(covariance.cwiseAbs().maxCoeff(), 1e-300);
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw InvalidInput("link_error.covariance", "must be symmetric");
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(covariance);
  if (eig.eigenvalues().minCoeff() < -1e-12 * scale)
    throw InvalidInput("link_error.covariance", "must be positive semidefinite");
  SE3LinkError e;
  e.mean_ = mean;
  e.covariance_ = covariance;
  // V sqrt(D) is a square root; a QR of its transpose gives the lower-triangular factor, which
  // exists for singular covariances too.
  const Matrix6d root =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  const Eigen::HouseholderQR<Matrix6d> qr(root.transpose());
  Matrix6d r = qr.matrixQR().triangularView<Eigen::Upper>();
  e.factor_ = r.transpose();
  return e;
}

SE3LinkError SE3LinkError::samples(std::vector<SE3> frames, std::string source) {
  if (frames.empty()) throw InvalidInput("link_error.samples", "needs at least one frame");
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!finite(frames[i]))
      throw InvalidInput("link_error.samples", "frame " + std::to_string(i) + " is not finite");
    const Eigen::Matrix3d& r = frames[i].rotation();
    if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        r.determinant() < 0.0)
      throw InvalidInput("link_error.samples",
                         "frame " + std::to_string(i) + " has no rotation matrix");
  }
  SE3LinkError e;
  e.frames_ = std::move(frames);
  e.source_ = std::move(source);
  return e;
}

bool SE3LinkError::rotation_exact() const {
  if (is_normal())
    return mean_.tail<3>().isZero(0.0) && covariance_.bottomRightCorner<3, 3>().isZero(0.0);
  for (const SE3& g : frames_)
    if (!g.rotation().isIdentity(0.0)) return false;
  return true;
}

SE3 SE3LinkError::sample(Rng& rng) const {
  if (!is_normal()) {
    const auto n = static_cast<std::uint64_t>(frames_.size());
    return frames_[static_cast<std::size_t>(rng.next_u64() % n)];
  }
  Vector6d z;
  for (int i = 0; i < 6; ++i) z[i] = rng.normal();
  return se3_exp(mean_ + factor_ * z);
}

Vector6d SE3LinkError::xi_mean() const {
  if (is_normal()) return mean_;
  Vector6d m = Vector6d::Zero();
  for (const SE3& g : frames_) m += se3_log(g);
  return m / static_cast<double>(frames_.size());
}

Matrix6d SE3LinkError::xi_covariance() const {
  if (is_normal()) return covariance_;
  const Vector6d m = xi_mean();
  Matrix6d c = Matrix6d::Zero();
  for (const SE3& g : frames_) {
    const Vector6d d = se3_log(g) - m;
    c += d * d.transpose();
  }
  return c / static_cast<double>(frames_.size());
}

Provenance SE3LinkError::describe() const {
  if (!is_normal())
    return {{"family", "frame_samples"}, {"samples", frames_.size()}, {"source", source_}};
  Provenance cov = Provenance::array();
  for (int i = 0; i < 6; ++i) {
    Provenance row = Provenance::array();
    for (int j = 0; j < 6; ++j) row.push_back(covariance_(i, j));
    cov.push_back(row);
  }
  return {{"family", "normal"},
          {"mean", std::vector<double>(mean_.data(), mean_.data() + 6)},
          {"covariance", cov}};
}

// ---------------------------------------------------------------------------------------------
// Joints and chains

SE3 SE3Joint::transform(double value) const { return before * se3_exp(screw * value) * after; }

void SE3Chain::validate() const {
  if (!finite(base)) throw InvalidInput("base", "must be finite");
  if (!finite(tool)) throw InvalidInput("tool", "must be finite");
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const SE3Joint& j = joints[k];
    if (!finite(j.before) || !finite(j.after) || !j.screw.allFinite())
      throw InvalidInput(joint_field(k, "geometry"), "must be finite");
    if (!std::isfinite(j.offset)) throw InvalidInput(joint_field(k, "offset"), "must be finite");
    if (!std::isfinite(j.q)) throw InvalidInput("q[" + std::to_string(k) + "]", "must be finite");
    const double w = j.screw.tail<3>().norm(), v = j.screw.head<3>().norm();
    if (j.type == SE3JointType::revolute && std::abs(w - 1.0) > kUnitTolerance)
      throw InvalidInput(joint_field(k, "axis"), "a revolute joint needs a unit rotation axis");
    if (j.type == SE3JointType::prismatic && (w != 0.0 || std::abs(v - 1.0) > kUnitTolerance))
      throw InvalidInput(joint_field(k, "axis"),
                         "a prismatic joint needs a unit translation axis and no rotation");
    if (j.type == SE3JointType::revolute && j.length_error)
      throw InvalidInput(joint_field(k, "joint_error"),
                         "a revolute joint takes an angle-valued error, not a length");
    if (j.type == SE3JointType::prismatic && j.angle_error)
      throw InvalidInput(joint_field(k, "joint_error"),
                         "a prismatic joint takes a length-valued error (normal or uniform in "
                         "the length unit), not an angle");
    if (j.q < j.lower || j.q > j.upper)
      throw InvalidInput("q[" + std::to_string(k) + "]",
                         "lies outside the limits of joint '" + j.name + "' [" +
                             std::to_string(j.lower) + ", " + std::to_string(j.upper) + "]");
  }
}

SE3 SE3Chain::forward(std::span<const double> q) const {
  if (q.size() != joints.size())
    throw InvalidInput(
        "q", "needs " + std::to_string(joints.size()) + " values, got " + std::to_string(q.size()));
  SE3 t = base;
  for (std::size_t k = 0; k < joints.size(); ++k)
    t = t * joints[k].transform(joints[k].offset + q[k]);
  return t * tool;
}

std::vector<double> SE3Chain::nominal_q() const {
  std::vector<double> q;
  for (const SE3Joint& j : joints) q.push_back(j.q);
  return q;
}

SE3 SE3Chain::nominal() const { return forward(nominal_q()); }

void SE3Chain::set_q(std::span<const double> q) {
  if (q.size() != joints.size())
    throw InvalidInput(
        "q", "needs " + std::to_string(joints.size()) + " values, got " + std::to_string(q.size()));
  for (std::size_t k = 0; k < q.size(); ++k) {
    if (!std::isfinite(q[k])) throw InvalidInput("q[" + std::to_string(k) + "]", "not finite");
    joints[k].q = q[k];
  }
}

Provenance SE3Chain::describe() const {
  Provenance js = Provenance::array();
  for (const SE3Joint& j : joints) {
    Provenance d{{"name", j.name}, {"type", to_string(j.type)}, {"q", j.q}, {"offset", j.offset}};
    if (j.angle_error) d["joint_error"] = j.angle_error->describe();
    if (j.length_error) d["joint_error"] = j.length_error->describe();
    if (j.link_error) d["link_error"] = j.link_error->describe();
    if (std::isfinite(j.lower)) d["lower"] = j.lower;
    if (std::isfinite(j.upper)) d["upper"] = j.upper;
    js.push_back(d);
  }
  return {{"group", "SE(3)"}, {"length_unit", length_unit}, {"joints", js}};
}

// ---------------------------------------------------------------------------------------------
// Builders

SE3Chain dh_chain(std::span<const DHRow> rows, DHConvention convention) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), z = Eigen::Vector3d::UnitZ();
  SE3Chain chain;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const DHRow& r = rows[k];
    SE3Joint j;
    j.name = r.name.empty() ? "joint" + std::to_string(k + 1) : r.name;
    j.type = r.type;
    const bool revolute = r.type == SE3JointType::revolute;
    j.screw = revolute ? (Vector6d() << 0, 0, 0, 0, 0, 1).finished()
                       : (Vector6d() << 0, 0, 1, 0, 0, 0).finished();
    j.offset = revolute ? r.theta : r.d;
    // The fixed part of the row that the joint variable does not touch; Rz(theta) and Tz(d)
    // commute, so it splits into a part before and after the joint.
    const SE3 fixed_z = revolute ? SE3::translation(r.d * z) : SE3::rotation(z, r.theta);
    const SE3 x_part = SE3::translation(r.a * x) * SE3::rotation(x, r.alpha);
    if (convention == DHConvention::standard) {
      j.before = SE3::identity();
      j.after = fixed_z * x_part;
    } else {
      j.before = SE3::rotation(x, r.alpha) * SE3::translation(r.a * x);
      j.after = fixed_z;
    }
    chain.joints.push_back(std::move(j));
  }
  return chain;
}

SE3Chain poe_chain(std::span<const Vector6d> screws, const SE3& home,
                   std::span<const std::string> names) {
  SE3Chain chain;
  for (std::size_t k = 0; k < screws.size(); ++k) {
    const std::string field = "poe.screws[" + std::to_string(k) + "]";
    if (!screws[k].allFinite()) throw InvalidInput(field, "must be finite");
    SE3Joint j;
    j.name = k < names.size() ? names[k] : "joint" + std::to_string(k + 1);
    const double w = screws[k].tail<3>().norm(), v = screws[k].head<3>().norm();
    if (std::abs(w - 1.0) <= kUnitTolerance) {
      j.type = SE3JointType::revolute;
      j.screw = screws[k] / w;
    } else if (w == 0.0 && std::abs(v - 1.0) <= kUnitTolerance) {
      j.type = SE3JointType::prismatic;
      j.screw = screws[k] / v;
    } else {
      throw InvalidInput(field,
                         "must be a unit rotation screw (|w| = 1) or a unit translation "
                         "(w = 0, |v| = 1)");
    }
    chain.joints.push_back(std::move(j));
  }
  chain.tool = home;
  return chain;
}

SO3FactorList orientation_factors(const SE3Chain& chain) {
  SO3FactorList list;
  auto push_fixed = [&](const Eigen::Matrix3d& r) {
    if (r.isIdentity(0.0)) return;
    if (!list.empty() && list.back().kind == SO3Factor::Kind::fixed) {
      list.back().rotation = list.back().rotation * r;
      return;
    }
    SO3Factor f;
    f.kind = SO3Factor::Kind::fixed;
    f.rotation = r;
    list.push_back(std::move(f));
  };
  push_fixed(chain.base.rotation());
  for (std::size_t k = 0; k < chain.joints.size(); ++k) {
    const SE3Joint& j = chain.joints[k];
    push_fixed(j.before.rotation());
    if (j.type == SE3JointType::revolute) {
      SO3Factor f;
      f.kind = SO3Factor::Kind::joint;
      f.axis = j.screw.tail<3>().normalized();
      f.nominal_angle = j.offset + j.q;
      f.error = j.angle_error;
      list.push_back(std::move(f));
    }
    push_fixed(j.after.rotation());
    if (j.link_error && !j.link_error->rotation_exact())
      throw InvalidInput(joint_field(k, "link_error"),
                         "rotates the link frame at random: the orientation is then not a "
                         "product of joint rotations (give a translation-only link error)");
  }
  push_fixed(chain.tool.rotation());
  return list;
}

}  // namespace kinerr
