// SemanticICP end to end on synthetic scenes with known transforms.
#include <gtest/gtest.h>

#include <cmath>

#include "scene_helpers.hpp"
#include "swicp/map/voxel_map.hpp"
#include "swicp/registration/semantic_icp.hpp"

namespace swicp::test {
namespace {

enum class Scene { room, box_field };

MapCloud makeScene(Scene s) { return s == Scene::room ? roomScene() : boxFieldScene(); }

struct AlignResult {
  Eigen::Isometry3d pose;
  bool converged;
  RegistrationReport report;
};

AlignResult alignTo(SemanticICP<>& icp, const ScanCloud& source,
                    const Eigen::Isometry3d& guess = Eigen::Isometry3d::Identity()) {
  icp.setInputSource(std::make_shared<ScanCloud>(source));
  ScanCloud out;
  icp.align(out, guess.matrix().cast<float>());
  return {toIsometry(icp.getFinalTransformation()), icp.hasConverged(), icp.report()};
}

void configureWide(SemanticICP<>& icp) {
  icp.setMaxCorrespondenceDistance(4.0);  // 10° at 15 m plus 2 m is ~4.6 m: most points still match
  icp.setMaximumIterations(150);
  icp.setConvergenceTolerances(1e-7, 1e-8);
}

class KnownTransform : public ::testing::TestWithParam<std::tuple<Scene, int>> {};

// The source is the target's own points moved by T⁻¹, so T is the exact (zero-residual) answer.
TEST_P(KnownTransform, RecoversRandomMotionFromIdentity) {
  const auto [scene, seed] = GetParam();
  std::mt19937 rng(static_cast<unsigned>(seed));
  const Eigen::Isometry3d truth = randomMotion(rng, 10.0, 2.0);
  SemanticICP<> icp;
  configureWide(icp);
  icp.setInputTarget(std::make_shared<MapCloud>(makeScene(scene)));
  const AlignResult r = alignTo(icp, sourceFrom(makeScene(scene), truth, 3));
  ASSERT_TRUE(r.converged) << r.report.failure;
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), 1e-4);
  EXPECT_LT(rotationErrorDeg(r.pose.linear(), truth.linear()) * M_PI / 180.0, 1e-4);
  EXPECT_FALSE(r.report.degenerate);
  EXPECT_LT(r.report.rms_residual, 1e-4);
  EXPECT_EQ(icp.lastCorrespondences().size(), icp.lastWeights().size());
  EXPECT_EQ(icp.lastCorrespondences().size(), r.report.correspondences);
  EXPECT_LT(icp.getFitnessScore(), 1e-8);
}

INSTANTIATE_TEST_SUITE_P(Scenes, KnownTransform,
                         ::testing::Combine(::testing::Values(Scene::room, Scene::box_field), ::testing::Range(1, 6)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) == Scene::room ? "room" : "boxes") + "_" +
                                  std::to_string(std::get<1>(info.param));
                         });

// One set of defaults: a SemanticICP made by a PCL user starts where the odometry's [registration] does.
TEST(SemanticIcp, StartsFromTheRegistrationSettingsDefaults) {
  const registration::IcpSettings defaults;
  SemanticICP<ScanPoint> icp;
  EXPECT_EQ(icp.getMaximumIterations(), defaults.max_iterations);
  EXPECT_DOUBLE_EQ(icp.getTransformationEpsilon(), defaults.translation_epsilon * defaults.translation_epsilon);
  EXPECT_DOUBLE_EQ(icp.getTransformationRotationEpsilon(), std::cos(defaults.rotation_epsilon));
  registration::IcpSettings changed;
  changed.max_iterations = 7;
  changed.translation_epsilon = 0.5;
  icp.apply(changed);
  EXPECT_EQ(icp.getMaximumIterations(), 7);
  EXPECT_DOUBLE_EQ(icp.getTransformationEpsilon(), 0.25);
}

