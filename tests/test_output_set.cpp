// Output sets (app/output_set.hpp): SHA-256 against the FIPS 180-4 / NIST example vectors, the
// manifest written last, and the reader's verdict on torn, altered, foreign and mixed sets.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "kinerr/app/io.hpp"
#include "kinerr/app/output_set.hpp"
#include "kinerr/app/sha256.hpp"
#include "kinerr/core/errors.hpp"
#include "scratch_directory.hpp"

namespace fs = std::filesystem;

namespace kinerr {
namespace {

// NIST's SHA-256 examples (FIPS 180-4 appendix; csrc.nist.gov "SHA256.pdf"): "abc", the empty
// string, the 448-bit two-block message and one million 'a'.
TEST(Sha256, MatchesTheNistExampleVectors) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesGiveTheDigestOfTheWhole) {
  const std::string message(1000, 'x');
  for (const std::size_t piece : {1u, 7u, 55u, 56u, 63u, 64u, 65u, 999u}) {
    Sha256 hash;
    for (std::size_t at = 0; at < message.size(); at += piece)
      hash.update(std::string_view(message).substr(at, piece));
    EXPECT_EQ(hash.hex_digest(), sha256_hex(message)) << piece;
  }
}

class OutputSetTest : public kinerr::testing::ScratchDirectoryTest {
 protected:
  void write(const std::string& name, const std::string& text) {
    write_file_atomically(dir_ / name, text);
  }
};

TEST_F(OutputSetTest, APublishedSetIsCompleteAndListsSizesAndHashes) {
  OutputSet set(dir_, "run");
  write("run-a.npy", "alpha");
  write("run-b.json", "{}\n");
  set.add("run-a.npy");
  set.add("run-b.json");
  EXPECT_FALSE(check_output_set(dir_, "run").complete);  // nothing published yet
  EXPECT_EQ(set.publish(), "run-manifest.json");
  const OutputSetCheck check = check_output_set(dir_, "run");
  ASSERT_TRUE(check.complete) << check.problem;
  ASSERT_EQ(check.files.size(), 2u);
  EXPECT_EQ(check.files[0].name, "run-a.npy");
  EXPECT_EQ(check.files[0].size, 5u);
  EXPECT_EQ(check.files[0].sha256, sha256_hex("alpha"));
  EXPECT_EQ(find_output_sets(dir_), std::vector<std::string>{"run"});
}

TEST_F(OutputSetTest, AlteredMissingTornOrForeignSetsAreUnfinished) {
  OutputSet set(dir_, "run");
  write("run-a.npy", "alpha");
  set.add("run-a.npy");
  set.publish();
  write("run-a.npy", "alphA");  // same size, other bytes
  EXPECT_NE(check_output_set(dir_, "run").problem.find("SHA-256"), std::string::npos);
  write("run-a.npy", "alpha!");
  EXPECT_NE(check_output_set(dir_, "run").problem.find("size"), std::string::npos);
  fs::remove(dir_ / "run-a.npy");
  EXPECT_NE(check_output_set(dir_, "run").problem.find("missing"), std::string::npos);
  write("run-manifest.json", "{\"kinerr_output_set\": 1, \"name\": \"run\", \"fi");  // torn
  EXPECT_FALSE(check_output_set(dir_, "run").complete);
  write("run-manifest.json", "{\"kinerr_output_set\": 1, \"name\": \"other\", \"files\": []}");
  EXPECT_FALSE(check_output_set(dir_, "run").complete);
  EXPECT_NE(check_output_set(dir_, "absent").problem.find("no manifest"), std::string::npos);
}

TEST_F(OutputSetTest, OpeningASetAgainRemovesThePreviousOneSoNothingMixes) {
  {
    OutputSet first(dir_, "run");
    write("run-old.npy", "old");
    write("run-kept.npy", "v1");
    first.add("run-old.npy");
    first.add("run-kept.npy");
    first.publish();
  }
  write("other-file.txt", "not ours");  // another set's file stays
  OutputSet second(dir_, "run");
  EXPECT_FALSE(fs::exists(dir_ / "run-old.npy"));
  EXPECT_FALSE(fs::exists(dir_ / "run-kept.npy"));
  EXPECT_FALSE(fs::exists(dir_ / "run-manifest.json"));  // unfinished until published
  EXPECT_TRUE(fs::exists(dir_ / "other-file.txt"));
  write("run-kept.npy", "v2");
  second.add("run-kept.npy");
  second.publish();
  const OutputSetCheck check = check_output_set(dir_, "run");
  ASSERT_TRUE(check.complete) << check.problem;
  ASSERT_EQ(check.files.size(), 1u);
  EXPECT_EQ(check.files[0].sha256, sha256_hex("v2"));
}

TEST_F(OutputSetTest, TemporariesOfDeadWritersAreRemovedAndLiveOnesKept) {
  fs::create_directories(dir_);
  // A PID above the kernel's pid_max (at most 2^22) never runs.
  const fs::path dead = dir_ / ".run-a.npy.tmp.99999999.0";
  const fs::path live = dir_ / (".run-a.npy.tmp." + std::to_string(::getpid()) + ".3");
  const fs::path unrelated = dir_ / ".hidden.tmp.notapid.1";
  for (const auto& p : {dead, live, unrelated}) std::ofstream(p) << "partial";
  OutputSet set(dir_, "run");
  EXPECT_FALSE(fs::exists(dead));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(unrelated));
  EXPECT_EQ(remove_dead_temporaries(dir_), 0u);
}

TEST_F(OutputSetTest, PublishingAMissingFileThrowsAndNamesIt) {
  OutputSet set(dir_, "run");
  set.add("run-never-written.npy");
  try {
    set.publish();
    FAIL() << "no exception";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("run-never-written.npy"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(dir_ / "run-manifest.json"));
  EXPECT_THROW(OutputSet(dir_, "a/b"), InvalidInput);
  EXPECT_THROW(set.add("../escape"), InvalidInput);
}

}  // namespace
}  // namespace kinerr
