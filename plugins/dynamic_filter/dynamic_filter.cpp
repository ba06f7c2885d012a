// The hard-filtering baseline the paper argues against: weight 0 for correspondences whose label is in
// the removed set, 1 otherwise. The set is the union of `classes` (names; the word "moving" stands for
// every class the ontology flags as moving, SemanticKITTI's moving-* ids) and `categories`.
// `label` chooses whose label is tested: scan, map, or either (default: a moving object in the map is
// as harmful as one in the scan).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

using swicp::plugin::LabelEntry;
using swicp::plugin::lookup;

class DynamicFilter {
 public:
  static constexpr std::array<swicp_param_doc, 3> kParams = {{
      {"classes", "moving", "any: comma-separated class names; 'moving' = every moving-* class",
       "classes whose correspondences are removed"},
      {"categories", "", "any: comma-separated category names", "categories whose correspondences are removed"},
      {"label", "either", "scan|map|either", "whose label is tested"},
  }};

  static std::unique_ptr<DynamicFilter> create(const swicp::plugin::CreateContext& context) {
    const auto& p = context.params;
    const auto& ontology = context.ontology;
    std::vector<std::uint8_t> removed_by_id(static_cast<std::size_t>(ontology.maxId()) + 1, 0);
    for (const auto& name : p.list("classes")) {
      if (name == "moving") {
        for (const auto& label : ontology.labels()) removed_by_id[label.id] |= label.moving ? 1 : 0;
      } else {
        removed_by_id[ontology.requireClass(name, p.where()).id] = 1;
      }
    }
    std::vector<std::string> categories = p.list("categories");
    for (const auto& category : categories) ontology.requireCategory(category, p.where());
    auto policy = std::make_unique<DynamicFilter>();
    policy->removed_ = ontology.tableById<std::uint8_t>(0, [&](const LabelEntry& label) -> std::uint8_t {
      for (const auto& category : categories) {
        if (label.category == category) return 1;
      }
      return removed_by_id[label.id];
    });
    const std::string label = p.text("label");
    policy->test_scan_ = label != "map";
    policy->test_map_ = label != "scan";
    return policy;
  }

  void compute(const swicp_weight_batch& batch, float* weights) const {
    for (std::size_t i = 0; i < batch.count; ++i) {
      const bool removed = (test_scan_ && lookup(removed_, batch.source_label[i], std::uint8_t{0}) != 0) ||
                           (test_map_ && lookup(removed_, batch.target_label[i], std::uint8_t{0}) != 0);
      weights[i] = removed ? 0.0F : 1.0F;
    }
  }

 private:
  std::vector<std::uint8_t> removed_;
  bool test_scan_ = true;
  bool test_map_ = true;
};

}  // namespace

SWICP_WEIGHT_PLUGIN(DynamicFilter, "dynamic_filter", "1.0.0")
