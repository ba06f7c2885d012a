#pragma once
// Integer voxel coordinates and their hash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <tuple>

namespace swicp::map {

struct VoxelKey {
  std::int32_t x = 0;
  std::int32_t y = 0;
  std::int32_t z = 0;

  friend bool operator==(const VoxelKey&, const VoxelKey&) = default;
  friend bool operator<(const VoxelKey& a, const VoxelKey& b) {
    return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z);
  }
};

/// floor(p / voxel_size) per axis; callers only pass finite coordinates.
inline VoxelKey voxelOf(float x, float y, float z, float inverse_voxel_size) {
  return {static_cast<std::int32_t>(std::floor(x * inverse_voxel_size)),
          static_cast<std::int32_t>(std::floor(y * inverse_voxel_size)),
          static_cast<std::int32_t>(std::floor(z * inverse_voxel_size))};
}

/// Teschner et al.'s spatial hash (three large primes, xor), then a 64-bit mix so that the low bits
/// std::unordered_map uses for bucketing depend on all three coordinates.
struct VoxelKeyHash {
  std::size_t operator()(const VoxelKey& k) const noexcept {
    std::uint64_t h = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.x)) * 73856093ULL) ^
                      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.y)) * 19349669ULL) ^
                      (static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.z)) * 83492791ULL);
    h ^= h >> 33U;
    h *= 0xff51afd7ed558ccdULL;
    h ^= h >> 33U;
    return static_cast<std::size_t>(h);
  }
};

}  // namespace swicp::map
