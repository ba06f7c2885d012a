// Geometric pseudo-classes: the rules on hand-made geometry, the classifier on a synthetic scene whose
// parts have known shapes, the pipeline switch, and the accuracy on the labelled RELLIS-3D frame.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <random>

#include "../shared_data.hpp"
#include "swicp/io/sequence.hpp"
#include "swicp/odometry/pipeline.hpp"
#include "swicp/odometry/pseudo_classes.hpp"
#include "synthetic_scene.hpp"

namespace {

using swicp::odometry::decide;
using swicp::odometry::LocalGeometry;
using swicp::odometry::PseudoClass;

LocalGeometry plane(double normal_vertical, double height) {
  LocalGeometry g;
  g.neighbours = 20;
  g.planarity = 0.9;
  g.linearity = 0.05;
  g.scatter = 0.01;
  g.roughness = 0.01;
  g.normal_vertical = normal_vertical;
  g.axis_vertical = 0.0;
  g.height_above_ground = height;
  return g;
}

TEST(PseudoClassRules, FlatNearTheGroundIsGroundAndItsRoughnessSaysWhichKind) {
  EXPECT_EQ(decide(plane(1.0, 0.05), 0.5).pseudo_class, PseudoClass::smooth_ground);
  LocalGeometry grass = plane(0.95, 0.1);
  grass.roughness = 0.1;
  EXPECT_EQ(decide(grass, 0.5).pseudo_class, PseudoClass::rough_ground);
  // The same flat patch 3 m up is a roof, not ground.
  EXPECT_EQ(decide(plane(1.0, 3.0), 0.5).pseudo_class, PseudoClass::structure);
}

TEST(PseudoClassRules, UprightLinesArePolesVerticalPlanesStructureVolumesScatter) {
  LocalGeometry pole = plane(0.0, 1.5);
  pole.linearity = 0.9, pole.planarity = 0.05, pole.axis_vertical = 0.99;
  EXPECT_EQ(decide(pole, 0.5).pseudo_class, PseudoClass::pole);
  EXPECT_EQ(decide(plane(0.1, 1.5), 0.5).pseudo_class, PseudoClass::structure);
  LocalGeometry bush = plane(0.5, 1.0);
  bush.planarity = 0.2, bush.linearity = 0.2, bush.scatter = 0.4;
  EXPECT_EQ(decide(bush, 0.5).pseudo_class, PseudoClass::scatter);
}

TEST(PseudoClassRules, TooFewNeighboursIsUnknownAtAnEvenProbability) {
  LocalGeometry lonely = plane(1.0, 0.0);
  lonely.neighbours = 3;
  const auto label = decide(lonely, 0.5);
  EXPECT_EQ(label.pseudo_class, PseudoClass::unknown);
  EXPECT_FLOAT_EQ(label.probability, 0.5F);
}

TEST(PseudoClassRules, ProbabilityGrowsWithTheMarginAndStaysBelowCertainty) {
  const float clear = decide(plane(1.0, 0.0), 0.5).probability;
  const float marginal = decide(plane(0.87, 0.0), 0.5).probability;
  EXPECT_GT(clear, marginal);
  EXPECT_LE(clear, 0.95F);
  EXPECT_GE(marginal, 0.55F);
}

// Ground 20 x 20 m, a building wall, a pole and a bush (a random ball), each sampled at 0.1 m spacing
// or so and subsampled as the pipeline would: most points of each part get the matching class.
swicp::odometry::Cloud sceneWithKnownParts() {
  swicp::test::SyntheticScene scene;
  scene.add({-10, -10, 0}, {20, 0, 0}, {0, 20, 0}, 40);  // road
  scene.add({6, -8, 0}, {0, 16, 0}, {0, 0, 6}, 50);      // building wall
  swicp::odometry::Cloud cloud = scene.scan(Eigen::Isometry3d::Identity(), 7, 40.0, 60.0);
  std::mt19937 rng(3);
  std::normal_distribution<float> jitter(0.0F, 0.02F);
  for (int i = 0; i < 400; ++i) {  // a pole, 4 m tall
    const float z = 0.01F * static_cast<float>(i);
    cloud.push_back(swicp::ScanPoint(-4.0F + jitter(rng), 3.0F + jitter(rng), z, 0.0F, 80, 1.0F));
  }
  std::uniform_real_distribution<float> cube(-1.0F, 1.0F);
  for (int i = 0; i < 3000; ++i) {  // a bush: a 2 m ball centred 1.5 m up
    const Eigen::Vector3f p(cube(rng), cube(rng), cube(rng));
    if (p.norm() > 1.0F) continue;
    cloud.push_back(swicp::ScanPoint(-3.0F + p.x(), -5.0F + p.y(), 1.5F + p.z(), 0.0F, 70, 1.0F));
  }
  return swicp::odometry::voxelDownsample(cloud, 0.25);
}

TEST(PseudoClassifier, NamesEachPartOfAKnownSceneByItsShape) {
  swicp::odometry::Cloud cloud = sceneWithKnownParts();
  std::vector<std::uint32_t> truth;
  for (const auto& p : cloud) truth.push_back(p.label);
  const swicp::odometry::PseudoClassifier classifier(swicp::LabelMap::builtin("semantickitti"));
  classifier.classify(cloud, 0.25);
  std::map<std::uint32_t, std::map<std::uint32_t, int>> counts;  // truth -> pseudo label -> points
  std::map<std::uint32_t, int> totals;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ++counts[truth[i]][cloud[i].label];
    ++totals[truth[i]];
  }
  for (const std::uint32_t part : {40U, 50U, 80U, 70U}) {
    ASSERT_GT(totals[part], 10) << "part " << part;
    // Edges (the wall's foot, the pole's ends, the bush's rim) may go either way; the bulk may not.
    EXPECT_GT(counts[part][part], 0.6 * totals[part])
        << "part " << part << ": " << counts[part][part] << " of " << totals[part];
  }
  for (const auto& p : cloud) {
    EXPECT_GE(p.probability, 0.5F);
    EXPECT_LE(p.probability, 0.95F);
  }
}

