#pragma once
// Pipelines a Context has made, with their layouts, kept for the graphs built on it after: a
// GpuGraph built again (after a resize, a param change or a hot reload) takes the pipelines it
// had instead of compiling them again. Pipelines do not depend on image sizes, and compiling them
// is most of a rebuild (on lavapipe about 2.5 ms for a compute pipeline, 1.5 ms for the
// G-buffer's graphics pipeline). ComputeProgram takes its objects from here; a pass that makes a
// pipeline of its own can too.
//
// A program is found by what it is made from, compared whole: the SPIR-V words, the
// specialization constants (and whatever else its maker folds in: attachment formats, say), the
// descriptor bindings and the push-constant size. Graphs share a program's objects
// (std::shared_ptr); the cache keeps up to `max_idle` programs no graph uses, the most recently
// used, and destroys the others. Thread-safe.

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "framegraph/vk/handle.hpp"

namespace fg::vk {

/// The device objects of one program: its descriptor set layouts (set 0 first), pipeline layout
/// and pipeline.
struct ProgramObjects {
  std::vector<Unique<VkDescriptorSetLayout>> set_layouts;
  Unique<VkPipelineLayout> layout;
  Unique<VkPipeline> pipeline;
};

/// What a program is made from. Two programs are the same only if every word is.
struct ProgramKey {
  std::vector<std::uint32_t> spirv;  ///< the shaders' words, stage after stage
  std::vector<std::uint32_t> spec;   ///< specialization constants as bit patterns, then any fixed state
  std::vector<std::uint32_t> kinds;  ///< the descriptor bindings, as the maker encodes them
  std::uint32_t push_bytes = 0;
  bool operator==(const ProgramKey&) const = default;
};

class ProgramCache {
 public:
  struct Stats {
    std::size_t made = 0;    ///< programs compiled
    std::size_t reused = 0;  ///< requests answered from the cache
    std::size_t held = 0;    ///< programs held now (in use or idle)
  };

  explicit ProgramCache(std::size_t max_idle = 64) : max_idle_(max_idle) {}
  ProgramCache(const ProgramCache&) = delete;
  ProgramCache& operator=(const ProgramCache&) = delete;

  /// The program made from `key`: the one held, or `make()`'s, which is then held. `make` may throw;
  /// nothing is held then.
  std::shared_ptr<const ProgramObjects> get(ProgramKey key, const std::function<ProgramObjects()>& make);

  /// Lets go of every program; those no graph uses are destroyed now. The Context calls it before
  /// it destroys its device.
  void clear();

  Stats stats() const;

 private:
  struct Entry {
    ProgramKey key;
    std::size_t hash;
    std::shared_ptr<const ProgramObjects> objects;
  };
  static std::size_t hash_of(const ProgramKey& key);
  void trim();  // destroys the least recently used idle programs beyond max_idle_

  mutable std::mutex mutex_;
  std::list<Entry> entries_;  // most recently used first
  std::size_t max_idle_;
  std::size_t made_ = 0;
  std::size_t reused_ = 0;
};

}  // namespace fg::vk
