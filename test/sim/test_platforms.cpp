// Hand-held and legged platforms: speed, height, yaw-rate and gait bands of the motion models, the
// walkway kept free of objects and traffic in every scenario, frame rates, and the car output pinned
// to the bytes the simulator wrote before platforms existed.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <numbers>

#include "sim_fixture.hpp"
#include "swicp/core/error.hpp"
#include "swicp/io/poses.hpp"

namespace swicp::sim::test {
namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = EgoMotion::kTableDt;

SimOptions platformOptions(const std::string& scenario, Platform platform, std::size_t frames, double rate,
                           std::uint64_t seed) {
  SimOptions o = smallOptions(scenario, "vlp32", frames, seed);
  o.platform = platform;
  o.rate = rate;
  return o;
}

struct Angles {
  double yaw, pitch, roll;
};

Angles anglesOf(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d r = pose.linear();
  // R = Rz(yaw) Ry(pitch) Rx(roll), as the motion models compose it.
  return {std::atan2(r(1, 0), r(0, 0)), std::asin(-std::clamp(r(2, 0), -1.0, 1.0)), std::atan2(r(2, 1), r(2, 2))};
}

/// Samples of the ego motion at the table rate over the whole sequence.
struct Trace {
  std::vector<double> speed;   // horizontal, m/s over +-0.25 s
  std::vector<double> height;  // sensor above the ground surface
  std::vector<double> z;       // sensor height in the world
  std::vector<double> yaw_rate;
  std::vector<double> pitch;
  std::vector<double> roll;
};

Trace traceOf(const Scene& scene) {
  Trace tr;
  const auto n = static_cast<std::size_t>(scene.duration() / kDt);
  const int half = 25;
  double previous_yaw = anglesOf(scene.ego.pose(0.0)).yaw;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = kDt * static_cast<double>(k);
    const Eigen::Isometry3d pose = scene.ego.pose(t);
    const Eigen::Vector3d p = pose.translation();
    const Angles a = anglesOf(pose);
    const double t0 = std::max(0.0, t - half * kDt);
    const double t1 = t0 + 2 * half * kDt;
    tr.speed.push_back((scene.ego.pose(t1).translation() - scene.ego.pose(t0).translation()).head<2>().norm() /
                       (t1 - t0));
    tr.height.push_back(p.z() - scene.ground->surfaceHeight(p.x(), p.y()));
    tr.z.push_back(p.z());
    double d = a.yaw - previous_yaw;
    d = std::remainder(d, 2.0 * std::numbers::pi);
    tr.yaw_rate.push_back(k == 0 ? 0.0 : d / kDt);
    previous_yaw = a.yaw;
    tr.pitch.push_back(a.pitch);
    tr.roll.push_back(a.roll);
  }
  return tr;
}

/// Frequency (0.5-5 Hz, 0.02 Hz steps) with the largest DFT power of x minus its 1 s moving average,
/// over the samples where `keep` is true.
double dominantFrequency(const std::vector<double>& x, const std::vector<bool>& keep) {
  std::vector<double> hp(x.size(), 0.0);
  const int w = 50;
  for (std::size_t k = 0; k < x.size(); ++k) {
    double sum = 0.0;
    int count = 0;
    for (int j = -w; j <= w; ++j) {
      const auto i = static_cast<std::ptrdiff_t>(k) + j;
      if (i < 0 || i >= static_cast<std::ptrdiff_t>(x.size())) continue;
      sum += x[static_cast<std::size_t>(i)];
      ++count;
    }
    hp[k] = x[k] - sum / count;
  }
  double best_f = 0.0;
  double best_power = -1.0;
  for (double f = 0.5; f <= 5.0; f += 0.02) {
    std::complex<double> acc = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (keep[k]) acc += hp[k] * std::polar(1.0, -2.0 * std::numbers::pi * f * kDt * static_cast<double>(k));
    if (std::norm(acc) > best_power) {
      best_power = std::norm(acc);
      best_f = f;
    }
  }
  return best_f;
}

