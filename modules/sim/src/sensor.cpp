#include "swicp/sim/sensor.hpp"

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/spelling.hpp"

namespace swicp::sim {

namespace {

// Velodyne HDL-64E: upper block of 32 lasers from +2 deg to -8.33 deg (1/3 deg pitch), lower block of
// 32 from -8.83 deg to -24.9 deg (about 1/2 deg pitch), as in KITTI.
SensorModel hdl64() {
  SensorModel m;
  m.name = "hdl64";
  for (int i = 0; i < 32; ++i) m.elevations_deg.push_back(2.0F - static_cast<float>(i) * (10.333F / 31.0F));
  for (int i = 0; i < 32; ++i) m.elevations_deg.push_back(-8.83F - static_cast<float>(i) * (16.07F / 31.0F));
  m.columns = 2000;
  m.min_range = 2.5F;
  m.max_range = 120.0F;
  m.range_sigma = 0.02F;
  m.mount_height = 1.73F;
  m.elevation_bias_deg = 0.205F;  // the tilt CT-ICP corrects on KITTI scans
  m.elevation_error_deg = 0.03F;
  m.range_offset_sigma = 0.015F;
  m.mixed_pixel_rate = 0.5F;
  return m;
}

// Ouster OS1-64 (gen 1, as on RELLIS-3D's Warthog): 64 beams uniformly over +-22.5 deg, 2048 columns,
// every ray reported (no-returns as zeros).
SensorModel os1_64() {
  SensorModel m;
  m.name = "os1-64";
  for (int i = 0; i < 64; ++i) m.elevations_deg.push_back(22.5F - static_cast<float>(i) * (45.0F / 63.0F));
  m.columns = 2048;
  m.min_range = 0.8F;
  m.max_range = 120.0F;
  m.range_sigma = 0.03F;
  m.range_sigma_per_m = 0.0003F;
  m.dropout = 0.02F;
  m.mount_height = 1.5F;
  m.intensity_scale = 0.01F;
  m.organised = true;
  m.blind_min = {-0.8F, -0.55F, -2.0F};
  m.blind_max = {0.6F, 0.55F, -0.35F};
  m.elevation_error_deg = 0.03F;
  m.range_offset_sigma = 0.01F;
  m.mixed_pixel_rate = 0.5F;
  return m;
}

// Velodyne VLP-32C: 32 beams from +15 deg to -25 deg, denser near the horizon; 0.2 deg azimuth steps.
SensorModel vlp32() {
  SensorModel m;
  m.name = "vlp32";
  const float e[32] = {15.0F,  10.33F, 7.0F,   4.67F,  3.33F,  2.33F,  1.67F,  1.33F,  1.0F,   0.67F, 0.33F,
                       0.0F,   -0.33F, -0.67F, -1.0F,  -1.33F, -1.67F, -2.0F,  -2.33F, -2.67F, -3.0F, -3.33F,
                       -3.67F, -4.0F,  -4.67F, -5.33F, -6.15F, -8.0F,  -10.0F, -13.0F, -19.0F, -25.0F};
  m.elevations_deg.assign(e, e + 32);
  m.columns = 1800;
  m.min_range = 1.0F;
  m.max_range = 200.0F;
  m.range_sigma = 0.03F;
  m.mount_height = 1.8F;
  m.elevation_error_deg = 0.05F;
  m.range_offset_sigma = 0.015F;
  m.mixed_pixel_rate = 0.5F;
  return m;
}

}  // namespace

void makeIdeal(SensorModel& m) {
  m.elevation_bias_deg = 0.0F;
  m.elevation_error_deg = 0.0F;
  m.range_offset_sigma = 0.0F;
  m.mixed_pixel_rate = 0.0F;
}

std::vector<std::string> sensorNames() { return {"hdl64", "os1-64", "vlp32"}; }

SensorModel sensorModel(std::string_view name) {
  if (name == "hdl64") return hdl64();
  if (name == "os1-64") return os1_64();
  if (name == "vlp32") return vlp32();
  const std::string hint = closestMatch(name, sensorNames());
  throw Error("--sensor: unknown sensor model '" + std::string(name) + "' (known: hdl64, os1-64, vlp32" +
              (hint.empty() ? std::string(")") : "; did you mean '" + hint + "'?)"));
}

}  // namespace swicp::sim
