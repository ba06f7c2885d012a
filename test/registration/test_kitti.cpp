// SemanticICP on the six real KITTI HDL-64E scans (skipped when ../shared/data is absent).
#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>

#include "scene_helpers.hpp"
#include "swicp/registration/semantic_icp.hpp"
#include "swicp/registration/target_normals.hpp"
#include "shared_data.hpp"

namespace swicp::test {
namespace {

// A scan as a pipeline would use it: target = 0.25 m voxels with PCA normals, source = 0.8 m voxels,
// both without the returns closer than 3 m (the vehicle roof).
MapCloud::Ptr kittiTarget(const ScanCloud& scan) {
  auto target = std::make_shared<MapCloud>(registration::toMapCloud(voxelDownsample(scan, 0.25, 3.0)));
  registration::estimateNormals(*target, 10, 2);
  return target;
}

Eigen::Isometry3d align(SemanticICP<>& icp, const ScanCloud& source, const Eigen::Isometry3d& guess) {
  icp.setInputSource(std::make_shared<ScanCloud>(source));
  ScanCloud out;
  icp.align(out, guess.matrix().cast<float>());
  return toIsometry(icp.getFinalTransformation());
}

// Coarse (2 m) then fine (0.5 m) matching distance, as a frame-to-frame tracker would.
Eigen::Isometry3d coarseToFine(SemanticICP<>& icp, const ScanCloud& source, const Eigen::Isometry3d& guess) {
  icp.setMaxCorrespondenceDistance(2.0);
  const Eigen::Isometry3d coarse = align(icp, source, guess);
  icp.setMaxCorrespondenceDistance(0.5);
  return align(icp, source, coarse);
}

// The scan against a rigidly moved copy of itself with 1 cm Gaussian noise per coordinate: the copy's
// points are not the target's voxel representatives, so this exercises point-to-plane on real geometry.
TEST(Kitti, SelfRegistrationRecoversRigidMotion) {
  SWICP_REQUIRE_PATH(kittiScanPath(5));
  const ScanCloud scan = readKittiBin(kittiScanPath(0));
  ASSERT_GT(scan.size(), 100000U);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
  truth.linear() = (Eigen::AngleAxisd(2.5 * M_PI / 180, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(0.4 * M_PI / 180, Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
  truth.translation() = Eigen::Vector3d(0.75, -0.12, 0.04);
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.0F, 0.01F);
  ScanCloud copy = transformed(scan, truth.inverse());
  for (ScanPoint& p : copy) p.x += noise(rng), p.y += noise(rng), p.z += noise(rng);
  SemanticICP<> icp;
  icp.setNumberOfThreads(2);
  icp.setMaximumIterations(60);
  icp.setInputTarget(kittiTarget(scan));
  const Eigen::Isometry3d T = coarseToFine(icp, voxelDownsample(copy, 0.8, 3.0), Eigen::Isometry3d::Identity());
  ASSERT_TRUE(icp.hasConverged()) << icp.report().failure;
  const double dt = (T.translation() - truth.translation()).norm();
  const double dr = rotationErrorDeg(T.linear(), truth.linear());
  std::printf("[kitti self] error %.4f m, %.4f deg, %zu correspondences, rms %.4f m, %d iterations\n", dt, dr,
              icp.report().correspondences, icp.report().rms_residual, icp.report().iterations);
  EXPECT_LT(dt, 0.01);
  EXPECT_LT(dr, 0.05);
}

// Scan k+1 registered to scan k, constant-velocity guess. Three peer ICP implementations find
// 0.68–0.76 m per frame on these scans; each frame must fall in that band widened by 2 cm, the motion
// must be smooth (no frame differs from the mean by more than 5 cm), and residuals must be small.
TEST(Kitti, ConsecutiveScansGiveConsistentMotion) {
  SWICP_REQUIRE_PATH(kittiScanPath(5));
  std::vector<ScanCloud> scans;
  for (int i = 0; i < 6; ++i) scans.push_back(readKittiBin(kittiScanPath(i)));
  SemanticICP<> icp;
  icp.setNumberOfThreads(2);
  icp.setMaximumIterations(60);
  Eigen::Isometry3d velocity = Eigen::Isometry3d::Identity();
  std::vector<double> motion;
  for (int k = 0; k + 1 < 6; ++k) {
    icp.setInputTarget(kittiTarget(scans[static_cast<std::size_t>(k)]));
    const ScanCloud source = voxelDownsample(scans[static_cast<std::size_t>(k) + 1], 0.8, 3.0);
    velocity = coarseToFine(icp, source, velocity);
    ASSERT_TRUE(icp.hasConverged()) << "frame " << k + 1 << ": " << icp.report().failure;
    const RegistrationReport& rep = icp.report();
    std::vector<double> abs_res;
    const auto& corr = icp.lastCorrespondences();
    for (const pcl::Correspondence& c : corr) abs_res.push_back(std::sqrt(c.distance));
    std::sort(abs_res.begin(), abs_res.end());
    const double yaw = std::atan2(velocity.linear()(1, 0), velocity.linear()(0, 0)) * 180.0 / M_PI;
    std::printf(
        "[kitti %d->%d] |t| %.4f m, yaw %.3f deg, %zu/%zu matched, rms p2plane %.4f m, median |p-q| %.4f m,"
        " weakest/largest eigen %.3g, %d iterations\n",
        k + 1, k, velocity.translation().norm(), yaw, rep.correspondences, source.size(), rep.rms_residual,
        abs_res[abs_res.size() / 2], rep.eigenvalues(0) / rep.eigenvalues(5), rep.iterations);
    motion.push_back(velocity.translation().norm());
    EXPECT_GT(static_cast<double>(rep.correspondences), 0.7 * static_cast<double>(source.size()));
    EXPECT_LT(rep.rms_residual, 0.1);
  }
  const double mean = std::accumulate(motion.begin(), motion.end(), 0.0) / static_cast<double>(motion.size());
  std::printf("[kitti] mean motion %.4f m per frame\n", mean);
  for (double m : motion) {
    EXPECT_GT(m, 0.66);
    EXPECT_LT(m, 0.78);
    EXPECT_LT(std::abs(m - mean), 0.05);
  }
}

}  // namespace
}  // namespace swicp::test
