#include "swicp/odometry/free_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace swicp::odometry {

namespace {

constexpr double kRadiansToCells = 180.0 / (M_PI * RangeImage::kCellDegrees);
const int kColumns = static_cast<int>(std::lround(360.0 / RangeImage::kCellDegrees));
constexpr float kNoReturn = std::numeric_limits<float>::infinity();

/// atan2 to within 1e-5 rad (a 7th-order minimax polynomial of atan on [0, 1], folded into the
/// octants): a range image bins every return of every scan, and std::atan2 made it a fifth of a frame.
float fastAtan2(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float big = std::max(ax, ay);
  if (big == 0.0F) return 0.0F;
  const float a = std::min(ax, ay) / big;
  const float s = a * a;
  float r = ((-0.0464964749F * s + 0.15931422F) * s - 0.327622764F) * s * a + a;
  if (ay > ax) r = static_cast<float>(M_PI / 2) - r;
  if (x < 0.0F) r = static_cast<float>(M_PI) - r;
  return y < 0.0F ? -r : r;
}

struct Direction {
  float azimuth, elevation, range;
};

Direction directionOf(float x, float y, float z) {
  const float horizontal = std::sqrt(x * x + y * y);
  return {fastAtan2(y, x), fastAtan2(z, horizontal), std::sqrt(horizontal * horizontal + z * z)};
}

int absoluteRowOf(float elevation) {
  return static_cast<int>(std::floor((static_cast<double>(elevation) + M_PI / 2) * kRadiansToCells));
}

/// A column index one turn off either end wraps around: azimuth is periodic.
int wrapColumn(int column) {
  return column >= kColumns ? column - kColumns : (column < 0 ? column + kColumns : column);
}

}  // namespace

int RangeImage::columnOf(double azimuth) {
  return wrapColumn(static_cast<int>(std::floor((azimuth + M_PI) * kRadiansToCells)));
}

int RangeImage::rowOf(double elevation) const { return absoluteRowOf(static_cast<float>(elevation)) - first_row_; }

RangeImage::RangeImage(const Cloud& scan, const Eigen::Isometry3d& pose, double min_range, double max_range,
                       Scratch* scratch)
    : world_to_sensor_(pose.inverse()) {
  Scratch own;
  std::vector<Binned>& returns = scratch != nullptr ? scratch->returns : own.returns;
  returns.clear();
  returns.reserve(scan.size());
  int lowest = std::numeric_limits<int>::max(), highest = std::numeric_limits<int>::min();
  const auto low = static_cast<float>(min_range), high = static_cast<float>(max_range);
  for (const ScanPoint& point : scan) {
    const Direction d = directionOf(point.x, point.y, point.z);
    if (!(d.range >= low && d.range <= high)) continue;  // also drops non-finite points
    const int row = absoluteRowOf(d.elevation);
    returns.push_back({row, columnOf(d.azimuth), d.range});
    lowest = std::min(lowest, row);
    highest = std::max(highest, row);
  }
  if (returns.empty()) return;
  // Only the rows the sensor covers: a 64-beam car LiDAR spans 27 deg of the 180.
  first_row_ = lowest;
  rows_ = highest - lowest + 1;
  if (scratch != nullptr) ranges_.swap(scratch->image);  // a retired image's storage: no fresh pages
  ranges_.assign(static_cast<std::size_t>(rows_) * static_cast<std::size_t>(kColumns), kNoReturn);
  for (const Binned& r : returns) {
    float& cell = ranges_[static_cast<std::size_t>(r.row - first_row_) * kColumns + r.column];
    cell = std::min(cell, r.range);
  }
}

std::optional<RangeImage::Look> RangeImage::look(const Eigen::Vector3d& world_point) const {
  if (rows_ == 0) return std::nullopt;
  const Eigen::Vector3f p = (world_to_sensor_ * world_point).cast<float>();
  const Direction d = directionOf(p.x(), p.y(), p.z());
  const int row = rowOf(d.elevation);
  const int column = columnOf(d.azimuth);
  int with_return = 0;
  float nearest = kNoReturn;
  for (int dr = -1; dr <= 1; ++dr) {
    if (row + dr < 0 || row + dr >= rows_) continue;
    for (int dc = -1; dc <= 1; ++dc) {
      const int c = wrapColumn(column + dc);
      const float range = ranges_[static_cast<std::size_t>(row + dr) * kColumns + c];
      if (range == kNoReturn) continue;
      ++with_return;
      nearest = std::min(nearest, range);
    }
  }
  if (with_return < 2) return std::nullopt;
  return Look{nearest, d.range};
}

void FreeSpaceHistory::remember(const Cloud& scan, const Eigen::Isometry3d& pose, double min_range, double max_range,
                                double time) {
  // One image per half look-back, two kept: the older is half to one look-back (plus a frame) old
  // when it is looked at. Building one costs a tenth of a car frame, so not every frame builds one.
  if (!images_.empty() && time - images_.back().time < 0.5 * lookback_) return;
  if (images_.size() == 2) {
    scratch_.image.swap(images_.front().image.ranges_);
    images_.pop_front();
  }
  images_.push_back({RangeImage(scan, pose, min_range, max_range, &scratch_), time});
}

const RangeImage* FreeSpaceHistory::past() const { return images_.empty() ? nullptr : &images_.front().image; }

}  // namespace swicp::odometry
