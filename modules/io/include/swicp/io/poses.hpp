#pragma once
// Trajectory and calibration text files.
//   KITTI poses: one pose a line, 12 numbers = the top 3x4 of the 4x4 matrix, row-major.
//   TUM poses:   "time tx ty tz qx qy qz qw" a line.
//   calib.txt:   "Key: numbers" lines; `Tr:` (12 numbers, row-major 3x4) maps LiDAR (velodyne)
//                coordinates to the left camera frame.
//   times.txt:   one timestamp (seconds) a line, non-decreasing.
// Readers throw swicp::Error "file:line: ..." for anything malformed.
#include <filesystem>
#include <fstream>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include "swicp/io/line_appender.hpp"

namespace swicp::io {

using Trajectory = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

/// Tolerance of the rigidity check: ‖RᵀR − I‖_F must not exceed it (KITTI files carry 7 digits).
inline constexpr double kRotationTolerance = 1e-3;
/// Largest accepted translation component (m); larger values are treated as a corrupt file.
inline constexpr double kMaxTranslation = 1e9;

/// Reads a KITTI pose file. Each line must hold exactly 12 finite numbers whose rotation part is a
/// rotation (‖RᵀR − I‖_F ≤ kRotationTolerance, det R > 0) and translation components ≤ kMaxTranslation.
/// Blank lines are allowed only at the end.
/// The matrices are kept exactly as written (no re-orthonormalisation), as the KITTI devkit does.
Trajectory readKittiPoses(const std::filesystem::path& path);
void writeKittiPoses(const std::filesystem::path& path, const Trajectory& poses);

/// Streams a KITTI pose file, one line per append(); each line is flushed so a crash loses nothing.
class KittiPoseWriter {
 public:
  KittiPoseWriter() = default;
  explicit KittiPoseWriter(const std::filesystem::path& path) { open(path); }
  void open(const std::filesystem::path& path);
  void append(const Eigen::Isometry3d& pose);
  [[nodiscard]] bool isOpen() const { return out_.isOpen(); }

 private:
  LineAppender out_;
};

/// TUM format: "time tx ty tz qx qy qz qw"; times.size() must equal poses.size().
void writeTumPoses(const std::filesystem::path& path, const Trajectory& poses, const std::vector<double>& times);
/// Reads a TUM file (8 numbers a line, '#' comment lines allowed); times go to *times when given.
Trajectory readTumPoses(const std::filesystem::path& path, std::vector<double>* times = nullptr);

class TumPoseWriter {
 public:
  TumPoseWriter() = default;
  explicit TumPoseWriter(const std::filesystem::path& path) { open(path); }
  void open(const std::filesystem::path& path);
  void append(const Eigen::Isometry3d& pose, double time);
  [[nodiscard]] bool isOpen() const { return out_.isOpen(); }

 private:
  LineAppender out_;
};

/// The `Tr:` entry of a KITTI calib.txt (also accepted: `Tr_velo_to_cam:`). Throws if absent or malformed.
Eigen::Isometry3d readCalibTr(const std::filesystem::path& path);
/// Writes a calib.txt holding only the `Tr:` line.
void writeCalib(const std::filesystem::path& path, const Eigen::Isometry3d& Tr);

/// times.txt: one finite, non-decreasing number a line.
std::vector<double> readTimes(const std::filesystem::path& path);
void writeTimes(const std::filesystem::path& path, const std::vector<double>& times);

/// LiDAR-frame poses (relative to the first LiDAR frame) to camera-frame poses: Tr · T · Tr⁻¹.
Trajectory lidarToCamera(const Trajectory& lidar_poses, const Eigen::Isometry3d& Tr);
/// The inverse conversion: Tr⁻¹ · T · Tr.
Trajectory cameraToLidar(const Trajectory& camera_poses, const Eigen::Isometry3d& Tr);

/// Formats a pose as the 12 numbers of a KITTI line (no newline).
std::string kittiPoseLine(const Eigen::Isometry3d& pose);

}  // namespace swicp::io
