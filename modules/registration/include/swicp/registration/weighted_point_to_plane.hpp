#pragma once
// A pcl::registration::TransformationEstimation that minimises Σ w_i (n_iᵀ(T p_i − q_i))² exactly
// (Gauss-Newton on SE(3), optionally Levenberg-Marquardt), with weights from a separate array.
// pcl::Correspondence::weight shares storage with `distance`, so it cannot carry weights through
// PCL's rejectors and convergence criteria; setWeights() takes them aligned with the correspondences
// (or with the point pairs for the other overloads). Without weights every term weighs 1.
//
// Usage inside stock PCL (PointTarget needs normal_x/normal_y/normal_z):
//   pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointNormal> icp;
//   icp.setTransformationEstimation(
//       std::make_shared<swicp::registration::WeightedPointToPlaneEstimation<pcl::PointXYZ, pcl::PointNormal>>());
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <pcl/correspondence.h>
#include <pcl/point_cloud.h>
#include <pcl/registration/transformation_estimation.h>

#include "swicp/core/error.hpp"
#include "swicp/registration/point_to_plane_solver.hpp"

namespace swicp::registration {

template <typename PointSource, typename PointTarget, typename Scalar = float>
class WeightedPointToPlaneEstimation
    : public pcl::registration::TransformationEstimation<PointSource, PointTarget, Scalar> {
 public:
  using Ptr = std::shared_ptr<WeightedPointToPlaneEstimation>;
  using ConstPtr = std::shared_ptr<const WeightedPointToPlaneEstimation>;
  using Matrix4 = typename pcl::registration::TransformationEstimation<PointSource, PointTarget, Scalar>::Matrix4;

  WeightedPointToPlaneEstimation() = default;

  /// Weights for the next estimations, aligned with the correspondences (or point pairs); empty = uniform.
  void setWeights(std::vector<float> weights) { weights_ = std::move(weights); }
  void clearWeights() { weights_.clear(); }
  const std::vector<float>& weights() const { return weights_; }

  void setSolverOptions(const PointToPlaneSolverOptions& options) { options_ = options; }
  const PointToPlaneSolverOptions& solverOptions() const { return options_; }
  /// Gauss-Newton steps per estimation on the fixed correspondences (default 10; 1 = one linearised step).
  void setMaxIterations(int iterations) { options_.max_iterations = iterations; }
  void setLevenbergMarquardt(bool enabled) { options_.levenberg_marquardt = enabled; }
  /// See PointToPlaneSolverOptions::degeneracy_ratio (default 0: plain LDLT).
  void setDegeneracyRatio(double ratio) { options_.degeneracy_ratio = ratio; }

  /// The last estimation's solution, including the 6×6 system's eigenvalues (ascending).
  const PointToPlaneSolution& lastSolution() const { return last_; }
  const Vector6d& eigenvalues() const { return last_.eigenvalues; }

  void estimateRigidTransformation(const pcl::PointCloud<PointSource>& src, const pcl::PointCloud<PointTarget>& tgt,
                                   Matrix4& transformation) const override {
    checkSizes(src.size(), tgt.size(), "point pairs");
    gatherAndSolve(
        src.size(),
        [&](std::size_t i) {
          return std::pair{&src[i], &tgt[i]};
        },
        transformation);
  }

  void estimateRigidTransformation(const pcl::PointCloud<PointSource>& src, const pcl::Indices& indices_src,
                                   const pcl::PointCloud<PointTarget>& tgt, Matrix4& transformation) const override {
    checkSizes(indices_src.size(), tgt.size(), "source indices");
    gatherAndSolve(
        indices_src.size(),
        [&](std::size_t i) {
          return std::pair{&src[static_cast<std::size_t>(indices_src[i])], &tgt[i]};
        },
        transformation);
  }

  void estimateRigidTransformation(const pcl::PointCloud<PointSource>& src, const pcl::Indices& indices_src,
                                   const pcl::PointCloud<PointTarget>& tgt, const pcl::Indices& indices_tgt,
                                   Matrix4& transformation) const override {
    checkSizes(indices_src.size(), indices_tgt.size(), "source indices");
    gatherAndSolve(
        indices_src.size(),
        [&](std::size_t i) {
          return std::pair{&src[static_cast<std::size_t>(indices_src[i])],
                           &tgt[static_cast<std::size_t>(indices_tgt[i])]};
        },
        transformation);
  }

  void estimateRigidTransformation(const pcl::PointCloud<PointSource>& src, const pcl::PointCloud<PointTarget>& tgt,
                                   const pcl::Correspondences& correspondences,
                                   Matrix4& transformation) const override {
    gatherAndSolve(
        correspondences.size(),
        [&](std::size_t i) {
          const pcl::Correspondence& c = correspondences[i];
          return std::pair{&src[static_cast<std::size_t>(c.index_query)],
                           &tgt[static_cast<std::size_t>(c.index_match)]};
        },
        transformation);
  }

 private:
  void checkSizes(std::size_t sources, std::size_t targets, const char* what) const {
    if (sources != targets)
      throw Error("WeightedPointToPlaneEstimation: " + std::to_string(sources) + " " + what + " but " +
                  std::to_string(targets) + " target points");
  }

  template <typename PairAt>
  void gatherAndSolve(std::size_t count, PairAt pairAt, Matrix4& transformation) const {
    if (!weights_.empty() && weights_.size() != count)
      throw Error("WeightedPointToPlaneEstimation: " + std::to_string(weights_.size()) + " weights for " +
                  std::to_string(count) + " correspondences");
    std::vector<float> buffer(9 * count);
    float* source = buffer.data();
    float* target = source + 3 * count;
    float* normal = target + 3 * count;
    for (std::size_t i = 0; i < count; ++i) {
      const auto [p, q] = pairAt(i);
      source[3 * i] = p->x, source[3 * i + 1] = p->y, source[3 * i + 2] = p->z;
      target[3 * i] = q->x, target[3 * i + 1] = q->y, target[3 * i + 2] = q->z;
      normal[3 * i] = q->normal_x, normal[3 * i + 1] = q->normal_y, normal[3 * i + 2] = q->normal_z;
    }
    const PointToPlaneTerms terms{count, source, target, normal, weights_.empty() ? nullptr : weights_.data()};
    last_ = solvePointToPlane(terms, options_);
    transformation = last_.increment.matrix().template cast<Scalar>();
  }

  std::vector<float> weights_;
  PointToPlaneSolverOptions options_;
  mutable PointToPlaneSolution last_;  // estimation is const in PCL's interface; this is diagnostics only
};

}  // namespace swicp::registration
