#pragma once
// Plugin helpers, text: the errors a plugin throws and the string utilities the other helpers share.
// C++ standard library only, header-only (see plugin_helpers.hpp).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "swicp/core/spelling.hpp"

namespace swicp::plugin {

/// Thrown by helpers and by plugin code for any user-facing problem; becomes the host's error text.
class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Messages starting with this prefix are reported by the host as WeightError kind bad_parameter.
inline constexpr const char* kBadParameterPrefix = "bad parameter: ";

/// A configuration mistake (unknown key or class, value out of range): the host reports it as
/// kind bad_parameter instead of create_failed.
class ParameterError : public PluginError {
 public:
  explicit ParameterError(const std::string& message) : PluginError(kBadParameterPrefix + message) {}
};

namespace detail {

inline std::string trim(std::string_view text) {
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && std::isspace(static_cast<unsigned char>(text[begin])) != 0) ++begin;
  while (end > begin && std::isspace(static_cast<unsigned char>(text[end - 1])) != 0) --end;
  return std::string(text.substr(begin, end - begin));
}

inline std::vector<std::string> split(std::string_view text, char separator) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(separator, start), text.size());
    std::string part = trim(text.substr(start, end - start));
    if (!part.empty()) parts.push_back(std::move(part));
    start = end + 1;
  }
  return parts;
}

/// Strict: the whole string is one finite number ("inf", "nan" and trailing junk rejected).
inline bool parseNumber(std::string_view text, double& value) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  const char* first = t.data();
  if (*first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, t.data() + t.size(), value);
  return ec == std::errc() && ptr == t.data() + t.size() && std::isfinite(value);
}

/// " (did you mean 'x'?)" or "" when nothing is close.
inline std::string suggestion(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string best = swicp::closestMatch(word, candidates);
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

inline void writeMessage(char* buffer, std::size_t size, const char* message) noexcept {
  if (buffer == nullptr || size == 0) return;
  const std::size_t length = std::min(std::strlen(message), size - 1);
  std::memcpy(buffer, message, length);
  buffer[length] = '\0';
}

}  // namespace detail

}  // namespace swicp::plugin
