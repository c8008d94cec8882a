#pragma once
// A flat open-addressing map from names to dense indices, for the compiler's lookups. Keys are
// views of strings owned elsewhere (the graph description), which must outlive the index; one
// allocation for the whole table instead of one node per name.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <vector>

namespace fg::detail {

/// A hash for short names, inline: eight bytes at a time, each word mixed by a multiply and a
/// shift, the last word read overlapping the one before it. Names are mostly under 16 bytes,
/// where std::hash's out-of-line general-purpose hash costs several times as much; the table's
/// quality needs only well-spread low bits.
inline std::size_t hash_name(std::string_view s) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ s.size();
  const auto mix = [&h](std::uint64_t k) {
    h = (h ^ k) * 0xbf58476d1ce4e5b9ull;
    h ^= h >> 29;
  };
  const auto load = [](const char* at, auto word) {
    std::memcpy(&word, at, sizeof word);
    return static_cast<std::uint64_t>(word);
  };
  const char* p = s.data();
  std::size_t n = s.size();
  if (n >= 8) {
    for (; n > 8; p += 8, n -= 8) mix(load(p, std::uint64_t{}));
    mix(load(p + n - 8, std::uint64_t{}));  // the last eight bytes, overlapping the word before
  } else if (n >= 4) {
    mix(load(p, std::uint32_t{}) | load(p + n - 4, std::uint32_t{}) << 32);
  } else if (n > 0) {
    const auto byte = [p](std::size_t i) { return static_cast<std::uint64_t>(static_cast<unsigned char>(p[i])); };
    mix(byte(0) | byte(n / 2) << 8 | byte(n - 1) << 16);
  }
  h *= 0x94d049bb133111ebull;
  return static_cast<std::size_t>(h ^ (h >> 32));
}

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
  int insert(std::string_view name, int value) {
    if ((size_ + 1) * 2 > slots_.size()) rehash(slots_.size() * 2);
    const std::size_t h = hash_name(name);
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.value < 0) {
        s = {name, h, value};
        ++size_;
        return value;
      }
      if (s.hash == h && s.name == name) return s.value;
    }
  }

  /// The value stored for `name`, or -1.
  int find(std::string_view name) const {
    if (size_ == 0) return -1;
    const std::size_t h = hash_name(name);
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.value < 0) return -1;
      if (s.hash == h && s.name == name) return s.value;
    }
  }

 private:
  struct Slot {
    std::string_view name;
    std::size_t hash = 0;
    int value = -1;  // -1: empty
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
