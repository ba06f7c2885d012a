#include "swicp/io/poses.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "swicp/core/error.hpp"
#include "text_lines.hpp"

namespace swicp::io {
namespace {

std::string formatNumber(double value) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.12e", value);
  return buffer.data();
}

/// Rejects matrices that are not rotations; KITTI's 7-digit files are rigid to ~1e-6.
void checkRotation(const Eigen::Matrix3d& R, const std::filesystem::path& path, std::size_t line) {
  const double deviation = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (deviation > kRotationTolerance) {
    failAtLine(path, line, "rotation part is not orthonormal (|R^T R - I| = " + formatNumber(deviation) + " > 1e-3)");
  }
  if (R.determinant() <= 0.0) failAtLine(path, line, "rotation part has det <= 0 (a reflection, not a rotation)");
}

/// Beyond 1e9 m (far past any geodetic coordinate) squared distances overflow float32, which the KITTI
/// metric uses; such a value is a corrupt file, not a trajectory.
void checkTranslation(const Eigen::Vector3d& t, const std::filesystem::path& path, std::size_t line) {
  if (t.cwiseAbs().maxCoeff() > kMaxTranslation) {
    failAtLine(path, line,
               "translation " + formatNumber(t.cwiseAbs().maxCoeff()) + " m is implausibly large (> 1e9 m)");
  }
}

Eigen::Isometry3d poseFromRowMajor(const std::vector<double>& v, std::size_t first) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) pose.matrix()(r, c) = v[first + static_cast<std::size_t>(4 * r + c)];
  }
  return pose;
}

void requireNoGapBlank(const std::vector<detail::TextLine>& lines, std::size_t index,
                       const std::filesystem::path& path) {
  for (std::size_t j = index + 1; j < lines.size(); ++j) {
    if (!detail::isBlank(lines[j].text)) {
      failAtLine(path, lines[index].number, "blank line inside the file (only trailing blank lines are allowed)");
    }
  }
}

void closeOrFail(std::ofstream& out, const std::filesystem::path& path) {
  out.close();
  if (!out) fail(path, "write failed");
}

std::string tumLine(const Eigen::Isometry3d& pose, double time) {
  Eigen::Quaterniond q(pose.rotation());
  q.normalize();
  const Eigen::Vector3d t = pose.translation();
  std::ostringstream line;
  line << std::setprecision(17) << time << ' ' << std::setprecision(10) << t.x() << ' ' << t.y() << ' ' << t.z() << ' '
       << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w();
  return line.str();
}

}  // namespace

std::string kittiPoseLine(const Eigen::Isometry3d& pose) {
  std::string line;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) {
      if (!line.empty()) line += ' ';
      line += formatNumber(pose.matrix()(r, c));
    }
  }
  return line;
}

Trajectory readKittiPoses(const std::filesystem::path& path) {
  const auto lines = detail::readLines(path);
  Trajectory poses;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (detail::isBlank(lines[i].text)) {
      requireNoGapBlank(lines, i, path);
      break;
    }
    const std::vector<double> v = detail::parseNumbers(lines[i].text, path, lines[i].number);
    if (v.size() != 12) {
      failAtLine(path, lines[i].number,
                 "expected 12 numbers (a row-major 3x4 pose), found " + std::to_string(v.size()));
    }
    Eigen::Isometry3d pose = poseFromRowMajor(v, 0);
    checkRotation(pose.linear(), path, lines[i].number);
    checkTranslation(pose.translation(), path, lines[i].number);
    poses.push_back(pose);
  }
  if (poses.empty()) fail(path, "no poses in file");
  return poses;
}

void writeKittiPoses(const std::filesystem::path& path, const Trajectory& poses) {
  std::ofstream out;
  detail::openForWriting(out, path);
  for (const auto& pose : poses) out << kittiPoseLine(pose) << '\n';
  closeOrFail(out, path);
}

void KittiPoseWriter::open(const std::filesystem::path& path) { out_.open(path, /*create_parent=*/true); }

void KittiPoseWriter::append(const Eigen::Isometry3d& pose) { out_.append(kittiPoseLine(pose)); }

void writeTumPoses(const std::filesystem::path& path, const Trajectory& poses, const std::vector<double>& times) {
  if (times.size() != poses.size()) {
    fail(path, "cannot write TUM poses: " + std::to_string(poses.size()) + " poses but " +
                   std::to_string(times.size()) + " timestamps");
  }
  std::ofstream out;
  detail::openForWriting(out, path);
  for (std::size_t i = 0; i < poses.size(); ++i) out << tumLine(poses[i], times[i]) << '\n';
  closeOrFail(out, path);
}

