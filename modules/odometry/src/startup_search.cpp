// Registration while the velocity is unknown (the first frame, and the first after a map reset).
//
// The prediction is then "standing still". A vehicle that is already moving fast through a scene that
// constrains the forward direction only weakly (a highway between guard rails, KITTI 01) converges
// from there to a fraction of its true motion; that frame's scan then enters the map smeared, and the
// next frames agree with the wrong map for many seconds. So ICP also starts from forward offsets up to
// startup_max_speed x scan period, and the result whose scan fits the map best wins (ties: the smaller
// offset, so a standing start stays a standing start).
//
// Fit = sum over scan points of the squared distance to the nearest map point, capped at kMisfitCap.
// Point-to-point on purpose: sliding along a road or a guard rail leaves point-to-plane residuals
// unchanged, but moves the posts, signs and gantries away from their map points. The cap is above the
// spacing of map points on any surface, so surfaces contribute only their sampling noise. Only points
// within max_range - reach - cap of the sensor count (see scored_range).
#include <algorithm>
#include <cmath>

#include "swicp/odometry/pipeline.hpp"

namespace swicp::odometry {

namespace {
constexpr double kMisfitCap = 1.0;  // m
}  // namespace

double OdometryPipeline::misfit(const Cloud& source, const Eigen::Isometry3d& pose, double cap, double max_range) const {
  const Eigen::Isometry3f placed = pose.cast<float>();
  const auto radius = static_cast<float>(cap);
  const auto range_sq = static_cast<float>(max_range * max_range);
  double sum = 0.0;
  for (const ScanPoint& p : source.points) {
    if (p.getVector3fMap().squaredNorm() > range_sq) continue;
    float sq = 0.0F;
    sum += map_->nearest(placed * p.getVector3fMap(), radius, &sq) >= 0 ? static_cast<double>(sq) : cap * cap;
  }
  return sum;
}

OdometryPipeline::Registration OdometryPipeline::registerAtStartup(const Cloud& source,
                                                                   const Eigen::Isometry3d& prediction,
                                                                   std::size_t frame, FrameResult& result) {
  const auto& o = config_.odometry;
  const double reach = o.startup_max_speed * frame_period_;
  const int offsets = 1 + static_cast<int>(std::floor(reach / o.startup_step + 1e-9));
  // Only points that land inside the map's reach whichever offset is right: the band a moving sensor
  // sees newly at its far end would otherwise favour the standing start.
  const double scored_range = std::max(0.0, o.max_range - reach - kMisfitCap);
  FrameResult first_result = result;
  Registration first;
  Registration best;
  FrameResult best_result;
  double best_misfit = 0.0;
  bool have_best = false;
  for (int k = 0; k < offsets; ++k) {
    FrameResult trial = result;
    const Eigen::Isometry3d start = prediction * Eigen::Translation3d(k * o.startup_step, 0.0, 0.0);
    const Registration outcome = registerFrom(source, start, frame, trial);
    if (k == 0) {
      first = outcome;
      first_result = trial;
    }
    if (outcome.reason != FallbackReason::none) continue;
    const double fit = misfit(source, outcome.pose, kMisfitCap, scored_range);
    if (!have_best || fit < best_misfit) {
      best = outcome;
      best_result = trial;
      best_misfit = fit;
      have_best = true;
    }
  }
  if (!have_best) {  // every start failed: report the standing start's failure, as without the search
    result = first_result;
    return first;
  }
  result = best_result;
  return best;
}

}  // namespace swicp::odometry
