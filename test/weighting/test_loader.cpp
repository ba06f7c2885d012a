// Loader failures, each with its own error kind and a message a user can act on.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>
#include <optional>

#include "swicp/weighting/plugin_loader.hpp"
#include "test_batch.hpp"

namespace swicp::test {
namespace {

namespace fs = std::filesystem;
using Kind = WeightError::Kind;

fs::path testPlugin(const std::string& name) { return testPluginDir() / ("libswicp_plugin_" + name + ".so"); }

WeightError openError(const fs::path& file, const std::string& expected_name = {}) {
  try {
    PluginLibrary::open(file, expected_name);
  } catch (const WeightError& e) {
    return e;
  }
  ADD_FAILURE() << "expected " << file << " to be refused";
  return WeightError(Kind::load_failed, "");
}

bool contains(const std::string& text, const std::string& fragment) { return text.find(fragment) != std::string::npos; }

/// Restores an environment variable at scope exit.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_)
      setenv(name_, old_->c_str(), 1);
    else
      unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(PluginLoader, MissingSymbolIsReported) {
  const WeightError e = openError(testPlugin("test_no_symbol"));
  EXPECT_EQ(e.kind(), Kind::missing_symbol);
  EXPECT_TRUE(contains(e.what(), "symbol swicp_weight_plugin_v1 not found")) << e.what();
  EXPECT_TRUE(contains(e.what(), "libswicp_plugin_test_no_symbol.so")) << e.what();
}

TEST(PluginLoader, WrongAbiVersionShowsExpectedAndFound) {
  const WeightError e = openError(testPlugin("test_wrong_abi"));
  EXPECT_EQ(e.kind(), Kind::abi_mismatch);
  EXPECT_TRUE(contains(e.what(), "plugin ABI version 99, expected 1")) << e.what();
}

TEST(PluginLoader, TooSmallDescriptorShowsSizes) {
  const WeightError e = openError(testPlugin("test_small_descriptor"));
  EXPECT_EQ(e.kind(), Kind::abi_mismatch);
  EXPECT_TRUE(contains(e.what(), "descriptor struct_size 16, expected at least " +
                                     std::to_string(offsetof(swicp_weight_plugin_descriptor, report))))
      << e.what();
}

// A plugin built before `report` was appended to the descriptor still loads, and reports nothing.
TEST(PluginLoader, FirstAbi1LayoutLoadsWithoutReport) {
  const auto library = PluginLibrary::open(testPlugin("test_first_layout"));
  EXPECT_EQ(library->descriptor().struct_size, offsetof(swicp_weight_plugin_descriptor, report));
  EXPECT_EQ(swicp::reportOf(library->descriptor()), nullptr);
}

TEST(PluginLoader, FileProvidingAnotherPluginIsRefused) {
  const WeightError e = openError(testPlugin("test_wrong_name"), "test_wrong_name");
  EXPECT_EQ(e.kind(), Kind::abi_mismatch);
  EXPECT_TRUE(contains(e.what(), "provides plugin 'somebody_else', expected 'test_wrong_name'")) << e.what();
}

TEST(PluginLoader, CreateFailureCarriesThePluginsMessage) {
  const auto library = PluginLibrary::open(testPlugin("test_create_fails"));
  swicp_create_args args{};
  args.struct_size = sizeof(args);
  try {
    createPolicy(library, args);
    FAIL() << "create should fail";
  } catch (const WeightError& e) {
    EXPECT_EQ(e.kind(), Kind::create_failed);
    EXPECT_TRUE(contains(e.what(), "deliberate failure: the sensor model file is missing")) << e.what();
  }
}

TEST(PluginLoader, NotAnElfFileIsALoadFailure) {
  TempDir dir;
  const fs::path fake = dir.path() / "libswicp_plugin_fake.so";
  std::ofstream(fake) << "not a shared library\n";
  const WeightError e = openError(fake);
  EXPECT_EQ(e.kind(), Kind::load_failed);
  EXPECT_TRUE(contains(e.what(), "cannot load")) << e.what();
}

TEST(PluginLoader, NotFoundListsWhereItLookedAndWhatExists) {
  try {
    findPlugin("stabilty", {testPluginDir(), builtinPluginDir()});
    FAIL() << "should not be found";
  } catch (const WeightError& e) {
    EXPECT_EQ(e.kind(), Kind::not_found);
    const std::string message = e.what();
    EXPECT_TRUE(contains(message, "weight plugin 'stabilty' not found")) << message;
    EXPECT_TRUE(contains(message, testPluginDir().string())) << message;
    EXPECT_TRUE(contains(message, builtinPluginDir().string())) << message;
    EXPECT_TRUE(contains(message, "stability")) << message;  // what exists
    EXPECT_TRUE(contains(message, "test_constant")) << message;
  }
}

TEST(PluginLoader, SearchPathOrderConfigThenEnvThenBuiltin) {
  const ScopedEnv env("SWICP_PLUGIN_PATH", "/nonexistent/a::" + testPluginDir().string());
  const auto path = pluginSearchPath({"/first"});
  ASSERT_GE(path.size(), 4U);
  EXPECT_EQ(path[0], fs::path("/first"));
  EXPECT_EQ(path[1], fs::path("/nonexistent/a"));  // the empty entry is skipped, never "."
  EXPECT_EQ(path[2], testPluginDir());
  EXPECT_EQ(path[3], builtinPluginDir());
  EXPECT_EQ(findPlugin("test_constant", path), testPlugin("test_constant"));
}

TEST(PluginLoader, RelativeEnvEntryIsRejected) {
  const ScopedEnv env("SWICP_PLUGIN_PATH", "plugins");
  try {
    pluginSearchPath({});
    FAIL() << "relative SWICP_PLUGIN_PATH entry accepted";
  } catch (const WeightError& e) {
    EXPECT_EQ(e.kind(), Kind::bad_parameter);
    EXPECT_TRUE(contains(e.what(), "relative")) << e.what();
  }
}

TEST(PluginLoader, CurrentDirectoryIsNeverSearched) {
  TempDir dir;
  fs::copy_file(testPlugin("test_constant"), dir.path() / "libswicp_plugin_cwd_only.so");
  const fs::path old = fs::current_path();
  fs::current_path(dir.path());
  const ScopedEnv env("SWICP_PLUGIN_PATH", "");
  EXPECT_THROW(findPlugin("cwd_only", pluginSearchPath({})), WeightError);
  fs::current_path(old);
}

TEST(PluginLoader, WorldWritableFileOrDirectoryIsRefused) {
  TempDir dir;
  const fs::path copy = dir.path() / "libswicp_plugin_test_constant.so";
  fs::copy_file(testPlugin("test_constant"), copy);
  fs::permissions(copy, fs::perms::owner_all);
  EXPECT_NO_THROW(PluginLibrary::open(copy));

  fs::permissions(copy, fs::perms::others_write, fs::perm_options::add);
  WeightError e = openError(copy);
  EXPECT_EQ(e.kind(), Kind::insecure);
  EXPECT_TRUE(contains(e.what(), "file is world-writable")) << e.what();

  fs::permissions(copy, fs::perms::owner_all);
  fs::permissions(dir.path(), fs::perms::all);
  e = openError(copy);
  EXPECT_EQ(e.kind(), Kind::insecure);
  EXPECT_TRUE(contains(e.what(), "directory is world-writable")) << e.what();
}

TEST(PluginLoader, SymlinkInWorldWritableDirectoryIsRefused) {
  TempDir dir;
  fs::create_directories(dir.path() / "open");
  fs::create_symlink(testPlugin("test_constant"), dir.path() / "open" / "libswicp_plugin_test_constant.so");
  fs::permissions(dir.path() / "open", fs::perms::all);
  const WeightError e = openError(dir.path() / "open" / "libswicp_plugin_test_constant.so");
  EXPECT_EQ(e.kind(), Kind::insecure);
  EXPECT_TRUE(contains(e.what(), (dir.path() / "open").string() + ": refusing")) << e.what();
}

TEST(PluginLoader, LibraryStaysLoadedWhilePolicyLives) {
  const fs::path file = testPlugin("test_constant");
  std::optional<PolicyPtr> policy;  // optional: the deleter (and its library handle) dies with it
  {
    const auto library = PluginLibrary::open(file);
    swicp_create_args args{};
    args.struct_size = sizeof(args);
    policy.emplace(createPolicy(library, args));
  }
  // The only owner of the library is now the policy's deleter.
  void* probe = dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
  ASSERT_NE(probe, nullptr) << "library unloaded while a policy lives";
  dlclose(probe);
  BatchData batch({Correspondence{}});
  const auto view = batch.view();
  float weight = -1;
  char error[64];
  EXPECT_EQ(policy->get_deleter().library->descriptor().compute(policy->get(), &view, &weight, error, sizeof(error)),
            SWICP_OK);
  EXPECT_FLOAT_EQ(weight, 1.0F);
  policy.reset();
  EXPECT_EQ(dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD), nullptr) << "library still loaded after the last policy";
}

TEST(PluginLoader, VerbosePrintsTheLoadedFile) {
  setPluginVerbose(true);
  testing::internal::CaptureStderr();
  PluginLibrary::open(testPlugin("test_constant"));
  const std::string output = testing::internal::GetCapturedStderr();
  setPluginVerbose(false);
  EXPECT_TRUE(contains(output, "loaded weight plugin 'test_constant'")) << output;
  EXPECT_TRUE(contains(output, testPlugin("test_constant").string())) << output;
}

TEST(PluginLoader, VerboseEnvironmentVariableAlsoPrints) {
  const ScopedEnv env("SWICP_VERBOSE", "1");
  testing::internal::CaptureStderr();
  PluginLibrary::open(testPlugin("test_constant"));
  EXPECT_TRUE(contains(testing::internal::GetCapturedStderr(), testPlugin("test_constant").string()));
}

TEST(PluginLoader, ComputeExceptionDoesNotCrossTheBoundary) {
  const auto library = PluginLibrary::open(testPlugin("test_throws"));
  swicp_create_args args{};
  args.struct_size = sizeof(args);
  const PolicyPtr policy = createPolicy(library, args);
  BatchData batch({Correspondence{}});
  const auto view = batch.view();
  float weight = 0;
  char error[SWICP_WEIGHT_ERROR_SIZE] = {0};
  EXPECT_EQ(library->descriptor().compute(policy.get(), &view, &weight, error, sizeof(error)), SWICP_ERROR);
  EXPECT_STREQ(error, "deliberate compute failure");
}

}  // namespace
}  // namespace swicp::test
