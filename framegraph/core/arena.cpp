#include "framegraph/core/arena.hpp"

#include <algorithm>

namespace fg {

void ListArena::Ref::destroy(ListArena* a) noexcept { delete a; }

ListArena::~ListArena() {
  for (Chunk* c = chunks_; c;) {
    Chunk* next = c->next;
    ::operator delete(static_cast<void*>(c));
    c = next;
  }
}

void* ListArena::allocate_in_new_chunk(std::size_t bytes, std::size_t align) {
  // A new chunk, as large as those before it together, within bounds: a small graph wastes little
  // of its last chunk and a large one takes few chunks. Its first bytes link it to the others.
  const std::size_t before = sizeof(Chunk) + std::max(align, alignof(std::max_align_t));
  const std::size_t size = std::max(std::clamp(chunk_bytes_, kFirstChunk, kLargestChunk), bytes + before);
  auto* c = static_cast<Chunk*>(::operator new(size));
  c->next = chunks_;
  chunks_ = c;
  chunk_bytes_ += size;
  end_ = reinterpret_cast<char*>(c) + size;
  auto* p = reinterpret_cast<char*>(align_up(reinterpret_cast<char*>(c) + sizeof(Chunk), align));
  top_ = p + bytes;
  return p;
}

void ListArena::deallocate(void* p, std::size_t bytes, std::size_t) noexcept {
  // The latest block (a list that grew as it was declared) is given back; any other waits for
  // the arena to go.
  if (static_cast<char*>(p) + bytes == top_) top_ = static_cast<char*>(p);
}

}  // namespace fg