TEST(SemanticIcp, VoxelMapTargetRecoversMotion) {
  const MapCloud scene = roomScene(0.3);
  auto map = std::make_shared<map::VoxelMap>();
  map->insert(sourceFrom(scene, Eigen::Isometry3d::Identity(), 1), 0);
  std::mt19937 rng(31);
  const Eigen::Isometry3d truth = randomMotion(rng, 8.0, 1.5);
  // Exactly the map's points, moved: zero residual at the truth whatever the estimated normals are.
  ScanCloud source;
  const Eigen::Isometry3d inv = truth.inverse();
  for (std::size_t i = 0; i < map->points().size(); i += 2) {
    const Eigen::Vector3d p = inv * map->points()[i].getVector3fMap().cast<double>();
    source.push_back(ScanPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())));
  }
  SemanticICP<> icp;
  configureWide(icp);
  icp.setNumberOfThreads(2);
  icp.setTargetMap(map);
  const AlignResult r = alignTo(icp, source);
  ASSERT_TRUE(r.converged) << r.report.failure;
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), 1e-4);
  EXPECT_LT(rotationErrorDeg(r.pose.linear(), truth.linear()) * M_PI / 180.0, 1e-4);
  pcl::Registration<ScanPoint, MapPoint, float>& as_pcl = icp;  // PCL callers reach the same score
  EXPECT_LT(as_pcl.getFitnessScore(), 1e-8);
}

// One plane constrains z, roll and pitch only: those are recovered, x, y and yaw stay at the guess.
TEST(SemanticIcp, PlaneOnlySceneIsDegenerateAndHoldsInPlaneMotion) {
  MapCloud plane;
  addRectangle(plane, {-20, -20, 0}, Eigen::Vector3d::UnitX(), 40, Eigen::Vector3d::UnitY(), 40, 0.5, 40);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.7, -0.4, 0.3);
  truth.linear() = Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation() = Eigen::Vector3d(0.2, 0.1, 0.0);
  SemanticICP<> icp;
  icp.setMaxCorrespondenceDistance(2.0);
  icp.setInputTarget(std::make_shared<MapCloud>(plane));
  const AlignResult r = alignTo(icp, sourceFrom(plane, truth, 3), guess);
  ASSERT_TRUE(r.pose.matrix().allFinite());
  EXPECT_TRUE(r.converged) << r.report.failure;
  EXPECT_TRUE(r.report.degenerate);
  int held = 0;
  for (bool c : r.report.constrained_directions) held += c ? 0 : 1;
  EXPECT_EQ(held, 3);
  // Every aligned source point lies on the plane ...
  const ScanCloud source = sourceFrom(plane, truth, 3);
  double worst = 0.0;
  for (const ScanPoint& p : source) worst = std::max(worst, std::abs((r.pose * p.getVector3fMap().cast<double>()).z()));
  EXPECT_LT(worst, 1e-4);
  // ... and the unobservable in-plane motion did not move away from the guess.
  EXPECT_NEAR(r.pose.translation().x(), guess.translation().x(), 1e-2);
  EXPECT_NEAR(r.pose.translation().y(), guess.translation().y(), 1e-2);
  const Eigen::Vector3d heading = r.pose.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(std::atan2(heading.y(), heading.x()), 0.0, 1e-6);
}

// With the projection switched off the singular plane system goes through LDLT's fallback (the
// minimum-norm step): still finite, still on the plane.
TEST(SemanticIcp, PlaneOnlySceneWithoutProjectionStaysFinite) {
  MapCloud plane;
  addRectangle(plane, {-20, -20, 0}, Eigen::Vector3d::UnitX(), 40, Eigen::Vector3d::UnitY(), 40, 0.5, 40);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.translation() = Eigen::Vector3d(0.3, 0.2, 0.25);
  SemanticICP<> icp;
  icp.setDegeneracyThreshold(0.0);
  icp.setMaxCorrespondenceDistance(2.0);
  icp.setInputTarget(std::make_shared<MapCloud>(plane));
  const AlignResult r = alignTo(icp, sourceFrom(plane, truth, 3));
  ASSERT_TRUE(r.pose.matrix().allFinite());
  EXPECT_NEAR(r.pose.translation().z(), 0.25, 1e-4);
  EXPECT_LT(r.pose.translation().head<2>().norm(), 0.5);               // no blow-up along the free directions
  EXPECT_LT(r.report.eigenvalues(2), 1e-9 * r.report.eigenvalues(5));  // three null directions reported
}

