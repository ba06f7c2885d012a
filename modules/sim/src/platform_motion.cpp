// Motion models of the carried platforms: a person walking with a hand-held scanner and a legged robot.
// Both are continuous functions of time (speed plan along a walk line, gait oscillations with a
// continuous phase, raised-cosine look-around turns), tabulated at EgoMotion::kTableDt so that the
// poses a skewed sweep interpolates between are close to the model everywhere.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/core/spelling.hpp"
#include "swicp/sim/platform.hpp"

namespace swicp::sim {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
// Hand-held look-around turns are scaled down until the total yaw rate (walk heading + turn + wobble)
// stays below this, leaving a margin under the 120 deg/s a person's head-like turn reaches.
constexpr double kMaxYawRate = 115.0 * kDeg;

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

SpeedPlan walkingSpeedPlan(Platform platform, double s_start, double length, Rng& rng) {
  SpeedPlan p;
  p.lateral_accel = 3.0;  // people and robots take sidewalk corners without slowing much
  if (platform == Platform::handheld) {
    // Targets inside 0.8-1.6 m/s so that the speed (plus the gait surge) stays within the band.
    p.v_min = 0.85;
    p.v_max = 1.55;
    p.change_min = 4.0;
    p.change_max = 14.0;
    p.accel = 0.5;
    p.decel = 0.7;
    p.stop_min = 2.0;  // a person stands still for a few seconds (looking at a phone, a crossing)
    p.stop_max = 5.0;
    for (double s = s_start + rng.uniform(10.0, 25.0); s < length; s += rng.uniform(15.0, 45.0)) p.stops.push_back(s);
  } else {
    p.v_min = 0.55;
    p.v_max = 1.45;
    p.change_min = 5.0;
    p.change_max = 20.0;
    p.accel = 0.4;
    p.decel = 0.6;
  }
  return p;
}

/// Centred moving average over 2 * half + 1 samples (shrinking at the ends, so the ends are kept).
std::vector<double> boxFilter(const std::vector<double>& x, int half) {
  std::vector<double> out(x.size());
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    const std::ptrdiff_t w = std::min<std::ptrdiff_t>({half, k, n - 1 - k});
    double sum = 0.0;
    for (std::ptrdiff_t j = k - w; j <= k + w; ++j) sum += x[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(k)] = sum / static_cast<double>(2 * w + 1);
  }
  return out;
}

/// Ground height along the line, averaged over about a stride (+-0.5 m): feet and legs smooth out a
/// curb or a rut, so the body descends a 13 cm curb over a step instead of in one table sample.
class GroundProfile {
 public:
  GroundProfile(const Path2D& path, double s0, double s1, const std::function<double(double, double)>& ground) {
    s0_ = s0;
    std::vector<double> raw;
    for (double s = s0 - 0.5; s <= s1 + 0.5 + kStep; s += kStep) {
      const Eigen::Vector2d p = path.at(s).position;
      raw.push_back(ground(p.x(), p.y()));
    }
    const int half = static_cast<int>(std::lround(0.5 / kStep));
    for (int i = half; i + half < static_cast<int>(raw.size()); ++i) {
      double sum = 0.0;
      for (int k = -half; k <= half; ++k) sum += raw[static_cast<std::size_t>(i + k)];
      smoothed_.push_back(sum / (2 * half + 1));
    }
  }
  [[nodiscard]] double at(double s) const {
    const double u = std::clamp((s - s0_) / kStep, 0.0, static_cast<double>(smoothed_.size() - 1));
    const auto i = std::min(static_cast<std::size_t>(u), smoothed_.size() - 1);
    const std::size_t j = std::min(i + 1, smoothed_.size() - 1);
    return smoothed_[i] + (u - static_cast<double>(i)) * (smoothed_[j] - smoothed_[i]);
  }

 private:
  static constexpr double kStep = 0.1;
  double s0_ = 0.0;
  std::vector<double> smoothed_;
};

/// A head-like turn away from the walking direction and back: raised-cosine ramps (zero rate at both
/// ends, peak rate amplitude * pi / (2 * ramp)), a hold in between.
struct LookTurn {
  double start = 0.0;
  double amplitude = 0.0;  // rad, signed
  double ramp_out = 1.0;   // s
  double hold = 1.0;       // s
  double ramp_back = 1.0;  // s
  [[nodiscard]] double end() const { return start + ramp_out + hold + ramp_back; }
  [[nodiscard]] double at(double t) const {
    const double u = t - start;
    if (u <= 0.0 || u >= ramp_out + hold + ramp_back) return 0.0;
    if (u < ramp_out) return amplitude * 0.5 * (1.0 - std::cos(kPi * u / ramp_out));
    if (u < ramp_out + hold) return amplitude;
    const double v = u - ramp_out - hold;
    return amplitude * 0.5 * (1.0 + std::cos(kPi * v / ramp_back));
  }
};

