// swicp.Odometry: OdometryPipeline driven frame by frame from numpy arrays, built from a config exactly
// as swicp_odometry builds it (config file, overrides, ontology, WeightPipeline::fromConfig).
#include <memory>
#include <optional>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "swicp/core/label_map.hpp"
#include "swicp/odometry/pipeline.hpp"

#include "bindings.hpp"

namespace swicp::python {

namespace {

/// One frames.csv row as a dict with the file's column names (swicp::output::FramesCsvWriter), unrounded, plus the
/// registration's failure text ("detail") and the pose. A template so that columns which only some
/// versions of FrameResult have (the recovery search's) are included exactly when the field exists;
/// test_odometry.py checks the keys against the header swicp_odometry writes.
template <typename Result>
py::dict frameDict(const Result& r) {
  py::dict d;
  d["frame"] = r.frame;
  d["points_in"] = r.points_in;
  d["points_used"] = r.points_used;
  d["correspondences"] = r.correspondences;
  d["iterations"] = r.iterations;
  for (std::size_t k = 0; k < kCategoryCount; ++k) {
    d[py::str("weight_" + std::string(kCategoryNames[k]))] = r.category_weight_mass[k];
  }
  d["runtime_ms"] = r.runtime_ms;
  d["fallback"] = r.fallback;
  d["fallback_reason"] = std::string(odometry::fallbackReasonName(r.reason));
  d["degenerate"] = r.degenerate;
  d["map_reset"] = r.map_reset;
  d["threshold_m"] = r.threshold;
  d["rms_residual_m"] = r.rms_residual;
  d["eigen_ratio"] = r.eigen_ratio;
  d["cpu_ms"] = r.cpu_ms;
  if constexpr (requires { r.recovered; }) d["recovered"] = r.recovered;
  if constexpr (requires { r.hypothesis; }) d["hypothesis"] = r.hypothesis;
  d["elevation_applied_deg"] = r.elevation.applied_deg;  // the elevation_* columns of frames.csv
  d["elevation_estimate_deg"] = r.elevation.estimate_deg;
  d["elevation_sigma_deg"] = r.elevation.sigma_deg;
  d["elevation_spread_deg"] = r.elevation.spread_deg;
  d["elevation_pairs"] = r.elevation.pairs;
  d["translation_sigma_m"] = r.translation_sigma;
  d["registration_voxel_m"] = r.registration_voxel;
  for (const auto& [name, value] : r.weight_state) d[py::str(name)] = value;  // "<stage>.<name>", as frames.csv
  d["detail"] = r.detail;
  d["pose"] = poseToArray(r.pose);
  return d;
}

class Odometry {
 public:
  Odometry(const std::string& config, const py::dict& overrides, unsigned threads,
           const std::optional<std::string>& ontology, const py::object& initial_pose, const py::object& weights,
           std::vector<std::filesystem::path> plugin_dirs)
      : loaded_(loadConfig(config, overrides, ontology)),
        config_(odometry::parseConfig(loaded_.doc)),
        threads_(threads),
        plugin_dirs_(std::move(plugin_dirs)) {
    if (!initial_pose.is_none()) initial_pose_ = poseFromArray(initial_pose, "initial_pose");
    if (!weights.is_none()) python_weights_ = std::make_unique<PythonWeightFunction>(weights);
    reset();
  }

  /// A fresh pipeline from the same config: empty map, initial pose, no frames.
  void reset() {
    std::optional<WeightPipeline> stages;
    if (!python_weights_) {
      stages = WeightPipeline::fromConfig(loaded_.doc, LabelMap::builtin(loaded_.ontology), plugin_dirs_);
    }
    pipeline_ = std::make_unique<odometry::OdometryPipeline>(config_, std::move(stages), threads_);
    pipeline_->setOntology(LabelMap::builtin(loaded_.ontology));
    if (python_weights_) pipeline_->setWeightFunction(python_weights_->function());
    if (initial_pose_) pipeline_->setInitialPose(*initial_pose_);
    poses_.clear();
    last_.reset();
    last_stamp_.reset();
  }

