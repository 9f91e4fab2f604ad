// Forward kinematics of SE(3) arms against independent references: Orocos KDL (its own DH
// frames and joint types, built from the same numbers) on seeded random DH, modified-DH and
// URDF arms; Lynch & Park's published UR5 example; Universal Robots' UR5 and UR10 DH tables
// against an mpmath reference (scripts/generate_ur_fk_reference.py); and orientation_factors()
// against the chain's own rotations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include "kinerr/circle/joint_error.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/random.hpp"
#include "kinerr/se3/chain.hpp"
#include "kinerr/se3/urdf.hpp"

namespace kinerr {
namespace {

constexpr double pi = std::numbers::pi;
// The acceptance bound: both sides are ~7 products of rotations, rounding ~1e-15.
constexpr double kFkTol = 1e-12;

double kdl_difference(const KDL::Frame& f, const SE3& g) {
  double d = 0.0;
  for (int i = 0; i < 3; ++i) {
    d = std::max(d, std::abs(f.p(i) - g.translation()(i)));
    for (int j = 0; j < 3; ++j) d = std::max(d, std::abs(f.M(i, j) - g.rotation()(i, j)));
  }
  return d;
}

KDL::Frame kdl_fk(const KDL::Chain& chain, const std::vector<double>& q) {
  KDL::ChainFkSolverPos_recursive solver(chain);
  KDL::JntArray jq(chain.getNrOfJoints());
  for (std::size_t i = 0; i < q.size(); ++i) jq(static_cast<unsigned>(i)) = q[i];
  KDL::Frame f;
  EXPECT_GE(solver.JntToCart(jq, f), 0);
  return f;
}

std::vector<DHRow> random_dh(Rng& rng, int n) {
  std::vector<DHRow> rows;
  for (int k = 0; k < n; ++k) {
    DHRow r;
    r.a = rng.uniform() - 0.5;
    r.alpha = (2.0 * rng.uniform() - 1.0) * pi;
    r.d = rng.uniform() - 0.5;
    r.theta = (2.0 * rng.uniform() - 1.0) * pi;
    r.type = rng.uniform() < 0.25 ? SE3JointType::prismatic : SE3JointType::revolute;
    rows.push_back(r);
  }
  return rows;
}

std::vector<double> random_q(Rng& rng, std::size_t n) {
  std::vector<double> q;
  for (std::size_t k = 0; k < n; ++k) q.push_back((2.0 * rng.uniform() - 1.0) * pi);
  return q;
}

TEST(SE3ForwardKinematics, StandardDHAgreesWithKDL) {
  Rng rng(101);
  for (int trial = 0; trial < 40; ++trial) {
    const auto rows = random_dh(rng, 7);
    const SE3Chain chain = dh_chain(rows, DHConvention::standard);
    KDL::Chain kdl;
    for (const DHRow& r : rows)
      kdl.addSegment(KDL::Segment(
          KDL::Joint(r.type == SE3JointType::revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ),
          KDL::Frame::DH(r.a, r.alpha, r.d, r.theta)));
    const auto q = random_q(rng, rows.size());
    EXPECT_LT(kdl_difference(kdl_fk(kdl, q), chain.forward(q)), kFkTol) << "trial " << trial;
  }
}

TEST(SE3ForwardKinematics, ModifiedDHAgreesWithKDL) {
  Rng rng(202);
  for (int trial = 0; trial < 40; ++trial) {
    const auto rows = random_dh(rng, 7);
    const SE3Chain chain = dh_chain(rows, DHConvention::modified);
    KDL::Chain kdl;
    for (const DHRow& r : rows) {
      // Craig: Rx(alpha) Tx(a) | joint | Rz(theta) Tz(d); the joint sits between KDL segments.
      kdl.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                  KDL::Frame::DH_Craig1989(r.a, r.alpha, 0.0, 0.0)));
      kdl.addSegment(KDL::Segment(
          KDL::Joint(r.type == SE3JointType::revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ),
          KDL::Frame::DH_Craig1989(0.0, 0.0, r.d, r.theta)));
    }
    const auto q = random_q(rng, rows.size());
    EXPECT_LT(kdl_difference(kdl_fk(kdl, q), chain.forward(q)), kFkTol) << "trial " << trial;
  }
}