TEST(PseudoClassifier, UsesTheOntologysOwnClasses) {
  const swicp::odometry::PseudoClassifier rellis(swicp::LabelMap::builtin("rellis3d"));
  EXPECT_EQ(rellis.classId(PseudoClass::smooth_ground), 10U);  // asphalt
  EXPECT_EQ(rellis.classId(PseudoClass::rough_ground), 1U);    // dirt
  EXPECT_EQ(rellis.classId(PseudoClass::pole), 5U);
  EXPECT_EQ(rellis.classId(PseudoClass::scatter), 19U);  // bush
  EXPECT_EQ(rellis.classId(PseudoClass::unknown), 0U);
}

swicp::odometry::OdometryConfig pseudoConfig(bool on_labelled) {
  swicp::odometry::OdometryConfig config;
  config.odometry.pseudo_classes = true;
  config.odometry.pseudo_classes_on_labelled = on_labelled;
  config.odometry.map_voxel_size = 0.25;
  config.odometry.registration_voxel_size = 0.5;
  return config;
}

std::size_t labelledMapPoints(const swicp::odometry::OdometryPipeline& pipeline) {
  std::size_t n = 0;
  for (const auto& p : pipeline.localMap().points()) n += p.label != 0 ? 1 : 0;
  return n;
}

