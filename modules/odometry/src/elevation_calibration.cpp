#include "swicp/odometry/elevation_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>

#include "swicp/core/rotation.hpp"

namespace swicp::odometry {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
// A pair is one street seen twice: below this many ground and wall correspondences it says little.
constexpr std::size_t kMinPairCorrespondences = 200;
// Points queried per pair: enough for a 0.005° formal uncertainty, a bounded cost on dense scans.
constexpr std::size_t kMaxQueries = 4000;
constexpr int kIterations = 5;  // from the odometry's relative pose and no correction: 2-3 suffice
// Residuals (m) beyond the Huber corner are down-weighted, beyond the cut ignored: parked and moving
// cars, vegetation. The bias itself moves points by centimetres.
constexpr double kHuberCorner = 0.05;
constexpr double kResidualCut = 0.3;
// Below this planarity a kept point's normal is too vague for a centimetre residual.
constexpr float kMinPlanarity = 0.5F;
// Pairs disagree by more than their formal variances say (the street's shape leaks into each): this
// floor, in rad, keeps one long straight pair from outweighing the rest.
constexpr double kPairSigmaFloor = 0.01 * kDegree;

/// How a point moves when its elevation turns by a small angle: d/dc of correctVerticalAngle at 0.
Eigen::Vector3d elevationDerivative(const Eigen::Vector3d& p) {
  const double horizontal = std::hypot(p.x(), p.y());
  if (!(horizontal > 1e-6)) return Eigen::Vector3d::Zero();
  return {-p.x() * p.z() / horizontal, -p.y() * p.z() / horizontal, horizontal};
}

/// The rigid motion of a step (rotation vector, translation), applied on the left.
Eigen::Isometry3d stepMotion(const Eigen::Matrix<double, 6, 1>& step) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = swicp::rotationFromVector(step.head<3>());
  t.translation() = step.tail<3>();
  return t;
}

/// Normal equations of one pass: unknowns (rotation, translation, correction), left-perturbed.
struct PairSystem {
  Eigen::Matrix<double, 7, 7> hessian = Eigen::Matrix<double, 7, 7>::Zero();
  Eigen::Matrix<double, 7, 1> gradient = Eigen::Matrix<double, 7, 1>::Zero();
  double weighted_squares = 0.0;
  double weight_sum = 0.0;
  std::size_t correspondences = 0;
};

PairSystem buildSystem(const map::VoxelMap& key, double key_offset, const Cloud& source, std::size_t stride,
                       const Eigen::Isometry3d& transform, double correction, double max_distance) {
  PairSystem s;
  std::vector<Eigen::Vector3d> moved_points;
  std::vector<int> nearest;
  for (std::size_t i = 0; i < source.size(); i += stride) {
    const Eigen::Vector3d p(source[i].x, source[i].y, source[i].z);
    moved_points.push_back(transform * (p + correction * elevationDerivative(p)));
    nearest.push_back(key.nearest(moved_points.back().cast<float>(), static_cast<float>(max_distance), nullptr));
  }
  key.updateNormals(nearest.data(), nearest.size());  // a lazy map estimates only the normals read below
  const auto& points = key.points();
  for (std::size_t m = 0; m < nearest.size(); ++m) {
    const std::size_t i = m * stride;
    const Eigen::Vector3d p(source[i].x, source[i].y, source[i].z);
    const Eigen::Vector3d& moved = moved_points[m];
    const int index = nearest[m];
    if (index < 0) continue;
    const MapPoint& k = points[static_cast<std::size_t>(index)];
    if (!(k.planarity >= kMinPlanarity)) continue;
    const Eigen::Vector3d n(k.normal_x, k.normal_y, k.normal_z);
    const Eigen::Vector3d q(k.x, k.y, k.z);
    const Eigen::Vector3d q_derivative = elevationDerivative(q);
    const double r = n.dot(moved - (q + (correction + key_offset) * q_derivative));
    if (!(std::abs(r) <= kResidualCut)) continue;
    Eigen::Matrix<double, 7, 1> j;
    j.head<3>() = moved.cross(n);
    j.segment<3>(3) = n;
    j(6) = n.dot(transform.linear() * elevationDerivative(p)) - n.dot(q_derivative);
    const double w = std::abs(r) <= kHuberCorner ? 1.0 : kHuberCorner / std::abs(r);
    s.hessian.noalias() += w * j * j.transpose();
    s.gradient.noalias() += w * r * j;
    s.weighted_squares += w * r * r;
    s.weight_sum += w;
    ++s.correspondences;
  }
  return s;
}

}  // namespace