struct UrdfJoint {
  std::string type;
  double xyz[3], rpy[3], axis[3];
};

std::string make_urdf(const std::vector<UrdfJoint>& joints) {
  std::ostringstream u;
  u.precision(17);
  u << "<robot name=\"random\">\n<link name=\"link0\"/>\n";
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const UrdfJoint& j = joints[k];
    u << "<link name=\"link" << k + 1 << "\"/>\n<joint name=\"j" << k + 1 << "\" type=\"" << j.type
      << "\">\n<parent link=\"link" << k << "\"/><child link=\"link" << k + 1
      << "\"/>\n<origin xyz=\"" << j.xyz[0] << " " << j.xyz[1] << " " << j.xyz[2] << "\" rpy=\""
      << j.rpy[0] << " " << j.rpy[1] << " " << j.rpy[2] << "\"/>\n<axis xyz=\"" << j.axis[0] << " "
      << j.axis[1] << " " << j.axis[2] << "\"/>\n";
    if (j.type == "revolute" || j.type == "prismatic")
      u << "<limit lower=\"-4\" upper=\"4\" effort=\"1\" velocity=\"1\"/>\n";
    u << "</joint>\n";
  }
  u << "</robot>\n";
  return u.str();
}

TEST(SE3ForwardKinematics, URDFAgreesWithKDL) {
  Rng rng(303);
  const char* types[] = {"revolute", "continuous", "prismatic", "fixed"};
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<UrdfJoint> joints(8);
    KDL::Chain kdl;
    for (UrdfJoint& j : joints) {
      j.type = types[static_cast<int>(rng.uniform() * 4.0)];
      for (int i = 0; i < 3; ++i) {
        j.xyz[i] = rng.uniform() - 0.5;
        j.rpy[i] = (2.0 * rng.uniform() - 1.0) * pi;
        j.axis[i] = rng.normal();
      }
      const KDL::Frame origin(KDL::Rotation::RPY(j.rpy[0], j.rpy[1], j.rpy[2]),
                              KDL::Vector(j.xyz[0], j.xyz[1], j.xyz[2]));
      kdl.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None), origin));
      if (j.type == "fixed") continue;
      KDL::Vector axis(j.axis[0], j.axis[1], j.axis[2]);
      axis.Normalize();
      kdl.addSegment(KDL::Segment(
          KDL::Joint("j", KDL::Vector::Zero(), axis,
                     j.type == "prismatic" ? KDL::Joint::TransAxis : KDL::Joint::RotAxis),
          KDL::Frame::Identity()));
    }
    const SE3Chain chain = urdf_chain(make_urdf(joints), "link0", "link8");
    ASSERT_EQ(chain.joints.size(), kdl.getNrOfJoints());
    const auto q = random_q(rng, chain.joints.size());
    EXPECT_LT(kdl_difference(kdl_fk(kdl, q), chain.forward(q)), kFkTol) << "trial " << trial;
    // Limits are read for revolute and prismatic joints only.
    std::size_t k = 0;
    for (const UrdfJoint& j : joints) {
      if (j.type == "fixed") continue;
      EXPECT_EQ(chain.joints[k].upper, j.type == "continuous" ? INFINITY : 4.0);
      ++k;
    }
  }
}

