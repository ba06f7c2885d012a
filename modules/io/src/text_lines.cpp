#include "text_lines.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

#include "swicp/core/error.hpp"

namespace swicp::io::detail {

std::vector<TextLine> readLines(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) fail(path, "no such file");
  std::ifstream in(path);
  if (!in) fail(path, "cannot open for reading");
  std::vector<TextLine> lines;
  std::string text;
  std::size_t number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    lines.push_back({number, text});
  }
  if (in.bad()) fail(path, "read failed");
  return lines;
}

std::vector<double> parseNumbers(const std::string& text, const std::filesystem::path& path, std::size_t line) {
  std::vector<double> numbers;
  std::istringstream tokens(text);
  std::string token;
  while (tokens >> token) {
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(value)) {
      failAtLine(path, line, "'" + token + "' is not a finite number");
    }
    numbers.push_back(value);
  }
  return numbers;
}

bool isBlank(const std::string& text) { return text.find_first_not_of(" \t\r\n") == std::string::npos; }

void openForWriting(std::ofstream& out, const std::filesystem::path& path) {
  if (path.has_parent_path()) {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) fail(path.parent_path(), "cannot create folder: " + ec.message());
  }
  out.open(path, std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
}

}  // namespace swicp::io::detail
