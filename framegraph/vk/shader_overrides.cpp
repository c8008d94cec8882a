#include "framegraph/vk/shader_overrides.hpp"

#include <map>
#include <memory>
#include <mutex>

namespace fg::vk {
namespace {

struct OverrideTable {
  std::mutex mutex;
  std::vector<ShaderSource> sources;
  // Overrides are never freed while the program runs: a span handed out stays valid.
  std::map<std::string, std::shared_ptr<const std::vector<std::uint32_t>>> overrides;
  std::vector<std::shared_ptr<const std::vector<std::uint32_t>>> retired;
};

OverrideTable& override_table() {
  static OverrideTable t;
  return t;
}

}  // namespace

bool register_shader(const char* path, const char* includes) {
  ShaderSource s;
  s.path = path;
  std::string cur;
  for (const char* c = includes; *c; ++c) {
    if (*c == ';') {
      if (!cur.empty()) s.includes.push_back(cur);
      cur.clear();
    } else {
      cur += *c;
    }
  }
  if (!cur.empty()) s.includes.push_back(cur);
  auto& t = override_table();
  std::lock_guard lock(t.mutex);
  for (const auto& x : t.sources)
    if (x.path == s.path) return true;
  t.sources.push_back(std::move(s));
  return true;
}

std::vector<ShaderSource> registered_shaders() {
  auto& t = override_table();
  std::lock_guard lock(t.mutex);
  return t.sources;
}

std::span<const std::uint32_t> shader_words(const char* path, std::span<const std::uint32_t> built_in) {
  auto& t = override_table();
  std::lock_guard lock(t.mutex);
  if (t.overrides.empty()) return built_in;
  const auto it = t.overrides.find(path);
  return it == t.overrides.end() ? built_in : std::span<const std::uint32_t>(*it->second);
}

void set_shader_override(const std::string& path, std::vector<std::uint32_t> words) {
  auto& t = override_table();
  std::lock_guard lock(t.mutex);
  auto& slot = t.overrides[path];
  if (slot) t.retired.push_back(slot);
  slot = std::make_shared<const std::vector<std::uint32_t>>(std::move(words));
}

std::string override_path(std::span<const std::uint32_t> words) {
  auto& t = override_table();
  std::lock_guard lock(t.mutex);
  for (const auto& [path, w] : t.overrides)
    if (w->data() == words.data()) return path;
  return {};
}

void clear_shader_overrides() {
  auto& t = override_table();
  std::lock_guard lock(t.mutex);
  for (auto& [p, w] : t.overrides) t.retired.push_back(w);
  t.overrides.clear();
}

}  // namespace fg::vk
