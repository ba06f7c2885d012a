#pragma once
// frames.csv, one row per frame, flushed per row so an interrupted run leaves a parseable file.
#include <filesystem>
#include <string>
#include <vector>

#include "swicp/io/line_appender.hpp"
#include "swicp/odometry/frame_result.hpp"

namespace swicp::output {

/// frames.csv: a header naming one weight column per category (and one per reported state value, named
/// "<stage>.<name>"), then one flushed row per frame.
class FramesCsvWriter {
 public:
  void open(const std::filesystem::path& file, std::vector<std::string> state_names = {});
  void append(const odometry::FrameResult& result);

 private:
  io::LineAppender out_;
  std::vector<std::string> state_names_;
};

}  // namespace swicp::output
