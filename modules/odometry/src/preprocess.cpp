#include "swicp/odometry/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

namespace swicp::odometry {

namespace {

struct VoxelKey {
  std::int32_t x, y, z;
  bool operator==(const VoxelKey&) const = default;
};

struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const {
    // The usual spatial-hash primes (Teschner et al. 2003).
    return static_cast<std::size_t>((static_cast<std::uint64_t>(k.x) * 73856093U) ^
                                    (static_cast<std::uint64_t>(k.y) * 19349669U) ^
                                    (static_cast<std::uint64_t>(k.z) * 83492791U));
  }
};

// Clamped so that absurd coordinates cannot overflow the integer cast (undefined behaviour).
std::int32_t cell(double coordinate, double inv_voxel) {
  return static_cast<std::int32_t>(std::clamp(std::floor(coordinate * inv_voxel), -2.0e9, 2.0e9));
}

bool isFinite(const ScanPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

Cloud withHeaderOf(const Cloud& scan) {
  Cloud out;
  out.header = scan.header;
  out.is_dense = true;
  return out;
}

void finish(Cloud& out) {
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
}

}  // namespace

Cloud cropRange(const Cloud& scan, double min_range, double max_range) {
  Cloud out = withHeaderOf(scan);
  out.reserve(scan.size());
  const double min_sq = min_range * min_range;
  const double max_sq = max_range * max_range;
  for (const auto& p : scan) {
    if (!isFinite(p)) continue;
    const double sq = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    if (sq >= min_sq && sq <= max_sq) out.push_back(p);
  }
  finish(out);
  return out;
}

Cloud voxelDownsample(const Cloud& scan, double voxel_size) {
  Cloud out = withHeaderOf(scan);
  std::unordered_set<VoxelKey, VoxelKeyHash> occupied;
  occupied.reserve(scan.size());
  out.reserve(scan.size() / 4 + 1);
  const double inv = 1.0 / voxel_size;
  for (const auto& p : scan) {
    if (!isFinite(p)) continue;
    const VoxelKey key{cell(p.x, inv), cell(p.y, inv), cell(p.z, inv)};
    if (occupied.insert(key).second) out.push_back(p);
  }
  finish(out);
  return out;
}

bool hasPointTimes(const Cloud& scan) {
  if (scan.empty()) return false;
  const float first = scan.front().time;
  for (const auto& p : scan) {
    if (p.time != first) return true;
  }
  return false;
}

Cloud deskew(const Cloud& scan, const Eigen::Isometry3d& frame_motion, double period, double reference_time) {
  Cloud out = scan;
  if (period <= 0.0) return out;
  const Eigen::AngleAxisd rotation(frame_motion.rotation());
  const Eigen::Vector3d translation = frame_motion.translation();
  for (auto& p : out) {
    const double s = (double(p.time) - reference_time) / period;
    const Eigen::Matrix3d r = Eigen::AngleAxisd(s * rotation.angle(), rotation.axis()).toRotationMatrix();
    const Eigen::Vector3d moved = r * Eigen::Vector3d(p.x, p.y, p.z) + s * translation;
    p.x = static_cast<float>(moved.x());
    p.y = static_cast<float>(moved.y());
    p.z = static_cast<float>(moved.z());
  }
  return out;
}

}  // namespace swicp::odometry
