// pcl_baseline_odometry SEQUENCE OUT_DIR [VOXEL]: the plain PCL scan-to-map odometry a user would write
// first, as the baseline for swicp_odometry (scripts/bench_pcl_baseline.sh). Per frame: VoxelGrid at
// VOXEL (default 0.2 m), constant-velocity guess, IterativeClosestPointWithNormals (point-to-plane,
// 1 m correspondences, 30 iterations) against a local map of the last kMapFrames registered scans
// (VoxelGrid VOXEL, normals from 10 neighbours, rebuilt every frame). No rejection, no recovery.
// Writes OUT_DIR/poses.txt (the ground truth's frame, as swicp_odometry) and OUT_DIR/cpu_ms.txt.
#include <ctime>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

// GCC 12 reports -Warray-bounds inside Eigen's Umeyama (pulled in by PCL's ICP) at -O2; not our code.
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/common/transforms.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/registration/icp.h>

#include "swicp/io/poses.hpp"
#include "swicp/io/sequence.hpp"

namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;
constexpr std::size_t kMapFrames = 20;

double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

Cloud::Ptr downsampled(const swicp::io::Scan& scan, float voxel) {
  auto points = std::make_shared<Cloud>();
  for (const auto& p : scan) {
    if (p.getVector3fMap().norm() < 0.5F) continue;  // the sensor's own body
    pcl::PointNormal q;
    q.x = p.x, q.y = p.y, q.z = p.z;
    points->push_back(q);
  }
  pcl::VoxelGrid<pcl::PointNormal> grid;
  grid.setLeafSize(voxel, voxel, voxel);
  grid.setInputCloud(points);
  auto out = std::make_shared<Cloud>();
  grid.filter(*out);
  return out;
}

Cloud::Ptr localMap(const std::deque<Cloud::Ptr>& scans, float voxel) {
  auto merged = std::make_shared<Cloud>();
  for (const auto& s : scans) *merged += *s;
  pcl::VoxelGrid<pcl::PointNormal> grid;
  grid.setLeafSize(voxel, voxel, voxel);
  grid.setInputCloud(merged);
  auto map = std::make_shared<Cloud>();
  grid.filter(*map);
  pcl::NormalEstimation<pcl::PointNormal, pcl::PointNormal> normals;
  normals.setInputCloud(map);
  normals.setKSearch(10);
  normals.compute(*map);  // writes normal_x/y/z and curvature, keeps xyz
  return map;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: pcl_baseline_odometry SEQUENCE OUT_DIR [VOXEL]\n";
    return 2;
  }
  try {
    const auto sequence = swicp::io::Sequence::open(argv[1]);
    const std::filesystem::path out = argv[2];
    const float voxel = argc > 3 ? std::stof(argv[3]) : 0.2F;
    std::filesystem::create_directories(out);
    std::ofstream cpu_file(out / "cpu_ms.txt");
    swicp::io::Trajectory lidar;
    Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
    Eigen::Matrix4f motion = Eigen::Matrix4f::Identity();
    std::deque<Cloud::Ptr> map_scans;
    for (std::size_t i = 0; i < sequence.size(); ++i) {
      const swicp::io::Scan scan = sequence.readScan(i);
      const double start = cpuMs();
      const Cloud::Ptr source = downsampled(scan, voxel);
      if (!map_scans.empty()) {
        pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
        icp.setInputSource(source);
        icp.setInputTarget(localMap(map_scans, voxel));
        icp.setMaxCorrespondenceDistance(1.0);
        icp.setMaximumIterations(30);
        icp.setTransformationEpsilon(1e-8);
        Cloud aligned;
        const Eigen::Matrix4f guess = pose * motion;
        icp.align(aligned, guess);
        const Eigen::Matrix4f result = icp.getFinalTransformation();
        if (result.allFinite()) {
          motion = pose.inverse() * result;
          pose = result;
        } else {
          pose = guess;
        }
      }
      auto world = std::make_shared<Cloud>();
      pcl::transformPointCloud(*source, *world, pose);
      map_scans.push_back(world);
      if (map_scans.size() > kMapFrames) map_scans.pop_front();
      cpu_file << cpuMs() - start << '\n';
      Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
      p.matrix() = pose.cast<double>();
      p.linear() = Eigen::Quaterniond(p.rotation()).normalized().toRotationMatrix();
      lidar.push_back(p);
    }
    // swicp_odometry's convention: the first pose is the ground truth's first pose (LiDAR frame).
    const auto& gt = sequence.groundTruth();
    const auto tr = sequence.calibTr();
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    if (gt) origin = tr ? Eigen::Isometry3d(tr->inverse() * gt->front() * *tr) : gt->front();
    for (auto& p : lidar) p = origin * p;
    swicp::io::writeKittiPoses(out / "poses.txt", tr ? swicp::io::lidarToCamera(lidar, *tr) : lidar);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "pcl_baseline_odometry: " << e.what() << '\n';
    return 1;
  }
}
