// The weight configuration as a user writes it: [pipeline] + [stage.*] INI text through
// WeightPipeline::fromConfig, i.e. the host's key checks, every built-in plugin's parameter parser
// (swicp::plugin::Params against the plugin's published ranges) and its create(); then one compute
// on a fixed batch, whose weights must be finite and non-negative whatever the parameters were.
//
// Plugin loading is code execution, so the harness never lets the input name a plugin file:
// inputs with `plugin_dirs` or a `plugin = <path>` are skipped, and only the built-in plugin
// folder of this build is searched (SWICP_PLUGIN_PATH is cleared).
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "registry.hpp"
#include "swicp/core/ini.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/weighting/weight_pipeline.hpp"

namespace swicp::fuzz {

namespace {

bool namesAPluginFile(const IniDocument& config) {
  for (const auto& section : config.sections()) {
    for (const auto& entry : section.entries) {
      if (entry.key == "plugin_dirs") return true;
      if (entry.key == "plugin" && entry.value.find('/') != std::string::npos) return true;
    }
  }
  return false;
}

// Eight correspondences that cover the label cases the plugins distinguish (static, moving, road,
// unknown id, instance bits) and awkward geometry (zero and large residuals).
struct FixedBatch {
  static constexpr std::size_t kCount = 8;
  std::vector<float> source_xyz, target_xyz, normal, residual, squared_distance, source_probability, target_probability,
      planarity;
  std::vector<std::uint32_t> source_label{50, 252, 40, 10, 9999, 70 | (3U << 16), 0, 30};
  std::vector<std::uint32_t> target_label{50, 10, 40, 50, 40, 70, 0, 30};
  std::vector<std::uint32_t> observations{1, 3, 10, 0, 2, 100000, 5, 7};
  swicp_weight_batch batch{};

  FixedBatch() {
    for (std::size_t i = 0; i < kCount; ++i) {
      const float r = i == 0 ? 0.0F : (i == 7 ? 50.0F : 0.05F * static_cast<float>(i) * (i % 2 == 0 ? 1.0F : -1.0F));
      source_xyz.insert(source_xyz.end(), {static_cast<float>(i), 1.0F, r});
      target_xyz.insert(target_xyz.end(), {static_cast<float>(i), 1.0F, 0.0F});
      normal.insert(normal.end(), {0.0F, 0.0F, 1.0F});
      residual.push_back(r);
      squared_distance.push_back(r * r);
      source_probability.push_back(i == 1 ? 0.0F : 0.9F);
      target_probability.push_back(i == 2 ? 1.0F : 0.5F);
      planarity.push_back(static_cast<float>(i) / 8.0F);
    }
    batch.struct_size = sizeof(swicp_weight_batch);
    batch.count = kCount;
    batch.source_xyz = source_xyz.data();
    batch.target_xyz = target_xyz.data();
    batch.target_normal = normal.data();
    batch.source_label = source_label.data();
    batch.source_probability = source_probability.data();
    batch.target_label = target_label.data();
    batch.target_probability = target_probability.data();
    batch.residual = residual.data();
    batch.squared_distance = squared_distance.data();
    batch.target_observations = observations.data();
    batch.target_planarity = planarity.data();
  }
};

void runWeightParams(Bytes input) {
  static const LabelMap labels = [] {
    ::unsetenv("SWICP_PLUGIN_PATH");
    return LabelMap::builtin("semantickitti");
  }();
  static const FixedBatch fixed;
  const std::string text(reinterpret_cast<const char*>(input.data()), input.size());
  const IniDocument config = IniDocument::parse(text, "/nonexistent/fuzz/weights.ini");
  if (namesAPluginFile(config)) return;
  WeightPipeline pipeline = WeightPipeline::fromConfig(config, labels);
  std::vector<float> weights(FixedBatch::kCount, -1.0F);
  std::string error;
  const bool ok = pipeline.compute(fixed.batch, weights.data(), error);
  for (const float w : weights) {
    require(std::isfinite(w) && w >= 0.0F, "pipeline returned a non-finite or negative weight");
    require(ok || w == 0.0F, "failed compute did not write zeros");
  }
  require(ok || !error.empty(), "failed compute without a message");
  double category_total = 0;
  for (const double mass : pipeline.lastCategoryMass()) {
    require(std::isfinite(mass) && mass >= 0, "category mass non-finite or negative");
    category_total += mass;
  }
  double weight_total = 0;
  for (const float w : weights) weight_total += w;
  require(std::abs(category_total - weight_total) <= 1e-6 * std::max(1.0, weight_total),
          "category masses do not add up to the weights");
  (void)pipeline.describe();
}

const bool registered = registerHarness("weight_params", &runWeightParams);

}  // namespace

}  // namespace swicp::fuzz
