#pragma once
// The `auto` sizes: voxel sizes and the initial correspondence distance chosen from the first usable
// scan, so that one configuration serves a 100 m car LiDAR and a hand-held scanner in a courtyard.
//
// Rule (numbers and measurements in docs/config.md):
//   s = min(1, p90 range / auto_reference_range)        scene scale of the cropped scan
//   registration voxel = 1.5 m · s, map voxel = 0.8 m · s, initial threshold = 2 m · s
//   then both voxels shrink by √2 steps (to 5 cm at least) until the registration subset keeps
//   auto_min_points points.
// A car scan (p90 ≥ 20 m, ≥ 1,400 points left at 1.5 m on every car LiDAR measured) keeps the
// car-tuned 0.8 / 1.5 / 2 m; the hand-held Livox keyframes of ../shared/data (p90 27 m, but only 4-5k
// points) shrink to 0.2 / 0.375 m. Later, DensityController (below) may step them finer while the
// registrations predict a worse precision than odometry.target_precision.
#include <cstddef>
#include <vector>

#include "swicp/odometry/config.hpp"
#include "swicp/odometry/preprocess.hpp"

namespace swicp::odometry {

struct ScanScale {
  double map_voxel = 0.8;               // m
  double registration_voxel = 1.5;      // m
  double initial_threshold = 2.0;       // m
  double range_p90 = 0.0;               // m, of the cropped scan (0: no usable point)
  std::size_t registration_points = 0;  // size of the registration subset with these voxels
};

/// The car-tuned sizes that `auto` scales (m).
inline constexpr double kCarMapVoxel = 0.8;
inline constexpr double kCarRegistrationVoxel = 1.5;
inline constexpr double kCarInitialThreshold = 2.0;

/// Resolves every `auto` size of `settings` from `scan` (explicit values are kept as given).
ScanScale chooseScanScale(const Cloud& scan, const OdometrySettings& settings);

/// odometry.target_precision: the first scan cannot say how rough its surfaces are, the registrations
/// can. Each accepted registration predicts its own 1-σ translation error (translation_sigma, which
/// shrinks as 1/√points on the same surfaces); over windows of kWindow registrations, a median above the
/// target steps the auto voxels √2 finer (about twice the points), a median below half of it steps them
/// back toward the first scan's sizes. The factor two between the bounds is one step's effect on σ (√2)
/// with room to spare, so one step never calls for the opposite one. Deterministic, per run.
class DensityController {
 public:
  static constexpr std::size_t kWindow = 5;
  /// At most this many steps finer than the first scan's sizes (about 2^k times its points and CPU): where
  /// σ stays high for another reason (a sparse keyframe, a failing stretch), points stop buying precision.
  static constexpr int kMaxFinerSteps = 2;

  DensityController(const ScanScale& first, const OdometrySettings& settings);

  /// One accepted registration's predicted σ (m); returns true when it changed `scale`'s voxels.
  bool observe(double translation_sigma, ScanScale& scale);
  /// After a map reset: the next kWindow registrations are ignored, as at the start.
  void restart();
  /// The first scan's sizes, where stepping back ends.
  [[nodiscard]] const ScanScale& first() const { return first_; }

 private:
  ScanScale first_;
  double target_;
  bool map_auto_;
  bool registration_auto_;
  std::vector<double> window_;
  int finer_steps_ = 0;
  // Registrations still to ignore: against a map of one or two scans, with the startup threshold's
  // wide correspondences, σ reads up to twice its level a few frames on (simulated city: 3-5 cm, then
  // 0.6-1 cm), which says nothing about the point density.
  std::size_t warm_up_ = kWindow;
};

}  // namespace swicp::odometry
