#include "swicp/odometry/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <numbers>

#include "swicp/odometry/azimuth_times.hpp"

namespace swicp::odometry {

namespace {

/// CPU time of the whole process (every thread) in ms; 0 where the clock is unavailable.
double processCpuMs() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

bool insertsOnFallback(FallbackReason reason) {
  // A degenerate scan is consistent with the map, only under-constrained: it keeps the map alive in a
  // corridor. Every other rejection may come from a scan of a different place and must not pollute it.
  return reason == FallbackReason::degenerate;
}

FallbackReason classifyFailure(const RegistrationReport& report, std::size_t min_correspondences) {
  if (report.failure_reason == RegistrationFailure::weight_function) return FallbackReason::weight_error;
  // The registration's own minimum is 6 (a 6-DoF solve): below the pipeline's, any failure is "too few".
  if (report.failure_reason == RegistrationFailure::too_few_correspondences ||
      report.correspondences < min_correspondences) {
    return FallbackReason::too_few_correspondences;
  }
  return FallbackReason::registration_error;
}

}  // namespace

OdometryPipeline::OdometryPipeline(const OdometryConfig& config, std::optional<WeightPipeline> weights,
                                   unsigned threads)
    : config_(config),
      weights_(std::move(weights)),
      map_(std::make_shared<map::VoxelMap>(config.map)),
      threshold_(config.odometry.initial_threshold.value_or(kCarInitialThreshold), config.odometry.min_threshold,
                 config.odometry.max_threshold, config.odometry.min_motion, config.odometry.max_range),
      frame_period_(config.odometry.scan_period) {
  icp_.setTargetMap(map_);
  icp_.setNumberOfThreads(threads);  // 0 = every hardware thread, as SemanticICP defines it
  icp_.apply(config_.registration);
  // The pipeline applies its own (configurable) minimum; let the registration run down to 6 (a 6-DoF solve).
  icp_.setMinimumCorrespondences(6);
  if (weights_) {
    icp_.setWeightFunction([this](const swicp_weight_batch& batch, float* out, std::string& error) {
      return weights_->compute(batch, out, error);
    });
  }
}

OdometryPipeline::~OdometryPipeline() = default;

void OdometryPipeline::setOntology(const LabelMap& labels) {
  if (config_.odometry.pseudo_classes) pseudo_classes_.emplace(labels);
}

void OdometryPipeline::setInitialPose(const Eigen::Isometry3d& pose) { pose_ = pose, last_registered_ = pose; }

void OdometryPipeline::setWeightFunction(SemanticICP<ScanPoint>::WeightFunction function) {
  weights_.reset();
  icp_.setWeightFunction(std::move(function));
}

namespace {

/// Half-way between the first and the last return's time.
double midSweep(const Cloud& scan) {
  float first = scan.front().time;
  float last = first;
  for (const auto& p : scan) {
    first = std::min(first, p.time);
    last = std::max(last, p.time);
  }
  return 0.5 * (double(first) + double(last));
}

}  // namespace

void OdometryPipeline::setFramePeriod(double seconds) {
  if (std::isfinite(seconds) && seconds > 0.0) frame_period_ = seconds;
}

OdometryPipeline::Subsets OdometryPipeline::preprocess(const Cloud& scan,
                                                       const Eigen::Isometry3d& predicted_motion) const {
  const auto& o = config_.odometry;
  const ScanScale scale = scale_ ? *scale_ : chooseScanScale(scan, o);
  Subsets subsets;
  // Without times in the scan there are none in its crop either: skip the full-size cropped copy.
  const bool timed = hasPointTimes(scan);
  // Also on the first frame (no motion yet: a no-op deskew) so that its map points carry times.
  if (o.deskew && (timed || o.azimuth_times)) {
    Cloud cropped = cropRange(scan, o.min_range, o.max_range);
    correctVerticalAngle(cropped, verticalCorrection());  // an intrinsic: before the motion moves points
    // One revolution per sweep: never longer than the time between frames.
    if (!timed) assignAzimuthTimes(cropped, std::min(frame_period_, o.scan_period));
    // Until a velocity is known the scan stays as recorded (its times kept for redeskewStartupFrames).
    if (deskewing_ && hasPointTimes(cropped)) {
      subsets.time = midSweep(cropped);
      cropped = deskew(cropped, predicted_motion, frame_period_, subsets.time);
    }
    subsets.map_points = voxelDownsample(cropped, scale.map_voxel);
  } else {
    subsets.map_points = cropAndDownsample(scan, o.min_range, o.max_range, scale.map_voxel);
    correctVerticalAngle(subsets.map_points, verticalCorrection());  // on the subset only: cheaper
  }
  // Before the registration subset is taken, so the map and ICP see the same labels.
  if (pseudo_classes_ && (o.pseudo_classes_on_labelled || !hasLabels(subsets.map_points))) {
    // Against a recent scan, from where this one is predicted to be: what stands in its free space moved.
    pseudo_classes_->classify(subsets.map_points, scale.map_voxel,
                              ChangeView{free_space_.past(), pose_ * predicted_motion});
  }
  subsets.source = voxelDownsample(subsets.map_points, scale.registration_voxel);
  return subsets;
}

void OdometryPipeline::resolveScale(const Cloud& scan) {
  const auto& o = config_.odometry;
  const ScanScale scale = chooseScanScale(scan, o);
  // An empty or tiny first scan says nothing about the scene: decide on the next one.
  if (scale.registration_points < static_cast<std::size_t>(o.min_points)) return;
  scale_ = scale;
  density_.emplace(scale, o);
  if (o.elevation_calibration != ElevationCalibration::off) {
    elevation_.emplace(ElevationCalibrator::Settings{
        o.elevation_calibration, o.elevation_calibration_baseline, o.elevation_calibration_max_sigma,
        o.elevation_calibration_min_pairs, o.elevation_calibration_max_spread, config_.map, scale.map_voxel});
  }
  threshold_ =
      AdaptiveThreshold(scale.initial_threshold, o.min_threshold, o.max_threshold, o.min_motion, rotationLever());
}

void OdometryPipeline::observeElevation(const Subsets& subsets) {
  // The calibrator's pair measurement was made for the first scan's sizes; after the density controller
  // refined them, it is given subsets at those sizes again (the elevation estimate moved by 0.03 deg on
  // an ideal simulated sensor otherwise).
  const ScanScale& first = density_->first();
  if (scale_->registration_voxel == first.registration_voxel) {
    elevation_->observe(subsets.map_points, subsets.source, pose_);
    return;
  }
  const Cloud map_points = voxelDownsample(subsets.map_points, first.map_voxel);
  elevation_->observe(map_points, voxelDownsample(map_points, first.registration_voxel), pose_);
}

double OdometryPipeline::verticalCorrection() const {
  return config_.odometry.vertical_angle_correction + (elevation_ ? elevation_->correctionDeg() : 0.0);
}

FrameResult OdometryPipeline::process(const Cloud& scan, std::size_t frame) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = processCpuMs();
  FrameResult result;
  result.frame = frame;
  result.points_in = scan.size();
  if (!scale_) resolveScale(scan);
  // Without setOntology() the classes are SemanticKITTI's; loaded once, on the first frame.
  if (config_.odometry.pseudo_classes && !pseudo_classes_) pseudo_classes_.emplace(LabelMap::builtin("semantickitti"));
  const Eigen::Isometry3d predicted_motion = velocity_.predictedMotion(frame_period_);
  const Eigen::Isometry3d prediction = pose_ * predicted_motion;
  const Subsets subsets = preprocess(scan, predicted_motion);
  result.points_used = subsets.source.size();
  if (scale_) result.registration_voxel = scale_->registration_voxel;
  result.threshold = threshold_.value();

