#include "swicp/weighting/plugin_loader.hpp"

#include <dlfcn.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <iostream>
#include <set>
#include <string_view>

#include "swicp/core/paths.hpp"

namespace swicp {
namespace fs = std::filesystem;
using Kind = WeightError::Kind;

namespace {

std::atomic<bool> g_verbose{false};

constexpr std::string_view kPrefixes[] = {"libswicp_plugin_", "swicp_plugin_"};
constexpr std::string_view kSuffix = ".so";

bool envVerbose() {
  const char* env = std::getenv("SWICP_VERBOSE");
  return env != nullptr && std::string_view(env) != "" && std::string_view(env) != "0";
}

std::string joinPaths(const std::vector<fs::path>& dirs) {
  std::string text;
  for (const auto& dir : dirs) text += (text.empty() ? "" : ", ") + dir.string();
  return text.empty() ? "(no directories)" : text;
}

std::string join(const std::vector<std::string>& words) {
  std::string text;
  for (const auto& word : words) text += (text.empty() ? "" : ", ") + word;
  return text.empty() ? "none" : text;
}

/// dlopen's own message (already names the file and the unresolved symbol).
std::string lastDlError() {
  const char* message = dlerror();
  return message != nullptr ? message : "unknown dlopen error";
}

void checkDescriptor(const fs::path& file, const swicp_weight_plugin_descriptor* d, const std::string& expected) {
  const std::string where = file.string() + ": ";
  if (d == nullptr) throw WeightError(Kind::abi_mismatch, where + "entry point returned no descriptor");
  if (d->abi_version != SWICP_WEIGHT_ABI_VERSION) {
    throw WeightError(Kind::abi_mismatch, where + "plugin ABI version " + std::to_string(d->abi_version) +
                                              ", expected " + std::to_string(SWICP_WEIGHT_ABI_VERSION));
  }
  // A newer plugin may have appended fields; a smaller descriptor than the first v1 layout lacks what we
  // call. Fields appended since (report) are read only when struct_size covers them: reportOf().
  if (d->struct_size < kFirstDescriptorSize) {
    throw WeightError(Kind::abi_mismatch, where + "descriptor struct_size " + std::to_string(d->struct_size) +
                                              ", expected at least " + std::to_string(kFirstDescriptorSize));
  }
  if (d->name == nullptr || d->create == nullptr || d->destroy == nullptr || d->compute == nullptr ||
      (d->param_count > 0 && d->params == nullptr)) {
    throw WeightError(Kind::abi_mismatch, where + "descriptor lacks name, create, destroy, compute or params");
  }
  if (!expected.empty() && expected != d->name) {
    throw WeightError(Kind::abi_mismatch,
                      where + "file provides plugin '" + d->name + "', expected '" + expected + "'");
  }
}

}  // namespace

void setPluginVerbose(bool verbose) { g_verbose = verbose; }
bool pluginVerbose() { return g_verbose || envVerbose(); }

void requireNotWorldWritable(const fs::path& file) {
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(file, ec);
  const fs::path real_file = ec ? file : resolved;
  for (const fs::path& path : {file, file.parent_path(), real_file, real_file.parent_path()}) {
    struct stat info {};
    if (path.empty() || ::stat(path.c_str(), &info) != 0) continue;
    if ((info.st_mode & S_IWOTH) != 0) {
      throw WeightError(Kind::insecure, path.string() + ": refusing to load plugin " + file.string() + ": " +
                                            (S_ISDIR(info.st_mode) ? "directory" : "file") +
                                            " is world-writable (chmod o-w)");
    }
  }
}

PluginLibrary::PluginLibrary(fs::path file, void* handle, const swicp_weight_plugin_descriptor* descriptor)
    : file_(std::move(file)), handle_(handle), descriptor_(descriptor) {}

PluginLibrary::~PluginLibrary() {
  if (handle_ != nullptr) dlclose(handle_);
}

std::shared_ptr<PluginLibrary> PluginLibrary::open(const fs::path& file, const std::string& expected_name) {
  requireNotWorldWritable(file);
  // RTLD_LOCAL: every plugin exports the same entry-point name; RTLD_NOW: unresolved symbols fail here.
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw WeightError(Kind::load_failed, file.string() + ": cannot load: " + lastDlError());
  dlerror();
  void* symbol = dlsym(handle, SWICP_WEIGHT_PLUGIN_SYMBOL);
  if (symbol == nullptr) {
    dlclose(handle);
    throw WeightError(Kind::missing_symbol, file.string() + ": not a swicp weight plugin: symbol " +
                                                SWICP_WEIGHT_PLUGIN_SYMBOL + " not found (ABI v" +
                                                std::to_string(SWICP_WEIGHT_ABI_VERSION) + " expected)");
  }
  const auto entry = reinterpret_cast<swicp_weight_plugin_entry>(symbol);
  const swicp_weight_plugin_descriptor* descriptor = entry();
  try {
    checkDescriptor(file, descriptor, expected_name);
  } catch (...) {
    dlclose(handle);
    throw;
  }
  if (pluginVerbose()) {
    std::cerr << "swicp: loaded weight plugin '" << descriptor->name << "' " << descriptor->version << " from "
              << file.string() << " (" << (descriptor->compiler_abi ? descriptor->compiler_abi : "?") << ")\n";
  }
  return std::shared_ptr<PluginLibrary>(new PluginLibrary(file, handle, descriptor));
}

void PolicyDeleter::operator()(swicp_weight_policy* policy) const {
  if (policy != nullptr && library) library->descriptor().destroy(policy);
}

PolicyPtr createPolicy(const std::shared_ptr<const PluginLibrary>& library, const swicp_create_args& args) {
  char error[SWICP_WEIGHT_ERROR_SIZE] = {0};
  swicp_weight_policy* policy = library->descriptor().create(&args, error, sizeof(error));
  if (policy == nullptr) {
    throw WeightError(Kind::create_failed, library->file().string() + ": plugin '" + library->descriptor().name +
                                               "' failed to create: " + (error[0] ? error : "no message"));
  }
  return PolicyPtr(policy, PolicyDeleter{library});
}

std::vector<std::string> pluginFileNames(const std::string& name) {
  std::vector<std::string> names;
  for (const auto prefix : kPrefixes) names.push_back(std::string(prefix) + name + std::string(kSuffix));
  return names;
}

std::vector<fs::path> pluginSearchPath(const std::vector<fs::path>& first_dirs) {
  std::vector<fs::path> dirs = first_dirs;
  if (const char* env = std::getenv("SWICP_PLUGIN_PATH"); env != nullptr) {
    std::string_view rest(env);
    while (!rest.empty()) {
      const std::size_t colon = std::min(rest.find(':'), rest.size());
      const fs::path entry(rest.substr(0, colon));
      rest.remove_prefix(std::min(colon + 1, rest.size()));
      if (entry.empty()) continue;  // "a::b" must not mean the current directory
      if (entry.is_relative()) {
        throw WeightError(Kind::bad_parameter,
                          "SWICP_PLUGIN_PATH: entry '" + entry.string() + "' is relative; use absolute directories");
      }
      dirs.push_back(entry);
    }
  }
  for (const auto& dir : builtinPluginDirs()) dirs.push_back(dir);
  return dirs;
}

std::vector<std::string> listPlugins(const std::vector<fs::path>& dirs) {
  std::set<std::string> names;
  for (const auto& dir : dirs) {
    std::error_code ec;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      if (file.size() <= kSuffix.size() || !file.ends_with(kSuffix)) continue;
      for (const auto prefix : kPrefixes) {
        if (file.starts_with(prefix) && file.size() > prefix.size() + kSuffix.size()) {
          names.insert(file.substr(prefix.size(), file.size() - prefix.size() - kSuffix.size()));
          break;
        }
      }
    }
  }
  return {names.begin(), names.end()};
}

fs::path findPlugin(const std::string& name, const std::vector<fs::path>& search_path) {
  std::error_code ec;
  if (name.find('/') != std::string::npos) {
    if (fs::is_regular_file(name, ec)) return name;
    throw WeightError(Kind::not_found, name + ": plugin file not found");
  }
  for (const auto& dir : search_path) {
    for (const auto& file : pluginFileNames(name)) {
      if (fs::is_regular_file(dir / file, ec)) return dir / file;
    }
  }
  throw WeightError(Kind::not_found, "weight plugin '" + name + "' not found (looked for " +
                                         pluginFileNames(name).front() + " in " + joinPaths(search_path) +
                                         "; plugins there: " + join(listPlugins(search_path)) + ")");
}

}  // namespace swicp
