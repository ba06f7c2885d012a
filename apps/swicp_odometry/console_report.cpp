#include "console_report.hpp"

#include <cstdio>
#include <iostream>
#include <string>

namespace swicp::app {

ConsoleReport::ConsoleReport(bool progress) : progress_(progress) {}

// A user whose scans are unlike the defaults' must see which sizes `auto` chose, and why.
void ConsoleReport::scaleChosen(const odometry::ScanScale& scale) {
  std::fprintf(stderr,
               "%ssizes: map voxel %.3g m, registration voxel %.3g m, initial threshold %.3g m "
               "(first scan: 90th-percentile range %.1f m, %zu registration points)\n",
               progress_ ? "\n" : "", scale.map_voxel, scale.registration_voxel, scale.initial_threshold,
               scale.range_p90, scale.registration_points);
}

void ConsoleReport::frameDone(const odometry::FrameDone& frame) {
  const odometry::FrameResult& r = frame.result;
  if (r.fallback) {
    std::fprintf(stderr, "%sframe %zu: fallback to the prediction (%s)%s%s\n", progress_ ? "\n" : "", frame.index,
                 std::string(odometry::fallbackReasonName(r.reason)).c_str(), r.detail.empty() ? "" : ": ",
                 r.detail.c_str());
  }
  if (progress_) {
    const double hz = frame.elapsed_s > 0.0 ? static_cast<double>(frame.done) / frame.elapsed_s : 0.0;
    const double eta = hz > 0.0 ? static_cast<double>(frame.total - frame.done) / hz : 0.0;
    std::fprintf(stderr, "\rframe %zu (%zu/%zu)  %.1f Hz  ETA %.0f s   ", frame.index, frame.done, frame.total, hz,
                 eta);
    if (frame.done == frame.total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
}

}  // namespace swicp::app
