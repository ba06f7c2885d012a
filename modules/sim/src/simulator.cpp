#include "swicp/sim/simulator.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <vector>

#include "swicp/core/error.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/io/scan_io.hpp"
#include "swicp/sim/render.hpp"

namespace swicp::sim {

namespace fs = std::filesystem;

Eigen::Isometry3d defaultTr() {
  // KITTI odometry sequence 00, calib.txt "Tr:" (velodyne -> left camera).
  Eigen::Matrix4d m;
  m << 4.276802385584e-04, -9.999672484946e-01, -8.084491683471e-03, -1.198459927713e-02,  //
      -7.210626507497e-03, 8.081198471645e-03, -9.999413164504e-01, -5.403984729748e-02,   //
      9.999738645903e-01, 4.859485810390e-04, -7.206933692422e-03, -2.921968648686e-01,    //
      0, 0, 0, 1;
  Eigen::Isometry3d tr;
  tr.matrix() = m;
  return tr;
}

namespace {

PoseList recordedLidarPoses(const fs::path& file) {
  const io::Trajectory camera = io::readKittiPoses(file);
  if (camera.empty()) fail(file, "no poses");
  // Camera frame (y down, z forward) -> LiDAR frame of the first pose (x forward, z up).
  const io::Trajectory lidar = io::cameraToLidar(camera, defaultTr());
  const Eigen::Isometry3d first_inv = lidar.front().inverse();
  PoseList out;
  for (const auto& p : lidar) out.push_back(first_inv * p);
  return out;
}

std::string frameName(std::size_t k) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%06zu", k);
  return buf;
}

void makeDir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    fail(dir, "cannot create output folder" + (ec ? ": " + ec.message() : std::string()));
  const fs::path probe = dir / ".swicp_write_test";
  std::ofstream test(probe);
  if (!test) fail(dir, "output folder is not writable");
  test.close();
  fs::remove(probe, ec);
}

// Frames of an earlier, longer run in the same folder would otherwise be read as part of this one.
void removeStaleFrames(const fs::path& dir, std::size_t frames) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string stem = entry.path().stem().string();
    if (stem.size() != 6 || stem.find_first_not_of("0123456789") != std::string::npos) continue;
    if (std::stoul(stem) >= frames) stale.push_back(entry.path());
  }
  for (const auto& p : stale) fs::remove(p, ec);
}

}  // namespace

Simulator::Simulator(const SimOptions& options) : options_(options) {
  if (options.frames == 0) throw Error("--frames: must be at least 1");
  SceneRequest request;
  request.scenario = options.scenario;
  request.frames = options.frames;
  request.seed = options.seed;
  request.platform = options.platform;
  request.rate = options.rate;
  // Validate the scenario before the sensor so the first error named is the scenario's.
  const auto names = scenarioNames();
  if (std::find(names.begin(), names.end(), options.scenario) == names.end()) {
    request.sensor = sensorModel("hdl64");
    scene_ = buildScene(request);  // throws the "unknown scenario" error
  }
  request.sensor = sensorModel(options.sensor.empty() ? defaultSensor(options.scenario) : options.sensor);
  if (options.ideal_sensor) makeIdeal(request.sensor);
  if (!options.trajectory.empty()) {
    // Checked before the file is read, so the message names the real conflict.
    if (options.platform != Platform::car)
      throw Error("--platform: --trajectory replays a recorded drive; only --platform car can follow it");
    request.recorded = recordedLidarPoses(options.trajectory);
  }
  scene_ = buildScene(request);
  if (options.predicted_labels) {
    const LabelMap labels = LabelMap::builtin(scene_->ontology);
    const fs::path config =
        options.confusion.empty() ? ConfusionModel::defaultConfig(scene_->ontology) : options.confusion;
    confusion_ = ConfusionModel::load(config, labels);
  }
}

Eigen::Isometry3d Simulator::lidarPose(std::size_t frame) const { return scene_->ego.pose(scene_->frameTime(frame)); }

SimulatedScan Simulator::groundTruthScan(std::size_t frame) const {
  return simulateScan(*scene_, frame, options_.skew);
}

SimulatedScan Simulator::scan(std::size_t frame) const {
  SimulatedScan s = groundTruthScan(frame);
  if (confusion_) confusion_->apply(s, frame, scene_->seed);
  return s;
}

SimSummary simulateSequence(const SimOptions& options, const fs::path& out,
                            const std::function<void(std::size_t)>& progress) {
  if (out.empty()) throw Error("--out: an output folder is required");
  if (!options.render.empty()) {
    const std::string ext = options.render.extension().string();
    if (ext != ".png" && ext != ".svg")
      fail(options.render, "--render: unsupported picture format '" + ext + "' (use .png or .svg)");
    if (options.render_frame >= options.frames) throw Error("--render-frame: must be below --frames");
  }
  const Simulator sim(options);
  const Scene& scene = sim.scene();
  const bool rellis = scene.ontology == "rellis3d";
  const fs::path scan_dir = out / (rellis ? "os1_cloud_node_kitti_bin" : "velodyne");
  const fs::path label_dir = out / (rellis ? "os1_cloud_node_semantickitti_label_id" : "labels");
  makeDir(out);
  makeDir(scan_dir);
  makeDir(label_dir);
  makeDir(out / "probs");
  const bool write_times = options.skew && options.point_times;
  if (write_times) makeDir(out / "point_times");
  for (const auto& dir : {scan_dir, label_dir, out / "probs", out / "point_times"})
    removeStaleFrames(dir, options.frames);
  if (!write_times) fs::remove_all(out / "point_times");
  const Eigen::Isometry3d tr = defaultTr();
  io::writeCalib(out / "calib.txt", tr);
  SimSummary summary;
  io::Trajectory lidar;
  std::vector<double> times;
  const Eigen::Isometry3d first_inv = sim.lidarPose(0).inverse();
  for (std::size_t k = 0; k < sim.frames(); ++k) {
    const SimulatedScan gt = sim.groundTruthScan(k);
    SimulatedScan written = gt;
    if (sim.confusion() != nullptr) sim.confusion()->apply(written, k, scene.seed);
    const std::string name = frameName(k);
    io::writeKittiBin(scan_dir / (name + ".bin"), written.cloud);
    io::writeLabels(label_dir / (name + ".label"), io::labelsOf(written.cloud));
    io::writeProbabilities(out / "probs" / (name + ".bin"), io::probabilitiesOf(written.cloud));
    if (write_times) io::writePointTimes(out / "point_times" / (name + ".bin"), io::timesOf(written.cloud));
    for (std::size_t i = 0; i < gt.cloud.size(); ++i) {
      if (gt.returned[i] == 0) continue;
      ++summary.gt_counts[semanticId(gt.cloud[i].label)];
      ++summary.labelled;
      if (semanticId(gt.cloud[i].label) != semanticId(written.cloud[i].label)) ++summary.mislabelled;
    }
    if (!options.render.empty() && k == options.render_frame) {
      RenderOptions ro;
      ro.ontology = scene.ontology;
      renderTopDown(options.render, written.cloud, ro);
    }
    lidar.push_back(first_inv * sim.lidarPose(k));
    if (k > 0) summary.path_length += (lidar[k].translation() - lidar[k - 1].translation()).norm();
    times.push_back(scene.frameTime(k));
    summary.points += written.cloud.size();
    if (progress) progress(k);
  }
  io::writeKittiPoses(out / "poses.txt", io::lidarToCamera(lidar, tr));
  io::writeTimes(out / "times.txt", times);
  summary.frames = sim.frames();
  return summary;
}

}  // namespace swicp::sim