// Switching targets: a VoxelMap, then a plain cloud, on the same object.
TEST(SemanticIcp, SwitchesFromMapToCloudTarget) {
  const MapCloud scene = roomScene();
  auto map = std::make_shared<map::VoxelMap>();
  map->insert(sourceFrom(scene, Eigen::Isometry3d::Identity(), 1), 0);
  std::mt19937 rng(40);
  const Eigen::Isometry3d truth = randomMotion(rng, 3.0, 0.5);
  SemanticICP<> icp;
  icp.setMaxCorrespondenceDistance(2.0);
  icp.setTargetMap(map);
  EXPECT_EQ(icp.targetMap(), map);
  icp.setInputTarget(std::make_shared<MapCloud>(scene));
  EXPECT_EQ(icp.targetMap(), nullptr);
  const AlignResult r = alignTo(icp, sourceFrom(scene, truth, 3));
  ASSERT_TRUE(r.converged) << r.report.failure;
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), 1e-4);
}

// Outliers weighted 0 by the weight function drop out before estimation: the result is bit-identical
// to the run without them. Weighted 1, the same outliers do change it.
TEST(SemanticIcp, ZeroWeightOutliersHaveNoInfluence) {
  std::mt19937 rng(13);
  const Eigen::Isometry3d truth = randomMotion(rng, 5.0, 1.0);
  const MapCloud scene = roomScene();
  const ScanCloud clean = sourceFrom(scene, truth, 3);
  ScanCloud polluted = clean;
  std::uniform_int_distribution<std::size_t> any(0, clean.size() - 1);
  std::normal_distribution<float> off(0.0F, 0.8F);
  for (int k = 0; k < 600; ++k) {  // near real points, so they find (wrong) matches
    ScanPoint p = clean[any(rng)];
    p.x += off(rng), p.y += off(rng), p.z += off(rng);
    p.label = 99;
    polluted.push_back(p);
  }
  auto run = [&](const ScanCloud& source, float outlier_weight) {
    SemanticICP<> icp;
    icp.setMaxCorrespondenceDistance(2.0);
    icp.setInputTarget(std::make_shared<MapCloud>(scene));
    icp.setWeightFunction([outlier_weight](const swicp_weight_batch& b, float* w, std::string&) {
      for (std::size_t i = 0; i < b.count; ++i) w[i] = b.source_label[i] == 99 ? outlier_weight : 1.0F;
      return true;
    });
    return alignTo(icp, source).pose;
  };
  const Eigen::Isometry3d reference = run(clean, 0.0F);
  EXPECT_EQ(reference.matrix(), run(polluted, 0.0F).matrix());
  EXPECT_GT((reference.translation() - run(polluted, 1.0F).translation()).norm(), 1e-3);
  EXPECT_LT((reference.translation() - truth.translation()).norm(), 1e-4);
}

