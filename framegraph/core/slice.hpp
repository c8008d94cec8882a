#pragma once
// fg::Slice: a run of elements inside an array that its owner holds.

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

namespace fg {

/// A pointer and a length into an array owned by the structure that holds the slice. The lists of
/// a ValidatedGraph (each pass's reads, writes, deps and producers, each resource's writers) are
/// slices of a few arrays of the graph, so a graph of N passes costs a handful of allocations
/// instead of several per pass. The owner keeps the slices valid: moving it keeps its arrays
/// where they are, and copying it points the copy's slices into the copy's arrays.
///
/// Iterates, indexes and compares (with another slice or a std::vector) like the vector it stands
/// for.
template <typename T>
class Slice {
 public:
  using value_type = std::remove_const_t<T>;
  using size_type = std::size_t;
  using reference = T&;
  using const_reference = const T&;
  using iterator = T*;
  using const_iterator = const T*;

  Slice() = default;
  Slice(T* data, std::size_t size) : data_(data), size_(size) {}

  T* begin() const { return data_; }
  T* end() const { return data_ + size_; }
  T* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  T& operator[](std::size_t i) const { return data_[i]; }
  T& front() const { return data_[0]; }
  T& back() const { return data_[size_ - 1]; }

  /// The same run in a copy of its array: `to` is the copy's first element, `from` the original's.
  Slice rebased(const value_type* from, T* to) const { return data_ ? Slice(to + (data_ - from), size_) : Slice(); }

  friend bool operator==(const Slice& a, const Slice& b) { return std::equal(a.begin(), a.end(), b.begin(), b.end()); }
  friend bool operator==(const Slice& a, const std::vector<value_type>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end());
  }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace fg