/// Amplitude of a sinusoid with the standard deviation of x minus its 1 s moving average.
double swayAmplitude(const std::vector<double>& x, const std::vector<bool>& keep) {
  double sum = 0.0, sum2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 50; k + 50 < x.size(); ++k) {
    if (!keep[k]) continue;
    double mean = 0.0;
    for (std::size_t j = k - 50; j <= k + 50; ++j) mean += x[j];
    const double v = x[k] - mean / 101.0;
    sum += v;
    sum2 += v * v;
    ++n;
  }
  const double m = sum / static_cast<double>(n);
  return std::sqrt(2.0 * (sum2 / static_cast<double>(n) - m * m));
}

double pathLength(const Scene& scene) {
  double length = 0.0;
  for (std::size_t k = 1; k < scene.frames; ++k)
    length += (scene.ego.pose(scene.frameTime(k)).translation() - scene.ego.pose(scene.frameTime(k - 1)).translation())
                  .norm();
  return length;
}

double maxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

/// Largest |x[k] - x[k-1]| / dt: a jump in the motion shows up as a huge rate.
double maxRate(const std::vector<double>& x) {
  double m = 0.0;
  for (std::size_t k = 1; k < x.size(); ++k) m = std::max(m, std::fabs(x[k] - x[k - 1]) / kDt);
  return m;
}

/// The motion is smooth where a skewed sweep interpolates it: no jumps in attitude or height, also
/// when stopping and starting.
void expectSmooth(const Trace& tr) {
  EXPECT_LT(maxRate(tr.pitch), 60.0 * kDeg);
  EXPECT_LT(maxRate(tr.roll), 60.0 * kDeg);
  EXPECT_LT(maxRate(tr.z), 0.5);
  EXPECT_LT(maxRate(tr.speed), 3.0);  // m/s^2
}

TEST(SimPlatforms, HandheldWalksWithStopsLookAroundTurnsAndStepSway) {
  const Simulator sim(platformOptions("urban", Platform::handheld, 600, 10.0, 41));  // 60 s
  const Trace tr = traceOf(sim.scene());
  expectSmooth(tr);
  std::vector<bool> walking(tr.speed.size());
  std::size_t standing = 0, longest_stop = 0, run = 0;
  for (std::size_t k = 0; k < tr.speed.size(); ++k) {
    walking[k] = tr.speed[k] > 0.75;
    run = tr.speed[k] < 0.05 ? run + 1 : 0;
    longest_stop = std::max(longest_stop, run);
    if (tr.speed[k] < 0.05) ++standing;
  }
  EXPECT_LT(*std::max_element(tr.speed.begin(), tr.speed.end()), 1.65);
  std::vector<double> walking_speed;
  for (std::size_t k = 0; k < tr.speed.size(); ++k)
    if (walking[k]) walking_speed.push_back(tr.speed[k]);
  EXPECT_GT(walking_speed.size(), tr.speed.size() / 2);  // mostly walking...
  EXPECT_GT(median(walking_speed), 0.85);
  EXPECT_LT(median(walking_speed), 1.55);
  EXPECT_GE(longest_stop * kDt, 1.5);  // ...with stops of seconds
  EXPECT_GT(standing, 0U);
  const auto [hmin, hmax] = std::minmax_element(tr.height.begin(), tr.height.end());
  EXPECT_GT(*hmin, 1.15);
  EXPECT_LT(*hmax, 1.85);
  const double peak_yaw_rate = maxAbs(tr.yaw_rate);
  EXPECT_LT(peak_yaw_rate, 122.0 * kDeg);
  EXPECT_GT(peak_yaw_rate, 30.0 * kDeg);
  const double f_pitch = dominantFrequency(tr.pitch, walking);
  EXPECT_GE(f_pitch, 1.5);
  EXPECT_LE(f_pitch, 2.5);
  const double pitch_amplitude = swayAmplitude(tr.pitch, walking);
  EXPECT_GT(pitch_amplitude, 1.0 * kDeg);
  EXPECT_LT(pitch_amplitude, 5.0 * kDeg);
  const double bob = swayAmplitude(tr.height, walking);
  EXPECT_GT(bob, 0.008);
  EXPECT_LT(bob, 0.05);
  std::printf(
      "handheld urban seed 41, 60 s: walking speed median %.2f m/s (max %.2f), standing %.1f s (longest %.1f s), "
      "height %.2f-%.2f m, peak yaw rate %.0f deg/s, pitch sway %.1f deg at %.2f Hz, bob %.1f cm, path %.1f m\n",
      median(walking_speed), *std::max_element(tr.speed.begin(), tr.speed.end()), standing * kDt, longest_stop * kDt,
      *hmin, *hmax, peak_yaw_rate / kDeg, pitch_amplitude / kDeg, f_pitch, 100.0 * bob, pathLength(sim.scene()));
}

