// Spatial configurations (app/spatial.hpp): the bad inputs of issue 14 item 9 give one
// ConfigError naming the field or URDF element; the axis map draws its cells. The examples'
// checks against Monte Carlo are in test_spatial_examples.cpp.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "kinerr/app/plot.hpp"
#include "kinerr/app/plot_spatial.hpp"
#include "kinerr/app/spatial.hpp"
#include "kinerr/core/errors.hpp"

namespace kinerr {
namespace {

const std::string kHead =
    "units: {length: m, angle: deg}\nmethods: {monte_carlo: {samples: 1000}}\n";

std::string error_of(const std::string& yaml, const std::string& source = "t.yaml") {
  try {
    parse_spatial_config(yaml, source);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_error(const std::string& yaml, const std::string& field, const std::string& words) {
  const std::string message = error_of(yaml);
  EXPECT_NE(message.find(field), std::string::npos) << message;
  EXPECT_NE(message.find(words), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(SpatialConfig, DhRowMissingKey) {
  expect_error(kHead + "chain: {dh: [{a: 0, alpha: 0, d: 0}]}\n", "chain.dh[0]",
               "missing required key 'theta'");
}

TEST(SpatialConfig, QOfWrongLength) {
  expect_error(kHead + "chain: {dh: [{a: 1, alpha: 0, d: 0, theta: 0}], q: [1, 2]}\n", "chain.q",
               "has 2 values, the chain has 1 joints");
}

TEST(SpatialConfig, NonFiniteValue) {
  expect_error(kHead + "chain: {dh: [{a: .nan, alpha: 0, d: 0, theta: 0}]}\n", "chain.dh[0].a",
               "finite");
  expect_error(kHead + "chain: {dh: [{a: 1, alpha: 0, d: .inf, theta: 0}]}\n", "chain.dh[0].d",
               "finite");
}

TEST(SpatialConfig, PrismaticWithAngleError) {
  expect_error(
      kHead +
          "chain: {dh: [{a: 0, alpha: 0, d: 0, theta: 0, type: prismatic, joint_error: {family: "
          "wrapped_normal, stddev: 1}}]}\n",
      "chain.dh[0].joint_error", "prismatic joint's error is a length");
}

TEST(SpatialConfig, UnknownKeyAndTwoForms) {
  expect_error(kHead + "chain: {dh: [{a: 1, alpha: 0, d: 0, theta: 0, offset: 1}]}\n",
               "chain.dh[0].offset", "unknown key");
  expect_error(kHead + "chain: {dh: [{a: 1, alpha: 0, d: 0, theta: 0}], urdf: x.urdf}\n", "chain",
               "exactly one of");
}

TEST(SpatialConfig, BadPositionDensity) {
  const std::string chain = "chain: {dh: [{a: 1, alpha: 0, d: 0, theta: 0}]}\n";
  expect_error(kHead + chain + "position_density: {cells: [10, 10]}\n", "position_density.cells",
               "list of 3");
  expect_error(kHead + chain + "position_density: {cells: [200, 200, 200]}\n",
               "position_density.cells", "2^20");
  expect_error(kHead + chain + "position_density: {half_width: [1, 0, 1]}\n",
               "position_density.half_width", "> 0");
  expect_error(kHead + chain + "position_density: {radii: [0.5, 1.2]}\n",
               "position_density.radii[1]", "(0, 1)");
  expect_error(kHead + chain + "position_density: {regions: [0]}\n", "position_density.regions[0]",
               "(0, 1)");
  const SpatialRunConfig c = parse_spatial_config(
      kHead + chain + "position_density: {cells: [4, 5, 6], half_width: [1, 2, 3], radii: [0.3]}\n",
      "t.yaml");
  EXPECT_EQ(c.position_density.cells[1], 5u);
  EXPECT_EQ((*c.position_density.half_width)[2], 3.0);
  EXPECT_EQ(c.position_density.radii, std::vector<double>{0.3});
}

TEST(SpatialConfig, ParsesDhWithUnitsAndFamilies) {
  const auto c =
      parse_spatial_config(kHead +
                               "chain:\n  convention: modified\n  q: [90, 0.1]\n  dh:\n"
                               "    - {a: 0, alpha: 0, d: 0.3, theta: 0, joint_error: {family: "
                               "wrapped_normal, stddev: 1, offset: 0.5}}\n"
                               "    - {a: 0.2, alpha: 90, d: 0, theta: 0, type: prismatic, "
                               "joint_error: {family: normal, stddev: 0.001}}\n",
                           "t.yaml");
  ASSERT_EQ(c.chain.joints.size(), 2u);
  EXPECT_DOUBLE_EQ(c.chain.joints[0].q, std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(c.chain.joints[1].q, 0.1);  // prismatic: length unit, not scaled
  EXPECT_TRUE(c.chain.joints[0].angle_error);
  EXPECT_TRUE(c.chain.joints[1].length_error);
  EXPECT_EQ(c.description, "dh modified");
}

class SpatialUrdf : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() / ("kinerr-spatial-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "arm.urdf") << R"(<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="f" type="floating"><parent link="a"/><child link="d"/></joint>
</robot>)";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string config(const std::string& chain) const {
    return kHead + "chain: {urdf: arm.urdf, " + chain + "}\n";
  }
  std::string error(const std::string& chain) const {
    return error_of(config(chain), (dir_ / "t.yaml").string());
  }
  std::filesystem::path dir_;
};

TEST_F(SpatialUrdf, ParsesJointsByName) {
  const auto c =
      parse_spatial_config(config("base_link: a, tip_link: c, q: {j2: 30}, joint_errors: {j1: "
                                  "{family: von_mises, stddev: 2}}"),
                           (dir_ / "t.yaml").string());
  ASSERT_EQ(c.chain.joints.size(), 2u);
  EXPECT_TRUE(c.chain.joints[0].angle_error);
  EXPECT_DOUBLE_EQ(c.chain.joints[1].q, std::numbers::pi / 6);
}

TEST_F(SpatialUrdf, UnknownJointName) {
  const std::string m =
      error("base_link: a, tip_link: c, joint_errors: {j9: {family: von_mises, stddev: 2}}");
  EXPECT_NE(m.find("chain.joint_errors.j9"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown joint 'j9'"), std::string::npos) << m;
}

TEST_F(SpatialUrdf, TipNotBelowBase) {
  const std::string m = error("base_link: c, tip_link: a");
  EXPECT_NE(m.find("chain"), std::string::npos) << m;
  EXPECT_NE(m.find("tip_link"), std::string::npos) << m;
}

TEST_F(SpatialUrdf, FloatingJointRefused) {
  const std::string m = error("base_link: a, tip_link: d");
  EXPECT_NE(m.find("'f'"), std::string::npos) << m;
  EXPECT_NE(m.find("not supported"), std::string::npos) << m;
}

// The axis map draws cell (iz, ilongitude) as a block of about (520 / 36) x (260 / 18) pixels in
// density_colour() of its value: one raised cell among ones shows as such a block, the others as
// the rest of the two panels.
TEST(SpatialPlot, AxisMapDrawsEachCellInItsColour) {
  const int nl = 36, nz = 18;
  std::vector<double> values(nl * nz, 1.0);
  values[0] = 3.0;  // iz = 0 (z near -1, bottom), longitude near -180 deg (left)
  const auto dir =
      std::filesystem::temp_directory_path() / ("kinerr-axis-" + std::to_string(::getpid()));
  const auto path = dir / "axis.png";
  write_axis_map_figure(path, "t", {{&values, "a"}, {&values, "b"}}, nl, nz);
  const PngImage png = read_png(path);
  // Cairo rounds colour channels to 8 bits its own way: within one level.
  auto near = [](std::uint32_t p, double v) {
    const Colour c = density_colour(v, 0.0, 3.0);
    const double want[3] = {c.r, c.g, c.b};
    for (int k = 0; k < 3; ++k) {
      const double got = static_cast<double>((p >> (16 - 8 * k)) & 0xFFu);
      if (std::abs(got - want[k] * 255.0) > 1.0) return false;
    }
    return true;
  };
  long high = 0, one = 0;
  for (std::uint32_t p : png.pixels) {
    high += near(p, 3.0);
    one += near(p, 1.0);
  }
  const double cell = (520.0 / nl) * (260.0 / nz);  // ~209 pixels
  // Two panels; the colour bar also shows both colours in a few rows each.
  EXPECT_NEAR(static_cast<double>(high), 2 * cell, 0.35 * cell);
  EXPECT_NEAR(static_cast<double>(one), 2 * (nl * nz - 1) * cell, 0.05 * 2 * nl * nz * cell);
  EXPECT_THROW(write_axis_map_figure(path, "t", {{&values, "a"}}, nl, nz + 1), InvalidInput);
  EXPECT_THROW(write_axis_map_figure(path, "t", {}, nl, nz), InvalidInput);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace kinerr
