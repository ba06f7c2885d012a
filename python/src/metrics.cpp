// swicp.metrics: the eval module's KITTI metric, RPE and ATE on numpy pose arrays. evaluate() returns
// the very JSON document swicp_eval --json writes (eval::toJson), parsed.
#include "swicp/eval/report.hpp"

#include "bindings.hpp"

namespace swicp::python {

namespace {

struct PosePair {
  io::Trajectory gt;
  io::Trajectory est;
};

PosePair posePair(const py::object& gt, const py::object& est) {
  return {trajectoryFromArray(gt, "gt"), trajectoryFromArray(est, "est")};
}

py::array_t<double> vectorArray(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::dict statsDict(const eval::ErrorStats& s) {
  py::dict d;
  d["count"] = s.count;
  d["rmse"] = s.rmse;
  d["mean"] = s.mean;
  d["median"] = s.median;
  d["max"] = s.max;
  return d;
}

py::dict kittiDict(const eval::KittiMetric& k) {
  py::dict d;
  d["has_segments"] = k.has_segments;
  d["segment_count"] = k.segment_count;
  d["translation_percent"] = k.translation_percent;
  d["rotation_deg_per_100m"] = k.rotation_deg_per_100m;
  py::list rows;
  for (const auto& row : k.per_length) {
    py::dict r;
    r["length_m"] = row.length_m;
    r["segment_count"] = row.segment_count;
    // As in the JSON: a length without segments has no error (None), not 0.
    r["translation_percent"] = row.segment_count > 0 ? py::object(py::float_(row.translation_percent)) : py::none();
    r["rotation_deg_per_100m"] = row.segment_count > 0 ? py::object(py::float_(row.rotation_deg_per_100m)) : py::none();
    rows.append(r);
  }
  d["per_length"] = rows;
  py::list segments;
  for (const auto& s : k.segments) {
    py::dict r;
    r["first_frame"] = s.first_frame;
    r["last_frame"] = s.last_frame;
    r["length_m"] = s.length_m;
    r["translation_error"] = s.translation_error;
    r["rotation_error"] = s.rotation_error;
    r["speed_mps"] = s.speed_mps;
    segments.append(r);
  }
  d["segments"] = segments;
  return d;
}

py::dict rpeDict(const eval::RelativePoseError& e) {
  py::dict d;
  d["pairs"] = e.translation_m.count;
  d["translation_m"] = statsDict(e.translation_m);
  d["rotation_deg"] = statsDict(e.rotation_deg);
  d["per_frame_translation_m"] = vectorArray(e.per_frame_translation_m);
  d["per_frame_rotation_deg"] = vectorArray(e.per_frame_rotation_deg);
  return d;
}

py::dict ateDict(const eval::AbsoluteTrajectoryError& e) {
  py::dict d;
  d["poses"] = e.position_m.count;
  d["position_m"] = statsDict(e.position_m);
  d["alignment"] = poseToArray(e.alignment);
  d["per_frame_m"] = vectorArray(e.per_frame_m);
  return d;
}

}  // namespace

void bindMetrics(py::module_& root) {
  py::module_ m = root.def_submodule("metrics", "KITTI metric, RPE, ATE (docs/metrics.md), as swicp_eval");
  m.def(
      "kitti",
      [](const py::object& gt, const py::object& est) {
        const PosePair p = posePair(gt, est);
        return kittiDict(eval::evaluateKitti(p.gt, p.est));
      },
      py::arg("gt"), py::arg("est"), "KITTI devkit metric; poses N×4×4, N×3×4 or N×12, same frame.");
  m.def(
      "rpe",
      [](const py::object& gt, const py::object& est) {
        const PosePair p = posePair(gt, est);
        return rpeDict(eval::relativePoseError(p.gt, p.est));
      },
      py::arg("gt"), py::arg("est"), "Relative pose error of consecutive frames (m, deg).");
  m.def(
      "ate",
      [](const py::object& gt, const py::object& est) {
        const PosePair p = posePair(gt, est);
        return ateDict(eval::absoluteTrajectoryError(p.gt, p.est));
      },
      py::arg("gt"), py::arg("est"), "Absolute trajectory error after rigid alignment (m).");
  m.def(
      "evaluate",
      [](const py::object& gt, const py::object& est) {
        const PosePair p = posePair(gt, est);
        const std::string json = eval::toJson(eval::evaluate(p.gt, p.est));
        return py::module_::import("json").attr("loads")(json);
      },
      py::arg("gt"), py::arg("est"), "Every metric as the JSON document of swicp_eval --json (a dict).");
}

}  // namespace swicp::python
