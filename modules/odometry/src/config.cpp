#include "swicp/odometry/config.hpp"

#include <algorithm>
#include <utility>

#include "swicp/core/error.hpp"
#include "swicp/core/key_table.hpp"
#include "swicp/core/spelling.hpp"

namespace swicp::odometry {

namespace {

const std::vector<std::pair<std::string, ElevationCalibration>> kCalibrationModes = {
    {"off", ElevationCalibration::off}, {"on", ElevationCalibration::on}, {"auto", ElevationCalibration::automatic}};

const KeyTable<OdometrySettings>& odometryTable() {
  using O = OdometrySettings;
  using key_table::Relation;
  static const KeyTable<O> table = [] {
    KeyTable<O> t("odometry");
    t.number("min_range", &O::min_range, 0.0, 50.0, "drop returns closer than this (m), e.g. the ego vehicle")
        .relation(Relation::below, "max_range");
    t.number("max_range", &O::max_range, 1.0, 1000.0, "drop returns farther than this (m)");
    t.automatic("map_voxel_size", &O::map_voxel_size, 0.01, 10.0,
                "voxel of the label-preserving subset inserted into the map (m); auto: 0.8 m scaled by the scan "
                "(docs/config.md)");
    t.automatic("registration_voxel_size", &O::registration_voxel_size, 0.01, 20.0,
                "voxel of the coarser subset that is registered (m); auto: 1.5 m scaled by the scan")
        .relation(Relation::at_least, "map_voxel_size");
    t.number("auto_reference_range", &O::auto_reference_range, 1.0, 1000.0,
             "auto sizes: a first scan whose 90th-percentile range is below this (m) gets proportionally finer voxels");
    t.number("auto_min_points", &O::auto_min_points, 6, 1e6,
             "auto sizes: voxels shrink further until the registration subset keeps at least this many points");
    t.number("target_precision", &O::target_precision, 0.0, 1.0,
             "auto sizes: while the median predicted 1-sigma translation error of 5 registrations (frames.csv "
             "translation_sigma_m) exceeds this (m), both voxels step finer by sqrt(2), at most twice (about 4x "
             "the points); below half of it they step back (0 = the first scan's sizes throughout)");
    t.flag("deskew", &O::deskew, "motion-compensate scans that have per-point times (constant velocity)");
    t.flag("azimuth_times", &O::azimuth_times,
           "scans without per-point times: stamp each return by its azimuth as a spinning LiDAR fires (one "
           "revolution per min(frame spacing, scan_period)) so that deskew applies; for motion-distorted files "
           "such as RELLIS-3D's .bin scans, not for already de-skewed ones");
    t.number("scan_period", &O::scan_period, 0.001, 10.0, "sweep duration (s) when the sequence has no times.txt");
    t.number("deskew_reference", &O::deskew_reference, 0.0, 1.0,
             "fraction of the sweep at which a frame's pose is defined (0 = first return, 0.5 = mid-sweep)");
    t.number("vertical_angle_correction", &O::vertical_angle_correction, -5.0, 5.0,
             "degrees added to every return's elevation before registration, undoing a sensor's common elevation "
             "bias (KITTI's HDL-64E: 0.205, as CT-ICP and IMLS-SLAM apply; 0 = off)");
    t.choice("elevation_calibration", &O::elevation_calibration, kCalibrationModes,
             "estimate a common elevation bias online from scan pairs a baseline apart and add it to "
             "vertical_angle_correction: off (not measured), on (applied from the first pair), auto (applied once "
             "min_pairs agree within max_sigma and max_spread; docs/results.md section 4)");
    t.number("elevation_calibration_baseline", &O::elevation_calibration_baseline, 0.5, 1000.0,
             "distance travelled between the two scans of a calibration pair (m)");
    t.number("elevation_calibration_max_sigma", &O::elevation_calibration_max_sigma, 0.0001, 10.0,
             "auto: the estimate is applied once its standard uncertainty is below this (degrees)");
    t.number("elevation_calibration_min_pairs", &O::elevation_calibration_min_pairs, 1, 1e6,
             "auto: ... and at least this many pairs were measured");
    t.number("elevation_calibration_max_spread", &O::elevation_calibration_max_spread, 0.0001, 10.0,
             "auto: ... and single pairs scatter less than this about the estimate (degrees): pairs that disagree more "
             "say the sensor's error is not one common bias, or the scene leaks into it");
    t.automatic("initial_threshold", &O::initial_threshold, 0.05, 50.0,
                "correspondence distance before any model error is known (m); auto: 2 m scaled like the voxels");
    t.number("min_threshold", &O::min_threshold, 0.01, 50.0, "lower clamp of the adaptive correspondence distance (m)")
        .relation(Relation::at_most, "max_threshold");
    t.number("max_threshold", &O::max_threshold, 0.01, 100.0,
             "upper clamp of the adaptive correspondence distance (m)");
    t.number("min_motion", &O::min_motion, 0.0, 10.0, "frames moving less (m) do not update the adaptive threshold");
    t.number("startup_max_speed", &O::startup_max_speed, 0.0, 100.0,
             "while the velocity is unknown (first frame, map reset) ICP also starts from forward offsets up to this "
             "speed x scan period, and from an occupancy-correlation shift within that reach where they do not "
             "cover it, keeping the best point-to-point fit (among fits within 5 %, a clearly smaller "
             "point-to-plane residual) (m/s; 0 = off)");
    t.number("startup_step", &O::startup_step, 0.05, 10.0, "spacing of the startup offsets (m)");
    t.flag("recovery", &O::recovery,
           "a poorly supported registration is retried from other hypotheses (zero motion, scaled prediction, "
           "rotations about each axis) and the best-fitting one kept");
    t.number("recovery_max_rotation", &O::recovery_max_rotation, 0.0, 180.0,
             "largest rotation hypothesis about each axis (degrees; 0 = none)");
    t.number("recovery_rotation_step", &O::recovery_rotation_step, 1.0, 180.0,
             "spacing of the rotation hypotheses (degrees)");
    t.number("min_points", &O::min_points, 6, 1e7,
             "registration subsets smaller than this fall back to the prediction");
    t.number("min_correspondences", &O::min_correspondences, 6, 1e7,
             "fewer weighted correspondences fall back to the prediction");
    t.number("min_inlier_ratio", &O::min_inlier_ratio, 0.0, 1.0,
             "correspondences / registered points below this fall back (scan from a different place)");
    t.number("min_relative_inlier_ratio", &O::min_relative_inlier_ratio, 0.0, 1.0,
             "inlier ratio below this fraction of its recent average falls back (overlap collapsed: wrong place)");
    t.number("max_correction_translation", &O::max_correction_translation, 0.0, 100.0,
             "reject a registration moving the pose farther than this from the prediction (m); 0 = no bound: a "
             "well-supported registration is never rejected for its size");
    t.number("max_correction_rotation", &O::max_correction_rotation, 0.0, 180.0,
             "likewise for the rotation (degrees; 0 = no bound)");
    t.flag("require_convergence", &O::require_convergence,
           "reject frames whose ICP hit max_iterations twice in a row (a capped run continues once)");
    t.flag("degenerate_fallback", &O::degenerate_fallback,
           "degenerate frames take the prediction; otherwise the solver's partial update (held directions) is kept");
    t.number("reset_after_failures", &O::reset_after_failures, 1, 1e6,
             "after this many consecutive rejected frames the map restarts from the current scan");
    t.flag("save_map", &O::save_map, "write the final local map to OUT/map.pcd (same as --save-map)");
    t.flag("pseudo_classes", &O::pseudo_classes,
           "scans without labels get geometric pseudo-classes (ground, structure, pole, scatter) so the class "
           "weights act on them (docs/pseudo_classes.md)");
    t.flag("pseudo_classes_on_labelled", &O::pseudo_classes_on_labelled,
           "with pseudo_classes: also scans that carry labels, whose labels the pseudo-classes replace");
    return t;
  }();
  return table;
}

void checkUnknownSection(const IniDocument& doc, const IniSection& section) {
  // The sections this parser reads itself, besides the owned ones; [stage.*] belong to the weight pipeline.
  static const std::vector<std::string> known = [] {
    std::vector<std::string> names = {"dataset", "pipeline"};
    names.insert(names.end(), ownedSections().begin(), ownedSections().end());
    return names;
  }();
  if (section.name.empty() || section.name.rfind("stage.", 0) == 0) return;
  if (std::find(known.begin(), known.end(), section.name) != known.end()) return;
  const std::string guess = closestMatch(section.name, known);
  throw Error(key_table::place(doc, section.line) + ": unknown section [" + section.name + "]" +
              (guess.empty() ? "" : " (did you mean [" + guess + "]?)"));
}

}  // namespace

const std::vector<std::string>& ownedSections() {
  static const std::vector<std::string> sections = {odometryTable().section(), map::VoxelMapConfig::table().section(),
                                                    RegistrationSettings::table().section()};
  return sections;
}

const std::vector<ConfigKey>& configKeys() {
  static const std::vector<ConfigKey> keys = [] {
    std::vector<ConfigKey> out = odometryTable().keys();
    for (auto&& section : {map::VoxelMapConfig::keys(), RegistrationSettings::table().keys()})
      out.insert(out.end(), section.begin(), section.end());
    return out;
  }();
  return keys;
}

OdometryConfig parseConfig(const IniDocument& doc) {
  OdometryConfig config;
  for (const auto& section : doc.sections()) checkUnknownSection(doc, section);
  odometryTable().parse(doc, config.odometry);
  config.map = map::VoxelMapConfig::fromIni(doc);
  RegistrationSettings::table().parse(doc, config.registration);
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
