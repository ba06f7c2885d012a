#pragma once
// Finds, checks and opens weight plugins (dlopen; see docs/plugin-abi.md for why not Boost.DLL).
// A library stays loaded for as long as any PluginLibrary or Policy made from it lives.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "swicp/weighting/plugin_api.h"
#include "swicp/weighting/weight_error.hpp"

namespace swicp {

/// One opened plugin library; shared by every policy created from it.
/// The descriptor as ABI 1 first shipped it (up to compute): what every loadable plugin has.
inline constexpr std::size_t kFirstDescriptorSize = offsetof(swicp_weight_plugin_descriptor, report);

/// The descriptor's report function, or nullptr when the plugin has none or predates it.
inline auto reportOf(const swicp_weight_plugin_descriptor& d) -> decltype(d.report) {
  return d.struct_size > offsetof(swicp_weight_plugin_descriptor, report) ? d.report : nullptr;
}

class PluginLibrary {
 public:
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  ~PluginLibrary();

  /// Opens `file`, checks permissions, symbol and descriptor. `expected_name` empty = accept any name.
  static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& file, const std::string& expected_name = {});

  [[nodiscard]] const std::filesystem::path& file() const { return file_; }
  [[nodiscard]] const swicp_weight_plugin_descriptor& descriptor() const { return *descriptor_; }

 private:
  PluginLibrary(std::filesystem::path file, void* handle, const swicp_weight_plugin_descriptor* descriptor);
  std::filesystem::path file_;
  void* handle_ = nullptr;
  const swicp_weight_plugin_descriptor* descriptor_ = nullptr;
};

/// Deleter that destroys the policy through its own plugin and keeps the library alive until then.
struct PolicyDeleter {
  std::shared_ptr<const PluginLibrary> library;
  void operator()(swicp_weight_policy* policy) const;
};
using PolicyPtr = std::unique_ptr<swicp_weight_policy, PolicyDeleter>;

/// Calls the plugin's create(); throws WeightError{create_failed} with the plugin's message.
PolicyPtr createPolicy(const std::shared_ptr<const PluginLibrary>& library, const swicp_create_args& args);

/// File names tried for plugin `name` in each directory: libswicp_plugin_<name>.so, swicp_plugin_<name>.so.
std::vector<std::string> pluginFileNames(const std::string& name);

/// The search path: `first_dirs` (already absolute), then $SWICP_PLUGIN_PATH (colon-separated, absolute
/// entries only), then builtinPluginDirs(). Never the current directory.
std::vector<std::filesystem::path> pluginSearchPath(const std::vector<std::filesystem::path>& first_dirs);

/// The first existing plugin file for `name`, or WeightError{not_found} listing where it looked and
/// which plugins exist there. A `name` containing '/' is a path and must exist as given.
std::filesystem::path findPlugin(const std::string& name, const std::vector<std::filesystem::path>& search_path);

/// Plugin names present in `dirs` (from their file names), sorted, unique.
std::vector<std::string> listPlugins(const std::vector<std::filesystem::path>& dirs);

/// Throws WeightError{insecure} when the file or its directory is writable by everyone.
void requireNotWorldWritable(const std::filesystem::path& file);

/// Verbose mode prints every loaded plugin file to stderr; also on when SWICP_VERBOSE=1.
void setPluginVerbose(bool verbose);
bool pluginVerbose();

}  // namespace swicp
