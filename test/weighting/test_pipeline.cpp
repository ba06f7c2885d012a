// WeightPipeline: composition order and modes, sanitising, diagnostics, config validation.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "swicp/weighting/weight_pipeline.hpp"
#include "test_batch.hpp"

namespace swicp::test {
namespace {

namespace fs = std::filesystem;
using Kind = WeightError::Kind;

WeightPipeline pipelineFrom(const std::string& text, const std::string& ontology = "semantickitti") {
  const IniDocument config = IniDocument::parse(text, "test.ini");
  return WeightPipeline::fromConfig(config, labels(ontology), {testPluginDir()});
}

WeightError pipelineError(const std::string& text) {
  try {
    pipelineFrom(text);
  } catch (const WeightError& e) {
    return e;
  }
  ADD_FAILURE() << "config accepted:\n" << text;
  return WeightError(Kind::load_failed, "");
}

bool contains(const std::string& text, const std::string& fragment) { return text.find(fragment) != std::string::npos; }

std::vector<float> run(WeightPipeline& pipeline, const BatchData& batch) {
  std::vector<float> weights(batch.size(), -3.0F);
  std::string error;
  EXPECT_TRUE(pipeline.compute(batch.view(), weights.data(), error)) << error;
  return weights;
}

BatchData probabilities(const std::vector<float>& ps) {
  BatchData batch;
  for (const float p : ps) batch.add(Correspondence{50, p, 50, 1.0F, 0.0F, 10});
  return batch;
}

constexpr const char* kTwoStages = R"(
[pipeline]
stages = a, b
[stage.a]
plugin = test_constant
value = 0.5
[stage.b]
plugin = test_constant
per_point = probability
)";

TEST(WeightPipeline, ProductIsTheDefaultCombination) {
  auto pipeline = pipelineFrom(kTwoStages);
  const auto w = run(pipeline, probabilities({0.2F, 0.8F}));
  EXPECT_FLOAT_EQ(w[0], 0.1F);
  EXPECT_FLOAT_EQ(w[1], 0.4F);
}

TEST(WeightPipeline, MinCombineAndExponent) {
  auto min_pipeline = pipelineFrom(std::string(kTwoStages) + "combine = min\n");
  EXPECT_EQ(run(min_pipeline, probabilities({0.2F, 0.8F})), (std::vector<float>{0.2F, 0.5F}));
  auto squared = pipelineFrom(std::string(kTwoStages) + "exponent = 2\n");
  const auto w = run(squared, probabilities({0.2F, 0.8F}));
  EXPECT_FLOAT_EQ(w[0], 0.5F * 0.04F);
  EXPECT_FLOAT_EQ(w[1], 0.5F * 0.64F);
}

TEST(WeightPipeline, OrderMattersForMin) {
  // min then multiply: (0.5 min p) * 3 vs multiply then min: (0.5 * 3) min p
  const std::string three = "[stage.c]\nplugin = test_constant\nvalue = 3\n";
  auto first = pipelineFrom(
      "[pipeline]\nstages = a, b, c\n[stage.a]\nplugin = test_constant\nvalue = 0.5\n"
      "[stage.b]\nplugin = test_constant\nper_point = probability\ncombine = min\n" +
      three);
  auto second = pipelineFrom(
      "[pipeline]\nstages = a, c, b\n[stage.a]\nplugin = test_constant\nvalue = 0.5\n"
      "[stage.b]\nplugin = test_constant\nper_point = probability\ncombine = min\n" +
      three);
  const BatchData batch = probabilities({0.2F, 0.9F});
  const auto w1 = run(first, batch);
  const auto w2 = run(second, batch);
  EXPECT_FLOAT_EQ(w1[0], 0.6F);
  EXPECT_FLOAT_EQ(w1[1], 1.5F);
  EXPECT_FLOAT_EQ(w2[0], 0.2F);
  EXPECT_FLOAT_EQ(w2[1], 0.9F);
}

TEST(WeightPipeline, NoStagesMeansUniformWeights) {
  auto pipeline = pipelineFrom("[dataset]\nontology = semantickitti\n");
  EXPECT_EQ(pipeline.stageCount(), 0U);
  EXPECT_EQ(run(pipeline, probabilities({0.2F, 0.9F})), (std::vector<float>{1.0F, 1.0F}));
}

TEST(WeightPipeline, NanNegativeAndInfiniteOutputsAreSanitisedAndCounted) {
  auto pipeline = pipelineFrom(
      "[pipeline]\nstages = bad, half\n[stage.bad]\nplugin = test_bad_values\n"
      "[stage.half]\nplugin = test_constant\nvalue = 0.5\n");
  const auto w = run(pipeline, probabilities({1, 1, 1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(w, (std::vector<float>{0, 0, 0, 0.25F, 0, 0, 0, 0.25F}));
  EXPECT_EQ(pipeline.lastSanitizedCount(), 6U);
  run(pipeline, probabilities({1}));
  EXPECT_EQ(pipeline.lastSanitizedCount(), 1U);  // per call, not cumulative
}

TEST(WeightPipeline, ComputeFailureNamesTheStageAndZeroesWeights) {
  auto pipeline = pipelineFrom("[pipeline]\nstages = boom\n[stage.boom]\nplugin = test_throws\n");
  const BatchData batch = probabilities({0.5F, 0.5F});
  std::vector<float> weights(2, 7.0F);
  std::string error;
  EXPECT_FALSE(pipeline.compute(batch.view(), weights.data(), error));
  EXPECT_EQ(error, "stage 'boom' (plugin test_throws): deliberate compute failure");
  EXPECT_EQ(weights, (std::vector<float>{0.0F, 0.0F}));
}

TEST(WeightPipeline, IncompleteBatchIsAnError) {
  auto pipeline = pipelineFrom(kTwoStages);
  const BatchData batch = probabilities({0.5F});
  swicp_weight_batch view = batch.view();
  view.residual = nullptr;
  float weight = 3;
  std::string error;
  EXPECT_FALSE(pipeline.compute(view, &weight, error));
  EXPECT_FLOAT_EQ(weight, 0.0F);
  EXPECT_TRUE(contains(error, "lacks an array")) << error;
}

TEST(WeightPipeline, ClassAndCategoryMassOfLastCall) {
  auto pipeline = pipelineFrom(
      "[pipeline]\nstages = lambda\n[stage.lambda]\nplugin = class_weight\n"
      "class.car = 0.25\ncategory.structure = 2\n");
  BatchData batch;
  for (const std::uint32_t label : {10U, 10U, 50U, 40U, 7777U}) batch.add(Correspondence{label, 1, 40, 1, 0, 10});
  run(pipeline, batch);
  const auto category = pipeline.lastCategoryMass();
  EXPECT_DOUBLE_EQ(category[static_cast<std::size_t>(Category::vehicle)], 0.5);
  EXPECT_DOUBLE_EQ(category[static_cast<std::size_t>(Category::structure)], 2.0);
  EXPECT_DOUBLE_EQ(category[static_cast<std::size_t>(Category::road)], 1.0);
  EXPECT_DOUBLE_EQ(category[static_cast<std::size_t>(Category::void_)], 1.0);  // unknown id 7777
  double car = -1;
  std::size_t unknown_count = 0;
  for (const auto& entry : pipeline.lastClassMass()) {
    if (entry.name == "car") car = entry.mass;
    if (entry.id == kUnknownClassId) unknown_count = entry.correspondences;
  }
  EXPECT_DOUBLE_EQ(car, 0.5);
  EXPECT_EQ(unknown_count, 1U);
}

TEST(WeightPipeline, DescribeNamesStagesModesAndFiles) {
  auto pipeline = pipelineFrom(std::string(kTwoStages) + "combine = min\nexponent = 2\n");
  const std::string text = pipeline.describe();
  EXPECT_TRUE(contains(text, "a=test_constant{value=0.5} min b=test_constant{per_point=probability}^2")) << text;
  EXPECT_TRUE(contains(text, (testPluginDir() / "libswicp_plugin_test_constant.so").string())) << text;
}

TEST(WeightPipelineConfig, MisspeltParameterIsRejectedWithLineAndSuggestion) {
  const WeightError e = pipelineError(
      "[pipeline]\nstages = robust\n[stage.robust]\nplugin = robust_kernel\n"
      "kernal = cauchy\n");
  EXPECT_EQ(e.kind(), Kind::bad_parameter);
  EXPECT_TRUE(contains(e.what(), "test.ini:5: stage 'robust': unknown parameter 'kernal' (did you mean 'kernel'?)"))
      << e.what();
  EXPECT_TRUE(contains(e.what(), "kernel (huber|cauchy|geman_mcclure|tukey, default huber)")) << e.what();
}

TEST(WeightPipelineConfig, OutOfRangeParameterIsRejected) {
  const WeightError e = pipelineError("[pipeline]\nstages = robust_kernel\n[stage.robust_kernel]\nscale = 0\n");
  EXPECT_EQ(e.kind(), Kind::bad_parameter);
  EXPECT_TRUE(contains(e.what(), "test.ini:4: stage 'robust_kernel': scale = '0' is out of range (0, 100]"))
      << e.what();
}

TEST(WeightPipelineConfig, MisspeltClassIsBadParameterWithSuggestion) {
  const WeightError e = pipelineError(
      "[pipeline]\nstages = class_weight\n[stage.class_weight]\n"
      "category.road = 1\nclass.side-walk = 0.5\n");
  EXPECT_EQ(e.kind(), Kind::bad_parameter);
  EXPECT_TRUE(contains(e.what(),
                       "test.ini:5: stage 'class_weight': unknown class 'side-walk' in ontology "
                       "semantickitti (did you mean 'sidewalk'?)"))
      << e.what();
}

TEST(WeightPipelineConfig, StructuralMistakesAreRejected) {
  struct Case {
    const char* config;
    const char* message;
  };
  const Case cases[] = {
      {"[pipeline]\nstage = a\n", "test.ini:2: unknown key 'stage' in [pipeline] (did you mean 'stages'?)"},
      {"[pipeline]\nstages = a\n[stage.a]\nplugin = test_constant\n[stage.aa]\nplugin = test_constant\n",
       "test.ini:5: section [stage.aa] is not listed in [pipeline] stages (did you mean 'a'?)"},
      {"[pipeline]\nstages = a, a\n", "test.ini:2: stage 'a' is listed twice"},
      {"[pipeline]\nstages = a\n[stage.a]\nplugin = test_constant\ncombine = max\n",
       "test.ini:5: combine = 'max' is not multiply|min"},
      {"[pipeline]\nstages = a\n[stage.a]\nplugin = test_constant\nexponent = 0\n",
       "test.ini:5: exponent = 0 is out of range (0, 16]"},
      {"[dataset]\nontology = rellis3d\n", "test.ini:2: config is for ontology 'rellis3d' but the data uses"},
  };
  for (const auto& c : cases) {
    const WeightError e = pipelineError(c.config);
    EXPECT_EQ(e.kind(), Kind::bad_parameter) << c.config;
    EXPECT_TRUE(contains(e.what(), c.message)) << e.what();
  }
}

TEST(WeightPipelineConfig, MissingPluginIsNotFound) {
  const WeightError e = pipelineError("[pipeline]\nstages = x\n[stage.x]\nplugin = no_such_plugin\n");
  EXPECT_EQ(e.kind(), Kind::not_found);
  EXPECT_TRUE(contains(e.what(), "'no_such_plugin' not found")) << e.what();
}

TEST(WeightPipelineConfig, PluginDirsAreRelativeToTheConfigFolder) {
  TempDir dir;
  fs::create_directories(dir.path() / "conf" / "my_plugins");
  // A renamed copy still calls itself test_constant in its descriptor: loading it as "mine" must fail.
  fs::copy_file(testPluginDir() / "libswicp_plugin_test_constant.so",
                dir.path() / "conf" / "my_plugins" / "libswicp_plugin_mine.so");
  const fs::path file = dir.path() / "conf" / "mine.ini";
  fs::copy_file(testPluginDir() / "libswicp_plugin_test_constant.so",
                dir.path() / "conf" / "my_plugins" / "libswicp_plugin_test_constant.so");
  std::ofstream(file) << "[pipeline]\nplugin_dirs = my_plugins\nstages = c\n[stage.c]\nplugin = test_constant\n";
  const IniDocument config = IniDocument::load(file);
  auto pipeline = WeightPipeline::fromConfig(config, labels("semantickitti"));
  EXPECT_TRUE(contains(pipeline.describe(), (dir.path() / "conf" / "my_plugins").string())) << pipeline.describe();
  const WeightError e = [&] {
    try {
      std::ofstream(file) << "[pipeline]\nplugin_dirs = my_plugins\nstages = c\n[stage.c]\nplugin = mine\n";
      WeightPipeline::fromConfig(IniDocument::load(file), labels("semantickitti"));
    } catch (const WeightError& error) {
      return error;
    }
    return WeightError(Kind::load_failed, "accepted");
  }();
  EXPECT_EQ(e.kind(), Kind::abi_mismatch);  // the file calls itself test_constant, not mine
}

TEST(WeightPipelineConfig, PluginGivenAsPathIsRelativeToTheConfigFolder) {
  TempDir dir;
  fs::create_directories(dir.path() / "lib");
  fs::copy_file(testPluginDir() / "libswicp_plugin_test_constant.so", dir.path() / "lib" / "anything.so");
  const fs::path file = dir.path() / "path.ini";
  std::ofstream(file) << "[pipeline]\nstages = c\n[stage.c]\nplugin = lib/anything.so\nvalue = 0.25\n";
  auto pipeline = WeightPipeline::fromConfig(IniDocument::load(file), labels("semantickitti"));
  EXPECT_FLOAT_EQ(run(pipeline, probabilities({0.5F}))[0], 0.25F);
  EXPECT_TRUE(contains(pipeline.describe(), (dir.path() / "lib" / "anything.so").string())) << pipeline.describe();
}

}  // namespace
}  // namespace swicp::test
