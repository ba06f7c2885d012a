// lambda (paper): one weight per semantic class, by name. Resolution for a class: its `class.<name>`
// key if given, else its category's `category.<name>` key, else `default`. Ids outside the ontology
// take the void category's weight. By default the scan point's label decides (lambda(label_scan)).
// label_source = map uses the map point's fused label; both takes the smaller of the two weights. Min,
// not product: where the labels agree a class keeps exactly its own weight (a product would square
// vegetation's 0.4 to 0.16), and where they disagree the doubtful side decides, so a moving car's
// trail left in the map is suppressed even when the scan now sees road there.
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "swicp/weighting/plugin_helpers.hpp"

namespace {

using swicp::plugin::LabelEntry;
using swicp::plugin::ParameterError;

class ClassWeight {
 public:
  static constexpr std::array<swicp_param_doc, 4> kParams = {{
      {"default", "1", "[0, 1000]", "weight of classes whose class and category are not listed"},
      {"label_source", "scan", "scan|map|both",
       "whose label selects the weight: the scan point's (paper), the map point's, or both (the smaller weight)"},
      {"class.<name>", "", "[0, 1000]", "weight of one class, e.g. class.car = 0.2 (names from the ontology)"},
      {"category.<name>", "", "[0, 1000]",
       "weight of every class of a category not listed by class (structure, road, ground, vegetation, vehicle, "
       "dynamic, void)"},
  }};

  static std::unique_ptr<ClassWeight> create(const swicp::plugin::CreateContext& context) {
    const auto& p = context.params;
    const auto& ontology = context.ontology;
    if (ontology.labels().empty()) throw ParameterError(p.where() + "the host passed no label ontology");
    const double fallback = p.real("default");
    std::array<std::optional<double>, 7> by_category;
    for (const auto& [name, value] : p.family("category.")) {
      ontology.requireCategory(name, p.where());
      by_category[swicp::plugin::categoryIndex(name)] = number(value);
    }
    std::vector<std::optional<double>> by_class(static_cast<std::size_t>(ontology.maxId()) + 1);
    for (const auto& [name, value] : p.family("class."))
      by_class[ontology.requireClass(name, p.where()).id] = number(value);

    const auto categoryWeight = [&](const std::string& category) {
      return by_category[swicp::plugin::categoryIndex(category)].value_or(fallback);
    };
    auto policy = std::make_unique<ClassWeight>();
    const std::string source = p.text("label_source");
    policy->source_ = source == "map" ? Source::map : source == "both" ? Source::both : Source::scan;
    policy->unknown_weight_ = static_cast<float>(categoryWeight("void"));
    policy->table_ = ontology.tableById<float>(policy->unknown_weight_, [&](const LabelEntry& label) {
      return static_cast<float>(by_class[label.id].value_or(categoryWeight(label.category)));
    });
    return policy;
  }

  void compute(const swicp_weight_batch& batch, float* weights) const {
    const auto weightOf = [&](std::uint32_t label) { return swicp::plugin::lookup(table_, label, unknown_weight_); };
    // One look-up per correspondence unless both labels count.
    const std::uint32_t* labels = source_ == Source::map ? batch.target_label : batch.source_label;
    for (std::size_t i = 0; i < batch.count; ++i) {
      const float w = weightOf(labels[i]);
      weights[i] = source_ == Source::both ? std::min(w, weightOf(batch.target_label[i])) : w;
    }
  }

 private:
  // The range check already guarantees a finite number in [0, 1000].
  static double number(const std::string& text) {
    double value = 0;
    swicp::plugin::detail::parseNumber(text, value);
    return value;
  }

  enum class Source { scan, map, both };
  Source source_ = Source::scan;
  float unknown_weight_ = 1.0F;
  std::vector<float> table_;
};

}  // namespace

SWICP_WEIGHT_PLUGIN(ClassWeight, "class_weight", "1.0.0")