TEST(SemanticIcp, WeightBatchDescribesTheCorrespondences) {
  std::mt19937 rng(2);
  const MapCloud scene = roomScene();
  SemanticICP<> icp;
  icp.setMaxCorrespondenceDistance(2.0);
  icp.setFrameIndex(42);
  icp.setInputTarget(std::make_shared<MapCloud>(scene));
  std::uint32_t expected_iteration = 0;
  std::size_t checked = 0;
  std::size_t agree = 0;
  icp.setWeightFunction([&](const swicp_weight_batch& b, float* w, std::string&) {
    EXPECT_EQ(b.struct_size, sizeof(swicp_weight_batch));
    EXPECT_EQ(b.frame, 42U);
    EXPECT_EQ(b.iteration, expected_iteration++);
    for (std::size_t i = 0; i < b.count; ++i) {
      const Eigen::Vector3f s(b.source_xyz + 3 * i), q(b.target_xyz + 3 * i), n(b.target_normal + 3 * i);
      EXPECT_NEAR(b.residual[i], n.dot(s - q), 1e-5F);
      EXPECT_NEAR(b.squared_distance[i], (s - q).squaredNorm(), 1e-4F);
      agree += b.source_label[i] == b.target_label[i] ? 1U : 0U;  // points match their own surface ...
      EXPECT_EQ(b.target_observations[i], 1U);
      EXPECT_FLOAT_EQ(b.source_probability[i], 1.0F);
      w[i] = 1.0F;
    }
    checked += b.count;
    return true;
  });
  const Eigen::Isometry3d truth = randomMotion(rng, 0.5, 0.05);
  const AlignResult r = alignTo(icp, sourceFrom(scene, truth, 3));
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(static_cast<int>(expected_iteration), r.report.iterations);
  EXPECT_GT(checked, 1000U);
  EXPECT_GT(static_cast<double>(agree), 0.95 * static_cast<double>(checked));  // ... except at shared edges
}

TEST(SemanticIcp, WeightFunctionFailureFailsTheRegistration) {
  SemanticICP<> icp;
  icp.setInputTarget(std::make_shared<MapCloud>(roomScene()));
  icp.setWeightFunction([](const swicp_weight_batch&, float*, std::string& error) {
    error = "stage class_weight: unknown label 7";
    return false;
  });
  Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
  guess.translation().x() = 0.3;
  const AlignResult r = alignTo(icp, sourceFrom(roomScene(), Eigen::Isometry3d::Identity(), 3), guess);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.report.weight_error, "stage class_weight: unknown label 7");
  EXPECT_EQ(r.report.failure_reason, swicp::RegistrationFailure::weight_function);
  EXPECT_TRUE(r.pose.isApprox(guess, 1e-6));
}

TEST(SemanticIcp, NonFiniteWeightsAreIgnoredNotPropagated) {
  std::mt19937 rng(4);
  const Eigen::Isometry3d truth = randomMotion(rng, 3.0, 0.5);
  SemanticICP<> icp;
  icp.setMaxCorrespondenceDistance(2.0);
  icp.setInputTarget(std::make_shared<MapCloud>(roomScene()));
  icp.setWeightFunction([](const swicp_weight_batch& b, float* w, std::string&) {
    for (std::size_t i = 0; i < b.count; ++i) w[i] = i % 5 == 0 ? NAN : (i % 7 == 0 ? -1.0F : 1.0F);
    return true;
  });
  const AlignResult r = alignTo(icp, sourceFrom(roomScene(), truth, 3));
  ASSERT_TRUE(r.converged);
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), 1e-4);
  for (float w : icp.lastWeights()) EXPECT_GT(w, 0.0F);
}

TEST(SemanticIcp, TooFewCorrespondencesFails) {
  SemanticICP<> icp;
  icp.setMaxCorrespondenceDistance(0.5);
  icp.setInputTarget(std::make_shared<MapCloud>(roomScene()));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(0, 0, 50);  // everything out of reach
  const AlignResult r = alignTo(icp, sourceFrom(roomScene(), Eigen::Isometry3d::Identity(), 3), far);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.report.failure.find("too few correspondences"), std::string::npos) << r.report.failure;
  EXPECT_EQ(r.report.failure_reason, swicp::RegistrationFailure::too_few_correspondences);
  EXPECT_STREQ(swicp::registrationFailureName(r.report.failure_reason), "too_few_correspondences");
  EXPECT_TRUE(r.pose.isApprox(far, 1e-6));
}

