#pragma once
// The ego vehicle's sensor pose over time: either driven along a road with a planned speed profile
// (speed changes, braking for curves, stops) riding on the ground (so it pitches and rolls with the
// relief), or replayed from a recorded trajectory. Poses are tabulated at 100 Hz and interpolated, so
// a skewed sweep can ask for the pose at any firing time.
#include <functional>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/StdVector>

#include "swicp/sim/path.hpp"
#include "swicp/sim/random.hpp"

namespace swicp::sim {

using PoseList = std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>;

struct SpeedPlan {
  double v_min = 5.0;  // m/s, range of cruising speeds
  double v_max = 12.0;
  double change_min = 60.0;  // m between cruise-speed changes
  double change_max = 180.0;
  double lateral_accel = 2.0;  // m/s^2 allowed in curves
  double accel = 1.2;          // m/s^2
  double decel = 2.0;          // m/s^2
  std::vector<double> stops;   // arc lengths where the ego stops
  double stop_min = 2.0;       // s
  double stop_max = 6.0;
};

/// Arc length of the ego at times k*dt, k = 0..count-1, starting at s_start.
std::vector<double> planArcLength(const Path2D& path, const SpeedPlan& plan, double s_start, double dt,
                                  std::size_t count, Rng& rng);

class EgoMotion {
 public:
  static constexpr double kTableDt = 0.01;
  /// Road-driven: `height(x, y)` is the ground under the wheels.
  static EgoMotion driven(const Path2D& road, double lateral, const std::vector<double>& arc_length,
                          const std::function<double(double, double)>& height, double mount_height);
  /// Replayed: sensor poses at t = k*period (world frame, z up); arc length from the poses.
  static EgoMotion recorded(const PoseList& poses, double period);
  /// Already sampled motion (carried platforms): poses and ego-road arc lengths at t = k*dt.
  static EgoMotion tabulated(const PoseList& poses, const std::vector<double>& road_arc, double dt);

  /// Sensor pose in the world at time t (seconds since frame 0), clamped to the table.
  [[nodiscard]] Eigen::Isometry3d pose(double t) const;
  /// Distance travelled along the ego road at time t.
  [[nodiscard]] double arcLength(double t) const;
  [[nodiscard]] double duration() const { return dt_ * static_cast<double>(positions_.size() - 1); }

 private:
  double dt_ = kTableDt;
  std::vector<Eigen::Vector3d, Eigen::aligned_allocator<Eigen::Vector3d>> positions_;
  std::vector<Eigen::Quaterniond, Eigen::aligned_allocator<Eigen::Quaterniond>> rotations_;
  std::vector<double> arc_;
};

}  // namespace swicp::sim