std::optional<PairMeasurement> measureElevationPair(const map::VoxelMap& key, double key_rad, const Cloud& source,
                                                    double source_rad, const Eigen::Isometry3d& guess,
                                                    double max_distance) {
  if (key.empty() || source.empty()) return std::nullopt;
  // The unknown is the correction the source still needs; the key needs it plus what it lacks against
  // the source's own (the applied correction may have changed between the two scans).
  const double key_offset = source_rad - key_rad;
  const std::size_t stride = std::max<std::size_t>(1, source.size() / kMaxQueries);
  Eigen::Isometry3d transform = guess;
  double correction = 0.0;
  PairSystem s;
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    s = buildSystem(key, key_offset, source, stride, transform, correction, max_distance);
    if (s.correspondences < kMinPairCorrespondences) return std::nullopt;
    const Eigen::LDLT<Eigen::Matrix<double, 7, 7>> solver(s.hessian);
    if (solver.info() != Eigen::Success) return std::nullopt;
    const Eigen::Matrix<double, 7, 1> step = -solver.solve(s.gradient);
    if (!step.allFinite()) return std::nullopt;
    transform = stepMotion(step.head<6>()) * transform;
    correction += step(6);
    if (step.head<6>().norm() < 1e-6 && std::abs(step(6)) < 1e-7) break;
  }
  // The correction's marginal variance: the pose is as unknown as the correction.
  const Eigen::Matrix<double, 7, 7> covariance = s.hessian.inverse();
  const double residual_variance = s.weighted_squares / std::max(1.0, s.weight_sum - 7.0);
  const double variance = residual_variance * covariance(6, 6);
  if (!std::isfinite(correction) || !(variance > 0.0) || !std::isfinite(variance)) return std::nullopt;
  return PairMeasurement{source_rad + correction, variance, s.correspondences};
}

map::VoxelMapConfig keptScanMapConfig(map::VoxelMapConfig map, double map_voxel) {
  // One scan is sparser than the local map, which many scans fill: a wider radius finds its neighbours.
  map.normal_radius = std::max(map.normal_radius, 2.5 * map_voxel);
  // Voxels as large as that radius: a neighbourhood is then 27 voxels, not 125 (a third of the cost),
  // and room in each for what a one-scan subset puts there.
  map.voxel_size = std::max(map.voxel_size, map.normal_radius);
  map.max_points_per_voxel = std::max<std::size_t>(map.max_points_per_voxel, 100);
  map.max_radius = 1e5;  // the kept scan is never pruned
  return map;
}

ElevationCalibrator::ElevationCalibrator(const Settings& settings) : settings_(settings) {
  settings_.map = keptScanMapConfig(settings.map, settings.map_voxel);
}

void ElevationCalibrator::observe(const Cloud& map_points, const Cloud& source, const Eigen::Isometry3d& pose) {
  if (!enabled() || map_points.empty()) return;
  // The scans were corrected by what is applied now: observe() is the only place that changes it.
  const double applied_rad = estimate_.applied_deg * kDegree;
  if (!keyframe_) {
    keep(map_points, pose, applied_rad);
    return;
  }
  const Eigen::Isometry3d relative = keyframe_->pose.inverse() * pose;
  const double travelled = relative.translation().norm();
  if (travelled < settings_.baseline) return;
  // Much farther than the baseline (sparse keyframes, a gap): the scans may hardly overlap; start again.
  if (travelled <= 3.0 * settings_.baseline) {
    const double max_distance = 2.0 * settings_.map_voxel;
    if (const auto m = measureElevationPair(*keyframe_->map, keyframe_->applied_rad, source, applied_rad, relative,
                                            max_distance)) {
      fuse(*m);
    }
  }
  keep(map_points, pose, applied_rad);
}

void ElevationCalibrator::keep(const Cloud& map_points, const Eigen::Isometry3d& pose, double applied_rad) {
  auto key = std::make_unique<map::VoxelMap>(settings_.map);
  key->insert(map_points, 0);
  keyframe_ = Keyframe{std::move(key), pose, applied_rad};
}

void ElevationCalibrator::fuse(const PairMeasurement& m) {
  measurements_.push_back(m);
  // Precision-weighted mean, with a weight cap (the floor on each pair's sigma) and, from three pairs
  // on, pairs farther than 3 sigma from the median down-weighted: one pair on a ramp must not pull it.
  std::vector<double> values;
  values.reserve(measurements_.size());
  for (const auto& x : measurements_) values.push_back(x.correction);
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
  const double median = values[values.size() / 2];
  std::vector<double> weights;
  weights.reserve(measurements_.size());
  double weight_sum = 0.0, weighted = 0.0;
  for (const auto& x : measurements_) {
    const double sigma = std::sqrt(x.variance + kPairSigmaFloor * kPairSigmaFloor);
    double w = 1.0 / (sigma * sigma);
    const double distance = std::abs(x.correction - median);
    if (measurements_.size() >= 3 && distance > 3.0 * sigma) w *= 3.0 * sigma / distance;
    weights.push_back(w);
    weight_sum += w;
    weighted += w * x.correction;
  }
  const double mean = weighted / weight_sum;
  double chi_square = 0.0;
  for (std::size_t i = 0; i < measurements_.size(); ++i) {
    const double d = measurements_[i].correction - mean;
    chi_square += weights[i] * d * d;
  }
  const double formal = 1.0 / std::sqrt(weight_sum);
  // Pairs scattering more than their variances say widen the uncertainty (chi² per degree of freedom).
  const double dof = std::max(1.0, static_cast<double>(measurements_.size()) - 1.0);
  const double scatter = formal * std::sqrt(std::max(1.0, chi_square / dof));
  estimate_.estimate_deg = mean / kDegree;
  estimate_.sigma_deg = std::max(formal, scatter) / kDegree;
  estimate_.spread_deg = std::sqrt(chi_square / weight_sum) / kDegree;
  estimate_.pairs = measurements_.size();
  const bool observable = static_cast<int>(estimate_.pairs) >= settings_.min_pairs &&
                          estimate_.sigma_deg <= settings_.max_sigma_deg &&
                          estimate_.spread_deg <= settings_.max_spread_deg;
  if (settings_.mode == ElevationCalibration::on || observable) estimate_.applied_deg = estimate_.estimate_deg;
}

}  // namespace swicp::odometry
