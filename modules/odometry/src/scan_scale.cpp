#include "swicp/odometry/scan_scale.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace swicp::odometry {

namespace {

constexpr double kMinVoxel = 0.05;            // m; finer costs more than the sensors' own noise buys
constexpr std::size_t kRangeSamples = 20000;  // a percentile needs no more

/// 90th percentile of the ranges inside [min_range, max_range] (0 when none), from at most
/// kRangeSamples evenly strided points.
double rangePercentile90(const Cloud& scan, double min_range, double max_range) {
  const std::size_t stride = std::max<std::size_t>(1, scan.size() / kRangeSamples);
  std::vector<double> ranges;
  ranges.reserve(scan.size() / stride + 1);
  for (std::size_t i = 0; i < scan.size(); i += stride) {
    const auto& p = scan[i];
    const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    if (std::isfinite(r) && r >= min_range && r <= max_range) ranges.push_back(r);
  }
  if (ranges.empty()) return 0.0;
  const auto nth = ranges.begin() + static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(ranges.size() - 1));
  std::nth_element(ranges.begin(), nth, ranges.end());
  return *nth;
}

std::size_t registrationPoints(const Cloud& scan, const OdometrySettings& o, double map_voxel,
                               double registration_voxel) {
  return voxelDownsample(cropAndDownsample(scan, o.min_range, o.max_range, map_voxel), registration_voxel).size();
}

/// One step finer: the registration voxel by 1/sqrt(2) and, when it is auto, the map voxel with it
/// (keeping the car ratio of the two); never below kMinVoxel, the registration voxel never below the map's.
void stepFiner(ScanScale& scale, bool map_auto) {
  const double finer = std::max(kMinVoxel, scale.registration_voxel / std::sqrt(2.0));
  if (map_auto) {
    scale.map_voxel = std::max(kMinVoxel, std::min(scale.map_voxel, finer * kCarMapVoxel / kCarRegistrationVoxel));
  }
  scale.registration_voxel = std::max(finer, scale.map_voxel);
}

/// One step coarser, undoing stepFiner, never beyond the first scan's sizes.
void stepCoarser(ScanScale& scale, const ScanScale& first, bool map_auto) {
  scale.registration_voxel = std::min(first.registration_voxel, scale.registration_voxel * std::sqrt(2.0));
  if (map_auto) scale.map_voxel = std::min(first.map_voxel, scale.map_voxel * std::sqrt(2.0));
}

/// Finer voxels until the registration subset keeps auto_min_points (or the scan has no more to give).
void refineUntilEnoughPoints(ScanScale& scale, const Cloud& scan, const OdometrySettings& o) {
  const auto wanted = static_cast<std::size_t>(o.auto_min_points);
  while (scale.registration_points < wanted && scale.registration_voxel > kMinVoxel &&
         scale.registration_points < scan.size()) {
    stepFiner(scale, !o.map_voxel_size);
    const std::size_t points = registrationPoints(scan, o, scale.map_voxel, scale.registration_voxel);
    // Pinned at a fixed map voxel, a step that adds no point will not be followed by one that does.
    if (points <= scale.registration_points && scale.registration_voxel <= scale.map_voxel) break;
    scale.registration_points = points;
  }
}

}  // namespace

ScanScale chooseScanScale(const Cloud& scan, const OdometrySettings& o) {
  ScanScale scale;
  scale.range_p90 = rangePercentile90(scan, o.min_range, o.max_range);
  const double s = scale.range_p90 > 0.0 ? std::min(1.0, scale.range_p90 / o.auto_reference_range) : 1.0;
  scale.map_voxel = o.map_voxel_size.value_or(std::max(kMinVoxel, kCarMapVoxel * s));
  scale.registration_voxel = o.registration_voxel_size.value_or(std::max(scale.map_voxel, kCarRegistrationVoxel * s));
  scale.initial_threshold = o.initial_threshold.value_or(std::max(0.05, kCarInitialThreshold * s));
  scale.registration_points = registrationPoints(scan, o, scale.map_voxel, scale.registration_voxel);
  if (!o.registration_voxel_size) refineUntilEnoughPoints(scale, scan, o);
  return scale;
}

DensityController::DensityController(const ScanScale& first, const OdometrySettings& settings)
    : first_(first),
      target_(settings.target_precision),
      map_auto_(!settings.map_voxel_size),
      registration_auto_(!settings.registration_voxel_size) {
  window_.reserve(kWindow);
}

void DensityController::restart() {
  warm_up_ = kWindow;
  window_.clear();
}

bool DensityController::observe(double translation_sigma, ScanScale& scale) {
  if (!(target_ > 0.0) || !registration_auto_ || std::isnan(translation_sigma)) return false;
  if (warm_up_ > 0) {
    --warm_up_;
    return false;
  }
  window_.push_back(translation_sigma);
  if (window_.size() < kWindow) return false;
  const auto middle = window_.begin() + kWindow / 2;
  std::nth_element(window_.begin(), middle, window_.end());
  const double median = *middle;
  window_.clear();
  const double before = scale.registration_voxel;
  if (median > target_ && finer_steps_ < kMaxFinerSteps && scale.registration_voxel > kMinVoxel) {
    stepFiner(scale, map_auto_);
    ++finer_steps_;
  } else if (median < 0.5 * target_ && finer_steps_ > 0) {
    stepCoarser(scale, first_, map_auto_);
    --finer_steps_;
  }
  return scale.registration_voxel != before;
}

}  // namespace swicp::odometry
