#pragma once
// The ordered weight stages of a config, composed per correspondence (the paper's product by default):
//   w = s_1^e_1 (x) s_2^e_2 (x) ... with (x) = multiply or min per stage; then w := 0 if !finite or < 0.
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "swicp/core/ini.hpp"
#include "swicp/core/label_map.hpp"
#include "swicp/weighting/plugin_loader.hpp"

namespace swicp {

enum class Combine { multiply, min };

/// Weight mass of one class in the last compute() call.
struct ClassMass {
  std::uint32_t id = 0;  // semantic id; kUnknownClassId for ids outside the ontology
  std::string name;
  double mass = 0;  // sum of final weights of correspondences whose scan label is this class
  std::size_t correspondences = 0;
};
inline constexpr std::uint32_t kUnknownClassId = 0xFFFFFFFFU;

class WeightPipeline {
 public:
  /// Reads [pipeline] and [stage.*] of `config`; loads and creates every stage's plugin. Plugin dirs:
  /// [pipeline] plugin_dirs (relative to the config's folder), `extra_plugin_dirs`, $SWICP_PLUGIN_PATH,
  /// builtinPluginDirs(). No [pipeline] section = no stages = every weight 1.
  static WeightPipeline fromConfig(const IniDocument& config, const LabelMap& labels,
                                   const std::vector<std::filesystem::path>& extra_plugin_dirs = {});

  WeightPipeline(WeightPipeline&&) noexcept;
  WeightPipeline& operator=(WeightPipeline&&) noexcept;
  ~WeightPipeline();

  /// Writes batch.count finite, non-negative weights. On failure returns false, sets `error`
  /// ("stage 'x' (plugin y): ..."), and writes zeros. Not thread-safe (one pipeline per thread).
  bool compute(const swicp_weight_batch& batch, float* weights, std::string& error);

  /// Sum of final weights per scan-label category in the last compute() call.
  [[nodiscard]] std::array<double, kCategoryCount> lastCategoryMass() const;
  /// Per class of the ontology (ontology order), then one kUnknownClassId entry.
  [[nodiscard]] std::vector<ClassMass> lastClassMass() const;
  /// Plugin outputs that were NaN, infinite or negative in the last call, set to 0.
  [[nodiscard]] std::size_t lastSanitizedCount() const;
  /// What the stages report about their state (the descriptor's optional report), each name prefixed
  /// with its stage's name and a dot, e.g. "adaptive.lambda_vegetation"; stages without report add none.
  [[nodiscard]] std::vector<std::pair<std::string, double>> stateReport() const;
  [[nodiscard]] std::size_t stageCount() const;
  /// One line, e.g. "stability(k=3) * robust_kernel ^0.5 min class_weight [files...]".
  [[nodiscard]] std::string describe() const;

  static void setVerbose(bool verbose) { setPluginVerbose(verbose); }

 private:
  struct Impl;
  explicit WeightPipeline(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace swicp
