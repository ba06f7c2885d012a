#pragma once
// A flat hash table from voxel coordinates to per-voxel data: open addressing with linear probing
// over a power-of-two slot array (at most half full), each value stored in its slot.
// std::unordered_map was a third of the map's run time, spent chasing bucket and node pointers; a
// separate dense value array still cost one dependent cache miss per voxel a query visits (slot, then
// value, then the points), which is why values now live in the slots themselves.
#include <cstddef>
#include <cstdint>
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

 private:
  struct Slot {
    Item item;
    bool used = false;
  };

  /// Walks the used slots in slot order, which depends on the keys, the capacity and the history of
  /// inserts and erases: callers must not rely on it.
  template <typename SlotT, typename ItemT>
  class Iterator {
   public:
    Iterator(SlotT* at, SlotT* end) : at_(at), end_(end) { skipUnused(); }
    ItemT& operator*() const { return at_->item; }
    ItemT* operator->() const { return &at_->item; }
    Iterator& operator++() {
      ++at_;
      skipUnused();
      return *this;
    }
    friend bool operator==(const Iterator& a, const Iterator& b) { return a.at_ == b.at_; }
    friend bool operator!=(const Iterator& a, const Iterator& b) { return a.at_ != b.at_; }

   private:
    void skipUnused() {
      while (at_ != end_ && !at_->used) ++at_;
    }
    SlotT* at_;
    SlotT* end_;
  };

 public:
  using iterator = Iterator<Slot, Item>;
  using const_iterator = Iterator<const Slot, const Item>;

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  /// Slots (what a full walk visits): at least twice size(), and never shrinking.
  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }
  [[nodiscard]] const_iterator begin() const { return {slots_.data(), slots_.data() + slots_.size()}; }
  [[nodiscard]] const_iterator end() const { return {slots_.data() + slots_.size(), slots_.data() + slots_.size()}; }
  [[nodiscard]] iterator begin() { return {slots_.data(), slots_.data() + slots_.size()}; }
  [[nodiscard]] iterator end() { return {slots_.data() + slots_.size(), slots_.data() + slots_.size()}; }

  [[nodiscard]] const Value* find(const VoxelKey& key) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t s = home(key);; s = (s + 1) & mask_) {
      const Slot& slot = slots_[s];
      if (!slot.used) return nullptr;
      if (slot.item.first == key) return &slot.item.second;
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

  /// Asks the CPU to fetch key's home slot now, so that a find() a few queries later hits the cache.
  void prefetch(const VoxelKey& key) const {
    if (!slots_.empty()) __builtin_prefetch(&slots_[home(key)]);
  }

  /// The value of key, default-constructed when new. References to values stay valid until the next
  /// insertion of a new key or erase().
  Value& operator[](const VoxelKey& key) {
    if (Value* v = find(key)) return *v;
    if (2 * (size_ + 1) > slots_.size()) rehash(slots_.empty() ? 64 : 2 * slots_.size());
    std::size_t s = home(key);
    while (slots_[s].used) s = (s + 1) & mask_;
    slots_[s].item = {key, Value{}};
    slots_[s].used = true;
    ++size_;
    return slots_[s].item.second;
  }

  /// Makes room for `count` keys, so that inserting that many rehashes no more.
  void reserve(std::size_t count) {
    std::size_t capacity = slots_.empty() ? 64 : slots_.size();
    while (capacity < 2 * count) capacity *= 2;
    if (capacity > slots_.size()) rehash(capacity);
  }

  /// Removes key if present (iterators and references are invalidated).
  void erase(const VoxelKey& key) {
    if (slots_.empty()) return;
    for (std::size_t s = home(key); slots_[s].used; s = (s + 1) & mask_) {
      if (slots_[s].item.first == key) {
        removeSlot(s);
        --size_;
        return;
      }
    }
  }

  void clear() {
    slots_.clear();
    size_ = 0;
    mask_ = 0;
  }

 private:
  [[nodiscard]] std::size_t home(const VoxelKey& key) const { return VoxelKeyHash{}(key)&mask_; }

  /// Backward-shift deletion: later members of the probe run move up so lookups never stop early.
  void removeSlot(std::size_t hole) {
    slots_[hole] = Slot{};
    for (std::size_t s = (hole + 1) & mask_; slots_[s].used; s = (s + 1) & mask_) {
      const std::size_t h = home(slots_[s].item.first);
      // Move s into the hole unless its home lies cyclically in (hole, s].
      const bool stays = hole <= s ? (hole < h && h <= s) : (hole < h || h <= s);
      if (stays) continue;
      slots_[hole] = std::move(slots_[s]);
      slots_[s] = Slot{};
      hole = s;
    }
  }

  void rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    for (Slot& slot : old) {
      if (!slot.used) continue;
      std::size_t s = home(slot.item.first);
      while (slots_[s].used) s = (s + 1) & mask_;
      slots_[s] = std::move(slot);
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
};

}  // namespace swicp::map
