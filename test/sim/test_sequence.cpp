// The written sequence folder: same seed same bytes, readable by swicp::io::Sequence, ground-truth
// poses in the KITTI camera convention, and --trajectory replaying real KITTI motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "sim_fixture.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/io/sequence.hpp"
#include "shared_data.hpp"

namespace swicp::sim::test {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path dir = fs::path(SWICP_BINARY_DIR) / "test_sim_tmp" / name;
  fs::remove_all(dir);
  return dir;
}

std::string bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> filesUnder(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir));
  std::sort(files.begin(), files.end());
  return files;
}

TEST(SimSequence, SameSeedSameBytesDifferentSeedDifferentScans) {
  SimOptions o = smallOptions("urban", "vlp32", 2, 42);
  o.predicted_labels = true;
  o.skew = true;
  const fs::path a = tempDir("det_a"), b = tempDir("det_b"), c = tempDir("det_c");
  simulateSequence(o, a);
  simulateSequence(o, b);
  o.seed = 43;
  simulateSequence(o, c);
  const auto files = filesUnder(a);
  ASSERT_EQ(files, filesUnder(b));
  ASSERT_GE(files.size(), 11U);  // 2 x (scan, label, probs, times) + poses, calib, times
  for (const auto& f : files) EXPECT_EQ(bytes(a / f), bytes(b / f)) << f;
  EXPECT_NE(bytes(a / "velodyne" / "000001.bin"), bytes(c / "velodyne" / "000001.bin"));
  EXPECT_NE(bytes(a / "poses.txt"), bytes(c / "poses.txt"));
}

