#pragma once
// Everything swicp_eval reports for one ground-truth / estimate pair, as a text table or JSON
// (field list in docs/metrics.md). No NaN is ever written: undefined values become JSON null.
#include <filesystem>
#include <string>
#include <vector>

#include "swicp/eval/kitti_metric.hpp"
#include "swicp/eval/trajectory_error.hpp"

namespace swicp::eval {

struct EvaluationReport {
  std::string gt_file;
  std::string est_file;
  std::string est_frame = "camera";  // frame the estimate file was given in
  std::size_t pose_count = 0;
  double path_length_m = 0;
  KittiMetric kitti;
  RelativePoseError rpe;
  AbsoluteTrajectoryError ate;
};

/// Runs every metric; gt and est must already be in the same frame. Throws on a pose-count mismatch.
EvaluationReport evaluate(const Trajectory& gt, const Trajectory& est);

/// The human-readable table swicp_eval prints.
std::string formatTable(const EvaluationReport& report);
std::string toJson(const EvaluationReport& report);
void writeJson(const std::filesystem::path& path, const EvaluationReport& report);

/// Several sequences evaluated together: the KITTI numbers pooled over all their segments
/// (segment-weighted, as the devkit's benchmark average), plus each sequence's own report.
struct PooledReport {
  std::vector<EvaluationReport> sequences;
  KittiMetric pooled;
};
PooledReport pool(std::vector<EvaluationReport> sequences);
std::string formatTable(const PooledReport& report);
/// {"sequences": [<one report each>], "pooled": {<kitti fields>}}
std::string toJson(const PooledReport& report);
void writeJson(const std::filesystem::path& path, const PooledReport& report);

/// Minimal JSON helpers (also used by the odometry report writer).
std::string jsonString(const std::string& text);
/// A finite number with enough digits to round-trip, or null.
std::string jsonNumber(double value);

}  // namespace swicp::eval
