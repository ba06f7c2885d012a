// The CLI contract of issue 7 end to end, on the real swicp_odometry binary: a bad input gives a
// one-line error naming the file, a non-zero exit, and the outputs written before the error stay
// valid and parseable.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "swicp/io/poses.hpp"
#include "swicp/io/scan_io.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kApp = fs::path(SWICP_BINARY_DIR) / "apps" / "swicp_odometry";

struct RunResult {
  int exit_code = -1;
  std::vector<std::string> stderr_lines;
};

std::vector<std::string> readLines(const fs::path& file) {
  std::vector<std::string> lines;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A 20 m x 12 m x 4 m room of walls, floor and ceiling seen from a sensor that moves 0.4 m per frame:
// enough structure that registration itself is not what fails.
swicp::io::Scan roomScan(double sensor_x) {
  swicp::io::Scan scan;
  const auto add = [&](double x, double y, double z) {
    swicp::ScanPoint p;
    p.x = static_cast<float>(x - sensor_x);
    p.y = static_cast<float>(y);
    p.z = static_cast<float>(z);
    p.intensity = 0.5F;
    scan.push_back(p);
  };
  for (double a = -10.0; a <= 10.0; a += 0.25) {
    for (double h = -1.5; h <= 2.5; h += 0.25) {
      add(a, -6.0, h);
      add(a, 6.0, h);
    }
    for (double b = -6.0; b <= 6.0; b += 0.5) add(a, b, -1.5);
  }
  for (double b = -6.0; b <= 6.0; b += 0.25) {
    for (double h = -1.5; h <= 2.5; h += 0.25) add(10.0, b, h);
  }
  for (double b = -1.0; b <= 1.0; b += 0.1) {  // a pillar, so motion along the room is observable
    for (double h = -1.5; h <= 2.5; h += 0.1) add(3.0, b, h);
  }
  return scan;
}

class AppErrors : public testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kApp)) GTEST_SKIP() << kApp << " is not built";
    dir_ = fs::temp_directory_path() / ("swicp_rel_app_" + std::to_string(::getpid()) + "_" +
                                        testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "seq" / "velodyne");
    for (int i = 0; i < 6; ++i) swicp::io::writeKittiBin(scanFile(i), roomScan(0.4 * i));
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }

  [[nodiscard]] fs::path scanFile(int frame) const {
    std::ostringstream name;
    name << std::setw(6) << std::setfill('0') << frame << ".bin";
    return dir_ / "seq" / "velodyne" / name.str();
  }

  [[nodiscard]] RunResult run(const std::string& extra_arguments) const {
    const fs::path err = dir_ / "stderr.txt";
    // Appended, not operator+ on a leading literal: GCC 12 warns falsely (-Wrestrict) on the latter.
    std::string command = "'";
    command += kApp.string();
    command += "' --sequence '" + (dir_ / "seq").string() + "' --quiet " + extra_arguments;
    command += " > /dev/null 2> '" + err.string() + "'";
    const int status = std::system(command.c_str());
    RunResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.stderr_lines = readLines(err);
    return result;
  }

  static void expectOneLineErrorNaming(const RunResult& result, const std::string& needle) {
    EXPECT_NE(result.exit_code, 0);
    ASSERT_EQ(result.stderr_lines.size(), 1U) << "expected exactly one line on stderr";
    EXPECT_NE(result.stderr_lines[0].find(needle), std::string::npos) << result.stderr_lines[0];
  }

  fs::path dir_;
};

TEST_F(AppErrors, TruncatedScanMidRunStopsWithTheFileAndKeepsEarlierPoses) {
  // Frame 3 loses its last 11 bytes: 16 * n + 5 bytes.
  const fs::path bad = scanFile(3);
  const auto size = fs::file_size(bad);
  fs::resize_file(bad, size - 11);
  const fs::path out = dir_ / "out";
  const RunResult result = run("--output '" + out.string() + "'");
  expectOneLineErrorNaming(result, "000003.bin");
  ASSERT_FALSE(result.stderr_lines.empty());
  EXPECT_NE(result.stderr_lines[0].find("multiple of 16"), std::string::npos) << result.stderr_lines[0];

  // What was written before the error is complete and parses: one pose and one frames.csv row for
  // each frame processed before frame 3.
  const auto rows = readLines(out / "frames.csv");
  ASSERT_FALSE(rows.empty()) << "frames.csv has no header";
  const std::size_t processed = rows.size() - 1;
  EXPECT_EQ(processed, 3U) << "frames 0-2 come before the bad frame";
  if (processed > 0) {
    EXPECT_EQ(swicp::io::readKittiPoses(out / "poses.txt").size(), processed);
    EXPECT_EQ(swicp::io::readKittiPoses(out / "poses_lidar.txt").size(), processed);
    std::vector<double> times;
    EXPECT_EQ(swicp::io::readTumPoses(out / "poses_tum.txt", &times).size(), processed);
  }
}

TEST_F(AppErrors, MissingSequenceFolderIsNamed) {
  fs::remove_all(dir_ / "seq");
  expectOneLineErrorNaming(run("--output '" + (dir_ / "out").string() + "'"), (dir_ / "seq").string());
}

TEST_F(AppErrors, UnknownConfigKeyNamesFileAndLine) {
  const fs::path config = dir_ / "bad.ini";
  std::ofstream(config) << "[odometry]\nmax_rnage = 80\n";
  expectOneLineErrorNaming(run("--config '" + config.string() + "' --output '" + (dir_ / "out").string() + "'"),
                           config.string() + ":2");
}

TEST_F(AppErrors, OutputFolderThatCannotBeCreatedIsNamed) {
  // Below a regular file no folder can be created, not even by root.
  const fs::path blocker = dir_ / "blocker";
  std::ofstream(blocker) << "x";
  expectOneLineErrorNaming(run("--output '" + (blocker / "out").string() + "'"), blocker.string());
}

}  // namespace
