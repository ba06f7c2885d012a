#include "swicp/map/voxel_map_config.hpp"

#include "swicp/core/key_table.hpp"

namespace swicp::map {

const KeyTable<VoxelMapConfig>& VoxelMapConfig::table() {
  using C = VoxelMapConfig;
  using key_table::Relation;
  static const KeyTable<C> keys = [] {
    KeyTable<C> t("map");
    t.number("voxel_size", &C::voxel_size, 0.01, 100.0, "voxel edge of the map hash (m)");
    t.number("max_points_per_voxel", &C::max_points_per_voxel, 1, 10000, "a voxel accepts no points beyond this");
    t.number("min_spacing", &C::min_spacing, 0.0, 100.0,
             "scan points closer than this to a map point are not added (m)")
        .relation(Relation::at_most, "voxel_size");
    t.number("reobservation_radius", &C::reobservation_radius, 0.0, 100.0,
             "a scan point this close to a map point re-observes it (stability count, label vote) (m)")
        .relation(Relation::at_least, "min_spacing")
        .relation(Relation::at_most, "voxel_size");
    t.number("max_radius", &C::max_radius, 0.0, 1e5, "points farther than this from the current pose are dropped (m)",
             /*low_open=*/true);
    t.number("normal_neighbours", &C::normal_neighbours, 3, 200, "k of the k-nearest-neighbour PCA for normals");
    t.number("normal_radius", &C::normal_radius, 0.0, 300.0, "normal neighbours are searched within this radius (m)",
             /*low_open=*/true)
        .relation(Relation::at_most, "voxel_size", 3.0);
    t.number("min_normal_neighbours", &C::min_normal_neighbours, 3, 200,
             "points with fewer neighbours get no normal (normal 0, planarity 0)")
        .relation(Relation::at_most, "normal_neighbours");
    t.number("normal_refresh_changes", &C::normal_refresh_changes, 1, 200,
             "a point with a normal is re-estimated once this many neighbours changed since its last estimate")
        .relation(Relation::at_most, "normal_neighbours");
    t.flag("lazy_normals", &C::lazy_normals,
           "normals are estimated when a correspondence first needs them, not by every insert (false: at once)");
    return t;
  }();
  return keys;
}

void VoxelMapConfig::validate() const { table().validate(*this); }

VoxelMapConfig VoxelMapConfig::fromIni(const IniDocument& doc) {
  VoxelMapConfig config;
  table().parse(doc, config);
  return config;
}

std::vector<ConfigKey> VoxelMapConfig::keys() { return table().keys(); }

}  // namespace swicp::map