  Registration outcome;
  outcome.pose = started_ ? prediction : pose_;
  bool registered = false;
  if (subsets.source.size() < static_cast<std::size_t>(config_.odometry.min_points)) {
    outcome.reason = FallbackReason::too_few_points;
  } else if (!map_->empty()) {
    outcome = registerScan(subsets.source, prediction, frame, result);
    registered = outcome.reason == FallbackReason::none;
  }  // else: the first usable frame defines the map

  const Eigen::Isometry3d previous = pose_;
  result.fallback = outcome.reason != FallbackReason::none;
  result.reason = outcome.reason;
  result.hypothesis = outcome.hypothesis;
  result.recovered = !result.fallback && outcome.hypothesis != "prediction";
  if (!result.fallback) {
    // The model error is measured against the guess ICP started from (the startup search's offset).
    const bool velocity_was_known = velocity_known_;
    if (registered) accept(outcome.pose, outcome.start);
    pose_ = outcome.pose;
    last_registered_ = pose_;
    consecutive_failures_ = 0;
    updateMap(subsets.map_points, pose_, frame);
    if (!deskewing_) rememberUndeskewed(subsets.map_points, frame);
    if (velocity_known_ && !velocity_was_known) redeskewStartupFrames();
    if (elevation_) observeElevation(subsets);
    // For the next frame, after everything that used this frame's sizes. A degenerate system's σ
    // includes the directions the solver held, so it says nothing about the point density.
    if (registered && density_ && !result.degenerate) density_->observe(result.translation_sigma, *scale_);
  } else {
    pose_ = outcome.pose;  // the prediction; the velocity is unchanged since prediction = previous · motion
    ++consecutive_failures_;
    const bool enough_points = subsets.source.size() >= static_cast<std::size_t>(config_.odometry.min_points);
    const bool give_up = consecutive_failures_ >= config_.odometry.reset_after_failures || beyondMapReach(pose_);
    if (give_up && enough_points) {
      resetMap();
      if (density_) density_->restart();
      last_registered_ = pose_;
      result.map_reset = true;
      updateMap(subsets.map_points, pose_, frame);
      if (!deskewing_) rememberUndeskewed(subsets.map_points, frame);
    } else if (insertsOnFallback(outcome.reason)) {
      updateMap(subsets.map_points, pose_, frame);
    }
  }
  if (!isValidPose(pose_)) pose_ = previous;  // unreachable by construction; the last line of defence
  if (deskewing_ && subsets.time > 0.0) pose_time_ = subsets.time;
  if (started_) clock_ += frame_period_;
  if (pseudo_classes_ && !result.fallback) {
    free_space_.remember(scan, pose_, config_.odometry.min_range, config_.odometry.max_range, clock_);
  }
  started_ = true;
  reported_pose_ = poseAtReference();
  result.pose = reported_pose_;
  if (weights_) result.weight_state = weights_->stateReport();
  if (elevation_) result.elevation = elevation_->estimate();
  result.runtime_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  result.cpu_ms = std::max(0.0, processCpuMs() - cpu_start);
  return result;
}

