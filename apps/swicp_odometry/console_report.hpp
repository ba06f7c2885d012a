#pragma once
// What swicp_odometry prints while it runs: the sizes `auto` chose, every fallback with its reason,
// and a progress line on a terminal (main prints the metrics table from the run's summary).

#include "swicp/odometry/runner.hpp"

namespace swicp::app {

class ConsoleReport : public odometry::RunObserver {
 public:
  /// `progress`: a self-overwriting progress line on stderr (for a terminal).
  explicit ConsoleReport(bool progress);

  void scaleChosen(const odometry::ScanScale& scale) override;
  void frameDone(const odometry::FrameDone& frame) override;

 private:
  bool progress_;
};

}  // namespace swicp::app
