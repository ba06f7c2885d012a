#pragma once
// A planar curve sampled uniformly in arc length (roads, trails, agent routes). An optional height per
// sample carries the z of recorded trajectories.
#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>

namespace swicp::sim {

using Points2d = std::vector<Eigen::Vector2d, Eigen::aligned_allocator<Eigen::Vector2d>>;

struct PathSample {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading = 0.0;  // rad, direction of travel
  double curvature = 0.0;
  double z = 0.0;
};

class Path2D {
 public:
  static constexpr double kSpacing = 0.5;  // m between samples
  Path2D() = default;
  /// Resamples a polyline (consecutive duplicates allowed) at kSpacing; `z` optional (same size).
  static Path2D fromPolyline(const Points2d& points, const std::vector<double>& z = {});
  /// Integrates a curvature profile given at kSpacing steps from a start pose.
  static Path2D fromCurvature(const Eigen::Vector2d& start, double heading, const std::vector<double>& curvature);

  [[nodiscard]] double length() const {
    return points_.empty() ? 0.0 : kSpacing * static_cast<double>(points_.size() - 1);
  }
  [[nodiscard]] bool empty() const { return points_.size() < 2; }
  [[nodiscard]] const Points2d& points() const { return points_; }
  /// Interpolated sample at arc length s (clamped to the ends).
  [[nodiscard]] PathSample at(double s) const;
  /// Point at arc length s shifted `lateral` metres to the left of the direction of travel.
  [[nodiscard]] Eigen::Vector2d offsetPoint(double s, double lateral) const;
  /// Largest |curvature| within [s0, s1].
  [[nodiscard]] double maxCurvature(double s0, double s1) const;

 private:
  void computeDerived();
  Points2d points_;
  std::vector<double> heading_;
  std::vector<double> curvature_;
  std::vector<double> z_;
};

}  // namespace swicp::sim
