// "Possibly dynamic": the change test of the geometric pseudo-classes against the local map, on a
// simulated street with moving traffic whose ground truth says which points move.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <array>
#include <map>

#include "swicp/core/label_map.hpp"
#include "swicp/odometry/pipeline.hpp"
#include "swicp/odometry/pseudo_classes.hpp"
#include "swicp/odometry/scan_scale.hpp"
#include "swicp/sim/simulator.hpp"

namespace {

using swicp::odometry::Cloud;
using swicp::odometry::PseudoClassifier;

struct Tally {
  double moving = 0, said = 0, said_moving = 0, tested = 0, untrusted_frames = 0;
  std::map<std::string, int> false_by_class;
  [[nodiscard]] double precision() const { return said > 0 ? said_moving / said : 0.0; }
  [[nodiscard]] double recall() const { return moving > 0 ? said_moving / moving : 0.0; }
};

/// Runs the odometry on ground-truth scans and, before each frame from `first` on, the change test on
/// its map subset at the pose the pipeline would predict from the true motion.
Tally measureChanges(const std::string& scenario, std::uint64_t seed, std::size_t frames, std::size_t first) {
  swicp::sim::SimOptions options;
  options.scenario = scenario;
  options.frames = frames;
  options.seed = seed;
  options.predicted_labels = false;
  const swicp::sim::Simulator sim(options);
  const swicp::LabelMap labels = swicp::LabelMap::builtin("semantickitti");
  const PseudoClassifier classifier(labels);
  swicp::odometry::OdometryConfig config;
  swicp::odometry::OdometryPipeline pipeline(config, std::nullopt);
  swicp::odometry::FreeSpaceHistory history;
  Tally tally;
  for (std::size_t k = 0; k < frames; ++k) {
    const Cloud scan = sim.groundTruthScan(k).cloud;
    if (k >= first) {
      const auto scale = swicp::odometry::chooseScanScale(scan, config.odometry);
      Cloud subset = swicp::odometry::cropAndDownsample(scan, config.odometry.min_range, config.odometry.max_range,
                                                        scale.map_voxel);
      std::vector<std::uint32_t> truth;
      for (const auto& p : subset) truth.push_back(p.label);
      std::vector<bool> moving;
      for (const auto& p : subset)
        moving.push_back(labels.byId(swicp::semanticId(p.label)) != nullptr &&
                         labels.byId(swicp::semanticId(p.label))->moving);
      const Eigen::Isometry3d step = sim.lidarPose(k - 1).inverse() * sim.lidarPose(k);
      const auto count = classifier.classify(subset, scale.map_voxel,
                                             swicp::odometry::ChangeView{history.past(), pipeline.pose() * step});
      tally.tested += static_cast<double>(count.tested);
      tally.untrusted_frames += count.trusted ? 0 : 1;
      const std::uint32_t changed = classifier.classId(swicp::odometry::PseudoClass::changed);
      for (std::size_t i = 0; i < subset.size(); ++i) {
        const bool said = subset[i].label == changed;
        tally.moving += moving[i] ? 1 : 0;
        tally.said += said ? 1 : 0;
        tally.said_moving += said && moving[i] ? 1 : 0;
        if (said && !moving[i])
          tally.false_by_class[labels.byId(swicp::semanticId(truth[i])) ? labels.byId(swicp::semanticId(truth[i]))->name
                                                                        : "?"]++;
      }
    }
    pipeline.process(scan, k);
    history.remember(scan, pipeline.pose(), config.odometry.min_range, config.odometry.max_range,
                     0.1 * static_cast<double>(k));
  }
  std::printf(
      "%s seed %llu: moving points %.0f, marked %.0f, precision %.3f, recall %.3f, tested %.0f, "
      "untrusted frames %.0f\n",
      scenario.c_str(), static_cast<unsigned long long>(seed), tally.moving, tally.said, tally.precision(),
      tally.recall(), tally.tested, tally.untrusted_frames);
  for (auto& [n, c] : tally.false_by_class) std::printf("  false %s %d\n", n.c_str(), c);
  return tally;
}

// Seed 391 chose the look-back (free_space.hpp): precision 0.84, recall 0.45 of the moving points, most
// false marks on the simulator's outlier returns. The bounds leave 0.1 of margin.
/// A ring of returns at `range` m around the sensor, 0.2 deg apart, in 8 rows from -2 to +1.5 deg.
Cloud wallAround(double range) {
  Cloud cloud;
  for (int row = 0; row < 8; ++row) {
    const double elevation = (-2.0 + 0.5 * row) * M_PI / 180.0;
    for (int a = 0; a < 1800; ++a) {
      const double azimuth = (0.2 * a - 180.0) * M_PI / 180.0;
      swicp::ScanPoint p;
      p.x = static_cast<float>(range * std::cos(elevation) * std::cos(azimuth));
      p.y = static_cast<float>(range * std::cos(elevation) * std::sin(azimuth));
      p.z = static_cast<float>(range * std::sin(elevation));
      cloud.push_back(p);
    }
  }
  return cloud;
}

TEST(RangeImage, SaysHowFarTheRaysReachedAroundAPointsDirection) {
  const Eigen::Isometry3d pose(Eigen::Translation3d(5.0, -3.0, 1.0));
  const swicp::odometry::RangeImage image(wallAround(20.0), pose, 1.0, 100.0);
  for (const double azimuth_deg : {-179.9, -90.0, 0.0, 45.3, 179.9}) {
    SCOPED_TRACE(azimuth_deg);
    const double a = azimuth_deg * M_PI / 180.0;
    const Eigen::Vector3d direction(std::cos(a), std::sin(a), 0.0);
    const auto look = image.look(pose * (8.0 * direction));  // 8 m out, inside the 20 m ring
    ASSERT_TRUE(look.has_value());
    EXPECT_NEAR(look->point_range, 8.0, 1e-3);
    EXPECT_NEAR(look->nearest_return, 20.0, 1e-3);
  }
  // Straight up no ray returned: no evidence either way.
  EXPECT_FALSE(image.look(pose * Eigen::Vector3d(0.0, 0.0, 5.0)).has_value());
  // Returns outside [min_range, max_range] are not rays that reached anything.
  EXPECT_FALSE(swicp::odometry::RangeImage(wallAround(20.0), pose, 1.0, 10.0).look(pose * Eigen::Vector3d(8, 0, 0)));
}

TEST(FreeSpaceHistory, LooksHalfToOneLookBackIntoThePastOnceItHasTwoImages) {
  swicp::odometry::FreeSpaceHistory history(2.0);
  EXPECT_EQ(history.past(), nullptr);
  // 10 Hz frames; the image of frame k is a ring at 10 + k m, so its range says which frame it was.
  const auto frameOfPast = [&] { return history.past()->look(Eigen::Vector3d(5, 0, 0))->nearest_return - 10.0F; };
  for (int k = 0; k <= 35; ++k) {
    if (k > 0) {
      const float age = 0.1F * (static_cast<float>(k) - frameOfPast());
      if (k <= 10) {
        EXPECT_NEAR(age, 0.1F * static_cast<float>(k), 1e-4F) << "frame " << k;  // the first image, until a second
      } else {
        EXPECT_GE(age, 0.99F) << "frame " << k;
        EXPECT_LE(age, 2.01F) << "frame " << k;
      }
    }
    history.remember(wallAround(10.0 + k), Eigen::Isometry3d::Identity(), 1.0, 100.0, 0.1 * k);
  }
  history.clear();
  EXPECT_EQ(history.past(), nullptr);
}

TEST(PseudoChanges, ACarWhereTheEarlierRaysPassedIsMarkedAWallBehindThemIsNot) {
  const swicp::LabelMap labels = swicp::LabelMap::builtin("semantickitti");
  const PseudoClassifier classifier(labels);
  // The earlier scan saw a wall 30 m ahead over flat ground; now a box 1.5 m tall stands 12 m ahead.
  Cloud before, now;
  const auto add = [](Cloud& c, double x, double y, double z) {
    swicp::ScanPoint p;
    p.x = static_cast<float>(x), p.y = static_cast<float>(y), p.z = static_cast<float>(z);
    c.push_back(p);
  };
  for (double y = -10; y <= 10; y += 0.2) {
    for (double z = -1.7; z <= 3; z += 0.2) add(before, 30.0, y, z);
    for (double x = 2; x <= 30; x += 0.4) add(before, x, y, -1.7);
  }
  now = before;
  for (double y = -1; y <= 1; y += 0.2) {
    for (double z = -1.6; z <= -0.2; z += 0.2) add(now, 12.0, y, z);
  }
  const swicp::odometry::RangeImage image(before, Eigen::Isometry3d::Identity(), 1.0, 100.0);
  Cloud subset = swicp::odometry::voxelDownsample(now, 0.3);
  const auto count =
      classifier.classify(subset, 0.3, swicp::odometry::ChangeView{&image, Eigen::Isometry3d::Identity()});
  const std::uint32_t changed = classifier.classId(swicp::odometry::PseudoClass::changed);
  std::size_t box_marked = 0, box = 0, wall_marked = 0;
  for (const auto& p : subset) {
    const bool in_box = std::abs(p.x - 12.0F) < 0.1F && p.z > -1.3F;
    box += in_box ? 1 : 0;
    box_marked += in_box && p.label == changed ? 1 : 0;
    wall_marked += p.x > 29.0F && p.label == changed ? 1 : 0;
  }
  EXPECT_TRUE(count.trusted);
  ASSERT_GT(box, 10U);
  EXPECT_GT(box_marked, box / 2);
  EXPECT_EQ(wall_marked, 0U);
  EXPECT_EQ(labels.byId(changed)->category, swicp::Category::dynamic);
}

TEST(PseudoChanges, MovingTrafficIsMarkedAndTheStaticStreetIsNot) {
  const Tally t = measureChanges("urban-dynamic", 391, 40, 10);
  ASSERT_GT(t.moving, 1000);
  EXPECT_GT(t.precision(), 0.7);
  EXPECT_GT(t.recall(), 0.35);
  EXPECT_EQ(t.untrusted_frames, 0);
}

}  // namespace
