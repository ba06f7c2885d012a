#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/output/frames_csv.hpp"

namespace {

std::vector<std::string> linesOf(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(FramesCsv, HeaderHasOneColumnPerCategoryAndRowsMatch) {
  // Unique per process: two builds' suites may run at once on one machine.
  const auto file =
      std::filesystem::temp_directory_path() / ("swicp_test_frames_" + std::to_string(::getpid()) + ".csv");
  swicp::output::FramesCsvWriter writer;
  writer.open(file);
  swicp::odometry::FrameResult r;
  r.frame = 7;
  r.points_in = 100;
  r.points_used = 50;
  r.correspondences = 40;
  r.iterations = 3;
  r.category_weight_mass[0] = 12.5;
  r.fallback = true;
  r.reason = swicp::odometry::FallbackReason::degenerate;
  r.degenerate = true;
  r.cpu_ms = 4.25;
  r.elevation.pairs = 3;
  r.translation_sigma = std::numeric_limits<double>::infinity();
  r.registration_voxel = 0.75;
  writer.append(r);
  const auto lines = linesOf(file);  // readable while the writer is still open: rows are flushed
  ASSERT_EQ(lines.size(), 2U);
  const auto header = swicp::splitList(lines[0]);
  const auto row = swicp::splitList(lines[1]);
  EXPECT_EQ(header.size(), 5U + swicp::kCategoryCount + 18U);
  // New columns go after cpu_ms, so readers by column position keep working.
  EXPECT_EQ(header[5 + swicp::kCategoryCount + 8], "cpu_ms");
  EXPECT_EQ(header[5 + swicp::kCategoryCount + 9], "recovered");
  EXPECT_EQ(header[5 + swicp::kCategoryCount + 10], "hypothesis");
  EXPECT_EQ(header[header.size() - 3], "elevation_pairs");
  EXPECT_EQ(header[header.size() - 2], "translation_sigma_m");
  EXPECT_EQ(header.back(), "registration_voxel_m");
  EXPECT_EQ(header[5], "weight_structure");
  EXPECT_EQ(header[5 + swicp::kCategoryCount - 1], "weight_void");
  ASSERT_EQ(row.size(), header.size());
  EXPECT_EQ(row[0], "7");
  EXPECT_EQ(row[5], "12.5");
  EXPECT_EQ(row[5 + swicp::kCategoryCount + 1], "1");
  EXPECT_EQ(row[5 + swicp::kCategoryCount + 2], "degenerate");
  EXPECT_EQ(row[5 + swicp::kCategoryCount + 8], "4.250");
  EXPECT_EQ(row[5 + swicp::kCategoryCount + 9], "0");
  EXPECT_EQ(row[5 + swicp::kCategoryCount + 10], "prediction");
  EXPECT_EQ(row[row.size() - 3], "3");    // elevation_pairs
  EXPECT_EQ(row[row.size() - 2], "inf");  // a free direction: no bound, not a misleading 0
  EXPECT_EQ(row.back(), "0.75");
  std::filesystem::remove(file);
}

// The weight stages' reported state (e.g. adaptive class weights) follows the fixed columns, by name.
TEST(FramesCsv, ReportedStateGetsAColumnPerNameAndAnEmptyCellWhenAFrameLacksIt) {
  const auto file =
      std::filesystem::temp_directory_path() / ("swicp_test_frames_state_" + std::to_string(::getpid()) + ".csv");
  swicp::output::FramesCsvWriter writer;
  writer.open(file, {"adaptive.lambda_structure", "adaptive.lambda_vegetation"});
  swicp::odometry::FrameResult r;
  r.weight_state = {{"adaptive.lambda_vegetation", 0.25}, {"adaptive.lambda_structure", 1.5}};
  writer.append(r);
  r.weight_state = {{"adaptive.lambda_structure", 2.0}};
  writer.append(r);
  const auto lines = linesOf(file);
  ASSERT_EQ(lines.size(), 3U);
  EXPECT_TRUE(lines[0].ends_with(",registration_voxel_m,adaptive.lambda_structure,adaptive.lambda_vegetation"))
      << lines[0];
  EXPECT_TRUE(lines[1].ends_with(",0,1.5,0.25")) << lines[1];
  EXPECT_TRUE(lines[2].ends_with(",0,2,")) << lines[2];
  std::filesystem::remove(file);
}

TEST(FramesCsv, UnwritableFolderIsAnError) {
  swicp::output::FramesCsvWriter writer;
  EXPECT_THROW(writer.open("/nonexistent_dir_swicp/frames.csv"), swicp::Error);
}

}  // namespace
