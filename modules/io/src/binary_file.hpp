#pragma once
// Internal helpers: whole-file binary reads and writes with errors that name the file.
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace swicp::io::detail {

/// The bytes of a file; throws Error "<file>: cannot open ..." when it is missing or unreadable.
std::vector<char> readBytes(const std::filesystem::path& path);
/// Writes bytes, creating parent folders; throws when the file cannot be written completely.
void writeBytes(const std::filesystem::path& path, const void* data, std::size_t size);

/// Copies count values of T out of a byte buffer (memcpy: the buffer has no alignment guarantee).
template <typename T>
std::vector<T> valuesFromBytes(const std::vector<char>& bytes, std::size_t count) {
  std::vector<T> values(count);
  if (count > 0) std::memcpy(values.data(), bytes.data(), count * sizeof(T));
  return values;
}

/// Checks that the file holds exactly expected_count values of element_size bytes.
void requireCount(const std::filesystem::path& path, std::size_t byte_count, std::size_t element_size,
                  std::size_t expected_count, const char* what);

}  // namespace swicp::io::detail
