// The readers on the real files in ../shared/data (skipped when that folder is absent). Expected values
// are the published properties of the data (point counts, KITTI calibration, ground-truth values) or are
// recomputed here independently from the raw bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <unordered_set>

#include "swicp/core/label_map.hpp"
#include "swicp/io/sequence.hpp"
#include "shared_data.hpp"

namespace {

namespace fs = std::filesystem;
using swicp::io::Sequence;

const fs::path& kData = swicp::test::kSharedData;

std::vector<char> rawBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(RealData, FirstKittiScanHas124668PointsInSaneRanges) {
  SWICP_REQUIRE_SHARED_DATA("kitti_hdl64_6frames/sequences/00");
  const Sequence seq = Sequence::open(kData / "kitti_hdl64_6frames/sequences/00");
  EXPECT_EQ(seq.layout(), swicp::io::Layout::kitti);
  EXPECT_EQ(seq.size(), 6U);
  EXPECT_FALSE(seq.hasLabels());
  EXPECT_FALSE(seq.groundTruth().has_value()) << "this folder deliberately ships without poses";
  EXPECT_EQ(seq.times().size(), 6U);
  swicp::io::ReadStats stats;
  const swicp::io::Scan scan = seq.readScan(0, &stats);
  EXPECT_EQ(scan.size(), 124668U);
  EXPECT_EQ(stats.non_finite_dropped, 0U);
  // HDL-64E: range <= 120 m, remission in [0, 1]; mounted 1.73 m above the road, so the ground ring
  // puts the 10th z-percentile between -2.2 and -1.5 m.
  std::vector<float> z;
  for (const auto& p : scan) {
    ASSERT_LE(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 120.0F);
    ASSERT_GE(p.intensity, 0.0F);
    ASSERT_LE(p.intensity, 1.0F);
    ASSERT_EQ(p.label, 0U);
    ASSERT_EQ(p.probability, 1.0F);
    z.push_back(p.z);
  }
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 10), z.end());
  EXPECT_GT(z[z.size() / 10], -2.2F);
  EXPECT_LT(z[z.size() / 10], -1.5F);
}

TEST(RealData, KittiCalibTrIsThePublishedSequence00Value) {
  SWICP_REQUIRE_SHARED_DATA("kitti_hdl64_6frames/sequences/00/calib.txt");
  const Eigen::Isometry3d Tr = swicp::io::readCalibTr(kData / "kitti_hdl64_6frames/sequences/00/calib.txt");
  Eigen::Matrix<double, 3, 4> expected;
  expected << 4.276802385584e-04, -9.999672484946e-01, -8.084491683471e-03, -1.198459927713e-02, -7.210626507497e-03,
      8.081198471645e-03, -9.999413164504e-01, -5.403984729748e-02, 9.999738645903e-01, 4.859485810390e-04,
      -7.206933692422e-03, -2.921968648686e-01;
  EXPECT_TRUE(Tr.matrix().topRows<3>().isApprox(expected, 1e-15));
  const auto seq = Sequence::open(kData / "kitti_hdl64_6frames/sequences/00");
  ASSERT_TRUE(seq.calibTr().has_value());
  EXPECT_TRUE(seq.calibTr()->isApprox(Tr, 0.0));
}

