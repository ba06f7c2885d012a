#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include "swicp/core/error.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/io/scan_io.hpp"
#include "swicp/odometry/runner.hpp"
#include "swicp/output/output_folder.hpp"
#include "synthetic_scene.hpp"
#include "shared_data.hpp"

namespace {

namespace fs = std::filesystem;
/// What swicp_odometry runs: the runner's options and the folder it writes.
struct RunOptions : swicp::odometry::RunOptions {
  fs::path output;
};

swicp::odometry::RunSummary runSequence(const RunOptions& options) {
  return swicp::output::runToFolder(options, options.output);
}

/// A per-process scratch folder: ctest runs each test case as its own process, possibly in parallel,
/// and a suite fixture in two processes must not rewrite the same sequence under each other. It is
/// removed when the process exits, so runs do not pile up sequences in the temp dir.
fs::path testTemp() {
  struct RemovedAtExit {
    fs::path dir = fs::temp_directory_path() / ("swicp_odometry_tests_" + std::to_string(::getpid()));
    ~RemovedAtExit() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  };
  static const RemovedAtExit scratch;
  fs::create_directories(scratch.dir);
  return scratch.dir;
}

/// KITTI-like velodyne -> camera calibration (camera z = LiDAR x, x = -y, y = -z) with an offset.
Eigen::Isometry3d kittiLikeTr() {
  Eigen::Isometry3d tr = Eigen::Isometry3d::Identity();
  tr.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  tr.translation() = Eigen::Vector3d(0.01, -0.08, -0.27);
  return tr;
}

/// Writes a KITTI-layout sequence of the synthetic street with labels, calib, times and camera-frame poses.
fs::path writeStreetSequence(const std::string& name, std::size_t frames) {
  const fs::path dir = testTemp() / ("swicp_odometry_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir / "velodyne");
  fs::create_directories(dir / "labels");
  const auto scene = swicp::test::street();
  swicp::io::Trajectory lidar;
  std::vector<double> times;
  const Eigen::Isometry3d origin_inverse = swicp::test::drivePose(0).inverse();
  for (std::size_t i = 0; i < frames; ++i) {
    char stem[16];
    std::snprintf(stem, sizeof(stem), "%06zu", i);
    const auto scan = scene.scan(swicp::test::drivePose(i), 1000 + static_cast<std::uint32_t>(i));
    swicp::io::writeKittiBin(dir / "velodyne" / (std::string(stem) + ".bin"), scan);
    swicp::io::writeLabels(dir / "labels" / (std::string(stem) + ".label"), swicp::io::labelsOf(scan));
    lidar.push_back(origin_inverse * swicp::test::drivePose(i));
    times.push_back(0.1 * static_cast<double>(i));
  }
  swicp::io::writeCalib(dir / "calib.txt", kittiLikeTr());
  swicp::io::writeKittiPoses(dir / "poses.txt", swicp::io::lidarToCamera(lidar, kittiLikeTr()));
  swicp::io::writeTimes(dir / "times.txt", times);
  return dir;
}

fs::path writeConfig(const std::string& name, const std::string& text) {
  const fs::path file = testTemp() / ("swicp_odometry_test_" + name + ".ini");
  std::ofstream(file) << text;
  return file;
}

/// Uniform weights and voxel sizes for the synthetic scene (6 points / m²).
std::string sceneConfig() {
  return "[odometry]\nmax_range = 40\nmap_voxel_size = 0.4\nregistration_voxel_size = 0.8\n";
}

RunOptions optionsFor(const fs::path& sequence, const std::string& out_name) {
  RunOptions o;
  o.sequence = sequence;
  o.config = writeConfig(out_name, sceneConfig());
  o.output = testTemp() / ("swicp_odometry_out_" + out_name);
  fs::remove_all(o.output);
  return o;
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::size_t lineCount(const fs::path& file) {
  std::ifstream in(file);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

std::string errorOf(const RunOptions& options) {
  try {
    (void)runSequence(options);
  } catch (const swicp::Error& e) {
    return e.what();
  }
  return "";
}

class Runner : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { sequence_ = writeStreetSequence("street", 20); }
  static fs::path sequence_;
};
fs::path Runner::sequence_;

TEST_F(Runner, WritesEveryOutputAndMatchesGroundTruthInTheCameraFrame) {
  const RunOptions options = optionsFor(sequence_, "full");
  const auto summary = runSequence(options);
  EXPECT_EQ(summary.frames, 20U);
  EXPECT_EQ(summary.fallbacks, 0U);
  for (const char* file :
       {"poses.txt", "poses_lidar.txt", "poses_tum.txt", "frames.csv", "metrics.json", "trajectory.svg"}) {
    EXPECT_TRUE(fs::exists(options.output / file)) << file;
  }
  EXPECT_EQ(lineCount(options.output / "frames.csv"), 21U);
  const auto estimate = swicp::io::readKittiPoses(options.output / "poses.txt");
  const auto truth = swicp::io::readKittiPoses(sequence_ / "poses.txt");
  ASSERT_EQ(estimate.size(), truth.size());
  // Camera-frame poses compare directly with the dataset's poses.txt. Bound: the pipeline test shows
  // < 5 cm over 25 frames of this scene.
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT((estimate[i].translation() - truth[i].translation()).norm(), 0.05) << "frame " << i;
  }
  ASSERT_TRUE(summary.metrics.has_value());
  EXPECT_FALSE(summary.metrics->kitti.has_segments);  // 19 m: no 100 m segment, RPE/ATE instead
  EXPECT_LT(summary.metrics->rpe.translation_m.mean, 0.02);
  EXPECT_NE(readFile(options.output / "metrics.json").find("ate"), std::string::npos);
}

TEST_F(Runner, RestartWithStartContinuesFromTheGroundTruthPose) {
  RunOptions options = optionsFor(sequence_, "restart");
  options.start = 12;
  const auto summary = runSequence(options);
  EXPECT_EQ(summary.frames, 8U);
  const auto estimate = swicp::io::readKittiPoses(options.output / "poses.txt");
  const auto truth = swicp::io::readKittiPoses(sequence_ / "poses.txt");
  ASSERT_EQ(estimate.size(), 8U);
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    EXPECT_LT((estimate[i].translation() - truth[12 + i].translation()).norm(), 0.05) << "frame " << 12 + i;
  }
}

TEST_F(Runner, EndStopsEarlyAndEveryFileIsCompleteAndParseable) {
  RunOptions options = optionsFor(sequence_, "end");
  options.end = 5;
  (void)runSequence(options);
  EXPECT_EQ(swicp::io::readKittiPoses(options.output / "poses.txt").size(), 5U);
  EXPECT_EQ(swicp::io::readKittiPoses(options.output / "poses_lidar.txt").size(), 5U);
  EXPECT_EQ(swicp::io::readTumPoses(options.output / "poses_tum.txt").size(), 5U);
  EXPECT_EQ(lineCount(options.output / "frames.csv"), 6U);
}

TEST_F(Runner, UnreadableScanStopsWithItsNameAndKeepsEarlierFramesValid) {
  const fs::path broken = writeStreetSequence("broken", 8);
  std::ofstream(broken / "velodyne" / "000005.bin", std::ios::binary | std::ios::trunc) << "0123456789";  // 10 bytes
  const RunOptions options = optionsFor(broken, "broken");
  const std::string message = errorOf(options);
  EXPECT_NE(message.find("000005.bin"), std::string::npos) << message;
  // The interrupted run's files hold exactly the frames before the bad one, all parseable.
  EXPECT_EQ(swicp::io::readKittiPoses(options.output / "poses.txt").size(), 5U);
  EXPECT_EQ(swicp::io::readTumPoses(options.output / "poses_tum.txt").size(), 5U);
  EXPECT_EQ(lineCount(options.output / "frames.csv"), 6U);
}

TEST_F(Runner, MissingSequenceFolderIsNamed) {
  RunOptions options = optionsFor(sequence_, "missing");
  options.sequence = "/nonexistent/swicp/sequence";
  EXPECT_NE(errorOf(options).find("/nonexistent/swicp/sequence"), std::string::npos);
}

TEST_F(Runner, UnknownConfigKeyIsAnErrorWithASuggestion) {
  RunOptions options = optionsFor(sequence_, "badkey");
  options.config = writeConfig("badkey", "[odometry]\nmax_rnage = 40\n");
  const std::string message = errorOf(options);
  EXPECT_NE(message.find("badkey.ini:2"), std::string::npos) << message;
  EXPECT_NE(message.find("max_range"), std::string::npos) << message;
  options.config = writeConfig("badkey2", sceneConfig());
  options.overrides = {"registration.max_iteration=3"};
  EXPECT_NE(errorOf(options).find("max_iterations"), std::string::npos);
}

TEST_F(Runner, EmptyFrameRangeIsAnError) {
  RunOptions options = optionsFor(sequence_, "range");
  options.start = 30;
  EXPECT_NE(errorOf(options).find("empty frame range"), std::string::npos);
}

TEST_F(Runner, PosesAreBitIdenticalAtOneAndTwoThreadsAndAcrossRuns) {
  RunOptions one = optionsFor(sequence_, "det1");
  one.end = 10;
  RunOptions two = optionsFor(sequence_, "det2");
  two.end = 10;
  two.threads = 2;
  RunOptions again = optionsFor(sequence_, "det3");
  again.end = 10;
  (void)runSequence(one);
  (void)runSequence(two);
  (void)runSequence(again);
  const std::string reference = readFile(one.output / "poses_lidar.txt");
  EXPECT_FALSE(reference.empty());
  EXPECT_EQ(reference, readFile(two.output / "poses_lidar.txt"));
  EXPECT_EQ(reference, readFile(again.output / "poses_lidar.txt"));
}

TEST(RunnerRealData, KittiScansMoveLikeOtherIcpImplementations) {
  const fs::path sequence = swicp::test::kSharedData / "kitti_hdl64_6frames" / "sequences" / "00";
  SWICP_REQUIRE_PATH(sequence);
  RunOptions options;
  options.sequence = sequence;
  options.output = testTemp() / "out_kitti6";
  options.config = fs::path(SWICP_SOURCE_DIR) / "configs" / "semantickitti" / "uniform.ini";
  const auto summary = runSequence(options);
  ASSERT_EQ(summary.poses_lidar.size(), 6U);
  // data/README: three independent ICP implementations measure 0.68-0.76 m per frame on these scans.
  for (std::size_t i = 1; i < 6; ++i) {
    const double step = (summary.poses_lidar[i].translation() - summary.poses_lidar[i - 1].translation()).norm();
    EXPECT_GT(step, 0.66) << "frame " << i;
    EXPECT_LT(step, 0.78) << "frame " << i;
  }
  EXPECT_EQ(summary.fallbacks, 0U);
}

}  // namespace
