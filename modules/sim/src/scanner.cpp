#include "swicp/sim/scanner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swicp::sim {

namespace {

constexpr int kColumnsPerGroup = 32;  // agents are re-posed every group (~1.6 ms of sweep)

struct RayOut {
  float x, y, z, intensity, time;
  std::uint32_t label;
  Eigen::Vector3f world;
  Eigen::Vector3f origin;  // sensor position at the firing time (world frame)
  float range;             // as written
  bool valid;
};

// Mixed pixels only form when the two surfaces are closer than the pulse can separate; beyond that
// the receiver reports one echo or the other, which is an ordinary edge.
constexpr float kMixedMinGap = 0.15F;
constexpr float kMixedMaxGap = 1.5F;

struct BeamCalibration {
  float sin_true, cos_true;        // the direction the laser really fires at
  float sin_nominal, cos_nominal;  // the direction the point is written with
  float range_offset;
};

std::vector<BeamCalibration> beamCalibration(const SensorModel& m, std::uint64_t seed) {
  Rng rng(hashCombine(seed, 0xCA11B));
  std::vector<BeamCalibration> beams;
  for (const float nominal_deg : m.elevations_deg) {
    const double nominal = nominal_deg * std::numbers::pi / 180.0;
    const double error_deg = m.elevation_bias_deg + rng.normal(0.0, m.elevation_error_deg);
    const double real = nominal + error_deg * std::numbers::pi / 180.0;
    beams.push_back({static_cast<float>(std::sin(real)), static_cast<float>(std::cos(real)),
                     static_cast<float>(std::sin(nominal)), static_cast<float>(std::cos(nominal)),
                     static_cast<float>(rng.normal(0.0, m.range_offset_sigma))});
  }
  return beams;
}

// Blends the farther of two azimuth-neighbouring returns towards the nearer one where their surfaces
// are within a pulse length; such points belong to neither surface and are written unlabelled (0).
void addMixedPixels(const SensorModel& m, std::vector<RayOut>& rays, int beams, int cols, Rng& rng) {
  if (m.mixed_pixel_rate <= 0.0F) return;
  for (int b = 0; b < beams; ++b) {
    for (int c = 0; c + 1 < cols; ++c) {
      RayOut& a = rays[static_cast<std::size_t>(b) * cols + c];
      RayOut& n = rays[static_cast<std::size_t>(b) * cols + c + 1];
      if (!a.valid || !n.valid || (a.label & 0xFFFFU) == (n.label & 0xFFFFU)) continue;
      const float gap = std::fabs(a.range - n.range);
      if (gap < kMixedMinGap || gap > kMixedMaxGap || !rng.chance(m.mixed_pixel_rate)) continue;
      RayOut& far = a.range > n.range ? a : n;
      const float near_range = std::min(a.range, n.range);
      const auto blended = static_cast<float>(near_range + rng.uniform(0.15, 0.85) * gap);
      const float scale = blended / far.range;
      far.x *= scale;
      far.y *= scale;
      far.z *= scale;
      far.world = far.origin + scale * (far.world - far.origin);
      far.range = blended;
      far.label = 0;
      ++c;  // the blended ray is not blended again with its other neighbour
    }
  }
}

// True when the ray (sensor frame) crosses the carrying vehicle's box before distance r.
bool blockedByVehicle(const SensorModel& m, const Eigen::Vector3f& d, float r) {
  if (d.z() >= 0.0F) return false;
  float t0 = 0.0F;
  float t1 = r;
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-9F) {
      if (0.0F < m.blind_min[a] || 0.0F > m.blind_max[a]) return false;
      continue;
    }
    float ta = m.blind_min[a] / d[a];
    float tb = m.blind_max[a] / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

float intensityOf(const SensorModel& m, const SurfaceHit& hit, const Eigen::Vector3f& dir, float range, Rng& rng) {
  const float cos_inc = std::fabs(hit.normal.dot(dir));
  const float lambert = 0.3F + 0.7F * cos_inc;
  const float falloff = 1.0F / (1.0F + (range / 90.0F) * (range / 90.0F));
  const float speckle = 1.0F + static_cast<float>(rng.normal(0.0, hit.soft ? 0.25 : 0.08));
  return m.intensity_scale * std::clamp(hit.reflectivity * lambert * falloff * speckle, 0.0F, 1.0F);
}

float incidenceCosine(const SurfaceHit& hit, const Eigen::Vector3f& dir) { return std::fabs(hit.normal.dot(dir)); }

float rangeSigma(const SensorModel& m, const SurfaceHit& hit, const Eigen::Vector3f& dir) {
  if (m.range_at_10pct > 0.0F) return rangeSigmaAtSnr(echoSnr(m, hit.reflectivity, incidenceCosine(hit, dir), hit.t));
  return m.range_sigma + m.range_sigma_per_m * hit.t;
}

float dropoutProbability(const SensorModel& m, const SurfaceHit& hit, const Eigen::Vector3f& dir, float range) {
  if (m.range_at_10pct > 0.0F && echoSnr(m, hit.reflectivity, incidenceCosine(hit, dir), range) < kEchoSnrThreshold)
    return 1.0F;
  const float rel = m.range_at_10pct > 0.0F ? 0.0F : range / m.max_range;
  float p = m.dropout + 0.35F * rel * rel * (1.0F - hit.reflectivity);
  if (hit.reflectivity < 0.05F) p += 0.6F;                // water and wet mud reflect specularly away from the sensor
  if (std::fabs(hit.normal.dot(dir)) < 0.06F) p += 0.4F;  // grazing incidence
  return std::min(p, 0.98F);
}

}  // namespace

