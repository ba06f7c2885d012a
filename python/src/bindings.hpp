#pragma once
// Shared declarations of the swicp Python extension: one bind* function per concern (one .cpp each)
// and the numpy <-> C++ conversions they share. Everything here runs with the GIL held unless a
// function says otherwise.
#include <cstdint>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Geometry>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "swicp/core/ini.hpp"
#include "swicp/core/point_types.hpp"
#include "swicp/io/poses.hpp"
#include "swicp/io/scan_io.hpp"
#include "swicp/registration/semantic_icp.hpp"

namespace swicp::python {

namespace py = pybind11;

void bindErrors(py::module_& m);
void bindOdometry(py::module_& m);
void bindRegistration(py::module_& m);
void bindDatasets(py::module_& m);
void bindMetrics(py::module_& m);
void bindSim(py::module_& m);
void bindPseudoClasses(py::module_& m);

// --- arrays.cpp ---------------------------------------------------------------------------------------

/// The per-point inputs of a scan as Python handed them (None = absent).
struct ScanArrays {
  py::object points;  // N×3 or N×4 (x y z [intensity]), float32 or float64
  py::object labels;  // N, uint32 or uint16
  py::object probs;   // N, float32 in [0, 1]
  py::object times;   // N, float32 or float64, seconds since the sweep start
};

/// Builds a scan (sensor frame) from numpy arrays. Shapes and dtypes are checked (ValueError /
/// TypeError naming the argument); then, as the file readers do, points with a non-finite x, y, z or
/// intensity are dropped, and a scan with no finite point is a swicp::Error. `what` prefixes messages.
io::Scan scanFromArrays(const ScanArrays& arrays, const std::string& what);

/// A 4×4 float64 array (copy).
py::array_t<double> poseToArray(const Eigen::Isometry3d& pose);
/// Accepts 4×4, or 3×4 (the bottom row is implied); float or int; must be finite.
Eigen::Isometry3d poseFromArray(const py::handle& array, const std::string& what);
/// N×4×4 float64 (copy).
py::array_t<double> trajectoryToArray(const io::Trajectory& poses);
/// Accepts N×4×4, N×3×4 or N×12 (KITTI rows); must be finite.
io::Trajectory trajectoryFromArray(const py::handle& array, const std::string& what);

// --- config.cpp ---------------------------------------------------------------------------------------

/// The config file a user named: an existing path as is, else a file under the config search path
/// (findConfigFile), where a leading "configs/" is dropped so that "configs/semantickitti/default.ini"
/// works from any working directory.
std::filesystem::path resolveConfigPath(const std::string& name);
/// A config as the CLI builds it: the file, then every "section.key": value override applied in order
/// (values: bools as true/false, everything else str()). The ontology is the config's [dataset] ontology,
/// else `fallback_ontology` (the sequence's, as in the runner), else "semantickitti".
struct LoadedConfig {
  std::filesystem::path file;
  IniDocument doc;
  std::string ontology;
};
LoadedConfig loadConfig(const std::string& name, const py::dict& overrides,
                        const std::optional<std::string>& fallback_ontology);

// --- weight_callback.cpp --------------------------------------------------------------------------------

/// A Python callable as a SemanticICP weight function. The callable gets a dict of read-only numpy views
/// of the batch (valid only during the call) and returns N finite, non-negative weights. The ICP runs
/// without the GIL; the callback takes it. If the callable raises (or returns a bad array), the
/// registration fails and the exception is kept: rethrow() raises it in Python afterwards.
class PythonWeightFunction {
 public:
  explicit PythonWeightFunction(py::object callable);
  /// The function to hand to SemanticICP / OdometryPipeline; it refers to this object.
  [[nodiscard]] SemanticICP<ScanPoint>::WeightFunction function();
  /// Raises the kept exception, if any, and forgets it. Call with the GIL held.
  void rethrow();

 private:
  bool compute(const swicp_weight_batch& batch, float* weights, std::string& error);
  py::object callable_;
  std::exception_ptr pending_;
};

}  // namespace swicp::python
