// Files: NPY encoding checked byte by byte against the format specification (NPY 1.0), a round
// trip, numpy reading what we write, the JSON sidecar, and the atomic writer's failure modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "kinerr/app/io.hpp"
#include "kinerr/core/errors.hpp"
#include "kinerr/core/grid.hpp"
#include "scratch_directory.hpp"

namespace fs = std::filesystem;
using kinerr::decode_npy;
using kinerr::encode_npy;

namespace {

/// A fresh, empty directory per test (dir_), removed afterwards.
class IoTest : public kinerr::testing::ScratchDirectoryTest {
 protected:
  static std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream contents;
    contents << in.rdbuf();
    return contents.str();
  }
  /// Names of all entries below dir_, relative to it.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
      names.push_back(fs::relative(entry.path(), dir_).string());
    std::sort(names.begin(), names.end());
    return names;
  }
};

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

/// The spec's header for a float64 C-order array, before padding.
std::string spec_header(const std::string& shape_tuple) {
  return "{'descr': '<f8', 'fortran_order': False, 'shape': " + shape_tuple + ", }";
}

/// Checks the preamble and header of an NPY 1.0 file by the specification: magic "\x93NUMPY",
/// version 1.0, little-endian uint16 header length, dictionary text, spaces, '\n', and the total
/// preamble + header a multiple of 64 bytes. Returns the data offset.
std::size_t check_npy_header(const std::string& bytes, const std::string& shape_tuple) {
  EXPECT_GE(bytes.size(), 10u);
  EXPECT_EQ(static_cast<unsigned char>(bytes[0]), 0x93);
  EXPECT_EQ(bytes.substr(1, 5), "NUMPY");
  EXPECT_EQ(bytes[6], '\x01');  // major version
  EXPECT_EQ(bytes[7], '\x00');  // minor version
  const std::size_t header_length =
      static_cast<unsigned char>(bytes[8]) + 256u * static_cast<unsigned char>(bytes[9]);
  const std::size_t offset = 10 + header_length;
  EXPECT_EQ(offset % 64, 0u) << "data must start on a 64-byte boundary";
  const std::string header = bytes.substr(10, header_length);
  const std::string dict = spec_header(shape_tuple);
  EXPECT_EQ(header.substr(0, dict.size()), dict);
  for (std::size_t i = dict.size(); i + 1 < header.size(); ++i)
    EXPECT_EQ(header[i], ' ') << "padding byte " << i;
  EXPECT_EQ(header.back(), '\n');
  // Padding is minimal: fewer than 64 spaces.
  EXPECT_LT(header.size() - dict.size() - 1, 64u);
  return offset;
}

TEST(Npy, HeaderLayoutFollowsTheSpecification2D) {
  const std::vector<std::size_t> shape{2, 3};
  const std::vector<double> values{1.0, -2.0, 0.5, 0.0, 3.25, -0.125};
  const std::string bytes = encode_npy(shape, values);
  const std::size_t offset = check_npy_header(bytes, "(2, 3)");
  ASSERT_EQ(bytes.size(), offset + 8 * values.size());
  // 1.0 is 0x3FF0000000000000: little-endian bytes 00 .. 00 F0 3F.
  const std::string one = bytes.substr(offset, 8);
  for (int b = 0; b < 6; ++b) EXPECT_EQ(one[b], '\0');
  EXPECT_EQ(static_cast<unsigned char>(one[6]), 0xF0);
  EXPECT_EQ(static_cast<unsigned char>(one[7]), 0x3F);
  // -2.0 is 0xC000000000000000.
  EXPECT_EQ(static_cast<unsigned char>(bytes[offset + 15]), 0xC0);
}

TEST(Npy, OneDimensionalShapeIsAOneElementTuple) {
  const std::vector<std::size_t> shape{5};
  const std::vector<double> values{1, 2, 3, 4, 5};
  const std::string bytes = encode_npy(shape, values);
  check_npy_header(bytes, "(5,)");
}

TEST(Npy, ScalarAndThreeDimensionalShapes) {
  const std::vector<std::size_t> none;
  const std::vector<double> scalar{42.0};
  check_npy_header(encode_npy(none, scalar), "()");
  const std::vector<std::size_t> cube{2, 1, 3};
  const std::vector<double> six(6, 1.5);
  check_npy_header(encode_npy(cube, six), "(2, 1, 3)");
}

