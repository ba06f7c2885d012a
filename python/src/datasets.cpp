// swicp.datasets: io::Sequence (KITTI/SemanticKITTI, RELLIS-3D, PCD folders) frame by frame. Per-point
// labels, probabilities and times are numpy views into the scan the reader returned (one shared owner
// per frame, no copy); x y z intensity are copied into one N×4 array because ScanPoint stores padding
// between z and intensity, so no single stride describes those four columns.
#include <memory>
#include <optional>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "swicp/io/sequence.hpp"
#include "swicp/odometry/runner.hpp"

#include "bindings.hpp"

namespace swicp::python {

namespace {

struct Frame {
  std::size_t index = 0;
  std::string name;
  std::uint64_t number = 0;
  py::object points, labels, probs, times, stamp;
  std::size_t non_finite_dropped = 0;
};

/// A view of one ScanPoint field over the whole scan (stride = sizeof(ScanPoint)).
template <typename T>
py::array_t<T> fieldView(const io::Scan& scan, const T* first, const py::capsule& owner) {
  py::array_t<T> view({static_cast<py::ssize_t>(scan.size())}, {static_cast<py::ssize_t>(sizeof(ScanPoint))}, first,
                      owner);
  view.attr("flags").attr("writeable") = false;
  return view;
}

py::array_t<float> xyzi(const io::Scan& scan) {
  py::array_t<float> out({static_cast<py::ssize_t>(scan.size()), py::ssize_t{4}});
  auto v = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const auto r = static_cast<py::ssize_t>(i);
    v(r, 0) = scan[i].x, v(r, 1) = scan[i].y, v(r, 2) = scan[i].z, v(r, 3) = scan[i].intensity;
  }
  return out;
}

py::object optionalPose(const std::optional<Eigen::Isometry3d>& pose) {
  return pose ? py::object(poseToArray(*pose)) : py::none();
}

class Dataset {
 public:
  Dataset(const std::filesystem::path& path, const std::optional<std::string>& ontology)
      : sequence_(io::Sequence::open(path, io::SequenceOptions{ontology})), convention_{sequence_.calibTr()} {}

  [[nodiscard]] std::size_t size() const { return sequence_.size(); }

  [[nodiscard]] Frame frame(py::ssize_t requested) const {
    const auto n = static_cast<py::ssize_t>(size());
    const py::ssize_t i = requested < 0 ? requested + n : requested;
    if (i < 0 || i >= n) throw py::index_error("frame " + std::to_string(requested) + " of " + std::to_string(n));
    const auto index = static_cast<std::size_t>(i);
    io::ReadStats stats;
    auto scan = std::make_shared<io::Scan>();
    {
      py::gil_scoped_release release;
      *scan = sequence_.readScan(index, &stats);
    }
    const py::capsule owner(new std::shared_ptr<io::Scan>(scan),
                            [](void* p) { delete static_cast<std::shared_ptr<io::Scan>*>(p); });
    Frame f;
    f.index = index;
    f.name = sequence_.frameName(index);
    f.number = sequence_.frameNumber(index);
    f.points = xyzi(*scan);
    const ScanPoint& first = scan->front();  // readScan never returns an empty scan
    // A PCD file carries its fields itself (the folder has no sidecars to tell): always arrays, holding
    // the reader's defaults (label 0, probability 1, time 0) when a file lacks the field.
    const bool pcd = sequence_.layout() == io::Layout::pcd;
    f.labels = pcd || sequence_.hasLabels() ? py::object(fieldView(*scan, &first.label, owner)) : py::none();
    f.probs =
        pcd || sequence_.hasProbabilities() ? py::object(fieldView(*scan, &first.probability, owner)) : py::none();
    f.times = pcd || sequence_.hasPointTimes() ? py::object(fieldView(*scan, &first.time, owner)) : py::none();
    const auto& stamps = sequence_.times();
    f.stamp = stamps.size() == size() ? py::object(py::float_(stamps[index])) : py::none();
    f.non_finite_dropped = stats.non_finite_dropped;
    return f;
  }

  [[nodiscard]] py::object poses() const {
    return sequence_.groundTruth() ? py::object(trajectoryToArray(*sequence_.groundTruth())) : py::none();
  }
  [[nodiscard]] py::object lidarPoses() const {
    if (!sequence_.groundTruth()) return py::none();
    return trajectoryToArray(convert(*sequence_.groundTruth(), false));
  }
  [[nodiscard]] py::object times() const {
    const auto& t = sequence_.times();
    return t.empty() ? py::none() : py::object(py::array_t<double>(static_cast<py::ssize_t>(t.size()), t.data()));
  }
  /// LiDAR-frame poses into the ground truth's frame, as swicp_odometry writes poses.txt (and back).
  [[nodiscard]] io::Trajectory convert(const io::Trajectory& poses, bool to_gt) const {
    io::Trajectory out;
    for (const auto& pose : poses) out.push_back(to_gt ? convention_.toGt(pose) : convention_.toLidar(pose));
    return out;
  }
  [[nodiscard]] const io::Sequence& sequence() const { return sequence_; }

