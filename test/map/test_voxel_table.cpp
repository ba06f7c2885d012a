#include <gtest/gtest.h>

#include <map>
#include <random>

#include "swicp/map/voxel_table.hpp"

namespace swicp::map {
namespace {

// The table against std::map under random inserts and erases over a small key range, so probe runs
// collide, wrap around the slot array and get shifted back by erase.
TEST(VoxelTable, AgreesWithStdMapUnderRandomInsertAndErase) {
  VoxelTable<int> table;
  std::map<VoxelKey, int> reference;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> coordinate(-6, 6);
  for (int step = 0; step < 20000; ++step) {
    const VoxelKey key{coordinate(rng), coordinate(rng), coordinate(rng)};
    if (rng() % 3 == 0) {
      table.erase(key);
      reference.erase(key);
    } else {
      table[key] += step;
      reference[key] += step;
    }
    ASSERT_EQ(table.size(), reference.size()) << "step " << step;
  }
  std::size_t visited = 0;
  for (const auto& [key, value] : table) {
    ASSERT_TRUE(reference.count(key) == 1);
    EXPECT_EQ(value, reference.at(key));
    ++visited;
  }
  EXPECT_EQ(visited, reference.size());
  for (const auto& [key, value] : reference) {
    const int* found = table.find(key);
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(*found, value);
  }
}

TEST(VoxelTable, FindAndEraseOnAnEmptyTable) {
  VoxelTable<int> table;
  EXPECT_EQ(table.find({1, 2, 3}), nullptr);
  table.erase({1, 2, 3});
  EXPECT_TRUE(table.empty());
  EXPECT_THROW((void)table.at({1, 2, 3}), std::out_of_range);
  EXPECT_TRUE(table.begin() == table.end());
  table[{1, 2, 3}] = 4;
  table.clear();
  EXPECT_EQ(table.find({1, 2, 3}), nullptr);
  EXPECT_TRUE(table.begin() == table.end());
}

// Reserving keeps what the table holds and makes room: the reserved count goes in without a rehash
// (the capacity stays), and a reserve below the size changes nothing.
TEST(VoxelTable, ReserveKeepsTheKeysAndMakesRoom) {
  VoxelTable<int> table;
  for (int i = 0; i < 40; ++i) table[{i, -i, 2 * i}] = i;
  table.reserve(1000);
  const std::size_t reserved = table.capacity();
  EXPECT_GE(reserved, 2000U);
  for (int i = 0; i < 40; ++i) {
    const int* found = table.find({i, -i, 2 * i});
    ASSERT_NE(found, nullptr);
    EXPECT_EQ(*found, i);
  }
  for (int i = 40; i < 1000; ++i) table[{i, -i, 2 * i}] = i;
  EXPECT_EQ(table.size(), 1000U);
  EXPECT_EQ(table.capacity(), reserved);
  table.reserve(10);
  EXPECT_EQ(table.capacity(), reserved);
  EXPECT_EQ(*table.find({999, -999, 1998}), 999);
}

}  // namespace
}  // namespace swicp::map
