#pragma once
// An append-only text file written one complete line at a time, flushed after each line, for outputs
// that must stay parseable when a run is interrupted or the disk fills up: if a line cannot be written
// completely, the file is cut back to its last complete line before the error is thrown.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace swicp::io {

class LineAppender {
 public:
  /// Creates or truncates the file (and, with create_parent, its missing folders); throws swicp::Error
  /// naming it when it cannot be opened.
  void open(const std::filesystem::path& path, bool create_parent = false);
  /// Writes `line` plus '\n' and flushes. On failure the partial line is removed and Error is thrown.
  void append(const std::string& line);
  [[nodiscard]] bool isOpen() const { return out_.is_open(); }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  std::uintmax_t complete_bytes_ = 0;  // size of the file up to its last complete line
};

}  // namespace swicp::io
