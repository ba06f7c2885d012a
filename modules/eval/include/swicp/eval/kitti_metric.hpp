#pragma once
// The KITTI odometry metric with the devkit's semantics (docs/metrics.md):
//  - path length d[i] accumulated from ground-truth translations (float32, as the devkit does, so the
//    same segments are selected);
//  - first frames 0, 10, 20, ...; for each L in {100, ..., 800} m the last frame is the first i with
//    d[i] > d[first] + L; segments running past the end are skipped;
//  - E = (T_est,first⁻¹ T_est,last)⁻¹ (T_gt,first⁻¹ T_gt,last); t_err = ‖t(E)‖ / L,
//    r_err = acos(clamp((trace R(E) − 1) / 2, −1, 1)) / L (per segment in float32, as the devkit);
//  - the reported numbers average over all segments pooled (segment-weighted).
#include <array>
#include <cstddef>
#include <vector>

#include "swicp/core/rotation.hpp"
#include "swicp/io/poses.hpp"

namespace swicp::eval {

using swicp::io::Trajectory;

inline constexpr std::array<double, 8> kKittiLengths = {100, 200, 300, 400, 500, 600, 700, 800};
inline constexpr std::size_t kKittiFirstFrameStep = 10;
inline constexpr double kPi = 3.14159265358979323846;

struct KittiSegment {
  std::size_t first_frame = 0;
  std::size_t last_frame = 0;
  double length_m = 0;
  double translation_error = 0;  // ‖t(E)‖ / L (m per m)
  double rotation_error = 0;     // angle(E) / L (rad per m)
  double speed_mps = 0;          // L / (0.1 s · frames), the devkit's speed at 10 Hz
};

struct KittiLengthRow {
  double length_m = 0;
  std::size_t segment_count = 0;
  double translation_percent = 0;  // 0 when segment_count == 0
  double rotation_deg_per_100m = 0;
};

struct KittiMetric {
  bool has_segments = false;  // false: no segment of >= 100 m, the averages below are 0, not meaningful
  std::size_t segment_count = 0;
  double translation_percent = 0;
  double rotation_deg_per_100m = 0;
  std::vector<KittiLengthRow> per_length;  // one row per kKittiLengths entry, in order
  std::vector<KittiSegment> segments;
};

/// Cumulative ground-truth path length per frame, float32 like the devkit's trajectoryDistances().
std::vector<float> trajectoryDistances(const Trajectory& gt);
/// All devkit segments of one sequence. Throws swicp::Error when the pose counts differ.
std::vector<KittiSegment> kittiSegments(const Trajectory& gt, const Trajectory& est);
/// Pools segments (of one or several sequences) into the segment-weighted averages.
KittiMetric summarizeKitti(std::vector<KittiSegment> segments);
/// kittiSegments + summarizeKitti for one sequence.
KittiMetric evaluateKitti(const Trajectory& gt, const Trajectory& est);

/// swicp/core/rotation.hpp's angle, here for the evaluation's users. (The KITTI metric itself uses the
/// devkit's float acos formula, see kittiSegments.)
using swicp::rotationAngle;

}  // namespace swicp::eval
