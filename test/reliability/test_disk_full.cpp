// Catalogue items "disk full while writing" and "unwritable output folder" for every writer of the
// io module (and frames.csv when the odometry module is built): the write must fail with a
// swicp::Error that names the file, and what was written before the failure must stay readable.
//
// Two ways to make the disk full without mounting anything:
//  - /dev/full, on which every write fails with ENOSPC;
//  - RLIMIT_FSIZE, which makes write() fail with EFBIG once a file would grow past the limit: the
//    failure then hits in the middle of a run, after some poses have been written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "swicp/core/error.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/io/scan_io.hpp"
#include "swicp/output/frames_csv.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kFull = "/dev/full";

/// The what() of the swicp::Error thrown by f; fails the test when f throws nothing or another type.
std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const swicp::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a swicp::Error: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error";
  return {};
}

bool isOneLine(const std::string& message) { return message.find('\n') == std::string::npos; }

swicp::io::Scan twoPoints() {
  swicp::io::Scan scan;
  scan.resize(2);
  scan[0].x = 1.0F;
  scan[1].y = 2.0F;
  return scan;
}

swicp::io::Trajectory straightLine(std::size_t count) {
  swicp::io::Trajectory poses;
  for (std::size_t i = 0; i < count; ++i) {
    poses.push_back(Eigen::Isometry3d(Eigen::Translation3d(static_cast<double>(i), 0.0, 0.0)));
  }
  return poses;
}

class DevFull : public testing::Test {
 protected:
  void SetUp() override {
    std::ofstream probe(kFull);
    if (!fs::exists(kFull) || !probe) GTEST_SKIP() << "/dev/full is not available here";
  }
  static void expectNamesDevFull(const std::function<void()>& write) {
    const std::string message = errorOf(write);
    EXPECT_NE(message.find(kFull.string()), std::string::npos) << message;
    EXPECT_TRUE(isOneLine(message)) << message;
  }
};

TEST_F(DevFull, BinaryWritersFailNamingTheFile) {
  expectNamesDevFull([] { swicp::io::writeKittiBin(kFull, twoPoints()); });
  expectNamesDevFull([] { swicp::io::writeLabels(kFull, {1, 2, 3}); });
  expectNamesDevFull([] { swicp::io::writeProbabilities(kFull, {0.5F}); });
  expectNamesDevFull([] { swicp::io::writePointTimes(kFull, {0.0F, 0.1F}); });
}

TEST_F(DevFull, TextWritersFailNamingTheFile) {
  const auto poses = straightLine(3);
  expectNamesDevFull([&] { swicp::io::writeKittiPoses(kFull, poses); });
  expectNamesDevFull([&] { swicp::io::writeTumPoses(kFull, poses, {0.0, 0.1, 0.2}); });
  expectNamesDevFull([] { swicp::io::writeCalib(kFull, Eigen::Isometry3d::Identity()); });
  expectNamesDevFull([] { swicp::io::writeTimes(kFull, {0.0, 0.1}); });
}

// The streaming writers flush every pose, so the very first append already reports the full disk.
TEST_F(DevFull, StreamingPoseWritersFailAtTheFirstAppend) {
  expectNamesDevFull([] {
    swicp::io::KittiPoseWriter writer(kFull);
    writer.append(Eigen::Isometry3d::Identity());
  });
  expectNamesDevFull([] {
    swicp::io::TumPoseWriter writer(kFull);
    writer.append(Eigen::Isometry3d::Identity(), 0.0);
  });
}

TEST_F(DevFull, FramesCsvFailsNamingTheFile) {
  expectNamesDevFull([] {
    swicp::output::FramesCsvWriter writer;
    writer.open(kFull);
    writer.append(swicp::odometry::FrameResult{});
  });
}

