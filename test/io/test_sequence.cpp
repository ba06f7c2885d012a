// Sequence folders: layout detection, sidecars, frame numbering and the structural errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "swicp/io/sequence.hpp"
#include "temp_dir.hpp"

namespace {

using swicp::io::Layout;
using swicp::io::Scan;
using swicp::io::Sequence;
using swicp::test::errorOf;
using ::testing::HasSubstr;

class SequenceFolder : public swicp::test::TempDirTest {
 protected:
  static Scan scanOf(std::size_t frame, std::size_t n) {
    Scan scan;
    for (std::size_t i = 0; i < n; ++i) {
      scan.push_back(swicp::ScanPoint(static_cast<float>(frame), static_cast<float>(i), 1.0F, 0.5F));
    }
    return scan;
  }
  /// Frame f has 4 + f points; label word of point i is (instance 7 << 16) | (40 + i).
  void writeKittiFrames(const std::filesystem::path& dir, const std::vector<int>& frames, bool sidecars) {
    for (const int f : frames) {
      char name[16];
      std::snprintf(name, sizeof(name), "%06d", f);
      const std::size_t n = 4 + static_cast<std::size_t>(f);
      swicp::io::writeKittiBin(dir / "velodyne" / (std::string(name) + ".bin"), scanOf(static_cast<std::size_t>(f), n));
      if (!sidecars) continue;
      std::vector<std::uint32_t> labels;
      std::vector<float> probs, times;
      for (std::size_t i = 0; i < n; ++i) {
        labels.push_back(7U << 16 | static_cast<std::uint32_t>(40 + i));
        probs.push_back(0.25F);
        times.push_back(0.01F * static_cast<float>(i));
      }
      swicp::io::writeLabels(dir / "labels" / (std::string(name) + ".label"), labels);
      swicp::io::writeProbabilities(dir / "probs" / (std::string(name) + ".bin"), probs);
      swicp::io::writePointTimes(dir / "point_times" / (std::string(name) + ".bin"), times);
    }
  }
  static swicp::io::Trajectory straightLine(std::size_t n) {
    swicp::io::Trajectory poses;
    for (std::size_t i = 0; i < n; ++i) {
      poses.push_back(Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.8 * static_cast<double>(i))));
    }
    return poses;
  }
};

TEST_F(SequenceFolder, KittiLayoutWithAllSidecars) {
  writeKittiFrames(dir_, {0, 1, 2}, true);
  swicp::io::writeKittiPoses(path("poses.txt"), straightLine(3));
  swicp::io::writeCalib(path("calib.txt"), Eigen::Isometry3d(Eigen::Translation3d(0.1, 0.2, 0.3)));
  swicp::io::writeTimes(path("times.txt"), {0.0, 0.1, 0.2});
  const Sequence seq = Sequence::open(dir_);
  EXPECT_EQ(seq.layout(), Layout::kitti);
  EXPECT_EQ(seq.ontology(), "semantickitti");
  ASSERT_EQ(seq.size(), 3U);
  EXPECT_EQ(seq.frameName(2), "000002");
  EXPECT_TRUE(seq.hasLabels());
  ASSERT_TRUE(seq.groundTruth().has_value());
  EXPECT_NEAR(seq.groundTruth()->at(2).translation().z(), 1.6, 1e-12);
  ASSERT_TRUE(seq.calibTr().has_value());
  EXPECT_NEAR(seq.calibTr()->translation().y(), 0.2, 1e-12);
  EXPECT_EQ(seq.times(), (std::vector<double>{0.0, 0.1, 0.2}));
  const Scan scan = seq.readScan(2);
  ASSERT_EQ(scan.size(), 6U);
  EXPECT_EQ(scan[5].x, 2.0F);
  EXPECT_EQ(scan[5].label, 45U) << "semantic id only: the instance bits are masked";
  EXPECT_EQ(scan[5].probability, 0.25F);
  EXPECT_FLOAT_EQ(scan[5].time, 0.05F);
}

TEST_F(SequenceFolder, NonFinitePointIsDroppedTogetherWithItsLabel) {
  writeKittiFrames(dir_, {0}, true);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  writeRaw(path("velodyne/000000.bin"), std::vector<float>{0, 0, 1, 0, nan, 1, 1, 0, 0, 2, 1, 0, 0, 3, 1, 0});
  swicp::io::ReadStats stats;
  const Scan scan = Sequence::open(dir_).readScan(0, &stats);
  EXPECT_EQ(stats.points_in_file, 4U);
  EXPECT_EQ(stats.non_finite_dropped, 1U);
  ASSERT_EQ(scan.size(), 3U);
  EXPECT_EQ(scan[0].label, 40U);
  EXPECT_EQ(scan[1].label, 42U) << "point 1 (label 41) was dropped, the rest keep their own labels";
  EXPECT_EQ(scan[2].y, 3.0F);
}

