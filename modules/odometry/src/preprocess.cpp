#include "swicp/odometry/preprocess.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "swicp/map/voxel_table.hpp"

namespace swicp::odometry {

namespace {

// Clamped so that absurd coordinates cannot overflow the integer cast (undefined behaviour).
std::int32_t cell(double coordinate, double inv_voxel) {
  return static_cast<std::int32_t>(std::clamp(std::floor(coordinate * inv_voxel), -2.0e9, 2.0e9));
}

map::VoxelKey keyOf(const ScanPoint& p, double inv_voxel) {
  return {cell(p.x, inv_voxel), cell(p.y, inv_voxel), cell(p.z, inv_voxel)};
}

/// Whether keyOf(p) is `key`, decided without floor(): floor(v) = k exactly when k <= v < k + 1. A
/// false answer is not final (a clamped key), so callers fall back to keyOf.
bool inVoxel(const ScanPoint& p, double inv_voxel, const map::VoxelKey& key) {
  const auto within = [inv_voxel](double coordinate, std::int32_t k) {
    const double v = coordinate * inv_voxel;
    return v >= k && v < k + 1.0;
  };
  return within(p.x, key.x) && within(p.y, key.y) && within(p.z, key.z);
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

namespace {

/// Keeps the first point of each voxel among those `keep` accepts, in input order. A flat
/// open-addressing set: std::unordered_set allocated one node per kept point and cleared a bucket
/// array as large as the scan every frame.
template <typename Keep>
Cloud firstPerVoxel(const Cloud& scan, double voxel_size, Keep&& keep) {
  Cloud out = withHeaderOf(scan);
  out.reserve(scan.size() / 8 + 1);
  map::VoxelTable<std::uint8_t> occupied;
  occupied.reserve(scan.size() / 16);  // a guess at what is kept, to skip the first rehashes
  const double inv = 1.0 / voxel_size;
  // A scan's neighbouring returns mostly share a voxel: one in the voxel of the previous accepted point
  // is known to be a repeat without a hash lookup, and mostly without computing its key.
  map::VoxelKey previous{};
  bool has_previous = false;
  for (const auto& p : scan) {
    // A repeat is dropped whether or not `keep` accepts it, so that test can wait (a non-finite
    // return is never in a voxel).
    if (has_previous && inVoxel(p, inv, previous)) continue;
    if (!isFinite(p) || !keep(p)) continue;
    const map::VoxelKey key = keyOf(p, inv);
    if (has_previous && key == previous) continue;
    previous = key;
    has_previous = true;
    const std::size_t before = occupied.size();
    (void)occupied[key];
    if (occupied.size() != before) out.push_back(p);
  }
  finish(out);
  return out;
}

}  // namespace

Cloud voxelDownsample(const Cloud& scan, double voxel_size) {
  return firstPerVoxel(scan, voxel_size, [](const ScanPoint&) { return true; });
}

Cloud cropAndDownsample(const Cloud& scan, double min_range, double max_range, double voxel_size) {
  const double min_sq = min_range * min_range;
  const double max_sq = max_range * max_range;
  return firstPerVoxel(scan, voxel_size, [&](const ScanPoint& p) {
    // Same test, in the same precision, as cropRange.
    const double sq = double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z;
    return sq >= min_sq && sq <= max_sq;
  });
}

void correctVerticalAngle(Cloud& scan, double degrees) {
  if (degrees == 0.0) return;
  // A rotation in each point's own vertical plane: (horizontal distance, height) turns by the angle.
  const double angle = degrees * std::numbers::pi / 180.0;
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  for (auto& p : scan) {
    const double horizontal = std::hypot(double(p.x), double(p.y));
    if (!(horizontal > 1e-9)) continue;
    const double turned = c * horizontal - s * p.z;
    const double scale = turned / horizontal;
    p.z = static_cast<float>(s * horizontal + c * p.z);
    p.x = static_cast<float>(p.x * scale);
    p.y = static_cast<float>(p.y * scale);
  }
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
