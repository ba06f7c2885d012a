#pragma once
// Online self-calibration of a spinning LiDAR's common elevation bias (issue #15).
//
// A bias b tilts every beam by the same angle, so a return at range ρ sits ρ·b too low or high: a flat
// road becomes a shallow cone around the sensor. One scan cannot tell that cone from the street's own
// cross-section (curbs, sidewalks, terrain rising away from the road: docs/results.md section 4), but two
// scans of the same ground from places d metres apart can: the world is rigid, the cone moves with the
// sensor. So every time the sensor has travelled `baseline` metres, the current scan is registered to the
// scan kept from the last such place with seven unknowns — the relative pose and the correction c that,
// applied to both scans' elevations, makes them agree. The residual c leaves is (ρ_now − ρ_then)·(b − c),
// about ±d·(b − c) ahead and behind, which no rigid motion can mimic.
//
// Each pair gives one measurement with its variance; the estimate is their precision-weighted mean, its
// uncertainty the larger of the formal one and the spread between pairs (pairs see different streets,
// and the formal variance ignores how the street's shape leaks in). Modes: off (nothing is measured),
// on (the estimate is applied from the first pair), auto (applied once enough pairs agree: observable).
// auto also asks single pairs to agree within max_spread: pairs that scatter more than a tenth of a degree
// (a real OS1-64 by a river: 0.25) say the error is not one common bias, and a mean of them is no
// calibration however many there are.
#include <cstddef>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "swicp/map/voxel_map.hpp"
#include "swicp/odometry/config.hpp"
#include "swicp/odometry/frame_result.hpp"
#include "swicp/odometry/preprocess.hpp"

namespace swicp::odometry {

/// One scan pair's answer: the elevation correction (rad) that makes the two scans agree, and its variance.
struct PairMeasurement {
  double correction = 0.0;  // rad, absolute (what the raw scans need)
  double variance = 0.0;    // rad²
  std::size_t correspondences = 0;
};

class ElevationCalibrator {
 public:
  struct Settings {
    ElevationCalibration mode = ElevationCalibration::automatic;
    double baseline = 16.0;       // m travelled between the two scans of a pair
    double max_sigma_deg = 0.02;  // auto: applied once the uncertainty is below this ...
    int min_pairs = 10;           // ... at least this many pairs were measured
    double max_spread_deg = 0.1;  // ... and single pairs scatter less than this about the estimate
    map::VoxelMapConfig map;      // normals of the kept scan: the local map's settings, with a wider radius
    double map_voxel = 0.8;       // m; spacing of the scans handed to observe()
  };

  explicit ElevationCalibrator(const Settings& settings);

  [[nodiscard]] bool enabled() const { return settings_.mode != ElevationCalibration::off; }
  /// Degrees to add to the scans' elevation from the next frame on.
  [[nodiscard]] double correctionDeg() const { return estimate_.applied_deg; }
  [[nodiscard]] const ElevationBiasEstimate& estimate() const { return estimate_; }

  /// An accepted frame: `map_points` (dense) and `source` (sparse) in the sensor frame, deskewed and
  /// corrected by correctionDeg() in total; `pose` its registered pose.
  void observe(const Cloud& map_points, const Cloud& source, const Eigen::Isometry3d& pose);
  /// After a map reset the odometry's poses no longer relate the kept scan to the next: drop it.
  void forgetKeyframe() { keyframe_.reset(); }

 private:
  struct Keyframe {
    std::unique_ptr<map::VoxelMap> map;  // the kept scan with normals, in its own sensor frame
    Eigen::Isometry3d pose;
    double applied_rad;
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };

  void keep(const Cloud& map_points, const Eigen::Isometry3d& pose, double applied_rad);
  void fuse(const PairMeasurement& m);

  Settings settings_;
  std::optional<Keyframe> keyframe_;
  std::vector<PairMeasurement> measurements_;
  ElevationBiasEstimate estimate_;
};

/// The settings of the map that holds one kept scan: the local map's, with a normal radius for a scan
/// of `map_voxel` spacing and voxels as large as it.
map::VoxelMapConfig keptScanMapConfig(map::VoxelMapConfig map, double map_voxel);

/// Registers `source` (corrected by source_rad) to the kept scan `key` (corrected by key_rad) from
/// `guess` (source frame -> key frame) with the relative pose and a common elevation correction as
/// unknowns; empty when too few correspondences or the system is singular. Exposed for tests.
std::optional<PairMeasurement> measureElevationPair(const map::VoxelMap& key, double key_rad, const Cloud& source,
                                                    double source_rad, const Eigen::Isometry3d& guess,
                                                    double max_distance);

}  // namespace swicp::odometry
