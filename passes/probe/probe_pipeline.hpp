#pragma once
// The pieces of probe.capture that are not its recording: the cube's face projections (also what
// the CPU references use), the graphics program, and the scene's textures as material sets.
#include <glm/glm.hpp>

#include <memory>
#include <vector>

#include "framegraph/scene/scene_data.hpp"
#include "framegraph/vk/context.hpp"
#include "framegraph/vk/handle.hpp"
#include "framegraph/vk/program_cache.hpp"
#include "framegraph/vk/upload.hpp"

namespace fg::passes {

/// World to the clip space of cube face `face` (Vulkan's order and orientation) seen from `eye`:
/// 90 degrees, reverse-Z with depth near / distance (1 at `near` metres, 0 at infinity).
glm::mat4 cube_face_clip(int face, glm::vec3 eye, float near);

/// The unit direction through `st` ([0, 1]^2, t down the rows) of cube face `face`.
glm::vec3 cube_direction(int face, glm::vec2 st);

/// What the capture's program is made from.
struct ProbeShape {
  std::vector<std::uint32_t> vs, fs;
  VkFormat color_format = VK_FORMAT_UNDEFINED;
  VkFormat depth_format = VK_FORMAT_UNDEFINED;
  std::uint32_t push_bytes = 0;
};

/// The capture's pipeline: set 0 (light uniforms, object storage), set 1 (base colour and
/// metal-roughness textures), push constants for both stages, one colour target and depth;
/// from the context's program cache, and made known to the cost model's observer.
std::shared_ptr<const vk::ProgramObjects> make_probe_program(vk::Context& ctx, const ProbeShape& shape);

/// The scene's textures on the device (white for materials without one), with a sampler.
class ProbeMaterials {
 public:
  ProbeMaterials(vk::Context& ctx, const scene::Scene& scene);
  /// Writes material `m`'s textures into `set` (bindings 0 and 1 of set 1).
  void write_set(VkDescriptorSet set, std::size_t m) const;

 private:
  VkImageView texture_for(int index, bool srgb);
  vk::Context& ctx_;
  const scene::Scene& scene_;
  std::vector<vk::Texture2D> textures_;
  std::vector<int> srgb_view_, linear_view_;
  vk::Unique<VkSampler> sampler_;
  std::vector<std::array<VkImageView, 2>> material_views_;
};

}  // namespace fg::passes
