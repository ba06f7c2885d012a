// Online adaptive class weights (issue #11): lambda per category (or class) from how consistent that
// group's point-to-plane residuals have been over recent frames, no ground truth. Per frame, the last
// batch the host passes (the final ICP iteration, near convergence) gives each group's robust residual
// scale, the median |r|; an exponential average over `window` frames smooths it, starting from the
// scene's scale (until a group has been seen, nothing says it fits differently: adopting its first
// frame outright let a young map's sparse posts fix the structure weight at 0.25 from frame 2 on a
// simulated highway, docs/results.md section 10). A group's weight is the
// inverse-variance ratio against the whole scene's scale, (s_scene / s_group)^2, clamped to
// [min_weight, max_weight]: a class that fits worse than the rest in this environment (foliage that
// moves, a parked car that drives off) loses weight while the run goes on; one that fits better gains.
// Groups not yet seen in min_points correspondences keep weight 1. Only correspondences to map points
// observed in min_observations frames count (as for the stability stage, a point seen once has a
// normal from a single scan's sampling, which says more about the map's age than about the class).
//
// A group that carries most of the scene's information along its weakest translation direction (the
// forward direction of a highway, which only posts and signs pin) is never weighed below 1: nothing
// else can check it there, and its residuals grow exactly because it disagrees with a pose the rest
// cannot fix. Down-weighting it would feed on itself (on a simulated highway the structure weight fell
// to 0.12 while the forward error grew to 22 cm per frame, docs/results.md section 10).
//
// State is per policy object, i.e. per run; it changes only at frame boundaries and from the batches'
// contents, which do not depend on the host's thread count, so runs are deterministic.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

using swicp::plugin::LabelEntry;
using swicp::plugin::ParameterError;

class AdaptiveClassWeight {
 public:
  static constexpr std::array<swicp_param_doc, 7> kParams = {{
      {"group", "category", "category|class", "what gets its own weight: the label's category or the class itself"},
      {"label_source", "scan", "scan|map", "whose label assigns a correspondence to a group"},
      {"window", "10", "[1, 10000]", "frames the residual scales are averaged over (exponential, 1/window)"},
      {"min_points", "20", "integer [1, 1000000]", "correspondences a group needs in a frame to update its scale"},
      {"min_observations", "1", "integer [1, 1000000]",
       "a correspondence counts towards the scales only if its map point was observed in this many frames"},
      {"min_weight", "0.1", "[0, 1]", "lower bound of a group's weight"},
      {"max_weight", "2", "[1, 1000]", "upper bound of a group's weight"},
  }};

  static std::unique_ptr<AdaptiveClassWeight> create(const swicp::plugin::CreateContext& context) {
    const auto& p = context.params;
    const auto& ontology = context.ontology;
    if (ontology.labels().empty()) throw ParameterError(p.where() + "the host passed no label ontology");
    auto policy = std::make_unique<AdaptiveClassWeight>();
    policy->use_map_label_ = p.text("label_source") == "map";
    policy->alpha_ = 1.0 / p.real("window");
    policy->min_points_ = static_cast<std::size_t>(p.integer("min_points"));
    policy->min_observations_ = static_cast<std::uint32_t>(p.integer("min_observations"));
    policy->min_weight_ = p.real("min_weight");
    policy->max_weight_ = p.real("max_weight");
    const bool by_class = p.text("group") == "class";
    const auto& categories = swicp::plugin::standardCategories();
    // Group ids: categories 0..6 (void last, also for ids outside the ontology), or one per class.
    policy->unknown_group_ =
        by_class ? static_cast<std::uint32_t>(ontology.labels().size()) : swicp::plugin::categoryIndex("void");
    std::uint32_t next = 0;
    policy->group_of_ = ontology.tableById<std::uint32_t>(policy->unknown_group_, [&](const LabelEntry& label) {
      return by_class ? next++ : swicp::plugin::categoryIndex(label.category);
    });
    const std::size_t groups = by_class ? ontology.labels().size() + 1 : categories.size();
    for (std::size_t g = 0; g < groups; ++g) {
      const std::string name = by_class ? (g < ontology.labels().size() ? ontology.labels()[g].name : "unknown")
                                        : std::string(categories[g]);
      policy->report_names_.push_back(reportName(name));
    }
    policy->scale_.assign(groups, 0.0);
    policy->weight_.assign(groups, 1.0F);
    policy->residuals_.resize(groups);
    policy->information_.resize(groups);
    return policy;
  }

