// Spatial configurations (app/spatial.hpp): the bad inputs of issue 14 item 9 give one
// ConfigError naming the field or URDF element; the UR5 example's SO(3) angle law and its
// queries agree with Monte Carlo.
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

// The UR5 (realistic and large errors) and Panda examples (published DH tables) at 1e5 samples:
// the exact SO(3) P(angle < delta) within 4 Monte Carlo standard errors (two or three queries, 4
// SE: family-wise rate below 2e-4), the SO(3) angle density against the histogram by chi^2 per
// degree of freedom (bins with >= 25 expected counts; 90 bins: chi^2/dof < 1.6 fails with
// probability < 1e-4 under the null), and the ball queries against a count on the kept samples.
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

class SpatialExample : public ::testing::TestWithParam<const char*> {};

TEST_P(SpatialExample, AgreesWithMonteCarlo) {
  SpatialRunConfig c =
      load_spatial_config(std::string(KINERR_SOURCE_DIR) + "/examples/" + GetParam() + ".yaml");
  c.monte_carlo.samples = 100000;
  c.monte_carlo.seed = 2024;
  c.gaussian_orders = {SE3GaussianOrder::first};
  // The SO(3) axis map costs seconds at L = 64: checked on one example.
  c.so3_axis_map = std::string(GetParam()) == "ur5-large";
  const SpatialRunResult r = execute_spatial_run(c);
  const bool so3 = c.so3_band_limit.has_value();
  int with_delta = 0;
  for (const auto& a : r.answers) {
    if (!a.query.delta || !so3) continue;
    ++with_delta;
    ASSERT_TRUE(a.so3_angle && a.monte_carlo_angle);
    EXPECT_NEAR(*a.so3_angle, a.monte_carlo_angle->probability,
                4 * a.monte_carlo_angle->standard_error);
  }
  if (so3) {
    EXPECT_GE(with_delta, 2);
    const double n = static_cast<double>(c.monte_carlo.samples), step = r.angle_max / c.angle_bins;
    double chi2 = 0;
    int dof = 0;
    for (std::size_t j = 0; j < c.angle_bins; ++j) {
      const double expected = r.angle_density_so3[j] * step * n;
      if (expected < 25) continue;
      const double observed = r.angle_density_mc[j] * step * n;
      chi2 += (observed - expected) * (observed - expected) / expected;
      ++dof;
    }
    ASSERT_GT(dof, 30);
    EXPECT_LT(chi2 / dof, 1.6) << "chi2/dof " << chi2 / dof;
  }
  if (c.so3_axis_map) {
    // The rotation axis on the equal-area map, the same way (cells of >= 25 expected counts).
    const double n = static_cast<double>(c.monte_carlo.samples);
    double chi2 = 0;
    int dof = 0;
    const double cells = static_cast<double>(r.axis_density_so3.size());
    ASSERT_EQ(r.axis_density_mc.size(), r.axis_density_so3.size());
    for (std::size_t j = 0; j < r.axis_density_so3.size(); ++j) {
      const double expected = r.axis_density_so3[j] / cells * n;
      if (expected < 25) continue;
      const double observed = r.axis_density_mc[j] / cells * n;
      chi2 += (observed - expected) * (observed - expected) / expected;
      ++dof;
    }
    ASSERT_GT(dof, 30);
    EXPECT_LT(chi2 / dof, 1.6) << "axis chi2/dof " << chi2 / dof;
  }
  // Position queries: an independent count on the first 20000 samples (a subset of the same
  // stream; the difference has SE sqrt(p(1-p)(1/m - 1/n))).
  const Eigen::Vector3d x0 = r.summary.nominal.translation();
  for (const auto& a : r.answers) {
    if (a.query.delta) continue;
    double inside = 0;
    for (const auto& p : r.position_samples) inside += (p - x0).norm() < a.query.eps;
    const double n = static_cast<double>(c.monte_carlo.samples);
    const double m = static_cast<double>(r.position_samples.size()), p = a.monte_carlo.probability;
    EXPECT_NEAR(inside / m, p, 4.5 * std::sqrt(p * (1 - p) * (1 / m - 1 / n)) + 1e-12);
  }
  // Radii: the kept samples' share within r_p is p, up to their own binomial noise and that of
  // r_p (SE sqrt(p(1-p)/n) in probability): 4.5 SE of the sum, conservatively.
  ASSERT_EQ(r.position.radii.size(), c.position_density.radii.size());
  for (const auto& x : r.position.radii) {
    double inside = 0;
    for (const auto& p : r.position_samples) inside += (p - x0).norm() < x.radius;
    const double m = static_cast<double>(r.position_samples.size()), p = x.probability;
    const double n = static_cast<double>(c.monte_carlo.samples);
    EXPECT_NEAR(inside / m, p, 4.5 * (std::sqrt(p * (1 - p) / m) + std::sqrt(p * (1 - p) / n)));
    EXPECT_GT(x.standard_error, 0.0);
  }
  // The grid and each projection hold the same mass, 1 - mass_outside.
  const auto& g = r.position.grid;
  double mass = 0;
  for (double v : r.position.density) mass += v * g.cell_volume();
  EXPECT_NEAR(mass + r.position.mass_outside, 1.0, 1e-9);
  EXPECT_LT(r.position.mass_outside, 0.01);
  for (const auto& pr : r.position.projections) {
    double m2 = 0;
    for (double v : pr.density) m2 += v * g.step[pr.axes[0]] * g.step[pr.axes[1]];
    EXPECT_NEAR(m2, mass, 1e-9);
  }
  EXPECT_EQ(r.position.regions.size(), c.position_density.regions.size());
}

INSTANTIATE_TEST_SUITE_P(Examples, SpatialExample,
                         ::testing::Values("ur5", "ur5-large", "panda", "panda-realistic",
                                           "arm7-urdf", "arm7-realistic"));

}  // namespace
}  // namespace kinerr