TEST(SimSequence, FolderReadsBackThroughSequenceWithCameraFramePoses) {
  const SimOptions o = smallOptions("urban", "vlp32", 4);
  const fs::path dir = tempDir("readback");
  simulateSequence(o, dir);
  const auto seq = io::Sequence::open(dir);
  ASSERT_EQ(seq.size(), 4U);
  EXPECT_TRUE(seq.hasLabels());
  EXPECT_EQ(seq.ontology(), "semantickitti");
  ASSERT_TRUE(seq.calibTr().has_value());
  ASSERT_TRUE(seq.groundTruth().has_value());
  EXPECT_TRUE(seq.groundTruth()->front().isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  // Camera-frame poses: the camera's z axis looks forward, so travel shows up in z, not x.
  const Eigen::Vector3d travel = seq.groundTruth()->back().translation();
  EXPECT_GT(travel.z(), 0.5);
  EXPECT_LT(std::fabs(travel.y()), 0.3 * travel.norm());
  // Converting back with Tr recovers the simulator's LiDAR motion.
  const io::Trajectory lidar = io::cameraToLidar(*seq.groundTruth(), *seq.calibTr());
  const Simulator sim(o);
  const Eigen::Isometry3d expected = sim.lidarPose(0).inverse() * sim.lidarPose(3);
  EXPECT_LT((lidar[3].translation() - expected.translation()).norm(), 1e-4);
  // Scans and labels as simulated (ground truth here: probabilities are 1).
  const auto scan = seq.readScan(2);
  const auto direct = sim.groundTruthScan(2);
  ASSERT_EQ(scan.size(), direct.cloud.size());
  for (std::size_t i = 0; i < scan.size(); i += 97) {
    EXPECT_EQ(semanticId(scan[i].label), semanticId(direct.cloud[i].label));
    EXPECT_FLOAT_EQ(scan[i].x, direct.cloud[i].x);
    EXPECT_FLOAT_EQ(scan[i].probability, 1.0F);
  }
}

TEST(SimSequence, OffroadWritesTheRellisLayout) {
  const fs::path dir = tempDir("rellis");
  simulateSequence(smallOptions("offroad", "vlp32", 2), dir);
  const auto seq = io::Sequence::open(dir);
  EXPECT_EQ(seq.ontology(), "rellis3d");
  EXPECT_EQ(seq.size(), 2U);
}

TEST(SimSequence, StaleFramesOfALongerRunAreRemoved) {
  const fs::path dir = tempDir("stale");
  simulateSequence(smallOptions("urban", "vlp32", 3), dir);
  simulateSequence(smallOptions("urban", "vlp32", 2), dir);
  EXPECT_EQ(io::Sequence::open(dir).size(), 2U);
}

TEST(SimSequence, TrajectoryReplaysKittiGroundTruth) {
  const fs::path poses = swicp::test::kSharedData / "kitti_gt_poses" / "00.txt";
  SWICP_REQUIRE_PATH(poses);
  SimOptions o = smallOptions("urban", "vlp32", 30);
  o.trajectory = poses;
  const fs::path dir = tempDir("kitti00");
  const SimSummary summary = simulateSequence(o, dir);
  const io::Trajectory input = io::readKittiPoses(poses);
  const io::Trajectory written = io::readKittiPoses(dir / "poses.txt");
  ASSERT_EQ(written.size(), 30U);
  for (std::size_t k = 0; k < 30; ++k) {
    const Eigen::Isometry3d expected = input.front().inverse() * input[k];
    EXPECT_LT((written[k].translation() - expected.translation()).norm(), 1e-4) << k;
    EXPECT_TRUE(written[k].linear().isApprox(expected.linear(), 1e-5)) << k;
  }
  EXPECT_GT(summary.path_length, 20.0);  // KITTI 00 moves ~0.86 m per frame
  // The world is built around the replayed path: the scans see road right under the sensor.
  const auto seq = io::Sequence::open(dir);
  const auto scan = seq.readScan(10);
  std::size_t road = 0;
  for (const auto& p : scan)
    if (semanticId(p.label) == 40 && std::hypot(p.x, p.y) < 10.0F && std::fabs(p.z + 1.8F) < 0.3F) ++road;
  EXPECT_GT(road, 500U);  // a VLP-32 has only 6 beams below -8 degrees
}

// Frames of a recorded drive that reach `metres` of path (swicp_sweep's length=), capped at the file.
std::size_t framesForLength(const io::Trajectory& poses, double metres) {
  double path = 0.0;
  for (std::size_t k = 1; k < poses.size(); ++k) {
    path += (poses[k].translation() - poses[k - 1].translation()).norm();
    if (path > metres) return k + 1;
  }
  return poses.size();
}

// The world built around a replayed drive keeps the sensor at one height above the ground at every
// frame of the 800 m that docs/results.md drives on each of the eleven KITTI trajectories. Two things
// broke that. Flat side streets, laid at one junction's height, crossed the drive again elsewhere (06
// frame 330: 0.78 m too low; on 10 one made frame 821's scan come out empty, through ground beside the
// sensor, which this test does not sample). And the world held the drive's later passes over the same
// streets, whose recorded heights disagree (up to 8 m above the ground on 08 and 09, 1.3-2.9 m on 00).
// The world is now built from the simulated frames only.
TEST(SimSequence, KittiTrajectoriesKeepTheSensorAtOneHeightAboveTheGround) {
  SWICP_REQUIRE_PATH(swicp::test::kSharedData / "kitti_gt_poses" / "10.txt");
  // Every trajectory's first 800 m, and all of 10 (which never returns to a place).
  std::vector<std::pair<int, double>> drives;
  for (int n = 0; n <= 10; ++n) drives.emplace_back(n, 800.0);
  drives.emplace_back(10, 1e9);
  for (const auto& [n, metres] : drives) {
    char name[8];
    std::snprintf(name, sizeof name, "%02d.txt", n);
    const fs::path poses = swicp::test::kSharedData / "kitti_gt_poses" / name;
    SimOptions o = smallOptions("urban", "vlp32", framesForLength(io::readKittiPoses(poses), metres), 101);
    o.trajectory = poses;
    const Simulator sim(o);
    std::vector<double> heights;
    std::vector<std::size_t> frames;
    for (std::size_t k = 5; k < sim.frames(); k += 5) {
      const Eigen::Vector3d p = sim.lidarPose(k).translation();
      const Eigen::Vector3d step = p - sim.lidarPose(k - 5).translation();
      // KITTI 08's poses climb 4.6 m over 1.4 m of road at frames 25-50, steeper than any road: no
      // static ground follows that, so such stretches are not held to the rule.
      if (std::abs(step.z()) > 0.3 * step.head<2>().norm()) continue;
      heights.push_back(p.z() - sim.scene().ground->surfaceHeight(p.x(), p.y()));
      frames.push_back(k);
    }
    std::vector<double> sorted = heights;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double usual = sorted[sorted.size() / 2];  // the mount height plus the road surface's offset
    std::size_t off = 0;
    for (std::size_t i = 0; i < heights.size(); ++i) {
      if (std::abs(heights[i] - usual) <= 0.3) continue;
      if (off++ == 0)
        ADD_FAILURE() << name << " frame " << frames[i] << ": sensor " << heights[i] << " m above the ground, not "
                      << usual;
    }
    EXPECT_EQ(off, 0U) << name << ": frames whose ground is not the drive's";
  }
}

}  // namespace
}  // namespace swicp::sim::test
