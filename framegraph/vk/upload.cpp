#include "framegraph/vk/upload.hpp"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "framegraph/vk/check.hpp"

namespace fg::vk {

VkImageMemoryBarrier2 image_barrier_info(VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                                         VkImageLayout to, VkPipelineStageFlags2 src, VkAccessFlags2 src_access,
                                         VkPipelineStageFlags2 dst, VkAccessFlags2 dst_access) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = src;
  b.srcAccessMask = src_access;
  b.dstStageMask = dst;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {aspect, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
  return b;
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst,
                   VkAccessFlags2 dst_access) {
  const VkImageMemoryBarrier2 b = image_barrier_info(image, aspect, from, to, src, src_access, dst, dst_access);
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.imageMemoryBarrierCount = 1;
  di.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &di);
}

Unique<VkDeviceMemory> allocate_memory(Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags props,
                                       const char* what) {
  const int type = ctx.find_memory_type(req.memoryTypeBits, props);
  if (type < 0) throw Error(std::string("no suitable memory type for ") + what);
  VkMemoryAllocateInfo ai{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  ai.allocationSize = std::max<VkDeviceSize>(req.size, 1);
  ai.memoryTypeIndex = static_cast<std::uint32_t>(type);
  VkDeviceMemory m = VK_NULL_HANDLE;
  check(vkAllocateMemory(ctx.device(), &ai, nullptr, &m), (std::string("vkAllocateMemory (") + what + ")").c_str());
  ctx.count_memory_allocation();
  // Freeing mapped memory unmaps it implicitly.
  return Unique<VkDeviceMemory>(m, [dev = ctx.device()](VkDeviceMemory x) { vkFreeMemory(dev, x, nullptr); });
}

HostBuffer::HostBuffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage) : size_(size) {
  VkDevice dev = ctx.device();
  VkBufferCreateInfo bi{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  bi.size = std::max<VkDeviceSize>(size, 4);
  bi.usage = usage;
  VkBuffer buf = VK_NULL_HANDLE;
  check(vkCreateBuffer(dev, &bi, nullptr, &buf), "vkCreateBuffer");
  buffer_ = Unique<VkBuffer>(buf, [dev](VkBuffer b) { vkDestroyBuffer(dev, b, nullptr); });
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(dev, buf, &req);
  memory_ = allocate_memory(ctx, req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                            "a host-visible buffer");
  VkDeviceMemory m = memory_.get();
  check(vkBindBufferMemory(dev, buf, m, 0), "vkBindBufferMemory");
  check(vkMapMemory(dev, m, 0, VK_WHOLE_SIZE, 0, &mapped_), "vkMapMemory");
}

void HostBuffer::write(const void* bytes, VkDeviceSize count, VkDeviceSize offset) {
  if (offset + count > size_) throw Error("HostBuffer::write past the end");
  std::memcpy(static_cast<std::uint8_t*>(mapped_) + offset, bytes, count);
}

Texture2D::Texture2D(Context& ctx, std::uint32_t width, std::uint32_t height, VkFormat format,
                     std::span<const std::uint8_t> texels, std::uint32_t layers) {
  layers = std::max(layers, 1u);
  const std::size_t count = std::size_t{width} * height * layers;
  if (width == 0 || height == 0 || texels.empty() || texels.size() % count != 0)
    throw Error("Texture2D: size does not match the pixel data");
  const TextureLevel level{width, height, texels};
  create(ctx, format, std::span<const TextureLevel>(&level, 1), layers);
}

Texture2D::Texture2D(Context& ctx, VkFormat format, std::span<const TextureLevel> levels) {
  if (levels.empty() || levels[0].width == 0 || levels[0].height == 0 || levels[0].texels.empty() ||
      levels[0].texels.size() % (std::size_t{levels[0].width} * levels[0].height) != 0)
    throw Error("Texture2D: size does not match the pixel data");
  const std::size_t texel = levels[0].texels.size() / (std::size_t{levels[0].width} * levels[0].height);
  if (levels.size() > 32) throw Error("Texture2D: more than 32 mip levels");
  for (std::size_t n = 0; n < levels.size(); ++n) {
    const std::uint32_t w = std::max(levels[0].width >> n, 1u), h = std::max(levels[0].height >> n, 1u);
    if (levels[n].width != w || levels[n].height != h || levels[n].texels.size() != std::size_t{w} * h * texel)
      throw Error("Texture2D: mip level " + std::to_string(n) + " is not " + std::to_string(w) + " x " +
                  std::to_string(h) + " texels of " + std::to_string(texel) + " bytes");
  }
  create(ctx, format, levels, 1);
}

void Texture2D::create(Context& ctx, VkFormat format, std::span<const TextureLevel> levels, std::uint32_t layers) {
  VkDevice dev = ctx.device();
  levels_ = static_cast<std::uint32_t>(levels.size());
  const std::uint32_t width = levels[0].width, height = levels[0].height;
  VkImageCreateInfo ci{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  ci.imageType = VK_IMAGE_TYPE_2D;
  ci.format = format;
  ci.extent = {width, height, 1};
  ci.mipLevels = levels_;
  ci.arrayLayers = layers;
  ci.samples = VK_SAMPLE_COUNT_1_BIT;
  ci.tiling = VK_IMAGE_TILING_OPTIMAL;
  ci.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  VkImage img = VK_NULL_HANDLE;
  check(vkCreateImage(dev, &ci, nullptr, &img), "vkCreateImage (texture)");
  image_ = Unique<VkImage>(img, [dev](VkImage x) { vkDestroyImage(dev, x, nullptr); });
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(dev, img, &req);
  device_bytes_ = req.size;
  memory_ = allocate_memory(ctx, req, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "a texture");
  check(vkBindImageMemory(dev, img, memory_.get(), 0), "vkBindImageMemory (texture)");

  // Every level in one staging buffer, one copy each. A level is a whole number of texels, so each
  // offset stays a multiple of the texel size, as vkCmdCopyBufferToImage needs.
  std::size_t total = 0;
  for (const TextureLevel& l : levels) total += l.texels.size();
  HostBuffer staging(ctx, total, VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  std::vector<VkBufferImageCopy> copies;
  VkDeviceSize offset = 0;
  for (std::uint32_t n = 0; n < levels_; ++n) {
    staging.write(levels[n].texels.data(), levels[n].texels.size(), offset);
    VkBufferImageCopy copy{};
    copy.bufferOffset = offset;
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, n, 0, layers};
    copy.imageExtent = {levels[n].width, levels[n].height, 1};
    copies.push_back(copy);
    offset += levels[n].texels.size();
  }
  ctx.submit_and_wait([&](VkCommandBuffer cmd) {
    image_barrier(cmd, img, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT);
    vkCmdCopyBufferToImage(cmd, staging.get(), img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           static_cast<std::uint32_t>(copies.size()), copies.data());
    image_barrier(cmd, img, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                  VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT,
                  VK_ACCESS_2_TRANSFER_WRITE_BIT,
                  VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                  VK_ACCESS_2_SHADER_SAMPLED_READ_BIT);
  });
  auto make_view = [&](VkImageViewType type) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = img;
    vi.viewType = type;
    vi.format = format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, levels_, 0, layers};
    VkImageView v = VK_NULL_HANDLE;
    check(vkCreateImageView(dev, &vi, nullptr, &v), "vkCreateImageView (texture)");
    return Unique<VkImageView>(v, [dev](VkImageView x) { vkDestroyImageView(dev, x, nullptr); });
  };
  view_ = make_view(layers > 1 ? VK_IMAGE_VIEW_TYPE_2D_ARRAY : VK_IMAGE_VIEW_TYPE_2D);
  array_view_ = make_view(VK_IMAGE_VIEW_TYPE_2D_ARRAY);
}

ParityUniforms::ParityUniforms(Context& ctx, VkDeviceSize bytes)
    : buffers_{HostBuffer(ctx, bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT),
               HostBuffer(ctx, bytes, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT)} {}

}  // namespace fg::vk
