// swicp.register: one SemanticICP alignment of a source scan to a target cloud, with uniform weights, a
// config's WeightPipeline, or a Python callable as the weight function.
#include <memory>
#include <optional>

#include <pybind11/stl.h>

#include "swicp/core/label_map.hpp"
#include "swicp/registration/target_normals.hpp"
#include "swicp/weighting/weight_pipeline.hpp"

#include "bindings.hpp"

namespace swicp::python {

namespace {

// The ICP defaults are SemanticICP's (registration::IcpSettings), so Python, C++ and the odometry agree.
const registration::IcpSettings kIcpDefaults{};

struct IcpSettings {
  double max_correspondence_distance = 1.0;
  int max_iterations = kIcpDefaults.max_iterations;
  unsigned min_correspondences = 20;
  double degeneracy_threshold = kIcpDefaults.degeneracy_threshold;
  double translation_tolerance = kIcpDefaults.translation_epsilon;
  double rotation_tolerance = kIcpDefaults.rotation_epsilon;
  int steps_per_iteration = kIcpDefaults.steps_per_iteration;
  unsigned threads = 1;
  std::uint64_t frame = 0;
};

/// The target as MapPoints: positions (+ intensity, labels, probabilities) through the scan checks;
/// given normals are attached by index, so the target must then be finite (nothing may be dropped).
pcl::PointCloud<MapPoint>::Ptr targetCloud(const ScanArrays& arrays, const py::object& normals) {
  const io::Scan scan = scanFromArrays(arrays, "target");
  auto cloud = std::make_shared<pcl::PointCloud<MapPoint>>(registration::toMapCloud(scan));
  if (normals.is_none()) return cloud;  // SemanticICP estimates PCA normals for a target without any
  const auto n = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(normals);
  const auto rows = static_cast<py::ssize_t>(py::len(arrays.points));
  if (!n || n.ndim() != 2 || n.shape(0) != rows || n.shape(1) != 3) {
    throw py::value_error("target_normals: expected an M×3 float array, one normal per target point");
  }
  if (static_cast<py::ssize_t>(cloud->size()) != rows) {
    throw py::value_error("target_normals: the target has non-finite points; drop them before passing normals");
  }
  for (std::size_t i = 0; i < cloud->size(); ++i) {
    (*cloud)[i].normal_x = n.data()[3 * i];
    (*cloud)[i].normal_y = n.data()[3 * i + 1];
    (*cloud)[i].normal_z = n.data()[3 * i + 2];
  }
  return cloud;
}

void configure(SemanticICP<ScanPoint>& icp, const IcpSettings& s) {
  icp.setMaxCorrespondenceDistance(s.max_correspondence_distance);
  icp.setMaximumIterations(s.max_iterations);
  icp.setMinimumCorrespondences(s.min_correspondences);
  icp.setDegeneracyThreshold(s.degeneracy_threshold);
  icp.setConvergenceTolerances(s.translation_tolerance, s.rotation_tolerance);
  icp.setStepsPerIteration(s.steps_per_iteration);
  icp.setNumberOfThreads(s.threads);
  icp.setFrameIndex(s.frame);
}

py::dict reportDict(const SemanticICP<ScanPoint>& icp) {
  const RegistrationReport& r = icp.report();
  py::dict d;
  d["iterations"] = r.iterations;
  d["correspondences"] = r.correspondences;
  d["converged"] = r.converged;
  d["degenerate"] = r.degenerate;
  d["eigenvalues"] = py::array_t<double>(6, r.eigenvalues.data());
  py::array_t<double> vectors({6, 6});
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) vectors.mutable_at(i, j) = r.eigenvectors(i, j);
  }
  d["eigenvectors"] = vectors;
  d["constrained_directions"] =
      py::cast(std::vector<bool>(r.constrained_directions.begin(), r.constrained_directions.end()));
  d["rms_residual"] = r.rms_residual;
  d["lever_arm"] = r.lever_arm;
  d["matched"] = r.matched;
  d["weight_sum"] = r.weight_sum;
  d["weight_error"] = r.weight_error;
  d["failure"] = r.failure;
  d["failure_reason"] = registrationFailureName(r.failure_reason);
  // The last iteration's positive-weight matches: (source index, target index) and their weights.
  const auto& pairs = icp.lastCorrespondences();
  py::array_t<std::int64_t> indices({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    indices.mutable_at(k, 0) = pairs[k].index_query;
    indices.mutable_at(k, 1) = pairs[k].index_match;
  }
  d["pairs"] = indices;
  d["weights"] = py::array_t<float>(static_cast<py::ssize_t>(icp.lastWeights().size()), icp.lastWeights().data());
  return d;
}

/// What computes the weights; kept alive for the whole alignment.
struct Weights {
  std::optional<WeightPipeline> pipeline;
  std::unique_ptr<PythonWeightFunction> callable;

