#include <gtest/gtest.h>

#include <cmath>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/core/key_table.hpp"
#include "swicp/map/voxel_map.hpp"

namespace swicp::map {
namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(VoxelMapConfig, DefaultsAreValid) { EXPECT_NO_THROW(VoxelMapConfig{}.validate()); }

TEST(VoxelMapConfig, BadValuesNameTheKey) {
  VoxelMapConfig c;
  c.voxel_size = -1.0;
  EXPECT_NE(errorOf([&] { c.validate(); }).find("voxel_size"), std::string::npos);
  c = {};
  c.max_points_per_voxel = 0;
  EXPECT_NE(errorOf([&] { c.validate(); }).find("max_points_per_voxel"), std::string::npos);
  c = {};
  c.min_spacing = 2.0;  // larger than the voxel
  EXPECT_NE(errorOf([&] { c.validate(); }).find("min_spacing"), std::string::npos);
  c = {};
  c.min_normal_neighbours = 11;  // more than normal_neighbours = 10
  EXPECT_NE(errorOf([&] { c.validate(); }).find("min_normal_neighbours"), std::string::npos);
  c = {};
  c.voxel_size = std::nan("");  // built in code: no parser rejected it
  EXPECT_NE(errorOf([&] { c.validate(); }).find("voxel_size"), std::string::npos);
  c = {};
  c.reobservation_radius = 0.05;  // below min_spacing
  EXPECT_NE(errorOf([&] { c.validate(); }).find("reobservation_radius"), std::string::npos);
  EXPECT_THROW(VoxelMap{c}, Error);
}

TEST(VoxelMapConfig, ReadsIniSection) {
  const auto doc = IniDocument::parse(
      "[map]\nvoxel_size = 0.5\nmax_points_per_voxel = 7\nmin_spacing = 0.05\n"
      "reobservation_radius = 0.25\n",
      "test.ini");
  const VoxelMapConfig c = VoxelMapConfig::fromIni(doc);
  EXPECT_DOUBLE_EQ(c.voxel_size, 0.5);
  EXPECT_EQ(c.max_points_per_voxel, 7U);
  EXPECT_DOUBLE_EQ(c.min_spacing, 0.05);
  EXPECT_DOUBLE_EQ(c.max_radius, VoxelMapConfig{}.max_radius);
}

TEST(VoxelMapConfig, UnknownKeyIsAnErrorWithLineAndSuggestion) {
  const auto doc = IniDocument::parse("[map]\nvoxel_size = 0.5\nvoxl_size = 1\n", "test.ini");
  const std::string message = errorOf([&] { (void)VoxelMapConfig::fromIni(doc); });
  EXPECT_NE(message.find("test.ini:3"), std::string::npos) << message;
  EXPECT_NE(message.find("'voxl_size'"), std::string::npos) << message;
  EXPECT_NE(message.find("did you mean 'voxel_size'"), std::string::npos) << message;
}

TEST(VoxelMapConfig, BadValueReportsItsLine) {
  const auto doc = IniDocument::parse("[map]\n\nmax_radius = -5\n", "test.ini");
  const std::string message = errorOf([&] { (void)VoxelMapConfig::fromIni(doc); });
  EXPECT_NE(message.find("test.ini:3"), std::string::npos) << message;
  EXPECT_NE(message.find("max_radius"), std::string::npos) << message;
  const auto text = IniDocument::parse("[map]\nnormal_neighbours = many\n", "test.ini");
  EXPECT_NE(errorOf([&] { (void)VoxelMapConfig::fromIni(text); }).find("test.ini:2"), std::string::npos);
}

TEST(VoxelMapConfig, KeysDocumentEveryAcceptedKey) {
  for (const auto& key : VoxelMapConfig::keys()) {
    auto doc = IniDocument::parse("[map]\n", "k.ini");
    doc.set("map", key.key, key.default_value);
    EXPECT_NO_THROW((void)VoxelMapConfig::fromIni(doc)) << key.name();
    EXPECT_FALSE(key.doc.empty()) << key.name();
  }
}

}  // namespace
}  // namespace swicp::map
