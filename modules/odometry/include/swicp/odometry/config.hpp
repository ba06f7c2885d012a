#pragma once
// The odometry runner's configuration: one aggregate with defaults, split per module, parsed strictly
// from the [odometry], [map] and [registration] sections of an INI file. Each section is one
// swicp::KeyTable (core/key_table.hpp; [map]'s and [registration]'s are the map's and the registration's own), whose
// rows (key, type, default, range, doc) parse and validate it and give configKeys(): the CLI's --help and
// docs/config.md are generated from / checked against the same rows.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "swicp/core/ini.hpp"
#include "swicp/core/key_table.hpp"
#include "swicp/map/voxel_map_config.hpp"
#include "swicp/registration/icp_settings.hpp"

namespace swicp::odometry {

/// odometry.elevation_calibration: estimate a common elevation bias online (elevation_calibration.hpp) and
/// apply it never (off: not even measured), always (on), or once the data has shown it (auto).
enum class ElevationCalibration : std::uint8_t { off, on, automatic };

/// Per-frame preprocessing, prediction and sanity checks. An empty optional means `auto`: chosen from
/// the first usable scan by chooseScanScale() (scan_scale.hpp, rule in docs/config.md).
struct OdometrySettings {
  double min_range = 2.0;                         // m; drops returns from the ego vehicle
  double max_range = 100.0;                       // m; also the scale of the rotation error in the adaptive threshold
  std::optional<double> map_voxel_size;           // m; voxel of the subset inserted into the map (auto)
  std::optional<double> registration_voxel_size;  // m; voxel of the coarser subset that is registered (auto)
  double auto_reference_range = 20.0;  // m; scans whose 90th-percentile range is below this get finer auto voxels
  int auto_min_points = 1200;          // auto voxels shrink until the registration subset has this many points
  double target_precision = 0.008;     // m; auto voxels step finer while registrations predict a worse 1-σ (0 = off)
  bool deskew = true;                  // motion-compensate when the scan has per-point times
  bool azimuth_times = false;          // scans without times: derive them from the azimuth (spinning LiDAR)
  double scan_period = 0.1;            // s; sweep duration, used when the sequence has no times
  double deskew_reference = 0.0;       // fraction of the sweep at which the frame's pose is defined
  double vertical_angle_correction = 0.0;  // deg; raises every return's elevation (KITTI HDL-64E: 0.205)
  ElevationCalibration elevation_calibration =
      ElevationCalibration::automatic;            // online bias estimate, added to the above
  double elevation_calibration_baseline = 16.0;   // m travelled between the two scans of a calibration pair
  double elevation_calibration_max_sigma = 0.02;  // deg; auto applies the estimate once its uncertainty is below
  int elevation_calibration_min_pairs = 10;       // ... at least this many pairs were measured
  double elevation_calibration_max_spread = 0.1;  // deg; ... and single pairs scatter less than this about it
  std::optional<double> initial_threshold;        // m; correspondence distance before any model error is known (auto)
  double min_threshold = 0.3;                     // m; lower clamp of the adaptive threshold
  double max_threshold = 5.0;                     // m; upper clamp of the adaptive threshold
  double min_motion = 0.1;                        // m; frames moving less do not update the model error
  double startup_max_speed = 30.0;          // m/s; velocity unknown: also try forward offsets up to this (0 = off)
  double startup_step = 0.5;                // m; spacing of those offsets
  bool recovery = true;                     // poorly supported registrations are retried from other hypotheses
  double recovery_max_rotation = 60.0;      // deg; largest rotation hypothesis about each axis
  double recovery_rotation_step = 20.0;     // deg; spacing of the rotation hypotheses
  int min_points = 100;                     // registration subset smaller than this -> fallback
  int min_correspondences = 50;             // fewer correspondences -> fallback
  double min_inlier_ratio = 0.1;            // correspondences / registered points below this -> fallback
  double min_relative_inlier_ratio = 0.6;   // ... or below this fraction of the recent average ratio
  double max_correction_translation = 0.0;  // m; |prediction^-1 * result| beyond this -> fallback (0 = no bound)
  double max_correction_rotation = 0.0;     // deg; likewise for the rotation (0 = no bound)
  bool require_convergence = false;         // treat "hit max iterations" as a failure
  bool degenerate_fallback = false;         // degenerate frames: prediction instead of the partial solution
  int reset_after_failures = 10;            // consecutive rejected frames after which the map restarts
  bool save_map = false;                    // write map.pcd at the end of the run
  bool pseudo_classes = false;              // label scans that carry no labels by local geometry (pseudo_classes.hpp)
  bool pseudo_classes_on_labelled = false;  // ... and replace the labels of scans that carry them
};

/// The ICP loop: the registration module's settings, whose defaults SemanticICP also starts from.
using RegistrationSettings = registration::IcpSettings;

struct OdometryConfig {
  OdometrySettings odometry;
  map::VoxelMapConfig map;  // [map] is parsed and validated by the map module itself
  RegistrationSettings registration;
};

using swicp::ConfigKey;

/// Every key of the three sections this module owns, in documentation order.
const std::vector<ConfigKey>& configKeys();

/// Sections this module owns.
const std::vector<std::string>& ownedSections();

/// Parses and validates the owned sections of `doc`. Unknown keys (with a "did you mean" suggestion),
/// bad numbers, out-of-range values and inconsistent combinations throw swicp::Error naming file:line.
/// Unknown top-level sections are also rejected (the weighting sections [pipeline] and [stage.*] and
/// [dataset] are left to their owners).
OdometryConfig parseConfig(const IniDocument& doc);

/// Applies "section.key=value". The section is the first dot-separated word, or "stage.<name>" for
/// weighting stages; the rest is the key (it may contain dots: stage.class_weight.category.road=0.5).
/// Throws swicp::Error when the text has no '=' or no section.
void applyOverride(IniDocument& doc, const std::string& assignment);

}  // namespace swicp::odometry