OdometryPipeline::Registration OdometryPipeline::registerScan(const Cloud& source, const Eigen::Isometry3d& prediction,
                                                              std::size_t frame, FrameResult& result) {
  const auto& o = config_.odometry;
  const bool startup = !velocity_known_ && o.startup_max_speed > 0.0;
  Registration outcome = startup ? registerAtStartup(source, prediction, frame, result)
                                 : registerFrom(source, prediction, prediction, normalRun(), frame, result);
  const bool capped = !startup && !outcome.converged && outcome.icp_result &&
                      (outcome.reason == FallbackReason::none || outcome.reason == FallbackReason::not_converged);
  if (capped) outcome = continueCapped(source, outcome, prediction, frame, result);
  // With no recent frames to compare with (the first registration, after a map reset), a wrong minimum
  // cannot look poorly supported: RELLIS-3D's frame against itself, 1 m / 15 deg off, converges 1 m off
  // with 60 iterations. The search costs one run per start and keeps the primary result unless a
  // hypothesis fits clearly better.
  if (o.recovery && (!velocity_known_ || poorlySupported(outcome, prediction, source.size(), result))) {
    const FrameResult primary_result = result;
    outcome =
        searchHypotheses(source, prediction, hypotheses(prediction, false), outcome, primary_result, frame, result);
  }
  if (outcome.reason == FallbackReason::none) {
    // Consecutive frames overlap alike; a sudden collapse of the ratio is what a wrong-place scan shows.
    const double ratio = static_cast<double>(result.correspondences) / static_cast<double>(source.size());
    inlier_ratio_average_ = inlier_ratio_average_ == 0.0 ? ratio : 0.8 * inlier_ratio_average_ + 0.2 * ratio;
    rms_average_ = rms_average_ == 0.0 ? result.rms_residual : 0.8 * rms_average_ + 0.2 * result.rms_residual;
  }
  return outcome;
}

OdometryPipeline::Registration OdometryPipeline::continueCapped(const Cloud& source, const Registration& capped,
                                                                const Eigen::Isometry3d& prediction, std::size_t frame,
                                                                FrameResult& result) {
  // A run that hits the iteration cap is often still sliding one way along a weakly held direction
  // (off-road vegetation, distorted sweeps), not caught in a wrong minimum: the cheapest next hypothesis
  // is to keep going. On a simulated RELLIS-like distorted off-road drive 18 % of frames hit the cap of
  // 30, and the hypothesis search kept the capped estimate on at least 487 of 491, at ten times a median
  // frame's CPU (docs/config.md). Still capped after this, the frame counts as poorly supported.
  const int first_iterations = result.iterations;
  FrameResult continued = result;
  Registration outcome = registerFrom(source, *capped.icp_result, prediction, normalRun(), frame, continued);
  // Failing a check now (or capped again, with require_convergence) keeps the first run's verdict.
  if (outcome.reason != FallbackReason::none) return capped;
  outcome.start = prediction;  // the motion model's error is the prediction's (accept())
  result = continued;
  result.iterations += first_iterations;
  return outcome;
}

