#pragma once
// Convenience layer for plugin authors (C++ standard library only, header-only).
//
// Write a class with
//   static constexpr std::array<swicp_param_doc, N> kParams = {{...}};   // key, default, range, doc
//   static std::unique_ptr<MyPolicy> create(const swicp::plugin::CreateContext& context);
//   void compute(const swicp_weight_batch& batch, float* weights);
// and put SWICP_WEIGHT_PLUGIN(MyPolicy, "my_name", "1.0.0") in one .cpp. The macro defines the descriptor
// and the exported entry point; every exception is caught at the boundary and returned as text.
//
// Range grammar of swicp_param_doc::range (validated by Params before create() runs):
//   "any: <words>"                 free text, the plugin checks it
//   ["integer "] alt ("|" alt)*    each alt a literal word or an interval "[a, b]", "(a, b)", "[a, inf)"
// e.g. "huber|cauchy", "(0, inf)", "integer [1, 1000]", "auto|(0, inf)", "true|false".
// A key ending in ".<name>" (e.g. "class.<name>") is a family: any "class.xyz" key matches it.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "swicp/core/spelling.hpp"
#include "swicp/weighting/plugin_api.h"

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

inline void writeMessage(char* buffer, std::size_t size, const char* message) noexcept {
  if (buffer == nullptr || size == 0) return;
  const std::size_t length = std::min(std::strlen(message), size - 1);
  std::memcpy(buffer, message, length);
  buffer[length] = '\0';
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

/// The standard categories (the host's Category enum, by name).
inline const std::vector<std::string>& standardCategories() {
  static const std::vector<std::string> names = {"structure", "road",    "ground", "vegetation",
                                                 "vehicle",   "dynamic", "void"};
  return names;
}

struct LabelEntry {
  std::uint32_t id = 0;
  std::string name;
  std::string category;
  bool moving = false;
};

/// The host's label ontology, copied out of swicp_create_args (valid only during create).
class Ontology {
 public:
  explicit Ontology(const swicp_create_args& args) : name_(args.ontology != nullptr ? args.ontology : "") {
    for (std::size_t i = 0; i < args.label_count; ++i) {
      const swicp_label_info& info = args.labels[i];
      labels_.push_back({info.id & 0xFFFFU, info.name != nullptr ? info.name : "",
                         info.category != nullptr ? info.category : "void", info.moving != 0});
      max_id_ = std::max(max_id_, labels_.back().id);
    }
  }

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const std::vector<LabelEntry>& labels() const { return labels_; }
  [[nodiscard]] std::uint32_t maxId() const { return max_id_; }
  [[nodiscard]] const LabelEntry* byName(std::string_view name) const {
    for (const auto& label : labels_) {
      if (label.name == name) return &label;
    }
    return nullptr;
  }
  /// The class by name or a PluginError "unknown class 'x' in ontology y (did you mean 'z'?)".
  [[nodiscard]] const LabelEntry& requireClass(std::string_view name, const std::string& where) const {
    if (const LabelEntry* label = byName(name)) return *label;
    std::vector<std::string> names;
    for (const auto& label : labels_) names.push_back(label.name);
    throw ParameterError(where + "unknown class '" + std::string(name) + "' in ontology " + name_ +
                         detail::suggestion(name, names));
  }
  void requireCategory(std::string_view name, const std::string& where) const {
    const auto& names = standardCategories();
    if (std::find(names.begin(), names.end(), name) != names.end()) return;
    throw ParameterError(where + "unknown category '" + std::string(name) + "'" + detail::suggestion(name, names) +
                         "; categories: structure, road, ground, vegetation, vehicle, dynamic, void");
  }
  /// A table indexed by semantic id (0..maxId) filled by f(label); ids outside the ontology get `fallback`.
  template <typename T, typename F>
  [[nodiscard]] std::vector<T> tableById(T fallback, F&& f) const {
    std::vector<T> table(static_cast<std::size_t>(max_id_) + 1, fallback);
    for (const auto& label : labels_) table[label.id] = f(label);
    return table;
  }

 private:
  std::string name_;
  std::vector<LabelEntry> labels_;
  std::uint32_t max_id_ = 0;
};

/// Look-up in a tableById() table by raw label word (instance bits ignored).
template <typename T>
inline T lookup(const std::vector<T>& table, std::uint32_t label_word, T fallback) {
  const std::uint32_t id = label_word & 0xFFFFU;
  return id < table.size() ? table[id] : fallback;
}

/// What create() receives: validated parameters and the ontology.
struct CreateContext {
  CreateContext(const swicp_create_args& args, const swicp_param_doc* docs, std::size_t doc_count)
      : params(args, docs, doc_count), ontology(args) {}
  Params params;
  Ontology ontology;
};

/// The optional planarity array, or nullptr when the host's batch predates it or has none.
inline const float* targetPlanarity(const swicp_weight_batch& batch) {
  return batch.struct_size > offsetof(swicp_weight_batch, target_planarity) ? batch.target_planarity : nullptr;
}

/// Smallest batch layout a v1 plugin can read (everything up to target_observations).
inline constexpr std::size_t kMinimumBatchSize = offsetof(swicp_weight_batch, target_observations) + sizeof(void*);

/// Compiler and standard library that built this translation unit (informational).
inline constexpr const char* kCompilerAbi =
#if defined(__clang__)
    "clang-" __clang_version__
#elif defined(__GNUC__)
    "gcc-" __VERSION__
#else
    "unknown-compiler"
#endif
#if defined(_GLIBCXX_USE_CXX11_ABI) && _GLIBCXX_USE_CXX11_ABI
    " libstdc++-cxx11"
#elif defined(_LIBCPP_VERSION)
    " libc++"
#endif
    ;

/// Bridges a C++ policy class to the C descriptor; nothing thrown inside escapes.
template <typename Policy>
struct Adapter {
  static swicp_weight_policy* create(const swicp_create_args* args, char* error, std::size_t error_size) noexcept {
    try {
      if (args == nullptr || args->struct_size < sizeof(swicp_create_args)) {
        throw PluginError("host passed no or too small swicp_create_args");
      }
      const CreateContext context(*args, Policy::kParams.data(), Policy::kParams.size());
      std::unique_ptr<Policy> policy = Policy::create(context);
      if (!policy) throw PluginError(context.params.where() + "create returned nothing");
      return reinterpret_cast<swicp_weight_policy*>(policy.release());
    } catch (const std::exception& e) {
      detail::writeMessage(error, error_size, e.what());
    } catch (...) {
      detail::writeMessage(error, error_size, "unknown exception in create");
    }
    return nullptr;
  }

  static void destroy(swicp_weight_policy* policy) noexcept { delete reinterpret_cast<Policy*>(policy); }

  static int compute(swicp_weight_policy* policy, const swicp_weight_batch* batch, float* weights, char* error,
                     std::size_t error_size) noexcept {
    try {
      if (policy == nullptr || batch == nullptr || batch->struct_size < kMinimumBatchSize) {
        throw PluginError("host passed no policy, no batch or a too small swicp_weight_batch");
      }
      if (batch->count == 0) return SWICP_OK;
      if (weights == nullptr) throw PluginError("host passed no weight array");
      reinterpret_cast<Policy*>(policy)->compute(*batch, weights);
      return SWICP_OK;
    } catch (const std::exception& e) {
      detail::writeMessage(error, error_size, e.what());
    } catch (...) {
      detail::writeMessage(error, error_size, "unknown exception in compute");
    }
    return SWICP_ERROR;
  }
};

template <typename Policy>
constexpr swicp_weight_plugin_descriptor makeDescriptor(const char* name, const char* version) {
  return swicp_weight_plugin_descriptor{SWICP_WEIGHT_ABI_VERSION,
                                        static_cast<std::uint32_t>(sizeof(swicp_weight_plugin_descriptor)),
                                        name,
                                        version,
                                        kCompilerAbi,
                                        Policy::kParams.data(),
                                        Policy::kParams.size(),
                                        &Adapter<Policy>::create,
                                        &Adapter<Policy>::destroy,
                                        &Adapter<Policy>::compute};
}

}  // namespace swicp::plugin

/// Defines the plugin's descriptor and its one exported entry point (use once per plugin library).
#define SWICP_WEIGHT_PLUGIN(Policy, plugin_name, plugin_version)                                                     \
  extern "C" SWICP_WEIGHT_PLUGIN_EXPORT const swicp_weight_plugin_descriptor* SWICP_WEIGHT_PLUGIN_ENTRY_NAME(void) { \
    static const swicp_weight_plugin_descriptor descriptor =                                                         \
        ::swicp::plugin::makeDescriptor<Policy>(plugin_name, plugin_version);                                        \
    return &descriptor;                                                                                              \
  }
