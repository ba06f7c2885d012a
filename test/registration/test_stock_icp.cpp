// The estimator inside stock pcl::IterativeClosestPoint (the only TU compiling PCL's ICP for the tests).
#include <gtest/gtest.h>

// GCC 12 reports -Warray-bounds inside Eigen's Umeyama (pulled in by PCL's ICP) at -O2; not our code.
#pragma GCC diagnostic ignored "-Warray-bounds"

#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "scene_helpers.hpp"
#include "swicp/registration/weighted_point_to_plane.hpp"

namespace swicp::test {
namespace {

pcl::PointCloud<pcl::PointNormal>::Ptr toPointNormal(const MapCloud& in) {
  auto out = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  for (const MapPoint& m : in) {
    pcl::PointNormal p;
    p.x = m.x, p.y = m.y, p.z = m.z;
    p.normal_x = m.normal_x, p.normal_y = m.normal_y, p.normal_z = m.normal_z;
    out->push_back(p);
  }
  return out;
}

class StockIcp : public ::testing::TestWithParam<int> {};

// Nearest-neighbour ICP from the identity, source = target points moved by ≤ 6° / 1 m: converges to
// the exact pose (zero-residual solution exists), 1e-4 as the task asks.
TEST_P(StockIcp, ConvergesWithWeightedPointToPlane) {
  std::mt19937 rng(static_cast<unsigned>(GetParam()));
  const MapCloud scene = roomScene();
  const Eigen::Isometry3d truth = randomMotion(rng, 6.0, 1.0);
  const auto target = toPointNormal(scene);
  const auto source = toPointNormal(scene);
  auto moved = std::make_shared<pcl::PointCloud<pcl::PointNormal>>();
  const Eigen::Isometry3d inv = truth.inverse();
  for (std::size_t i = 0; i < source->size(); i += 3) {
    pcl::PointNormal p = (*source)[i];
    p.getVector3fMap() = (inv * p.getVector3fMap().cast<double>()).cast<float>();
    moved->push_back(p);
  }
  pcl::IterativeClosestPoint<pcl::PointNormal, pcl::PointNormal> icp;
  icp.setTransformationEstimation(
      std::make_shared<registration::WeightedPointToPlaneEstimation<pcl::PointNormal, pcl::PointNormal>>());
  icp.setInputSource(moved);
  icp.setInputTarget(target);
  icp.setMaxCorrespondenceDistance(4.0);
  icp.setMaximumIterations(100);
  icp.setTransformationEpsilon(1e-14);
  icp.setEuclideanFitnessEpsilon(1e-14);
  pcl::PointCloud<pcl::PointNormal> aligned;
  icp.align(aligned);
  ASSERT_TRUE(icp.hasConverged());
  const Eigen::Isometry3d T = toIsometry(icp.getFinalTransformation());
  EXPECT_LT((T.translation() - truth.translation()).norm(), 1e-4);
  EXPECT_LT(rotationErrorDeg(T.linear(), truth.linear()) * M_PI / 180.0, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(RandomMotions, StockIcp, ::testing::Values(2, 4));

}  // namespace
}  // namespace swicp::test
