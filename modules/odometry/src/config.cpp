#include "swicp/odometry/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <utility>
#include <variant>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/spelling.hpp"

namespace swicp::odometry {

namespace {

// optional: "auto" or a number
using Field = std::variant<double*, int*, bool*, std::optional<double>*, ElevationCalibration*>;

constexpr std::array<std::pair<const char*, ElevationCalibration>, 3> kCalibrationModes = {
    {{"off", ElevationCalibration::off}, {"on", ElevationCalibration::on}, {"auto", ElevationCalibration::automatic}}};

const char* calibrationModeName(ElevationCalibration mode) {
  for (const auto& [name, value] : kCalibrationModes) {
    if (value == mode) return name;
  }
  return "off";
}

/// One key: where it lives in the aggregate and the range it must fall in.
struct Binding {
  const char* section;
  const char* key;
  double min;
  double max;
  const char* doc;
  std::function<Field(OdometryConfig&)> field;
};

#define SWICP_FIELD(member) [](OdometryConfig& c) -> Field { return &c.member; }

const std::vector<Binding>& bindings() {
  static const std::vector<Binding> table = {
      {"odometry", "min_range", 0.0, 50.0, "drop returns closer than this (m), e.g. the ego vehicle",
       SWICP_FIELD(odometry.min_range)},
      {"odometry", "max_range", 1.0, 1000.0, "drop returns farther than this (m)", SWICP_FIELD(odometry.max_range)},
      {"odometry", "map_voxel_size", 0.01, 10.0,
       "voxel of the label-preserving subset inserted into the map (m); auto: 0.8 m scaled by the scan "
       "(docs/config.md)",
       SWICP_FIELD(odometry.map_voxel_size)},
      {"odometry", "registration_voxel_size", 0.01, 20.0,
       "voxel of the coarser subset that is registered (m); >= map_voxel_size; auto: 1.5 m scaled by the scan",
       SWICP_FIELD(odometry.registration_voxel_size)},
      {"odometry", "auto_reference_range", 1.0, 1000.0,
       "auto sizes: a first scan whose 90th-percentile range is below this (m) gets proportionally finer voxels",
       SWICP_FIELD(odometry.auto_reference_range)},
      {"odometry", "auto_min_points", 6, 1e6,
       "auto sizes: voxels shrink further until the registration subset keeps at least this many points",
       SWICP_FIELD(odometry.auto_min_points)},
      {"odometry", "deskew", 0, 1, "motion-compensate scans that have per-point times (constant velocity)",
       SWICP_FIELD(odometry.deskew)},
      {"odometry", "scan_period", 0.001, 10.0, "sweep duration (s) when the sequence has no times.txt",
       SWICP_FIELD(odometry.scan_period)},
      {"odometry", "deskew_reference", 0.0, 1.0,
       "fraction of the sweep at which a frame's pose is defined (0 = first return, 0.5 = mid-sweep)",
       SWICP_FIELD(odometry.deskew_reference)},
      {"odometry", "vertical_angle_correction", -5.0, 5.0,
       "degrees added to every return's elevation before registration, undoing a sensor's common elevation "
       "bias (KITTI's HDL-64E: 0.205, as CT-ICP and IMLS-SLAM apply; 0 = off)",
       SWICP_FIELD(odometry.vertical_angle_correction)},
      {"odometry", "elevation_calibration", 0, 0,
       "estimate a common elevation bias online from scan pairs a baseline apart and add it to "
       "vertical_angle_correction: off (not measured), on (applied from the first pair), auto (applied once "
       "min_pairs agree within max_sigma and max_spread; docs/results.md section 4)",
       SWICP_FIELD(odometry.elevation_calibration)},
      {"odometry", "elevation_calibration_baseline", 0.5, 1000.0,
       "distance travelled between the two scans of a calibration pair (m)",
       SWICP_FIELD(odometry.elevation_calibration_baseline)},
      {"odometry", "elevation_calibration_max_sigma", 0.0001, 10.0,
       "auto: the estimate is applied once its standard uncertainty is below this (degrees)",
       SWICP_FIELD(odometry.elevation_calibration_max_sigma)},
      {"odometry", "elevation_calibration_min_pairs", 1, 1e6, "auto: ... and at least this many pairs were measured",
       SWICP_FIELD(odometry.elevation_calibration_min_pairs)},
      {"odometry", "elevation_calibration_max_spread", 0.0001, 10.0,
       "auto: ... and single pairs scatter less than this about the estimate (degrees): pairs that disagree more "
       "say the sensor's error is not one common bias, or the scene leaks into it",
       SWICP_FIELD(odometry.elevation_calibration_max_spread)},
      {"odometry", "initial_threshold", 0.05, 50.0,
       "correspondence distance before any model error is known (m); auto: 2 m scaled like the voxels",
       SWICP_FIELD(odometry.initial_threshold)},
      {"odometry", "min_threshold", 0.01, 50.0, "lower clamp of the adaptive correspondence distance (m)",
       SWICP_FIELD(odometry.min_threshold)},
      {"odometry", "max_threshold", 0.01, 100.0, "upper clamp of the adaptive correspondence distance (m)",
       SWICP_FIELD(odometry.max_threshold)},
      {"odometry", "min_motion", 0.0, 10.0, "frames moving less (m) do not update the adaptive threshold",
       SWICP_FIELD(odometry.min_motion)},
      {"odometry", "startup_max_speed", 0.0, 100.0,
       "while the velocity is unknown (first frame, map reset) ICP also starts from forward offsets up to this "
       "speed x scan period, keeping the best point-to-point fit (m/s; 0 = off)",
       SWICP_FIELD(odometry.startup_max_speed)},
      {"odometry", "startup_step", 0.05, 10.0, "spacing of the startup offsets (m)",
       SWICP_FIELD(odometry.startup_step)},
      {"odometry", "recovery", 0, 1,
       "a poorly supported registration is retried from other hypotheses (zero motion, scaled prediction, "
       "rotations about each axis) and the best-fitting one kept",
       SWICP_FIELD(odometry.recovery)},
      {"odometry", "recovery_max_rotation", 0.0, 180.0,
       "largest rotation hypothesis about each axis (degrees; 0 = none)", SWICP_FIELD(odometry.recovery_max_rotation)},
      {"odometry", "recovery_rotation_step", 1.0, 180.0, "spacing of the rotation hypotheses (degrees)",
       SWICP_FIELD(odometry.recovery_rotation_step)},
      {"odometry", "min_points", 6, 1e7, "registration subsets smaller than this fall back to the prediction",
       SWICP_FIELD(odometry.min_points)},
      {"odometry", "min_correspondences", 6, 1e7, "fewer weighted correspondences fall back to the prediction",
       SWICP_FIELD(odometry.min_correspondences)},
      {"odometry", "min_inlier_ratio", 0.0, 1.0,
       "correspondences / registered points below this fall back (scan from a different place)",
       SWICP_FIELD(odometry.min_inlier_ratio)},
      {"odometry", "min_relative_inlier_ratio", 0.0, 1.0,
       "inlier ratio below this fraction of its recent average falls back (overlap collapsed: wrong place)",
       SWICP_FIELD(odometry.min_relative_inlier_ratio)},
      {"odometry", "max_correction_translation", 0.0, 100.0,
       "reject a registration moving the pose farther than this from the prediction (m); 0 = no bound: a "
       "well-supported registration is never rejected for its size",
       SWICP_FIELD(odometry.max_correction_translation)},
      {"odometry", "max_correction_rotation", 0.0, 180.0, "likewise for the rotation (degrees; 0 = no bound)",
       SWICP_FIELD(odometry.max_correction_rotation)},
      {"odometry", "require_convergence", 0, 1, "reject frames whose ICP hit max_iterations",
       SWICP_FIELD(odometry.require_convergence)},
      {"odometry", "degenerate_fallback", 0, 1,
       "degenerate frames take the prediction; otherwise the solver's partial update (held directions) is kept",
       SWICP_FIELD(odometry.degenerate_fallback)},
      {"odometry", "reset_after_failures", 1, 1e6,
       "after this many consecutive rejected frames the map restarts from the current scan",
       SWICP_FIELD(odometry.reset_after_failures)},
      {"odometry", "save_map", 0, 1, "write the final local map to OUT/map.pcd (same as --save-map)",
       SWICP_FIELD(odometry.save_map)},
      {"odometry", "pseudo_classes", 0, 1,
       "scans without labels get geometric pseudo-classes (ground, structure, pole, scatter) so the class "
       "weights act on them (docs/pseudo_classes.md)",
       SWICP_FIELD(odometry.pseudo_classes)},
      {"odometry", "pseudo_classes_on_labelled", 0, 1,
       "with pseudo_classes: also scans that carry labels, whose labels the pseudo-classes replace",
       SWICP_FIELD(odometry.pseudo_classes_on_labelled)},
      {"registration", "max_iterations", 1, 1000, "ICP iterations per frame", SWICP_FIELD(registration.max_iterations)},
      {"registration", "translation_epsilon", 0.0, 1.0, "stop when the translation update is below this (m)",
       SWICP_FIELD(registration.translation_epsilon)},
      {"registration", "rotation_epsilon", 0.0, 1.0, "stop when the rotation update is below this (rad)",
       SWICP_FIELD(registration.rotation_epsilon)},
      {"registration", "degeneracy_threshold", 0.0, 1.0,
       "Hessian eigenvalue / largest eigenvalue below which a direction counts as unconstrained",
       SWICP_FIELD(registration.degeneracy_threshold)},
      {"registration", "steps_per_iteration", 1, 20, "Gauss-Newton steps per correspondence search",
       SWICP_FIELD(registration.steps_per_iteration)},
  };
  return table;
}

#undef SWICP_FIELD

std::string formatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string defaultText(const Binding& b) {
  OdometryConfig defaults;
  const Field f = b.field(defaults);
  if (const auto* d = std::get_if<double*>(&f)) return formatNumber(**d);
  if (const auto* i = std::get_if<int*>(&f)) return std::to_string(**i);
  if (const auto* o = std::get_if<std::optional<double>*>(&f)) return **o ? formatNumber(***o) : "auto";
  if (const auto* m = std::get_if<ElevationCalibration*>(&f)) return calibrationModeName(**m);
  return *std::get<bool*>(f) ? "true" : "false";
}

std::string rangeText(const Binding& b) {
  OdometryConfig scratch;
  const Field f = b.field(scratch);
  if (std::holds_alternative<bool*>(f)) return "true|false";
  if (std::holds_alternative<ElevationCalibration*>(f)) return "off|on|auto";
  // Appended, not operator+ on a literal: GCC 12 warns falsely (-Wrestrict) on the latter.
  std::string text = std::holds_alternative<std::optional<double>*>(f) ? "auto | [" : "[";
  text += formatNumber(b.min);
  text += ", ";
  text += formatNumber(b.max);
  text += "]";
  return text;
}

std::string where(const IniDocument& doc, const IniEntry& entry, const std::string& section) {
  const std::string place =
      entry.line == 0 ? doc.path().string() + " (override)" : doc.path().string() + ":" + std::to_string(entry.line);
  return place + ": " + section + "." + entry.key;
}

void checkRange(double value, const Binding& b, const std::string& place) {
  if (value < b.min || value > b.max) {
    throw Error(place + " = " + formatNumber(value) + " is out of range " + rangeText(b));
  }
}

void assign(const Binding& b, const IniEntry& entry, const std::string& place, OdometryConfig& config) {
  const Field f = b.field(config);
  if (auto* const* d = std::get_if<double*>(&f)) {
    const double v = parseFiniteDouble(entry.value, place);
    checkRange(v, b, place);
    **d = v;
  } else if (auto* const* i = std::get_if<int*>(&f)) {
    const long v = parseInteger(entry.value, place);
    checkRange(static_cast<double>(v), b, place);
    **i = static_cast<int>(v);
  } else if (auto* const* o = std::get_if<std::optional<double>*>(&f)) {
    if (entry.value == "auto") {
      (*o)->reset();
      return;
    }
    const double v = parseFiniteDouble(entry.value, place);
    checkRange(v, b, place);
    **o = v;
  } else if (auto* const* m = std::get_if<ElevationCalibration*>(&f)) {
    const auto* it = std::find_if(kCalibrationModes.begin(), kCalibrationModes.end(),
                                  [&](const auto& mode) { return entry.value == mode.first; });
    if (it == kCalibrationModes.end()) throw Error(place + " = '" + entry.value + "' must be off, on or auto");
    **m = it->second;
  } else {
    *std::get<bool*>(f) = parseBool(entry.value, place);
  }
}

std::vector<std::string> keysOf(const std::string& section) {
  std::vector<std::string> keys;
  for (const auto& b : bindings()) {
    if (section == b.section) keys.emplace_back(b.key);
  }
  return keys;
}

void parseSection(const IniDocument& doc, const IniSection& section, OdometryConfig& config) {
  const std::vector<std::string> known = keysOf(section.name);
  for (const auto& entry : section.entries) {
    const auto it = std::find_if(bindings().begin(), bindings().end(),
                                 [&](const Binding& b) { return section.name == b.section && entry.key == b.key; });
    const std::string place = where(doc, entry, section.name);
    if (it == bindings().end()) {
      const std::string guess = closestMatch(entry.key, known);
      throw Error(place + ": unknown key" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    }
    assign(*it, entry, place, config);
  }
}

void checkUnknownSection(const IniDocument& doc, const IniSection& section) {
  static const std::vector<std::string> known = {"", "dataset", "odometry", "map", "registration", "pipeline"};
  if (std::find(known.begin(), known.end(), section.name) != known.end()) return;
  if (section.name.rfind("stage.", 0) == 0) return;
  const std::string guess = closestMatch(section.name, {"dataset", "odometry", "map", "registration", "pipeline"});
  const std::string place = section.line == 0 ? doc.path().string() + " (override)"
                                              : doc.path().string() + ":" + std::to_string(section.line);
  throw Error(place + ": unknown section [" + section.name + "]" +
              (guess.empty() ? "" : " (did you mean [" + guess + "]?)"));
}

void checkConsistency(const IniDocument& doc, const OdometryConfig& c) {
  const auto bad = [&](const std::string& message) { throw Error(doc.path().string() + ": " + message); };
  if (c.odometry.min_range >= c.odometry.max_range) bad("odometry.min_range must be below odometry.max_range");
  const auto& o = c.odometry;
  if (o.registration_voxel_size && o.map_voxel_size && *o.registration_voxel_size < *o.map_voxel_size) {
    bad("odometry.registration_voxel_size must be >= odometry.map_voxel_size");
  }
  if (c.odometry.min_threshold > c.odometry.max_threshold)
    bad("odometry.min_threshold must be <= odometry.max_threshold");
}

}  // namespace

const std::vector<std::string>& ownedSections() {
  static const std::vector<std::string> sections = {"odometry", "map", "registration"};
  return sections;
}

namespace {

std::string tableCell(const std::string& text) {
  std::string cell;
  for (const char c : text) {
    if (c == '|') cell += '\\';
    cell += c;
  }
  return cell;
}

}  // namespace

std::string ConfigKey::markdownRow() const {
  return "| `" + name() + "` | `" + default_value + "` | " + tableCell(range) + " | " + tableCell(doc) + " |";
}

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> out;
    for (const auto& b : bindings()) {
      if (std::string(b.section) == "odometry") out.push_back({b.section, b.key, defaultText(b), rangeText(b), b.doc});
    }
    for (const auto& k : map::VoxelMapConfig::keys()) {
      out.push_back({"map", k.name, k.default_value, "see map module", k.description});
    }
    for (const auto& b : bindings()) {
      if (std::string(b.section) == "registration")
        out.push_back({b.section, b.key, defaultText(b), rangeText(b), b.doc});
    }
    return out;
  }();
  return keys;
}

OdometryConfig parseConfig(const IniDocument& doc) {
  OdometryConfig config;
  for (const auto& section : doc.sections()) {
    checkUnknownSection(doc, section);
    if (section.name == "odometry" || section.name == "registration") parseSection(doc, section, config);
  }
  config.map = map::VoxelMapConfig::fromIni(doc, "map");
  checkConsistency(doc, config);
  return config;
}

void applyOverride(IniDocument& doc, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string name = trim(assignment.substr(0, eq));
  // Sections never contain dots except [stage.<name>]; keys may (class_weight's category.vehicle).
  const bool stage = name.rfind("stage.", 0) == 0;
  const auto dot = name.find('.', stage ? 6 : 0);
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == name.size()) {
    throw Error("--set '" + assignment + "': expected section.key=value (e.g. odometry.max_range=80)");
  }
  doc.set(name.substr(0, dot), name.substr(dot + 1), trim(assignment.substr(eq + 1)));
}

}  // namespace swicp::odometry
