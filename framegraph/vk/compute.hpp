#pragma once
// A compute pass from one shader: descriptor sets for both frame parities written once, a push
// constant block filled per frame, one dispatch of 8x8 groups over an image's extent.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "framegraph/vk/handle.hpp"
#include "framegraph/vk/pass.hpp"

namespace fg::vk {

/// One binding of the shader, in binding order: a slot (or resource name) and how it is bound.
struct ComputeBinding {
  std::string slot;
  /// sampled: an input through a sampler; storage_image / storage_buffer: an output;
  /// storage_image_in / storage_buffer_in: an input bound for storage reads.
  enum class Kind { sampled, storage_image, storage_buffer, storage_image_in, storage_buffer_in } kind = Kind::sampled;
  std::uint32_t mip = 0;  ///< storage images: which mip the view shows
  /// For an optional slot: the input bound in its place when the slot is not bound (the shader
  /// is told through its push constants not to read it).
  std::string fallback;
};

/// Base for compute passes; subclasses fill push constants.
class ComputePass : public PassImpl {
 public:
  /// `extent_slot` names the image whose extent (at `extent_mip`) sets the dispatch size.
  ComputePass(CreateContext& cc, std::span<const std::uint32_t> spirv, std::vector<ComputeBinding> bindings,
              std::uint32_t push_bytes, std::string extent_slot, std::uint32_t extent_mip = 0);
  ~ComputePass() override;
  void record(RecordContext& rc) override;

 protected:
  /// Fills `push` (sized to push_bytes) for this frame; the default leaves it zeroed.
  virtual void fill_push(RecordContext& rc, std::vector<std::uint8_t>& push);
  Extent2D dispatch_extent(const RecordContext& rc) const;

 private:
  Context& ctx_;
  std::vector<ComputeBinding> bindings_;
  std::uint32_t push_bytes_;
  std::string extent_slot_;
  std::uint32_t extent_mip_;
  Unique<VkSampler> sampler_;
  Unique<VkSampler> nearest_;
  Unique<VkDescriptorSetLayout> set_layout_;
  Unique<VkPipelineLayout> layout_;
  Unique<VkPipeline> pipeline_;
  Unique<VkDescriptorPool> pool_;
  VkDescriptorSet sets_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
};

/// A compute pipeline from SPIR-V (shared by passes that build their own layouts).
Unique<VkPipeline> make_compute_pipeline(Context& ctx, std::span<const std::uint32_t> spirv, VkPipelineLayout layout);
/// A shader module; the caller destroys it.
Unique<VkShaderModule> make_shader_module(Context& ctx, std::span<const std::uint32_t> spirv);

}  // namespace fg::vk
