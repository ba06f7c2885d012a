#include "swicp/core/paths.hpp"

#include <cstdlib>
#include <string>

#include "swicp/core/error.hpp"

namespace swicp {

std::vector<std::filesystem::path> configSearchDirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("SWICP_CONFIG_DIR"); env != nullptr && *env != '\0') dirs.emplace_back(env);
  dirs.emplace_back(SWICP_SOURCE_CONFIG_DIR);
  dirs.emplace_back(SWICP_INSTALL_CONFIG_DIR);
  return dirs;
}

std::filesystem::path findConfigFile(const std::filesystem::path& relative) {
  std::error_code ec;
  if (relative.is_absolute() || std::filesystem::exists(relative, ec)) return relative;
  std::string looked;
  for (const auto& dir : configSearchDirs()) {
    const auto candidate = dir / relative;
    if (std::filesystem::exists(candidate, ec)) return candidate;
    looked += (looked.empty() ? "" : ", ") + dir.string();
  }
  fail(relative, "config file not found (looked in " + looked + ")");
}

std::vector<std::filesystem::path> builtinPluginDirs() {
  return {std::filesystem::path(SWICP_BUILD_PLUGIN_DIR), std::filesystem::path(SWICP_INSTALL_PLUGIN_DIR)};
}

}  // namespace swicp
