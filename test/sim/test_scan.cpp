// Scene and sweep properties: ids, point counts, moving labels, geometric consistency of the ground
// truth, non-rigid vegetation, non-planar ground, ego speeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <set>
#include <vector>

#include "sim_fixture.hpp"
#include "swicp/sim/scanner.hpp"

namespace swicp::sim::test {
namespace {

bool isStaticRigid(std::uint32_t id) {
  // SemanticKITTI road, parking, sidewalk, building, fence, other-structure, pole, sign, trunk
  static const std::set<std::uint32_t> rigid = {40, 44, 48, 50, 51, 52, 80, 81, 71};
  return rigid.count(id) != 0;
}

TEST(SimScan, LabelIdsBelongToTheScenarioOntology) {
  for (const std::string scenario : {"urban", "highway", "offroad"}) {
    const Simulator sim(smallOptions(scenario, "vlp32", 3));
    const LabelMap labels = LabelMap::builtin(sim.scene().ontology);
    std::set<std::uint32_t> seen;
    for (std::size_t k = 0; k < 3; k += 2) {
      const auto scan = sim.groundTruthScan(k);
      for (const auto& p : scan.cloud) {
        ASSERT_NE(labels.byId(p.label), nullptr) << scenario << ": id " << semanticId(p.label);
        if (scenario == "offroad") {
          EXPECT_EQ(p.label >> 16U, 0U) << "RELLIS-3D has no instance ids";
        }
        seen.insert(semanticId(p.label));
      }
    }
    // A real scene has many classes, not a couple of surfaces.
    EXPECT_GE(seen.size(), scenario == "highway" ? 7U : 9U) << scenario;
  }
}

TEST(SimScan, PointCountsMatchTheSensorModels) {
  {  // KITTI HDL-64E scans hold ~120k points (the six shared real scans: 124k)
    const Simulator sim(smallOptions("urban", "hdl64", 1));
    const auto n = sim.groundTruthScan(0).cloud.size();
    EXPECT_GT(n, 95000U);
    EXPECT_LE(n, 128000U);
  }
  {  // Ouster writes every ray; RELLIS-3D frame 104 has 41 % no-returns (sky above open ground)
    const Simulator sim(smallOptions("offroad", "os1-64", 1));
    const auto scan = sim.groundTruthScan(0);
    EXPECT_EQ(scan.cloud.size(), 64U * 2048U);
    const double returned = static_cast<double>(std::count(scan.returned.begin(), scan.returned.end(), 1)) /
                            static_cast<double>(scan.cloud.size());
    EXPECT_GT(returned, 0.45);
    EXPECT_LT(returned, 0.95);
    for (std::size_t i = 0; i < scan.cloud.size(); ++i)
      if (scan.returned[i] == 0) {
        ASSERT_EQ(scan.cloud[i].getVector3fMap().norm(), 0.0F);
      }
  }
  {
    const Simulator sim(smallOptions("urban", "vlp32", 1));
    const auto n = sim.groundTruthScan(0).cloud.size();
    EXPECT_GT(n, 35000U);
    EXPECT_LE(n, 32U * 1800U);
  }
}

TEST(SimScan, PointsOnAgentsCarryMovingIdsAndOnlyThey) {
  const Simulator sim(smallOptions("urban-dynamic", "vlp32", 20));
  const Scene& scene = sim.scene();
  const LabelMap labels = LabelMap::builtin("semantickitti");
  std::size_t moving_points = 0;
  for (std::size_t k = 0; k < 20; k += 6) {
    const auto scan = sim.groundTruthScan(k);
    const double t = scene.frameTime(k);
    const Eigen::Vector3d sensor = sim.lidarPose(k).translation();
    const auto agents =
        agentPrimitives(scene.agents, scene.roads, scene.world.terrain(), t, scene.ego.arcLength(t), sensor, 1e4);
    for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
      const std::uint32_t id = semanticId(scan.cloud[i].label);
      if (id == 1) continue;  // outliers are spurious returns anywhere
      if (!labels.isMoving(id)) continue;
      ++moving_points;
      // The point lies on (within range noise of) some agent's volume.
      bool on_agent = false;
      for (const auto& a : agents) {
        Primitive grown = a;
        // 0.3 m = 5 sigma of the VLP-32 range noise at its longest ranges (3 cm + 0.02 % of 120 m).
        grown.half += Eigen::Vector3f::Constant(0.3F);
        Interval in;
        const Eigen::Vector3f w = scan.world[i];
        if (intersect(grown, grown.center, w, Eigen::Vector3f::UnitZ(), in) && in.t_in <= 0.0F && in.t_out >= 0.0F) {
          on_agent = true;
          break;
        }
      }
      EXPECT_TRUE(on_agent) << "moving point off every agent at frame " << k;
    }
  }
  EXPECT_GT(moving_points, 200U) << "urban-dynamic must show moving traffic";
}

TEST(SimScan, GroundTruthPosesAlignStaticSurfacesWithinNoise) {
  const Simulator sim(smallOptions("urban", "hdl64", 6));
  const auto a = sim.groundTruthScan(0);
  const auto b = sim.groundTruthScan(5);
  const auto ref = worldPoints(a, sim.lidarPose(0), isStaticRigid);
  const auto query = worldPoints(b, sim.lidarPose(5), isStaticRigid);
  const double aligned = median(pointToPlane(ref, *query));
  // Range noise is 2 cm (1 sigma) in both scans: a median |point-to-plane| of ~2 cm is what noise alone gives.
  EXPECT_LT(aligned, 0.035);
  // Control: a 10 cm pose error (mostly seen by the ground, which dominates the points) is visible
  // with the same measure.
  Eigen::Isometry3d off = sim.lidarPose(5);
  off.translation() += Eigen::Vector3d(0.06, 0.06, 0.06);
  const auto shifted = worldPoints(b, off, isStaticRigid);
  EXPECT_GT(median(pointToPlane(ref, *shifted)), 2.0 * aligned);
  EXPECT_GT((sim.lidarPose(5).translation() - sim.lidarPose(0).translation()).norm(), 2.0) << "the ego must move";
}

TEST(SimScan, VegetationIsNotRigidButBuildingsAre) {
  const Simulator sim(smallOptions("urban", "hdl64", 4, 11));
  const auto a = sim.groundTruthScan(0);
  const auto b = sim.groundTruthScan(3);
  auto is = [](std::uint32_t want) { return [want](std::uint32_t id) { return id == want; }; };
  const double building =
      median(pointToPlane(worldPoints(a, sim.lidarPose(0), is(50)), *worldPoints(b, sim.lidarPose(3), is(50)), 3));
  pcl::KdTreeFLANN<ScanPoint> tree;
  const auto veg_a = worldPoints(a, sim.lidarPose(0), is(70));
  const auto veg_b = worldPoints(b, sim.lidarPose(3), is(70));
  ASSERT_GT(veg_a->size(), 500U);
  tree.setInputCloud(veg_a);
  std::vector<double> nn;
  std::vector<int> idx;
  std::vector<float> d2;
  for (std::size_t i = 0; i < veg_b->size(); i += 5)
    if (tree.nearestKSearch((*veg_b)[i], 1, idx, d2) == 1) nn.push_back(std::sqrt(d2[0]));
  // Crowns return from random depths: the nearest earlier return is typically decimetres away.
  EXPECT_GT(median(nn), 4.0 * building);
  EXPECT_LT(building, 0.035);
}

TEST(SimScan, GroundIsNotAPlane) {
  const Simulator sim(smallOptions("urban", "hdl64", 1, 5));
  const auto scan = sim.groundTruthScan(0);
  // Road points within 15 m: residuals about their best plane exceed the 2 cm range noise (camber,
  // potholes, slope changes), and sidewalks stand a curb above the road.
  std::vector<Eigen::Vector3d> road;
  double sidewalk_z = 0.0, road_z = 0.0;
  int n_sidewalk = 0, n_road = 0;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const auto& p = scan.cloud[i];
    if (std::hypot(p.x, p.y) > 15.0F) continue;
    const std::uint32_t id = semanticId(p.label);
    if (id == 40) {
      road.push_back(p.getVector3fMap().cast<double>());
      road_z += p.z;
      ++n_road;
    } else if (id == 48) {
      sidewalk_z += p.z;
      ++n_sidewalk;
    }
  }
  ASSERT_GT(road.size(), 3000U);
  ASSERT_GT(n_sidewalk, 300);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& r : road) mean += r;
  mean /= static_cast<double>(road.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& r : road) cov += (r - mean) * (r - mean).transpose();
  const double rms = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues()(0) /
                               static_cast<double>(road.size()));
  EXPECT_GT(rms, 0.025);
  EXPECT_GT(sidewalk_z / n_sidewalk - road_z / n_road, 0.08);
}

