// The PCL integration the rest of swicp relies on: our point types survive PCD I/O, transform and
// KD-tree search exactly like PCL's own types.
#include <gtest/gtest.h>

#include <filesystem>
#include <pcl/common/transforms.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>

#include "swicp/core/point_types.hpp"

namespace {

pcl::PointCloud<swicp::ScanPoint> makeScan() {
  pcl::PointCloud<swicp::ScanPoint> cloud;
  for (int i = 0; i < 50; ++i) {
    swicp::ScanPoint p(0.5F * static_cast<float>(i), -0.25F * static_cast<float>(i), 0.1F * static_cast<float>(i % 7),
                       static_cast<float>(i) / 50.0F, static_cast<std::uint32_t>(i % 3 == 0 ? 252 : 40 + i % 5),
                       0.5F + 0.01F * static_cast<float>(i));
    p.time = 0.002F * static_cast<float>(i);
    cloud.push_back(p);
  }
  return cloud;
}

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("swicp_test_" + std::to_string(::getpid()) + "_" + name);
}

TEST(PointTypes, ScanPointRoundTripsThroughBinaryAndAsciiPcd) {
  const auto cloud = makeScan();
  for (const bool binary : {true, false}) {
    const auto file = tempFile(binary ? "scan_bin.pcd" : "scan_ascii.pcd");
    ASSERT_EQ(pcl::io::savePCDFile(file.string(), cloud, binary), 0);
    pcl::PointCloud<swicp::ScanPoint> loaded;
    ASSERT_EQ(pcl::io::loadPCDFile(file.string(), loaded), 0);
    ASSERT_EQ(loaded.size(), cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      EXPECT_FLOAT_EQ(loaded[i].x, cloud[i].x);
      EXPECT_FLOAT_EQ(loaded[i].z, cloud[i].z);
      EXPECT_FLOAT_EQ(loaded[i].intensity, cloud[i].intensity);
      EXPECT_EQ(loaded[i].label, cloud[i].label);
      EXPECT_FLOAT_EQ(loaded[i].probability, cloud[i].probability);
      EXPECT_FLOAT_EQ(loaded[i].time, cloud[i].time);
    }
    std::filesystem::remove(file);
  }
}

TEST(PointTypes, MapPointRoundTripsNormalsAndStability) {
  pcl::PointCloud<swicp::MapPoint> cloud;
  for (int i = 0; i < 20; ++i) {
    swicp::MapPoint p;
    p.x = static_cast<float>(i);
    p.normal_z = 1.0F;
    p.label = 50;
    p.probability = 0.75F;
    p.observations = static_cast<std::uint32_t>(i);
    p.planarity = 0.9F;
    p.last_seen = 1000U + static_cast<std::uint32_t>(i);
    cloud.push_back(p);
  }
  const auto file = tempFile("map.pcd");
  ASSERT_EQ(pcl::io::savePCDFileBinary(file.string(), cloud), 0);
  pcl::PointCloud<swicp::MapPoint> loaded;
  ASSERT_EQ(pcl::io::loadPCDFile(file.string(), loaded), 0);
  ASSERT_EQ(loaded.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    EXPECT_FLOAT_EQ(loaded[i].normal_z, 1.0F);
    EXPECT_EQ(loaded[i].observations, cloud[i].observations);
    EXPECT_EQ(loaded[i].last_seen, cloud[i].last_seen);
    EXPECT_FLOAT_EQ(loaded[i].planarity, 0.9F);
  }
  std::filesystem::remove(file);
}

TEST(PointTypes, TransformPointCloudMovesGeometryAndKeepsLabels) {
  const auto cloud = makeScan();
  Eigen::Affine3f transform = Eigen::Affine3f::Identity();
  transform.translate(Eigen::Vector3f(1.0F, 2.0F, 3.0F));
  transform.rotate(Eigen::AngleAxisf(0.3F, Eigen::Vector3f::UnitZ()));
  pcl::PointCloud<swicp::ScanPoint> moved;
  pcl::transformPointCloud(cloud, moved, transform);
  ASSERT_EQ(moved.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f expected = transform * cloud[i].getVector3fMap();
    EXPECT_NEAR((moved[i].getVector3fMap() - expected).norm(), 0.0F, 1e-5F);
    EXPECT_EQ(moved[i].label, cloud[i].label);
    EXPECT_FLOAT_EQ(moved[i].probability, cloud[i].probability);
  }
}

TEST(PointTypes, KdTreeFlannFindsTheTrueNearestNeighbour) {
  auto cloud = std::make_shared<pcl::PointCloud<swicp::MapPoint>>();
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      swicp::MapPoint p;
      p.x = static_cast<float>(i);
      p.y = static_cast<float>(j);
      p.label = static_cast<std::uint32_t>(i * 10 + j);
      cloud->push_back(p);
    }
  }
  pcl::KdTreeFLANN<swicp::MapPoint> tree;
  tree.setInputCloud(cloud);
  swicp::MapPoint query;
  query.x = 3.2F;
  query.y = 6.9F;
  pcl::Indices indices;
  std::vector<float> distances;
  ASSERT_EQ(tree.nearestKSearch(query, 1, indices, distances), 1);
  EXPECT_EQ((*cloud)[static_cast<std::size_t>(indices[0])].label, 37U);
  EXPECT_NEAR(distances[0], 0.2F * 0.2F + 0.1F * 0.1F, 1e-5F);
}

}  // namespace
