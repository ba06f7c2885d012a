#pragma once
// Settings of the world-frame local map, read from the [map] section of a config file.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swicp {
class IniDocument;
struct ConfigKey;
template <typename Settings>
class KeyTable;
}  // namespace swicp

namespace swicp::map {

struct VoxelMapConfig {
  /// Edge of the cubic voxels the map is hashed into (m).
  double voxel_size = 1.0;
  /// A voxel stops accepting new points once it holds this many.
  std::size_t max_points_per_voxel = 20;
  /// A scan point closer than this to an existing map point is not added; it re-observes that point (m).
  double min_spacing = 0.2;
  /// A scan point within this distance of a map point counts as a re-observation of the nearest one,
  /// whether or not it is added itself (m). Must lie in [min_spacing, voxel_size].
  double reobservation_radius = 0.5;
  /// removeFarFrom() drops every point farther than this from the given centre (m).
  double max_radius = 100.0;
  /// Normals come from a PCA over the k nearest map points (the point itself included) ...
  std::size_t normal_neighbours = 10;
  /// ... found within this radius (m) ...
  double normal_radius = 1.0;
  /// ... and a point with fewer neighbours than this gets normal 0 and planarity 0 (no normal).
  std::size_t min_normal_neighbours = 5;
  /// A point that has a normal is re-estimated only after this many map points have been added to (or
  /// removed from) its k-neighbourhood since its last estimate; 1 = after every change. A point without a
  /// normal is re-estimated after every change. Bounds the staleness of a normal while skipping most of
  /// the PCAs a dense, steadily re-observed map would otherwise repeat every frame (docs/performance.md).
  std::size_t normal_refresh_changes = 3;
  /// Normals are estimated when something first needs them (VoxelMap::updateNormals, which the
  /// correspondence search calls for the points it matched) rather than by every insert: most points
  /// whose neighbourhood changed are never matched before it changes again (docs/performance.md).
  /// false: every insert and removal re-estimates the changed points at once, so points() always
  /// carries current normals.
  bool lazy_normals = true;

  /// Throws swicp::Error "map.<key> = <value> ..." for the first value out of its range.
  void validate() const;

  /// Reads the [map] section (all keys optional; defaults above). Unknown keys and bad values throw
  /// swicp::Error "<file>:<line>: map.<key> ..." (with a suggestion for a misspelt key).
  static VoxelMapConfig fromIni(const IniDocument& doc);

  /// Every key fromIni() accepts, with its default, range and meaning.
  static std::vector<ConfigKey> keys();
  /// The [map] rows of the configuration's key table (swicp/core/key_table.hpp).
  static const KeyTable<VoxelMapConfig>& table();
};

}  // namespace swicp::map