// The default hdl64 fires its lasers 0.205 deg higher than it reports (KITTI's known tilt): the same
// road, seen by the same rays, is written lower by range x tan(0.205 deg) than an ideal sensor writes it.
TEST(SimScan, CalibrationErrorBendsTheGroundAsKittisTiltDoes) {
  SimOptions real_options = smallOptions("urban", "hdl64", 1, 5);
  SimOptions ideal_options = real_options;
  ideal_options.ideal_sensor = true;
  const Simulator real(real_options);
  const Simulator ideal(ideal_options);
  auto road_height_at = [](const SimulatedScan& scan, float lo, float hi) {
    std::vector<double> z;
    for (const auto& p : scan.cloud) {
      const float r = std::hypot(p.x, p.y);
      if (semanticId(p.label) == 40 && r > lo && r < hi) z.push_back(p.z);
    }
    return median(z);
  };
  const auto a = real.groundTruthScan(0);
  const auto b = ideal.groundTruthScan(0);
  const double expected_drop = 25.0 * std::tan(0.205 * std::numbers::pi / 180.0);  // 9 cm at 25 m
  const double drop_far = road_height_at(b, 20.0F, 30.0F) - road_height_at(a, 20.0F, 30.0F);
  const double drop_near = road_height_at(b, 5.0F, 8.0F) - road_height_at(a, 5.0F, 8.0F);
  // Per-beam errors (0.03 deg, 1.5 cm) and the road's own relief allow +-40 % around the bias alone.
  EXPECT_GT(drop_far, 0.6 * expected_drop);
  EXPECT_LT(drop_far, 1.4 * expected_drop);
  EXPECT_LT(std::fabs(drop_near), 0.5 * expected_drop) << "near the car the tilt is a few centimetres only";
}

