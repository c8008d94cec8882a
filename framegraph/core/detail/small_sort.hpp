#pragma once
// Insertion sort for the few elements the compiler's per-pass and per-resource lists usually
// hold (a pass's producers, the ranges a lifetime overlaps), where std::sort's set-up costs more
// than the sort. Each element is held while the larger ones before it move up by one, then
// written once: no swap, whose store the next comparison would load again and wait for.
#include <iterator>
#include <utility>

namespace fg::detail {

template <typename It, typename Less>
void insertion_sort(It first, It last, Less less) {
  if (first == last) return;
  for (It i = std::next(first); i != last; ++i) {
    auto held = std::move(*i);
    It j = i;
    for (; j != first && less(held, *std::prev(j)); --j) *j = std::move(*std::prev(j));
    *j = std::move(held);
  }
}

}  // namespace fg::detail
