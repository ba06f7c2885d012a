#pragma once
// Where swicp finds its shipped data (label maps, configs) and its built-in plugins, in a build tree
// and after `cmake --install`, without ever looking in the current directory implicitly.
#include <filesystem>
#include <vector>

namespace swicp {

/// $SWICP_CONFIG_DIR (if set), the source tree's configs/, the installed share/swicp/configs.
std::vector<std::filesystem::path> configSearchDirs();
/// First existing <dir>/<relative> over configSearchDirs(); an absolute or existing path is returned as
/// is. Throws Error listing the places it looked.
std::filesystem::path findConfigFile(const std::filesystem::path& relative);
/// The built-in plugin directories: the build tree's plugins/ and the installed lib/swicp/plugins.
std::vector<std::filesystem::path> builtinPluginDirs();

}  // namespace swicp
