// swicp.simulate: the built-in synthetic sequences (sim::simulateSequence), written to a folder that
// swicp.datasets.open (and swicp_odometry) read.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "swicp/core/error.hpp"
#include "swicp/sim/simulator.hpp"

#include "bindings.hpp"

namespace swicp::python {

namespace {

py::dict simulate(const std::filesystem::path& out, const sim::SimOptions& options) {
  sim::SimSummary summary;
  {
    py::gil_scoped_release release;
    summary = sim::simulateSequence(options, out);
  }
  py::dict d;
  d["frames"] = summary.frames;
  d["points"] = summary.points;
  d["path_length_m"] = summary.path_length;
  d["labelled"] = summary.labelled;
  d["mislabelled"] = summary.mislabelled;
  py::dict counts;
  for (const auto& [id, n] : summary.gt_counts) counts[py::int_(id)] = n;
  d["gt_counts"] = counts;
  return d;
}

}  // namespace

void bindSim(py::module_& m) {
  m.def(
      "_simulate",
      [](const std::filesystem::path& out, const std::string& scenario, long frames, std::uint64_t seed,
         const std::string& sensor, const std::string& labels, bool skew, bool point_times, bool ideal_sensor,
         const std::filesystem::path& trajectory, const std::filesystem::path& confusion) {
        // The same argument checks and messages as swicp_simulate.
        if (frames <= 0) throw swicp::Error("--frames: must be at least 1 (got " + std::to_string(frames) + ")");
        if (labels != "gt" && labels != "predicted") {
          throw swicp::Error("--labels: must be 'gt' or 'predicted' (got '" + labels + "')");
        }
        sim::SimOptions options;
        options.scenario = scenario;
        options.frames = static_cast<std::size_t>(frames);
        options.seed = seed;
        options.sensor = sensor;
        options.predicted_labels = labels == "predicted";
        if (!point_times && !skew) throw swicp::Error("--no-point-times: only meaningful with --skew");
        options.skew = skew;
        options.point_times = point_times;
        options.ideal_sensor = ideal_sensor;
        options.trajectory = trajectory;
        options.confusion = confusion;
        return simulate(out, options);
      },
      py::arg("out"), py::arg("scenario"), py::arg("frames"), py::arg("seed"), py::arg("sensor"), py::arg("labels"),
      py::arg("skew"), py::arg("point_times"), py::arg("ideal_sensor"), py::arg("trajectory"), py::arg("confusion"));
}

}  // namespace swicp::python