double OdometryPipeline::expectedInlierRatio(const Eigen::Isometry3d& prediction) const {
  // Consecutive frames overlap alike, unless the sensor is predicted to have moved a good part of the
  // scan's extent (a keyframe gap of 30 m with returns out to 28 m leaves half the scan outside the
  // map): the recent ratio is then scaled by the expected overlap, 1 - d / (2 p90), at least 10 %.
  // A scan from a wrong place with a short predicted motion still has to meet the full ratio.
  if (!scale_ || scale_->range_p90 <= 0.0) return inlier_ratio_average_;
  const double travel = (pose_.inverse() * prediction).translation().norm();
  return inlier_ratio_average_ * std::clamp(1.0 - travel / (2.0 * scale_->range_p90), 0.1, 1.0);
}

bool OdometryPipeline::beyondMapReach(const Eigen::Isometry3d& prediction) const {
  // Predicted farther from the last registered pose than the scan reaches: this scan cannot overlap the
  // map any more, and waiting reset_after_failures frames for it only loses more of the trajectory.
  return scale_ && scale_->range_p90 > 0.0 &&
         (last_registered_.inverse() * prediction).translation().norm() > scale_->range_p90;
}

double OdometryPipeline::rotationLever() const {
  // KISS-ICP measures a rotation error at max_range, the far end of a car LiDAR's scan. A hand-held scan
  // in a courtyard ends at 15 m whatever max_range says: its far end is taken as 4 x the first scan's
  // 90th-percentile range (KITTI: p90 26 m, farthest returns 80-100 m), never beyond max_range.
  const double range = config_.odometry.max_range;
  return scale_ && scale_->range_p90 > 0.0 ? std::min(range, 4.0 * scale_->range_p90) : range;
}

OdometryPipeline::IcpRun OdometryPipeline::normalRun() const {
  return {threshold_.value(), config_.registration.max_iterations};
}

OdometryPipeline::Registration OdometryPipeline::registerFrom(const Cloud& source, const Eigen::Isometry3d& start,
                                                              const Eigen::Isometry3d& prediction, const IcpRun& run,
                                                              std::size_t frame, FrameResult& result) {
  Registration outcome;
  outcome.pose = prediction;
  outcome.start = start;
  Cloud aligned;
  try {
    icp_.setInputSource(std::make_shared<Cloud>(source));
    icp_.setMaxCorrespondenceDistance(run.threshold);
    icp_.setMaximumIterations(run.max_iterations);
    icp_.setFrameIndex(frame);
    icp_.align(aligned, start.matrix().cast<float>());
  } catch (const std::exception& e) {
    result.detail = e.what();
    outcome.reason = FallbackReason::registration_error;
    return outcome;
  }
  const RegistrationReport& report = icp_.report();
  result.iterations = report.iterations;
  result.correspondences = report.correspondences;
  outcome.converged = report.converged;
  const double largest = report.eigenvalues.maxCoeff();
  result.eigen_ratio = largest > 0.0 ? std::max(report.eigenvalues.minCoeff(), 0.0) / largest : 0.0;
  // One decision: the solver holds every direction whose eigenvalue is at most degeneracy_threshold x
  // the largest (the threshold set in the constructor), and says so.
  result.degenerate = report.degenerate;
  result.rms_residual = std::isfinite(report.rms_residual) ? report.rms_residual : 0.0;
  result.translation_sigma = report.translation_sigma;
  if (weights_) result.category_weight_mass = weights_->lastCategoryMass();

  Eigen::Isometry3d registered(icp_.getFinalTransformation().cast<double>());
  if (report.failure_reason != RegistrationFailure::none) {
    result.detail =
        report.failure_reason == RegistrationFailure::weight_function ? report.weight_error : report.failure;
    outcome.reason = classifyFailure(report, static_cast<std::size_t>(config_.odometry.min_correspondences));
    return outcome;
  }
  if (!isValidPose(registered)) {
    outcome.reason = FallbackReason::non_finite;
    return outcome;
  }
  // Float registration output: re-orthonormalise the rotation before chaining in double.
  registered.linear() = Eigen::Quaterniond(registered.rotation()).normalized().toRotationMatrix();
  outcome.icp_result = registered;
  outcome.reason = check(registered, prediction, source.size(), report.converged, result);
  if (outcome.reason == FallbackReason::none) outcome.pose = registered;
  return outcome;
}

