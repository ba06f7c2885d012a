#pragma once
// What swicp_odometry prints while it runs: the sizes `auto` chose, every fallback with its reason,
// a progress line on a terminal, and the metrics table at the end.
#include <filesystem>

#include "swicp/odometry/runner.hpp"

namespace swicp::app {

class ConsoleReport : public odometry::RunObserver {
 public:
  /// `progress`: a self-overwriting progress line on stderr (for a terminal); `poses_file` is named
  /// in the metrics table as the estimate.
  ConsoleReport(bool progress, std::filesystem::path poses_file);

  void scaleChosen(const odometry::ScanScale& scale) override;
  void frameDone(const odometry::FrameDone& frame) override;
  void finished(const odometry::RunSummary& summary, const odometry::RunEnd& end) override;

 private:
  bool progress_;
  std::filesystem::path poses_file_;
};

}  // namespace swicp::app