// Lynch & Park, "Modern Robotics" (2017), Example 4.5: UR5 in product-of-exponentials form,
// W1 = 109 mm, W2 = 82 mm, L1 = 425 mm, L2 = 392 mm, H1 = 89 mm, H2 = 95 mm; at
// theta = (0, -pi/2, 0, 0, pi/2, 0) the book gives T = [[0 -1 0 0.095] [1 0 0 0.109]
// [0 0 1 0.988]].
TEST(SE3ForwardKinematics, UR5PublishedPoEExample) {
  const double W1 = 0.109, W2 = 0.082, L1 = 0.425, L2 = 0.392, H1 = 0.089, H2 = 0.095;
  auto screw = [](double wx, double wy, double wz, double vx, double vy, double vz) {
    return (Vector6d() << vx, vy, vz, wx, wy, wz).finished();  // book order (w, v) -> (rho, phi)
  };
  const std::vector<Vector6d> screws = {
      screw(0, 0, 1, 0, 0, 0),          screw(0, 1, 0, -H1, 0, 0),
      screw(0, 1, 0, -H1, 0, L1),       screw(0, 1, 0, -H1, 0, L1 + L2),
      screw(0, 0, -1, -W1, L1 + L2, 0), screw(0, 1, 0, H2 - H1, 0, L1 + L2)};
  Eigen::Matrix4d m;
  m << -1, 0, 0, L1 + L2, 0, 0, 1, W1 + W2, 0, 1, 0, H1 - H2, 0, 0, 0, 1;
  const SE3Chain chain = poe_chain(screws, SE3::from_matrix(m));
  Eigen::Matrix4d expected;
  expected << 0, -1, 0, 0.095, 1, 0, 0, 0.109, 0, 0, 1, 0.988, 0, 0, 0, 1;
  const std::vector<double> q = {0, -pi / 2, 0, 0, pi / 2, 0};
  // The book prints three decimals.
  EXPECT_LT((chain.forward(q).matrix() - expected).cwiseAbs().maxCoeff(), 5e-4);
  EXPECT_LT((chain.forward(std::vector<double>(6, 0.0)).matrix() - m).cwiseAbs().maxCoeff(), 1e-15);
}

// Universal Robots' published UR5 DH table (standard DH; "DH parameters for calculations of
// kinematics and dynamics", universal-robots.com): d1 = 0.089159, a2 = -0.425, a3 = -0.39225,
// d4 = 0.10915, d5 = 0.09465, d6 = 0.0823, alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). At q = 0 the
// arm is stretched along -x; the tool point is, by hand from the table,
// (a2 + a3, -(d4 + d6), d1 - d5) with tool z = -y_base.
TEST(SE3ForwardKinematics, UR5DHZeroPose) {
  const double a[] = {0, -0.425, -0.39225, 0, 0, 0};
  const double d[] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double alpha[] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
  std::vector<DHRow> rows;
  for (int k = 0; k < 6; ++k)
    rows.push_back({a[k], alpha[k], d[k], 0.0, SE3JointType::revolute, ""});
  const SE3 t = dh_chain(rows, DHConvention::standard).forward(std::vector<double>(6, 0.0));
  EXPECT_NEAR(t.translation().x(), -0.81725, 1e-15);
  EXPECT_NEAR(t.translation().y(), -0.19145, 1e-15);
  EXPECT_NEAR(t.translation().z(), -0.005491, 1e-15);
  EXPECT_LT((t.rotation().col(2) - Eigen::Vector3d(0, -1, 0)).cwiseAbs().maxCoeff(), 1e-15);
}

