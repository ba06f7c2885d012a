// The trajectory text readers on the same bytes: readKittiPoses, readTumPoses, readTimes, and the
// KITTI writer round trip.
#include <cmath>

#include "pose_checks.hpp"
#include "temp_input.hpp"

namespace swicp::fuzz {

namespace {

void checkKittiRoundTrip(const io::Trajectory& poses) {
  const auto copy = writeTempInput({}, "copy.txt");
  io::writeKittiPoses(copy, poses);
  const io::Trajectory again = io::readKittiPoses(copy);
  require(again.size() == poses.size(), "KITTI round trip changed the pose count");
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // "%.12e" keeps 13 significant digits: a relative change below 1e-12 per entry.
    const Eigen::Matrix4d difference = again[i].matrix() - poses[i].matrix();
    const double scale = std::max(1.0, poses[i].matrix().cwiseAbs().maxCoeff());
    require(difference.cwiseAbs().maxCoeff() <= 1e-12 * scale, "KITTI round trip changed a pose");
  }
}

void runPoses(Bytes input) {
  const auto path = writeTempInput(input, "poses.txt");
  bool any_accepted = false;
  ignoreRejection([&] {
    std::vector<double> times;
    const io::Trajectory tum = io::readTumPoses(path, &times);
    require(!tum.empty() && times.size() == tum.size(), "TUM reader: empty or count mismatch");
    for (const auto& pose : tum) requireRigid(pose, "TUM reader");
    for (const double t : times) require(std::isfinite(t), "TUM reader: non-finite time");
    any_accepted = true;
  });
  ignoreRejection([&] {
    const std::vector<double> times = io::readTimes(path);
    for (std::size_t i = 0; i < times.size(); ++i) {
      require(std::isfinite(times[i]), "times reader: non-finite time");
      require(i == 0 || times[i] >= times[i - 1], "times reader: time goes backwards");
    }
    any_accepted = true;
  });
  // The KITTI reader last and unguarded: its rejection is this harness's rejection, unless another
  // reader accepted the bytes.
  try {
    const io::Trajectory poses = io::readKittiPoses(path);
    require(!poses.empty(), "KITTI reader returned no pose without an error");
    for (const auto& pose : poses) requireRigid(pose, "KITTI reader");
    checkKittiRoundTrip(poses);
  } catch (const swicp::Error&) {
    if (!any_accepted) throw;
  }
}

const bool registered = registerHarness("poses", &runPoses);

}  // namespace

}  // namespace swicp::fuzz
