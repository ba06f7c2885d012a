// SemanticICP and the PCL 1.13 Registration fixes, compiled once for ScanPoint and pcl::PointXYZ sources.
#include "swicp/registration/semantic_icp.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "swicp/core/rotation.hpp"
#include "swicp/map/voxel_map.hpp"
#include "swicp/registration/target_normals.hpp"

// Registration::initCompute as PCL writes it, minus handing the source KD-tree to the correspondence
// estimator (whose setter is typed for the target in PCL 1.13, so the original does not compile).
#define SWICP_REGISTRATION_FIXES(SOURCE)                                                                               \
  template <>                                                                                                          \
  bool pcl::Registration<SOURCE, swicp::MapPoint, float>::initCompute() {                                              \
    if (!target_) {                                                                                                    \
      PCL_ERROR("[pcl::registration::%s::compute] No input target dataset was given!\n", getClassName().c_str());      \
      return false;                                                                                                    \
    }                                                                                                                  \
    if (target_cloud_updated_ && !force_no_recompute_) {                                                               \
      tree_->setInputCloud(target_);                                                                                   \
      target_cloud_updated_ = false;                                                                                   \
    }                                                                                                                  \
    if (correspondence_estimation_) correspondence_estimation_->setSearchMethodTarget(tree_, force_no_recompute_);     \
    return PCLBase<SOURCE>::initCompute();                                                                             \
  }                                                                                                                    \
  template <>                                                                                                          \
  double pcl::Registration<SOURCE, swicp::MapPoint, float>::getFitnessScore(double max_range) {                        \
    if (auto* semantic = dynamic_cast<swicp::SemanticICP<SOURCE>*>(this)) return semantic->getFitnessScore(max_range); \
    return swicp::detail::fitnessWithTree(*input_, *tree_, final_transformation_, max_range);                          \
  }

namespace swicp {
namespace detail {

template <typename PointSource>
double fitnessWithTree(const pcl::PointCloud<PointSource>& source, const pcl::search::KdTree<MapPoint>& tree,
                       const Eigen::Matrix4f& pose, double max_range) {
  double sum = 0.0;
  std::size_t used = 0;
  pcl::Indices index(1);
  std::vector<float> sq(1);
  for (const PointSource& p : source) {
    MapPoint q;
    q.getVector4fMap() = pose * Eigen::Vector4f(p.x, p.y, p.z, 1.0F);
    if (!q.getVector3fMap().allFinite() || tree.nearestKSearch(q, 1, index, sq) < 1) continue;
    if (sq[0] <= max_range) sum += sq[0], ++used;
  }
  return used > 0 ? sum / static_cast<double>(used) : std::numeric_limits<double>::max();
}

}  // namespace detail

template <typename PointSource>
struct SemanticICP<PointSource>::Workspace {
  using Vector3fVector = typename registration::MapCorrespondenceEstimation<PointSource>::Vector3fVector;
  // The source, fixed for one align().
  Vector3fVector source;
  std::vector<int> source_index;
  std::vector<std::uint32_t> source_label;
  std::vector<float> source_probability;
  // One iteration's matches with a usable normal: the weight batch, and (with its weights) the solver's
  // terms, so match, weigh and solve share one set of arrays.
  Vector3fVector moved;
  pcl::Correspondences matches;
  std::vector<int> batch_source;  // position in `source`
  std::vector<int> batch_target;
  std::vector<float> source_xyz, target_xyz, target_normal, residual, squared_distance;
  std::vector<std::uint32_t> batch_source_label, target_label, target_observations;
  std::vector<float> batch_source_probability, target_probability, target_planarity, weights;

  void clearBatch() {
    batch_source.clear(), batch_target.clear(), source_xyz.clear(), target_xyz.clear(), target_normal.clear();
    residual.clear(), squared_distance.clear(), batch_source_label.clear(), target_label.clear();
    target_observations.clear(), batch_source_probability.clear(), target_probability.clear();
    target_planarity.clear();
  }
};

namespace {

template <typename PointT>
std::uint32_t labelOf(const PointT& p) {
  if constexpr (requires { p.label; }) return static_cast<std::uint32_t>(p.label);
  return 0;
}

template <typename PointT>
float probabilityOf(const PointT& p) {
  if constexpr (requires { p.probability; }) return std::isfinite(p.probability) ? p.probability : 0.0F;
  return 1.0F;
}

void append3(std::vector<float>& out, float x, float y, float z) {
  out.push_back(x), out.push_back(y), out.push_back(z);
}

Eigen::Isometry3d toIsometry(const Eigen::Matrix4f& m) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  // Re-orthonormalise: a float guess composed over many frames drifts off SO(3).
  pose.linear() = Eigen::Quaterniond(m.topLeftCorner<3, 3>().cast<double>()).normalized().toRotationMatrix();
  pose.translation() = m.topRightCorner<3, 1>().cast<double>();
  return pose;
}

}  // namespace

