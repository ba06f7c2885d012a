// Config loading for the Python API: the same file lookup and override rules as swicp_odometry.
#include "swicp/core/error.hpp"
#include "swicp/core/paths.hpp"
#include "swicp/odometry/config.hpp"

#include "bindings.hpp"

namespace swicp::python {

std::filesystem::path resolveConfigPath(const std::string& name) {
  const std::filesystem::path path(name);
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) return path;
  // "configs/x/y.ini" is how the README names shipped configs (relative to the source tree); from any
  // other working directory the same file is found on the config search path.
  auto first = path.begin();
  if (path.is_relative() && first != path.end() && *first == "configs") {
    return findConfigFile(path.lexically_relative("configs"));
  }
  return findConfigFile(path);
}

namespace {

std::string overrideValue(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  return py::str(value).cast<std::string>();
}

}  // namespace

LoadedConfig loadConfig(const std::string& name, const py::dict& overrides,
                        const std::optional<std::string>& fallback_ontology) {
  LoadedConfig config{resolveConfigPath(name), IniDocument{}, ""};
  config.doc = IniDocument::load(config.file);
  for (const auto& [key, value] : overrides) {
    odometry::applyOverride(config.doc, py::str(key).cast<std::string>() + "=" + overrideValue(value));
  }
  config.ontology = config.doc.get("dataset", "ontology").value_or(fallback_ontology.value_or("semantickitti"));
  return config;
}

}  // namespace swicp::python
