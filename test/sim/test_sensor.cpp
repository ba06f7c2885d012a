// Sensor models against what they imitate: the OS1-64's beam table against the real RELLIS-3D frame,
// the echo model against the datasheet's range and noise figures, and scans without point times.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "../shared_data.hpp"
#include "sim_fixture.hpp"
#include "swicp/io/scan_io.hpp"
#include "swicp/sim/sensor.hpp"

namespace swicp::sim::test {
namespace {

constexpr int kOusterRings = 64;
constexpr int kOusterColumns = 2048;

/// Median elevation (deg) of each ring of an organised Ouster frame written column by column, as
/// RELLIS-3D's scans are (64 beams of column 0, then column 1, ...); no-returns are zeros.
std::vector<float> ringElevations(const io::Scan& frame) {
  std::vector<float> out;
  for (int ring = 0; ring < kOusterRings; ++ring) {
    std::vector<float> elevations;
    for (int column = 0; column < kOusterColumns; ++column) {
      const auto& p = frame[static_cast<std::size_t>(column) * kOusterRings + ring];
      const float horizontal = std::hypot(p.x, p.y);
      if (horizontal + std::fabs(p.z) == 0.0F) continue;
      elevations.push_back(std::atan2(p.z, horizontal) * 180.0F / static_cast<float>(M_PI));
    }
    if (elevations.empty()) {
      out.push_back(NAN);
      continue;
    }
    std::nth_element(elevations.begin(), elevations.begin() + static_cast<std::ptrdiff_t>(elevations.size() / 2),
                     elevations.end());
    out.push_back(elevations[elevations.size() / 2]);
  }
  return out;
}

TEST(SimSensor, Os1BeamTableIsTheOneRellis3dWrites) {
  const auto path = swicp::test::kSharedData / "rellis3d_frame104/sequences/00000/velodyne/000104.bin";
  SWICP_REQUIRE_PATH(path);
  const io::Scan frame = io::readKittiBinAllRecords(path);
  ASSERT_EQ(frame.size(), static_cast<std::size_t>(kOusterRings * kOusterColumns));
  const std::vector<float> measured = ringElevations(frame);
  const SensorModel model = sensorModel("os1-64");
  ASSERT_EQ(model.elevations_deg.size(), measured.size());
  for (std::size_t ring = 0; ring < measured.size(); ++ring)
    EXPECT_NEAR(model.elevations_deg[ring], measured[ring], 0.006) << "ring " << ring;
}

TEST(SimSensor, EchoReachesTheDatasheetRangesAndNoise) {
  const SensorModel m = sensorModel("os1-64");
  ASSERT_GT(m.range_at_10pct, 0.0F);
  // Detected up to 40 m on a 10 % target, lost beyond; 120 m on 80 % by the datasheet, the lidar
  // equation's square-root law gives 40 * sqrt(8) = 113 m.
  EXPECT_GE(echoSnr(m, 0.1F, 1.0F, 39.9F), kEchoSnrThreshold);
  EXPECT_LT(echoSnr(m, 0.1F, 1.0F, 40.1F), kEchoSnrThreshold);
  EXPECT_GE(echoSnr(m, 0.8F, 1.0F, 113.0F), kEchoSnrThreshold);
  EXPECT_LT(echoSnr(m, 0.8F, 1.0F, 114.0F), kEchoSnrThreshold);
  // Oblique incidence weakens the echo like lower reflectivity.
  EXPECT_NEAR(echoSnr(m, 0.8F, 0.5F, 30.0F), echoSnr(m, 0.4F, 1.0F, 30.0F), 1e-3F);
  // Noise: the datasheet's three points, monotonic in between, clamped outside.
  EXPECT_NEAR(rangeSigmaAtSnr(12.0F), 0.10F, 1e-6F);
  EXPECT_NEAR(rangeSigmaAtSnr(100.0F), 0.03F, 1e-6F);
  EXPECT_NEAR(rangeSigmaAtSnr(250.0F), 0.015F, 1e-6F);
  EXPECT_FLOAT_EQ(rangeSigmaAtSnr(5.0F), 0.10F);
  EXPECT_FLOAT_EQ(rangeSigmaAtSnr(1e6F), 0.015F);
  float previous = rangeSigmaAtSnr(12.0F);
  for (float snr = 13.0F; snr < 300.0F; snr *= 1.1F) {
    const float sigma = rangeSigmaAtSnr(snr);
    EXPECT_LE(sigma, previous) << "SNR " << snr;
    previous = sigma;
  }
}

TEST(SimSensor, EchoModelShortensTheReachOnDarkVegetation) {
  // Off-road surfaces are mostly vegetation and soil of 10-45 % reflectivity, detected to 40-85 m. The
  // flat 120 m limit this model replaced left 1.6-1.9 % of an off-road sweep's returns beyond 60 m and
  // its farthest at 118-120 m (seed 12); the echo model 0.3 % and about 80 m.
  const Simulator sim(smallOptions("offroad", "os1-64", 1));
  const auto scan = sim.groundTruthScan(0);
  std::size_t returned = 0;
  std::size_t beyond_60m = 0;
  float farthest = 0.0F;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    if (scan.returned[i] == 0) continue;
    const float range = scan.cloud[i].getVector3fMap().norm();
    ++returned;
    beyond_60m += range > 60.0F ? 1 : 0;
    farthest = std::max(farthest, range);
  }
  EXPECT_GT(farthest, 20.0F);
  EXPECT_LT(farthest, 110.0F);
  EXPECT_LT(static_cast<double>(beyond_60m), 0.01 * static_cast<double>(returned)) << beyond_60m << " of " << returned;
}

TEST(SimSequence, SkewWithoutPointTimesWritesTheSameScansAndNoTimes) {
  const std::filesystem::path root = std::filesystem::temp_directory_path() / "swicp_test_no_point_times";
  std::filesystem::remove_all(root);
  SimOptions o = smallOptions("urban", "vlp32", 2);
  o.skew = true;
  simulateSequence(o, root / "with_times");
  o.point_times = false;
  simulateSequence(o, root / "without_times");
  EXPECT_TRUE(std::filesystem::exists(root / "with_times" / "point_times" / "000001.bin"));
  EXPECT_FALSE(std::filesystem::exists(root / "without_times" / "point_times"));
  for (const char* name : {"000000.bin", "000001.bin"}) {
    const io::Scan a = io::readKittiBin(root / "with_times" / "velodyne" / name);
    const io::Scan b = io::readKittiBin(root / "without_times" / "velodyne" / name);
    ASSERT_EQ(a.size(), b.size()) << name;
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(a[i].getVector3fMap(), b[i].getVector3fMap()) << name << " point " << i;
  }
  std::filesystem::remove_all(root);
}

}  // namespace
}  // namespace swicp::sim::test
