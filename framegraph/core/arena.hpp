#pragma once
// fg::ListArena and fg::ArenaAllocator: memory for the many short lists of a graph description
// (each pass's reads and writes), taken from the heap in chunks instead of one allocation per
// list.
//
// A GraphBuilder makes its lists with an allocator on its arena. Each list holds a reference to
// the arena, which frees its chunks when the last list made in it is gone, so a list may be moved
// anywhere and outlive its builder and its graph. A list copied, or made without the builder,
// uses the heap as a std::vector does.
//
// A list that grows makes a new block in the arena; the old block is reclaimed only when it was
// the arena's latest one (a list growing while it is still the one being declared), and otherwise
// when the arena goes. Lists that share an arena (those of one builder's graph) share its
// state, its reference count included, and nothing of it is synchronised: make, grow and destroy
// them from one thread at a time, as the builder does. A graph handed to another thread goes as a
// whole, through whatever hands it over (a queue, a future), which orders the two threads'
// accesses. A count taken with an atomic read-modify-write on every list made and destroyed
// would cost 4 % of a 100-pass declare + compile and make nothing else safe: a list's
// destruction already writes the arena's state (deallocate).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>

namespace fg {

class ListArena {
 public:
  /// Blocks larger than this get their own heap allocation, freed with their list.
  static constexpr std::size_t kDirectBytes = 1024;

  /// A counted reference; empty means the heap.
  class Ref {
   public:
    Ref() noexcept = default;
    /// A new arena.
    static Ref make() { return Ref(new ListArena); }
    Ref(const Ref& o) noexcept : a_(o.a_) {
      if (a_) ++a_->refs_;
    }
    Ref(Ref&& o) noexcept : a_(std::exchange(o.a_, nullptr)) {}
    Ref& operator=(Ref o) noexcept {
      std::swap(a_, o.a_);
      return *this;
    }
    ~Ref() {
      if (a_ && --a_->refs_ == 0) destroy(a_);
    }
    ListArena* get() const noexcept { return a_; }
    explicit operator bool() const noexcept { return a_ != nullptr; }
    friend bool operator==(const Ref& a, const Ref& b) noexcept { return a.a_ == b.a_; }

   private:
    explicit Ref(ListArena* a) noexcept : a_(a) {}
    // Out of line: inlined, the delete let GCC's use-after-free analysis follow one Ref's
    // release into another's decrement of the same count, which it cannot tell is still held.
    static void destroy(ListArena* a) noexcept;
    ListArena* a_ = nullptr;
  };

  ListArena(const ListArena&) = delete;
  ListArena& operator=(const ListArena&) = delete;

  /// `align` a power of two.
  void* allocate(std::size_t bytes, std::size_t align) {
    // Inline, the usual case: the block fits in the newest chunk.
    if (top_) {
      const std::uintptr_t at = align_up(top_, align);
      const auto end = reinterpret_cast<std::uintptr_t>(end_);
      if (at <= end && bytes <= end - at) {
        top_ = reinterpret_cast<char*>(at) + bytes;
        return reinterpret_cast<char*>(at);
      }
    }
    return allocate_in_new_chunk(bytes, align);
  }
  void deallocate(void* p, std::size_t bytes, std::size_t align) noexcept;
  /// Bytes taken from the heap in chunks (direct blocks not counted).
  std::size_t chunk_bytes() const noexcept { return chunk_bytes_; }

 private:
  ListArena() = default;
  ~ListArena();
  void* allocate_in_new_chunk(std::size_t bytes, std::size_t align);
  static std::uintptr_t align_up(const char* p, std::size_t align) {
    return (reinterpret_cast<std::uintptr_t>(p) + align - 1) & ~(static_cast<std::uintptr_t>(align) - 1);
  }
  struct Chunk {
    Chunk* next;
  };
  static constexpr std::size_t kFirstChunk = 1024;
  static constexpr std::size_t kLargestChunk = 16384;

  std::uint32_t refs_ = 1;   // not atomic: the arena's users are one thread at a time (above)
  Chunk* chunks_ = nullptr;  // newest first
  char* top_ = nullptr;      // the next free byte of the newest chunk
  char* end_ = nullptr;      // its end
  std::size_t chunk_bytes_ = 0;
};

/// A standard allocator on a ListArena, or on the heap when it has none. Copying a container
/// gives the copy the heap (select_on_container_copy_construction); moving one moves its arena
/// along.
template <typename T>
class ArenaAllocator {
 public:
  using value_type = T;
  using propagate_on_container_copy_assignment = std::false_type;
  using propagate_on_container_move_assignment = std::true_type;
  using propagate_on_container_swap = std::true_type;
  using is_always_equal = std::false_type;

  ArenaAllocator() noexcept = default;
  explicit ArenaAllocator(ListArena::Ref arena) noexcept : arena_(std::move(arena)) {}
  template <typename U>
  ArenaAllocator(const ArenaAllocator<U>& o) noexcept : arena_(o.arena()) {}

  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (!arena_ || bytes > ListArena::kDirectBytes) return std::allocator<T>().allocate(n);
    return static_cast<T*>(arena_.get()->allocate(bytes, alignof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (!arena_ || bytes > ListArena::kDirectBytes)
      std::allocator<T>().deallocate(p, n);
    else
      arena_.get()->deallocate(p, bytes, alignof(T));
  }
  ArenaAllocator select_on_container_copy_construction() const noexcept { return {}; }

  const ListArena::Ref& arena() const noexcept { return arena_; }
  template <typename U>
  friend bool operator==(const ArenaAllocator& a, const ArenaAllocator<U>& b) noexcept {
    return a.arena() == b.arena();
  }

 private:
  ListArena::Ref arena_;
};

}  // namespace fg
