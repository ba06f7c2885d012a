#pragma once
// Internal helpers for the line-based text formats (poses, calib, times).
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace swicp::io::detail {

struct TextLine {
  std::size_t number = 0;  // 1-based
  std::string text;        // without the line terminator ('\r' stripped too)
};

/// All lines of a text file; throws when the file is missing or unreadable.
std::vector<TextLine> readLines(const std::filesystem::path& path);
/// The whitespace-separated tokens of `text`, each a finite number, else Error "file:line: ...".
std::vector<double> parseNumbers(const std::string& text, const std::filesystem::path& path, std::size_t line);
bool isBlank(const std::string& text);
/// Opens a text file for writing (creating parent folders) or throws naming it.
void openForWriting(std::ofstream& out, const std::filesystem::path& path);

}  // namespace swicp::io::detail
