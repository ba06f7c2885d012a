#pragma once
// A flat hash table from voxel coordinates to per-voxel data: open addressing with linear probing
// over a power-of-two slot array, values stored densely (so iteration is a plain array walk).
// std::unordered_map was a third of the map's run time, spent chasing bucket and node pointers.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "swicp/map/voxel_key.hpp"

namespace swicp::map {

template <typename Value>
class VoxelTable {
 public:
  struct Item {
    VoxelKey first;
    Value second;
  };

  [[nodiscard]] std::size_t size() const { return items_.size(); }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] auto begin() const { return items_.begin(); }
  [[nodiscard]] auto end() const { return items_.end(); }
  [[nodiscard]] auto begin() { return items_.begin(); }
  [[nodiscard]] auto end() { return items_.end(); }
  [[nodiscard]] Item& item(std::size_t i) { return items_[i]; }

  [[nodiscard]] const Value* find(const VoxelKey& key) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t s = home(key);; s = (s + 1) & mask_) {
      const Slot& slot = slots_[s];
      if (slot.item == kEmpty) return nullptr;
      if (slot.key == key) return &items_[slot.item].second;
    }
  }
  [[nodiscard]] Value* find(const VoxelKey& key) {
    return const_cast<Value*>(static_cast<const VoxelTable&>(*this).find(key));
  }
  [[nodiscard]] Value& at(const VoxelKey& key) {
    Value* v = find(key);
    if (v == nullptr) throw std::out_of_range("VoxelTable::at: no such voxel");
    return *v;
  }

  /// The value of key, default-constructed when new.
  Value& operator[](const VoxelKey& key) {
    if (Value* v = find(key)) return *v;
    if (2 * (items_.size() + 1) > slots_.size()) rehash(slots_.empty() ? 64 : 2 * slots_.size());
    std::size_t s = home(key);
    while (slots_[s].item != kEmpty) s = (s + 1) & mask_;
    slots_[s] = {key, static_cast<std::uint32_t>(items_.size())};
    items_.push_back({key, Value{}});
    return items_.back().second;
  }

  /// Removes the i-th item; the last item takes its place (so iterate by index and do not advance).
  void eraseAt(std::size_t i) {
    const std::size_t s = slotOf(items_[i].first);
    const std::size_t last = items_.size() - 1;
    if (i != last) {
      slots_[slotOf(items_[last].first)].item = static_cast<std::uint32_t>(i);
      items_[i] = std::move(items_[last]);
    }
    items_.pop_back();
    removeSlot(s);
  }

  void clear() {
    items_.clear();
    slots_.clear();
    mask_ = 0;
  }

 private:
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();
  struct Slot {
    VoxelKey key;
    std::uint32_t item = kEmpty;
  };

  [[nodiscard]] std::size_t home(const VoxelKey& key) const { return VoxelKeyHash{}(key)&mask_; }

  [[nodiscard]] std::size_t slotOf(const VoxelKey& key) const {
    std::size_t s = home(key);
    while (!(slots_[s].key == key) || slots_[s].item == kEmpty) s = (s + 1) & mask_;
    return s;
  }

  /// Backward-shift deletion: later members of the probe run move up so lookups never stop early.
  void removeSlot(std::size_t hole) {
    slots_[hole].item = kEmpty;
    for (std::size_t s = (hole + 1) & mask_; slots_[s].item != kEmpty; s = (s + 1) & mask_) {
      const std::size_t h = home(slots_[s].key);
      // Move s into the hole unless its home lies cyclically in (hole, s].
      const bool stays = hole <= s ? (hole < h && h <= s) : (hole < h || h <= s);
      if (stays) continue;
      slots_[hole] = slots_[s];
      slots_[s].item = kEmpty;
      hole = s;
    }
  }

  void rehash(std::size_t capacity) {
    slots_.assign(capacity, Slot{});
    mask_ = capacity - 1;
    for (std::size_t i = 0; i < items_.size(); ++i) {
      std::size_t s = home(items_[i].first);
      while (slots_[s].item != kEmpty) s = (s + 1) & mask_;
      slots_[s] = {items_[i].first, static_cast<std::uint32_t>(i)};
    }
  }

  std::vector<Slot> slots_;
  std::vector<Item> items_;
  std::size_t mask_ = 0;
};

}  // namespace swicp::map
