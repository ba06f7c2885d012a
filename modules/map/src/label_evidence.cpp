#include <algorithm>
#include <cmath>

#include "swicp/map/label_evidence.hpp"

namespace swicp::map {

void LabelEvidence::vote(std::uint32_t label, float probability) {
  const float weight = std::isfinite(probability) ? std::clamp(probability, kMinVoteWeight, 1.0F) : kMinVoteWeight;
  ++votes_;
  std::size_t slot = 0;
  while (slot < used_ && labels_[slot] != label) ++slot;
  if (slot == used_) {
    if (used_ < kSlots) {
      ++used_;
    } else {
      // Recycle the weakest slot other than the winner; its votes stay in votes_.
      slot = winner_ == 0 ? 1 : 0;
      for (std::size_t i = 0; i < kSlots; ++i) {
        if (i != winner_ && mass_[i] < mass_[slot]) slot = i;
      }
    }
    labels_[slot] = label;
    mass_[slot] = 0.0F;
  }
  mass_[slot] += weight;
  // Strictly greater: a tie keeps the current winner.
  if (slot != winner_ && mass_[slot] > mass_[winner_]) winner_ = static_cast<std::uint8_t>(slot);
}

float LabelEvidence::probability() const {
  if (votes_ == 0) return 0.0F;
  return std::clamp(mass_[winner_] / static_cast<float>(votes_), 0.0F, 1.0F);
}

float LabelEvidence::evidence(std::uint32_t label) const {
  for (std::size_t i = 0; i < used_; ++i) {
    if (labels_[i] == label) return mass_[i];
  }
  return 0.0F;
}

}  // namespace swicp::map