TEST(Npy, RoundTripIsBitExact) {
  const std::vector<std::size_t> shape{3, 4};
  std::vector<double> values{0.0,
                             -0.0,
                             1.0 / 3.0,
                             -1e-310,
                             1e308,
                             5e-324,
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(),
                             2.5,
                             -7.0,
                             1e-5};
  std::vector<std::size_t> decoded_shape;
  const std::vector<double> decoded = decode_npy(encode_npy(shape, values), decoded_shape);
  EXPECT_EQ(decoded_shape, shape);
  ASSERT_EQ(decoded.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_EQ(bits(decoded[i]), bits(values[i])) << i;
}

TEST(Npy, EncodeRejectsAShapeThatDoesNotMatch) {
  const std::vector<std::size_t> shape{2, 2};
  const std::vector<double> values{1, 2, 3};
  EXPECT_THROW(encode_npy(shape, values), kinerr::InvalidInput);
}

TEST(Npy, DecodeRejectsOtherArrays) {
  const std::vector<std::size_t> shape{2};
  const std::vector<double> values{1, 2};
  const std::string good = encode_npy(shape, values);
  std::vector<std::size_t> out;

  std::string bad_magic = good;
  bad_magic[1] = 'X';
  EXPECT_THROW(decode_npy(bad_magic, out), kinerr::InvalidInput);

  std::string big_endian = good;
  big_endian.replace(big_endian.find("<f8"), 3, ">f8");
  EXPECT_THROW(decode_npy(big_endian, out), kinerr::InvalidInput);

  std::string fortran = good;
  fortran.replace(fortran.find("False"), 5, "True ");
  EXPECT_THROW(decode_npy(fortran, out), kinerr::InvalidInput);

  EXPECT_THROW(decode_npy(good.substr(0, good.size() - 1), out), kinerr::InvalidInput);
  EXPECT_THROW(decode_npy(good + "x", out), kinerr::InvalidInput);
  EXPECT_THROW(decode_npy("", out), kinerr::InvalidInput);
}

kinerr::GridDensity small_density() {
  kinerr::GridDensity d = kinerr::make_cartesian_grid(-1.0, 1.0, 4, "m");
  d.axes[1].count = 3;  // a non-square grid, so that a transposed reader would be caught
  d.axes[1].step = 2.0 / 3.0;
  d.axes[1].start = -1.0 + d.axes[1].step / 2;
  d.allocate();
  // values[i, j] = 10 i + j + 1/3, distinct and not exactly representable in short decimals.
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 3; ++j) d.values[i * 3 + j] = 10.0 * i + j + 1.0 / 3.0;
  d.method = "exact";
  d.sampling = "point values";
  d.parameters = {{"seed", 7}, {"nested", {{"a", 1}}}};
  return d;
}

TEST(Sidecar, DescribesTheArray) {
  const kinerr::GridDensity d = small_density();
  const nlohmann::json j = kinerr::density_sidecar(d);
  EXPECT_EQ(j["kind"], "cartesian_xy");
  ASSERT_EQ(j["axes"].size(), 2u);
  EXPECT_EQ(j["axes"][0]["name"], "x");
  EXPECT_EQ(j["axes"][0]["unit"], "m");
  EXPECT_EQ(j["axes"][0]["count"], 4);
  EXPECT_DOUBLE_EQ(j["axes"][0]["start"].get<double>(), -0.75);
  EXPECT_DOUBLE_EQ(j["axes"][0]["step"].get<double>(), 0.5);
  EXPECT_EQ(j["axes"][1]["count"], 3);
  EXPECT_EQ(j["normalisation"], d.normalisation());
  EXPECT_EQ(j["sampling"], "point values");
  EXPECT_EQ(j["method"], "exact");
  EXPECT_EQ(j["parameters"]["seed"], 7);
  EXPECT_EQ(j["shape"], nlohmann::json::array({4, 3}));
  EXPECT_EQ(j["dtype"], "float64");
  EXPECT_EQ(j["order"], "C");
  EXPECT_EQ(j["index"], "values[i_x, i_y]");
}

TEST(Sidecar, ExtraIsMergedIn) {
  const kinerr::GridDensity d = small_density();
  const nlohmann::json extra{
      {"chain", {{"links", 3}}}, {"parameters", {{"nested", {{"b", 2}}}}}, {"method", "fourier"}};
  const nlohmann::json j = kinerr::density_sidecar(d, extra);
  EXPECT_EQ(j["chain"]["links"], 3);
  EXPECT_EQ(j["method"], "fourier");             // a top-level value is replaced
  EXPECT_EQ(j["parameters"]["seed"], 7);         // objects are merged ...
  EXPECT_EQ(j["parameters"]["nested"]["a"], 1);  // ... recursively
  EXPECT_EQ(j["parameters"]["nested"]["b"], 2);
  EXPECT_THROW(kinerr::density_sidecar(d, nlohmann::json::array({1})), kinerr::InvalidInput);
}

TEST(Sidecar, PolarIndexNamesItsAxes) {
  const kinerr::GridDensity d = kinerr::make_polar_grid(0.0, 0.5, 4, 8, "m");
  const nlohmann::json j = kinerr::density_sidecar(d);
  EXPECT_EQ(j["kind"], "polar_rphi");
  EXPECT_EQ(j["index"], "values[i_r, i_phi]");
  EXPECT_EQ(j["axes"][1]["unit"], "rad");
}

