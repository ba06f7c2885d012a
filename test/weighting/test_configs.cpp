// Every shipped weighting config loads, produces finite non-negative weights, and orders classes the
// way its comment says.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <cmath>

#include "swicp/weighting/weight_pipeline.hpp"
#include "test_batch.hpp"

namespace swicp::test {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> shippedConfigs() {
  std::vector<fs::path> files;
  for (const char* dataset : {"semantickitti", "rellis3d"}) {
    for (const auto& entry : fs::directory_iterator(fs::path(SWICP_SOURCE_DIR) / "configs" / dataset)) {
      if (entry.path().extension() == ".ini") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string ontologyOf(const IniDocument& config) { return config.get("dataset", "ontology").value_or(""); }

/// Weight of a perfectly matched, stable correspondence (p = 1, r = 0) with these scan and map labels,
/// among nine road correspondences that give the adaptive robust kernel a scale.
float weightOf(WeightPipeline& pipeline, std::uint32_t scan_label, std::uint32_t map_label) {
  BatchData batch;
  for (int i = 0; i < 9; ++i) batch.add(Correspondence{40, 1.0F, 40, 1.0F, 0.01F * static_cast<float>(i % 3), 20});
  batch.add(Correspondence{scan_label, 1.0F, map_label, 1.0F, 0.0F, 20});
  std::vector<float> w(batch.size());
  std::string error;
  EXPECT_TRUE(pipeline.compute(batch.view(), w.data(), error)) << error;
  return w.back();
}

/// The same with one class on both sides.
float weightOf(WeightPipeline& pipeline, std::uint32_t label) { return weightOf(pipeline, label, label); }

TEST(ShippedConfigs, AllLoadAndGiveFiniteNonNegativeWeights) {
  const auto files = shippedConfigs();
  ASSERT_EQ(files.size(), 16U) << "expected 8 configs per dataset";
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    const IniDocument config = IniDocument::load(file);
    const std::string ontology = ontologyOf(config);
    ASSERT_FALSE(ontology.empty()) << "config must set [dataset] ontology";
    auto pipeline = WeightPipeline::fromConfig(config, labels(ontology));
    EXPECT_GE(pipeline.stageCount(), 3U);
    BatchData batch;
    for (const auto& info : labels(ontology).classes()) {
      batch.add(Correspondence{info.id, 0.7F, info.id, 0.9F, 0.03F, 1});
      batch.add(Correspondence{info.id, 0.2F, 40, 0.5F, -2.0F, 9});
    }
    std::vector<float> w(batch.size());
    std::string error;
    ASSERT_TRUE(pipeline.compute(batch.view(), w.data(), error)) << error;
    for (const float value : w) EXPECT_TRUE(std::isfinite(value) && value >= 0.0F) << value;
    EXPECT_EQ(pipeline.lastSanitizedCount(), 0U);
  }
}

TEST(ShippedConfigs, PresetsRankStructureAboveVehiclesAboveDynamic) {
  struct Ids {
    const char* ontology;
    std::uint32_t structure, vehicle, dynamic;
  };
  for (const Ids ids : {Ids{"semantickitti", 50, 10, 252}, Ids{"rellis3d", 12, 8, 17}}) {
    for (const char* preset : {"preset_a", "preset_b", "preset_c"}) {
      const fs::path file = fs::path(SWICP_SOURCE_DIR) / "configs" / ids.ontology / (std::string(preset) + ".ini");
      SCOPED_TRACE(file.string());
      auto pipeline = WeightPipeline::fromConfig(IniDocument::load(file), labels(ids.ontology));
      const float structure = weightOf(pipeline, ids.structure);
      const float vehicle = weightOf(pipeline, ids.vehicle);
      const float dynamic = weightOf(pipeline, ids.dynamic);
      EXPECT_GT(structure, vehicle);
      EXPECT_GT(vehicle, dynamic);
      EXPECT_GT(dynamic, 0.0F) << "presets down-weight, they never remove";
    }
  }
}

/// The settings of an INI file without its comments and blank lines.
std::string settingsOf(const fs::path& file) {
  std::ifstream in(file);
  std::string line, out;
  while (std::getline(in, line)) {
    const std::string t = trim(line);
    if (!t.empty() && t[0] != '#' && t[0] != ';') out += t + "\n";
  }
  return out;
}

/// settingsOf(file) without the [stage.planarity] section and without planarity in the stage list.
std::string withoutPlanarity(const std::string& settings) {
  std::istringstream in(settings);
  std::string line, out;
  bool in_planarity = false;
  while (std::getline(in, line)) {
    if (line.front() == '[') in_planarity = line == "[stage.planarity]";
    if (in_planarity) continue;
    const std::string suffix = ", planarity";
    if (line.rfind("stages", 0) == 0 && line.ends_with(suffix)) line.erase(line.size() - suffix.size());
    out += line + "\n";
  }
  return out;
}

// default.ini is the outcome of scripts/sweep_presets.sh, so it must be one of the candidates it
// measured, setting for setting; RELLIS-3D's adds the planarity stage that a second rule chose (the
// comments above each record the measurements).
TEST(ShippedConfigs, DefaultIsOneOfTheMeasuredCandidates) {
  for (const char* ontology : {"semantickitti", "rellis3d"}) {
    const fs::path dir = fs::path(SWICP_SOURCE_DIR) / "configs" / ontology;
    SCOPED_TRACE(ontology);
    const std::string settings = settingsOf(dir / "default.ini");
    const bool with_planarity = settings.find("[stage.planarity]") != std::string::npos;
    EXPECT_EQ(with_planarity, std::string(ontology) == "rellis3d");
    const std::string chosen = withoutPlanarity(settings);
    int matches = 0;
    for (const char* candidate : {"uniform", "hard_filter", "preset_a", "preset_b", "preset_c"})
      matches += settingsOf(dir / (std::string(candidate) + ".ini")) == chosen ? 1 : 0;
    EXPECT_EQ(matches, 1);
  }
}

TEST(ShippedConfigs, UniformIsClassBlindAndHardFilterRemovesMovingClasses) {
  auto uniform = WeightPipeline::fromConfig(
      IniDocument::load(fs::path(SWICP_SOURCE_DIR) / "configs/semantickitti/uniform.ini"), labels("semantickitti"));
  EXPECT_FLOAT_EQ(weightOf(uniform, 50), weightOf(uniform, 252));
  auto hard = WeightPipeline::fromConfig(
      IniDocument::load(fs::path(SWICP_SOURCE_DIR) / "configs/semantickitti/hard_filter.ini"), labels("semantickitti"));
  EXPECT_GT(weightOf(hard, 10), 0.0F);   // parked car kept
  EXPECT_EQ(weightOf(hard, 252), 0.0F);  // moving car removed
  auto hard_offroad = WeightPipeline::fromConfig(
      IniDocument::load(fs::path(SWICP_SOURCE_DIR) / "configs/rellis3d/hard_filter.ini"), labels("rellis3d"));
  EXPECT_EQ(weightOf(hard_offroad, 17), 0.0F);  // person
  EXPECT_GT(weightOf(hard_offroad, 4), 0.0F);   // tree
}

TEST(ShippedConfigs, MapAwarePresetClearsDynamicTrailsAndKeepsParkedCarsSoft) {
  auto map_aware = WeightPipeline::fromConfig(
      IniDocument::load(fs::path(SWICP_SOURCE_DIR) / "configs/semantickitti/map_aware.ini"), labels("semantickitti"));
  auto preset_c = WeightPipeline::fromConfig(
      IniDocument::load(fs::path(SWICP_SOURCE_DIR) / "configs/semantickitti/preset_c.ini"), labels("semantickitti"));
  EXPECT_EQ(weightOf(map_aware, 40, 252), 0.0F);  // road now, a moving car's trail in the map
  EXPECT_GT(weightOf(preset_c, 40, 252), 0.0F);   // lambda(label_scan) alone keeps it
  EXPECT_EQ(weightOf(map_aware, 252), 0.0F);      // a moving car in the scan
  EXPECT_GT(weightOf(map_aware, 10), 0.0F);       // a parked car: intermediate
  EXPECT_LT(weightOf(map_aware, 10), weightOf(map_aware, 50));
  // Vegetation and road as buildings: down-weighting static classes cost drift on the training seeds.
  EXPECT_FLOAT_EQ(weightOf(map_aware, 70), weightOf(map_aware, 50));
  EXPECT_FLOAT_EQ(weightOf(map_aware, 40), weightOf(map_aware, 50));
}

}  // namespace
}  // namespace swicp::test
