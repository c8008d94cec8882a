#pragma once
// Overflow-checked size arithmetic for file-provided counts and offsets: a glTF file can claim any
// size, and a wrapped product would turn a bounds check into an out-of-bounds read.

#include <cstddef>
#include <limits>
#include <optional>

namespace fg::scene::detail {

/// a + b, or nullopt if it does not fit in size_t.
inline std::optional<std::size_t> checked_add(std::size_t a, std::size_t b) {
  if (a > std::numeric_limits<std::size_t>::max() - b) return std::nullopt;
  return a + b;
}

/// a * b, or nullopt if it does not fit in size_t.
inline std::optional<std::size_t> checked_mul(std::size_t a, std::size_t b) {
  if (a != 0 && b > std::numeric_limits<std::size_t>::max() / a) return std::nullopt;
  return a * b;
}

}  // namespace fg::scene::detail
