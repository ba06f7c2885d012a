#include "swicp/eval/kitti_metric.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "swicp/core/error.hpp"

namespace swicp::eval {
namespace {

/// The devkit's lastFrameFromSegmentLength(): first frame whose distance exceeds d[first] + L, in float.
std::optional<std::size_t> lastFrameOfSegment(const std::vector<float>& dist, std::size_t first, float length) {
  const float target = dist[first] + length;
  for (std::size_t i = first; i < dist.size(); ++i) {
    if (dist[i] > target) return i;
  }
  return std::nullopt;
}

/// The devkit inverts with a general Gauss-Jordan inverse, not the rigid transpose; so do we.
Eigen::Matrix4d relative(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  return from.matrix().inverse() * to.matrix();
}

/// Per-segment errors in float32 exactly as the devkit's rotationError()/translationError().
float devkitRotationError(const Eigen::Matrix4d& E) {
  const auto a = static_cast<float>(E(0, 0));
  const auto b = static_cast<float>(E(1, 1));
  const auto c = static_cast<float>(E(2, 2));
  const float trace = a + b + c;  // summed in float, as the devkit's expression 0.5*(a+b+c-1.0) does
  const auto d = static_cast<float>(0.5 * (static_cast<double>(trace) - 1.0));
  return std::acos(std::max(std::min(d, 1.0F), -1.0F));
}

float devkitTranslationError(const Eigen::Matrix4d& E) {
  const auto dx = static_cast<float>(E(0, 3));
  const auto dy = static_cast<float>(E(1, 3));
  const auto dz = static_cast<float>(E(2, 3));
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

void requireSameCount(const Trajectory& gt, const Trajectory& est) {
  if (gt.size() != est.size()) {
    throw Error("pose count mismatch: ground truth has " + std::to_string(gt.size()) + " poses, estimate has " +
                std::to_string(est.size()));
  }
}

}  // namespace

std::vector<float> trajectoryDistances(const Trajectory& gt) {
  std::vector<float> dist;
  if (gt.empty()) return dist;
  dist.reserve(gt.size());
  dist.push_back(0.0F);
  for (std::size_t i = 1; i < gt.size(); ++i) {
    const Eigen::Vector3d delta = gt[i - 1].translation() - gt[i].translation();
    const auto dx = static_cast<float>(delta.x());
    const auto dy = static_cast<float>(delta.y());
    const auto dz = static_cast<float>(delta.z());
    dist.push_back(dist.back() + std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return dist;
}

std::vector<KittiSegment> kittiSegments(const Trajectory& gt, const Trajectory& est) {
  requireSameCount(gt, est);
  const std::vector<float> dist = trajectoryDistances(gt);
  std::vector<KittiSegment> segments;
  for (std::size_t first = 0; first < gt.size(); first += kKittiFirstFrameStep) {
    for (const double length : kKittiLengths) {
      const auto len = static_cast<float>(length);
      const auto last = lastFrameOfSegment(dist, first, len);
      if (!last) continue;
      const Eigen::Matrix4d delta_gt = relative(gt[first], gt[*last]);
      const Eigen::Matrix4d delta_est = relative(est[first], est[*last]);
      const Eigen::Matrix4d error = delta_est.inverse() * delta_gt;
      KittiSegment s;
      s.first_frame = first;
      s.last_frame = *last;
      s.length_m = length;
      s.rotation_error = static_cast<double>(devkitRotationError(error) / len);
      s.translation_error = static_cast<double>(devkitTranslationError(error) / len);
      s.speed_mps = length / (0.1 * static_cast<double>(*last - first + 1));
      segments.push_back(s);
    }
  }
  return segments;
}

KittiMetric summarizeKitti(std::vector<KittiSegment> segments) {
  constexpr double kDegPer100mPerRadPerM = 100.0 * 180.0 / kPi;
  KittiMetric metric;
  metric.segment_count = segments.size();
  metric.has_segments = !segments.empty();
  double t_sum = 0;
  double r_sum = 0;
  for (const auto& s : segments) {
    t_sum += s.translation_error;
    r_sum += s.rotation_error;
  }
  if (metric.has_segments) {
    const auto n = static_cast<double>(segments.size());
    metric.translation_percent = 100.0 * t_sum / n;
    metric.rotation_deg_per_100m = kDegPer100mPerRadPerM * r_sum / n;
  }
  for (const double length : kKittiLengths) {
    KittiLengthRow row;
    row.length_m = length;
    double t = 0;
    double r = 0;
    for (const auto& s : segments) {
      if (s.length_m != length) continue;
      ++row.segment_count;
      t += s.translation_error;
      r += s.rotation_error;
    }
    if (row.segment_count > 0) {
      row.translation_percent = 100.0 * t / static_cast<double>(row.segment_count);
      row.rotation_deg_per_100m = kDegPer100mPerRadPerM * r / static_cast<double>(row.segment_count);
    }
    metric.per_length.push_back(row);
  }
  metric.segments = std::move(segments);
  return metric;
}

KittiMetric evaluateKitti(const Trajectory& gt, const Trajectory& est) {
  return summarizeKitti(kittiSegments(gt, est));
}

}  // namespace swicp::eval