TEST_F(IoTest, WriteDensityWritesBothFilesAndNothingElse) {
  const kinerr::GridDensity d = small_density();
  kinerr::write_density(dir_ / "sub" / "dir" / "density", d, {{"note", "test"}});
  EXPECT_EQ(entries(), (std::vector<std::string>{"sub", "sub/dir", "sub/dir/density.json",
                                                 "sub/dir/density.npy"}));
  std::vector<std::size_t> shape;
  const auto values = decode_npy(read(dir_ / "sub/dir/density.npy"), shape);
  EXPECT_EQ(shape, (std::vector<std::size_t>{4, 3}));
  EXPECT_EQ(values, d.values);
  const auto sidecar = nlohmann::json::parse(read(dir_ / "sub/dir/density.json"));
  EXPECT_EQ(sidecar["note"], "test");
  EXPECT_EQ(sidecar["shape"], nlohmann::json::array({4, 3}));
}

TEST_F(IoTest, WriteDensityRejectsValuesThatDoNotMatchTheAxes) {
  kinerr::GridDensity d = small_density();
  d.values.pop_back();
  EXPECT_THROW(kinerr::write_density(dir_ / "bad", d), kinerr::InvalidInput);
  EXPECT_TRUE(entries().empty());
}

// numpy itself must read what we write: shape, dtype, C order and values.
TEST_F(IoTest, NumpyLoadsTheFile) {
  const char* python = "/usr/bin/python3";
  if (std::system((std::string(python) + " -c 'import numpy' >/dev/null 2>&1").c_str()) != 0)
    GTEST_SKIP() << python << " cannot import numpy; the numpy reading check is skipped";
  const kinerr::GridDensity d = small_density();
  kinerr::write_density(dir_ / "density", d);
  const fs::path out = dir_ / "numpy_says.txt";
  // Prints shape, dtype, and a few entries with repr (shortest round-trip decimal form).
  const std::string script =
      "import numpy as np, json, sys\n"
      "a = np.load(sys.argv[1])\n"
      "s = json.load(open(sys.argv[2]))\n"
      "print(a.shape, a.dtype, a.flags['C_CONTIGUOUS'], tuple(s['shape']) == a.shape)\n"
      "print(repr(float(a[0, 0])), repr(float(a[1, 2])), repr(float(a[3, 1])))\n";
  const fs::path script_path = dir_ / "check.py";
  std::ofstream(script_path) << script;
  const std::string command = std::string(python) + " " + script_path.string() + " " +
                              (dir_ / "density.npy").string() + " " +
                              (dir_ / "density.json").string() + " > " + out.string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read(out);
  std::istringstream said(read(out));
  std::string shape_a, shape_b, dtype, contiguous, shape_matches;
  said >> shape_a >> shape_b >> dtype >> contiguous >> shape_matches;
  EXPECT_EQ(shape_a + " " + shape_b, "(4, 3)");
  EXPECT_EQ(dtype, "float64");
  EXPECT_EQ(contiguous, "True");
  EXPECT_EQ(shape_matches, "True");
  std::string v00, v12, v31;
  said >> v00 >> v12 >> v31;
  // repr round-trips exactly, so the parsed values must equal ours bit for bit.
  EXPECT_EQ(std::strtod(v00.c_str(), nullptr), d.values[0 * 3 + 0]);
  EXPECT_EQ(std::strtod(v12.c_str(), nullptr), d.values[1 * 3 + 2]);
  EXPECT_EQ(std::strtod(v31.c_str(), nullptr), d.values[3 * 3 + 1]);
  EXPECT_EQ(std::strtod(v12.c_str(), nullptr), 10.0 + 2.0 + 1.0 / 3.0);
}

TEST_F(IoTest, AtomicWriteReplacesContentsAndLeavesNoTemporaryFiles) {
  const fs::path path = dir_ / "out.txt";
  kinerr::write_file_atomically(path, "first");
  kinerr::write_file_atomically(path, std::string("second\0with nul", 15));
  EXPECT_EQ(read(path), std::string("second\0with nul", 15));
  kinerr::write_file_atomically(path, "");
  EXPECT_EQ(read(path), "");
  EXPECT_EQ(entries(), std::vector<std::string>{"out.txt"});
}

TEST_F(IoTest, UnwritablePathThrowsOutputErrorNamingThePath) {
  // A regular file where a directory is needed fails for every user, root included.
  const fs::path blocker = dir_ / "plain_file";
  kinerr::write_file_atomically(blocker, "x");
  const fs::path target = blocker / "child" / "out.npy";
  try {
    kinerr::write_file_atomically(target, "data");
    FAIL() << "expected OutputError";
  } catch (const kinerr::OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(kinerr::write_density(blocker / "density", small_density()), kinerr::OutputError);
  EXPECT_EQ(entries(), std::vector<std::string>{"plain_file"});
}

TEST_F(IoTest, FailedRenameLeavesNoTemporaryFile) {
  // The target is an existing non-empty directory: writing the temporary file works, the rename
  // fails, and the temporary file must be removed again.
  fs::create_directories(dir_ / "occupied" / "inner");
  EXPECT_THROW(kinerr::write_file_atomically(dir_ / "occupied", "data"), kinerr::OutputError);
  EXPECT_EQ(entries(), (std::vector<std::string>{"occupied", "occupied/inner"}));
  EXPECT_THROW(kinerr::write_file_atomically(fs::path(), "data"), kinerr::OutputError);
}

}  // namespace
