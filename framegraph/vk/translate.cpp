#include "framegraph/vk/translate.hpp"

namespace fg::vk {

VkFormat to_vk(Format f) {
  switch (f) {
    case Format::undefined:
      return VK_FORMAT_UNDEFINED;
    case Format::r8:
      return VK_FORMAT_R8_UNORM;
    case Format::rg8:
      return VK_FORMAT_R8G8_UNORM;
    case Format::rgba8:
      return VK_FORMAT_R8G8B8A8_UNORM;
    case Format::rgba8_srgb:
      return VK_FORMAT_R8G8B8A8_SRGB;
    case Format::bgra8:
      return VK_FORMAT_B8G8R8A8_UNORM;
    case Format::bgra8_srgb:
      return VK_FORMAT_B8G8R8A8_SRGB;
    case Format::r16f:
      return VK_FORMAT_R16_SFLOAT;
    case Format::rg16f:
      return VK_FORMAT_R16G16_SFLOAT;
    case Format::rgba16f:
      return VK_FORMAT_R16G16B16A16_SFLOAT;
    case Format::r32f:
      return VK_FORMAT_R32_SFLOAT;
    case Format::rg32f:
      return VK_FORMAT_R32G32_SFLOAT;
    case Format::rgba32f:
      return VK_FORMAT_R32G32B32A32_SFLOAT;
    case Format::r32ui:
      return VK_FORMAT_R32_UINT;
    case Format::rg32ui:
      return VK_FORMAT_R32G32_UINT;
    case Format::r11g11b10f:
      return VK_FORMAT_B10G11R11_UFLOAT_PACK32;
    case Format::rgb10a2:
      return VK_FORMAT_A2B10G10R10_UNORM_PACK32;
    case Format::d16:
      return VK_FORMAT_D16_UNORM;
    case Format::d32f:
      return VK_FORMAT_D32_SFLOAT;
    case Format::d24s8:
      return VK_FORMAT_D24_UNORM_S8_UINT;
    case Format::d32fs8:
      return VK_FORMAT_D32_SFLOAT_S8_UINT;
  }
  return VK_FORMAT_UNDEFINED;
}

VkImageLayout to_vk(Layout l) {
  switch (l) {
    case Layout::none:
    case Layout::undefined:
      return VK_IMAGE_LAYOUT_UNDEFINED;
    case Layout::general:
      return VK_IMAGE_LAYOUT_GENERAL;
    case Layout::color_attachment:
      return VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    // The combined depth/stencil layouts need no separateDepthStencilLayouts feature.
    case Layout::depth_attachment:
      return VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    case Layout::depth_read_only:
      return VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL;
    case Layout::shader_read_only:
      return VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL;
    case Layout::transfer_src:
      return VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    case Layout::transfer_dst:
      return VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    case Layout::present_src:
      return VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  }
  return VK_IMAGE_LAYOUT_UNDEFINED;
}

VkPipelineStageFlags2 to_vk_stages(StageMask m) {
  VkPipelineStageFlags2 s = VK_PIPELINE_STAGE_2_NONE;
  if (m & kStageVertexShader) s |= VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT;
  if (m & kStageFragmentShader) s |= VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT;
  if (m & kStageEarlyFragmentTests) s |= VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT;
  if (m & kStageLateFragmentTests) s |= VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
  if (m & kStageColorAttachmentOutput) s |= VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
  if (m & kStageComputeShader) s |= VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  if (m & kStageTransfer) s |= VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;
  if (m & kStageAllCommands) s |= VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  return s;
}

VkAccessFlags2 to_vk_access(AccessMask m) {
  VkAccessFlags2 a = VK_ACCESS_2_NONE;
  if (m & kAccessShaderSampledRead) a |= VK_ACCESS_2_SHADER_SAMPLED_READ_BIT;
  if (m & kAccessShaderStorageRead) a |= VK_ACCESS_2_SHADER_STORAGE_READ_BIT;
  if (m & kAccessShaderStorageWrite) a |= VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  if (m & kAccessColorAttachmentRead) a |= VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT;
  if (m & kAccessColorAttachmentWrite) a |= VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT;
  if (m & kAccessDepthStencilRead) a |= VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT;
  if (m & kAccessDepthStencilWrite) a |= VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  if (m & kAccessTransferRead) a |= VK_ACCESS_2_TRANSFER_READ_BIT;
  if (m & kAccessTransferWrite) a |= VK_ACCESS_2_TRANSFER_WRITE_BIT;
  if (m & kAccessMemoryRead) a |= VK_ACCESS_2_MEMORY_READ_BIT;
  if (m & kAccessMemoryWrite) a |= VK_ACCESS_2_MEMORY_WRITE_BIT;
  return a;
}

VkImageAspectFlags aspect_of(Format f) {
  if (f == Format::d24s8 || f == Format::d32fs8) return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
  if (is_depth(f)) return VK_IMAGE_ASPECT_DEPTH_BIT;
  return VK_IMAGE_ASPECT_COLOR_BIT;
}

VkImageUsageFlags image_usage(Access a) {
  switch (a) {
    case Access::sampled:
      return VK_IMAGE_USAGE_SAMPLED_BIT;
    case Access::storage_read:
    case Access::storage_write:
      return VK_IMAGE_USAGE_STORAGE_BIT;
    case Access::color:
      return VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    case Access::depth_read:
    case Access::depth_write:
      return VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    case Access::transfer_src:
      return VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    case Access::transfer_dst:
      return VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    case Access::present:
      return 0;
  }
  return 0;
}

VkBufferUsageFlags buffer_usage(Access a) {
  switch (a) {
    case Access::storage_read:
    case Access::storage_write:
      return VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    case Access::transfer_src:
      return VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
    case Access::transfer_dst:
      return VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    default:
      return 0;
  }
}

}  // namespace fg::vk
