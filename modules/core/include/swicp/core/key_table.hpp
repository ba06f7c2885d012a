#pragma once
// The one way a section of the configuration declares its keys: name, type (the member it fills),
// default (the member's initial value), range and doc, in one row. Parsing, validation, `--help` and
// docs/config.md all read the same rows, so a range cannot live in a message string only, and every
// error names the file, the INI line, the key and the bound it broke.
//
// Ranges are written in the grammar the weight plugins' parameter docs use ("[0, 50]", "(0, 1e+05]",
// "auto | [0.01, 10]", "true|false", "off|on|auto"); a bound that depends on another key of the same
// section is a relation ("<= voxel_size", "< max_range"), checked once every key is read.
#include <cmath>
#include <concepts>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"

namespace swicp {

/// One documented key, as `--help` and docs/config.md show it.
struct ConfigKey {
  std::string section;
  std::string key;
  std::string default_value;  // as written in an INI file
  std::string range;          // in the plugins' range grammar, e.g. "[0.01, 10]"
  std::string doc;
  [[nodiscard]] std::string name() const { return section + "." + key; }
  /// Its row of docs/config.md's key table: | `name` | `default` | range | doc |, with every '|' inside a
  /// cell escaped ("auto | [0.05, 50]", "true|false" would otherwise end the cell).
  [[nodiscard]] std::string markdownRow() const;
};

namespace key_table {

/// A number as the tables print it (shortest of the stream's default form: 0.1, 30, 1e+06).
std::string formatNumber(double value);
/// "<file>:<line>", or "<file> (override)" for a line set on the command line (line 0).
std::string place(const IniDocument& doc, std::size_t line);
/// "<file>:<line>: <section>.<key>", or "<file> (override): ..." for a value set on the command line.
std::string place(const IniDocument& doc, std::size_t line, const std::string& section, const std::string& key);
/// "unknown key '<key>' (did you mean '<closest>'?)" for a key that is not among `known`.
std::string unknownKey(const std::string& key, const std::vector<std::string>& known);

/// How a key must compare with another key of its section (scaled by `scale`).
enum class Relation { below, at_most, at_least };

/// The constant part of a number key's range: [min, max], or (min, max] when `low_open`.
struct Interval {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool low_open = false;

  [[nodiscard]] bool contains(double v) const { return (low_open ? v > min : v >= min) && v <= max; }
  [[nodiscard]] std::string text() const;
  /// Throws swicp::Error "<where> = <v> is out of range <text()>" unless contains(v).
  void check(double v, const std::string& where) const;
};

}  // namespace key_table

template <typename Settings>
class KeyTable {
 public:
  explicit KeyTable(std::string section) : section_(std::move(section)) {}

  /// A number (floating point, int or count) in [min, max], or (min, max] when `low_open`.
  template <typename T>
  requires std::is_arithmetic_v<T> &&
      (!std::same_as<T, bool>)KeyTable& number(const char* key, T Settings::*member, double min, double max,
                                               const char* doc, bool low_open = false) {
    const key_table::Interval range{min, max, low_open};
    Row row = makeRow(key, doc, range.text());
    row.interval = range;
    row.value = [member](const Settings& s) { return static_cast<double>(s.*member); };
    row.text = [member](const Settings& s) {
      if constexpr (std::is_integral_v<T>) return std::to_string(s.*member);
      return key_table::formatNumber(static_cast<double>(s.*member));
    };
    row.assign = [member, range](Settings& s, const std::string& text, const std::string& where) {
      const double v =
          std::is_integral_v<T> ? static_cast<double>(parseInteger(text, where)) : parseFiniteDouble(text, where);
      range.check(v, where);
      s.*member = static_cast<T>(v);
    };
    return add(std::move(row));
  }

  /// "auto" (an empty optional, chosen at run time) or a number in [min, max].
  KeyTable& automatic(const char* key, std::optional<double> Settings::*member, double min, double max,
                      const char* doc) {
    const key_table::Interval range{min, max, false};
    Row row = makeRow(key, doc, "auto | " + range.text());
    row.interval = range;
    row.automatic = true;
    row.value = [member](const Settings& s) {
      return (s.*member) ? *(s.*member) : std::numeric_limits<double>::quiet_NaN();
    };
    row.text = [member](const Settings& s) {
      return (s.*member) ? key_table::formatNumber(*(s.*member)) : std::string("auto");
    };
    row.assign = [member, range](Settings& s, const std::string& text, const std::string& where) {
      if (text == "auto") {
        (s.*member).reset();
        return;
      }
      const double v = parseFiniteDouble(text, where);
      range.check(v, where);
      s.*member = v;
    };
    return add(std::move(row));
  }

  KeyTable& flag(const char* key, bool Settings::*member, const char* doc) {
    Row row = makeRow(key, doc, "true|false");
    row.text = [member](const Settings& s) { return std::string(s.*member ? "true" : "false"); };
    row.assign = [member](Settings& s, const std::string& text, const std::string& where) {
      s.*member = parseBool(text, where);
    };
    return add(std::move(row));
  }

  /// One of a few words, each naming a value of an enum.
  template <typename Enum>
  KeyTable& choice(const char* key, Enum Settings::*member, std::vector<std::pair<std::string, Enum>> words,
                   const char* doc) {
    std::string range, listed;
    for (std::size_t i = 0; i < words.size(); ++i) {
      range += (i == 0 ? "" : "|") + words[i].first;
      listed += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + words[i].first;
    }
    Row row = makeRow(key, doc, range);
    row.text = [member, words](const Settings& s) {
      for (const auto& [word, value] : words) {
        if (value == s.*member) return word;
      }
      return std::string("?");
    };
    row.assign = [member, words, listed](Settings& s, const std::string& text, const std::string& where) {
      for (const auto& [word, value] : words) {
        if (word == text) {
          s.*member = value;
          return;
        }
      }
      throw Error(where + " = '" + text + "' must be " + listed);
    };
    return add(std::move(row));
  }

