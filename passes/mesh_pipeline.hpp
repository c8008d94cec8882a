#pragma once
// The raster pipeline of the passes that draw the scene's meshes (scene.gbuffer, probe.capture):
// one state block, so that what the G-buffer draws and what the probe sees are rasterised alike.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>

#include "framegraph/vk/handle.hpp"

namespace fg::passes {

/// scene::Vertex input (position, normal, uv), triangle lists, both faces (scenes and glTF files
/// disagree on winding), reverse-Z depth test and write, `colors` opaque colour targets without
/// blending, viewport and scissor dynamic, dynamic rendering with `depth` as the depth format.
vk::Unique<VkPipeline> make_mesh_pipeline(VkDevice dev, VkPipelineLayout layout, std::span<const std::uint32_t> vs,
                                          std::span<const std::uint32_t> fs, std::span<const VkFormat> colors,
                                          VkFormat depth, VkPipelineCreateFlags flags);

}  // namespace fg::passes
