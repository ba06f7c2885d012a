// --labels predicted: configured error rates, lower probabilities where wrong, spatially coherent
// mistakes, and config validation.
#include <gtest/gtest.h>

#include <fstream>

#include "sim_fixture.hpp"
#include "swicp/core/error.hpp"

namespace swicp::sim::test {
namespace {

struct Comparison {
  double expected_rate = 0.0;
  double measured_rate = 0.0;
  double p_right = 0.0;
  double p_wrong = 0.0;
  double neighbour_wrong_given_wrong = 0.0;
};

Comparison compare(const std::string& scenario, const std::string& sensor, std::size_t frames) {
  SimOptions o = smallOptions(scenario, sensor, frames, 9);
  o.predicted_labels = true;
  const Simulator sim(o);
  Comparison c;
  double n = 0, wrong = 0, sum_right = 0, sum_wrong = 0, expected = 0;
  double wrong_pairs = 0, wrong_neighbours = 0;
  for (std::size_t k = 0; k < frames; ++k) {
    const auto gt = sim.groundTruthScan(k);
    auto pred = gt;
    sim.confusion()->apply(pred, k, sim.scene().seed);
    for (std::size_t i = 0; i < gt.cloud.size(); ++i) {
      if (gt.returned[i] == 0) continue;
      const auto id = static_cast<std::uint16_t>(semanticId(gt.cloud[i].label));
      const bool bad = semanticId(pred.cloud[i].label) != id;
      ++n;
      expected += sim.confusion()->errorRate(id);
      if (bad) {
        ++wrong;
        sum_wrong += pred.cloud[i].probability;
        // Ring-major order: the next point of the same ring is the azimuth neighbour.
        if (i + 1 < gt.cloud.size() && semanticId(gt.cloud[i + 1].label) == id && gt.returned[i + 1] != 0) {
          ++wrong_pairs;
          if (semanticId(pred.cloud[i + 1].label) != id) ++wrong_neighbours;
        }
      } else {
        sum_right += pred.cloud[i].probability;
      }
    }
  }
  c.expected_rate = expected / n;
  c.measured_rate = wrong / n;
  c.p_right = sum_right / (n - wrong);
  c.p_wrong = sum_wrong / wrong;
  c.neighbour_wrong_given_wrong = wrong_neighbours / wrong_pairs;
  return c;
}

TEST(SimLabels, PredictedLabelsFollowTheConfiguredRatesAndAreLessConfidentWhenWrong) {
  for (const auto& [scenario, sensor] : {std::pair<std::string, std::string>{"urban", "hdl64"}, {"offroad", "vlp32"}}) {
    const Comparison c = compare(scenario, sensor, 2);
    ASSERT_GT(c.expected_rate, 0.02) << scenario;
    // Errors come in blobs, so two scans sample only a few hundred independent decisions: +-35 %.
    EXPECT_NEAR(c.measured_rate, c.expected_rate, 0.35 * c.expected_rate) << scenario;
    EXPECT_GT(c.p_right, c.p_wrong + 0.2) << scenario;
    // Coherent: the neighbour of a wrong point is far more often wrong than the base rate.
    EXPECT_GT(c.neighbour_wrong_given_wrong, std::max(2.0 * c.measured_rate, c.measured_rate + 0.2)) << scenario;
  }
}

TEST(SimLabels, GroundTruthModeLeavesLabelsAndCertainty) {
  const Simulator sim(smallOptions("urban", "vlp32", 1));
  EXPECT_EQ(sim.confusion(), nullptr);
  const auto scan = sim.scan(0);
  for (const auto& p : scan.cloud) ASSERT_EQ(p.probability, 1.0F);
}

void writeFile(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(SimLabels, ConfigErrorsNameFileAndLine) {
  const auto dir = std::filesystem::path(SWICP_BINARY_DIR) / "test_sim_tmp";
  std::filesystem::create_directories(dir);
  const LabelMap labels = LabelMap::builtin("semantickitti");
  const auto bad_class = dir / "bad_class.ini";
  writeFile(bad_class, "[model]\nblob_size = 1\n[confusion.car]\ntruk = 0.1\n");
  try {
    (void)ConfusionModel::load(bad_class, labels);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad_class.ini:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truck"), std::string::npos) << e.what();
  }
  const auto too_much = dir / "too_much.ini";
  writeFile(too_much, "[confusion.road]\nsidewalk = 0.7\nparking = 0.6\n");
  EXPECT_THROW((void)ConfusionModel::load(too_much, labels), Error);
  const auto wrong_ontology = dir / "wrong_ontology.ini";
  writeFile(wrong_ontology, "[model]\nontology = rellis3d\n");
  EXPECT_THROW((void)ConfusionModel::load(wrong_ontology, labels), Error);
  // The shipped configs load.
  EXPECT_NO_THROW((void)ConfusionModel::load(ConfusionModel::defaultConfig("semantickitti"), labels));
  EXPECT_NO_THROW((void)ConfusionModel::load(ConfusionModel::defaultConfig("rellis3d"), LabelMap::builtin("rellis3d")));
}

}  // namespace
}  // namespace swicp::sim::test