// Edge rays whose two surfaces are within a pulse length blend into unlabelled (0) points between them;
// an ideal sensor has none, so every unlabelled point of the default model is such a blend.
TEST(SimScan, MixedPixelsAtDepthEdgesAreUnlabelledAndOnlyWithTheRealSensor) {
  SimOptions real_options = smallOptions("urban", "hdl64", 1, 5);
  SimOptions ideal_options = real_options;
  ideal_options.ideal_sensor = true;
  auto unlabelled = [](const SimulatedScan& scan) {
    return static_cast<double>(std::count_if(scan.cloud.begin(), scan.cloud.end(),
                                             [](const ScanPoint& p) { return semanticId(p.label) == 0; })) /
           static_cast<double>(scan.cloud.size());
  };
  const double real = unlabelled(Simulator(real_options).groundTruthScan(0));
  const double ideal = unlabelled(Simulator(ideal_options).groundTruthScan(0));
  EXPECT_EQ(ideal, 0.0);
  // SemanticKITTI leaves 1.9 % of its points unlabelled; mixed pixels are a small part of those.
  EXPECT_GT(real, 0.001);  // measured 0.17 % (seed 5): edges between different classes are a small share
  EXPECT_LT(real, 0.03);
}

TEST(SimScan, EgoSpeedsAreTypicalOfEachScenario) {
  struct Case {
    std::string scenario;
    double lo, hi;
  };
  for (const Case& c : {Case{"urban", 0.0, 12.6}, Case{"highway", 18.0, 31.0}, Case{"offroad", 0.0, 6.5}}) {
    const Simulator sim(smallOptions(c.scenario, "vlp32", 600));
    double max_v = 0.0, sum = 0.0;
    for (std::size_t k = 1; k < 600; ++k) {
      const double v = (sim.lidarPose(k).translation() - sim.lidarPose(k - 1).translation()).norm() / 0.1;
      max_v = std::max(max_v, v);
      sum += v;
      if (c.scenario == "highway") {
        ASSERT_GT(v, c.lo) << "frame " << k;
      }
    }
    EXPECT_LT(max_v, c.hi) << c.scenario;
    EXPECT_GT(sum / 599.0, c.scenario == "highway" ? 20.0 : (c.scenario == "urban" ? 4.0 : 1.5)) << c.scenario;
  }
}