  void install(SemanticICP<ScanPoint>& icp) {
    if (callable) icp.setWeightFunction(callable->function());
    if (pipeline) {
      icp.setWeightFunction([this](const swicp_weight_batch& batch, float* w, std::string& error) {
        return pipeline->compute(batch, w, error);
      });
    }
  }
};

Weights makeWeights(const py::object& weights, const std::optional<std::string>& ontology) {
  Weights out;
  if (weights.is_none()) return out;
  if (py::isinstance<py::str>(weights) || py::hasattr(weights, "__fspath__")) {
    const LoadedConfig config = loadConfig(py::str(weights).cast<std::string>(), py::dict(), ontology);
    out.pipeline = WeightPipeline::fromConfig(config.doc, LabelMap::builtin(config.ontology));
  } else {
    out.callable = std::make_unique<PythonWeightFunction>(weights);
  }
  return out;
}

py::tuple registerClouds(const ScanArrays& source_arrays, const ScanArrays& target_arrays,
                         const py::object& target_normals, const py::object& guess, const py::object& weights,
                         const std::optional<std::string>& ontology, const IcpSettings& settings) {
  auto source = std::make_shared<io::Scan>(scanFromArrays(source_arrays, "source"));
  const auto target = targetCloud(target_arrays, target_normals);
  const Eigen::Isometry3d start = guess.is_none() ? Eigen::Isometry3d::Identity() : poseFromArray(guess, "guess");
  Weights w = makeWeights(weights, ontology);
  SemanticICP<ScanPoint> icp;
  configure(icp, settings);
  w.install(icp);
  icp.setInputSource(source);
  {
    py::gil_scoped_release release;
    icp.setInputTarget(target);  // may estimate normals: no Python involved
    io::Scan aligned;
    icp.align(aligned, start.matrix().cast<float>());
  }
  if (w.callable) w.callable->rethrow();
  Eigen::Isometry3d result;
  result.matrix() = icp.getFinalTransformation().cast<double>();
  return py::make_tuple(poseToArray(result), reportDict(icp));
}

}  // namespace

void bindRegistration(py::module_& m) {
  m.def(
      "register",
      [](py::object source, py::object target, py::object guess, py::object weights, py::object source_labels,
         py::object source_probs, py::object target_labels, py::object target_probs, py::object target_normals,
         std::optional<std::string> ontology, double max_correspondence_distance, int max_iterations,
         unsigned min_correspondences, double degeneracy_threshold, double translation_tolerance,
         double rotation_tolerance, int steps_per_iteration, unsigned threads, std::uint64_t frame) {
        const IcpSettings settings{max_correspondence_distance,
                                   max_iterations,
                                   min_correspondences,
                                   degeneracy_threshold,
                                   translation_tolerance,
                                   rotation_tolerance,
                                   steps_per_iteration,
                                   threads,
                                   frame};
        return registerClouds(
            ScanArrays{std::move(source), std::move(source_labels), std::move(source_probs), py::none()},
            ScanArrays{std::move(target), std::move(target_labels), std::move(target_probs), py::none()},
            target_normals, guess, weights, ontology, settings);
      },
      py::arg("source"), py::arg("target"), py::arg("guess") = py::none(), py::arg("weights") = py::none(),
      py::kw_only(), py::arg("source_labels") = py::none(), py::arg("source_probs") = py::none(),
      py::arg("target_labels") = py::none(), py::arg("target_probs") = py::none(),
      py::arg("target_normals") = py::none(), py::arg("ontology") = py::none(),
      py::arg("max_correspondence_distance") = 1.0, py::arg("max_iterations") = kIcpDefaults.max_iterations,
      py::arg("min_correspondences") = 20U, py::arg("degeneracy_threshold") = kIcpDefaults.degeneracy_threshold,
      py::arg("translation_tolerance") = kIcpDefaults.translation_epsilon,
      py::arg("rotation_tolerance") = kIcpDefaults.rotation_epsilon,
      py::arg("steps_per_iteration") = kIcpDefaults.steps_per_iteration, py::arg("threads") = 1U, py::arg("frame") = 0U,
      "Aligns source (sensor frame) to target; returns (4×4 transform, report dict). weights: None (uniform), "
      "a config file (its [pipeline]) or a callable(batch dict) -> N weights.");
}

}  // namespace swicp::python
