#pragma once
// Plugin helpers, parameters: the range grammar of swicp_param_doc::range and the validated key/value
// set a policy's create() reads (grammar in plugin_helpers.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swicp/weighting/plugin_api.h"
#include "swicp/weighting/plugin_text.hpp"

namespace swicp::plugin {

namespace detail {

struct Interval {
  double low = 0;
  double high = 0;
  bool low_closed = true;
  bool high_closed = true;
};

inline double parseBound(const std::string& text) {
  if (text == "inf" || text == "+inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  double value = 0;
  if (!parseNumber(text, value)) throw PluginError("bad bound '" + text + "' in a parameter range");
  return value;
}

/// The parsed form of a swicp_param_doc::range string (see the grammar at the top of this file).
struct Range {
  bool free_text = false;
  bool integer = false;
  std::vector<Interval> intervals;
  std::vector<std::string> words;

  static Range parse(std::string_view text) {
    Range range;
    std::string rest = trim(text);
    if (rest.empty() || rest.rfind("any", 0) == 0) {
      range.free_text = true;
      return range;
    }
    if (rest.rfind("integer ", 0) == 0) {
      range.integer = true;
      rest = trim(std::string_view(rest).substr(8));
    }
    for (const auto& alternative : split(rest, '|')) range.addAlternative(alternative);
    return range;
  }

  [[nodiscard]] bool accepts(const std::string& value) const {
    if (free_text || std::find(words.begin(), words.end(), value) != words.end()) return true;
    double number = 0;
    if (!parseNumber(value, number)) return false;
    if (integer && number != std::floor(number)) return false;
    return std::any_of(intervals.begin(), intervals.end(), [number](const Interval& i) {
      const bool above = i.low_closed ? number >= i.low : number > i.low;
      const bool below = i.high_closed ? number <= i.high : number < i.high;
      return above && below;
    });
  }

 private:
  void addAlternative(const std::string& alternative) {
    const char open = alternative.front();
    if (open != '[' && open != '(') {
      words.push_back(alternative);
      return;
    }
    const char close = alternative.back();
    const auto bounds = split(std::string_view(alternative).substr(1, alternative.size() - 2), ',');
    if ((close != ']' && close != ')') || bounds.size() != 2) {
      throw PluginError("bad interval '" + alternative + "' in a parameter range");
    }
    intervals.push_back({parseBound(bounds[0]), parseBound(bounds[1]), open == '[', close == ']'});
  }
};

/// "class.<name>" -> "class."; a plain key -> "".
inline std::string familyPrefix(std::string_view key) {
  const std::size_t dot = key.find(".<");
  return dot != std::string_view::npos && key.back() == '>' ? std::string(key.substr(0, dot + 1)) : std::string();
}
}  // namespace detail

/// One user-supplied key/value, as given in the stage's INI section.
struct ParamValue {
  std::string key;
  std::string value;
};

/// The validated parameters of one stage: every key is documented and every value is in its range.
class Params {
 public:
  Params(const swicp_create_args& args, const swicp_param_doc* docs, std::size_t doc_count)
      : stage_(args.stage_name != nullptr ? args.stage_name : "?"), docs_(docs, docs + doc_count) {
    for (std::size_t i = 0; i < args.param_count; ++i) {
      const swicp_param& param = args.params[i];
      if (param.key == nullptr || param.value == nullptr) throw PluginError(where() + "null parameter");
      values_.push_back({param.key, detail::trim(param.value)});
      validate(values_.back());
    }
  }

  [[nodiscard]] const std::string& stage() const { return stage_; }
  /// True when the user set the key (otherwise accessors return the documented default).
  [[nodiscard]] bool has(std::string_view key) const { return find(key) != nullptr; }

  [[nodiscard]] std::string text(std::string_view key) const {
    if (const ParamValue* value = find(key)) return value->value;
    return docFor(key).default_value;
  }
  [[nodiscard]] double real(std::string_view key) const {
    double value = 0;
    const std::string raw = text(key);
    if (!detail::parseNumber(raw, value))
      throw ParameterError(where() + std::string(key) + " = " + raw + " is not a number");
    return value;
  }
  [[nodiscard]] long integer(std::string_view key) const { return static_cast<long>(std::llround(real(key))); }
  [[nodiscard]] bool flag(std::string_view key) const {
    const std::string raw = text(key);
    if (raw == "true" || raw == "1" || raw == "yes" || raw == "on") return true;
    if (raw == "false" || raw == "0" || raw == "no" || raw == "off") return false;
    throw ParameterError(where() + std::string(key) + " = " + raw + " is not true|false");
  }
  [[nodiscard]] std::vector<std::string> list(std::string_view key) const { return detail::split(text(key), ','); }
  /// The user's keys of one family, e.g. prefix "class." -> {("car", "0.2"), ...} with the prefix removed.
  [[nodiscard]] std::vector<ParamValue> family(std::string_view prefix) const {
    std::vector<ParamValue> members;
    for (const auto& value : values_) {
      if (value.key.rfind(prefix, 0) == 0) members.push_back({value.key.substr(prefix.size()), value.value});
    }
    return members;
  }
  /// "stage 'x': " prefix for messages.
  [[nodiscard]] std::string where() const { return "stage '" + stage_ + "': "; }

  /// "key (range, default d)" for every documented key, for error messages.
  [[nodiscard]] std::string validKeys() const {
    std::string text;
    for (const auto& doc : docs_) {
      text += (text.empty() ? "" : ", ") + std::string(doc.key) + " (" + doc.range + ", default " +
              (*doc.default_value != '\0' ? doc.default_value : "none") + ")";
    }
    return text.empty() ? "none" : text;
  }

 private:
  [[nodiscard]] const ParamValue* find(std::string_view key) const {
    for (const auto& value : values_) {
      if (value.key == key) return &value;
    }
    return nullptr;
  }
  [[nodiscard]] const swicp_param_doc& docFor(std::string_view key) const {
    for (const auto& doc : docs_) {
      if (key == doc.key) return doc;
      const std::string prefix = detail::familyPrefix(doc.key);
      if (!prefix.empty() && key.size() > prefix.size() && key.rfind(prefix, 0) == 0) return doc;
    }
    std::vector<std::string> names;
    for (const auto& doc : docs_) names.emplace_back(doc.key);
    throw ParameterError(where() + "unknown parameter '" + std::string(key) + "'" + detail::suggestion(key, names) +
                         "; valid keys: " + validKeys());
  }
  void validate(const ParamValue& value) const {
    const swicp_param_doc& doc = docFor(value.key);
    if (!detail::Range::parse(doc.range).accepts(value.value)) {
      throw ParameterError(where() + value.key + " = '" + value.value + "' is out of range " + doc.range);
    }
  }

  std::string stage_;
  std::vector<swicp_param_doc> docs_;
  std::vector<ParamValue> values_;
};

}  // namespace swicp::plugin