TEST(SimScan, OffroadEgoPitchesAndRolls) {
  const Simulator sim(smallOptions("offroad", "vlp32", 400));
  double max_pitch = 0.0, max_roll = 0.0;
  for (std::size_t k = 0; k < 400; ++k) {
    const Eigen::Matrix3d r = sim.lidarPose(k).linear();
    max_pitch = std::max(max_pitch, std::fabs(std::asin(std::clamp(-r(2, 0), -1.0, 1.0))));
    max_roll = std::max(max_roll, std::fabs(std::atan2(r(2, 1), r(2, 2))));
  }
  EXPECT_GT(max_pitch * 180.0 / M_PI, 2.0);
  EXPECT_GT(max_roll * 180.0 / M_PI, 1.0);
}

/// Heights under one wheel track, 0.8 m left (`side` +1) or right (-1) of the ego's line, every 5 cm,
/// and whether each sample lies in a flat zone or on the shoulder graded to it.
struct WheelTrack {
  static constexpr double kStep = 0.05;
  std::vector<double> z;
  std::vector<bool> levelled;
};

WheelTrack wheelTrack(const Scene& scene, double side) {
  const Path2D& path = scene.roads.road(0).path;
  WheelTrack track;
  for (double s = 0.0; s < path.length(); s += WheelTrack::kStep) {
    const Eigen::Vector2d p = path.offsetPoint(s, scene.ego_lateral + 0.8 * side);
    track.z.push_back(scene.ground->surfaceHeight(p.x(), p.y()));
    track.levelled.push_back(scene.ground->levelled(p.x(), p.y()));
  }
  return track;
}

/// ISO 8608's unevenness Gd(n0) (m^3, n0 = 0.1 cycles/m) of a track, from the second differences of its
/// height at lag L, leaving out the differences with a sample in a flat zone or its shoulder. For ISO's profile model,
/// G(n) = Gd(n0) (n0 / n)^2, the mean square of z(s+L) - 2 z(s) + z(s-L) is 4 pi^2 L Gd(n0) n0^2 whatever
/// L is. A linear trend drops out of it; the hills' curvature does not, and adds more at longer lags.
double unevenness(const WheelTrack& track, double lag) {
  const auto k = static_cast<std::size_t>(std::lround(lag / WheelTrack::kStep));
  const std::vector<double>& z = track.z;
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = k; i + k < z.size(); ++i) {
    if (track.levelled[i - k] || track.levelled[i] || track.levelled[i + k]) continue;
    sum += std::pow(z[i + k] - 2.0 * z[i] + z[i - k], 2.0);
    ++count;
  }
  EXPECT_GT(count, 0U) << "no second difference off the flat zones at lag " << lag;
  return sum / static_cast<double>(std::max<std::size_t>(count, 1)) /
         (4.0 * std::numbers::pi * std::numbers::pi * lag * 0.01);
}

