// adaptive_class_weight: a group whose residuals are wider than the scene's loses weight from the next
// frame on, only the frame's last batch counts, and the state is deterministic.
#include <gtest/gtest.h>

#include "swicp/core/ini.hpp"
#include "swicp/weighting/weight_pipeline.hpp"
#include "test_batch.hpp"

namespace swicp::test {
namespace {

constexpr std::uint32_t kBuilding = 50;
constexpr std::uint32_t kVegetation = 70;

/// 60 building correspondences at |r| = 2 cm and 40 vegetation ones at `vegetation_residual`.
BatchData scene(std::uint64_t frame, float vegetation_residual, std::uint32_t iteration = 0) {
  BatchData batch;
  for (int i = 0; i < 60; ++i) batch.add({kBuilding, 1.0F, kBuilding, 1.0F, (i % 2 ? 0.02F : -0.02F), 10});
  for (int i = 0; i < 40; ++i) batch.add({kVegetation, 1.0F, kVegetation, 1.0F, vegetation_residual, 10});
  batch.setFrame(frame, iteration);
  return batch;
}

const std::vector<std::pair<std::string, std::string>> kImmediate = {{"window", "1"}, {"min_points", "5"}};

TEST(AdaptiveClassWeightPlugin, StartsNeutralThenWeighsByInverseResidualVariance) {
  DirectPolicy policy("adaptive_class_weight", kImmediate);
  const auto first = policy.compute(scene(0, 0.2F));
  for (const float w : first) EXPECT_FLOAT_EQ(w, 1.0F);  // nothing seen yet
  const auto second = policy.compute(scene(1, 0.2F));
  EXPECT_FLOAT_EQ(second.front(), 1.0F);  // building fits like the scene (median 2 cm)
  EXPECT_FLOAT_EQ(second.back(), 0.1F);   // vegetation: (0.02 / 0.2)^2 = 0.01, clamped to min_weight
}

TEST(AdaptiveClassWeightPlugin, OnlyTheFramesLastBatchCounts) {
  DirectPolicy policy("adaptive_class_weight", kImmediate);
  (void)policy.compute(scene(0, 0.2F, 0));   // an early iteration: vegetation far off
  (void)policy.compute(scene(0, 0.04F, 1));  // converged: vegetation at twice the scene's scale
  const auto next = policy.compute(scene(1, 0.04F));
  EXPECT_NEAR(next.back(), 0.25F, 1e-6);  // (0.02 / 0.04)^2
  // Within a frame the weights do not move, whatever the batches show.
  const auto same_frame = policy.compute(scene(1, 0.5F, 1));
  EXPECT_NEAR(same_frame.back(), 0.25F, 1e-6);
}

TEST(AdaptiveClassWeightPlugin, AveragesOverTheWindowAndIsDeterministic) {
  const std::vector<std::pair<std::string, std::string>> slow = {{"window", "4"}, {"min_points", "5"}};
  DirectPolicy a("adaptive_class_weight", slow);
  DirectPolicy b("adaptive_class_weight", slow);
  std::vector<float> last_a, last_b;
  // Vegetation fits like the scene, then turns bad: its weight falls over several frames, not at once.
  std::vector<float> vegetation_weights;
  for (std::uint64_t frame = 0; frame < 8; ++frame) {
    const float residual = frame < 3 ? 0.02F : 0.04F;
    last_a = a.compute(scene(frame, residual));
    last_b = b.compute(scene(frame, residual));
    vegetation_weights.push_back(last_a.back());
  }
  EXPECT_EQ(last_a, last_b);
  EXPECT_FLOAT_EQ(vegetation_weights[3], 1.0F);
  EXPECT_LT(vegetation_weights[4], 1.0F);
  EXPECT_LT(vegetation_weights[5], vegetation_weights[4]);
  EXPECT_LT(vegetation_weights[7], vegetation_weights[5]);
  // One wide frame of four moves the scale a quarter of the way: (0.02 / 0.025)^2 = 0.64, not 0.25.
  EXPECT_NEAR(vegetation_weights[4], 0.64F, 1e-5);
}

TEST(AdaptiveClassWeightPlugin, AGroupsFirstScaleStartsFromTheScenes) {
  // Until a group has been seen nothing says it fits differently: its first frame moves its scale one
  // window step from the scene's, 0.75 * 2 cm + 0.25 * 4 cm = 2.5 cm, so (0.02 / 0.025)^2 = 0.64.
  DirectPolicy policy("adaptive_class_weight", {{"window", "4"}, {"min_points", "5"}});
  (void)policy.compute(scene(0, 0.04F));
  EXPECT_NEAR(policy.compute(scene(1, 0.04F)).back(), 0.64F, 1e-5);
}

TEST(AdaptiveClassWeightPlugin, ResidualsOnYoungMapPointsDoNotCount) {
  const auto vegetation_weight = [](std::uint32_t observations) {
    DirectPolicy policy("adaptive_class_weight", {{"window", "1"}, {"min_points", "5"}, {"min_observations", "3"}});
    BatchData batch;
    for (int i = 0; i < 60; ++i) batch.add({kBuilding, 1.0F, kBuilding, 1.0F, 0.02F, 10});
    for (int i = 0; i < 40; ++i) batch.add({kVegetation, 1.0F, kVegetation, 1.0F, 0.2F, observations});
    (void)policy.compute(batch);
    batch.setFrame(1);
    return policy.compute(batch).back();
  };
  EXPECT_FLOAT_EQ(vegetation_weight(2), 1.0F);  // map points seen twice: not evidence yet
  EXPECT_FLOAT_EQ(vegetation_weight(3), 0.1F);
}

TEST(AdaptiveClassWeightPlugin, AGroupThatAloneHoldsTheWeakestDirectionKeepsItsWeight) {
  // Road holds z, vegetation y, and the few poles alone hold x, the weakest direction: their residuals
  // are 10x the scene's, yet nothing else could check them there. Once cars face x too, they can.
  constexpr std::uint32_t kPole = 80;
  constexpr std::uint32_t kRoad = 40;
  constexpr std::uint32_t kCar = 10;
  const auto pole_weight = [](int cars_facing_x) {
    DirectPolicy policy("adaptive_class_weight", kImmediate);
    BatchData batch;
    for (int i = 0; i < 80; ++i) batch.add({kRoad, 1.0F, kRoad, 1.0F, 0.02F, 10, {0.0F, 0.0F, 1.0F}});
    for (int i = 0; i < 70; ++i) batch.add({kVegetation, 1.0F, kVegetation, 1.0F, 0.02F, 10, {0.0F, 1.0F, 0.0F}});
    for (int i = 0; i < cars_facing_x; ++i) batch.add({kCar, 1.0F, kCar, 1.0F, 0.02F, 10, {1.0F, 0.0F, 0.0F}});
    for (int i = 0; i < 20; ++i) batch.add({kPole, 1.0F, kPole, 1.0F, 0.2F, 10, {1.0F, 0.0F, 0.0F}});
    (void)policy.compute(batch);
    batch.setFrame(1);
    return policy.compute(batch).back();
  };
  EXPECT_FLOAT_EQ(pole_weight(0), 1.0F);
  EXPECT_FLOAT_EQ(pole_weight(40), 0.1F);  // the cars hold 2/3 of x: the poles are judged like the rest
}

TEST(AdaptiveClassWeightPlugin, GroupsByClassWhenAsked) {
  DirectPolicy policy("adaptive_class_weight", {{"window", "1"}, {"min_points", "5"}, {"group", "class"}});
  BatchData batch;  // car and truck (both vehicle): only the car misfits
  for (int i = 0; i < 60; ++i) batch.add({kBuilding, 1.0F, kBuilding, 1.0F, 0.02F, 10});
  for (int i = 0; i < 20; ++i) batch.add({10, 1.0F, 10, 1.0F, 0.2F, 10});
  for (int i = 0; i < 20; ++i) batch.add({18, 1.0F, 18, 1.0F, 0.02F, 10});
  (void)policy.compute(batch);
  batch.setFrame(1);
  const auto w = policy.compute(batch);
  EXPECT_FLOAT_EQ(w[60], 0.1F);  // car
  EXPECT_FLOAT_EQ(w[80], 1.0F);  // truck
}

// The weights it applied reach frames.csv through the descriptor's report: one lambda_<category> each.
TEST(AdaptiveClassWeightPlugin, ReportsTheWeightItAppliedPerGroup) {
  const IniDocument config = IniDocument::parse(
      "[pipeline]\nstages = adaptive\n[stage.adaptive]\nplugin = adaptive_class_weight\nwindow = 1\nmin_points = 5\n",
      "adaptive.ini");
  WeightPipeline pipeline = WeightPipeline::fromConfig(config, labels("semantickitti"), {builtinPluginDir()});
  const auto before = pipeline.stateReport();
  ASSERT_EQ(before.size(), 7U);  // the seven categories, in their standard order
  EXPECT_EQ(before.front().first, "adaptive.lambda_structure");
  EXPECT_EQ(before[3].first, "adaptive.lambda_vegetation");
  for (const auto& [name, value] : before) EXPECT_EQ(value, 1.0) << name;
  std::string error;
  for (std::uint64_t frame = 0; frame < 2; ++frame) {
    BatchData batch = scene(frame, 0.2F);
    std::vector<float> weights(batch.size());
    ASSERT_TRUE(pipeline.compute(batch.view(), weights.data(), error)) << error;
  }
  const auto after = pipeline.stateReport();
  EXPECT_NEAR(after[3].second, 0.1, 1e-6);  // vegetation, clamped to min_weight, as applied in frame 1
  EXPECT_NEAR(after[0].second, 1.0, 1e-6);
}

}  // namespace
}  // namespace swicp::test
