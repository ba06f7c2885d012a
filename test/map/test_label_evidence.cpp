#include <gtest/gtest.h>

#include <cmath>

#include "swicp/map/label_evidence.hpp"

namespace swicp::map {
namespace {

TEST(LabelEvidence, SingleVoteKeepsTheNetworkProbability) {
  const LabelEvidence e(40, 0.6F);
  EXPECT_EQ(e.label(), 40U);
  EXPECT_FLOAT_EQ(e.probability(), 0.6F);
}

TEST(LabelEvidence, EvidenceWeightedMajority) {
  LabelEvidence e;
  // Three confident "road" votes outweigh four unsure "car" votes: 3*0.9 = 2.7 > 4*0.3 = 1.2.
  for (int i = 0; i < 4; ++i) e.vote(10, 0.3F);
  for (int i = 0; i < 3; ++i) e.vote(40, 0.9F);
  EXPECT_EQ(e.label(), 40U);
  EXPECT_NEAR(e.probability(), 2.7F / 7.0F, 1e-6F);
  EXPECT_NEAR(e.evidence(10), 1.2F, 1e-6F);
}

TEST(LabelEvidence, OneWrongVoteDoesNotFlipAWellObservedPoint) {
  LabelEvidence e;
  for (int i = 0; i < 9; ++i) e.vote(40, 0.8F);
  e.vote(10, 0.99F);
  EXPECT_EQ(e.label(), 40U);
  EXPECT_NEAR(e.probability(), 9 * 0.8F / 10.0F, 1e-6F);
}

TEST(LabelEvidence, TieKeepsTheCurrentWinner) {
  LabelEvidence e(40, 0.5F);
  e.vote(10, 0.5F);
  EXPECT_EQ(e.label(), 40U);
  e.vote(10, 0.1F);
  EXPECT_EQ(e.label(), 10U);
}

TEST(LabelEvidence, BadProbabilitiesStillCountAsWeakVotes) {
  LabelEvidence e(40, std::nanf(""));
  e.vote(40, -3.0F);
  e.vote(40, 7.0F);  // clamped to 1
  EXPECT_EQ(e.votes(), 3U);
  EXPECT_TRUE(std::isfinite(e.probability()));
  EXPECT_NEAR(e.probability(), (1.0F + 2 * LabelEvidence::kMinVoteWeight) / 3.0F, 1e-6F);
}

TEST(LabelEvidence, MoreLabelsThanSlotsKeepTheWinnerAndAnHonestProbability) {
  LabelEvidence e;
  for (int i = 0; i < 5; ++i) e.vote(1, 1.0F);
  for (std::uint32_t label = 2; label < 12; ++label) e.vote(label, 0.5F);
  EXPECT_EQ(e.label(), 1U);
  EXPECT_NEAR(e.probability(), 5.0F / 15.0F, 1e-6F);
  EXPECT_EQ(e.votes(), 15U);
}

}  // namespace
}  // namespace swicp::map
