#include "swicp/core/ini.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "swicp/core/error.hpp"

namespace swicp {

namespace {

std::string describe(const std::filesystem::path& file, std::size_t line) {
  return line == 0 ? file.string() + " (override)" : file.string() + ":" + std::to_string(line);
}

}  // namespace

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = text.find_last_not_of(" \t\r\n");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> splitList(const std::string& text, char separator) {
  std::vector<std::string> items;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, separator)) {
    item = trim(item);
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

double parseFiniteDouble(const std::string& text, const std::string& where) {
  const std::string value = trim(text);
  char* end = nullptr;
  errno = 0;
  const double number = std::strtod(value.c_str(), &end);
  if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE || !std::isfinite(number)) {
    throw Error(where + ": '" + value + "' is not a finite number");
  }
  return number;
}

long parseInteger(const std::string& text, const std::string& where) {
  const std::string value = trim(text);
  char* end = nullptr;
  errno = 0;
  const long number = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || end != value.c_str() + value.size() || errno == ERANGE) {
    throw Error(where + ": '" + value + "' is not an integer");
  }
  return number;
}

bool parseBool(const std::string& text, const std::string& where) {
  const std::string value = trim(text);
  if (value == "true" || value == "1" || value == "yes" || value == "on") return true;
  if (value == "false" || value == "0" || value == "no" || value == "off") return false;
  throw Error(where + ": '" + value + "' is not a boolean (true/false)");
}

const IniEntry* IniSection::find(const std::string& key) const {
  for (const auto& e : entries) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

IniDocument IniDocument::load(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), file);
}

IniDocument IniDocument::parse(const std::string& text, const std::filesystem::path& origin) {
  IniDocument doc;
  doc.path_ = origin;
  doc.sections_.push_back(IniSection{"", 0, {}});
  std::stringstream stream(text);
  std::string raw;
  std::size_t line_number = 0;
  while (std::getline(stream, raw)) {
    ++line_number;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#' || line[0] == ';') continue;
    if (line.front() == '[') {
      if (line.back() != ']' || line.size() < 3)
        failAtLine(origin, line_number, "malformed section header '" + line + "'");
      const std::string name = trim(line.substr(1, line.size() - 2));
      if (doc.section(name) != nullptr) failAtLine(origin, line_number, "duplicate section [" + name + "]");
      doc.sections_.push_back(IniSection{name, line_number, {}});
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos) failAtLine(origin, line_number, "expected 'key = value', got '" + line + "'");
    const std::string key = trim(line.substr(0, eq));
    if (key.empty()) failAtLine(origin, line_number, "empty key");
    auto& current = doc.sections_.back();
    if (current.find(key) != nullptr) {
      failAtLine(origin, line_number, "duplicate key '" + key + "' in [" + current.name + "]");
    }
    current.entries.push_back(IniEntry{key, trim(line.substr(eq + 1)), line_number});
  }
  return doc;
}

const IniSection* IniDocument::section(const std::string& name) const {
  for (const auto& s : sections_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

const IniEntry* IniDocument::entry(const std::string& section_name, const std::string& key) const {
  const IniSection* s = section(section_name);
  return s == nullptr ? nullptr : s->find(key);
}

std::optional<std::string> IniDocument::get(const std::string& section_name, const std::string& key) const {
  const IniEntry* e = entry(section_name, key);
  if (e == nullptr) return std::nullopt;
  return e->value;
}

void IniDocument::set(const std::string& section_name, const std::string& key, const std::string& value) {
  IniSection* target = nullptr;
  for (auto& s : sections_) {
    if (s.name == section_name) target = &s;
  }
  if (target == nullptr) {
    sections_.push_back(IniSection{section_name, 0, {}});
    target = &sections_.back();
  }
  for (auto& e : target->entries) {
    if (e.key == key) {
      e.value = value;
      e.line = 0;
      return;
    }
  }
  target->entries.push_back(IniEntry{key, value, 0});
}

double IniDocument::getDouble(const std::string& section_name, const std::string& key, double fallback) const {
  const IniEntry* e = entry(section_name, key);
  if (e == nullptr) return fallback;
  return parseFiniteDouble(e->value, describe(path_, e->line) + ": [" + section_name + "] " + key);
}

long IniDocument::getInt(const std::string& section_name, const std::string& key, long fallback) const {
  const IniEntry* e = entry(section_name, key);
  if (e == nullptr) return fallback;
  return parseInteger(e->value, describe(path_, e->line) + ": [" + section_name + "] " + key);
}

bool IniDocument::getBool(const std::string& section_name, const std::string& key, bool fallback) const {
  const IniEntry* e = entry(section_name, key);
  if (e == nullptr) return fallback;
  return parseBool(e->value, describe(path_, e->line) + ": [" + section_name + "] " + key);
}

}  // namespace swicp
