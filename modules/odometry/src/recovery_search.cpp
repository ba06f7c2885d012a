// Registration from more than one starting guess: the startup search and the recovery search.
//
// ICP converges to the nearest minimum. Where the prediction is far from the truth it settles on a
// wrong one, and the frame then looks poorly supported (fewer inliers or a larger residual than recent frames,
// or no convergence). That happens when the velocity is
// unknown (the first frame; a car already at speed on a highway whose forward direction only a few
// posts pin), when a hand-held sensor turns faster than constant velocity predicts, and across the
// irregular gaps of keyframe streams. One mechanism covers them: register again from alternative
// hypotheses and keep the result whose scan fits the map best.
//
// Fit = sum over scan points of the squared distance to the nearest map point, capped (misfitCap()).
// Point-to-point on purpose: sliding along a road or a guard rail leaves point-to-plane residuals
// unchanged, but moves the posts, signs and gantries away from their map points. The cap is above the
// spacing of map points on any surface, so surfaces contribute only their sampling noise.
//
// Startup (velocity unknown): ICP from forward offsets up to startup_max_speed x frame interval, each a
// full registration, ties to the smaller offset, only points within max_range - reach - cap of the
// sensor scored (the band a moving sensor sees newly at its far end would favour the standing start);
// among results that fit alike, clearly smaller point-to-plane residuals decide. One more start, where
// the offsets along +x do not reach: the shift of a bird's-eye occupancy correlation (startup_shift.hpp).
// Recovery: every hypothesis registered coarsely (a subsample, widened correspondence distance, few
// iterations), the best kRefined refined with the normal settings, the primary result kept unless one
// of them fits clearly better.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "startup_shift.hpp"
#include "swicp/odometry/pipeline.hpp"

namespace swicp::odometry {

namespace {

constexpr std::size_t kCoarsePoints = 800;  // subsample size of the coarse stage
constexpr int kCoarseIterations = 10;
constexpr std::size_t kRefined = 2;          // coarse results refined at full resolution
constexpr double kClearlyBetter = 0.98;      // a hypothesis must fit 2 % better to replace the primary
constexpr double kRecoveryInlierDrop = 0.8;  // inlier ratio below this x its recent average: verify
// The residual bounds are measured on the real recordings of ../shared/data: a glitch frame on the
// hand-held Livox (placed 1.4 m sideways in a turn) shows 1.8x its recent rms, a frame bridged from the
// wrong hypothesis across a 40 m keyframe gap 1.8x; on well-tracked frames the 95th percentile is
// 1.0-1.26x (real and simulated hand-held, legged and car sequences).
constexpr double kRecoveryResidualRise = 1.5;    // rms residual above this x its recent average: verify
constexpr double kRecoveredResidualLimit = 1.5;  // a recovered result's rms above this x the average: rejected
constexpr double kNoWorseResidual = 1.05;  // a hypothesis replacing a passing primary may not fit its inliers worse
// ... and one that lands beyond the motion model's error bound from it must fit them clearly better: an
// alias (guard-rail posts 2 m apart on a flat highway) fits as well as the truth, and only the prior,
// which the primary started from, tells them apart.
constexpr double kAliasResidual = 0.9;
constexpr double kStartupMisfitTolerance = 1.05;  // startup misfits this close count as alike (registerAtStartup)
constexpr double kObservedRadius = 3.0;           // in misfit caps: farther from every map point = unobserved
constexpr double kMinObserved = 0.1;              // a hypothesis must put this fraction of the scan on the map
constexpr double kMaxShiftSteps = 48.0;           // cells each way of the startup occupancy correlation

Cloud strided(const Cloud& source, std::size_t target) {
  if (source.size() <= target) return source;
  const std::size_t stride = (source.size() + target - 1) / target;
  Cloud out;
  out.header = source.header;
  for (std::size_t i = 0; i < source.size(); i += stride) out.push_back(source[i]);
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  return out;
}

struct StartupFit {
  double misfit;
  double rms_residual;
};

/// Index of the startup result to keep: the smallest misfit (ties: the earlier, smaller offset), unless
/// results that fit alike leave clearly smaller point-to-plane residuals. The misfit counts a point with
/// no map point near it at the full cap, and a sensor at speed puts more of its scan where the first
/// scan did not look (its blind circle, behind occluders): on a simulated highway at 25 m/s the true
/// motion scored 3 % worse than an alias 2 m short of it along the guard-rail posts, whose faces left a
/// point-to-plane rms 1.6x the truth's (docs/results.md section 5). As in the recovery search, an alias
/// must fit its inliers clearly better (kAliasResidual) to win.
std::size_t chosenStartup(const std::vector<StartupFit>& fits) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < fits.size(); ++i)
    if (fits[i].misfit < fits[best].misfit) best = i;
  std::size_t chosen = best;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    if (fits[i].misfit <= kStartupMisfitTolerance * fits[best].misfit &&
        fits[i].rms_residual < kAliasResidual * fits[best].rms_residual &&
        fits[i].rms_residual < fits[chosen].rms_residual) {
      chosen = i;
    }
  }
  return chosen;
}