// The vibration a rigid vehicle gets from its wheels is set by the ground under them. ISO 8608 classes
// a profile by Gd(n0): class A below 32e-6 m^3, then x4 per class: B to 128e-6, C to 512e-6, D to
// 2048e-6. Mucka (2018) recommends B-C for simulating low-quality paved roads. At lags of 0.5-2 m the
// simulated trails measure class C to D (the ten held-out seeds 501-510: 0.28e-3 to 0.96e-3, median
// 0.54e-3 m^3; this seed 0.20e-3 to 0.66e-3) and the city's carriageway class A to the bottom of B
// (1e-6 to 37e-6, potholes). The test holds the trail beyond class B and within D, the street within B;
// a trail without hummocks, ruts and puddles measures 2e-6 to 127e-6 and fails it. Flat zones (a concrete
// pad or a pond the winding trail runs into) and the shoulders graded to them are left out: earthworks,
// not the trail's roughness (with the shoulders, up to 1.2e-3 on this seed).
TEST(SimScan, OffroadTrailIsRougherThanAGoodPavedRoadByIso8608) {
  const Simulator offroad(smallOptions("offroad", "os1-64", 400));
  const Simulator urban(smallOptions("urban", "hdl64", 400));
  for (const double side : {-1.0, 1.0}) {
    const WheelTrack trail_track = wheelTrack(offroad.scene(), side);
    const WheelTrack street_track = wheelTrack(urban.scene(), side);
    for (const double lag : {0.5, 1.0, 2.0}) {
      const double trail = unevenness(trail_track, lag);
      const double street = unevenness(street_track, lag);
      std::cout << "side " << side << ", lag " << lag << " m: Gd(n0) trail " << trail * 1e6 << "e-6, street "
                << street * 1e6 << "e-6 m^3\n";
      EXPECT_GT(trail, 128e-6) << "side " << side << ", lag " << lag;
      EXPECT_LT(trail, 2048e-6) << "side " << side << ", lag " << lag;
      EXPECT_LT(street, 128e-6) << "side " << side << ", lag " << lag;
    }
  }
}

// A level pad or pond on a slope used to meet the ground around it at a cliff (up to 0.7 m where seed
// 3's trail ran into a pad); the ground is now graded to the zone's level. What remains at the rim is
// the surroundings' own relief (hummocks, ruts: at most 0.16 m on these seeds), below the 0.2 m the
// test allows; the old ground stepped 0.73-1.28 m at the rims of every one of these seeds' zones.
TEST(SimScan, OffroadGroundMeetsFlatZonesWithoutACliff) {
  for (const std::uint64_t seed : {1U, 3U}) {
    SimOptions options = smallOptions("offroad", "os1-64", 400);
    options.seed = seed;
    const Simulator sim(options);
    const auto& ground = *sim.scene().ground;
    std::size_t zones = 0;
    for (const GroundZone& z : ground.zones()) {
      if (!z.flat) continue;
      ++zones;
      double worst = 0.0;
      for (int k = 0; k < 180; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 180.0;
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        const Eigen::Vector2d in = z.center + (z.radius - 0.02) * dir, out = z.center + (z.radius + 0.02) * dir;
        worst =
            std::max(worst, std::fabs(ground.surfaceHeight(out.x(), out.y()) - ground.surfaceHeight(in.x(), in.y())));
      }
      std::cout << "seed " << seed << ", zone at (" << z.center.transpose() << "): largest step at the rim " << worst
                << " m\n";
      EXPECT_LT(worst, 0.2) << "seed " << seed << ", zone at " << z.center.transpose();
    }
    EXPECT_GT(zones, 0U) << "seed " << seed;
  }
}

TEST(SimScan, SkewedSweepsSpreadPointTimesOverThePeriod) {
  SimOptions o = smallOptions("highway", "vlp32", 2);
  o.skew = true;
  const Simulator skewed(o);
  const auto scan = skewed.groundTruthScan(1);
  float lo = 1.0F, hi = -1.0F;
  for (const auto& p : scan.cloud) {
    lo = std::min(lo, p.time);
    hi = std::max(hi, p.time);
  }
  EXPECT_GE(lo, 0.0F);
  EXPECT_LT(hi, 0.1F);
  EXPECT_GT(hi, 0.09F);
  // Each point is in the sensor frame of its own firing time: mapped with that pose it lands where the
  // ray hit; mapped with the sweep-start pose it is off by the ~2 m the ego drove meanwhile.
  const double t_frame = skewed.scene().frameTime(1);
  std::size_t late = 0;
  for (std::size_t i = 0; i < scan.cloud.size(); i += 13) {
    const auto& p = scan.cloud[i];
    if (p.time < 0.08F || semanticId(p.label) == 1) continue;
    const Eigen::Vector3d local = p.getVector3fMap().cast<double>();
    const Eigen::Vector3d truth = scan.world[i].cast<double>();
    EXPECT_LT((skewed.scene().ego.pose(t_frame + p.time) * local - truth).norm(), 0.01);
    EXPECT_GT((skewed.lidarPose(1) * local - truth).norm(), 1.4);
    ++late;
  }
  EXPECT_GT(late, 100U);
}

}  // namespace
}  // namespace swicp::sim::test
