// `kinerr sweep` (app/sweep.hpp): pose sets from the configuration, per-pose answers against an
// independent Monte Carlo run, shards that merge bit-identically, and shards that are never
// taken as finished when they are half-written, corrupted or stale.
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "kinerr/app/sweep.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/se2/factorize.hpp"
#include "kinerr/se2/queries.hpp"
#include "kinerr/se2/spectrum.hpp"

namespace kinerr {
namespace {

// The arm and resolution of examples/sweep-3r-workspace.yaml, with a sweep section appended.
std::string config_text(const std::string& sweep) {
  return R"(name: t
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
fourier:
  band_limit: 30
  p_grid: {rule: gauss_legendre, p_max: 120, panels: 80, order: 10}
methods: {fourier: true}
grids: {orientation: {count: 8}}
queries: {eps: [0.25, 0.5], radii: [0.5, 0.99], hdr: []}
)" + sweep;
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(SweepConfig, GridIsInCOrderWithTheLastJointFastest) {
  const auto c = parse_sweep_config(
      config_text("sweep: {grid: [[10, 10, 1], [0, 90, 3], [-30, 30, 2]]}\n"), "t");
  ASSERT_EQ(c.sweep.poses.size(), 6u);
  EXPECT_EQ(c.sweep.kind, "grid");
  EXPECT_DOUBLE_EQ(c.sweep.poses[0][0], 10 * kDeg);
  EXPECT_DOUBLE_EQ(c.sweep.poses[1][1], 0.0);
  EXPECT_DOUBLE_EQ(c.sweep.poses[1][2], 30 * kDeg);
  EXPECT_DOUBLE_EQ(c.sweep.poses[2][1], 45 * kDeg);
  EXPECT_DOUBLE_EQ(c.sweep.poses[5][1], 90 * kDeg);
  EXPECT_EQ(*c.sweep.picture_eps, 0.25);  // default: the first eps
  EXPECT_FALSE(c.sweep.fixed_target);
}

TEST(SweepConfig, ListAndErrorsNameTheField) {
  const auto c = parse_sweep_config(
      config_text("sweep: {list: [[0, 10, 20], [1, 2, 3]], picture: {radius: 0.99}}\n"), "t");
  ASSERT_EQ(c.sweep.poses.size(), 2u);
  EXPECT_DOUBLE_EQ(c.sweep.poses[1][2], 3 * kDeg);
  EXPECT_EQ(*c.sweep.picture_radius, 0.99);
  auto fails_with = [](const std::string& sweep, const std::string& field) {
    try {
      parse_sweep_config(config_text(sweep), "t");
      ADD_FAILURE() << "accepted: " << sweep;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  fails_with("sweep: {list: [[0, 10]]}\n", "sweep.list[0]");
  fails_with("sweep: {grid: [[0, 1, 2], [0, 1, 2]]}\n", "sweep.grid");
  fails_with("sweep: {grid: [[0, 1, 2], [0, 1, 0], [0, 0, 1]]}\n", "sweep.grid[1]");
  fails_with("sweep: {grid: [[0, 1, 1], [0, 1, 2], [0, 0, 1]]}\n", "sweep.grid[0]");
  fails_with("sweep: {list: [[0, 0, 0]], grid: [[0, 0, 1], [0, 0, 1], [0, 0, 1]]}\n", "sweep");
  fails_with("sweep: {list: [[0, 0, 0]], step: 2}\n", "sweep.step");
  fails_with("sweep: {list: [[0, 0, 0]], picture: {eps: 0.3}}\n", "sweep.picture.eps");
  EXPECT_THROW(parse_sweep_config(config_text(""), "t"), ConfigError);  // no sweep section
}

TEST(SweepShards, RangesTileThePosesInOrder) {
  for (std::size_t poses : {1u, 7u, 100u, 121u})
    for (std::size_t n : {1u, 2u, 3u, 8u, 13u}) {
      std::size_t next = 0;
      for (std::size_t i = 1; i <= n; ++i) {
        const ShardRange r = shard_range(poses, i, n);
        EXPECT_EQ(r.first, next);
        EXPECT_LE(r.last - r.first, poses / n + 1);
        next = r.last;
      }
      EXPECT_EQ(next, poses);
    }
  EXPECT_EQ(parse_shard("3/8"), (std::pair<std::size_t, std::size_t>{3, 8}));
  for (const char* bad : {"0/8", "9/8", "-1/8", "3", "3/8x", "a/b"})
    EXPECT_THROW(shard_range(10, parse_shard(bad).first, parse_shard(bad).second), InvalidInput)
        << bad;
}

// Every pose's disc probabilities, joint (disc x orientation window) probabilities and radii
// against Monte Carlo at that pose (independent draws from the pose's own base-frame factor
// list), in the base frame (the only one a sweep computes). z = (Fourier - MC) / SE with binomial
// standard errors; the family-wise limit is Bonferroni over all comparisons of a frame at two-sided
// level 1e-3.
class SweepMonteCarlo : public ::testing::TestWithParam<const char*> {};

TEST_P(SweepMonteCarlo, PerPoseAnswersAgree) {
  std::string text =
      config_text("sweep: {list: [[0, 0, 0], [0, 90, -45], [30, 150, 150], [0, -120, 60]]}\n");
  text.replace(text.find("hdr: []"), 7, "hdr: [], delta: [20]");
  text.replace(text.find("fourier:\n"), 9, std::string("fourier:\n  frame: ") + GetParam() + "\n");
  const auto config = parse_sweep_config(text, "t");
  ASSERT_STREQ(to_string(config.run.fourier_spec.frame), GetParam());
  const auto table = run_sweep(config, shard_range(config.sweep.poses.size(), 1, 1));
  ASSERT_EQ(table.rows, 4u);
  MonteCarloOptions mc;
  mc.samples = 400'000;
  const std::size_t comparisons = table.rows * 6;  // 2 eps, 2 joint, 2 radii per pose
  const double limit = boost::math::quantile(
      boost::math::complement(boost::math::normal(), 1e-3 / (2.0 * comparisons)));
  for (std::size_t r = 0; r < table.rows; ++r) {
    const SE2Chain chain = chain_at_pose(config.run.chain, config.sweep.poses[r]);
    QuerySpec spec = *config.run.queries;
    spec.target = chain.nominal_end_pose();
    SE2SpectrumPlan plan(config.run.fourier_spec.band_limit, config.run.fourier_spec.quadrature);
    const QueryAnswers answers = answer_queries(plan, base_frame_model(chain), spec);
    // The table holds exactly these answers.
    EXPECT_EQ(table.at(r, table.column("p_eps_0.25")), answers.disc[0].probability);
    EXPECT_EQ(table.at(r, table.column("p_eps_0.5_delta_20")), answers.joint[1].probability);
    EXPECT_EQ(table.at(r, table.column("radius_0.99")), answers.radii[1].radius);
    EXPECT_NEAR(table.at(r, table.column("x0")), spec.target.x(), 1e-15);
    EXPECT_EQ(table.at(r, table.column("warnings")), 0.0);
    mc.seed = 100 + r;
    const QueryMonteCarlo m = monte_carlo_queries(factorize(chain), spec, answers, mc);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_LT(std::abs(answers.disc[i].probability - m.disc[i].value),
                limit * m.disc[i].standard_error)
          << "pose " << r << " eps " << spec.eps[i];
      EXPECT_LT(std::abs(answers.joint[i].probability - m.joint[i].value),
                limit * m.joint[i].standard_error)
          << "pose " << r << " joint " << i;
      // P(|x - x0| < Fourier radius for probability q) must be q.
      EXPECT_LT(std::abs(spec.radius_probabilities[i] - m.radii[i].value),
                limit * m.radii[i].standard_error)
          << "pose " << r << " radius " << spec.radius_probabilities[i];
    }
  }
}
INSTANTIATE_TEST_SUITE_P(Frames, SweepMonteCarlo, ::testing::Values("base"));

TEST(SweepThreads, PosesDoNotDependOnTheThreadCount) {
  // Poses run in parallel on one shared plan: every number must be the same bit for bit on 1, 2
  // and 3 threads (3 does not divide the 5 poses evenly), HDR areas included.
  const std::string sweep =
      "sweep: {list: [[0, 0, 0], [0, 90, -45], [30, 150, 150], [0, -120, 60], [10, 20, 30]]}\n";
  std::string text = config_text(sweep);
  text.replace(text.find("hdr: []"), 7, "hdr: [0.9], hdr_grid: 32");
  std::vector<SweepTable> tables;
  for (int threads : {1, 2, 3}) {
    const auto config =
        parse_sweep_config("threads: " + std::to_string(threads) + "\n" + text, "t");
    ASSERT_EQ(config.run.threads, threads);
    tables.push_back(run_sweep(config, shard_range(config.sweep.poses.size(), 1, 1)));
  }
  for (std::size_t i = 1; i < tables.size(); ++i) {
    ASSERT_EQ(tables[i].values.size(), tables[0].values.size());
    EXPECT_EQ(std::memcmp(tables[i].values.data(), tables[0].values.data(),
                          tables[0].values.size() * sizeof(double)),
              0)
        << "threads " << i + 1;
  }
}

TEST(SweepConfig, ToolFrameIsRefused) {
  std::string text = config_text("sweep: {list: [[0, 0, 0]]}\n");
  text.replace(text.find("fourier:\n"), 9, "fourier:\n  frame: tool\n");
  try {
    parse_sweep_config(text, "t");
    ADD_FAILURE() << "accepted frame: tool";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "fourier.frame");
  }
}

class SweepFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir =
        std::filesystem::temp_directory_path() /
        ("kinerr-test-sweep-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
  SweepConfig config = parse_sweep_config(
      config_text("sweep: {grid: [[0, 0, 1], [-150, 150, 3], [-120, 120, 3]]}\n"), "t");
};

TEST_F(SweepFiles, ShardsMergeBitIdenticalToOneProcess) {
  const std::size_t poses = config.sweep.poses.size();
  const SweepTable whole = run_sweep(config, shard_range(poses, 1, 1));
  write_sweep_outputs(config, whole, dir / "one");
  std::vector<SweepTable> parts;
  for (std::size_t i = 1; i <= 4; ++i) {  // 9 poses in 4 shards: sizes 2, 2, 2, 3
    const ShardRange range = shard_range(poses, i, 4);
    write_shard(shard_path(dir, config, range), config, range, run_sweep(config, range));
    auto part = read_finished_shard(shard_path(dir, config, range), config, range);
    ASSERT_TRUE(part) << i;
    parts.push_back(*part);
  }
  const SweepTable merged = merge_tables(parts, poses);
  ASSERT_EQ(merged.values.size(), whole.values.size());
  EXPECT_EQ(
      std::memcmp(merged.values.data(), whole.values.data(), whole.values.size() * sizeof(double)),
      0);
  write_sweep_outputs(config, merged, dir / "merged");
  for (const char* file : {"t-sweep.csv", "t-sweep.npy", "t-sweep.json", "t-sweep.png"})
    EXPECT_EQ(read_bytes(dir / "one" / file), read_bytes(dir / "merged" / file)) << file;
  EXPECT_THROW(merge_tables({parts[0], parts[2]}, poses), InvalidInput);            // a gap
  EXPECT_THROW(merge_tables({parts[0], parts[1], parts[2]}, poses), InvalidInput);  // short
}

TEST_F(SweepFiles, HalfWrittenCorruptOrStaleShardsAreNotFinished) {
  const ShardRange range = shard_range(config.sweep.poses.size(), 2, 3);
  const auto path = shard_path(dir, config, range);
  EXPECT_FALSE(read_finished_shard(path, config, range));  // missing
  write_shard(path, config, range, run_sweep(config, range));
  ASSERT_TRUE(read_finished_shard(path, config, range));
  const std::string good = read_bytes(path);
  auto put = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  };
  // A file cut anywhere (what a killed writer without atomic rename would leave) is unfinished.
  for (std::size_t cut : {std::size_t{0}, good.size() / 3, good.size() / 2, good.size() - 1}) {
    put(good.substr(0, cut));
    EXPECT_FALSE(read_finished_shard(path, config, range)) << "cut at " << cut;
  }
  std::string flipped = good;  // one digit changed in the data
  flipped[good.find('\n', good.find('\n') + 1) + 3] ^= 1;
  put(flipped);
  EXPECT_FALSE(read_finished_shard(path, config, range));
  put(good);
  EXPECT_FALSE(read_finished_shard(path, config,
                                   shard_range(config.sweep.poses.size(), 1, 3)));  // other range
  SweepConfig edited = config;
  edited.text_hash ^= 1;  // written for another configuration text
  EXPECT_FALSE(read_finished_shard(path, edited, range));
  EXPECT_TRUE(read_finished_shard(path, config, range));
}

TEST_F(SweepFiles, CsvPosesAndAFixedTarget) {
  std::ofstream(dir / "poses.csv") << "# nominal angles\nq1,q2,q3\n0,0,0\n10,20,30\n";
  std::string text = config_text("sweep: {csv: poses.csv}\n");
  text.replace(text.find("hdr: []"), 7, "hdr: [], target: {x: 1.5, y: 0.5}");
  std::ofstream(dir / "c.yaml") << text;
  const SweepConfig c = load_sweep_config(dir / "c.yaml");
  ASSERT_EQ(c.sweep.poses.size(), 2u);
  EXPECT_EQ(c.sweep.kind, "csv");
  EXPECT_DOUBLE_EQ(c.sweep.poses[1][2], 30 * kDeg);
  EXPECT_TRUE(c.sweep.fixed_target);
  const SweepTable t = run_sweep(c, shard_range(2, 1, 1));
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_EQ(t.at(r, t.column("x0")), 1.5);
    EXPECT_EQ(t.at(r, t.column("y0")), 0.5);
  }
  // At the straight pose the target is 1.5 from the nominal tool point (3, 0): P(eps 0.25) is
  // smaller than about the tool point.
  QuerySpec spec = *c.run.queries;
  spec.target = chain_at_pose(c.run.chain, c.sweep.poses[0]).nominal_end_pose();
  SE2SpectrumPlan plan(c.run.fourier_spec.band_limit, c.run.fourier_spec.quadrature);
  const QueryAnswers own =
      answer_queries(plan, base_frame_model(chain_at_pose(c.run.chain, c.sweep.poses[0])), spec);
  EXPECT_LT(t.at(0, t.column("p_eps_0.25")), own.disc[0].probability);
}

}  // namespace
}  // namespace kinerr
