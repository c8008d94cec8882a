#pragma once
// fg::Slice: a run of elements inside an array that its owner holds.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <type_traits>
#include <utility>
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

/// Consecutive slices of one array, each stored as where it starts: 4 bytes a slice, against a
/// Slice's 16. Slice i is pool[starts()[i] .. starts()[i + 1]). Reads like a
/// std::vector<Slice<T>>: size(), operator[] and iteration give Slice<T> values (by value, so a
/// loop over them takes `auto` or `const auto&`, not `auto&`). Moving the table keeps it valid
/// while its owner keeps the array where it is; an owner that copies the array points the copy's
/// table at it (rebase). The offsets are 32-bit: an array of 2^32 elements would not fit in
/// memory beside the graph that makes it.
template <typename T>
class SliceTable {
 public:
  class const_iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = Slice<T>;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = Slice<T>;
    const_iterator() = default;
    const_iterator(const SliceTable* table, std::size_t i) : table_(table), i_(i) {}
    Slice<T> operator*() const { return (*table_)[i_]; }
    const_iterator& operator++() {
      ++i_;
      return *this;
    }
    const_iterator operator++(int) {
      const_iterator old = *this;
      ++i_;
      return old;
    }
    friend bool operator==(const const_iterator& a, const const_iterator& b) { return a.i_ == b.i_; }

   private:
    const SliceTable* table_ = nullptr;
    std::size_t i_ = 0;
  };

  std::size_t size() const { return starts_.empty() ? 0 : starts_.size() - 1; }
  bool empty() const { return size() == 0; }
  Slice<T> operator[](std::size_t i) const { return {pool_ + starts_[i], starts_[i + 1] - starts_[i]}; }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }

  /// Slices of `pool` that start at starts[0], starts[1], ... and end where the next starts:
  /// starts has one entry more than there are slices, the last the end of the last slice. Takes
  /// the room this table already has.
  template <typename Starts>
  void assign(T* pool, const Starts& starts) {
    pool_ = pool;
    starts_.resize(std::size(starts));
    std::transform(std::begin(starts), std::end(starts), starts_.begin(),
                   [](auto at) { return static_cast<std::uint32_t>(at); });
  }
  /// The same, taking `starts` as the table's own (no copy).
  void assign(T* pool, std::vector<std::uint32_t>&& starts) {
    pool_ = pool;
    starts_ = std::move(starts);
  }
  /// Where each slice starts, and at the end where the last one ends.
  const std::vector<std::uint32_t>& starts() const { return starts_; }
  /// Hands the starts' buffer over (to be filled and assigned again: a recycled table) and leaves
  /// the table empty.
  std::vector<std::uint32_t> take_starts() noexcept {
    pool_ = nullptr;
    std::vector<std::uint32_t> out;
    out.swap(starts_);
    return out;
  }
  /// No slices; the room stays (a recycled table).
  void clear() noexcept {
    pool_ = nullptr;
    starts_.clear();
  }
  /// The same slices in a copy of the array: `to` is the copy's first element.
  void rebase(T* to) { pool_ = to; }

 private:
  T* pool_ = nullptr;
  std::vector<std::uint32_t> starts_;
};

}  // namespace fg