template <typename PointSource>
SemanticICP<PointSource>::SemanticICP()
    : correspondence_search_(std::make_shared<registration::MapCorrespondenceEstimation<PointSource>>()) {
  this->reg_name_ = "SemanticICP";
  this->corr_dist_threshold_ = 1.0;
  this->min_number_correspondences_ = 20;
  this->force_no_recompute_ = true;  // the correspondence search owns (and builds) the target index
  apply(registration::IcpSettings{});
}

template <typename PointSource>
void SemanticICP<PointSource>::apply(const registration::IcpSettings& settings) {
  this->max_iterations_ = settings.max_iterations;
  setConvergenceTolerances(settings.translation_epsilon, settings.rotation_epsilon);
  solver_.degeneracy_ratio = settings.degeneracy_threshold;
  solver_.max_iterations = settings.steps_per_iteration;
}

template <typename PointSource>
void SemanticICP<PointSource>::setInputTarget(const PointCloudTargetConstPtr& cloud) {
  if (!cloud || cloud->empty()) {
    PCL_ERROR("[swicp::SemanticICP::setInputTarget] Invalid or empty point cloud dataset given!\n");
    return;
  }
  PointCloudTargetConstPtr target = cloud;
  if (registration::countUsableNormals(*cloud) == 0) {
    auto with_normals = std::make_shared<PointCloudTarget>(*cloud);
    registration::estimateNormals(*with_normals, normal_neighbours_, correspondence_search_->numberOfThreads());
    target = with_normals;
  }
  Base::setInputTarget(target);
  correspondence_search_->setTargetMap(nullptr);
  correspondence_search_->setInputTarget(target);
  correspondence_search_->prepareTarget();
  this->tree_ = correspondence_search_->getSearchMethodTarget();  // one tree, built once, for PCL callers too
  this->force_no_recompute_ = true;
  this->target_cloud_updated_ = false;
}

template <typename PointSource>
void SemanticICP<PointSource>::setTargetMap(std::shared_ptr<const map::VoxelMap> map) {
  correspondence_search_->setTargetMap(map);
  this->target_ = map ? map->cloudPtr() : nullptr;
  this->force_no_recompute_ = true;
  this->target_cloud_updated_ = false;
}

template <typename PointSource>
const std::shared_ptr<const map::VoxelMap>& SemanticICP<PointSource>::targetMap() const {
  return correspondence_search_->targetMap();
}

template <typename PointSource>
void SemanticICP<PointSource>::setNumberOfThreads(unsigned threads) {
  correspondence_search_->setNumberOfThreads(threads);
}

template <typename PointSource>
void SemanticICP<PointSource>::setConvergenceTolerances(double translation, double rotation) {
  this->transformation_epsilon_ = translation * translation;
  this->transformation_rotation_epsilon_ = std::cos(std::min(std::abs(rotation), M_PI));
}

template <typename PointSource>
bool SemanticICP<PointSource>::fail(RegistrationFailure reason, const std::string& why, const Matrix4& guess) {
  report_.failure_reason = reason;
  report_.failure = why;
  this->converged_ = false;
  this->final_transformation_ = guess;
  return false;
}