std::string signedNumber(double value) {
  std::ostringstream out;
  out << (value > 0 ? "+" : "") << value;
  return out.str();
}

}  // namespace

double OdometryPipeline::misfit(const Cloud& source, const Eigen::Isometry3d& pose, double cap,
                                double max_range) const {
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

OdometryPipeline::OverlapFit OdometryPipeline::overlapFit(const Cloud& source, const Eigen::Isometry3d& pose,
                                                          double cap) const {
  // A point with no map point within kObservedRadius caps lands where the map has never looked (beyond
  // its frontier after a long keyframe gap): it says nothing about the pose and is not scored. Without
  // this, a hypothesis that puts more of the scan inside the mapped area wins merely for that, since the
  // ground fits at any horizontal offset.
  const Eigen::Isometry3f placed = pose.cast<float>();
  const auto observed_radius = static_cast<float>(kObservedRadius * cap);
  const double cap_sq = cap * cap;
  OverlapFit fit;
  std::size_t observed = 0;
  double sum = 0.0;
  for (const ScanPoint& p : source.points) {
    float sq = 0.0F;
    if (map_->nearest(placed * p.getVector3fMap(), observed_radius, &sq) < 0) continue;
    ++observed;
    sum += std::min(static_cast<double>(sq), cap_sq);
  }
  fit.observed_fraction = source.empty() ? 0.0 : static_cast<double>(observed) / static_cast<double>(source.size());
  fit.mean = observed > 0 ? sum / static_cast<double>(observed) : cap_sq;
  return fit;
}

double OdometryPipeline::misfitCap() const {
  // 1 m for car-size voxels (1.5 m); finer scans get a finer cap, never below the map's point spacing.
  const double voxel = scale_ ? scale_->registration_voxel : kCarRegistrationVoxel;
  return std::clamp(voxel * 2.0 / 3.0, 0.4, 1.0);
}

bool OdometryPipeline::poorlySupported(const Registration& outcome, const Eigen::Isometry3d& prediction,
                                       std::size_t source_size, const FrameResult& result) const {
  // Hitting the iteration cap: ICP is still sliding, typically along a weakly constrained direction.
  if (outcome.reason != FallbackReason::none || !outcome.converged) return true;
  const double ratio = static_cast<double>(result.correspondences) / static_cast<double>(source_size);
  if (inlier_ratio_average_ > 0.0 && ratio < kRecoveryInlierDrop * expectedInlierRatio(prediction)) return true;
  // Not the size of the correction: a hand-held turn or a keyframe gap is large and well supported.
  return rms_average_ > 0.0 && result.rms_residual > kRecoveryResidualRise * rms_average_;
}

std::vector<OdometryPipeline::Hypothesis> OdometryPipeline::hypotheses(const Eigen::Isometry3d& prediction,
                                                                       bool startup_offsets) const {
  const auto& o = config_.odometry;
  std::vector<Hypothesis> out;
  if (startup_offsets) {
    const double scene = scale_ && scale_->range_p90 > 0.0 ? scale_->range_p90 : o.max_range;
    // Beyond half the scene's extent an offset start shares too little with the map to be scored.
    const double reach = std::min(o.startup_max_speed * frame_period_, 0.5 * scene);
    const int offsets = static_cast<int>(std::floor(reach / o.startup_step + 1e-9));
    for (int k = 1; k <= offsets; ++k) {
      const double ahead = k * o.startup_step;
      out.push_back({"forward_" + signedNumber(ahead).substr(1), prediction * Eigen::Translation3d(ahead, 0.0, 0.0)});
    }
    return out;
  }
  if (velocity_known_) {
    const Eigen::Isometry3d motion = pose_.inverse() * prediction;
    for (const double factor : {0.0, 0.5, 1.5, 2.0}) {
      out.push_back({factor == 0.0 ? "zero_motion" : "motion_x" + signedNumber(factor).substr(1),
                     pose_ * scaledMotion(motion, factor)});
    }
    // The last motion as it was, when the time rescaling changed it (a long or short gap).
    if (!velocity_.lastMotion().isApprox(motion, 1e-9))
      out.push_back({"per_frame_motion", pose_ * velocity_.lastMotion()});
  }
  const std::array<std::pair<const char*, Eigen::Vector3d>, 3> axes = {
      {{"yaw", Eigen::Vector3d::UnitZ()}, {"pitch", Eigen::Vector3d::UnitY()}, {"roll", Eigen::Vector3d::UnitX()}}};
  const auto rotated = [&](const std::string& prefix, const Eigen::Isometry3d& about, const char* name,
                           const Eigen::Vector3d& axis) {
    const double step = o.recovery_rotation_step;
    for (double angle = step; angle <= o.recovery_max_rotation + 1e-9; angle += step) {
      for (const double sign : {1.0, -1.0}) {
        const double radians = sign * angle * std::numbers::pi / 180.0;
        out.push_back({prefix + name + signedNumber(sign * angle), about * Eigen::AngleAxisd(radians, axis)});
      }
    }
  };
  for (const auto& [name, axis] : axes) rotated("", prediction, name, axis);
  // A head turning back: the prediction carries the last turn on, the truth reverses it, up to twice
  // the largest rotation away. Turns about the last pose cover it for yaw, the axis such turns take.
  if (velocity_known_) rotated("zero_motion_", pose_, axes[0].first, axes[0].second);
  return out;
}

OdometryPipeline::Registration OdometryPipeline::searchHypotheses(
    const Cloud& source, const Eigen::Isometry3d& prediction, const std::vector<Hypothesis>& candidates,
    const Registration& primary, const FrameResult& primary_result, std::size_t frame, FrameResult& result) {
  const auto& o = config_.odometry;
  const double cap = misfitCap();
  const Cloud coarse_source = strided(source, kCoarsePoints);
  const double initial = scale_ ? scale_->initial_threshold : kCarInitialThreshold;
  // Widened: a well-tracked car runs at a few decimetres, too little to pull in a missed turn.
  const double tau = threshold_.value();
  const IcpRun wide{std::clamp(2.0 * std::max(tau, initial), tau, std::max(tau, o.max_threshold)), kCoarseIterations};

  struct Coarse {
    std::size_t index;
    Eigen::Isometry3d pose;
    double fit;
    EIGEN_MAKE_ALIGNED_OPERATOR_NEW
  };
  std::vector<Coarse, Eigen::aligned_allocator<Coarse>> coarse;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    FrameResult scratch = result;
    const Registration r = registerFrom(coarse_source, candidates[i].start, prediction, wide, frame, scratch);
    if (r.reason != FallbackReason::none) continue;
    const OverlapFit fit = overlapFit(source, r.pose, cap);
    if (fit.observed_fraction >= kMinObserved) coarse.push_back({i, r.pose, fit.mean});
  }
  std::stable_sort(coarse.begin(), coarse.end(), [](const Coarse& a, const Coarse& b) { return a.fit < b.fit; });

  Registration best = primary;
  result = primary_result;
  // A hypothesis must fit clearly better than what ICP made of the prediction, even when that failed its
  // checks: on a long, straight road "standing still" passes them too, and once taken it repeats.
  const bool primary_ran = primary.icp_result.has_value();
  double best_fit = primary_ran ? overlapFit(source, *primary.icp_result, cap).mean : 0.0;
  bool have_best = primary_ran;
  const bool primary_passed = primary.reason == FallbackReason::none;
  for (std::size_t k = 0; k < std::min(kRefined, coarse.size()); ++k) {
    FrameResult trial = primary_result;
    Registration refined = registerFrom(source, coarse[k].pose, prediction, normalRun(), frame, trial);
    if (refined.reason != FallbackReason::none) continue;
    const double fit = overlapFit(source, refined.pose, cap).mean;
    if (have_best && fit >= kClearlyBetter * best_fit) continue;
    // The overlap fit favours a start whose scan lands on the densest part of the map, which on a long,
    // straight road is "standing still". A primary that passed its checks is replaced only by a result
    // that is better on both counts.
    if (primary_passed && trial.rms_residual > kNoWorseResidual * primary_result.rms_residual) continue;
    const bool beyond_model_error =
        velocity_known_ && (primary.icp_result->translation() - refined.pose.translation()).norm() > tau;
    if (primary_passed && beyond_model_error && trial.rms_residual > kAliasResidual * primary_result.rms_residual) {
      continue;
    }
    refined.hypothesis = candidates[coarse[k].index].name;
    refined.start = prediction;  // the model error is the prediction's, however the search got there
    best = refined;
    best_fit = fit;
    have_best = true;
    result = trial;
  }
  // A hypothesis that fits unlike recent frames did is not trusted (the scan may show another place, or
  // a gap too long to bridge); the prediction is the better guess and the map stays clean.
  if (best.reason == FallbackReason::none && best.hypothesis != "prediction" && rms_average_ > 0.0 &&
      result.rms_residual > kRecoveredResidualLimit * rms_average_) {
    best.reason = FallbackReason::unlike_recent_frames;
    best.pose = prediction;
    result.detail =
        "recovery: best hypothesis (" + best.hypothesis + ") leaves an rms residual far above recent frames";
  }
  return best;
}