TEST(UnwritableOutput, MissingParentThatCannotBeCreatedIsNamed) {
  // A folder below a regular file can never be created, even by root (permission bits would not stop root).
  const fs::path blocker = fs::temp_directory_path() / ("swicp_rel_blocker_" + std::to_string(::getpid()));
  std::ofstream(blocker) << "x";
  const fs::path target = blocker / "out" / "poses.txt";
  const std::string message = errorOf([&] { swicp::io::writeKittiPoses(target, straightLine(2)); });
  EXPECT_NE(message.find(blocker.string()), std::string::npos) << message;
  EXPECT_TRUE(isOneLine(message)) << message;
  const std::string scan_message = errorOf([&] { swicp::io::writeKittiBin(blocker / "scan.bin", twoPoints()); });
  EXPECT_NE(scan_message.find(blocker.string()), std::string::npos) << scan_message;
  fs::remove(blocker);
}

// Sets RLIMIT_FSIZE for the scope and ignores SIGXFSZ (whose default action would kill the test);
// restores both afterwards.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_handler_ = ::signal(SIGXFSZ, SIG_IGN);
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &limit) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    ::signal(SIGXFSZ, previous_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  rlimit saved_{};
  sighandler_t previous_handler_ = SIG_DFL;
  bool ok_ = false;
};

// Appends poses with the disk "full" after three and a half lines. The writer is closed while the disk
// is still full (as when a run dies on a full disk), so whatever the stream still buffered is lost
// too. Returns the file's content and the error message of the append that failed.
struct DiskFullRun {
  std::string content;
  std::string message;
  std::size_t appended = 0;
};

DiskFullRun writeUntilDiskFull(const fs::path& file, const swicp::io::Trajectory& poses) {
  DiskFullRun run;
  const std::size_t line_bytes = swicp::io::kittiPoseLine(poses[0]).size() + 1;
  {
    const FileSizeLimit limit(static_cast<rlim_t>(3 * line_bytes + line_bytes / 2));
    EXPECT_TRUE(limit.ok());
    swicp::io::KittiPoseWriter writer(file);
    try {
      for (const auto& pose : poses) {
        writer.append(pose);
        ++run.appended;
      }
    } catch (const swicp::Error& e) {
      run.message = e.what();
    }
  }  // writer closed before the limit is lifted
  std::ifstream in(file);
  run.content.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return run;
}

fs::path scratchFile(const std::string& stem) {
  return fs::temp_directory_path() / ("swicp_rel_" + stem + "_" + std::to_string(::getpid()) + ".txt");
}

// A night-long run whose disk fills at frame 4: that append reports it, naming the file, and the poses
// appended before are intact, in order.
TEST(DiskFullMidRun, AppendThatDoesNotFitFailsAndEarlierPosesAreIntact) {
  const fs::path file = scratchFile("diskfull");
  const auto poses = straightLine(6);
  const DiskFullRun run = writeUntilDiskFull(file, poses);
  EXPECT_EQ(run.appended, 3U) << "the append that hit the limit must fail";
  EXPECT_NE(run.message.find(file.string()), std::string::npos) << run.message;
  EXPECT_TRUE(isOneLine(run.message)) << run.message;

  const std::size_t last_newline = run.content.rfind('\n');
  const std::size_t complete = last_newline == std::string::npos ? 0 : last_newline + 1;
  const fs::path complete_file = scratchFile("diskfull_complete");
  std::ofstream(complete_file) << run.content.substr(0, complete);
  const auto read_back = swicp::io::readKittiPoses(complete_file);
  ASSERT_EQ(read_back.size(), 3U);
  for (std::size_t i = 0; i < read_back.size(); ++i) {
    EXPECT_TRUE(read_back[i].isApprox(poses[i], 1e-12)) << "pose " << i;
  }
  fs::remove(file);
  fs::remove(complete_file);
}

// The failed append must not leave a partial last line: the writer cuts the file back to its last
// complete line (io::LineAppender), so the file itself still parses with every pose appended before.
TEST(DiskFullMidRun, FileItselfStillParsesAfterTheFailedAppend) {
  const fs::path file = scratchFile("diskfull_strict");
  const DiskFullRun run = writeUntilDiskFull(file, straightLine(6));
  EXPECT_EQ(swicp::io::readKittiPoses(file).size(), run.appended);
  fs::remove(file);
}

}  // namespace
