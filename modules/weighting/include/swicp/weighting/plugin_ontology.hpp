#pragma once
// Plugin helpers, ontology: the host's label classes and categories as a policy sees them in create().
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "swicp/weighting/plugin_api.h"
#include "swicp/weighting/plugin_text.hpp"

namespace swicp::plugin {

/// The standard categories (the host's Category enum, by name).
inline const std::vector<std::string>& standardCategories() {
  static const std::vector<std::string> names = {"structure", "road",    "ground", "vegetation",
                                                 "vehicle",   "dynamic", "void"};
  return names;
}

/// Index of a category name in standardCategories(); unknown names give void's (the last).
inline std::uint32_t categoryIndex(std::string_view name) {
  const auto& names = standardCategories();
  const auto it = std::find(names.begin(), names.end(), name);
  return static_cast<std::uint32_t>(it == names.end() ? names.size() - 1 : it - names.begin());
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

}  // namespace swicp::plugin
