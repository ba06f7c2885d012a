#pragma once
// What earlier scans saw through. A spinning or solid-state LiDAR's ray that returned at range R says
// the space along it, up to R, was empty. A point of the current scan that lies, seen from an earlier
// sensor pose, well in front of every return around its direction stands where there was nothing:
// something moved in. This is the visibility test of range-image change detection (as in the
// dynamic-point removal literature, e.g. Kim & Kim's "Remove, then Revert", 2020); static surfaces
// pass it because the earlier rays ended on them, or behind an occluder in front of them.
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "swicp/odometry/preprocess.hpp"

namespace swicp::odometry {

/// The ranges of one scan binned by direction (azimuth x elevation cells), with the sensor's pose.
class RangeImage {
 public:
  /// Cell edge in degrees: finer than a 64-beam sensor's row spacing (0.42 deg) leaves empty rows, which
  /// the 3 x 3 look-up bridges; coarser would merge a pole with the wall behind it.
  static constexpr double kCellDegrees = 0.4;

  /// Buffers one image can hand to the next, so building one every frame allocates nothing.
  struct Binned {
    int row, column;
    float range;
  };
  struct Scratch {
    std::vector<Binned> returns;
    std::vector<float> image;
  };

  /// `scan` in the sensor frame, returns between min_range and max_range; `pose` sensor -> world.
  RangeImage(const Cloud& scan, const Eigen::Isometry3d& pose, double min_range, double max_range,
             Scratch* scratch = nullptr);

  /// The shortest return in the 3 x 3 cells around the direction of `world_point` from this scan's sensor,
  /// and that point's range; nullopt when fewer than two of those cells hold a return (no evidence).
  struct Look {
    float nearest_return = 0.0F;  // m
    float point_range = 0.0F;     // m
  };
  [[nodiscard]] std::optional<Look> look(const Eigen::Vector3d& world_point) const;

 private:
  friend class FreeSpaceHistory;  // recycles a retired image's storage
  [[nodiscard]] int rowOf(double elevation) const;
  [[nodiscard]] static int columnOf(double azimuth);

  Eigen::Isometry3d world_to_sensor_;
  int first_row_ = 0;  // the lowest elevation row that holds a return
  int rows_ = 0;
  std::vector<float> ranges_;  // rows_ x columns, +inf = no return
};

/// Range images of recent scans, so the change test can look `lookback` seconds into the past: far
/// enough that a car driving away from its old place has left it, near enough that the view is alike.
/// 2 s was chosen on training seed 391 (urban-dynamic, 40 frames, frames 10-39 tested): precision /
/// recall of the moving points 0.83 / 0.43 with a 1 s look-back, 0.85 / 0.47 with 2 s.
class FreeSpaceHistory {
 public:
  explicit FreeSpaceHistory(double lookback_seconds = 2.0) : lookback_(lookback_seconds) {}
  /// Keeps the range image of `scan` (sensor frame, at `pose`) taken at `time` (s, increasing) when the
  /// newest kept one is half a look-back old, forgetting the oldest.
  void remember(const Cloud& scan, const Eigen::Isometry3d& pose, double min_range, double max_range, double time);
  /// The older of the two kept images (half to one look-back old, plus a frame); null when there is none.
  [[nodiscard]] const RangeImage* past() const;
  void clear() { images_.clear(); }

 private:
  struct Timed {
    RangeImage image;
    double time;
  };
  double lookback_;
  std::deque<Timed> images_;
  RangeImage::Scratch scratch_;
};

}  // namespace swicp::odometry
