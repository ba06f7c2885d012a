#pragma once
// Geometric pseudo-classes: a label for every point of a scan that came without one, from its local
// geometry only, so the class weights act on unlabelled recordings too (issue #14 of the brief).
//
// Per point, from its neighbours within `radius` in the same (voxel-subsampled) cloud: the local
// covariance's eigenvalues l1 >= l2 >= l3 give linearity (l1 - l2) / l1, planarity (l2 - l3) / l1 and
// scatter l3 / l1 (Demantke et al. 2011, the features PCL's and CloudCompare's classifiers use), its
// eigenvectors the normal and the principal direction; a 2-D grid of lowest returns gives the height
// above the local ground. The rules (decide()) map these to a pseudo-class, and each pseudo-class to a
// class of the dataset's ontology (road, terrain, building, pole, vegetation, unlabeled). The
// probability says how clear the decision was; C_sem uses it like a network's softmax.
//
// With an earlier scan's range image and this scan's predicted pose, a point above the ground that the
// earlier rays passed well beyond becomes "possibly dynamic" (the ontology's moving or dynamic class):
// something stands where there was nothing half a second ago (free_space.hpp).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "swicp/core/label_map.hpp"
#include "swicp/odometry/free_space.hpp"
#include "swicp/odometry/preprocess.hpp"

namespace swicp::odometry {

enum class PseudoClass : std::uint8_t { smooth_ground, rough_ground, structure, pole, scatter, changed, unknown };
inline constexpr std::size_t kPseudoClassCount = 7;

/// What the rules look at, for one point.
struct LocalGeometry {
  int neighbours = 0;
  double linearity = 0.0;
  double planarity = 0.0;
  double scatter = 0.0;
  double roughness = 0.0;            // m: sqrt(l3), the spread along the normal
  double normal_vertical = 0.0;      // |n_z| of the normal (1 = horizontal surface)
  double axis_vertical = 0.0;        // |e1_z| of the principal direction (1 = upright line)
  double height_above_ground = 0.0;  // m
};

struct PseudoLabel {
  PseudoClass pseudo_class = PseudoClass::unknown;
  float probability = 0.5F;
};

/// The rules, on their own so they can be read and tested: `spacing` is the cloud's point spacing
/// (the map voxel), which sets what counts as "near the ground" and "rough".
PseudoLabel decide(const LocalGeometry& g, double spacing);

/// The earlier scan a scan is compared with, and where the scan is predicted to be (sensor -> world).
struct ChangeView {
  const RangeImage* past = nullptr;
  Eigen::Isometry3d sensor_pose = Eigen::Isometry3d::Identity();
};

/// What the change test saw in one scan.
struct ChangeCount {
  std::size_t tested = 0;   // points above the ground, low enough to be a road user
  std::size_t changed = 0;  // of those, marked possibly dynamic
  bool trusted = true;      // false: too many changes to believe (a wrong prediction), none were marked
};

class PseudoClassifier {
 public:
  /// Pseudo-classes become classes of `labels`' ontology (first class of the matching category when the
  /// preferred name is absent; unlabeled for `unknown`).
  explicit PseudoClassifier(const LabelMap& labels);

  /// Labels every point of `points` (sensor frame, z up, subsampled at `spacing`): label, probability.
  /// With `view`, points in space its earlier scan saw through become possibly dynamic (PseudoClass::changed).
  ChangeCount classify(Cloud& points, double spacing, const ChangeView& view = {}) const;
  /// The geometry of every point, in order (what classify() decides on).
  [[nodiscard]] static std::vector<LocalGeometry> describe(const Cloud& points, double spacing);

  [[nodiscard]] std::uint32_t classId(PseudoClass c) const { return ids_[static_cast<std::size_t>(c)]; }

 private:
  /// Turns points in space the view's earlier scan saw through into PseudoClass::changed (see the file comment).
  static ChangeCount markChanges(const Cloud& points, const std::vector<LocalGeometry>& geometry, double spacing,
                                 const ChangeView& view, std::vector<PseudoLabel>& labels);

  std::array<std::uint32_t, kPseudoClassCount> ids_{};
};

/// True when some point carries a label other than the ontology's unlabeled id (0).
bool hasLabels(const Cloud& scan);

}  // namespace swicp::odometry