  py::array_t<double> registerFrame(const ScanArrays& arrays, std::optional<double> stamp,
                                    std::optional<std::size_t> frame) {
    const io::Scan scan = scanFromArrays(arrays, "points");
    // As the runner: the sweep duration for deskewing is the spacing of consecutive frame stamps.
    if (stamp && last_stamp_) pipeline_->setFramePeriod(*stamp - *last_stamp_);
    odometry::FrameResult result;
    {
      py::gil_scoped_release release;
      result = pipeline_->process(scan, frame.value_or(poses_.size()));
    }
    last_stamp_ = stamp;
    poses_.push_back(result.pose);
    last_ = result;
    // The frame is recorded either way (the pipeline took it as a weight_error fallback); then the
    // callable's exception reaches the caller.
    if (python_weights_) python_weights_->rethrow();
    return poseToArray(result.pose);
  }

  [[nodiscard]] py::array_t<double> poses() const { return trajectoryToArray(poses_); }
  [[nodiscard]] py::array_t<double> pose() const { return poseToArray(pipeline_->pose()); }
  [[nodiscard]] py::object lastFrame() const { return last_ ? py::object(frameDict(*last_)) : py::none(); }
  [[nodiscard]] std::size_t size() const { return poses_.size(); }
  [[nodiscard]] std::string configFile() const { return loaded_.file.string(); }
  [[nodiscard]] const std::string& ontology() const { return loaded_.ontology; }

  /// The local map (world = LiDAR frame of the first pose): N×3 float32 positions and N uint32 labels.
  [[nodiscard]] py::tuple mapPoints() const {
    const auto& cloud = pipeline_->localMap().points();
    const auto n = static_cast<py::ssize_t>(cloud.size());
    py::array_t<float> xyz({n, py::ssize_t{3}});
    py::array_t<std::uint32_t> labels(n);
    auto x = xyz.mutable_unchecked<2>();
    auto l = labels.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < n; ++i) {
      const MapPoint& p = cloud[static_cast<std::size_t>(i)];
      x(i, 0) = p.x, x(i, 1) = p.y, x(i, 2) = p.z;
      l(i) = p.label;
    }
    return py::make_tuple(xyz, labels);
  }

 private:
  LoadedConfig loaded_;
  odometry::OdometryConfig config_;
  unsigned threads_;
  std::vector<std::filesystem::path> plugin_dirs_;
  std::optional<Eigen::Isometry3d> initial_pose_;
  std::unique_ptr<PythonWeightFunction> python_weights_;
  std::unique_ptr<odometry::OdometryPipeline> pipeline_;
  io::Trajectory poses_;
  std::optional<odometry::FrameResult> last_;
  std::optional<double> last_stamp_;
};

}  // namespace

void bindOdometry(py::module_& m) {
  py::class_<Odometry>(m, "Odometry", "Scan-to-map odometry, one register_frame() call per scan (docs/python.md).")
      .def(py::init<const std::string&, const py::dict&, unsigned, const std::optional<std::string>&, const py::object&,
                    const py::object&, std::vector<std::filesystem::path>>(),
           py::arg("config") = "configs/semantickitti/default.ini", py::arg("overrides") = py::dict(),
           py::arg("threads") = 1U, py::kw_only(), py::arg("ontology") = py::none(),
           py::arg("initial_pose") = py::none(), py::arg("weights") = py::none(),
           py::arg("plugin_dirs") = std::vector<std::filesystem::path>{})
      .def(
          "register_frame",
          [](Odometry& self, py::object points, py::object labels, py::object probs, py::object times,
             std::optional<double> stamp, std::optional<std::size_t> frame) {
            return self.registerFrame(
                ScanArrays{std::move(points), std::move(labels), std::move(probs), std::move(times)}, stamp, frame);
          },
          py::arg("points"), py::arg("labels") = py::none(), py::arg("probs") = py::none(),
          py::arg("times") = py::none(), py::kw_only(), py::arg("stamp") = py::none(), py::arg("frame") = py::none(),
          "Registers one scan (sensor frame) and returns its 4×4 pose (LiDAR world frame).")
      .def("reset", &Odometry::reset, "Empty map, initial pose, no frames; the config is kept.")
      .def("map_points", &Odometry::mapPoints, "(N×3 float32 positions, N uint32 labels) of the local map.")
      .def("__len__", &Odometry::size)
      .def_property_readonly("poses", &Odometry::poses, "N×4×4 float64, one pose per registered frame.")
      .def_property_readonly("pose", &Odometry::pose, "The current 4×4 pose.")
      .def_property_readonly("last_frame", &Odometry::lastFrame, "The last frame's frames.csv row as a dict.")
      .def_property_readonly("config_file", &Odometry::configFile)
      .def_property_readonly("ontology", &Odometry::ontology);
}

}  // namespace swicp::python
