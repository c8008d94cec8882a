#pragma once
// The pieces of probe.capture that are not its recording: the cube's face projections (also what
// the CPU references use) and the graphics program (the textures: passes/scene_textures.hpp).
#include <glm/glm.hpp>

#include <memory>
#include <vector>

#include "framegraph/vk/context.hpp"
#include "framegraph/vk/handle.hpp"
#include "framegraph/vk/program_cache.hpp"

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

}  // namespace fg::passes