SimulatedScan simulateScan(const Scene& scene, std::size_t frame, bool skew) {
  const SensorModel& m = scene.sensor;
  const int beams = static_cast<int>(m.elevations_deg.size());
  const int cols = m.columns;
  const double t_frame = scene.frameTime(frame);
  Rng rng(hashCombine(scene.seed, 0x5CA9, frame));
  const std::vector<BeamCalibration> calibration = beamCalibration(m, scene.seed);
  // Reused between sweeps: a fresh 5 MB buffer per scan costs more in page faults than the zeroing.
  thread_local std::vector<RayOut> rays;
  rays.resize(static_cast<std::size_t>(beams) * cols);
  DynamicScene dynamic;
  TraceScratch scratch;
  const Eigen::Isometry3d frame_pose = scene.ego.pose(t_frame);
  for (int c = 0; c < cols; ++c) {
    const double dt = skew ? m.period * c / cols : 0.0;
    if (c % kColumnsPerGroup == 0) {
      const double tg = t_frame + (skew ? m.period * (c + 0.5 * kColumnsPerGroup) / cols : 0.0);
      const Eigen::Vector3f sensor_pos = scene.ego.pose(tg).translation().cast<float>();
      dynamic.build(agentPrimitives(scene.agents, scene.roads, scene.world.terrain(), tg, scene.ego.arcLength(tg),
                                    sensor_pos.cast<double>(), m.max_range + 10.0),
                    sensor_pos);
    }
    const Eigen::Isometry3d pose = skew ? scene.ego.pose(t_frame + dt) : frame_pose;
    const Eigen::Matrix3f rot = pose.linear().cast<float>();
    const Eigen::Vector3f origin = pose.translation().cast<float>();
    // Clockwise from straight behind, like a Velodyne seen from above.
    const double az = std::numbers::pi - 2.0 * std::numbers::pi * (c + 0.5) / cols;
    const auto ca = static_cast<float>(std::cos(az));
    const auto sa = static_cast<float>(std::sin(az));
    for (int b = 0; b < beams; ++b) {
      RayOut& out = rays[static_cast<std::size_t>(b) * cols + c];
      out.valid = false;
      out.time = static_cast<float>(dt);
      const BeamCalibration& beam = calibration[static_cast<std::size_t>(b)];
      const Eigen::Vector3f local(beam.cos_true * ca, beam.cos_true * sa, beam.sin_true);
      const Eigen::Vector3f written_dir(beam.cos_nominal * ca, beam.cos_nominal * sa, beam.sin_nominal);
      const Eigen::Vector3f dir = rot * local;
      SurfaceHit hit;
      if (!scene.world.trace(origin, dir, m.max_range, t_frame + dt, dynamic, rng, scratch, hit)) continue;
      if (blockedByVehicle(m, local, hit.t)) continue;
      float range = hit.t + beam.range_offset + static_cast<float>(rng.normal(0.0, rangeSigma(m, hit, dir)));
      std::uint32_t label = static_cast<std::uint32_t>(hit.label) | (static_cast<std::uint32_t>(hit.instance) << 16U);
      if (rng.chance(m.outlier_rate)) {  // a spurious early return (dust, multipath, rain)
        range = static_cast<float>(rng.uniform(m.min_range, hit.t));
        label = scene.outlier_label;
      } else if (rng.chance(dropoutProbability(m, hit, dir, hit.t))) {
        continue;
      }
      if (range < m.min_range || range > m.max_range) continue;
      // The world position of the point as written (what a perfect pose would map it to), so that
      // label blobs and tests see the same geometry as the files.
      const Eigen::Vector3f p = range * written_dir;
      out = {
          p.x(),  p.y(), p.z(), intensityOf(m, hit, dir, range, rng), static_cast<float>(dt), label, origin + rot * p,
          origin, range, true};
    }
  }
  addMixedPixels(m, rays, beams, cols, rng);
  SimulatedScan scan;
  scan.cloud.reserve(rays.size());
  // Ring-major order (beam 0 = top ring first), as KITTI and Ouster files are laid out.
  for (const auto& r : rays) {
    if (!r.valid && !m.organised) continue;
    swicp::ScanPoint p;
    if (r.valid) {
      p = swicp::ScanPoint(r.x, r.y, r.z, r.intensity, r.label, 1.0F);
      scan.world.push_back(r.world);
    } else {
      p.label = 0;  // "void": no return
      scan.world.emplace_back(Eigen::Vector3f::Zero());
    }
    p.time = r.time;
    scan.cloud.push_back(p);
    scan.returned.push_back(r.valid ? 1 : 0);
  }
  scan.cloud.width = static_cast<std::uint32_t>(scan.cloud.size());
  scan.cloud.height = 1;
  return scan;
}

}  // namespace swicp::sim
