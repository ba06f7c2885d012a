// Scan, label, probability and point-time files: round trips and every kind of malformed input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "swicp/io/scan_io.hpp"
#include "temp_dir.hpp"

namespace {

using swicp::io::Scan;
using swicp::test::errorOf;
using ::testing::HasSubstr;

class ScanIo : public swicp::test::TempDirTest {};

Scan makeScan(std::size_t n) {
  Scan scan;
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = static_cast<float>(i);
    swicp::ScanPoint p(1.5F * f - 3.0F, -0.25F * f, 0.125F * f + 0.1F, f / static_cast<float>(n),
                       static_cast<std::uint32_t>((i % 4) << 16 | (40 + i % 3)),
                       0.5F + 0.5F * f / static_cast<float>(n));
    p.time = 0.001F * f;
    scan.push_back(p);
  }
  return scan;
}

TEST_F(ScanIo, BinRoundTripKeepsEveryCoordinateBitExact) {
  const Scan scan = makeScan(37);
  swicp::io::writeKittiBin(path("a.bin"), scan);
  EXPECT_EQ(std::filesystem::file_size(path("a.bin")), 37U * 16U);
  swicp::io::ReadStats stats;
  const Scan back = swicp::io::readKittiBin(path("a.bin"), &stats);
  ASSERT_EQ(back.size(), scan.size());
  EXPECT_EQ(stats.points_in_file, 37U);
  EXPECT_EQ(stats.non_finite_dropped, 0U);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    EXPECT_EQ(back[i].x, scan[i].x);
    EXPECT_EQ(back[i].y, scan[i].y);
    EXPECT_EQ(back[i].z, scan[i].z);
    EXPECT_EQ(back[i].intensity, scan[i].intensity);
    EXPECT_EQ(back[i].label, 0U) << "a scan without a label file is unlabeled (id 0)";
    EXPECT_EQ(back[i].probability, 1.0F);
    EXPECT_EQ(back[i].time, 0.0F);
  }
  EXPECT_EQ(back.width, 37U);
  EXPECT_EQ(back.height, 1U);
  EXPECT_TRUE(back.is_dense);
}

TEST_F(ScanIo, SidecarsRoundTrip) {
  const Scan scan = makeScan(11);
  swicp::io::writeLabels(path("a.label"), swicp::io::labelsOf(scan));
  swicp::io::writeProbabilities(path("p.bin"), swicp::io::probabilitiesOf(scan));
  swicp::io::writePointTimes(path("t.bin"), swicp::io::timesOf(scan));
  EXPECT_EQ(swicp::io::readLabels(path("a.label"), 11), swicp::io::labelsOf(scan)) << "instance bits are kept";
  EXPECT_EQ(swicp::io::readProbabilities(path("p.bin"), 11), swicp::io::probabilitiesOf(scan));
  EXPECT_EQ(swicp::io::readPointTimes(path("t.bin"), 11), swicp::io::timesOf(scan));
}

TEST_F(ScanIo, TruncatedBinIsRejectedWithFileName) {
  writeRaw(path("cut.bin"), std::vector<char>(16 * 5 + 7, 0));
  const std::string message = errorOf([&] { (void)swicp::io::readKittiBin(path("cut.bin")); });
  EXPECT_THAT(message, HasSubstr(path("cut.bin").string()));
  EXPECT_THAT(message, HasSubstr("not a multiple of 16"));
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
}

TEST_F(ScanIo, EmptyAndMissingBinAreRejected) {
  writeRaw(path("empty.bin"), std::vector<char>{});
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiBin(path("empty.bin")); }), HasSubstr("empty scan file"));
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiBin(path("nope.bin")); }),
              HasSubstr(path("nope.bin").string() + ": no such file"));
}

TEST_F(ScanIo, NonFinitePointsAreDroppedAndCounted) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  writeRaw(path("nf.bin"),
           std::vector<float>{1, 2, 3, 0.5F, nan, 0, 0, 0, 4, 5, 6, 0.25F, 7, -inf, 8, 0, 9, 10, 11, nan});
  swicp::io::ReadStats stats;
  const Scan scan = swicp::io::readKittiBin(path("nf.bin"), &stats);
  EXPECT_EQ(stats.points_in_file, 5U);
  EXPECT_EQ(stats.non_finite_dropped, 3U) << "NaN x, -inf y and NaN remission";
  ASSERT_EQ(scan.size(), 2U);
  EXPECT_EQ(scan[0].x, 1.0F);
  EXPECT_EQ(scan[1].x, 4.0F);
  EXPECT_EQ(scan[1].intensity, 0.25F);
  EXPECT_TRUE(scan.is_dense);
}

TEST_F(ScanIo, ScanOfOnlyNonFinitePointsIsAnError) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  writeRaw(path("allnan.bin"), std::vector<float>{nan, 0, 0, 0, 0, nan, 0, 0});
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readKittiBin(path("allnan.bin")); }),
              HasSubstr("all 2 points have non-finite coordinates"));
}

