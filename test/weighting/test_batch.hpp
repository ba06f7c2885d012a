#pragma once
// Hand-made correspondence batches and direct access to one plugin policy, for formula tests.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "swicp/core/label_map.hpp"
#include "swicp/weighting/plugin_loader.hpp"

namespace swicp::test {

struct Correspondence {
  std::uint32_t scan_label = 50;
  float scan_probability = 1.0F;
  std::uint32_t map_label = 50;
  float map_probability = 1.0F;
  float residual = 0.0F;
  std::uint32_t observations = 10;
  std::array<float, 3> normal = {0.0F, 0.0F, 1.0F};
  float planarity = 1.0F;
};

/// Owns the arrays a swicp_weight_batch points into.
class BatchData {
 public:
  BatchData() = default;
  explicit BatchData(const std::vector<Correspondence>& items);
  void add(const Correspondence& c);
  [[nodiscard]] swicp_weight_batch view() const;
  [[nodiscard]] std::size_t size() const { return source_label_.size(); }
  /// The frame index and ICP iteration the batch claims (both 0 by default).
  void setFrame(std::uint64_t frame, std::uint32_t iteration = 0) { frame_ = frame, iteration_ = iteration; }
  /// The batch of a host that has no planarity (the field is optional in the ABI).
  void dropPlanarity() { without_planarity_ = true; }

 private:
  std::uint64_t frame_ = 0;
  std::uint32_t iteration_ = 0;
  bool without_planarity_ = false;
  std::vector<float> source_xyz_, target_xyz_, normal_, source_probability_, target_probability_, residual_,
      squared_distance_, planarity_;
  std::vector<std::uint32_t> source_label_, target_label_, observations_;
};

/// One plugin's policy created directly (no pipeline, so no sanitising in between).
class DirectPolicy {
 public:
  DirectPolicy(const std::string& plugin, const std::vector<std::pair<std::string, std::string>>& params,
               const std::string& ontology = "semantickitti");
  [[nodiscard]] std::vector<float> compute(const BatchData& batch);

 private:
  std::shared_ptr<PluginLibrary> library_;
  PolicyPtr policy_;
};

/// Creates the policy only (for create-time errors).
void createDirect(const std::string& plugin, const std::vector<std::pair<std::string, std::string>>& params,
                  const std::string& ontology = "semantickitti");

std::filesystem::path testPluginDir();
std::filesystem::path builtinPluginDir();
const LabelMap& labels(const std::string& ontology);

/// A fresh, private (0700) temporary directory, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace swicp::test
