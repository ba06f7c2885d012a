// The table, JSON and SVG writers: content that a reader relies on, never NaN.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "swicp/eval/report.hpp"
#include "swicp/eval/svg_plot.hpp"
#include "trajectories.hpp"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("swicp_eval_" + std::to_string(::getpid()) + "_" + name);
}

TEST(Report, ShortRunSaysNoSegmentAndWritesNullsNotNaN) {
  const auto gt = swicp::test::integrate(6, swicp::test::yawStep(0, 0.86));
  const auto report = swicp::eval::evaluate(gt, gt);
  const std::string table = swicp::eval::formatTable(report);
  EXPECT_THAT(table, HasSubstr("no segment >= 100 m"));
  EXPECT_THAT(table, HasSubstr("(5 pairs)"));
  const std::string json = swicp::eval::toJson(report);
  EXPECT_THAT(json, HasSubstr("\"has_segments\": false"));
  EXPECT_THAT(json, HasSubstr("\"translation_percent\": null"));
  EXPECT_THAT(json, HasSubstr("\"message\": \"no segment >= 100 m\""));
  EXPECT_THAT(json, Not(HasSubstr("nan")));
  EXPECT_THAT(json, Not(HasSubstr("inf")));
}

TEST(Report, LongRunTableHasPerLengthRowsAndJsonHasCounts) {
  const auto gt = swicp::test::curvyDrive(1200, 1.0);
  const auto est = swicp::test::integrate(1200, swicp::test::yawStep(0, 1.01));
  const auto report = swicp::eval::evaluate(gt, est);
  const std::string table = swicp::eval::formatTable(report);
  EXPECT_THAT(table, HasSubstr("segments      " + std::to_string(report.kitti.segment_count)));
  EXPECT_THAT(table, HasSubstr("length [m]  segments"));
  const std::string json = swicp::eval::toJson(report);
  EXPECT_THAT(json, HasSubstr("\"segment_count\": " + std::to_string(report.kitti.segment_count)));
  EXPECT_THAT(json, HasSubstr("\"length_m\": 800"));
  EXPECT_THAT(json, HasSubstr("\"pairs\": 1199"));
}

TEST(Report, PoolingIsSegmentWeightedNotAMeanOfSequences) {
  // Sequence A: 1600 frames of 0.5 m with 1 % drift; B: 600 frames with 3 % drift. A has many more
  // segments, so the pooled translation error must be their segment-weighted mean, far below (1+3)/2.
  const auto gt_a = swicp::test::integrate(1600, swicp::test::yawStep(0, 0.5));
  const auto est_a = swicp::test::integrate(1600, swicp::test::yawStep(0, 0.505));
  const auto gt_b = swicp::test::integrate(600, swicp::test::yawStep(0, 0.5));
  const auto est_b = swicp::test::integrate(600, swicp::test::yawStep(0, 0.515));
  const auto a = swicp::eval::evaluate(gt_a, est_a);
  const auto b = swicp::eval::evaluate(gt_b, est_b);
  const auto pooled = swicp::eval::pool({a, b});
  const double na = static_cast<double>(a.kitti.segment_count);
  const double nb = static_cast<double>(b.kitti.segment_count);
  ASSERT_GT(na, 3 * nb);
  EXPECT_EQ(pooled.pooled.segment_count, a.kitti.segment_count + b.kitti.segment_count);
  EXPECT_NEAR(pooled.pooled.translation_percent,
              (na * a.kitti.translation_percent + nb * b.kitti.translation_percent) / (na + nb), 1e-9);
  EXPECT_LT(pooled.pooled.translation_percent, 0.5 * (a.kitti.translation_percent + b.kitti.translation_percent) - 0.3);
  const std::string json = swicp::eval::toJson(pooled);
  EXPECT_THAT(json, HasSubstr("\"pooled\": {"));
  EXPECT_THAT(json, HasSubstr("\"segment_count\": " + std::to_string(pooled.pooled.segment_count)));
  EXPECT_THAT(swicp::eval::formatTable(pooled), HasSubstr("pooled over 2 sequences"));
}

TEST(Report, JsonNumbersAndStringsAreValidJson) {
  EXPECT_EQ(swicp::eval::jsonNumber(std::nan("")), "null");
  EXPECT_EQ(swicp::eval::jsonNumber(1.0 / 0.0), "null");
  EXPECT_EQ(swicp::eval::jsonNumber(0.25), "0.25");
  EXPECT_EQ(swicp::eval::jsonString("a\"b\\c\nd"), "\"a\\\"b\\\\c\\nd\"");
}

TEST(Svg, PlotsTheTwoHorizontalAxesWithGridAndLegend) {
  const auto gt = swicp::test::curvyDrive(300, 1.0);  // camera frame: x right, y down, z forward
  const auto est = swicp::test::integrate(300, swicp::test::yawStep(0.001, 1.0));
  const auto file = tempFile("plot.svg");
  swicp::eval::writeTrajectorySvg(file, gt, est);
  const std::string svg = slurp(file);
  std::filesystem::remove(file);
  EXPECT_THAT(svg, HasSubstr("<svg"));
  EXPECT_THAT(svg, HasSubstr("x [m]"));
  EXPECT_THAT(svg, HasSubstr("z [m]")) << "y (vertical) varies least and is dropped";
  EXPECT_THAT(svg, HasSubstr("ground truth"));
  EXPECT_THAT(svg, HasSubstr("estimate"));
  std::size_t polylines = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
  EXPECT_EQ(polylines, 2U);
  EXPECT_THAT(svg, Not(HasSubstr("nan")));
}

}  // namespace