TEST(RellisFrame, Has131072PointsAndTheLabelHistogramOfTheRawFile) {
  SWICP_REQUIRE_SHARED_DATA("rellis3d_frame104/sequences/00000");
  const fs::path dir = kData / "rellis3d_frame104/sequences/00000";
  const Sequence seq = Sequence::open(dir);
  EXPECT_EQ(seq.ontology(), "rellis3d") << "velodyne/ + labels/ repacking, recognised by the folder name";
  ASSERT_EQ(seq.size(), 1U);
  EXPECT_EQ(seq.frameName(0), "000104");
  const swicp::io::Scan scan = seq.readScan(0);
  ASSERT_EQ(scan.size(), 131072U) << "64 x 2048 Ouster OS1-64; no-return points are (0, 0, 0), finite, kept";

  std::map<std::uint32_t, std::size_t> from_reader;
  for (const auto& p : scan) ++from_reader[p.label];
  const std::vector<char> bytes = rawBytes(dir / "labels/000104.label");
  ASSERT_EQ(bytes.size(), 4U * 131072U);
  std::map<std::uint32_t, std::size_t> from_bytes;
  for (std::size_t i = 0; i < bytes.size(); i += 4) {
    const auto b = [&](std::size_t k) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + k])); };
    const std::uint32_t word = b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;  // little-endian uint32
    ++from_bytes[word & 0xFFFFU];
  }
  EXPECT_EQ(from_reader, from_bytes);
  const auto map = swicp::LabelMap::builtin("rellis3d");
  std::set<std::string> names;
  for (const auto& [id, count] : from_reader) {
    const auto* info = map.byId(id);
    ASSERT_NE(info, nullptr) << "id " << id << " is not a RELLIS-3D class";
    names.insert(info->name);
  }
  EXPECT_EQ(names.size(), 9U) << "void, grass, tree, person, fence, bush, concrete, puddle, mud";
}

TEST(SemanticKittiTiny, LabelsDecodeToTheSixIdsAndPointsOccurInTheFullScan) {
  SWICP_REQUIRE_SHARED_DATA("semantickitti_tiny50/sequences/00");
  const Sequence tiny = Sequence::open(kData / "semantickitti_tiny50/sequences/00");
  EXPECT_EQ(tiny.ontology(), "semantickitti");
  ASSERT_TRUE(tiny.hasLabels());
  const swicp::io::Scan scan = tiny.readScan(0);
  ASSERT_EQ(scan.size(), 50U);
  std::set<std::uint32_t> ids;
  for (const auto& p : scan) ids.insert(p.label);
  EXPECT_EQ(ids, (std::set<std::uint32_t>{0, 50, 52, 70, 71, 80}));
  const auto map = swicp::LabelMap::builtin("semantickitti");
  EXPECT_EQ(map.byId(50)->name, "building");
  EXPECT_EQ(map.byId(70)->name, "vegetation");

  SWICP_REQUIRE_SHARED_DATA("kitti_hdl64_6frames/sequences/00/velodyne/000000.bin");
  const std::vector<char> full = rawBytes(kData / "kitti_hdl64_6frames/sequences/00/velodyne/000000.bin");
  std::unordered_set<std::string> records;
  for (std::size_t i = 0; i + 16 <= full.size(); i += 16) records.emplace(full.data() + i, 16);
  for (const auto& p : scan) {
    char record[16];
    const float values[4] = {p.x, p.y, p.z, p.intensity};
    std::memcpy(record, values, sizeof(record));
    EXPECT_EQ(records.count(std::string(record, 16)), 1U) << p.x << " " << p.y << " " << p.z;
  }
}

TEST(KittiGroundTruth, Sequence00Has4541PosesAndAllElevenParse) {
  SWICP_REQUIRE_SHARED_DATA("kitti_gt_poses/00.txt");
  const auto poses = swicp::io::readKittiPoses(kData / "kitti_gt_poses/00.txt");
  ASSERT_EQ(poses.size(), 4541U);
  EXPECT_TRUE(poses[0].isApprox(Eigen::Isometry3d::Identity(), 1e-6)) << "KITTI trajectories start at identity";
  EXPECT_DOUBLE_EQ(poses[1].matrix()(2, 3), 8.586941e-01) << "line 2 ends in 8.586941e-01";
  EXPECT_DOUBLE_EQ(poses[1].matrix()(0, 3), -4.690294e-02);
  std::size_t total = 0;
  for (int s = 0; s <= 10; ++s) {
    char name[16];
    std::snprintf(name, sizeof(name), "%02d.txt", s);
    total += swicp::io::readKittiPoses(kData / "kitti_gt_poses" / name).size();
  }
  EXPECT_EQ(total, 23201U) << "KITTI odometry 00-10";
}

}  // namespace