TEST(SemanticIcp, TargetWithoutNormalsGetsEstimatedNormals) {
  MapCloud scene = roomScene(0.25);
  for (MapPoint& p : scene) p.normal_x = p.normal_y = p.normal_z = 0.0F;
  std::mt19937 rng(6);
  const Eigen::Isometry3d truth = randomMotion(rng, 3.0, 0.5);
  SemanticICP<> icp;
  icp.setMaxCorrespondenceDistance(2.0);
  icp.setMaximumIterations(100);
  icp.setInputTarget(std::make_shared<MapCloud>(scene));
  const AlignResult r = alignTo(icp, sourceFrom(scene, truth, 3));
  ASSERT_TRUE(r.converged) << r.report.failure;
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), 1e-4);
}

TEST(SemanticIcp, IterationCapKeepsTheEstimateButIsNotConvergence) {
  std::mt19937 rng(12);
  const Eigen::Isometry3d truth = randomMotion(rng, 8.0, 1.5);
  SemanticICP<> icp;
  icp.setMaxCorrespondenceDistance(4.0);
  icp.setMaximumIterations(2);
  icp.setInputTarget(std::make_shared<MapCloud>(roomScene()));
  const AlignResult r = alignTo(icp, sourceFrom(roomScene(), truth, 3));
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(r.report.failure.empty()) << r.report.failure;
  EXPECT_EQ(r.report.iterations, 2);
  EXPECT_LT((r.pose.translation() - truth.translation()).norm(), truth.translation().norm());  // progressed
}

// The whole alignment, not only the search, is bit-identical for 1 and 2 threads.
TEST(SemanticIcp, ThreadCountDoesNotChangeTheAlignment) {
  std::mt19937 rng(14);
  const Eigen::Isometry3d truth = randomMotion(rng, 6.0, 1.0);
  const MapCloud scene = roomScene(0.2);  // enough points for the search to really run in parallel
  Eigen::Matrix4f result[2];
  for (unsigned threads : {1U, 2U}) {
    SemanticICP<> icp;
    icp.setMaxCorrespondenceDistance(3.0);
    icp.setNumberOfThreads(threads);
    icp.setInputTarget(std::make_shared<MapCloud>(scene));
    alignTo(icp, sourceFrom(scene, truth, 2));
    result[threads - 1] = icp.getFinalTransformation();
  }
  EXPECT_EQ(result[0], result[1]);
}

// A plain PCL user: pcl::PointXYZ source through the pcl::Registration interface.
TEST(SemanticIcp, WorksForPlainPclPointXyzSources) {
  std::mt19937 rng(9);
  const Eigen::Isometry3d truth = randomMotion(rng, 5.0, 1.0);
  const ScanCloud scan = sourceFrom(roomScene(), truth, 3);
  auto xyz = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (const ScanPoint& p : scan) xyz->push_back(pcl::PointXYZ(p.x, p.y, p.z));
  auto icp = std::make_shared<SemanticICP<pcl::PointXYZ>>();
  icp->setMaxCorrespondenceDistance(3.0);
  icp->setMaximumIterations(100);
  pcl::Registration<pcl::PointXYZ, MapPoint, float>::Ptr reg = icp;
  reg->setInputSource(xyz);
  reg->setInputTarget(std::make_shared<MapCloud>(roomScene()));
  pcl::PointCloud<pcl::PointXYZ> aligned;
  reg->align(aligned);
  ASSERT_TRUE(reg->hasConverged()) << icp->report().failure;
  EXPECT_EQ(reg->getClassName(), "SemanticICP");
  const Eigen::Isometry3d T = toIsometry(reg->getFinalTransformation());
  EXPECT_LT((T.translation() - truth.translation()).norm(), 1e-4);
  EXPECT_LT(reg->getFitnessScore(), 1e-8);
  ASSERT_EQ(aligned.size(), xyz->size());
  const Eigen::Vector3f expect = (T * (*xyz)[10].getVector3fMap().cast<double>()).cast<float>();
  EXPECT_LT((aligned[10].getVector3fMap() - expect).norm(), 1e-5F);
}

}  // namespace
}  // namespace swicp::test
