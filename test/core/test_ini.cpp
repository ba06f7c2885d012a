#include <gtest/gtest.h>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"

namespace {

using swicp::IniDocument;

TEST(Ini, ParsesSectionsKeysAndRemembersLines) {
  const auto doc = IniDocument::parse(
      "top = 1\n# comment\n[odometry]\n voxel_size = 0.5 \n; other\n[stage.a]\nplugin = x\n", "mem.ini");
  EXPECT_EQ(doc.get("", "top"), "1");
  EXPECT_DOUBLE_EQ(doc.getDouble("odometry", "voxel_size", 0.0), 0.5);
  ASSERT_NE(doc.section("stage.a"), nullptr);
  EXPECT_EQ(doc.section("stage.a")->entries.at(0).line, 7U);
  EXPECT_FALSE(doc.get("odometry", "missing").has_value());
}

TEST(Ini, BadNumberNamesFileLineAndKey) {
  const auto doc = IniDocument::parse("[odometry]\nvoxel_size = 0.5m\n", "cfg.ini");
  try {
    (void)doc.getDouble("odometry", "voxel_size", 1.0);
    FAIL() << "expected an error";
  } catch (const swicp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.ini:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("voxel_size"), std::string::npos) << e.what();
  }
}

TEST(Ini, RejectsNanInfAndDuplicates) {
  EXPECT_THROW((void)swicp::parseFiniteDouble("nan", "x"), swicp::Error);
  EXPECT_THROW((void)swicp::parseFiniteDouble("inf", "x"), swicp::Error);
  EXPECT_THROW((void)swicp::parseFiniteDouble("", "x"), swicp::Error);
  EXPECT_THROW(IniDocument::parse("[a]\nk=1\nk=2\n", "d.ini"), swicp::Error);
  EXPECT_THROW(IniDocument::parse("[a]\n[a]\n", "d.ini"), swicp::Error);
  EXPECT_THROW(IniDocument::parse("[a\n", "d.ini"), swicp::Error);
  EXPECT_THROW(IniDocument::parse("novalue\n", "d.ini"), swicp::Error);
}

TEST(Ini, OverridesReplaceOrAdd) {
  auto doc = IniDocument::parse("[a]\nk = 1\n", "o.ini");
  doc.set("a", "k", "2");
  doc.set("b", "j", "3");
  EXPECT_EQ(doc.getInt("a", "k", 0), 2);
  EXPECT_EQ(doc.getInt("b", "j", 0), 3);
}

}  // namespace
