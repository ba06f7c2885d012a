#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "swicp/core/error.hpp"
#include "swicp/odometry/config.hpp"

namespace {

using swicp::IniDocument;
using swicp::odometry::applyOverride;
using swicp::odometry::configKeys;
using swicp::odometry::parseConfig;

std::string errorOf(const std::string& text) {
  try {
    (void)parseConfig(IniDocument::parse(text, "cfg.ini"));
  } catch (const swicp::Error& e) {
    return e.what();
  }
  return "";
}

TEST(OdometryConfig, EmptyDocumentGivesDefaults) {
  const auto config = parseConfig(IniDocument::parse("", "cfg.ini"));
  const swicp::odometry::OdometryConfig defaults;
  EXPECT_EQ(config.odometry.max_range, defaults.odometry.max_range);
  EXPECT_EQ(config.map.voxel_size, defaults.map.voxel_size);
  EXPECT_EQ(config.registration.max_iterations, defaults.registration.max_iterations);
}

TEST(OdometryConfig, ParsesEveryKind) {
  const auto config = parseConfig(IniDocument::parse(
      "[odometry]\nmax_range = 80\ndeskew = false\nmin_points = 42\n[map]\nmax_radius = 50\n[registration]\n"
      "max_iterations = 7\n[pipeline]\nstages = a\n[stage.a]\nanything = 1\n[dataset]\nontology = rellis3d\n",
      "cfg.ini"));
  EXPECT_DOUBLE_EQ(config.odometry.max_range, 80.0);
  EXPECT_FALSE(config.odometry.deskew);
  EXPECT_EQ(config.odometry.min_points, 42);
  EXPECT_DOUBLE_EQ(config.map.max_radius, 50.0);
  EXPECT_EQ(config.registration.max_iterations, 7);
}

TEST(OdometryConfig, UnknownKeyNamesLineAndSuggests) {
  const std::string message = errorOf("[odometry]\n\nmax_rang = 80\n");
  EXPECT_NE(message.find("cfg.ini:3"), std::string::npos) << message;
  EXPECT_NE(message.find("odometry.max_rang"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'max_range'"), std::string::npos) << message;
}

TEST(OdometryConfig, UnknownSectionSuggests) {
  const std::string message = errorOf("[odometri]\nmax_range = 80\n");
  EXPECT_NE(message.find("unknown section [odometri]"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean [odometry]"), std::string::npos) << message;
}

TEST(OdometryConfig, OutOfRangeAndBadNumbersAreErrors) {
  EXPECT_NE(errorOf("[odometry]\nmax_range = -1\n").find("out of range"), std::string::npos);
  EXPECT_NE(errorOf("[map]\nvoxel_size = -1\n").find("map.voxel_size = -1 is out of range [0.01, 100]"),
            std::string::npos);
  EXPECT_NE(errorOf("[map]\nvoxel_size = nan\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(errorOf("[registration]\nmax_iterations = 2.5\n").find("not an integer"), std::string::npos);
  EXPECT_NE(errorOf("[odometry]\ndeskew = maybe\n").find("not a boolean"), std::string::npos);
}

TEST(OdometryConfig, InconsistentCombinationsAreErrors) {
  EXPECT_NE(errorOf("[odometry]\nmin_range = 10\nmax_range = 5\n").find("min_range"), std::string::npos);
  EXPECT_NE(errorOf("[odometry]\nmap_voxel_size = 2\nregistration_voxel_size = 1\n").find("registration_voxel_size"),
            std::string::npos);
}

TEST(OdometryConfig, OverridesWinAndAreNamedInErrors) {
  auto doc = IniDocument::parse("[odometry]\nmax_range = 80\n", "cfg.ini");
  applyOverride(doc, "odometry.max_range=60");
  applyOverride(doc, "stage.class_weight.category.vehicle = 0.2");
  EXPECT_DOUBLE_EQ(parseConfig(doc).odometry.max_range, 60.0);
  EXPECT_EQ(doc.get("stage.class_weight", "category.vehicle"), "0.2");
  applyOverride(doc, "map.max_radius=0");
  try {
    (void)parseConfig(doc);
    FAIL();
  } catch (const swicp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_radius"), std::string::npos) << e.what();
  }
  EXPECT_THROW(applyOverride(doc, "radius=3"), swicp::Error);
  EXPECT_THROW(applyOverride(doc, "map.radius"), swicp::Error);
}

TEST(OdometryConfig, KeyTableDefaultsParseBack) {
  // Writing every documented default into a file must reproduce the built-in defaults exactly.
  std::string text;
  std::string section;
  std::set<std::string> names;
  for (const auto& key : configKeys()) {
    if (key.section != section) text += "[" + (section = key.section) + "]\n";
    text += key.key + " = " + key.default_value + "\n";
    EXPECT_TRUE(names.insert(key.name()).second) << "duplicate key " << key.name();
    EXPECT_FALSE(key.doc.empty()) << key.name();
  }
  const auto parsed = parseConfig(IniDocument::parse(text, "defaults.ini"));
  const swicp::odometry::OdometryConfig defaults;
  EXPECT_EQ(parsed.odometry.min_threshold, defaults.odometry.min_threshold);
  EXPECT_EQ(parsed.registration.translation_epsilon, defaults.registration.translation_epsilon);
}

TEST(OdometryConfig, EveryKeyIsDocumentedInConfigMd) {
  std::ifstream in(std::string(SWICP_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in) << "docs/config.md missing";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const auto section_start = doc.find("## Odometry, map and registration keys");
  ASSERT_NE(section_start, std::string::npos);
  const std::string section = doc.substr(section_start);
  for (const auto& key : configKeys()) {
    EXPECT_NE(section.find(key.markdownRow()), std::string::npos)
        << "docs/config.md lacks or misstates (swicp_odometry --config-markdown): " << key.markdownRow();
  }
}

}  // namespace
