#include "swicp/core/key_table.hpp"

#include <sstream>

#include "swicp/core/spelling.hpp"

namespace swicp {
namespace {

std::string tableCell(const std::string& text) {
  std::string cell;
  for (const char c : text) {
    if (c == '|') cell += '\\';
    cell += c;
  }
  return cell;
}

}  // namespace

std::string ConfigKey::markdownRow() const {
  return "| `" + name() + "` | `" + default_value + "` | " + tableCell(range) + " | " + tableCell(doc) + " |";
}

namespace key_table {

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string place(const IniDocument& doc, std::size_t line) {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on a chain of temporaries here.
  std::string where = doc.path().string();
  if (line == 0) {
    where += " (override)";
  } else {
    where += ':';
    where += std::to_string(line);
  }
  return where;
}

std::string place(const IniDocument& doc, std::size_t line, const std::string& section, const std::string& key) {
  return place(doc, line) + ": " + section + '.' + key;
}

std::string unknownKey(const std::string& key, const std::vector<std::string>& known) {
  const std::string guess = closestMatch(key, known);
  std::string message = "unknown key '" + key + "'";
  if (!guess.empty()) message += " (did you mean '" + guess + "'?)";
  return message;
}

std::string Interval::text() const {
  // Appended, not operator+ on a literal: GCC 12 warns falsely (-Wrestrict) on the latter.
  std::string text = low_open ? "(" : "[";
  text += formatNumber(min);
  text += ", ";
  text += formatNumber(max);
  text += "]";
  return text;
}

void Interval::check(double v, const std::string& where) const {
  if (!contains(v)) throw Error(where + " = " + formatNumber(v) + " is out of range " + text());
}

}  // namespace key_table
}  // namespace swicp
