#pragma once
// Device objects that passes own outside the graph's heaps: host-visible buffers (vertex,
// index, per-frame uniforms) and sampled textures uploaded once.

#include <array>
#include <cstdint>
#include <span>

#include "framegraph/vk/context.hpp"
#include "framegraph/vk/handle.hpp"

namespace fg::vk {

/// One image barrier over every mip and layer of `aspect`, to record alone or in a batch.
VkImageMemoryBarrier2 image_barrier_info(VkImage image, VkImageAspectFlags aspect, VkImageLayout from,
                                         VkImageLayout to, VkPipelineStageFlags2 src, VkAccessFlags2 src_access,
                                         VkPipelineStageFlags2 dst, VkAccessFlags2 dst_access);

/// Records one image barrier over every mip and layer of `aspect` (outside the planned frame:
/// uploads, readbacks, engine-side transitions).
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect, VkImageLayout from, VkImageLayout to,
                   VkPipelineStageFlags2 src, VkAccessFlags2 src_access, VkPipelineStageFlags2 dst,
                   VkAccessFlags2 dst_access);

/// Device memory for `req` from a type with `props`; throws vk::Error naming `what` when no type
/// fits or the allocation fails.
Unique<VkDeviceMemory> allocate_memory(Context& ctx, const VkMemoryRequirements& req, VkMemoryPropertyFlags props,
                                       const char* what);

/// A buffer in host-visible, coherent memory, mapped for its whole life.
class HostBuffer {
 public:
  HostBuffer() = default;
  HostBuffer(Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage);
  VkBuffer get() const { return buffer_.get(); }
  void* data() const { return mapped_; }
  VkDeviceSize size() const { return size_; }
  /// Copies `bytes` at `offset`; throws if it does not fit.
  void write(const void* bytes, VkDeviceSize count, VkDeviceSize offset = 0);

 private:
  Unique<VkDeviceMemory> memory_;
  Unique<VkBuffer> buffer_;
  void* mapped_ = nullptr;
  VkDeviceSize size_ = 0;
};

/// A uniform buffer per frame parity, host-visible, that a pass rewrites each frame: the frame in
/// flight keeps reading its own copy.
class ParityUniforms {
 public:
  ParityUniforms(Context& ctx, VkDeviceSize bytes);
  /// For ComputeBinding::owned.
  std::array<VkBuffer, 2> buffers() const { return {buffers_[0].get(), buffers_[1].get()}; }
  void write(int parity, const void* data, VkDeviceSize bytes) { buffers_[parity & 1].write(data, bytes); }

 private:
  HostBuffer buffers_[2];
};

/// One mip level's texels for Texture2D: width * height texels, tightly packed.
struct TextureLevel {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::span<const std::uint8_t> texels;
};

/// A 2D texture (of `layers` layers, or of mip levels), uploaded once and left in
/// SHADER_READ_ONLY_OPTIMAL; its views cover every layer and level.
class Texture2D {
 public:
  Texture2D() = default;
  /// One level: `texels` holds width * height * layers texels of `format`, tightly packed, layer
  /// after layer.
  Texture2D(Context& ctx, std::uint32_t width, std::uint32_t height, VkFormat format,
            std::span<const std::uint8_t> texels, std::uint32_t layers = 1);
  /// One layer with the mip levels given, level 0 first, each sized by Vulkan's rule from level 0
  /// (max(1, size >> n)) and of the same bytes per texel; throws vk::Error when they are not.
  Texture2D(Context& ctx, VkFormat format, std::span<const TextureLevel> levels);
  VkImage image() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  /// A 2D_ARRAY view of every layer (for sampler2DArray), also with one layer.
  VkImageView array_view() const { return array_view_.get(); }
  std::uint32_t levels() const { return levels_; }
  /// The device memory the image takes (its memory requirements' size).
  VkDeviceSize device_bytes() const { return device_bytes_; }

 private:
  void create(Context& ctx, VkFormat format, std::span<const TextureLevel> levels, std::uint32_t layers);
  Unique<VkDeviceMemory> memory_;
  Unique<VkImage> image_;
  Unique<VkImageView> view_;
  Unique<VkImageView> array_view_;
  std::uint32_t levels_ = 0;
  VkDeviceSize device_bytes_ = 0;
};

}  // namespace fg::vk
