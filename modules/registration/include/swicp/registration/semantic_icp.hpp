#pragma once
// swicp::SemanticICP: semantic-weighted point-to-plane ICP as a pcl::Registration.
//
//   swicp::SemanticICP<> icp;                      // source = swicp::ScanPoint (or pcl::PointXYZ)
//   icp.setInputSource(scan);
//   icp.setTargetMap(voxel_map);                    // or icp.setInputTarget(map_cloud)
//   icp.setWeightFunction(...);                     // optional; uniform weights otherwise
//   icp.align(aligned, guess);
//   if (icp.hasConverged()) pose = icp.getFinalTransformation();
//
// Each iteration: transform the source by the current estimate, match every point to its nearest
// target point within getMaxCorrespondenceDistance(), hand the correspondences (world frame) to the
// weight function as a swicp_weight_batch, drop zero weights, take one weighted point-to-plane
// Gauss-Newton step in which poorly constrained directions are not updated, and stop when the step is
// below the tolerances. Implementation and explicit instantiations: src/semantic_icp.cpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <pcl/point_types.h>
#include <pcl/registration/registration.h>

#include "swicp/core/point_types.hpp"
#include "swicp/registration/icp_settings.hpp"
#include "swicp/registration/map_correspondence_estimation.hpp"
#include "swicp/registration/point_to_plane_solver.hpp"
#include "swicp/weighting/plugin_api.h"

// PCL 1.13's Registration::initCompute() does not compile when source and target point types differ
// (it hands a source KD-tree to a target-typed setter), nor does getFitnessScore(). These explicit
// specialisations, defined in semantic_icp.cpp, make pcl::Registration<ScanPoint|PointXYZ, MapPoint>
// usable; getFitnessScore() on a SemanticICP through a base pointer forwards to SemanticICP's.
template <>
bool pcl::Registration<swicp::ScanPoint, swicp::MapPoint, float>::initCompute();
template <>
bool pcl::Registration<pcl::PointXYZ, swicp::MapPoint, float>::initCompute();
template <>
double pcl::Registration<swicp::ScanPoint, swicp::MapPoint, float>::getFitnessScore(double max_range);
template <>
double pcl::Registration<pcl::PointXYZ, swicp::MapPoint, float>::getFitnessScore(double max_range);

namespace swicp {

/// Why a registration stopped early (its final transformation is then the guess).
enum class RegistrationFailure {
  none,                     ///< ran to convergence or to the iteration cap (converged tells which)
  no_target,                ///< no target points
  weight_function,          ///< the weight function failed (weight_error says why)
  too_few_correspondences,  ///< fewer positive-weight correspondences than the minimum
  unsolvable,               ///< the point-to-plane system could not be solved
};

/// The enum's name as written above ("none", "weight_function", ...).
const char* registrationFailureName(RegistrationFailure failure);

/// What the last align() did. Eigen-quantities are those of the last iteration's 6×6 system, in the
/// solver's parameters (L·ω about the source centroid, t): see PointToPlaneSolution.
struct RegistrationReport {
  int iterations = 0;
  std::size_t correspondences = 0;  ///< positive-weight correspondences of the last iteration
  bool converged = false;
  bool degenerate = false;  ///< some direction was not updated in the last iteration
  Eigen::Matrix<double, 6, 1> eigenvalues = Eigen::Matrix<double, 6, 1>::Zero();  ///< ascending
  std::array<bool, 6> constrained_directions{};  ///< per eigenvalue: updated (true) or held
  double rms_residual = 0.0;                     ///< sqrt(Σ w r² / Σ w) of the last iteration's correspondences
  /// Predicted 1-σ error of the translation (m) at the last iteration's correspondences (PointToPlaneSolution).
  double translation_sigma = 0.0;
  std::string weight_error;  ///< the weight function's message when it failed
  // Extensions beyond the shared contract:
  Eigen::Matrix<double, 6, 6> eigenvectors = Eigen::Matrix<double, 6, 6>::Identity();  ///< columns
  double lever_arm = 1.0;   ///< L (m) scaling the rotation parameters
  std::size_t matched = 0;  ///< matches with a usable normal, before weighting
  double weight_sum = 0.0;
  /// Why the registration stopped early (final transformation = guess), and the same as a message;
  /// none / empty when it ran to convergence or to the iteration cap (then converged tells which).
  RegistrationFailure failure_reason = RegistrationFailure::none;
  std::string failure;
};

template <typename PointSource = ScanPoint>
class SemanticICP : public pcl::Registration<PointSource, MapPoint, float> {
 public:
  using Base = pcl::Registration<PointSource, MapPoint, float>;
  using Ptr = std::shared_ptr<SemanticICP>;
  using ConstPtr = std::shared_ptr<const SemanticICP>;
  using Matrix4 = typename Base::Matrix4;
  using PointCloudSource = typename Base::PointCloudSource;
  using PointCloudTarget = typename Base::PointCloudTarget;
  using PointCloudTargetConstPtr = typename Base::PointCloudTargetConstPtr;
  /// Writes batch.count non-negative weights; returns false (with a message) to fail the registration.
  using WeightFunction = std::function<bool(const swicp_weight_batch&, float* weights, std::string& error)>;