TEST(PseudoClassesInThePipeline, LabelUnlabelledScansAndLeaveLabelledOnesAloneUnlessAsked) {
  swicp::odometry::Cloud unlabelled = sceneWithKnownParts();
  for (auto& p : unlabelled) p.label = 0;
  swicp::odometry::OdometryPipeline off(swicp::odometry::OdometryConfig{}, std::nullopt);
  off.process(unlabelled, 0);
  EXPECT_EQ(labelledMapPoints(off), 0U);

  swicp::odometry::OdometryPipeline on(pseudoConfig(false), std::nullopt);
  on.setOntology(swicp::LabelMap::builtin("semantickitti"));
  on.process(unlabelled, 0);
  EXPECT_GT(labelledMapPoints(on), on.localMap().size() / 2);

  swicp::odometry::Cloud labelled = sceneWithKnownParts();
  for (auto& p : labelled) p.label = 72;  // terrain everywhere: wrong, and must survive
  swicp::odometry::OdometryPipeline keeps(pseudoConfig(false), std::nullopt);
  keeps.process(labelled, 0);
  for (const auto& p : keeps.localMap().points()) ASSERT_EQ(p.label, 72U);
  swicp::odometry::OdometryPipeline replaces(pseudoConfig(true), std::nullopt);
  replaces.process(labelled, 0);
  std::size_t still_terrain = 0;
  for (const auto& p : replaces.localMap().points()) still_terrain += p.label == 72 ? 1 : 0;
  EXPECT_LT(still_terrain, replaces.localMap().size() / 2);
}

// The labelled RELLIS-3D frame (asphalt road through grass, bushes and trees) at the 0.8 m spacing of
// a car scan's map subset. Measured (docs/pseudo_classes.md): flat ground (road + ground categories)
// recalled 85 %, vegetation precision 97 % (recall 60 %). The bounds sit 5 and 12 points below.
TEST(PseudoClassifier, RellisFrameFlatGroundAndVegetationAgreeWithTheLabels) {
  SWICP_REQUIRE_SHARED_DATA("rellis3d_frame104/sequences/00000");
  const auto sequence = swicp::io::Sequence::open(swicp::test::kSharedData / "rellis3d_frame104/sequences/00000");
  const auto labels = swicp::LabelMap::builtin("rellis3d");
  swicp::odometry::Cloud cloud = swicp::odometry::cropAndDownsample(sequence.readScan(0), 2.0, 100.0, 0.8);
  std::vector<swicp::Category> truth;
  for (const auto& p : cloud) truth.push_back(labels.categoryOf(p.label));
  swicp::odometry::PseudoClassifier(labels).classify(cloud, 0.8);
  const auto flat = [](swicp::Category c) { return c == swicp::Category::road || c == swicp::Category::ground; };
  int flat_truth = 0, flat_hit = 0, vegetation_said = 0, vegetation_right = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const swicp::Category said = labels.categoryOf(cloud[i].label);
    flat_truth += flat(truth[i]) ? 1 : 0;
    flat_hit += flat(truth[i]) && flat(said) ? 1 : 0;
    vegetation_said += said == swicp::Category::vegetation ? 1 : 0;
    vegetation_right += said == swicp::Category::vegetation && truth[i] == swicp::Category::vegetation ? 1 : 0;
  }
  ASSERT_GT(flat_truth, 500);
  ASSERT_GT(vegetation_said, 500);
  EXPECT_GT(double(flat_hit) / flat_truth, 0.8);
  EXPECT_GT(double(vegetation_right) / vegetation_said, 0.85);
}

TEST(GeometricConfigs, EveryOneTurnsPseudoClassesOnAndBuildsItsWeights) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(SWICP_SOURCE_DIR) / "configs" / "geometric")) {
    if (entry.path().extension() != ".ini") continue;
    SCOPED_TRACE(entry.path().string());
    const swicp::IniDocument doc = swicp::IniDocument::load(entry.path());
    EXPECT_TRUE(swicp::odometry::parseConfig(doc).odometry.pseudo_classes);
    const auto ontology = doc.get("dataset", "ontology");
    ASSERT_TRUE(ontology.has_value());
    EXPECT_NO_THROW(swicp::WeightPipeline::fromConfig(doc, swicp::LabelMap::builtin(*ontology)));
    ++count;
  }
  EXPECT_GE(count, 3);  // uniform and at least two weightings
}

}  // namespace