FallbackReason OdometryPipeline::check(const Eigen::Isometry3d& registered, const Eigen::Isometry3d& prediction,
                                       std::size_t source_size, bool converged, const FrameResult& result) const {
  const auto& o = config_.odometry;
  if (result.correspondences < static_cast<std::size_t>(o.min_correspondences)) {
    return FallbackReason::too_few_correspondences;
  }
  const double inlier_ratio = static_cast<double>(result.correspondences) / static_cast<double>(source_size);
  if (inlier_ratio < o.min_inlier_ratio ||
      inlier_ratio < o.min_relative_inlier_ratio * expectedInlierRatio(prediction)) {
    return FallbackReason::low_inlier_ratio;
  }
  if (o.require_convergence && !converged) return FallbackReason::not_converged;
  // Optional car-like bounds (0 = off, the default). Before the first accepted registration the
  // velocity is unknown (the prediction is "standing still"), so they never apply then.
  const CorrectionSize correction = correctionSize(prediction.inverse() * registered);
  const bool too_far = o.max_correction_translation > 0.0 && correction.translation > o.max_correction_translation;
  const bool too_turned =
      o.max_correction_rotation > 0.0 && correction.rotation > o.max_correction_rotation * std::numbers::pi / 180.0;
  if (velocity_known_ && (too_far || too_turned)) return FallbackReason::implausible_update;
  if (result.degenerate && o.degenerate_fallback) return FallbackReason::degenerate;
  return FallbackReason::none;
}

void OdometryPipeline::accept(const Eigen::Isometry3d& registered, const Eigen::Isometry3d& prediction) {
  threshold_.update(prediction.inverse() * registered, pose_.inverse() * registered);
  velocity_.update(pose_, registered, frame_period_);
  velocity_known_ = true;
}

void OdometryPipeline::updateMap(const Cloud& map_points, const Eigen::Isometry3d& pose, std::size_t frame) {
  if (map_points.empty()) return;
  Cloud world = map_points;  // labels, probabilities and times travel along
  for (auto& p : world) {
    const Eigen::Vector3d w = pose * Eigen::Vector3d(p.x, p.y, p.z);
    p.x = static_cast<float>(w.x());
    p.y = static_cast<float>(w.y());
    p.z = static_cast<float>(w.z());
  }
  map_->insert(world, static_cast<std::uint32_t>(frame));
  map_->removeFarFrom(pose.translation());
}

void OdometryPipeline::rememberUndeskewed(const Cloud& map_points, std::size_t frame) {
  if (!config_.odometry.deskew || !hasPointTimes(map_points)) return;
  undeskewed_.push_back({map_points, pose_, frame, midSweep(map_points)});
}

void OdometryPipeline::redeskewStartupFrames() {
  if (undeskewed_.empty()) return;
  deskewing_ = true;
  // Registered without deskew, these poses hold at the sweep start; from now on poses hold at the time
  // the de-skewed points are expressed in.
  const Eigen::Isometry3d motion = velocity_.predictedMotion(frame_period_);
  map_->clear();
  for (const auto& inserted : undeskewed_) {
    const Eigen::Isometry3d at_time = inserted.pose * scaledMotion(motion, inserted.time / frame_period_);
    updateMap(deskew(inserted.map_points, motion, frame_period_, inserted.time), at_time, inserted.frame);
  }
  pose_time_ = undeskewed_.back().time;
  pose_ = pose_ * scaledMotion(motion, pose_time_ / frame_period_);
  last_registered_ = pose_;
  undeskewed_.clear();
}

Eigen::Isometry3d OdometryPipeline::poseAtReference() const {
  // Scans without times are never de-skewed: their pose is the sweep's, whatever the reference.
  if (pose_time_ == 0.0) return pose_;
  const double reference = config_.odometry.deskew_reference * frame_period_;
  return pose_ * scaledMotion(velocity_.predictedMotion(frame_period_), (reference - pose_time_) / frame_period_);
}

void OdometryPipeline::resetMap() {
  map_->clear();
  undeskewed_.clear();
  free_space_.clear();                           // its poses are as doubtful as the map's
  if (elevation_) elevation_->forgetKeyframe();  // likewise the kept calibration scan's
  threshold_.reset();
  inlier_ratio_average_ = 0.0;
  rms_average_ = 0.0;
  velocity_known_ = false;
}

}  // namespace swicp::odometry
