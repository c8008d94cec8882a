#pragma once
// An exact search for the lowest layout of resources in one heap, each alive over a span of
// schedule positions: two resources alive at one position must not share a byte. It is a
// branch and bound over placement orders with first fit, which is exact: any layout can be made
// no higher by placing its resources in the order of their offsets, each at the lowest offset
// that fits, and repeating that until nothing moves; the layout then reached is the one that
// order gives. So the search may require each resource's offset (then its rank, a fixed order of
// the resources, on a tie) to be no lower than the one placed before it, and branches only on the
// resources that keeps.
#include <cstdint>
#include <vector>

namespace fg::detail {

/// One resource: its size (a multiple of its alignment), alignment and lifetime [first, last]
/// (schedule positions; first > last or first < 0: no lifetime, it overlaps nothing). A fixed
/// one stays at `offset`, the others are placed.
struct PackItem {
  std::uint64_t size = 0;
  std::uint64_t alignment = 1;
  int first = -1;
  int last = -1;
  bool fixed = false;
  std::uint64_t offset = 0;
};

/// What pack_search found.
struct PackResult {
  bool found = false;                  ///< a layout lower than `below` was found
  bool complete = false;               ///< the search ran to its end: `height` is the lowest, or none is below `below`
  std::uint64_t height = 0;            ///< the lowest layout found (when found)
  std::vector<std::uint64_t> offsets;  ///< its offsets, parallel to the items (when found)
  std::uint64_t nodes = 0;             ///< the search's nodes, each one resource placed
};

/// The lowest layout of `items` lower than `below` (UINT64_MAX: any), searched depth first, the
/// lowest place first, with at most `node_budget` nodes. No resource may straddle an offset of
/// `walls` (several heaps laid end to end as one: a resource lies in one of them). The height is
/// the top of the highest resource, fixed ones included. Deterministic: integers throughout, ties
/// broken by a fixed order of the resources.
PackResult pack_search(const std::vector<PackItem>& items, const std::vector<std::uint64_t>& walls, std::uint64_t below,
                       std::uint64_t node_budget);

/// A lower bound of any layout's height: the largest sum of sizes alive at one position.
std::uint64_t pack_peak(const std::vector<PackItem>& items);

/// The layout first fit gives `items` taken in `order` (each at the lowest offset where it misses
/// the ones before it alive at the same time; `fixed` ignored): its offsets, parallel to the
/// items, and height.
std::uint64_t first_fit(const std::vector<PackItem>& items, const std::vector<int>& order,
                        std::vector<std::uint64_t>& offsets);

}  // namespace fg::detail
