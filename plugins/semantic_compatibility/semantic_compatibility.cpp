// C_sem (paper): p when the scan and map labels agree, 1 - p when they disagree, where p is the
// confidence that the labels are right: the scan point's probability by default (the segmentation
// network's softmax of the scan point), optionally the map point's fused probability or the product.
//
// "Agree" (key `agree`):
//   class       same semantic id
//   base_class  same class after dropping SemanticKITTI's "moving-" prefix (default): a moving-car
//               scan point against a car map point is the same object kind — the motion label is a
//               per-frame judgement of the segmenter that often flips for the same car, and the
//               motion itself is handled by class_weight / dynamic_filter, not by compatibility
//   category    same category (structure, road, ground, vegetation, vehicle, dynamic, void)
// movable_only = true reproduces SuMa++: the penalty applies only where the map label is a movable
// class (category vehicle or dynamic); elsewhere C_sem = 1. With void_neutral, a void/unknown label on
// either side carries no semantic evidence and gives C_sem = 1. Finally C_sem = max(C_sem, min_weight).
#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

using swicp::plugin::LabelEntry;
using swicp::plugin::lookup;

enum class Source { scan, map, product };

std::string baseClassName(const std::string& name) {
  const std::string prefix = "moving-";
  return name.rfind(prefix, 0) == 0 ? name.substr(prefix.size()) : name;
}

class SemanticCompatibility {
 public:
  static constexpr std::array<swicp_param_doc, 5> kParams = {{
      {"probability", "scan", "scan|map|product", "p: scan point's probability, map point's, or their product"},
      {"agree", "base_class", "class|base_class|category", "when labels agree (base_class: moving-car = car)"},
      {"movable_only", "false", "true|false", "SuMa++ mode: penalise only where the map label is vehicle/dynamic"},
      {"void_neutral", "true", "true|false", "C_sem = 1 when either label is void or outside the ontology"},
      {"min_weight", "0", "[0, 1]", "lower bound of C_sem"},
  }};

  static std::unique_ptr<SemanticCompatibility> create(const swicp::plugin::CreateContext& context) {
    const auto& p = context.params;
    auto policy = std::make_unique<SemanticCompatibility>();
    const std::string source = p.text("probability");
    policy->source_ = source == "map" ? Source::map : source == "product" ? Source::product : Source::scan;
    policy->movable_only_ = p.flag("movable_only");
    policy->void_neutral_ = p.flag("void_neutral");
    policy->min_weight_ = static_cast<float>(p.real("min_weight"));
    policy->buildTables(context.ontology, p.text("agree"));
    return policy;
  }

  void compute(const swicp_weight_batch& batch, float* weights) const {
    for (std::size_t i = 0; i < batch.count; ++i) weights[i] = weight(batch, i);
  }

 private:
  static constexpr std::int32_t kNoGroup = -1;

  void buildTables(const swicp::plugin::Ontology& ontology, const std::string& agree) {
    std::map<std::string, std::int32_t> groups;
    const auto groupOf = [&](const LabelEntry& label) {
      const std::string key = agree == "class"      ? std::to_string(label.id)
                              : agree == "category" ? label.category
                                                    : baseClassName(label.name);
      return groups.emplace(key, static_cast<std::int32_t>(groups.size())).first->second;
    };
    group_ = ontology.tableById<std::int32_t>(kNoGroup, groupOf);
    void_ = ontology.tableById<std::uint8_t>(1, [](const LabelEntry& l) { return l.category == "void" ? 1 : 0; });
    movable_ = ontology.tableById<std::uint8_t>(
        0, [](const LabelEntry& l) { return l.category == "vehicle" || l.category == "dynamic" || l.moving ? 1 : 0; });
  }

  [[nodiscard]] float probability(const swicp_weight_batch& batch, std::size_t i) const {
    const float scan = std::clamp(batch.source_probability[i], 0.0F, 1.0F);
    const float map = std::clamp(batch.target_probability[i], 0.0F, 1.0F);
    return source_ == Source::scan ? scan : source_ == Source::map ? map : scan * map;
  }

  [[nodiscard]] float weight(const swicp_weight_batch& batch, std::size_t i) const {
    const std::uint32_t scan_label = batch.source_label[i];
    const std::uint32_t map_label = batch.target_label[i];
    if (void_neutral_ && (lookup(void_, scan_label, std::uint8_t{1}) || lookup(void_, map_label, std::uint8_t{1}))) {
      return 1.0F;
    }
    if (movable_only_ && lookup(movable_, map_label, std::uint8_t{0}) == 0) return 1.0F;
    const std::int32_t a = lookup(group_, scan_label, kNoGroup);
    const std::int32_t b = lookup(group_, map_label, kNoGroup);
    const bool agree = a != kNoGroup && a == b;
    const float p = probability(batch, i);
    return std::max(agree ? p : 1.0F - p, min_weight_);
  }

  Source source_ = Source::scan;
  bool movable_only_ = false;
  bool void_neutral_ = true;
  float min_weight_ = 0.0F;
  std::vector<std::int32_t> group_;
  std::vector<std::uint8_t> void_;
  std::vector<std::uint8_t> movable_;
};

}  // namespace

SWICP_WEIGHT_PLUGIN(SemanticCompatibility, "semantic_compatibility", "1.0.0")