  /// The key added last must also be below / at most / at least `scale` × the key `other` (a number or
  /// an "auto" key of this table; nothing is checked while either is auto).
  KeyTable& relation(key_table::Relation relation, const char* other, double scale = 1.0) {
    if (rows_.empty() || !rows_.back().value)
      throw Error("key table [" + section_ + "]: a relation follows a number key");
    Row& row = rows_.back();
    row.relations.push_back({relation, other, scale});
    row.range += ", " + relationText(row.relations.back());
    return *this;
  }

  [[nodiscard]] const std::string& section() const { return section_; }

  /// Reads this table's section of `doc` into `settings` (keys absent from the file keep their value).
  /// Throws swicp::Error "<file>:<line>: <section>.<key> ..." for an unknown key, a malformed value, a
  /// value out of its range or a broken relation.
  void parse(const IniDocument& doc, Settings& settings) const {
    const IniSection* section = doc.section(section_);
    if (section == nullptr) return;
    for (const IniEntry& entry : section->entries) {
      const std::string where = key_table::place(doc, entry.line, section_, entry.key);
      const Row* row = find(entry.key);
      if (row == nullptr) throw Error(where + ": " + key_table::unknownKey(entry.key, names()));
      row->assign(settings, entry.value, where);
    }
    for (const Row& row : rows_) {
      for (const Rule& rule : row.relations) {
        const std::string problem = broken(row, rule, settings);
        if (problem.empty()) continue;
        const IniEntry* entry = section->find(row.key);
        if (entry == nullptr) entry = section->find(rule.other);
        throw Error(key_table::place(doc, entry != nullptr ? entry->line : section->line, section_, row.key) + " " +
                    problem);
      }
    }
  }

  /// Checks settings built in code: throws swicp::Error "<section>.<key> = <value> ..." for the first
  /// value out of its range or relation.
  void validate(const Settings& settings) const {
    for (const Row& row : rows_) {
      if (!row.value) continue;
      const std::string name = section_ + "." + row.key;
      const double v = row.value(settings);
      // NaN is how an "auto" key says it is unset; anywhere else it is a bad value, not a skipped check.
      if (std::isnan(v) && !row.automatic) throw Error(name + " = nan is not a finite number");
      if (!std::isnan(v)) row.interval.check(v, name);
      for (const Rule& rule : row.relations) {
        const std::string problem = broken(row, rule, settings);
        if (!problem.empty()) throw Error(name + " " + problem);
      }
    }
  }

  /// Every key with its default (the value a default-constructed Settings holds), in declaration order.
  [[nodiscard]] std::vector<ConfigKey> keys() const {
    const Settings defaults{};
    std::vector<ConfigKey> out;
    for (const Row& row : rows_) out.push_back({section_, row.key, row.text(defaults), row.range, row.doc});
    return out;
  }

  [[nodiscard]] std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const Row& row : rows_) out.push_back(row.key);
    return out;
  }

 private:
  struct Rule {
    key_table::Relation relation;
    std::string other;
    double scale;
  };

  struct Row {
    std::string key, doc, range;
    key_table::Interval interval;                  // numbers only
    bool automatic = false;                        // "auto" allowed (value() NaN when unset)
    std::function<double(const Settings&)> value;  // NaN while "auto"; empty for flags and choices
    std::function<std::string(const Settings&)> text;
    std::function<void(Settings&, const std::string&, const std::string&)> assign;
    std::vector<Rule> relations;
  };

  static std::string relationText(const Rule& rule) {
    using key_table::Relation;
    const char* op = rule.relation == Relation::below ? "< " : rule.relation == Relation::at_most ? "<= " : ">= ";
    return op + (rule.scale == 1.0 ? std::string() : key_table::formatNumber(rule.scale) + " * ") + rule.other;
  }

  // "" when the relation holds (or either side is auto), else "= <v> must be <= voxel_size = <w>".
  std::string broken(const Row& row, const Rule& rule, const Settings& settings) const {
    using key_table::Relation;
    const Row* other = find(rule.other);
    if (other == nullptr || !other->value) throw Error("key table [" + section_ + "]: no number key " + rule.other);
    const double v = row.value(settings);
    const double bound = rule.scale * other->value(settings);
    if (std::isnan(v) || std::isnan(bound)) return {};
    const bool holds = rule.relation == Relation::below     ? v < bound
                       : rule.relation == Relation::at_most ? v <= bound
                                                            : v >= bound;
    if (holds) return {};
    return "= " + key_table::formatNumber(v) + " must be " + relationText(rule) + " = " +
           key_table::formatNumber(bound);
  }

  Row makeRow(const char* key, const char* doc, std::string range) const {
    Row row;
    row.key = key, row.doc = doc, row.range = std::move(range);
    return row;
  }

  KeyTable& add(Row row) {
    if (find(row.key) != nullptr) throw Error("key table [" + section_ + "]: " + row.key + " declared twice");
    rows_.push_back(std::move(row));
    return *this;
  }

  [[nodiscard]] const Row* find(const std::string& key) const {
    for (const Row& row : rows_) {
      if (row.key == key) return &row;
    }
    return nullptr;
  }

  std::string section_;
  std::vector<Row> rows_;
};

}  // namespace swicp