template <typename PointSource>
bool SemanticICP<PointSource>::computeWeights(Workspace& ws, int iteration) {
  const std::size_t n = ws.batch_source.size();
  ws.weights.assign(n, 1.0F);
  if (!weight_function_ || n == 0) return true;
  swicp_weight_batch batch{};
  batch.struct_size = sizeof(swicp_weight_batch);
  batch.iteration = static_cast<std::uint32_t>(iteration);
  batch.frame = frame_;
  batch.count = n;
  batch.source_xyz = ws.source_xyz.data();
  batch.target_xyz = ws.target_xyz.data();
  batch.target_normal = ws.target_normal.data();
  batch.source_label = ws.batch_source_label.data();
  batch.source_probability = ws.batch_source_probability.data();
  batch.target_label = ws.target_label.data();
  batch.target_probability = ws.target_probability.data();
  batch.residual = ws.residual.data();
  batch.squared_distance = ws.squared_distance.data();
  batch.target_observations = ws.target_observations.data();
  batch.target_planarity = ws.target_planarity.data();
  std::string error;
  bool ok = false;
  try {
    ok = weight_function_(batch, ws.weights.data(), error);
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (!ok) {
    report_.weight_error = error.empty() ? "the weight function failed without a message" : error;
    return false;
  }
  for (float& w : ws.weights)
    if (!(std::isfinite(w) && w > 0.0F)) w = 0.0F;  // negative or NaN weights mean "ignore", never poison
  return true;
}

template <typename PointSource>
void SemanticICP<PointSource>::match(Workspace& ws, const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d R = pose.linear();
  const Eigen::Vector3d t = pose.translation();
  for (std::size_t k = 0; k < ws.source.size(); ++k)
    ws.moved[k] = (R * ws.source[k].template cast<double>() + t).template cast<float>();
  correspondence_search_->matchPoints(ws.moved, this->corr_dist_threshold_, ws.matches);

  const PointCloudTarget& target = *this->target_;
  ws.clearBatch();
  // Matched map points lie scattered over the map: each read below is a cache miss unless fetched a
  // few correspondences ahead (a MapPoint may straddle two cache lines).
  constexpr std::size_t kPrefetchAhead = 8;
  for (std::size_t j = 0; j < ws.matches.size(); ++j) {
    if (j + kPrefetchAhead < ws.matches.size()) {
      const auto* ahead =
          reinterpret_cast<const char*>(&target[static_cast<std::size_t>(ws.matches[j + kPrefetchAhead].index_match)]);
      __builtin_prefetch(ahead);
      __builtin_prefetch(ahead + sizeof(MapPoint) - 1);
    }
    const pcl::Correspondence& m = ws.matches[j];
    const MapPoint& q = target[static_cast<std::size_t>(m.index_match)];
    if (!registration::hasUsableNormal(q)) continue;
    const auto k = static_cast<std::size_t>(m.index_query);
    const Eigen::Vector3f& p = ws.moved[k];
    ws.batch_source.push_back(m.index_query);
    ws.batch_target.push_back(m.index_match);
    append3(ws.source_xyz, p.x(), p.y(), p.z());
    append3(ws.target_xyz, q.x, q.y, q.z);
    append3(ws.target_normal, q.normal_x, q.normal_y, q.normal_z);
    ws.residual.push_back(q.normal_x * (p.x() - q.x) + q.normal_y * (p.y() - q.y) + q.normal_z * (p.z() - q.z));
    ws.squared_distance.push_back(m.distance);
    ws.batch_source_label.push_back(ws.source_label[k]);
    ws.batch_source_probability.push_back(ws.source_probability[k]);
    ws.target_label.push_back(q.label);
    ws.target_probability.push_back(q.probability);
    ws.target_observations.push_back(q.observations);
    ws.target_planarity.push_back(q.planarity);
  }
  report_.matched = ws.batch_source.size();
}

template <typename PointSource>
void SemanticICP<PointSource>::keepWeightedCorrespondences(const Workspace& ws) {
  correspondences_.clear();
  weights_.clear();
  for (std::size_t i = 0; i < ws.weights.size(); ++i) {
    if (ws.weights[i] <= 0.0F) continue;
    const auto k = static_cast<std::size_t>(ws.batch_source[i]);
    correspondences_.emplace_back(ws.source_index[k], ws.batch_target[i], ws.squared_distance[i]);
    weights_.push_back(ws.weights[i]);
  }
  report_.correspondences = weights_.size();
}

template <typename PointSource>
bool SemanticICP<PointSource>::solve(const Workspace& ws, Eigen::Isometry3d& pose, int iteration,
                                     const Matrix4& guess) {
  // The batch is the solver's input as it stands: it skips the terms weighed zero.
  const registration::PointToPlaneTerms terms{ws.weights.size(), ws.source_xyz.data(), ws.target_xyz.data(),
                                              ws.target_normal.data(), ws.weights.data()};
  const registration::PointToPlaneSolution solution = registration::solvePointToPlane(terms, solver_);
  if (!solution.valid)
    return fail(RegistrationFailure::unsolvable, "the point-to-plane system could not be solved", guess);
  report_.eigenvalues = solution.eigenvalues;
  report_.eigenvectors = solution.eigenvectors;
  report_.constrained_directions = solution.constrained;
  report_.degenerate = solution.degenerate;
  report_.lever_arm = solution.lever_arm;
  report_.weight_sum = solution.weight_sum;
  report_.rms_residual = solution.weight_sum > 0.0 ? std::sqrt(solution.initial_cost / solution.weight_sum) : 0.0;
  report_.translation_sigma = solution.translation_sigma;

  pose = solution.increment * pose;
  this->transformation_ = solution.increment.matrix().template cast<float>();
  this->nr_iterations_ = iteration + 1;
  const double step_sq = solution.increment.translation().squaredNorm();
  const double step_cos = std::cos(swicp::rotationAngle(solution.increment.linear()));
  this->converged_ = step_sq <= this->transformation_epsilon_ && step_cos >= this->transformation_rotation_epsilon_;
  return true;
}

template <typename PointSource>
bool SemanticICP<PointSource>::iterate(Workspace& ws, Eigen::Isometry3d& pose, int iteration, const Matrix4& guess) {
  match(ws, pose);
  if (!computeWeights(ws, iteration))
    return fail(RegistrationFailure::weight_function, "weight function: " + report_.weight_error, guess);
  keepWeightedCorrespondences(ws);
  if (weights_.size() < this->min_number_correspondences_)
    return fail(RegistrationFailure::too_few_correspondences,
                "too few correspondences: " + std::to_string(weights_.size()) + " with positive weight, need " +
                    std::to_string(this->min_number_correspondences_),
                guess);
  return solve(ws, pose, iteration, guess);
}

template <typename PointSource>
void SemanticICP<PointSource>::computeTransformation(PointCloudSource& output, const Matrix4& guess) {
  report_ = RegistrationReport{};
  correspondences_.clear();
  weights_.clear();
  this->converged_ = false;
  this->nr_iterations_ = 0;
  this->final_transformation_ = guess;
  bool ok = true;
  if (const auto& map = correspondence_search_->targetMap()) this->target_ = map->cloudPtr();
  if (!correspondence_search_->prepareTarget() || this->target_->empty())
    ok = fail(RegistrationFailure::no_target, "no target points", guess);

  Workspace ws;
  const auto& input = *this->input_;
  for (const auto index : *this->indices_) {
    const PointSource& p = input[static_cast<std::size_t>(index)];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) continue;
    ws.source.emplace_back(p.x, p.y, p.z);
    ws.source_index.push_back(static_cast<int>(index));
    ws.source_label.push_back(labelOf(p));
    ws.source_probability.push_back(probabilityOf(p));
  }
  ws.moved.resize(ws.source.size());

  Eigen::Isometry3d pose = toIsometry(guess);
  for (int it = 0; ok && it < this->max_iterations_ && !this->converged_; ++it) ok = iterate(ws, pose, it, guess);
  if (ok) this->final_transformation_ = pose.matrix().template cast<float>();
  report_.converged = this->converged_;
  report_.iterations = this->nr_iterations_;
  // Hitting the iteration cap is not a failure (the estimate is kept); hasConverged() tells it apart.

  const Eigen::Matrix4f& T = this->final_transformation_;
  for (PointSource& p : output) p.getVector4fMap() = T * Eigen::Vector4f(p.x, p.y, p.z, 1.0F);
}