TEST_F(SequenceFolder, UnlabeledScansLoadAsVoidWithProbabilityOne) {
  writeKittiFrames(dir_, {0, 1}, false);
  const Sequence seq = Sequence::open(dir_);
  EXPECT_FALSE(seq.hasLabels());
  EXPECT_FALSE(seq.groundTruth().has_value());
  EXPECT_TRUE(seq.times().empty());
  for (const auto& p : seq.readScan(1)) {
    EXPECT_EQ(p.label, 0U);
    EXPECT_EQ(p.probability, 1.0F);
  }
}

TEST_F(SequenceFolder, RellisLayoutIsDetected) {
  swicp::io::writeKittiBin(path("os1_cloud_node_kitti_bin/000010.bin"), scanOf(0, 3));
  swicp::io::writeKittiBin(path("os1_cloud_node_kitti_bin/000011.bin"), scanOf(1, 3));
  swicp::io::writeLabels(path("os1_cloud_node_semantickitti_label_id/000010.label"), {3, 4, 19});
  swicp::io::writeLabels(path("os1_cloud_node_semantickitti_label_id/000011.label"), {1, 1, 1});
  writeText(path("calib.txt"), "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");  // RELLIS calib: camera only, no Tr
  const Sequence seq = Sequence::open(dir_);
  EXPECT_EQ(seq.layout(), Layout::rellis);
  EXPECT_EQ(seq.ontology(), "rellis3d");
  EXPECT_FALSE(seq.calibTr().has_value());
  EXPECT_EQ(seq.frameNumber(0), 10U);
  EXPECT_EQ(seq.readScan(0)[2].label, 19U);
}

TEST_F(SequenceFolder, PcdFolderAndOntologyOverride) {
  Scan scan = scanOf(0, 5);
  scan[3].label = 252;
  swicp::io::writePcdScan(path("scan_000000.pcd"), scan);
  swicp::io::writePcdScan(path("scan_000001.pcd"), scanOf(1, 2));
  const Sequence seq = Sequence::open(dir_, {std::string("rellis3d")});
  EXPECT_EQ(seq.layout(), Layout::pcd);
  EXPECT_EQ(seq.ontology(), "rellis3d");
  ASSERT_EQ(seq.size(), 2U);
  EXPECT_EQ(seq.readScan(0)[3].label, 252U);
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(dir_, {std::string("kitti360")}); }), HasSubstr("unknown ontology"));
}

TEST_F(SequenceFolder, GapInFrameNumbersNamesTheMissingFrame) {
  writeKittiFrames(dir_, {0, 1, 3}, false);
  const std::string message = errorOf([&] { (void)Sequence::open(dir_); });
  EXPECT_THAT(message, HasSubstr("frame 000002 is missing (between 000001.bin and 000003.bin)"));
}

TEST_F(SequenceFolder, DuplicateFrameNumberIsAnError) {
  writeKittiFrames(dir_, {0, 1}, false);
  swicp::io::writeKittiBin(path("velodyne/1.bin"), scanOf(1, 2));
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(dir_); }), HasSubstr("duplicate frame number 1"));
}

TEST_F(SequenceFolder, MissingFoldersAndFilesAreNamed) {
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(path("nowhere")); }),
              HasSubstr(path("nowhere").string() + ": sequence folder does not exist"));
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(dir_); }), HasSubstr("not a sequence folder"));
  std::filesystem::create_directories(path("velodyne"));
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(dir_); }), HasSubstr("no *.bin scans"));
  writeKittiFrames(dir_, {0, 1}, true);
  std::filesystem::remove(path("labels/000001.label"));
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(dir_); }),
              HasSubstr(path("labels/000001.label").string() + ": missing"));
}

TEST_F(SequenceFolder, LabelCountMismatchSurfacesOnRead) {
  writeKittiFrames(dir_, {0}, true);
  swicp::io::writeLabels(path("labels/000000.label"), {1, 2, 3});
  const Sequence seq = Sequence::open(dir_);
  EXPECT_THAT(errorOf([&] { (void)seq.readScan(0); }), HasSubstr("holds 3 labels but the scan has 4 points"));
}

TEST_F(SequenceFolder, PosesMatchFramesByCountOrByFrameNumber) {
  writeKittiFrames(dir_, {2, 3}, false);
  swicp::io::writeKittiPoses(path("poses.txt"), straightLine(5));  // the full sequence 0..4
  const Sequence seq = Sequence::open(dir_);
  ASSERT_TRUE(seq.groundTruth().has_value());
  ASSERT_EQ(seq.groundTruth()->size(), 2U);
  EXPECT_NEAR(seq.groundTruth()->at(0).translation().z(), 1.6, 1e-12) << "frame 2 takes line 3";
  swicp::io::writeKittiPoses(path("poses.txt"), straightLine(3));  // neither 2 lines nor covering frame 3
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(dir_); }), HasSubstr("has 3 entries but the folder has 2 scans"));
}

TEST_F(SequenceFolder, KittiCalibWithoutTrIsAnError) {
  writeKittiFrames(dir_, {0}, false);
  writeText(path("calib.txt"), "P0: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  EXPECT_THAT(errorOf([&] { (void)Sequence::open(dir_); }), HasSubstr("no 'Tr:' line"));
}

}  // namespace
