#pragma once
// Reusing a result no longer needed (say, last frame's plan) as storage for a new one. A phase
// given storage starts from a default-constructed result, so no value of the old one survives,
// and takes over only the buffers of its arrays, emptied.

#include <utility>
#include <vector>

namespace fg::detail {

/// `to` gets `from`'s buffer, with no elements in it.
template <typename T>
void reuse(std::vector<T>& to, std::vector<T>&& from) {
  to = std::move(from);
  to.clear();
}

/// For a list of lists: `to` gets `from` with every inner list emptied, so each keeps its buffer
/// too. `to` keeps `from`'s length; the caller resizes it.
template <typename T>
void reuse_nested(std::vector<std::vector<T>>& to, std::vector<std::vector<T>>&& from) {
  to = std::move(from);
  for (auto& inner : to) inner.clear();
}

}  // namespace fg::detail