template <typename PointSource>
double SemanticICP<PointSource>::getFitnessScore(double max_range) {
  if (!this->input_ || !correspondence_search_->prepareTarget()) return std::numeric_limits<double>::max();
  typename Workspace::Vector3fVector queries;
  queries.reserve(this->input_->size());
  const Eigen::Matrix4f& T = this->final_transformation_;
  for (const PointSource& p : *this->input_)
    queries.push_back((T * Eigen::Vector4f(p.x, p.y, p.z, 1.0F)).template head<3>());
  double radius = std::sqrt(std::max(max_range, 0.0));
  if (correspondence_search_->targetMap()) radius = std::min(radius, this->corr_dist_threshold_);
  pcl::Correspondences matches;
  correspondence_search_->matchPoints(queries, radius, matches);
  double sum = 0.0;
  std::size_t used = 0;
  for (const pcl::Correspondence& m : matches)
    if (m.distance <= max_range) sum += m.distance, ++used;
  return used > 0 ? sum / static_cast<double>(used) : std::numeric_limits<double>::max();
}

const char* registrationFailureName(RegistrationFailure failure) {
  switch (failure) {
    case RegistrationFailure::none:
      return "none";
    case RegistrationFailure::no_target:
      return "no_target";
    case RegistrationFailure::weight_function:
      return "weight_function";
    case RegistrationFailure::too_few_correspondences:
      return "too_few_correspondences";
    case RegistrationFailure::unsolvable:
      return "unsolvable";
  }
  return "unknown";
}

template class SemanticICP<ScanPoint>;
template class SemanticICP<pcl::PointXYZ>;

}  // namespace swicp

SWICP_REGISTRATION_FIXES(swicp::ScanPoint)
SWICP_REGISTRATION_FIXES(pcl::PointXYZ)
