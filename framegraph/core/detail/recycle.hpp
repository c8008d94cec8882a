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

}  // namespace fg::detail
