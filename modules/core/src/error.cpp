#include "swicp/core/error.hpp"

namespace swicp {

void fail(const std::filesystem::path& file, const std::string& message) {
  throw Error(file.string() + ": " + message);
}

void failAtLine(const std::filesystem::path& file, std::size_t line, const std::string& message) {
  throw Error(file.string() + ":" + std::to_string(line) + ": " + message);
}

void failAtByte(const std::filesystem::path& file, std::size_t byte, const std::string& message) {
  throw Error(file.string() + "@" + std::to_string(byte) + ": " + message);
}

}  // namespace swicp