  SemanticICP();

  /// A plain target cloud: its KD-tree is built once here. If no point has a usable normal, normals are
  /// estimated (PCA over the k nearest points, see setNormalNeighbours) on a private copy.
  void setInputTarget(const PointCloudTargetConstPtr& cloud) override;
  /// A VoxelMap target: queried through the map's own index; its live cloud becomes the target.
  void setTargetMap(std::shared_ptr<const map::VoxelMap> map);
  [[nodiscard]] const std::shared_ptr<const map::VoxelMap>& targetMap() const;

  void setWeightFunction(WeightFunction weight_function) { weight_function_ = std::move(weight_function); }
  /// Frame index passed to the weight function in swicp_weight_batch::frame.
  void setFrameIndex(std::uint64_t frame) { frame_ = frame; }
  /// Threads for the correspondence search; 0 = all hardware threads. Results do not depend on it.
  void setNumberOfThreads(unsigned threads);
  /// max_iterations, the convergence tolerances, the degeneracy threshold and the steps per iteration at
  /// once; the constructor applies IcpSettings{} (the odometry's [registration] defaults).
  void apply(const registration::IcpSettings& settings);
  /// Directions whose eigenvalue is below ratio × the largest are held at the guess (default 1e-2).
  void setDegeneracyThreshold(double ratio) { solver_.degeneracy_ratio = ratio; }
  /// Gauss-Newton steps per correspondence search (default 1: weights are re-evaluated every step).
  void setStepsPerIteration(int steps) { solver_.max_iterations = steps; }
  /// Fewer positive-weight correspondences than this fails the registration (default 20).
  void setMinimumCorrespondences(unsigned count) { this->min_number_correspondences_ = count; }
  /// Converged when an update moves less than `translation` metres and turns less than `rotation`
  /// radians. Sets PCL's epsilons with PCL's meaning: transformation epsilon = squared translation,
  /// rotation epsilon = cosine of the angle. Defaults 1e-3 m and 1e-3 rad.
  void setConvergenceTolerances(double translation, double rotation);
  /// k for target normal estimation in setInputTarget (default 10).
  void setNormalNeighbours(int k) { normal_neighbours_ = k; }

  [[nodiscard]] const RegistrationReport& report() const { return report_; }
  /// The last iteration's positive-weight correspondences (index_query = source index, index_match =
  /// target index, distance = squared distance) and their weights, aligned.
  [[nodiscard]] const pcl::Correspondences& lastCorrespondences() const { return correspondences_; }
  [[nodiscard]] const std::vector<float>& lastWeights() const { return weights_; }

  /// PCL's meaning: mean squared distance from the aligned source points to their nearest target points,
  /// over the points whose squared distance is <= max_range. With a VoxelMap target the search radius
  /// is also capped at getMaxCorrespondenceDistance() (a voxel search cannot be unbounded).
  double getFitnessScore(double max_range = std::numeric_limits<double>::max());

 protected:
  void computeTransformation(PointCloudSource& output, const Matrix4& guess) override;

 private:
  struct Workspace;
  bool fail(RegistrationFailure reason, const std::string& why, const Matrix4& guess);
  // One iteration: match (the batch from the moved source), weigh (the weight function), solve.
  bool iterate(Workspace& ws, Eigen::Isometry3d& pose, int iteration, const Matrix4& guess);
  void match(Workspace& ws, const Eigen::Isometry3d& pose);
  bool computeWeights(Workspace& ws, int iteration);
  void keepWeightedCorrespondences(const Workspace& ws);
  bool solve(const Workspace& ws, Eigen::Isometry3d& pose, int iteration, const Matrix4& guess);

  typename registration::MapCorrespondenceEstimation<PointSource>::Ptr correspondence_search_;
  WeightFunction weight_function_;
  registration::PointToPlaneSolverOptions solver_;
  std::uint64_t frame_ = 0;
  int normal_neighbours_ = 10;
  RegistrationReport report_;
  pcl::Correspondences correspondences_;
  std::vector<float> weights_;
};

extern template class SemanticICP<ScanPoint>;
extern template class SemanticICP<pcl::PointXYZ>;

namespace registration {
using swicp::RegistrationReport;
using swicp::SemanticICP;
}  // namespace registration

}  // namespace swicp
