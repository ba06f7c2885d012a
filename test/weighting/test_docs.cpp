// docs/config.md's plugin tables are generated from the plugins' param docs; this fails on drift.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "docs_plugins.hpp"

namespace swicp::test {
namespace {

TEST(PluginDocs, ConfigMarkdownMatchesThePluginsParamDocs) {
  std::ifstream in(std::string(SWICP_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md missing";
  std::stringstream text;
  text << in.rdbuf();
  const std::string generated = renderBuiltinPluginDocs();
  EXPECT_EQ(generatedSection(text.str()), generated)
      << "docs/config.md is out of date: run build/<dir>/test/weighting/swicp_plugin_docs --write docs/config.md";
  for (const char* name : kBuiltinPlugins) EXPECT_NE(generated.find(std::string("### `") + name), std::string::npos);
}

}  // namespace
}  // namespace swicp::test
