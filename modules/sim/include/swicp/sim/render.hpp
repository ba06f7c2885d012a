#pragma once
// Top-down pictures of a scan coloured by class: PNG (zlib-compressed, rasterised) or SVG (vector,
// subsampled so the file stays small). The colour of each class follows the datasets' own palettes
// loosely (road magenta, vegetation green, buildings orange-brown, cars blue...).
#include <array>
#include <cstdint>
#include <filesystem>

#include <pcl/point_cloud.h>

#include "swicp/core/point_types.hpp"

namespace swicp::sim {

struct RenderOptions {
  double half_extent = 50.0;  // metres shown either side of the sensor
  int pixels = 800;           // image side (PNG)
  std::size_t max_svg_points = 20000;
  std::string ontology = "semantickitti";
};

/// Colour of a raw class id in an ontology (unknown ids grey).
std::array<std::uint8_t, 3> classColour(const std::string& ontology, std::uint32_t id);
/// Writes `path` as PNG or SVG by its extension; throws Error for other extensions or I/O failure.
void renderTopDown(const std::filesystem::path& path, const pcl::PointCloud<swicp::ScanPoint>& scan,
                   const RenderOptions& options);

}  // namespace swicp::sim
