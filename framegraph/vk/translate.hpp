#pragma once
// The core's abstract formats, layouts, stages and accesses as Vulkan values.

#include <vulkan/vulkan.h>

#include "framegraph/core/access.hpp"
#include "framegraph/core/format.hpp"

namespace fg::vk {

VkFormat to_vk(Format f);
VkImageLayout to_vk(Layout l);
VkPipelineStageFlags2 to_vk_stages(StageMask m);
VkAccessFlags2 to_vk_access(AccessMask m);
/// Depth aspect for depth formats (with stencil for the stencil ones), else colour.
VkImageAspectFlags aspect_of(Format f);
/// The image usage an access needs (0 for `present`, which is a layout, not a usage).
VkImageUsageFlags image_usage(Access a);
/// The buffer usage an access needs (0 for accesses buffers do not have).
VkBufferUsageFlags buffer_usage(Access a);

}  // namespace fg::vk
