#pragma once
// The built-in plugins in the order docs/config.md lists them (shared by the docs tool and its test).
#include <array>
#include <memory>
#include <vector>

#include "swicp/core/paths.hpp"
#include "swicp/weighting/plugin_docs.hpp"

namespace swicp::test {

inline constexpr std::array<const char*, 7> kBuiltinPlugins = {
    "stability",      "robust_kernel", "semantic_compatibility", "class_weight", "adaptive_class_weight",
    "dynamic_filter", "planarity"};

inline std::string renderBuiltinPluginDocs() {
  std::vector<std::shared_ptr<const PluginLibrary>> libraries;
  for (const char* name : kBuiltinPlugins) {
    libraries.push_back(PluginLibrary::open(findPlugin(name, builtinPluginDirs()), name));
  }
  return renderPluginDocs(libraries);
}

}  // namespace swicp::test
