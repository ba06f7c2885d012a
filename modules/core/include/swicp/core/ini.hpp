#pragma once
// A small INI reader that remembers where every key came from, so a bad value can be reported as
// "file:line: ..." — Boost.Program_options' config parser loses line numbers, which users need.
//
// Syntax: "[section]" headers, "key = value" lines, '#' or ';' starting a comment line, blank lines.
// Keys before the first header belong to section "". A duplicate key in one section is an error.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace swicp {

struct IniEntry {
  std::string key;
  std::string value;
  std::size_t line = 0;
};

struct IniSection {
  std::string name;
  std::size_t line = 0;
  std::vector<IniEntry> entries;

  [[nodiscard]] const IniEntry* find(const std::string& key) const;
};

class IniDocument {
 public:
  static IniDocument load(const std::filesystem::path& file);
  static IniDocument parse(const std::string& text, const std::filesystem::path& origin);

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] const std::vector<IniSection>& sections() const { return sections_; }
  [[nodiscard]] const IniSection* section(const std::string& name) const;
  /// Value of "section.key" or nothing.
  [[nodiscard]] std::optional<std::string> get(const std::string& section, const std::string& key) const;
  /// Sets (or adds) a value, e.g. from a command-line override; line 0 marks "not from the file".
  void set(const std::string& section, const std::string& key, const std::string& value);

  [[nodiscard]] double getDouble(const std::string& section, const std::string& key, double fallback) const;
  [[nodiscard]] long getInt(const std::string& section, const std::string& key, long fallback) const;
  [[nodiscard]] bool getBool(const std::string& section, const std::string& key, bool fallback) const;

 private:
  [[nodiscard]] const IniEntry* entry(const std::string& section, const std::string& key) const;
  std::filesystem::path path_;
  std::vector<IniSection> sections_;
};

/// Strict number parsing: the whole string must be a finite number, else Error naming where.
double parseFiniteDouble(const std::string& text, const std::string& where);
long parseInteger(const std::string& text, const std::string& where);
bool parseBool(const std::string& text, const std::string& where);
std::string trim(const std::string& text);
std::vector<std::string> splitList(const std::string& text, char separator = ',');

}  // namespace swicp