// Universal Robots' published standard DH tables ("DH parameters for calculations of kinematics
// and dynamics", universal-robots.com): UR5 as above; UR10 d1 = 0.1273, a2 = -0.612,
// a3 = -0.5723, d4 = 0.163941, d5 = 0.1157, d6 = 0.0922, the same alphas. Expected poses (rows of
// [R t], q in deg) from scripts/generate_ur_fk_reference.py (mpmath, 40 digits, its own DH
// product). By hand: at q = 0 the tool point is (a2 + a3, -(d4 + d6), d1 - d5); at
// (0, -90, 0, -90, 0, 0) the arm stands upright, z = d1 - a2 - a3 + d5 (UR5 1.001059, UR10 1.4273).
struct URPose {
  const char* arm;
  double q[6];
  double t[12];
};
constexpr URPose kURPoses[] = {
    {"UR5",
     {0, 0, 0, 0, 0, 0},
     {1.0, 0.0, 0.0, -0.81725, 0.0, 0.0, -1.0, -0.19145, 0.0, 1.0, 0.0, -0.005491}},
    {"UR5",
     {0, -90, 0, -90, 0, 0},
     {-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, -0.19145, 0.0, -1.0, 0.0, 1.001059}},
    {"UR5",
     {30, -60, 80, -110, -90, 15},
     {-0.25881904510252076, 0.96592582628906829, 0.0, -0.53063684328168216, 0.96592582628906829,
      0.25881904510252076, 0.0, -0.43239888807470776, 0.0, 0.0, -1.0, 0.24076239538889286}},
    {"UR5",
     {-45, -120, 100, 20, 70, -160},
     {0.39713126196710285, -0.144543958452599, -0.90630778703664996, -0.26214526635394426,
      0.85165073963914653, -0.30997551921944468, 0.42261826174069944, 0.067976208089064203,
      -0.34202014332566873, -0.93969262078590838, 0.0, 0.49672719782787999}},
    {"UR10",
     {0, 0, 0, 0, 0, 0},
     {1.0, 0.0, 0.0, -1.1843, 0.0, 0.0, -1.0, -0.256141, 0.0, 1.0, 0.0, 0.0116}},
    {"UR10",
     {0, -90, 0, -90, 0, 0},
     {-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0, -0.256141, 0.0, -1.0, 0.0, 1.4273}},
    {"UR10",
     {30, -60, 80, -110, -90, 15},
     {-0.25881904510252076, 0.96592582628906829, 0.0, -0.74896882581214434, 0.96592582628906829,
      0.25881904510252076, 0.0, -0.62172011415971234, 0.0, 0.0, -1.0, 0.36936941909079624}},
    {"UR10",
     {-45, -120, 100, 20, 70, -160},
     {0.39713126196710285, -0.144543958452599, -0.90630778703664996, -0.3633828845938379,
      0.85165073963914653, -0.30997551921944468, 0.42261826174069944, 0.086939124732543688,
      -0.34202014332566873, -0.93969262078590838, 0.0, 0.73734567514135667}},
};

TEST(SE3ForwardKinematics, UniversalRobotsPublishedDH) {
  for (const URPose& p : kURPoses) {
    const bool ur10 = std::string(p.arm) == "UR10";
    const double a[] = {0, ur10 ? -0.612 : -0.425, ur10 ? -0.5723 : -0.39225, 0, 0, 0};
    const double d[] = {
        ur10 ? 0.1273 : 0.089159, 0, 0, ur10 ? 0.163941 : 0.10915, ur10 ? 0.1157 : 0.09465,
        ur10 ? 0.0922 : 0.0823};
    const double alpha[] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
    std::vector<DHRow> rows;
    for (int k = 0; k < 6; ++k)
      rows.push_back({a[k], alpha[k], d[k], 0.0, SE3JointType::revolute, ""});
    std::vector<double> q(6);
    for (int k = 0; k < 6; ++k) q[static_cast<std::size_t>(k)] = p.q[k] * pi / 180.0;
    const Eigen::Matrix4d m = dh_chain(rows, DHConvention::standard).forward(q).matrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)  // double rounding through six products: ~1e-15
        EXPECT_NEAR(m(r, c), p.t[4 * r + c], 1e-13) << p.arm << " " << r << c;
  }
}

SE3 orientation_product(const SO3FactorList& factors, const std::vector<double>& errors) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  std::size_t k = 0;
  for (const SO3Factor& f : factors) {
    if (f.kind == SO3Factor::Kind::fixed)
      r = r * f.rotation;
    else
      r = r * so3_exp((f.nominal_angle + errors[k++]) * f.axis);
  }
  return {r, Eigen::Vector3d::Zero()};
}

