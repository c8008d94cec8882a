#pragma once
// A flat open-addressing map from names to dense indices, for the compiler's lookups. Keys are
// the names of the graph description, which must outlive the index; one allocation for the whole
// table instead of one node per name, 16 bytes a slot.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "framegraph/core/name.hpp"

namespace fg::detail {

class NameIndex {
 public:
  explicit NameIndex(std::size_t expected = 0) { reserve(expected); }

  /// Room for `n` names without rehashing.
  void reserve(std::size_t n) {
    std::size_t cap = 16;
    while (cap < n * 2) cap *= 2;  // load factor at most 1/2
    if (cap > slots_.size()) rehash(cap);
  }

  /// Inserts `name` -> `value` unless the name is present; returns the value stored for it.
  /// `name` is kept by address.
  int insert(const Name& name, int value) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.size() * 2);
    const auto h = static_cast<std::uint32_t>(name.hash());
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.value < 0) {
        s = {&name, h, value};
        ++size_;
        return value;
      }
      if (s.hash == h && *s.name == name) return s.value;
    }
  }

  /// The value stored for `name`, or -1.
  int find(const Name& name) const {
    if (size_ == 0) return -1;
    const auto h = static_cast<std::uint32_t>(name.hash());
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.value < 0) return -1;
      if (s.hash == h && *s.name == name) return s.value;
    }
  }

 private:
  struct Slot {
    const Name* name = nullptr;
    std::uint32_t hash = 0;  // the low bits of the name's hash
    int value = -1;          // -1: empty
  };
  void rehash(std::size_t cap) {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(cap, Slot{});
    mask_ = cap - 1;
    for (const Slot& s : old) {
      if (s.value < 0) continue;
      std::size_t i = s.hash & mask_;
      while (slots_[i].value >= 0) i = (i + 1) & mask_;
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace fg::detail
