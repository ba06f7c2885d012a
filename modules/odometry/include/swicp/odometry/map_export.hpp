#pragma once
#include <filesystem>

#include "swicp/map/voxel_map.hpp"

namespace swicp::odometry {

/// Binary PCD of the map with every MapPoint field (label, probability, observations, normals ...).
void saveMapPcd(const std::filesystem::path& file, const map::VoxelMap& map);

}  // namespace swicp::odometry
