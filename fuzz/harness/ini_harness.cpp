// swicp::IniDocument::parse and its typed accessors on arbitrary text.
#include <cmath>
#include <string>

#include "registry.hpp"
#include "swicp/core/ini.hpp"

namespace swicp::fuzz {

namespace {

void checkEntry(const IniDocument& doc, const IniSection& section, const IniEntry& entry, std::size_t line_count) {
  require(entry.line >= 1 && entry.line <= line_count, "entry line number outside the text");
  require(!entry.key.empty() && entry.key == trim(entry.key), "key empty or not trimmed");
  require(entry.value == trim(entry.value), "value not trimmed");
  // Duplicate sections and keys are rejected, so every entry is reachable by name.
  const auto value = doc.get(section.name, entry.key);
  require(value.has_value() && *value == entry.value, "get() does not return the parsed value");
  ignoreRejection([&] { require(std::isfinite(doc.getDouble(section.name, entry.key, 0.0)), "non-finite double"); });
  ignoreRejection([&] { (void)doc.getInt(section.name, entry.key, 0); });
  ignoreRejection([&] { (void)doc.getBool(section.name, entry.key, false); });
  for (const auto& item : splitList(entry.value)) {
    require(!item.empty() && item == trim(item), "splitList returned an empty or untrimmed item");
  }
}

void runIni(Bytes input) {
  const std::string text(reinterpret_cast<const char*>(input.data()), input.size());
  std::size_t line_count = 1;
  for (const char c : text) line_count += c == '\n' ? 1 : 0;
  IniDocument doc = IniDocument::parse(text, "fuzz.ini");
  for (const auto& section : doc.sections()) {
    require(doc.section(section.name) == &section, "section lookup finds another section");
    for (const auto& entry : section.entries) checkEntry(doc, section, entry, line_count);
  }
  // An override must be readable back whatever the file contained.
  doc.set("fuzz", "override", "1.5");
  require(doc.getDouble("fuzz", "override", 0.0) == 1.5, "set() value not read back");
}

const bool registered = registerHarness("ini", &runIni);

}  // namespace

}  // namespace swicp::fuzz