LookTurn drawLookTurn(double start, Rng& rng) {
  LookTurn turn;
  turn.start = start;
  turn.amplitude = (rng.chance(0.5) ? 1.0 : -1.0) * rng.uniform(30.0, 90.0) * kDeg;
  const double out_rate = rng.uniform(60.0, 110.0) * kDeg;
  const double back_rate = rng.uniform(50.0, 100.0) * kDeg;
  turn.ramp_out = kPi * std::fabs(turn.amplitude) / (2.0 * out_rate);
  turn.ramp_back = kPi * std::fabs(turn.amplitude) / (2.0 * back_rate);
  turn.hold = rng.uniform(0.3, 2.5);
  return turn;
}

/// Look-around turns every few seconds; each is slowed down (longer ramps) until the total yaw rate
/// with the walk heading and `other` (wobble) stays under kMaxYawRate, so the peak is bounded by
/// construction, not by luck.
std::vector<double> lookAroundYaw(const std::vector<double>& base_yaw, double dt, Rng& rng) {
  const std::size_t n = base_yaw.size();
  std::vector<double> look(n, 0.0);
  const double duration = dt * static_cast<double>(n - 1);
  for (double t = rng.uniform(1.0, 5.0); t < duration; t += rng.uniform(2.0, 8.0)) {
    LookTurn turn = drawLookTurn(t, rng);
    for (int attempt = 0; attempt < 6; ++attempt) {
      const auto k0 = static_cast<std::size_t>(turn.start / dt);
      const auto k1 = std::min(n - 1, static_cast<std::size_t>(turn.end() / dt) + 1);
      double peak = 0.0;
      for (std::size_t k = std::max<std::size_t>(k0, 1); k <= k1; ++k) {
        const double rate = (base_yaw[k] - base_yaw[k - 1] + turn.at(dt * static_cast<double>(k)) -
                             turn.at(dt * static_cast<double>(k - 1))) /
                            dt;
        peak = std::max(peak, std::fabs(rate));
      }
      if (peak <= kMaxYawRate) break;
      turn.ramp_out *= 1.25;
      turn.ramp_back *= 1.25;
      if (attempt == 5) turn.amplitude = 0.0;  // give up on this turn rather than exceed the bound
    }
    for (std::size_t k = 0; k < n; ++k) look[k] += turn.at(dt * static_cast<double>(k));
    t = turn.end();
  }
  return look;
}

/// Smooth slow drift in [-1, 1] (hand tremor, a robot's attitude controller), a few seconds per wave.
double slowDrift(double t, double period, std::uint64_t seed) { return valueNoise(t / period, 0.5, seed); }

double unwrapNear(double angle, double reference) {
  while (angle - reference > kPi) angle -= 2.0 * kPi;
  while (angle - reference < -kPi) angle += 2.0 * kPi;
  return angle;
}

struct BodyAttitude {
  double pitch = 0.0;
  double roll = 0.0;
};

/// A legged robot stands on four feet: its body takes the slope under them (like the car's wheels).
BodyAttitude terrainAttitude(const Eigen::Vector2d& c, double heading,
                             const std::function<double(double, double)>& ground) {
  const double half_length = 0.45;
  const double half_width = 0.25;
  const Eigen::Vector2d f(std::cos(heading), std::sin(heading));
  const Eigen::Vector2d l(-f.y(), f.x());
  auto h = [&](const Eigen::Vector2d& p) { return ground(p.x(), p.y()); };
  const double front = 0.5 * (h(c + half_length * f + half_width * l) + h(c + half_length * f - half_width * l));
  const double rear = 0.5 * (h(c - half_length * f + half_width * l) + h(c - half_length * f - half_width * l));
  const double left = 0.5 * (h(c + half_length * f + half_width * l) + h(c - half_length * f + half_width * l));
  const double right = 0.5 * (h(c + half_length * f - half_width * l) + h(c - half_length * f - half_width * l));
  // Clamped: a curb under one foot pair must not tip the body (the robot steps over it).
  return {std::clamp(-std::atan2(front - rear, 2.0 * half_length), -0.2, 0.2),
          std::clamp(std::atan2(left - right, 2.0 * half_width), -0.2, 0.2)};
}

}  // namespace

