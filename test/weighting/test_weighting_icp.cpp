// The weight pipeline plugged into SemanticICP changes the solution exactly as the weights say:
// lambda = 0 on a class equals removing that class's points, lambda = 2 equals duplicating them.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "swicp/registration/semantic_icp.hpp"
#include "swicp/weighting/weight_pipeline.hpp"

namespace swicp::test {
namespace {

using MapCloud = pcl::PointCloud<MapPoint>;
using ScanCloud = pcl::PointCloud<ScanPoint>;
constexpr std::uint32_t kRoad = 40, kBuilding = 50, kCar = 10;

void addPlane(MapCloud& cloud, const Eigen::Vector3f& origin, const Eigen::Vector3f& u, float a,
              const Eigen::Vector3f& v, float b, std::uint32_t label) {
  constexpr float kStep = 0.25F;
  const Eigen::Vector3f n = u.cross(v).normalized();
  for (float s = 0; s <= a + 1e-4F; s += kStep) {
    for (float t = 0; t <= b + 1e-4F; t += kStep) {
      MapPoint m;
      m.getVector3fMap() = origin + s * u + t * v;
      m.getNormalVector3fMap() = n;
      m.label = label;
      m.probability = 0.9F;
      m.observations = 10;
      m.planarity = 1.0F;
      cloud.push_back(m);
    }
  }
}

void addBox(MapCloud& cloud, const Eigen::Vector3f& o, const Eigen::Vector3f& size, std::uint32_t label) {
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY(), z = Eigen::Vector3f::UnitZ();
  addPlane(cloud, o, z, size.z(), y, size.y(), label);
  addPlane(cloud, o + size.x() * x, y, size.y(), z, size.z(), label);
  addPlane(cloud, o, x, size.x(), z, size.z(), label);
  addPlane(cloud, o + size.y() * y, z, size.z(), x, size.x(), label);
  addPlane(cloud, o + size.z() * z, x, size.x(), y, size.y(), label);
}

/// Floor, three walls, a building block (yaw constraint) and one car: the map.
MapCloud scene() {
  MapCloud c;
  const Eigen::Vector3f x = Eigen::Vector3f::UnitX(), y = Eigen::Vector3f::UnitY(), z = Eigen::Vector3f::UnitZ();
  addPlane(c, {-6, -6, 0}, x, 12, y, 12, kRoad);
  addPlane(c, {-6, -6, 0}, z, 3, y, 12, kBuilding);
  addPlane(c, {-6, -6, 0}, x, 12, z, 3, kBuilding);
  addPlane(c, {-6, 6, 0}, z, 2, x, 7, kBuilding);
  addBox(c, {2, 1, 0}, {2, 1.5F, 2.5F}, kBuilding);
  addBox(c, {-2, -3, 0}, {4, 2, 1.5F}, kCar);
  return c;
}

const Eigen::Isometry3f& truth() {
  static const Eigen::Isometry3f pose = [] {
    Eigen::Isometry3f t = Eigen::Isometry3f::Identity();
    t.linear() = Eigen::AngleAxisf(0.03F, Eigen::Vector3f::UnitZ()).toRotationMatrix();
    t.translation() = Eigen::Vector3f(0.25F, -0.15F, 0.05F);
    return t;
  }();
  return pose;
}

/// The scan: the map seen from the true pose, the car moved 0.5 m since the map was built; points of
/// `removed` left out, points of `doubled` twice.
ScanCloud::Ptr scan(std::uint32_t removed = 0xFFFF, std::uint32_t doubled = 0xFFFF) {
  auto cloud = std::make_shared<ScanCloud>();
  const Eigen::Isometry3f to_scan = truth().inverse();
  for (const MapPoint& m : scene()) {
    if (m.label == removed) continue;
    Eigen::Vector3f p = m.getVector3fMap();
    if (m.label == kCar) p.x() += 0.5F;
    const Eigen::Vector3f s = to_scan * p;
    for (int copy = 0; copy < (m.label == doubled ? 2 : 1); ++copy)
      cloud->push_back(ScanPoint(s.x(), s.y(), s.z(), 0, m.label, 0.9F));
  }
  return cloud;
}

std::string config(const std::string& lambda_keys) {
  return "[pipeline]\nstages = stability, robust_kernel, semantic_compatibility, class_weight\n"
         "[stage.robust_kernel]\nscale = 0.3\n[stage.class_weight]\n" +
         lambda_keys;
}

Eigen::Matrix4f align(const ScanCloud::Ptr& source, const std::string& ini) {
  const LabelMap labels = LabelMap::builtin("semantickitti");
  auto pipeline =
      std::make_shared<WeightPipeline>(WeightPipeline::fromConfig(IniDocument::parse(ini, "icp.ini"), labels));
  SemanticICP<> icp;
  icp.setInputSource(source);
  icp.setInputTarget(std::make_shared<MapCloud>(scene()));
  icp.setMaxCorrespondenceDistance(1.0);
  icp.setMaximumIterations(40);
  icp.setNumberOfThreads(1);
  icp.setWeightFunction(
      [pipeline](const swicp_weight_batch& b, float* w, std::string& e) { return pipeline->compute(b, w, e); });
  ScanCloud aligned;
  icp.align(aligned, Eigen::Matrix4f::Identity());
  EXPECT_TRUE(icp.hasConverged()) << icp.report().failure << icp.report().weight_error;
  return icp.getFinalTransformation();
}

double difference(const Eigen::Matrix4f& a, const Eigen::Matrix4f& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(WeightingInSemanticIcp, ZeroLambdaEqualsRemovingTheClass) {
  const Eigen::Matrix4f zero_lambda = align(scan(), config("class.car = 0\n"));
  const Eigen::Matrix4f removed = align(scan(kCar), config(""));
  const Eigen::Matrix4f kept = align(scan(), config(""));
  // Same remaining correspondences with the same weights: equal up to float summation noise.
  EXPECT_LT(difference(zero_lambda, removed), 1e-5);
  // Without the moved car the scene is exact, so the truth is recovered ...
  EXPECT_LT(difference(zero_lambda, truth().matrix()), 2e-3);
  // ... while weighting it 1 biases the solution (the test would be vacuous otherwise).
  EXPECT_GT(difference(kept, zero_lambda), 5e-3);
}

TEST(WeightingInSemanticIcp, DoubleLambdaEqualsDuplicatingTheClass) {
  const Eigen::Matrix4f double_lambda = align(scan(), config("class.car = 2\n"));
  const Eigen::Matrix4f duplicated = align(scan(0xFFFF, kCar), config(""));
  EXPECT_LT(difference(double_lambda, duplicated), 1e-5);
  EXPECT_GT(difference(double_lambda, align(scan(), config(""))), 1e-3);
}

}  // namespace
}  // namespace swicp::test
