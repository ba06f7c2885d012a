#pragma once
// The non-templated heart of swicp's registration: weighted point-to-plane Gauss-Newton on SE(3).
// Both WeightedPointToPlaneEstimation (the PCL estimator) and SemanticICP feed it structure-of-arrays
// views, so the arithmetic is compiled once, in one translation unit, in double precision.
#include <array>
#include <cstddef>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace swicp::registration {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Correspondences as parallel arrays (xyz interleaved, length 3*count). `weight` may be null (uniform 1).
/// Terms with a non-finite point, a non-finite or zero normal, or a weight that is not finite and > 0
/// contribute nothing.
struct PointToPlaneTerms {
  std::size_t count = 0;
  const float* source_xyz = nullptr;
  const float* target_xyz = nullptr;
  const float* target_normal = nullptr;
  const float* weight = nullptr;
};

struct PointToPlaneSolverOptions {
  int max_iterations = 10;           ///< Gauss-Newton steps on the fixed correspondences
  double step_tolerance = 1e-10;     ///< stop when |Δθ|·L and |Δt| are both below this (metres)
  bool levenberg_marquardt = false;  ///< damp with λ·diag(H) and reject steps that raise the cost
  double initial_lambda = 1e-4;
  /// A direction whose eigenvalue is below ratio × the largest one is reported unconstrained and not
  /// updated (0 disables the projection; the system is then solved with LDLT).
  double degeneracy_ratio = 0.0;
};

/// What the solver found. The 6×6 system is expressed about the weighted centroid c of the source
/// points with the rotation scaled by the lever arm L (RMS distance to c), so its eigenvalues all have
/// units of weight·m² and can be compared: parameters are (L·ω, t), ω the rotation vector about c.
struct PointToPlaneSolution {
  Eigen::Isometry3d increment = Eigen::Isometry3d::Identity();  ///< maps source points onto targets
  Vector6d eigenvalues = Vector6d::Zero();                      ///< ascending, of the last linearised system
  Matrix6d eigenvectors = Matrix6d::Identity();                 ///< columns match eigenvalues, order (L·ω, t)
  std::array<bool, 6> constrained{};  ///< per eigen-direction: updated (true) or projected out
  bool degenerate = false;            ///< some direction was projected out
  bool valid = false;                 ///< at least one usable term and a finite solution
  int iterations = 0;
  std::size_t used_terms = 0;
  double weight_sum = 0.0;
  double initial_cost = 0.0;  ///< Σ w r² before the increment
  double final_cost = 0.0;    ///< Σ w r² after the increment
  /// Predicted 1-σ error of the translation at the given correspondences (m), as the displacement of
  /// the source's weighted centroid (the solver's translation parameter, not the sensor origin): the
  /// root of the trace of the translation block of H⁻¹ (Σ (w r)² J Jᵀ) H⁻¹, residuals taken as
  /// independent. Infinite when H is singular.
  double translation_sigma = 0.0;
  double lever_arm = 1.0;  ///< L in metres
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

/// Minimises Σ w_i (n_iᵀ(T p_i − q_i))² over T ∈ SE(3), starting from the identity.
PointToPlaneSolution solvePointToPlane(const PointToPlaneTerms& terms, const PointToPlaneSolverOptions& options);

}  // namespace swicp::registration
