#include "binary_file.hpp"

#include <fstream>
#include <system_error>

#include "swicp/core/error.hpp"

namespace swicp::io::detail {

std::vector<char> readBytes(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open for reading");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot determine the file size: " + ec.message());
  std::vector<char> bytes(size);
  if (size > 0 && !in.read(bytes.data(), static_cast<std::streamsize>(size))) fail(path, "read failed");
  return bytes;
}

void writeBytes(const std::filesystem::path& path, const void* data, std::size_t size) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) fail(path.parent_path(), "cannot create folder: " + ec.message());
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
  if (size > 0) out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) fail(path, "write failed");
}

void requireCount(const std::filesystem::path& path, std::size_t byte_count, std::size_t element_size,
                  std::size_t expected_count, const char* what) {
  if (byte_count % element_size != 0) {
    fail(path, "size " + std::to_string(byte_count) + " bytes is not a multiple of " + std::to_string(element_size) +
                   " (" + what + ")");
  }
  const std::size_t count = byte_count / element_size;
  if (count != expected_count) {
    fail(path, "holds " + std::to_string(count) + " " + what + " but the scan has " + std::to_string(expected_count) +
                   " points");
  }
}

}  // namespace swicp::io::detail
