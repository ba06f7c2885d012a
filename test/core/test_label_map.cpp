#include <gtest/gtest.h>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/core/label_map.hpp"

namespace {

using swicp::Category;
using swicp::LabelMap;

TEST(LabelMap, SemanticKittiHasEveryRawIdIncludingMoving) {
  const auto map = LabelMap::builtin("semantickitti");
  EXPECT_EQ(map.ontology(), "semantickitti");
  EXPECT_EQ(map.classes().size(), 34U);
  for (std::uint32_t id = 252; id <= 259; ++id) {
    ASSERT_NE(map.byId(id), nullptr) << id;
    EXPECT_TRUE(map.isMoving(id));
    EXPECT_EQ(map.categoryOf(id), Category::dynamic);
  }
  EXPECT_EQ(map.byId(50)->name, "building");
  EXPECT_EQ(map.categoryOf(40), Category::road);
  EXPECT_EQ(map.categoryOf(70), Category::vegetation);
  EXPECT_EQ(map.categoryOf(10), Category::vehicle);
  EXPECT_FALSE(map.isMoving(10));
}

TEST(LabelMap, InstanceBitsAreIgnored) {
  const auto map = LabelMap::builtin("semantickitti");
  EXPECT_EQ(map.byId((17U << 16U) | 252U)->name, "moving-car");
}

TEST(LabelMap, Rellis3dOntology) {
  const auto map = LabelMap::builtin("rellis3d");
  EXPECT_EQ(map.classes().size(), 20U);
  EXPECT_EQ(map.byName("grass")->id, 3U);
  EXPECT_EQ(map.categoryOf(3), Category::vegetation);
  EXPECT_EQ(map.categoryOf(17), Category::dynamic);
  EXPECT_EQ(map.categoryOf(12), Category::structure);
  EXPECT_EQ(map.categoryOf(9999), Category::void_);  // unknown ids never crash
}

TEST(LabelMap, SuggestsCloseNames) {
  const auto map = LabelMap::builtin("semantickitti");
  EXPECT_EQ(map.closestClassName("biulding"), "building");
  EXPECT_EQ(map.byName("biulding"), nullptr);
}

TEST(LabelMap, CategoryNamesRoundTrip) {
  for (std::size_t i = 0; i < swicp::kCategoryCount; ++i) {
    const auto c = static_cast<Category>(i);
    EXPECT_EQ(swicp::categoryFromName(swicp::categoryName(c)), c);
  }
  EXPECT_FALSE(swicp::categoryFromName("trees").has_value());
}

}  // namespace
