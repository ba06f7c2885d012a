#pragma once
// Semantic label fusion for one map point.
//
// Rule: every frame that observes the point casts one vote (label l, network probability p). The
// fused label is the evidence-weighted majority  argmax_l Σ_{votes with label l} p, and the fused
// probability is that label's support normalised by the number of votes,  Σ_{winner} p / N. So a
// point seen once with p keeps p; a point seen consistently keeps the mean p; disagreement lowers
// it; and one wrong vote cannot flip a label that has more accumulated evidence. Ties keep the
// label that was winning before (then the label voted first), so the result never oscillates.
// Only kSlots labels are tracked; when a new label arrives and all slots are taken, the weakest
// slot is recycled (its votes still count in N, so the probability stays honest).
#include <array>
#include <cstdint>

namespace swicp::map {

class LabelEvidence {
 public:
  static constexpr std::size_t kSlots = 4;
  /// Lower bound of a vote's weight, so that p = 0 (or a non-finite p) still counts as a vote.
  static constexpr float kMinVoteWeight = 1e-3F;

  LabelEvidence() = default;
  LabelEvidence(std::uint32_t label, float probability) { vote(label, probability); }

  void vote(std::uint32_t label, float probability);

  [[nodiscard]] std::uint32_t label() const { return labels_[winner_]; }
  /// In [0, 1]; 0 only before the first vote.
  [[nodiscard]] float probability() const;
  [[nodiscard]] std::uint32_t votes() const { return votes_; }
  /// Accumulated evidence Σp of a label (0 when not tracked).
  [[nodiscard]] float evidence(std::uint32_t label) const;

 private:
  std::array<std::uint32_t, kSlots> labels_{};
  std::array<float, kSlots> mass_{};
  std::uint8_t used_ = 0;
  std::uint8_t winner_ = 0;
  std::uint32_t votes_ = 0;
};

}  // namespace swicp::map