TEST(SimPlatforms, HandheldStopsAndTurnsStaySmoothAndUnder120DegreesPerSecond) {
  // Off-road seed 41 stops at 15.8 s: the gait sway once ended there in one table step (134 deg/s).
  const Simulator sim(platformOptions("offroad", Platform::handheld, 300, 10.0, 41));
  const Trace tr = traceOf(sim.scene());
  expectSmooth(tr);
  EXPECT_LT(maxAbs(tr.yaw_rate), 122.0 * kDeg);
  EXPECT_GT(maxAbs(tr.yaw_rate), 30.0 * kDeg);
}

TEST(SimPlatforms, LeggedTrotsWithBodyOscillationAtTheGaitFrequency) {
  const Simulator sim(platformOptions("offroad", Platform::legged, 300, 10.0, 42));  // 30 s
  const Trace tr = traceOf(sim.scene());
  expectSmooth(tr);
  std::vector<bool> moving(tr.speed.size());
  std::vector<double> speeds;
  for (std::size_t k = 0; k < tr.speed.size(); ++k) {
    moving[k] = tr.speed[k] > 0.4;
    speeds.push_back(tr.speed[k]);
  }
  EXPECT_LT(*std::max_element(speeds.begin(), speeds.end()), 1.55);
  EXPECT_GT(*std::min_element(speeds.begin() + 100, speeds.end()), 0.45);  // no stops
  const auto [hmin, hmax] = std::minmax_element(tr.height.begin(), tr.height.end());
  EXPECT_GT(*hmin, 0.4);
  EXPECT_LT(*hmax, 0.8);
  const double f = dominantFrequency(tr.pitch, moving);
  EXPECT_GE(f, 2.0);
  EXPECT_LE(f, 3.0);
  EXPECT_GE(dominantFrequency(tr.height, moving), 2.0);
  EXPECT_LE(dominantFrequency(tr.height, moving), 3.0);
  const double pitch_amplitude = swayAmplitude(tr.pitch, moving);
  EXPECT_GT(pitch_amplitude, 0.7 * kDeg);
  EXPECT_LT(pitch_amplitude, 5.0 * kDeg);
  const double bounce = swayAmplitude(tr.height, moving);
  EXPECT_GT(bounce, 0.006);
  EXPECT_LT(bounce, 0.045);
  EXPECT_LT(maxAbs(tr.yaw_rate), 60.0 * kDeg);  // follows the trail, no look-around
  std::printf(
      "legged offroad seed 42, 30 s: speed median %.2f m/s (%.2f-%.2f), height %.2f-%.2f m, peak yaw rate "
      "%.0f deg/s, pitch sway %.1f deg at %.2f Hz, bounce %.1f cm, path %.1f m\n",
      median(speeds), *std::min_element(speeds.begin() + 100, speeds.end()),
      *std::max_element(speeds.begin(), speeds.end()), *hmin, *hmax, maxAbs(tr.yaw_rate) / kDeg, pitch_amplitude / kDeg,
      f, 100.0 * bounce, pathLength(sim.scene()));
}

