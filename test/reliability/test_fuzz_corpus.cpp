// Replays the fuzz seed corpora and every crash input ever found through the fuzz harnesses: each
// input must either be accepted (and then satisfy the harness's invariants) or be rejected with
// swicp::Error. A crash, another exception type or a broken invariant fails the test.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "harness/registry.hpp"
#include "swicp/core/error.hpp"

namespace {

namespace fs = std::filesystem;
using swicp::fuzz::Harness;

std::vector<std::string> harnessNames() {
  std::vector<std::string> names;
  for (const auto& h : swicp::fuzz::registeredHarnesses()) names.push_back(h.name);
  return names;
}

const Harness& harnessNamed(const std::string& name) {
  for (const auto& h : swicp::fuzz::registeredHarnesses()) {
    if (h.name == name) return h;
  }
  throw std::logic_error("no harness " + name);
}

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Outcome {
  std::size_t accepted = 0;
  std::size_t rejected = 0;
};

// Feeds one file; records a test failure (not a crash of the test) for anything but accept/reject.
void replay(const Harness& harness, const fs::path& file, Outcome& outcome) {
  const auto bytes = readBytes(file);
  try {
    harness.run(swicp::fuzz::Bytes(bytes.data(), bytes.size()));
    ++outcome.accepted;
  } catch (const swicp::Error&) {
    ++outcome.rejected;
  } catch (const std::exception& e) {
    ADD_FAILURE() << file << ": not a swicp::Error: " << e.what();
  }
}

class FuzzCorpus : public testing::TestWithParam<std::string> {
 protected:
  [[nodiscard]] fs::path seedDir() const { return fs::path(SWICP_SOURCE_DIR) / "fuzz" / "corpus" / GetParam(); }
  [[nodiscard]] fs::path crashDir() const {
    return fs::path(SWICP_SOURCE_DIR) / "test" / "reliability" / "crashes" / GetParam();
  }
};

// Seeds and crash inputs in one test per harness. The seeds hold valid and invalid inputs on purpose:
// a harness that rejected everything (or a parser that accepted everything) shows up as a zero count.
TEST_P(FuzzCorpus, SeedAndCrashInputsAreAcceptedOrRejectedWithSwicpError) {
  const Harness& harness = harnessNamed(GetParam());
  const auto seeds = filesIn(seedDir());
  ASSERT_FALSE(seeds.empty()) << "no seed corpus in " << seedDir();
  Outcome seed_outcome;
  for (const auto& file : seeds) replay(harness, file, seed_outcome);
  EXPECT_GT(seed_outcome.accepted, 0U) << "no seed in " << seedDir() << " was accepted";
  EXPECT_GT(seed_outcome.rejected, 0U) << "no seed in " << seedDir() << " was rejected";
  Outcome crash_outcome;  // replay() records a failure for every input that is neither accepted nor rejected
  for (const auto& file : filesIn(crashDir())) replay(harness, file, crash_outcome);
}

INSTANTIATE_TEST_SUITE_P(Harnesses, FuzzCorpus, testing::ValuesIn(harnessNames()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(FuzzCorpus, EveryParserHasAHarness) {
  // ini and label_map always exist (swicp::core); the io and weighting ones join when those modules do.
  const auto names = harnessNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "ini"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "label_map"), names.end());
}

}  // namespace
