#pragma once
// A self-contained SVG top view of a ground-truth and an estimated trajectory, with a metric grid,
// axis labels, a legend and the start marked — readable in any browser, no plotting dependency.
#include <filesystem>
#include <string>

#include "swicp/eval/kitti_metric.hpp"

namespace swicp::eval {

struct SvgOptions {
  std::string title = "trajectory (top view)";
  int size_px = 800;
};

/// Plots the two coordinate axes along which the ground truth spreads most (for KITTI camera-frame
/// poses that is x and z; the near-vertical axis is dropped). est may be empty (gt only).
void writeTrajectorySvg(const std::filesystem::path& path, const Trajectory& gt, const Trajectory& est,
                        const SvgOptions& options = {});

}  // namespace swicp::eval