Platform parsePlatform(std::string_view name) {
  if (name == "car") return Platform::car;
  if (name == "handheld") return Platform::handheld;
  if (name == "legged") return Platform::legged;
  const std::string hint = closestMatch(name, platformNames());
  throw Error("--platform: unknown platform '" + std::string(name) + "' (known: car, handheld, legged" +
              (hint.empty() ? std::string(")") : "; did you mean '" + hint + "'?)"));
}

std::string platformName(Platform platform) {
  switch (platform) {
    case Platform::car:
      return "car";
    case Platform::handheld:
      return "handheld";
    case Platform::legged:
      return "legged";
  }
  return "car";
}

std::vector<std::string> platformNames() { return {"car", "handheld", "legged"}; }

double WalkLine::roadArcAt(double s) const {
  if (road_arc.empty()) return s;
  const double u = std::clamp(s / Path2D::kSpacing, 0.0, static_cast<double>(road_arc.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(u), road_arc.size() - 1);
  const std::size_t j = std::min(i + 1, road_arc.size() - 1);
  return road_arc[i] + (u - static_cast<double>(i)) * (road_arc[j] - road_arc[i]);
}

WalkLine offsetWalkLine(const Path2D& road, double lateral) {
  Points2d points;
  std::vector<double> road_s;  // road arc length of each offset point
  std::vector<double> walked;  // arc length along the offset polyline
  for (double s = 0.0; s <= road.length(); s += Path2D::kSpacing) {
    const Eigen::Vector2d p = road.offsetPoint(s, lateral);
    walked.push_back(points.empty() ? 0.0 : walked.back() + (p - points.back()).norm());
    points.push_back(p);
    road_s.push_back(s);
  }
  WalkLine line;
  line.path = Path2D::fromPolyline(points);
  std::size_t k = 0;
  for (std::size_t i = 0; i < line.path.points().size(); ++i) {
    const double s = Path2D::kSpacing * static_cast<double>(i);
    while (k + 2 < walked.size() && walked[k + 1] < s) ++k;
    const double span = walked[k + 1] - walked[k];
    const double f = span > 1e-9 ? std::clamp((s - walked[k]) / span, 0.0, 1.0) : 0.0;
    line.road_arc.push_back(road_s[k] + f * (road_s[k + 1] - road_s[k]));
  }
  return line;
}

GaitParameters gaitParameters(Platform platform, std::uint64_t seed) {
  Rng rng(hashCombine(seed, 0x6A17));
  GaitParameters g;
  if (platform == Platform::handheld) {
    g.mount_height = rng.uniform(1.2, 1.8);
    g.step_frequency = rng.uniform(1.8, 2.0);  // typical cadence of 108-120 steps per minute
    g.bob = rng.uniform(0.015, 0.025);
    g.pitch_sway = rng.uniform(1.5, 3.0) * kDeg;
    g.roll_sway = rng.uniform(1.5, 3.0) * kDeg;
    g.yaw_wobble = rng.uniform(1.0, 2.0) * kDeg;
    g.lateral_sway = rng.uniform(0.015, 0.03);
  } else {
    g.mount_height = rng.uniform(0.5, 0.7);
    g.step_frequency = rng.uniform(2.0, 3.0);  // trot cycle of a quadruped
    g.bob = rng.uniform(0.01, 0.03);
    g.pitch_sway = rng.uniform(1.0, 2.5) * kDeg;
    g.roll_sway = rng.uniform(1.0, 2.5) * kDeg;
    g.yaw_wobble = rng.uniform(0.5, 1.0) * kDeg;
    g.lateral_sway = rng.uniform(0.005, 0.015);
  }
  return g;
}

EgoMotion carriedMotion(Platform platform, const WalkLine& line, double s_start, double duration,
                        const std::function<double(double, double)>& ground, std::uint64_t seed) {
  if (platform == Platform::car) throw Error("carriedMotion: the car is driven, not carried");
  const GaitParameters g = gaitParameters(platform, seed);
  Rng rng(hashCombine(seed, 0xC4A1));
  const double dt = EgoMotion::kTableDt;
  const auto count = static_cast<std::size_t>(duration / dt) + 2;
  const SpeedPlan plan = walkingSpeedPlan(platform, s_start, line.path.length(), rng);
  // The speed plan snaps to standstill below 0.4 m/s; a quarter-second average makes the walker's
  // speed continuous (feet do not stop in one table step).
  const std::vector<double> arc = boxFilter(planArcLength(line.path, plan, s_start, dt, count, rng), 12);
  const GroundProfile profile(line.path, arc.front(), arc.back(), ground);
  // Walk heading, unwrapped so that its differences are yaw rates.
  std::vector<double> heading(count);
  for (std::size_t k = 0; k < count; ++k)
    heading[k] = k == 0 ? line.path.at(arc[k]).heading : unwrapNear(line.path.at(arc[k]).heading, heading[k - 1]);
  const double phase0 = rng.uniform(0.0, 2.0 * kPi);
  const double phase_roll = rng.uniform(0.0, 2.0 * kPi);
  const std::uint64_t drift_seed = hashCombine(seed, 0xD81F);
  std::vector<double> gait(count);  // 0 standing .. 1 walking: no step sway while standing still
  std::vector<double> wobble(count);
  for (std::size_t k = 0; k < count; ++k) {
    const double v = k + 1 < count ? (arc[k + 1] - arc[k]) / dt : (arc[k] - arc[k - 1]) / dt;
    gait[k] = smoothstep(0.05, 0.5, v);
  }
  gait = boxFilter(gait, 25);  // the gait fades over half a second when stopping or starting
  for (std::size_t k = 0; k < count; ++k) {
    const double phase = 2.0 * kPi * g.step_frequency * dt * static_cast<double>(k) + phase0;
    wobble[k] = g.yaw_wobble * gait[k] * std::sin(0.5 * phase);
  }
  std::vector<double> base_yaw(count);
  for (std::size_t k = 0; k < count; ++k) base_yaw[k] = heading[k] + wobble[k];
  const std::vector<double> look =
      platform == Platform::handheld ? lookAroundYaw(base_yaw, dt, rng) : std::vector<double>(count, 0.0);
  // Legged: the body attitude from the feet, averaged over half a second as the legs step over a
  // puddle's edge or a rut one foot at a time.
  std::vector<double> slope_pitch(count, 0.0);
  std::vector<double> slope_roll(count, 0.0);
  if (platform == Platform::legged) {
    for (std::size_t k = 0; k < count; ++k) {
      const PathSample ps = line.path.at(arc[k]);
      const BodyAttitude slope = terrainAttitude(ps.position, ps.heading, ground);
      slope_pitch[k] = slope.pitch;
      slope_roll[k] = slope.roll;
    }
    slope_pitch = boxFilter(slope_pitch, 25);
    slope_roll = boxFilter(slope_roll, 25);
  }
  std::vector<double> road_arc(count);
  PoseList poses;
  for (std::size_t k = 0; k < count; ++k) {
    const double t = dt * static_cast<double>(k);
    const double phase = 2.0 * kPi * g.step_frequency * t + phase0;
    const PathSample ps = line.path.at(arc[k]);
    const Eigen::Vector2d left(-std::sin(ps.heading), std::cos(ps.heading));
    // The body sways sideways once per stride (two steps); the sensor bobs and pitches once per step.
    const Eigen::Vector2d xy = ps.position + g.lateral_sway * gait[k] * std::sin(0.5 * phase + phase_roll) * left;
    double pitch = g.pitch_sway * gait[k] * std::sin(phase);
    double roll =
        g.roll_sway * gait[k] *
        (platform == Platform::handheld ? 0.6 * std::sin(phase + phase_roll) + 0.4 * std::sin(0.5 * phase + phase_roll)
                                        : std::sin(phase + phase_roll));
    const double drift = platform == Platform::handheld ? 1.0 * kDeg : 0.3 * kDeg;
    pitch += drift * slowDrift(t, 3.0, drift_seed);
    roll += drift * slowDrift(t, 4.0, drift_seed ^ 0x5);
    double z = profile.at(arc[k]);
    pitch += slope_pitch[k];
    roll += slope_roll[k];
    const double yaw = base_yaw[k] + look[k];
    const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
    z += g.bob * gait[k] * std::cos(phase);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = q.toRotationMatrix();
    // Hand-held: the arm keeps the scanner above the feet; legged: the sensor rides on the body, so
    // pitch and roll swing it around the body centre.
    pose.translation() = platform == Platform::handheld
                             ? Eigen::Vector3d(xy.x(), xy.y(), z + g.mount_height)
                             : Eigen::Vector3d(xy.x(), xy.y(), z) + q * Eigen::Vector3d(0.0, 0.0, g.mount_height);
    poses.push_back(pose);
    road_arc[k] = line.roadArcAt(arc[k]);
  }
  return EgoMotion::tabulated(poses, road_arc, dt);
}

}  // namespace swicp::sim
