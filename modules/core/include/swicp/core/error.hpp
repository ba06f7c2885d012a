#pragma once
// One exception type for every user-facing failure: its message is already the one line a user sees,
// "<file>[:<line>|@<byte>]: <what went wrong>", so apps print what() and exit non-zero.
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace swicp {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// "<file>: <message>"
[[noreturn]] void fail(const std::filesystem::path& file, const std::string& message);
/// "<file>:<line>: <message>" (line is 1-based)
[[noreturn]] void failAtLine(const std::filesystem::path& file, std::size_t line, const std::string& message);
/// "<file>@<byte offset>: <message>"
[[noreturn]] void failAtByte(const std::filesystem::path& file, std::size_t byte, const std::string& message);

}  // namespace swicp
