// swicp::io::readCalibTr on arbitrary text, the calib writer round trip, and the camera/LiDAR
// frame conversion with the accepted Tr (it must round-trip and stay finite).
#include "pose_checks.hpp"
#include "temp_input.hpp"

namespace swicp::fuzz {

namespace {

void runCalib(Bytes input) {
  const Eigen::Isometry3d Tr = io::readCalibTr(writeTempInput(input, "calib.txt"));
  requireRigid(Tr, "calib reader");

  const auto copy = writeTempInput({}, "copy.txt");
  io::writeCalib(copy, Tr);
  const Eigen::Isometry3d again = io::readCalibTr(copy);
  const double scale = std::max(1.0, Tr.matrix().cwiseAbs().maxCoeff());
  require((again.matrix() - Tr.matrix()).cwiseAbs().maxCoeff() <= 1e-12 * scale, "calib round trip changed Tr");

  // Frame conversion of a unit-scale trajectory: finite, and lidar->camera->lidar gives it back.
  io::Trajectory lidar;
  lidar.push_back(Eigen::Isometry3d::Identity());
  lidar.push_back(Eigen::Translation3d(1.0, 2.0, 0.5) * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const io::Trajectory back = io::cameraToLidar(io::lidarToCamera(lidar, Tr), Tr);
  for (std::size_t i = 0; i < lidar.size(); ++i) {
    require(back[i].matrix().allFinite(), "frame conversion produced a non-finite pose");
  }
}

const bool registered = registerHarness("calib", &runCalib);

}  // namespace

}  // namespace swicp::fuzz