/// True when something solid or foliage is within `radius` of `origin` (rays in 400 directions).
bool somethingWithin(const std::vector<Primitive>& all, const Eigen::Vector3f& origin, float radius) {
  std::vector<Primitive> prims;
  for (const auto& p : all)
    if ((p.center.head<2>() - origin.head<2>()).norm() <= p.boundingRadius() + radius + 0.5F) prims.push_back(p);
  for (int i = 0; i < 400; ++i) {
    // Fibonacci sphere: even coverage without randomness.
    const double z = 1.0 - (i + 0.5) / 200.0;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = i * std::numbers::pi * (3.0 - std::sqrt(5.0));
    const Eigen::Vector3f dir(static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                              static_cast<float>(z));
    for (const auto& p : prims) {
      Interval in;
      if (intersect(p, p.center, origin, dir, in) && in.t_out > 0.0F && in.t_in < radius) return true;
    }
  }
  return false;
}

/// The walker's sensor at every `step` seconds: nothing static or moving within 0.3 m, ground below.
void expectWalkwayClear(const Scene& scene, double step) {
  for (double t = 0.0; t < scene.duration(); t += step) {
    const Eigen::Vector3f origin = scene.ego.pose(t).translation().cast<float>();
    const auto moving = agentPrimitives(scene.agents, scene.roads, scene.world.terrain(), t, scene.ego.arcLength(t),
                                        origin.cast<double>(), 30.0);
    EXPECT_FALSE(somethingWithin(scene.world.statics(), origin, 0.3F)) << scene.scenario << " t=" << t;
    EXPECT_FALSE(somethingWithin(moving, origin, 0.3F)) << scene.scenario << " t=" << t;
    float ground = 0.0F;
    ASSERT_TRUE(scene.world.terrain().heightAt(origin.x(), origin.y(), ground));
    EXPECT_GT(origin.z() - ground, 0.4F) << scene.scenario << " t=" << t;
  }
}

TEST(SimPlatforms, EveryScenarioWorksWithEveryPlatformAndTheWalkwayIsClear) {
  for (const std::string scenario : {"urban", "urban-dynamic", "highway", "offroad"}) {
    for (const Platform platform : {Platform::handheld, Platform::legged}) {
      const Simulator sim(platformOptions(scenario, platform, 12, 2.0, 7));  // 6 s
      SCOPED_TRACE(scenario + " " + platformName(platform));
      expectWalkwayClear(sim.scene(), 0.5);
      const SimulatedScan scan = sim.groundTruthScan(5);
      EXPECT_GT(scan.cloud.size(), 10000U);
      // The scene around a walker is not empty: objects stand more than 0.3 m above the ground.
      std::size_t raised = 0;
      for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
        float ground = 0.0F;
        const Eigen::Vector3f& w = scan.world[i];
        if (scan.returned[i] != 0 && sim.scene().world.terrain().heightAt(w.x(), w.y(), ground) &&
            w.z() > ground + 0.3F)
          ++raised;
      }
      EXPECT_GT(raised, 500U);
    }
  }
}

TEST(SimPlatforms, LongUrbanWalkNeverTouchesAnObstacle) {
  const Simulator sim(platformOptions("urban-dynamic", Platform::handheld, 120, 2.0, 11));  // 60 s
  expectWalkwayClear(sim.scene(), 0.25);
}

TEST(SimPlatforms, FramesAreOneOverTheRateApartAndSweepsKeepTheRotationPeriod) {
  SimOptions o = platformOptions("urban", Platform::handheld, 3, 2.0, 5);
  o.skew = true;
  const fs::path dir = fs::path(SWICP_BINARY_DIR) / "test_sim_tmp" / "rate2";
  fs::remove_all(dir);
  simulateSequence(o, dir);
  std::ifstream times(dir / "times.txt");
  double t = 0.0;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(times >> t);
    EXPECT_DOUBLE_EQ(t, 0.5 * k);
  }
  const Simulator sim(o);
  EXPECT_DOUBLE_EQ(sim.scene().frameTime(2), 1.0);
  // Ground truth is the sensor pose at the start of each sweep, relative to frame 0.
  const io::Trajectory written = io::cameraToLidar(io::readKittiPoses(dir / "poses.txt"), defaultTr());
  const Eigen::Isometry3d expected = sim.lidarPose(0).inverse() * sim.lidarPose(2);
  EXPECT_LT((written[2].translation() - expected.translation()).norm(), 1e-5);
  EXPECT_GT(expected.translation().norm(), 0.3);  // a second of walking
  const SimulatedScan scan = sim.groundTruthScan(1);
  float latest = 0.0F;
  for (const auto& p : scan.cloud) latest = std::max(latest, p.time);
  EXPECT_GT(latest, 0.09F);
  EXPECT_LT(latest, 0.1F);
}

