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

/// A 2D texture (of `layers` layers), uploaded once and left in SHADER_READ_ONLY_OPTIMAL. `texels`
/// holds width * height * layers texels of `format`, tightly packed, layer after layer.
class Texture2D {
 public:
  Texture2D() = default;
  Texture2D(Context& ctx, std::uint32_t width, std::uint32_t height, VkFormat format,
            std::span<const std::uint8_t> texels, std::uint32_t layers = 1);
  VkImage image() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  /// A 2D_ARRAY view of every layer (for sampler2DArray), also with one layer.
  VkImageView array_view() const { return array_view_.get(); }

 private:
  Unique<VkDeviceMemory> memory_;
  Unique<VkImage> image_;
  Unique<VkImageView> view_;
  Unique<VkImageView> array_view_;
};

}  // namespace fg::vk
