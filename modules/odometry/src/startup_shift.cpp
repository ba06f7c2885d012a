#include "startup_shift.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include "swicp/map/voxel_table.hpp"

namespace swicp::odometry {

namespace {

/// The cell of a point, or none far outside any map (whose index would overflow).
std::optional<map::VoxelKey> cellOf(const Eigen::Vector3d& p, double inverse_cell) {
  const Eigen::Vector3d scaled = (p * inverse_cell).array().floor();
  if (!scaled.allFinite() || scaled.cwiseAbs().maxCoeff() > 1.0e9) return std::nullopt;
  return map::VoxelKey{static_cast<std::int32_t>(scaled.x()), static_cast<std::int32_t>(scaled.y()),
                       static_cast<std::int32_t>(scaled.z())};
}

}  // namespace

std::optional<Eigen::Vector2d> bestHorizontalShift(const pcl::PointCloud<MapPoint>& map, const Cloud& scan,
                                                   const Eigen::Isometry3d& pose, double cell, double reach) {
  if (!(cell > 0.0) || !(reach >= 0.0)) return std::nullopt;
  const double inverse = 1.0 / cell;
  map::VoxelTable<std::uint8_t> occupied;
  for (const auto& p : map) {
    if (const auto key = cellOf(Eigen::Vector3d(p.x, p.y, p.z), inverse)) occupied[*key] = 1;
  }
  map::VoxelTable<std::uint8_t> seen;
  std::vector<map::VoxelKey> scan_cells;
  for (const auto& p : scan) {
    const auto key = cellOf(pose * Eigen::Vector3d(p.x, p.y, p.z), inverse);
    if (!key) continue;
    const std::size_t before = seen.size();
    (void)seen[*key];
    if (seen.size() != before) scan_cells.push_back(*key);
  }
  const int steps = static_cast<int>(std::floor(reach * inverse));
  std::size_t best_overlap = 0;
  Eigen::Vector2i best{0, 0};
  // Row by row from -steps; a tie keeps the smaller shift, so that a featureless scene stays put.
  for (int dx = -steps; dx <= steps; ++dx) {
    for (int dy = -steps; dy <= steps; ++dy) {
      std::size_t overlap = 0;
      for (const map::VoxelKey& k : scan_cells) overlap += occupied.find({k.x + dx, k.y + dy, k.z}) != nullptr;
      const bool smaller = dx * dx + dy * dy < best.squaredNorm();
      if (overlap > best_overlap || (overlap == best_overlap && overlap > 0 && smaller)) {
        best_overlap = overlap;
        best = {dx, dy};
      }
    }
  }
  if (best_overlap == 0) return std::nullopt;
  return Eigen::Vector2d(best.x() * cell, best.y() * cell);
}

}  // namespace swicp::odometry