TEST(SimPlatforms, MountHeightAndGaitAreDrawnPerSeedWithinTheBands) {
  double low = 10.0, high = 0.0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const GaitParameters hand = gaitParameters(Platform::handheld, seed);
    const GaitParameters legs = gaitParameters(Platform::legged, seed);
    EXPECT_GE(hand.mount_height, 1.2);
    EXPECT_LE(hand.mount_height, 1.8);
    EXPECT_GE(hand.step_frequency, 1.8);
    EXPECT_LE(hand.step_frequency, 2.0);
    EXPECT_GE(legs.mount_height, 0.5);
    EXPECT_LE(legs.mount_height, 0.7);
    EXPECT_GE(legs.step_frequency, 2.0);
    EXPECT_LE(legs.step_frequency, 3.0);
    EXPECT_LE(legs.bob, 0.03);
    low = std::min(low, hand.mount_height);
    high = std::max(high, hand.mount_height);
  }
  EXPECT_GT(high - low, 0.4);  // seeds really differ
}

TEST(SimPlatforms, BadRateAndPlatformAreRejected) {
  SimOptions o = platformOptions("urban", Platform::handheld, 2, 0.0, 5);
  EXPECT_THROW(Simulator{o}, swicp::Error);
  o.rate = 100.5;
  EXPECT_THROW(Simulator{o}, swicp::Error);
  o.rate = -2.0;
  EXPECT_THROW(Simulator{o}, swicp::Error);
  EXPECT_THROW(parsePlatform("drone"), swicp::Error);
  EXPECT_EQ(parsePlatform("legged"), Platform::legged);
}

/// FNV-1a over the relative names and bytes of every file under dir, in name order.
std::uint64_t folderHash(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), dir));
  std::sort(files.begin(), files.end());
  std::uint64_t h = 0xCBF29CE484222325ULL;
  auto eat = [&h](const std::string& s) {
    for (const unsigned char c : s) h = (h ^ c) * 0x100000001B3ULL;
  };
  for (const auto& f : files) {
    eat(f.generic_string());
    std::ifstream in(dir / f, std::ios::binary);
    eat({std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()});
  }
  return h;
}

// The hashes pin the output of the simulator at commit 90fb46f (before platforms and --rate existed),
// computed from that build's swicp_simulate with the same options (--labels gt --sensor vlp32 --seed 5;
// urban with --skew). The car at 10 Hz must keep writing exactly those bytes. The off-road hash was
// re-pinned once, when the ground around flat zones was graded (2026-12-22): the earlier hash held up
// to that change, which alters the ground and nothing of the platforms.
TEST(SimPlatforms, CarAtTenHertzWritesTheBytesOfThePrePlatformSimulator) {
  struct Case {
    std::string scenario;
    std::size_t frames;
    bool skew;
    std::uint64_t hash;
  };
  const Case cases[] = {{"urban", 3, true, 0x51f69c0b53a387f8ULL}, {"offroad", 2, false, 0x846a337dd13ae016ULL}};
  for (const auto& c : cases) {
    SimOptions o = smallOptions(c.scenario, "vlp32", c.frames, 5);
    o.skew = c.skew;
    o.platform = Platform::car;
    o.rate = 10.0;
    const fs::path dir = fs::path(SWICP_BINARY_DIR) / "test_sim_tmp" / ("pinned_" + c.scenario);
    fs::remove_all(dir);
    simulateSequence(o, dir);
    EXPECT_EQ(folderHash(dir), c.hash) << c.scenario;
  }
}

}  // namespace
}  // namespace swicp::sim::test
