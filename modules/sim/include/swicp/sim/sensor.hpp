#pragma once
// Spinning LiDAR models: beam elevations, azimuth steps, range limits and noise, dropouts, the blind box
// of the carrying vehicle, and the intensity scale of the dataset the model imitates.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace swicp::sim {

struct SensorModel {
  std::string name;
  std::vector<float> elevations_deg;  // beam 0 first (highest)
  int columns = 2000;                 // azimuth steps per revolution
  double period = 0.1;                // s per revolution (10 Hz)
  float min_range = 1.0F;             // m
  float max_range = 120.0F;           // m
  float range_sigma = 0.02F;          // m, 1-sigma range noise at short range
  float range_sigma_per_m = 0.0002F;  // additional sigma per metre of range
  float dropout = 0.01F;              // base probability a return is lost
  float outlier_rate = 3e-4F;         // spurious early returns (dust, multipath)
  float mount_height = 1.73F;         // m above the ground
  float intensity_scale = 1.0F;       // KITTI remission is ~[0,1]; RELLIS-3D's Ouster values are ~1e-2 of that
  bool organised = false;             // write no-returns as (0,0,0) points (Ouster/RELLIS-3D style)
  // Residual intrinsic calibration of the unit: rays leave at the nominal elevation plus these errors,
  // but points are written with the nominal angles, as a real driver does. KITTI's HDL-64E points are
  // known to sit ~0.2 deg too low (IMLS-SLAM and CT-ICP re-tilt them): a flat road appears as a shallow
  // bowl, one of the systematic errors behind real-world drift. Per-beam errors are drawn once per seed.
  float elevation_bias_deg = 0.0F;   // common to every beam
  float elevation_error_deg = 0.0F;  // 1-sigma per beam
  float range_offset_sigma = 0.0F;   // m, 1-sigma constant range offset per beam
  // Beam footprint at depth edges: when neighbouring rays hit surfaces less than a pulse length apart
  // the echoes merge and the return lies in between ("mixed pixels"); annotators leave those unlabelled.
  float mixed_pixel_rate = 0.0F;  // probability that such an edge ray returns a blended range
  // Echo strength (0 = off: range_sigma* and the range-dependent dropout above apply instead). By the lidar
  // equation the echo's signal-to-noise ratio falls as reflectivity * cos(incidence) / range^2; a return
  // is detected while it stays above the lowest SNR the datasheet quotes, which it reaches at
  // `range_at_10pct` on a 10 % Lambertian target, and its range noise follows the datasheet's SNR table.
  float range_at_10pct = 0.0F;  // m
  // The carrying vehicle's roof and body below the sensor (sensor frame): rays through it are lost. KITTI's
  // lowest beam still reaches the ground ~4 m ahead, less behind where the roof is longer.
  Eigen::Vector3f blind_min{-1.6F, -0.85F, -2.0F};
  Eigen::Vector3f blind_max{1.0F, 0.85F, -0.5F};

  [[nodiscard]] std::size_t rays() const { return elevations_deg.size() * static_cast<std::size_t>(columns); }
};

/// Ouster OS1 (gen 1) datasheet: range repeatability 1.5 cm at SNR > 250, 3 cm at SNR 100, 10 cm at
/// SNR 12, the lowest SNR it quotes, taken as the detection threshold of SensorModel::range_at_10pct.
inline constexpr float kEchoSnrThreshold = 12.0F;
/// The echo's SNR off a surface of this reflectivity seen at this incidence cosine and range (by the
/// lidar equation, kEchoSnrThreshold at m.range_at_10pct on a 10 % target at normal incidence).
float echoSnr(const SensorModel& m, float reflectivity, float cos_incidence, float range);
/// 1-sigma range noise at this SNR: log-log interpolation of the datasheet's table, clamped at its ends.
float rangeSigmaAtSnr(float snr);

/// "hdl64", "os1-64" or "vlp32"; throws swicp::Error naming the known models otherwise.
SensorModel sensorModel(std::string_view name);
std::vector<std::string> sensorNames();
/// Perfect calibration and no mixed pixels (--ideal-sensor): only noise, dropouts and outliers remain.
void makeIdeal(SensorModel& m);

}  // namespace swicp::sim
