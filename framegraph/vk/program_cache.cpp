#include "framegraph/vk/program_cache.hpp"

#include <utility>

namespace fg::vk {

std::size_t ProgramCache::hash_of(const ProgramKey& key) {
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a over the words, then the sizes
  const auto add = [&h](std::uint32_t w) {
    h ^= w;
    h *= 0x100000001b3ull;
  };
  for (const auto* words : {&key.spirv, &key.spec, &key.kinds}) {
    for (std::uint32_t w : *words) add(w);
    add(static_cast<std::uint32_t>(words->size()));
  }
  add(key.push_bytes);
  return static_cast<std::size_t>(h);
}

std::shared_ptr<const ProgramObjects> ProgramCache::get(ProgramKey key, const std::function<ProgramObjects()>& make) {
  const std::size_t h = hash_of(key);
  {
    const std::lock_guard lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->hash != h || it->key != key) continue;
      entries_.splice(entries_.begin(), entries_, it);  // the most recently used
      ++reused_;
      return it->objects;
    }
  }
  // Compiled outside the lock: another thread may make the same program meanwhile; both are
  // then held until trimmed, which is harmless.
  auto objects = std::make_shared<const ProgramObjects>(make());
  const std::lock_guard lock(mutex_);
  ++made_;
  entries_.push_front({std::move(key), h, objects});
  trim();
  return objects;
}

void ProgramCache::trim() {
  std::size_t idle = 0;
  for (auto it = entries_.begin(); it != entries_.end();) {
    // use_count 1: only the cache holds it. Idle ones past the most recent max_idle_ go.
    if (it->objects.use_count() == 1 && ++idle > max_idle_) {
      it = entries_.erase(it);
      continue;
    }
    ++it;
  }
}

void ProgramCache::clear() {
  std::list<Entry> gone;
  {
    const std::lock_guard lock(mutex_);
    gone.swap(entries_);
  }
  // Destroyed here, outside the lock (programs still in a graph's hands live on with it).
}

ProgramCache::Stats ProgramCache::stats() const {
  const std::lock_guard lock(mutex_);
  return {made_, reused_, entries_.size()};
}

}  // namespace fg::vk
