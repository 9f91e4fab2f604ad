// Fuzzing findings stay fixed: every reproducer under tests/data/fuzz_regressions/ (config/ for
// fuzz_config, samples/ for fuzz_samples; fuzz/) goes through the same code as its fuzz target
// and must end as the table below says: accepted, or refused with a documented exception whose
// message names the problem. Before its fix each one crashed, hung, ran out of memory or threw
// an undocumented exception (docs/robustness.md lists them). The committed seed corpora go
// through the same code and must each be accepted or refused with a documented exception.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "../fuzz/loaders.hpp"
#include "planar_examples.hpp"

namespace {

namespace fs = std::filesystem;

struct Outcome {
  std::string kind;     ///< "accepted", "ConfigError", "InvalidInput", "ResourceLimit", "other"
  std::string message;  ///< what() of the exception
};

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

template <class Load>
Outcome outcome_of(Load&& load) {
  try {
    load();
    return {"accepted", ""};
  } catch (const kinerr::ConfigError& e) {
    return {"ConfigError", e.what()};
  } catch (const kinerr::InvalidInput& e) {
    return {"InvalidInput", e.what()};
  } catch (const kinerr::ResourceLimit& e) {
    return {"ResourceLimit", e.what()};
  } catch (const std::exception& e) {
    return {"other", e.what()};
  }
}

Outcome run_target(const std::string& target, const fs::path& file) {
  const std::string text = read(file);
  if (target == "config")
    return outcome_of(
        [&] { kinerr::fuzz::load_config(text, kinerr::fuzz::config_source(KINERR_SOURCE_DIR)); });
  return outcome_of([&] { kinerr::fuzz::load_samples(text); });
}

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;  // git keeps no empty directory
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

struct Expected {
  std::string kind;
  std::string message_part;  ///< a part of what() naming the problem
};

// target/file -> the outcome since the fix; before it, each ran out of memory (libFuzzer's 2 GiB
// limit) in the loader itself.
const std::map<std::string, Expected> kExpected = {
    // 1501 links (an anchor and 1500 aliases) repeated 100000 times: 1.5e8 links, 10 GB.
    {"config/repeat-1501-links-100000-times.yaml",
     {"ConfigError", "more than 100000 links in all"}},
    // 1e6 panels x 200 Gauss-Legendre nodes: a 2e8-node p-rule, 3 GB.
    {"config/gauss-legendre-2e8-nodes.yaml",
     {"ConfigError", "panels x order = 200000000 nodes: at most 10000000"}},
    // p_k = k 1e308: infinite nodes and weights, refused only later by the plan.
    {"config/paper-uniform-infinite-nodes.yaml",
     {"ConfigError", "step x count (p_max) and step x p_max must be finite"}},
    // An empirical joint whose samples file is /dev/zero: read without end.
    {"config/empirical-file-dev-zero.yaml", {"ConfigError", "/dev/zero is not a regular file"}},
};

const fs::path kRegressions = fs::path(KINERR_TEST_DATA_DIR) / "fuzz_regressions";

TEST(FuzzRegressions, EveryReproducerHasAnExpectedOutcomeAndEveryOutcomeAReproducer) {
  std::size_t found = 0;
  for (const char* target : {"config", "samples"})
    for (const auto& file : files_in(kRegressions / target)) {
      ++found;
      EXPECT_TRUE(kExpected.count(std::string(target) + "/" + file.filename().string()))
          << file << " has no entry in kExpected";
    }
  EXPECT_EQ(found, kExpected.size()) << "an entry of kExpected has no file";
}

TEST(FuzzRegressions, EachReproducerEndsAsExpected) {
  for (const auto& [name, expected] : kExpected) {
    SCOPED_TRACE(name);
    const auto slash = name.find('/');
    const Outcome got = run_target(name.substr(0, slash), kRegressions / name);
    EXPECT_EQ(got.kind, expected.kind) << got.message;
    EXPECT_NE(got.message.find(expected.message_part), std::string::npos)
        << "message: " << got.message << "\nexpected a part: " << expected.message_part;
  }
}

TEST(FuzzRegressions, ASampleFileLargerThanTheBoundIsRefusedWithoutReadingItAll) {
  // A sparse file one byte over kMaxCsvBytes: refused with the bound in the message (the reader
  // stops there instead of taking whatever a device or a huge file holds).
  const fs::path path =
      fs::temp_directory_path() / ("kinerr-fuzz-regression-" + std::to_string(::getpid()) + ".csv");
  { std::ofstream(path, std::ios::binary) << "1\n"; }
  fs::resize_file(path, kinerr::kMaxCsvBytes + 1);
  const Outcome got = outcome_of([&] { (void)kinerr::read_csv(path, "file"); });
  fs::remove(path);
  EXPECT_EQ(got.kind, "InvalidInput");
  EXPECT_NE(got.message.find("is larger than 64 MiB"), std::string::npos) << got.message;
}

TEST(FuzzRegressions, EverySeedOfTheCommittedCorporaIsAcceptedOrRefusedAsDocumented) {
  for (const char* target : {"config", "samples"}) {
    const auto files = files_in(fs::path(KINERR_SOURCE_DIR) / "fuzz" / "corpus" / target);
    EXPECT_GE(files.size(), 10u) << target << ": the corpus is missing";
    for (const auto& file : files) {
      const Outcome got = run_target(target, file);
      EXPECT_NE(got.kind, "other") << file << ": " << got.message;
    }
  }
}

TEST(FuzzRegressions, TheShippedExamplesAreAcceptedAsFuzzSeeds) {
  // The config corpus holds the examples with their comments stripped and frames.csv for their
  // data file: each must still parse, or the fuzzer would start from refusals only.
  for (const fs::path& example :
       kinerr::testing::planar_examples(fs::path(KINERR_SOURCE_DIR) / "examples")) {
    const fs::path seed =
        fs::path(KINERR_SOURCE_DIR) / "fuzz" / "corpus" / "config" / example.filename();
    ASSERT_TRUE(fs::exists(seed)) << seed;
    const Outcome got = run_target("config", seed);
    EXPECT_EQ(got.kind, "accepted") << seed << ": " << got.message;
  }
}

}  // namespace
