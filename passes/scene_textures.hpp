#pragma once
// The scene's textures on the device for the passes that draw its materials (scene.gbuffer,
// probe.capture): one owner, so that what the G-buffer samples and what the probe sees are
// uploaded and filtered alike.

#include <vulkan/vulkan.h>

#include <array>
#include <cstddef>
#include <vector>

#include "framegraph/scene/scene_data.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/handle.hpp"
#include "framegraph/vk/upload.hpp"

namespace fg::passes {

/// Every texture a material samples, with its full mip chain (the scene's, made at load, or made
/// here for a scene built without one), once per way it is sampled: an _SRGB image for base colour,
/// a _UNORM one for metal-roughness. A white texel stands in for an empty slot. One trilinear
/// sampler (linear filters and mips, every level, repeat, no anisotropy) for all of them.
class SceneTextures {
 public:
  SceneTextures(vk::Context& ctx, const scene::Scene& scene);
  SceneTextures(const SceneTextures&) = delete;
  SceneTextures& operator=(const SceneTextures&) = delete;

  /// Materials with views: the scene's, at least one (a scene without materials draws with the default).
  std::size_t material_count() const { return material_views_.size(); }
  /// Writes material `m`'s base colour (binding 0) and metal-roughness (binding 1) textures, with
  /// the sampler, into `set`.
  void write_set(VkDescriptorSet set, std::size_t m) const;
  VkSampler sampler() const { return sampler_.get(); }
  /// The device memory of every image here (their memory requirements), the white texel included.
  VkDeviceSize device_bytes() const;

 private:
  VkImageView view_for(int index, bool srgb);
  vk::Context& ctx_;
  const scene::Scene& scene_;
  std::vector<vk::Texture2D> textures_;       // [0]: white
  std::vector<int> srgb_slot_, linear_slot_;  // scene texture -> index in textures_, -1 until made
  vk::Unique<VkSampler> sampler_;
  std::vector<std::array<VkImageView, 2>> material_views_;
};

}  // namespace fg::passes
