#include "framegraph/vk/shader_variants.hpp"

#include <algorithm>
#include <mutex>
#include <unordered_map>

namespace fg::vk {
namespace {

struct Built {
  std::string path;
  std::span<const std::uint32_t> words, counting;  // both point into the program's static data
};

struct VariantTable {
  std::mutex mutex;
  std::unordered_multimap<std::uint64_t, Built> shaders;
};

VariantTable& variant_table() {
  static VariantTable t;
  return t;
}

std::uint64_t hash_words(std::span<const std::uint32_t> w) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::uint32_t x : w) h = (h ^ x) * 1099511628211ull;
  return h ^ w.size();
}

bool same(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

const Built* find(const VariantTable& t, std::span<const std::uint32_t> words) {
  const auto [b, e] = t.shaders.equal_range(hash_words(words));
  for (auto it = b; it != e; ++it)
    if (same(it->second.words, words)) return &it->second;
  return nullptr;
}

}  // namespace

bool register_built_shader(const char* path, std::span<const std::uint32_t> words,
                           std::span<const std::uint32_t> counting) {
  auto& t = variant_table();
  std::lock_guard lock(t.mutex);
  if (find(t, words)) return true;  // the same shader built into two libraries
  t.shaders.emplace(hash_words(words),
                    Built{path, words, same(words, counting) ? std::span<const std::uint32_t>{} : counting});
  return true;
}

std::span<const std::uint32_t> counting_variant(std::span<const std::uint32_t> words) {
  auto& t = variant_table();
  std::lock_guard lock(t.mutex);
  const Built* b = find(t, words);
  return b ? b->counting : std::span<const std::uint32_t>{};
}

std::string built_shader_name(std::span<const std::uint32_t> words) {
  auto& t = variant_table();
  std::lock_guard lock(t.mutex);
  const Built* b = find(t, words);
  return b ? b->path : std::string();
}

}  // namespace fg::vk
