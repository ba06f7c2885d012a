#pragma once
// What carries the sensor: the car of the original scenarios, a person walking with a hand-held scanner,
// or a legged robot. The two carried platforms move along a walk line beside the ego road (sidewalk,
// trail, hard shoulder) with their own speed profile, stops, gait oscillation and (hand-held) look-around
// turns; the motion is a continuous function of time tabulated at 100 Hz like the car's.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "swicp/sim/ego.hpp"
#include "swicp/sim/path.hpp"

namespace swicp::sim {

enum class Platform : std::uint8_t { car, handheld, legged };

/// "car", "handheld" or "legged"; throws swicp::Error naming the known platforms otherwise.
Platform parsePlatform(std::string_view name);
std::string platformName(Platform platform);
std::vector<std::string> platformNames();

/// The line a carried platform follows, with the ego road's arc length at each of its samples (agents
/// that pace the ego and the scenario builders measure progress along road 0).
struct WalkLine {
  Path2D path;
  std::vector<double> road_arc;  // one per path sample (Path2D::kSpacing apart)
  [[nodiscard]] double roadArcAt(double s) const;
};

/// The walk line `lateral` metres left of `road` (negative: right), resampled uniformly in arc length.
WalkLine offsetWalkLine(const Path2D& road, double lateral);

/// Gait and body parameters drawn once per seed; exposed so tests can check the bands.
struct GaitParameters {
  double mount_height = 1.5;    // m, sensor above the ground at rest
  double step_frequency = 1.9;  // Hz (hand-held: steps; legged: gait cycle)
  double bob = 0.02;            // m, vertical amplitude while moving
  double pitch_sway = 0.04;     // rad amplitude while moving
  double roll_sway = 0.04;      // rad amplitude while moving
  double yaw_wobble = 0.02;     // rad amplitude while moving
  double lateral_sway = 0.02;   // m amplitude (hand-held: body sway at the stride frequency)
};

GaitParameters gaitParameters(Platform platform, std::uint64_t seed);

/// Hand-held or legged motion along `line` for `duration` seconds (platform != car), starting
/// `s_start` metres along the line; `ground(x, y)` is the surface height.
EgoMotion carriedMotion(Platform platform, const WalkLine& line, double s_start, double duration,
                        const std::function<double(double, double)>& ground, std::uint64_t seed);

}  // namespace swicp::sim
