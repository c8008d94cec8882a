#include "framegraph/core/symbol.hpp"

#include <array>
#include <atomic>
#include <bit>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <ostream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

namespace fg {

namespace {

// The names, by index, in chunks that never move: chunk c holds kFirstChunk << c names, so 27
// chunks hold every index a 32-bit id can name. A reader finds its chunk from the index alone
// and loads the chunk's pointer, which was published (release) before any id in it was handed
// out; so str() takes no lock. Only interning locks.
constexpr std::size_t kFirstChunk = 64;
constexpr std::size_t kChunks = 27;
static_assert(kFirstChunk * ((std::size_t{1} << kChunks) - 1) >= std::size_t{0xffffffff});
constinit std::array<std::atomic<std::string*>, kChunks> g_chunks{};

struct Place {
  std::size_t chunk;
  std::size_t offset;
};

Place place_of(std::size_t index) {
  const std::size_t q = index / kFirstChunk + 1;
  const std::size_t chunk = static_cast<std::size_t>(std::bit_width(q)) - 1;
  return {chunk, index - kFirstChunk * ((std::size_t{1} << chunk) - 1)};
}

// Looks a std::string_view up without making a std::string of it.
struct NameHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

// The interning side: name -> id, keyed by views of the table's own strings, which never move.
struct Interner {
  std::mutex mutex;
  std::unordered_map<std::string_view, std::uint32_t, NameHash, std::equal_to<>> ids;
  std::size_t count = 0;

  std::uint32_t intern(std::string_view name) {
    const std::lock_guard<std::mutex> lock(mutex);
    // Found first: most names are known, and inserting would copy the name only to drop it.
    if (auto it = ids.find(name); it != ids.end()) return it->second;
    if (count + 1 >= std::size_t{0xffffffff}) throw std::length_error("fg::Symbol: more than 2^32 - 2 distinct names");
    const Place at = place_of(count);
    std::string* chunk = g_chunks[at.chunk].load(std::memory_order_relaxed);
    if (chunk == nullptr) {
      // Never freed: names outlive every static Symbol.
      chunk = new std::string[kFirstChunk << at.chunk];
      g_chunks[at.chunk].store(chunk, std::memory_order_release);
    }
    chunk[at.offset] = name;
    const auto id = static_cast<std::uint32_t>(++count);
    ids.emplace(std::string_view(chunk[at.offset]), id);
    return id;
  }
};

Interner& interner() {
  static auto* table = new Interner();  // outlives every static Symbol
  return *table;
}

}  // namespace

std::uint32_t Symbol::intern(std::string_view name) { return interner().intern(name); }

const std::string& Symbol::str() const {
  static const std::string kEmpty;
  if (id_ == 0) return kEmpty;
  const Place at = place_of(id_ - 1);
  return g_chunks[at.chunk].load(std::memory_order_acquire)[at.offset];
}

std::ostream& operator<<(std::ostream& os, const Symbol& s) { return os << s.str(); }

}  // namespace fg
