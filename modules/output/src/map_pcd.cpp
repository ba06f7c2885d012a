// The only translation unit that instantiates PCL's PCD writer for MapPoint (costly to compile).
#include "swicp/output/map_pcd.hpp"

#include <pcl/io/pcd_io.h>

#include "swicp/core/error.hpp"

namespace swicp::output {

void saveMapPcd(const std::filesystem::path& file, const map::VoxelMap& map) {
  const auto cloud = map.exportCloud();
  if (cloud.empty()) fail(file, "the map is empty; nothing to save");
  pcl::PCDWriter writer;
  if (writer.writeBinary(file.string(), cloud) != 0) fail(file, "cannot write map");
}

}  // namespace swicp::output
