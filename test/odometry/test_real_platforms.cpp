// The shipped defaults on real recordings of platforms other than the simulator's (../shared/data):
// a car at 2 Hz (nuScenes, HDL-32E), a car's sparse keyframes (MulRan, OS1-64), a hand-held solid-state
// LiDAR (Livox). No per-folder setting: swicp_odometry's own defaults, as a new user runs them.
// The reference poses come from an ego-pose system or another odometry (good to a few cm on most
// frames, worse on some), so the tolerances bound medians, a high percentile and the worst frame,
// never sub-centimetre claims. Skipped without the data; a failure in CI (CI set) when it is missing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <vector>

#include "swicp/io/sequence.hpp"
#include "swicp/odometry/runner.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kData = SWICP_SHARED_DATA_DIR;

bool dataRequired() { return std::getenv("CI") != nullptr; }

#define REQUIRE_DATA(relative)                                                                   \
  if (!fs::exists(kData / (relative))) {                                                         \
    if (dataRequired()) FAIL() << "CI: " << (kData / (relative)) << " missing";                   \
    GTEST_SKIP() << "no " << (kData / (relative)) << " (shared data absent)";                      \
  }

struct FrameErrors {
  std::vector<double> translation;  // m, per frame pair
  std::vector<double> rotation;     // deg
  std::vector<double> reference_step;  // m, the reference's own motion
};

double rotationDegrees(const Eigen::Matrix3d& r) {
  return Eigen::AngleAxisd(r).angle() * 180.0 / std::numbers::pi;
}

FrameErrors frameErrors(const swicp::io::Trajectory& reference, const swicp::io::Trajectory& estimate) {
  FrameErrors e;
  for (std::size_t i = 1; i < std::min(reference.size(), estimate.size()); ++i) {
    const Eigen::Isometry3d ref = reference[i - 1].inverse() * reference[i];
    const Eigen::Isometry3d est = estimate[i - 1].inverse() * estimate[i];
    const Eigen::Isometry3d error = est.inverse() * ref;
    e.translation.push_back(error.translation().norm());
    e.rotation.push_back(rotationDegrees(error.rotation()));
    e.reference_step.push_back(ref.translation().norm());
  }
  return e;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
}

struct RealRun {
  FrameErrors errors;
  std::vector<swicp::odometry::FrameResult> frames;
  std::size_t rejected_small_steps = 0;  // fallback frames where the reference moved <= 20 m
};

RealRun runDefaults(const std::string& folder) {
  swicp::odometry::RunOptions options;
  options.sequence = kData / folder;
  options.output = fs::temp_directory_path() / ("swicp_real_" + folder + "_" + std::to_string(::getpid()));
  options.quiet = true;
  const swicp::odometry::RunSummary summary = swicp::odometry::runSequence(options);
  const auto sequence = swicp::io::Sequence::open(options.sequence);
  RealRun run;
  run.errors = frameErrors(*sequence.groundTruth(), summary.poses_lidar);
  run.frames = summary.frame_results;
  for (std::size_t i = 1; i < run.frames.size(); ++i) {
    if (run.frames[i].fallback && run.errors.reference_step[i - 1] <= 20.0) ++run.rejected_small_steps;
  }
  fs::remove_all(options.output);
  return run;
}

void report(const std::string& name, const FrameErrors& e) {
  std::cout << name << ": translation median " << quantile(e.translation, 0.5) << " m, p95 "
            << quantile(e.translation, 0.95) << " m, max " << quantile(e.translation, 1.0) << " m; rotation median "
            << quantile(e.rotation, 0.5) << " deg, max " << quantile(e.rotation, 1.0) << " deg\n";
}

// 2 Hz car: 1-4.8 m between frames. Before this round's changes the defaults gave median 3.6 cm /
// 0.17 deg, max 8 cm; the reference agrees with a neighbouring-pair ICP to 3.6 cm / 0.21 deg, so that is
// the floor any method meets here. Bound: no worse than before, with a 1 cm / 0.03 deg margin.
TEST(RealPlatforms, NuscenesCarAt2HzTracksAsBefore) {
  REQUIRE_DATA("real_nuscenes_2hz");
  const RealRun run = runDefaults("real_nuscenes_2hz");
  report("real_nuscenes_2hz", run.errors);
  EXPECT_EQ(run.rejected_small_steps, 0U);
  EXPECT_LE(quantile(run.errors.translation, 0.5), 0.046);
  EXPECT_LE(quantile(run.errors.rotation, 0.5), 0.20);
  EXPECT_LE(quantile(run.errors.translation, 1.0), 0.10);
}

// Sparse keyframes of a car, 0.1-21 s apart (median 6 m, max 64 m): the velocity must be per second,
// and no registration may be rejected for being large. Bounds from issue #9's acceptance figures.
TEST(RealPlatforms, OusterKeyframesAtIrregularIntervals) {
  REQUIRE_DATA("real_ouster_riverside_keyframes");
  const RealRun run = runDefaults("real_ouster_riverside_keyframes");
  report("real_ouster_riverside_keyframes", run.errors);
  EXPECT_EQ(run.rejected_small_steps, 0U);
  EXPECT_LE(quantile(run.errors.translation, 0.5), 0.05);
  EXPECT_LE(quantile(run.errors.rotation, 0.5), 0.15);
  EXPECT_LE(quantile(run.errors.translation, 0.95), 0.5);
}

// Hand-held Livox, ~4k points per keyframe, up to 14 deg between keyframes: the auto voxel sizes must
// keep enough points and the recovery search must catch turns the prediction misses.
TEST(RealPlatforms, HandheldLivoxKeyframes) {
  REQUIRE_DATA("real_livox_hku_keyframes");
  const RealRun run = runDefaults("real_livox_hku_keyframes");
  report("real_livox_hku_keyframes", run.errors);
  EXPECT_EQ(run.rejected_small_steps, 0U);
  EXPECT_LE(quantile(run.errors.translation, 0.5), 0.05);
  EXPECT_LE(quantile(run.errors.rotation, 0.5), 0.25);
  EXPECT_LE(quantile(run.errors.translation, 1.0), 1.0);
  EXPECT_LE(quantile(run.errors.rotation, 1.0), 10.0);
}

}  // namespace