std::optional<OdometryPipeline::Hypothesis> OdometryPipeline::shiftedStart(const Cloud& source,
                                                                           const Eigen::Isometry3d& prediction,
                                                                           double reach) const {
  if (!scale_ || !(reach > 0.0)) return std::nullopt;
  // At most kMaxShiftSteps cells each way: a fine voxel (a sparse sensor's point floor) with a long reach
  // would otherwise try millions of shifts; ICP's startup basin is metres wide, so the grid need not be fine.
  const double cell = std::max(scale_->registration_voxel, reach / kMaxShiftSteps);
  const auto shift = bestHorizontalShift(map_->points(), source, prediction, cell, reach);
  if (!shift) return std::nullopt;
  const Eigen::Vector3d world(shift->x(), shift->y(), 0.0);
  const Eigen::Vector3d along = prediction.linear().transpose() * world;  // in the sensor's frame
  const bool forward_covers = std::abs(along.y()) <= cell && along.x() >= -cell && along.x() <= reach + cell;
  if (forward_covers) return std::nullopt;
  Eigen::Isometry3d start = prediction;
  start.pretranslate(world);
  const auto decimetres = [](double metres) { return signedNumber(std::round(metres * 10.0) / 10.0 + 0.0); };
  return Hypothesis{"shift_" + decimetres(along.x()) + "_" + decimetres(along.y()), start};
}

