#include "swicp/io/line_appender.hpp"

#include "swicp/core/error.hpp"
#include "text_lines.hpp"

namespace swicp::io {

void LineAppender::open(const std::filesystem::path& path, bool create_parent) {
  path_ = path;
  complete_bytes_ = 0;
  if (create_parent) {
    detail::openForWriting(out_, path);
    return;
  }
  out_.open(path, std::ios::out | std::ios::trunc);
  if (!out_) fail(path, "cannot open for writing");
}

void LineAppender::append(const std::string& line) {
  if (!out_.is_open()) throw Error(path_.string() + ": append() before open()");
  out_ << line << '\n' << std::flush;
  if (out_) {
    complete_bytes_ += line.size() + 1;
    return;
  }
  // Part of the line may have reached the disk: close (dropping what is still buffered) and cut the
  // file back, so every reader still sees only complete lines.
  out_.close();
  std::error_code ec;
  std::filesystem::resize_file(path_, complete_bytes_, ec);
  fail(path_,
       "write failed (disk full?); kept the " + std::string(ec ? "file as it was" : "complete lines written so far"));
}

}  // namespace swicp::io