TEST_F(ScanIo, LabelCountMismatchNamesFileAndCounts) {
  writeRaw(path("x.label"), std::vector<std::uint32_t>(9, 40));
  const std::string message = errorOf([&] { (void)swicp::io::readLabels(path("x.label"), 10); });
  EXPECT_THAT(message, HasSubstr(path("x.label").string()));
  EXPECT_THAT(message, HasSubstr("holds 9 labels but the scan has 10 points"));
  writeRaw(path("odd.label"), std::vector<char>(10, 0));
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readLabels(path("odd.label"), 2); }), HasSubstr("not a multiple of 4"));
}

TEST_F(ScanIo, ProbabilityOutOfRangeNamesByteOffset) {
  writeRaw(path("p.bin"), std::vector<float>{0.1F, 1.0F, 0.0F, 1.5F, 0.2F});
  const std::string message = errorOf([&] { (void)swicp::io::readProbabilities(path("p.bin"), 5); });
  EXPECT_THAT(message, HasSubstr(path("p.bin").string() + "@12: probability of point 3"));
  writeRaw(path("n.bin"), std::vector<float>{0.1F, std::numeric_limits<float>::quiet_NaN()});
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readProbabilities(path("n.bin"), 2); }), HasSubstr("@4:"));
  writeRaw(path("neg.bin"), std::vector<float>{-0.01F});
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readProbabilities(path("neg.bin"), 1); }), HasSubstr("@0:"));
}

TEST_F(ScanIo, NonFinitePointTimeNamesByteOffset) {
  writeRaw(path("t.bin"), std::vector<float>{0.0F, 0.01F, std::numeric_limits<float>::infinity()});
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readPointTimes(path("t.bin"), 3); }), HasSubstr("@8: time of point 2"));
}

TEST_F(ScanIo, WritersRefuseWhatReadersWouldReject) {
  Scan scan = makeScan(3);
  scan[1].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(errorOf([&] { swicp::io::writeKittiBin(path("w.bin"), scan); }), HasSubstr("point 1"));
  EXPECT_THAT(errorOf([&] { swicp::io::writeKittiBin(path("w.bin"), Scan{}); }), HasSubstr("empty scan"));
  EXPECT_THAT(errorOf([&] {
                swicp::io::writeProbabilities(path("w.bin"), {0.5F, 1.01F});
              }),
              HasSubstr("outside [0, 1]"));
}

TEST_F(ScanIo, PcdRoundTripKeepsAllFields) {
  const Scan scan = makeScan(20);
  swicp::io::writePcdScan(path("s.pcd"), scan);
  const Scan back = swicp::io::readPcdScan(path("s.pcd"));
  ASSERT_EQ(back.size(), scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    EXPECT_EQ(back[i].x, scan[i].x);
    EXPECT_EQ(back[i].label, scan[i].label);
    EXPECT_EQ(back[i].probability, scan[i].probability);
    EXPECT_EQ(back[i].time, scan[i].time);
  }
}

TEST_F(ScanIo, AsciiPcdWithIntegerLabelAndNoProbabilityGetsDefaults) {
  writeText(path("a.pcd"),
            "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z label\nSIZE 4 4 4 2\nTYPE F F F U\nCOUNT 1 1 1 1\n"
            "WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"
            "1 2 3 50\nnan 0 0 70\n4 5 6 252\n");
  swicp::io::ReadStats stats;
  const Scan scan = swicp::io::readPcdScan(path("a.pcd"), &stats);
  ASSERT_EQ(scan.size(), 2U);
  EXPECT_EQ(stats.non_finite_dropped, 1U);
  EXPECT_EQ(scan[0].label, 50U);
  EXPECT_EQ(scan[1].label, 252U);
  EXPECT_EQ(scan[1].z, 6.0F);
  EXPECT_EQ(scan[0].probability, 1.0F);
  EXPECT_EQ(scan[0].intensity, 0.0F);
}

TEST_F(ScanIo, TruncatedBinaryPcdIsAnErrorNotACrash) {
  writeText(path("short.pcd"),
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\n12345678");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readPcdScan(path("short.pcd")); }), HasSubstr(path("short.pcd").string()));
  writeText(path("garbage.pcd"), "this is not a point cloud\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readPcdScan(path("garbage.pcd")); }), HasSubstr("not a readable PCD"));
}

TEST_F(ScanIo, PcdProbabilityOutOfRangeNamesPoint) {
  writeText(path("b.pcd"),
            "VERSION 0.7\nFIELDS x y z probability\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
            "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3 0.5\n1 2 3 2.5\n");
  EXPECT_THAT(errorOf([&] { (void)swicp::io::readPcdScan(path("b.pcd")); }),
              HasSubstr(path("b.pcd").string() + ": point 1 has probability"));
}

}  // namespace