  void compute(const swicp_weight_batch& batch, float* weights) {
    if (batch.frame != frame_) {
      commitFrame();
      frame_ = batch.frame;
    }
    // Only the frame's last batch counts: overwrite what the earlier iterations left.
    for (auto& r : residuals_) r.clear();
    for (auto& h : information_) h.setZero();
    scene_residuals_.clear();
    const std::uint32_t* labels = use_map_label_ ? batch.target_label : batch.source_label;
    for (std::size_t i = 0; i < batch.count; ++i) {
      const std::uint32_t group = swicp::plugin::lookup(group_of_, labels[i], unknown_group_);
      weights[i] = weight_[group];
      const Eigen::Vector3d normal(batch.target_normal[3 * i], batch.target_normal[3 * i + 1],
                                   batch.target_normal[3 * i + 2]);
      information_[group] += normal * normal.transpose();
      if (batch.target_observations[i] < min_observations_) continue;
      const float magnitude = std::abs(batch.residual[i]);
      residuals_[group].push_back(magnitude);
      scene_residuals_.push_back(magnitude);
    }
  }

  /// lambda_<group> per group: the weight applied in the frame just registered, for frames.csv.
  std::size_t report(swicp_report_value* values, std::size_t capacity) const noexcept {
    for (std::size_t g = 0; g < weight_.size() && g < capacity; ++g) {
      swicp::plugin::setReportValue(values[g], report_names_[g], static_cast<double>(weight_[g]));
    }
    return weight_.size();
  }

 private:
  /// "lambda_" and the group's name in [a-z0-9_] ("moving-car" -> lambda_moving_car).
  static std::string reportName(const std::string& group) {
    std::string name = "lambda_";
    for (const char c : group)
      name += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::tolower(c)) : '_';
    return name;
  }

  static double median(std::vector<float>& values) {
    const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
    std::nth_element(values.begin(), middle, values.end());
    return static_cast<double>(*middle);
  }

  double smoothed(double previous, double observed) const {
    return previous == 0.0 ? observed : (1.0 - alpha_) * previous + alpha_ * observed;
  }

  /// The previous frame's last batch updates the scales and, from them, the weights.
  void commitFrame() {
    if (scene_residuals_.size() < min_points_) return;
    const double scene = median(scene_residuals_);
    if (!(scene > 0.0)) return;
    scene_scale_ = smoothed(scene_scale_, scene);
    for (std::size_t g = 0; g < residuals_.size(); ++g) {
      if (residuals_[g].size() < min_points_) continue;
      // A perfect fit (median 0) would give an infinite weight; max_weight caps it below.
      scale_[g] = smoothed(scale_[g] > 0.0 ? scale_[g] : scene_scale_, std::max(median(residuals_[g]), 1e-6));
    }
    const std::vector<bool> holding = holdsWeakestDirection();
    for (std::size_t g = 0; g < residuals_.size(); ++g) {
      if (scale_[g] <= 0.0) continue;
      const double ratio = scene_scale_ / scale_[g];
      const double lower = holding[g] ? 1.0 : min_weight_;  // min_weight <= 1 <= max_weight
      weight_[g] = static_cast<float>(std::clamp(ratio * ratio, lower, max_weight_));
    }
  }

  /// Per group: does it hold more than half of the scene's information (sum of n n^T over the frame's
  /// last batch) along the direction the scene constrains least?
  std::vector<bool> holdsWeakestDirection() const {
    Eigen::Matrix3d scene = Eigen::Matrix3d::Zero();
    for (const auto& h : information_) scene += h;
    std::vector<bool> holding(information_.size(), false);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(scene);
    const Eigen::Vector3d weakest = solver.eigenvectors().col(0);
    const double total = weakest.dot(scene * weakest);
    if (!(total > 0.0)) return holding;
    for (std::size_t g = 0; g < information_.size(); ++g)
      holding[g] = weakest.dot(information_[g] * weakest) > kHoldingShare * total;
    return holding;
  }

  static constexpr double kHoldingShare = 0.5;
  bool use_map_label_ = false;
  double alpha_ = 0.1;
  std::size_t min_points_ = 20;
  std::uint32_t min_observations_ = 1;
  double min_weight_ = 0.1;
  double max_weight_ = 2.0;
  std::uint32_t unknown_group_ = 0;
  std::vector<std::uint32_t> group_of_;        // label id -> group
  std::vector<double> scale_;                  // per group: smoothed median |r| (0 = not seen yet)
  double scene_scale_ = 0.0;                   // the same over all correspondences
  std::vector<float> weight_;                  // per group: the weight applied in the current frame
  std::vector<std::vector<float>> residuals_;  // per group: |r| of the current frame's latest batch
  std::vector<float> scene_residuals_;
  std::vector<Eigen::Matrix3d> information_;  // per group: sum of n n^T over the frame's latest batch
  std::vector<std::string> report_names_;     // per group
  std::uint64_t frame_ = ~std::uint64_t{0};
};

}  // namespace

SWICP_WEIGHT_PLUGIN(AdaptiveClassWeight, "adaptive_class_weight", "1.1.0")