OdometryPipeline::Registration OdometryPipeline::registerAtStartup(const Cloud& source,
                                                                   const Eigen::Isometry3d& prediction,
                                                                   std::size_t frame, FrameResult& result) {
  const auto& o = config_.odometry;
  const std::vector<Hypothesis> offsets = hypotheses(prediction, true);
  const double reach = offsets.empty() ? 0.0 : (prediction.inverse() * offsets.back().start).translation().norm();
  const double cap = misfitCap();
  const double scored_range = std::max(0.0, o.max_range - reach - cap);
  struct Start {
    Registration outcome;
    FrameResult result;
  };
  std::vector<Start> starts;  // the ones that passed: the standing start first, then the offsets in order
  std::vector<StartupFit> fits;
  std::vector<Hypothesis> guesses = {{"prediction", prediction}};
  guesses.insert(guesses.end(), offsets.begin(), offsets.end());
  if (auto shifted = shiftedStart(source, prediction, reach)) guesses.push_back(*shifted);
  Start first;
  for (const Hypothesis& guess : guesses) {
    FrameResult trial = result;
    Registration outcome = registerFrom(source, guess.start, prediction, normalRun(), frame, trial);
    outcome.hypothesis = guess.name;  // an offset's start stays the offset: that was the motion guess
    if (&guess == &guesses.front()) first = {outcome, trial};
    if (outcome.reason != FallbackReason::none) continue;
    fits.push_back({misfit(source, outcome.pose, cap, scored_range), trial.rms_residual});
    starts.push_back({outcome, trial});
  }
  if (starts.empty()) {
    result = first.result;  // every start failed: report the standing start's failure
    return first.outcome;
  }
  const Start& chosen = starts[chosenStartup(fits)];
  result = chosen.result;
  return chosen.outcome;
}

}  // namespace swicp::odometry
