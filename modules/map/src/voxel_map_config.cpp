#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include "swicp/core/error.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/spelling.hpp"
#include "swicp/map/voxel_map_config.hpp"

namespace swicp::map {
namespace {

std::string show(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

/// One key: how to parse it into the config and how to check the result (empty = fine).
struct KeySpec {
  ConfigKeyDoc doc;
  std::function<void(VoxelMapConfig&, const std::string& text, const std::string& where)> parse;
  std::function<std::string(const VoxelMapConfig&)> check;
};

std::size_t parseCount(const std::string& text, const std::string& where) {
  const long v = parseInteger(text, where);
  if (v < 0) throw Error(where + ": must not be negative (got " + text + ")");
  return static_cast<std::size_t>(v);
}

const std::vector<KeySpec>& specs() {
  static const std::vector<KeySpec> table = [] {
    const VoxelMapConfig d;
    std::vector<KeySpec> t;
    t.push_back(
        {{"voxel_size", show(d.voxel_size), "voxel edge of the map hash (m)"},
         [](VoxelMapConfig& c, const std::string& s, const std::string& w) { c.voxel_size = parseFiniteDouble(s, w); },
         [](const VoxelMapConfig& c) {
           return c.voxel_size >= 0.01 && c.voxel_size <= 100.0
                      ? std::string{}
                      : "must lie in [0.01, 100] m (got " + show(c.voxel_size) + ")";
         }});
    t.push_back(
        {{"max_points_per_voxel", std::to_string(d.max_points_per_voxel), "a voxel accepts no points beyond this"},
         [](VoxelMapConfig& c, const std::string& s, const std::string& w) {
           c.max_points_per_voxel = parseCount(s, w);
         },
         [](const VoxelMapConfig& c) {
           return c.max_points_per_voxel >= 1 && c.max_points_per_voxel <= 10000
                      ? std::string{}
                      : "must lie in [1, 10000] (got " + std::to_string(c.max_points_per_voxel) + ")";
         }});
    t.push_back(
        {{"min_spacing", show(d.min_spacing), "scan points closer than this to a map point are not added (m)"},
         [](VoxelMapConfig& c, const std::string& s, const std::string& w) { c.min_spacing = parseFiniteDouble(s, w); },
         [](const VoxelMapConfig& c) {
           return c.min_spacing >= 0.0 && c.min_spacing <= c.voxel_size
                      ? std::string{}
                      : "must lie in [0, voxel_size = " + show(c.voxel_size) + "] m (got " + show(c.min_spacing) + ")";
         }});
    t.push_back({{"reobservation_radius", show(d.reobservation_radius),
                  "a scan point this close to a map point re-observes it (stability count, label vote) (m)"},
                 [](VoxelMapConfig& c, const std::string& s, const std::string& w) {
                   c.reobservation_radius = parseFiniteDouble(s, w);
                 },
                 [](const VoxelMapConfig& c) {
                   return c.reobservation_radius >= c.min_spacing && c.reobservation_radius <= c.voxel_size
                              ? std::string{}
                              : "must lie in [min_spacing, voxel_size] = [" + show(c.min_spacing) + ", " +
                                    show(c.voxel_size) + "] m (got " + show(c.reobservation_radius) + ")";
                 }});
    t.push_back(
        {{"max_radius", show(d.max_radius), "points farther than this from the current pose are dropped (m)"},
         [](VoxelMapConfig& c, const std::string& s, const std::string& w) { c.max_radius = parseFiniteDouble(s, w); },
         [](const VoxelMapConfig& c) {
           return c.max_radius > 0.0 && c.max_radius <= 1e5 ? std::string{}
                                                            : "must lie in (0, 1e5] m (got " + show(c.max_radius) + ")";
         }});
    t.push_back(
        {{"normal_neighbours", std::to_string(d.normal_neighbours), "k of the k-nearest-neighbour PCA for normals"},
         [](VoxelMapConfig& c, const std::string& s, const std::string& w) { c.normal_neighbours = parseCount(s, w); },
         [](const VoxelMapConfig& c) {
           return c.normal_neighbours >= 3 && c.normal_neighbours <= 200
                      ? std::string{}
                      : "must lie in [3, 200] (got " + std::to_string(c.normal_neighbours) + ")";
         }});
    t.push_back({{"normal_radius", show(d.normal_radius), "normal neighbours are searched within this radius (m)"},
                 [](VoxelMapConfig& c, const std::string& s, const std::string& w) {
                   c.normal_radius = parseFiniteDouble(s, w);
                 },
                 [](const VoxelMapConfig& c) {
                   return c.normal_radius > 0.0 && c.normal_radius <= 3.0 * c.voxel_size
                              ? std::string{}
                              : "must lie in (0, 3 * voxel_size = " + show(3.0 * c.voxel_size) + "] m (got " +
                                    show(c.normal_radius) + ")";
                 }});
    t.push_back({{"min_normal_neighbours", std::to_string(d.min_normal_neighbours),
                  "points with fewer neighbours get no normal (normal 0, planarity 0)"},
                 [](VoxelMapConfig& c, const std::string& s, const std::string& w) {
                   c.min_normal_neighbours = parseCount(s, w);
                 },
                 [](const VoxelMapConfig& c) {
                   return c.min_normal_neighbours >= 3 && c.min_normal_neighbours <= c.normal_neighbours
                              ? std::string{}
                              : "must lie in [3, normal_neighbours = " + std::to_string(c.normal_neighbours) +
                                    "] (got " + std::to_string(c.min_normal_neighbours) + ")";
                 }});
    t.push_back({{"normal_refresh_changes", std::to_string(d.normal_refresh_changes),
                  "a point with a normal is re-estimated once this many neighbours changed since its last estimate"},
                 [](VoxelMapConfig& c, const std::string& s, const std::string& w) {
                   c.normal_refresh_changes = parseCount(s, w);
                 },
                 [](const VoxelMapConfig& c) {
                   return c.normal_refresh_changes >= 1 && c.normal_refresh_changes <= c.normal_neighbours
                              ? std::string{}
                              : "must lie in [1, normal_neighbours = " + std::to_string(c.normal_neighbours) +
                                    "] (got " + std::to_string(c.normal_refresh_changes) + ")";
                 }});
    return t;
  }();
  return table;
}

const KeySpec* findSpec(const std::string& name) {
  for (const auto& s : specs()) {
    if (s.doc.name == name) return &s;
  }
  return nullptr;
}

std::vector<std::string> keyNames() {
  std::vector<std::string> names;
  for (const auto& s : specs()) names.push_back(s.doc.name);
  return names;
}

}  // namespace

void VoxelMapConfig::validate() const {
  for (const auto& s : specs()) {
    const std::string problem = s.check(*this);
    if (!problem.empty()) throw Error("[map] " + s.doc.name + ": " + problem);
  }
}

VoxelMapConfig VoxelMapConfig::fromIni(const IniDocument& doc, const std::string& section) {
  VoxelMapConfig config;
  const IniSection* found = doc.section(section);
  if (found == nullptr) return config;
  const std::string prefix = "[" + section + "] ";
  for (const auto& entry : found->entries) {
    const KeySpec* spec = findSpec(entry.key);
    if (spec == nullptr) {
      const std::string guess = closestMatch(entry.key, keyNames());
      failAtLine(doc.path(), entry.line,
                 prefix + "unknown key '" + entry.key + "'" + (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
    }
    const std::string where = doc.path().string() + ":" + std::to_string(entry.line) + ": " + prefix + entry.key;
    spec->parse(config, entry.value, where);
  }
  // Checks run after all keys are read because some bounds depend on other keys.
  for (const auto& spec : specs()) {
    const std::string problem = spec.check(config);
    if (problem.empty()) continue;
    const IniEntry* entry = found->find(spec.doc.name);
    const std::size_t line = entry != nullptr ? entry->line : found->line;
    failAtLine(doc.path(), line, prefix + spec.doc.name + ": " + problem);
  }
  return config;
}

const std::vector<ConfigKeyDoc>& VoxelMapConfig::keys() {
  static const std::vector<ConfigKeyDoc> docs = [] {
    std::vector<ConfigKeyDoc> d;
    for (const auto& s : specs()) d.push_back(s.doc);
    return d;
  }();
  return docs;
}

}  // namespace swicp::map