TEST(SE3OrientationFactors, ProductIsTheChainRotation) {
  Rng rng(404);
  for (int trial = 0; trial < 20; ++trial) {
    const auto rows = random_dh(rng, 7);
    SE3Chain chain = dh_chain(rows, trial % 2 ? DHConvention::modified : DHConvention::standard);
    chain.base = se3_exp((Vector6d() << 1, 2, 3, 0.3, -0.2, 0.1).finished());
    chain.tool = se3_exp((Vector6d() << 0, 0, 0.1, 0.0, 0.5, 0.0).finished());
    const auto q = random_q(rng, rows.size());
    chain.set_q(q);
    for (auto& j : chain.joints)
      if (j.type == SE3JointType::revolute)
        j.angle_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(0.1));
    const SO3FactorList factors = orientation_factors(chain);
    std::vector<double> errors, perturbed = q;
    for (std::size_t k = 0; k < chain.joints.size(); ++k) {
      if (chain.joints[k].type != SE3JointType::revolute) continue;
      errors.push_back(0.3 * rng.normal());
      perturbed[k] += errors.back();
    }
    const SE3 expected = chain.forward(perturbed);
    EXPECT_LT((orientation_product(factors, errors).rotation() - expected.rotation())
                  .cwiseAbs()
                  .maxCoeff(),
              kFkTol);
    for (const SO3Factor& f : factors)
      if (f.kind == SO3Factor::Kind::joint) EXPECT_TRUE(f.error != nullptr);
  }
}

TEST(SE3OrientationFactors, RotatingLinkErrorRefused) {
  std::vector<DHRow> rows(2);
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  Matrix6d cov = Matrix6d::Zero();
  cov(0, 0) = 1e-6;  // translation only: fine
  chain.joints[0].link_error =
      std::make_shared<SE3LinkError>(SE3LinkError::normal(Vector6d::Zero(), cov));
  EXPECT_NO_THROW(orientation_factors(chain));
  cov(4, 4) = 1e-6;
  chain.joints[1].link_error =
      std::make_shared<SE3LinkError>(SE3LinkError::normal(Vector6d::Zero(), cov));
  try {
    orientation_factors(chain);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.field(), "joints[1].link_error");
  }
}

TEST(SE3Urdf, BadInputNamesTheElement) {
  const std::string good = make_urdf({{"revolute", {0, 0, 0.1}, {0, 0, 0}, {0, 0, 1}},
                                      {"revolute", {0, 0, 0.1}, {0, 0, 0}, {0, 1, 0}}});
  auto field_of = [](auto&& f) {
    try {
      f();
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of([&] { urdf_chain("<robot", "link0", "link2"); }), "urdf");
  EXPECT_EQ(field_of([&] { urdf_chain(good, "nope", "link2"); }), "base_link");
  EXPECT_EQ(field_of([&] { urdf_chain(good, "link0", "nope"); }), "tip_link");
  EXPECT_EQ(field_of([&] { urdf_chain(good, "link2", "link0"); }), "tip_link");
  std::string floating = good;
  floating.replace(floating.find("revolute"), 8, "floating");
  EXPECT_EQ(field_of([&] { urdf_chain(floating, "link0", "link2"); }), "urdf: joint 'j1'");
  std::string mimic = good;
  mimic.insert(mimic.rfind("</joint>"), "<mimic joint=\"j1\"/>");
  EXPECT_EQ(field_of([&] { urdf_chain(mimic, "link0", "link2"); }), "urdf: joint 'j2'");
}

TEST(SE3Chain, ValidateNamesTheField) {
  std::vector<DHRow> rows(2);
  rows[1].type = SE3JointType::prismatic;
  SE3Chain chain = dh_chain(rows, DHConvention::standard);
  auto field_of = [&](auto&& f) {
    try {
      f();
    } catch (const InvalidInput& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of([&] { chain.set_q(std::vector<double>{1.0}); }), "q");
  EXPECT_EQ(field_of([&] { chain.set_q(std::vector<double>{1.0, NAN}); }), "q[1]");
  SE3Chain bad = chain;
  bad.joints[1].angle_error = std::make_shared<WrappedNormal>(WrappedNormal::standard(0.1));
  EXPECT_EQ(field_of([&] { bad.validate(); }), "joints[1].joint_error");
  bad = chain;
  bad.joints[0].upper = 0.5;
  bad.joints[0].q = 1.0;
  EXPECT_EQ(field_of([&] { bad.validate(); }), "q[0]");
  const std::vector<Vector6d> screws = {(Vector6d() << 0, 0, 0, 0, 0, 2).finished()};
  EXPECT_EQ(field_of([&] { poe_chain(screws, SE3()); }), "poe.screws[0]");
}

}  // namespace
}  // namespace kinerr