Trajectory readTumPoses(const std::filesystem::path& path, std::vector<double>* times) {
  Trajectory poses;
  std::vector<double> stamps;
  for (const auto& line : detail::readLines(path)) {
    if (detail::isBlank(line.text) || line.text.find_first_not_of(" \t") == line.text.find('#')) continue;
    const std::vector<double> v = detail::parseNumbers(line.text, path, line.number);
    if (v.size() != 8)
      failAtLine(path, line.number,
                 "expected 8 numbers (time tx ty tz qx qy qz qw), found " + std::to_string(v.size()));
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (std::abs(q.norm() - 1.0) > kRotationTolerance) failAtLine(path, line.number, "quaternion is not unit length");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.normalized().toRotationMatrix();
    pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    checkTranslation(pose.translation(), path, line.number);
    poses.push_back(pose);
    stamps.push_back(v[0]);
  }
  if (poses.empty()) fail(path, "no poses in file");
  if (times != nullptr) *times = std::move(stamps);
  return poses;
}

void TumPoseWriter::open(const std::filesystem::path& path) { out_.open(path, /*create_parent=*/true); }

void TumPoseWriter::append(const Eigen::Isometry3d& pose, double time) { out_.append(tumLine(pose, time)); }

Eigen::Isometry3d readCalibTr(const std::filesystem::path& path) {
  for (const auto& line : detail::readLines(path)) {
    const auto colon = line.text.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.text.substr(0, colon);
    if (key != "Tr" && key != "Tr_velo_to_cam") continue;
    const std::vector<double> v = detail::parseNumbers(line.text.substr(colon + 1), path, line.number);
    if (v.size() != 12) {
      failAtLine(path, line.number, "Tr needs 12 numbers (row-major 3x4), found " + std::to_string(v.size()));
    }
    Eigen::Isometry3d Tr = poseFromRowMajor(v, 0);
    checkRotation(Tr.linear(), path, line.number);
    checkTranslation(Tr.translation(), path, line.number);
    return Tr;
  }
  fail(path, "no 'Tr:' line (LiDAR-to-camera transform) in calibration file");
}

void writeCalib(const std::filesystem::path& path, const Eigen::Isometry3d& Tr) {
  std::ofstream out;
  detail::openForWriting(out, path);
  out << "Tr: " << kittiPoseLine(Tr) << '\n';
  closeOrFail(out, path);
}

std::vector<double> readTimes(const std::filesystem::path& path) {
  const auto lines = detail::readLines(path);
  std::vector<double> times;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (detail::isBlank(lines[i].text)) {
      requireNoGapBlank(lines, i, path);
      break;
    }
    const std::vector<double> v = detail::parseNumbers(lines[i].text, path, lines[i].number);
    if (v.size() != 1) failAtLine(path, lines[i].number, "expected one timestamp, found " + std::to_string(v.size()));
    if (!times.empty() && v[0] < times.back()) failAtLine(path, lines[i].number, "timestamp goes backwards");
    times.push_back(v[0]);
  }
  return times;
}

void writeTimes(const std::filesystem::path& path, const std::vector<double>& times) {
  std::ofstream out;
  detail::openForWriting(out, path);
  for (const double t : times) {
    if (!std::isfinite(t)) fail(path, "refusing to write a non-finite timestamp");
    out << formatNumber(t) << '\n';
  }
  closeOrFail(out, path);
}

namespace {

/// The exact matrix inverse: published Tr matrices are orthonormal only to ~1e-6, so the rigid inverse
/// (transpose) would make Tr·I·Tr⁻¹ differ from I by that much.
Eigen::Isometry3d generalInverse(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d inverse;
  inverse.matrix() = T.matrix().inverse();
  return inverse;
}

}  // namespace

Trajectory lidarToCamera(const Trajectory& lidar_poses, const Eigen::Isometry3d& Tr) {
  const Eigen::Isometry3d Tr_inv = generalInverse(Tr);
  Trajectory out;
  out.reserve(lidar_poses.size());
  for (const auto& T : lidar_poses) out.push_back(Tr * T * Tr_inv);
  return out;
}

Trajectory cameraToLidar(const Trajectory& camera_poses, const Eigen::Isometry3d& Tr) {
  const Eigen::Isometry3d Tr_inv = generalInverse(Tr);
  Trajectory out;
  out.reserve(camera_poses.size());
  for (const auto& T : camera_poses) out.push_back(Tr_inv * T * Tr);
  return out;
}

}  // namespace swicp::io
