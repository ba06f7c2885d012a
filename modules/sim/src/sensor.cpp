#include "swicp/sim/sensor.hpp"

#include <algorithm>
#include <array>
#include <cmath>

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

// Ouster OS1-64 (gen 1, as on RELLIS-3D's Warthog), 2048 columns, every ray reported (no-returns as
// zeros). The beam table is the one RELLIS-3D's unit writes: the median elevation of each ring of the
// shared RELLIS-3D frame 000104 (scripts/frame_realism.py), +17.0 to -16.4 deg in a repeating
// 0.55/0.55/0.55/0.45 deg pattern, against the datasheet's nominal +-16.6 deg.
SensorModel os1_64() {
  SensorModel m;
  m.name = "os1-64";
  m.elevations_deg = {17.02F,  16.40F,  15.84F,  15.28F,  14.82F,  14.23F,  13.66F,  13.12F,  12.67F,  12.10F,  11.54F,
                      11.00F,  10.55F,  9.98F,   9.43F,   8.88F,   8.45F,   7.89F,   7.34F,   6.79F,   6.36F,   5.79F,
                      5.25F,   4.70F,   4.26F,   3.71F,   3.16F,   2.61F,   2.17F,   1.62F,   1.07F,   0.52F,   0.08F,
                      -0.47F,  -1.02F,  -1.57F,  -2.02F,  -2.56F,  -3.11F,  -3.66F,  -4.11F,  -4.66F,  -5.20F,  -5.76F,
                      -6.21F,  -6.76F,  -7.31F,  -7.86F,  -8.31F,  -8.85F,  -9.40F,  -9.98F,  -10.42F, -10.96F, -11.52F,
                      -12.09F, -12.55F, -13.10F, -13.66F, -14.24F, -14.71F, -15.27F, -15.84F, -16.44F};
  m.columns = 2048;
  m.min_range = 0.8F;
  m.max_range = 120.0F;
  // Datasheet: 0.8-40 m on a 10 % Lambertian target (120 m on 80 %, which the lidar equation's square-root
  // law reproduces to 6 %); range noise from its SNR table (1.5-10 cm).
  m.range_at_10pct = 40.0F;
  m.dropout = 0.02F;
  // The ground lies 1.27 m (grass) to 1.35 m (concrete) below the sensor within 2-6 m in frame 000104.
  m.mount_height = 1.35F;
  m.intensity_scale = 0.01F;
  m.organised = true;
  m.blind_min = {-0.8F, -0.55F, -2.0F};
  m.blind_max = {0.6F, 0.55F, -0.35F};
  // Datasheet: angular sampling accuracy +-0.01 deg, zero range bias on Lambertian targets.
  m.elevation_error_deg = 0.01F;
  m.range_offset_sigma = 0.0F;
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

// (SNR, 1-sigma range noise in m), the datasheet's table behind kEchoSnrThreshold.
constexpr std::array<std::array<float, 2>, 3> kSnrSigma{
    {{kEchoSnrThreshold, 0.10F}, {100.0F, 0.03F}, {250.0F, 0.015F}}};

}  // namespace

float echoSnr(const SensorModel& m, float reflectivity, float cos_incidence, float range) {
  // Grazing rays still return something from real (never perfectly flat) surfaces.
  const float incidence = std::max(cos_incidence, 0.05F);
  const float r = std::max(range, 0.1F);
  return kEchoSnrThreshold * (reflectivity * incidence / 0.1F) * (m.range_at_10pct / r) * (m.range_at_10pct / r);
}

float rangeSigmaAtSnr(float snr) {
  if (snr <= kSnrSigma[0][0]) return kSnrSigma[0][1];
  for (std::size_t i = 1; i < kSnrSigma.size(); ++i) {
    if (snr > kSnrSigma[i][0]) continue;
    const float f = std::log(snr / kSnrSigma[i - 1][0]) / std::log(kSnrSigma[i][0] / kSnrSigma[i - 1][0]);
    return std::exp(std::log(kSnrSigma[i - 1][1]) + f * std::log(kSnrSigma[i][1] / kSnrSigma[i - 1][1]));
  }
  return kSnrSigma.back()[1];
}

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