 private:
  io::Sequence sequence_;
  odometry::FrameConvention convention_;
};

}  // namespace

void bindDatasets(py::module_& root) {
  py::module_ m = root.def_submodule("datasets", "Sequence folders (docs/datasets.md)");
  py::class_<Frame>(m, "Frame", "One scan: points N×4 float32 (x y z intensity); labels/probs/times or None.")
      .def_readonly("index", &Frame::index)
      .def_readonly("name", &Frame::name)
      .def_readonly("number", &Frame::number)
      .def_readonly("points", &Frame::points)
      .def_readonly("labels", &Frame::labels)
      .def_readonly("probs", &Frame::probs)
      .def_readonly("times", &Frame::times)
      .def_readonly("stamp", &Frame::stamp, "times.txt entry (s), or None")
      .def_readonly("non_finite_dropped", &Frame::non_finite_dropped)
      .def("__repr__", [](const Frame& f) {
        return "<swicp.datasets.Frame " + std::to_string(f.index) + " (" + f.name + "), " +
               std::to_string(py::len(f.points)) + " points>";
      });
  py::class_<Dataset>(m, "Dataset", "A sequence folder; iterate it, index it, read its reference poses.")
      .def(py::init<const std::filesystem::path&, const std::optional<std::string>&>(), py::arg("path"),
           py::arg("ontology") = py::none())
      .def("__len__", &Dataset::size)
      .def("__getitem__", &Dataset::frame)
      .def("frame", &Dataset::frame)
      .def("__iter__",
           [](py::object self) {
             const py::module_ builtins = py::module_::import("builtins");
             return builtins.attr("map")(self.attr("frame"), builtins.attr("range")(py::len(self)));
           })
      .def_property_readonly("path", [](const Dataset& d) { return d.sequence().directory(); })
      .def_property_readonly("layout", [](const Dataset& d) { return io::layoutName(d.sequence().layout()); })
      .def_property_readonly("ontology", [](const Dataset& d) { return d.sequence().ontology(); })
      .def_property_readonly("has_labels", [](const Dataset& d) { return d.sequence().hasLabels(); })
      .def_property_readonly("has_probs", [](const Dataset& d) { return d.sequence().hasProbabilities(); })
      .def_property_readonly("has_times", [](const Dataset& d) { return d.sequence().hasPointTimes(); })
      .def_property_readonly("poses", &Dataset::poses, "poses.txt as written (N×4×4), or None")
      .def_property_readonly("lidar_poses", &Dataset::lidarPoses, "poses.txt in the LiDAR frame, or None")
      .def_property_readonly(
          "calib", [](const Dataset& d) { return optionalPose(d.sequence().calibTr()); },
          "calib.txt Tr (LiDAR -> camera, 4×4), or None")
      .def_property_readonly("times", &Dataset::times, "times.txt (s per frame), or None")
      .def(
          "to_gt_frame",
          [](const Dataset& d, const py::object& poses) {
            return trajectoryToArray(d.convert(trajectoryFromArray(poses, "poses"), true));
          },
          py::arg("poses"), "LiDAR-frame poses into the frame of poses.txt, as swicp_odometry writes poses.txt")
      .def(
          "to_lidar_frame",
          [](const Dataset& d, const py::object& poses) {
            return trajectoryToArray(d.convert(trajectoryFromArray(poses, "poses"), false));
          },
          py::arg("poses"))
      .def("__repr__", [](const Dataset& d) {
        return "<swicp.datasets.Dataset " + d.sequence().directory().string() + ": " +
               io::layoutName(d.sequence().layout()) + ", " + std::to_string(d.size()) + " frames>";
      });

  py::module_ io_module = root.def_submodule("io", "KITTI pose files (the library's reader and writer)");
  io_module.def(
      "read_kitti_poses", [](const std::filesystem::path& path) { return trajectoryToArray(io::readKittiPoses(path)); },
      py::arg("path"), "N×4×4 float64; malformed files raise swicp.Error as in swicp_eval.");
  io_module.def(
      "write_kitti_poses",
      [](const std::filesystem::path& path, const py::object& poses) {
        io::writeKittiPoses(path, trajectoryFromArray(poses, "poses"));
      },
      py::arg("path"), py::arg("poses"), "Writes poses as swicp_odometry writes poses.txt (same number format).");
}

}  // namespace swicp::python
