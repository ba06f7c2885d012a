// Each built-in plugin's formula on hand-made batches, computed directly through the C ABI.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "swicp/weighting/weight_error.hpp"
#include "test_batch.hpp"

namespace swicp::test {
namespace {

// SemanticKITTI ids used below.
constexpr std::uint32_t kUnlabeled = 0, kCar = 10, kTruck = 18, kPerson = 30, kBicyclist = 31, kRoad = 40,
                        kBuilding = 50, kVegetation = 70, kMovingCar = 252, kMovingPerson = 254;

Correspondence withObservations(std::uint32_t n) {
  Correspondence c;
  c.observations = n;
  return c;
}
Correspondence withResidual(float r) {
  Correspondence c;
  c.residual = r;
  return c;
}
Correspondence labelled(std::uint32_t scan, float p, std::uint32_t map, float map_p = 1.0F) {
  return Correspondence{scan, p, map, map_p, 0.0F, 10};
}

TEST(StabilityPlugin, HardStepAtMinObservations) {
  DirectPolicy policy("stability", {{"min_observations", "3"}});
  const auto w =
      policy.compute(BatchData({withObservations(0), withObservations(2), withObservations(3), withObservations(50)}));
  EXPECT_EQ(w, (std::vector<float>{0.0F, 0.0F, 1.0F, 1.0F}));
}

TEST(StabilityPlugin, SoftRampRisesLinearlyToOneAtK) {
  DirectPolicy policy("stability", {{"min_observations", "5"}, {"ramp", "4"}, {"unstable_weight", "0.2"}});
  const auto w =
      policy.compute(BatchData({withObservations(0), withObservations(1), withObservations(3), withObservations(5)}));
  // Ramp from 0.2 at k - r = 1 to 1 at k = 5: at n = 3 halfway, 0.2 + 0.8 * 0.5.
  EXPECT_FLOAT_EQ(w[0], 0.2F);
  EXPECT_FLOAT_EQ(w[1], 0.2F);
  EXPECT_FLOAT_EQ(w[2], 0.6F);
  EXPECT_FLOAT_EQ(w[3], 1.0F);
}

Correspondence withPlanarity(float planarity) {
  Correspondence c;
  c.planarity = planarity;
  return c;
}

TEST(PlanarityPlugin, WeightRisesFromTheFloorWithPlanarity) {
  DirectPolicy policy("planarity", {{"power", "2"}, {"floor", "0.1"}});
  const auto w = policy.compute(BatchData(
      {withPlanarity(0.0F), withPlanarity(0.5F), withPlanarity(1.0F), withPlanarity(-0.2F), withPlanarity(1.3F)}));
  EXPECT_FLOAT_EQ(w[0], 0.1F);
  EXPECT_FLOAT_EQ(w[1], 0.1F + 0.9F * 0.25F);
  EXPECT_FLOAT_EQ(w[2], 1.0F);
  EXPECT_FLOAT_EQ(w[3], 0.1F);  // out of range: clamped to [0, 1]
  EXPECT_FLOAT_EQ(w[4], 1.0F);
  const auto nan = policy.compute(BatchData({withPlanarity(std::numeric_limits<float>::quiet_NaN())}));
  EXPECT_FLOAT_EQ(nan[0], 0.1F);  // no plane, not no weight
}

TEST(PlanarityPlugin, NeutralWhenTheHostHasNoPlanarity) {
  DirectPolicy policy("planarity", {});
  BatchData batch({withPlanarity(0.0F), withPlanarity(0.3F)});
  batch.dropPlanarity();
  EXPECT_EQ(policy.compute(batch), (std::vector<float>{1.0F, 1.0F}));
}

TEST(RobustKernelPlugin, KernelsMatchTheirFormulas) {
  const BatchData batch({withResidual(0.05F), withResidual(-0.2F), withResidual(0.1F)});
  const float u_small = 0.5F * 0.5F;  // (0.05 / 0.1)^2
  const auto huber = DirectPolicy("robust_kernel", {{"scale", "0.1"}}).compute(batch);
  EXPECT_FLOAT_EQ(huber[0], 1.0F);
  EXPECT_FLOAT_EQ(huber[1], 0.5F);  // c / |r|
  const auto cauchy = DirectPolicy("robust_kernel", {{"kernel", "cauchy"}, {"scale", "0.1"}}).compute(batch);
  EXPECT_FLOAT_EQ(cauchy[0], 1.0F / (1.0F + u_small));
  EXPECT_FLOAT_EQ(cauchy[2], 0.5F);
  const auto gm = DirectPolicy("robust_kernel", {{"kernel", "geman_mcclure"}, {"scale", "0.1"}}).compute(batch);
  EXPECT_FLOAT_EQ(gm[2], 0.25F);
  EXPECT_FLOAT_EQ(gm[1], 1.0F / 25.0F);  // (1 + 4)^-2
  const auto tukey = DirectPolicy("robust_kernel", {{"kernel", "tukey"}, {"scale", "0.1"}}).compute(batch);
  EXPECT_FLOAT_EQ(tukey[0], (1.0F - u_small) * (1.0F - u_small));
  EXPECT_FLOAT_EQ(tukey[1], 0.0F);  // beyond c
}

TEST(RobustKernelPlugin, AdaptiveScaleFollowsMadAndIgnoresOutlierMagnitude) {
  // Residuals -0.02..0.03 plus one outlier: median 0.01, MAD 0.02, so c = 1.345 * 1.4826 * 0.02.
  const std::vector<float> inliers = {-0.02F, -0.01F, 0.0F, 0.01F, 0.02F, 0.03F};
  const double c = 1.345 * 1.4826 * 0.02;
  for (const float outlier : {5.0F, 50.0F}) {
    BatchData batch;
    for (const float r : inliers) batch.add(withResidual(r));
    batch.add(withResidual(outlier));
    const auto w = DirectPolicy("robust_kernel", {{"adaptive", "true"}}).compute(batch);
    EXPECT_NEAR(w[6], c / outlier, 1e-6);
    EXPECT_FLOAT_EQ(w[0], 1.0F);  // |-0.02| < c = 0.0399
  }
  BatchData tight({withResidual(0.0F), withResidual(0.001F), withResidual(0.2F)});
  const auto clamped = DirectPolicy("robust_kernel", {{"adaptive", "true"}, {"min_scale", "0.05"}}).compute(tight);
  EXPECT_FLOAT_EQ(clamped[2], 0.05F / 0.2F);
}

TEST(RobustKernelPlugin, SubsampledMadEstimatesTheResidualSigma) {
  // 20000 Gaussian residuals (sigma 5 cm): 1.4826 * MAD estimates sigma, so c ~ 1.345 * 0.05 whether
  // the MAD uses every residual or a strided subset of 4096 (tolerance: 4 standard errors of a median
  // of 4096 samples, ~1.25 / sqrt(4096) = 2 % each).
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0F, 0.05F);
  BatchData batch;
  for (int i = 0; i < 20000; ++i) batch.add(withResidual(noise(rng)));
  batch.add(withResidual(1.0F));
  const float all = DirectPolicy("robust_kernel", {{"adaptive", "true"}, {"mad_samples", "0"}}).compute(batch).back();
  const float subset = DirectPolicy("robust_kernel", {{"adaptive", "true"}}).compute(batch).back();
  EXPECT_NEAR(all, 1.345 * 0.05, 0.04 * 1.345 * 0.05);  // w(1 m) = c / 1 m
  EXPECT_NEAR(subset, all, 0.08 * all);
}

TEST(SemanticCompatibilityPlugin, AgreeGivesPDisagreeGivesOneMinusP) {
  DirectPolicy policy("semantic_compatibility", {});
  const auto w = policy.compute(
      BatchData({labelled(kCar, 0.8F, kCar), labelled(kCar, 0.8F, kBuilding), labelled(kMovingCar, 0.9F, kCar),
                 labelled(kUnlabeled, 0.9F, kCar), labelled(kRoad, 0.7F, kUnlabeled)}));
  EXPECT_FLOAT_EQ(w[0], 0.8F);
  EXPECT_NEAR(w[1], 0.2F, 1e-6);
  EXPECT_FLOAT_EQ(w[2], 0.9F);  // base_class: moving-car agrees with car
  EXPECT_FLOAT_EQ(w[3], 1.0F);  // void_neutral
  EXPECT_FLOAT_EQ(w[4], 1.0F);
}

TEST(SemanticCompatibilityPlugin, AgreementModes) {
  const BatchData batch({labelled(kMovingCar, 0.9F, kCar), labelled(kCar, 0.9F, kTruck)});
  const auto by_class = DirectPolicy("semantic_compatibility", {{"agree", "class"}}).compute(batch);
  EXPECT_NEAR(by_class[0], 0.1F, 1e-6);
  EXPECT_NEAR(by_class[1], 0.1F, 1e-6);
  const auto by_category = DirectPolicy("semantic_compatibility", {{"agree", "category"}}).compute(batch);
  EXPECT_NEAR(by_category[0], 0.1F, 1e-6);  // moving-car is dynamic, car is vehicle
  EXPECT_FLOAT_EQ(by_category[1], 0.9F);    // both vehicles
}

TEST(SemanticCompatibilityPlugin, MovableOnlyPenalisesOnlyMovableMapLabels) {
  DirectPolicy policy("semantic_compatibility", {{"movable_only", "true"}});
  const auto w = policy.compute(BatchData(
      {labelled(kCar, 0.9F, kBuilding), labelled(kBuilding, 0.9F, kCar), labelled(kBuilding, 0.9F, kMovingPerson)}));
  EXPECT_FLOAT_EQ(w[0], 1.0F);  // map label static: no penalty
  EXPECT_NEAR(w[1], 0.1F, 1e-6);
  EXPECT_NEAR(w[2], 0.1F, 1e-6);
}

TEST(SemanticCompatibilityPlugin, ProbabilitySourceAndFloor) {
  const BatchData batch({labelled(kCar, 0.8F, kCar, 0.5F), labelled(kCar, 0.95F, kRoad, 0.5F)});
  const auto product = DirectPolicy("semantic_compatibility", {{"probability", "product"}}).compute(batch);
  EXPECT_FLOAT_EQ(product[0], 0.4F);
  const auto map = DirectPolicy("semantic_compatibility", {{"probability", "map"}}).compute(batch);
  EXPECT_FLOAT_EQ(map[0], 0.5F);
  const auto floored = DirectPolicy("semantic_compatibility", {{"min_weight", "0.3"}}).compute(batch);
  EXPECT_FLOAT_EQ(floored[1], 0.3F);  // 1 - 0.95 raised to the floor
}

TEST(ClassWeightPlugin, ClassThenCategoryThenDefault) {
  DirectPolicy policy(
      "class_weight",
      {{"class.car", "0.2"}, {"category.vehicle", "0.5"}, {"category.structure", "2"}, {"default", "0.7"}});
  const auto w =
      policy.compute(BatchData({labelled(kCar, 1, kRoad), labelled(kTruck, 1, kRoad), labelled(kBuilding, 1, kRoad),
                                labelled(kRoad, 1, kCar), labelled(12345, 1, kCar)}));
  EXPECT_FLOAT_EQ(w[0], 0.2F);  // class key wins
  EXPECT_FLOAT_EQ(w[1], 0.5F);  // category key
  EXPECT_FLOAT_EQ(w[2], 2.0F);
  EXPECT_FLOAT_EQ(w[3], 0.7F);  // default
  EXPECT_FLOAT_EQ(w[4], 0.7F);  // id outside the ontology: void's weight = default here
}

TEST(ClassWeightPlugin, MapLabelSourceUsesTargetLabel) {
  DirectPolicy policy("class_weight", {{"class.car", "0.25"}, {"label_source", "map"}});
  const auto w = policy.compute(BatchData({labelled(kRoad, 1, kCar), labelled(kCar, 1, kRoad)}));
  EXPECT_FLOAT_EQ(w[0], 0.25F);
  EXPECT_FLOAT_EQ(w[1], 1.0F);
}

TEST(ClassWeightPlugin, BothLabelSourcesTakeTheSmallerWeight) {
  DirectPolicy policy("class_weight", {{"class.car", "0.25"}, {"category.structure", "1.5"}, {"label_source", "both"}});
  const auto w = policy.compute(BatchData({labelled(kRoad, 1, kCar), labelled(kCar, 1, kRoad),
                                           labelled(kBuilding, 1, kBuilding), labelled(kCar, 1, kCar)}));
  EXPECT_FLOAT_EQ(w[0], 0.25F);  // a car's trail in the map, road in the scan
  EXPECT_FLOAT_EQ(w[1], 0.25F);
  EXPECT_FLOAT_EQ(w[2], 1.5F);  // agreeing labels keep their class's own weight (min, not product)
  EXPECT_FLOAT_EQ(w[3], 0.25F);
}

TEST(ClassWeightPlugin, RellisNamesResolve) {
  DirectPolicy policy("class_weight", {{"class.tree", "0.4"}, {"category.vegetation", "0.6"}}, "rellis3d");
  const auto w = policy.compute(BatchData({labelled(4, 1, 4), labelled(3, 1, 3), labelled(12, 1, 12)}));
  EXPECT_EQ(w, (std::vector<float>{0.4F, 0.6F, 1.0F}));
}

void expectCreateError(const std::string& plugin, const std::vector<std::pair<std::string, std::string>>& params,
                       const std::vector<std::string>& fragments) {
  try {
    createDirect(plugin, params);
    FAIL() << "expected create to fail";
  } catch (const WeightError& e) {
    EXPECT_EQ(e.kind(), WeightError::Kind::create_failed);
    for (const auto& fragment : fragments)
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ClassWeightPlugin, RejectsMisspeltNamesWithSuggestion) {
  expectCreateError("class_weight", {{"class.carr", "0.2"}}, {"unknown class 'carr'", "did you mean 'car'"});
  expectCreateError("class_weight", {{"category.vegetaton", "0.2"}},
                    {"unknown category 'vegetaton'", "did you mean 'vegetation'"});
  expectCreateError("class_weight", {{"defualt", "0.2"}},
                    {"unknown parameter 'defualt'", "did you mean 'default'", "class.<name> ([0, 1000]"});
}

TEST(ClassWeightPlugin, RejectsNegativeAndNanWeights) {
  expectCreateError("class_weight", {{"class.car", "-1"}}, {"class.car = '-1' is out of range [0, 1000]"});
  expectCreateError("class_weight", {{"category.road", "nan"}}, {"category.road = 'nan' is out of range"});
}

TEST(DynamicFilterPlugin, DefaultRemovesMovingClassesOnEitherSide) {
  DirectPolicy policy("dynamic_filter", {});
  const auto w = policy.compute(BatchData({labelled(kMovingCar, 1, kRoad), labelled(kRoad, 1, kMovingPerson),
                                           labelled(kCar, 1, kCar), labelled(kPerson, 1, kRoad)}));
  EXPECT_EQ(w, (std::vector<float>{0.0F, 0.0F, 1.0F, 1.0F}));
}

TEST(DynamicFilterPlugin, NamedClassesCategoriesAndScanOnly) {
  DirectPolicy policy("dynamic_filter",
                      {{"classes", "person, bicyclist"}, {"categories", "vegetation"}, {"label", "scan"}});
  const auto w = policy.compute(
      BatchData({labelled(kPerson, 1, kRoad), labelled(kBicyclist, 1, kRoad), labelled(kVegetation, 1, kRoad),
                 labelled(kRoad, 1, kPerson), labelled(kMovingCar, 1, kRoad)}));
  EXPECT_EQ(w, (std::vector<float>{0.0F, 0.0F, 0.0F, 1.0F, 1.0F}));
  expectCreateError("dynamic_filter", {{"classes", "persn"}}, {"unknown class 'persn'", "did you mean 'person'"});
}

}  // namespace
}  // namespace swicp::test
