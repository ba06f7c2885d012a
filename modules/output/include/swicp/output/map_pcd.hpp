#pragma once
// The local map as a PCD file (swicp_odometry --save-map).
#include <filesystem>

#include "swicp/map/voxel_map.hpp"

namespace swicp::output {

/// Binary PCD of the map with every MapPoint field (label, probability, observations, normals ...).
void saveMapPcd(const std::filesystem::path& file, const map::VoxelMap& map);

}  // namespace swicp::output
